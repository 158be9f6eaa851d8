"""The errors and the warning of asset resolution, each naming the asset, the sources tried
and what to set."""
from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

from musclebench.assets.constants import ENV_ASSETS, OVERRIDE_HINT


def _restore_exception(cls: type[BaseException], args: tuple, state: dict) -> BaseException:
    exc = cls.__new__(cls)
    exc.args = args
    exc.__dict__.update(state)
    return exc


class AssetNotFoundError(RuntimeError):
    """No source could provide an asset.

    The message names the asset, every source tried with its path or URL and what happened
    there, and what the user can set to provide the files.

    Attributes:
        asset: the asset's name.
        sources: ``(source, outcome)`` pairs in the order they were tried.
        hint: what to do about it.
    """

    def __init__(
        self,
        asset: str,
        sources: Sequence[tuple[str, str]],
        *,
        headline: str | None = None,
        hint: str = OVERRIDE_HINT,
    ) -> None:
        self.asset = asset
        self.sources = tuple(sources)
        self.hint = hint
        lines = [headline or f"Asset {asset!r} was not found."]
        if self.sources:
            lines.append("Sources tried:")
            lines += [
                f"  {i}. {source}: {outcome}"
                for i, (source, outcome) in enumerate(self.sources, 1)
            ]
        lines.append(hint)
        super().__init__("\n".join(lines))

    def __reduce__(self) -> tuple[Callable[..., BaseException], tuple]:
        # The default reduce calls cls(*args) with the message alone; Ray and multiprocessing
        # pickle exceptions, so rebuild from the stored fields instead.
        return _restore_exception, (type(self), self.args, self.__dict__)


class AssetChecksumError(AssetNotFoundError):
    """A downloaded file does not match the pinned manifest; the download was discarded.

    Attributes:
        file: the file's path inside the asset folder.
        algorithm: ``"size"``, ``"sha256"`` or ``"git blob sha1"``.
        expected, actual: the pinned and the observed value.
        url: where the file came from.
    """

    def __init__(
        self,
        asset: str,
        file: str,
        *,
        algorithm: str,
        expected: str,
        actual: str,
        url: str,
        sources: Sequence[tuple[str, str]] = (),
    ) -> None:
        self.file = file
        self.algorithm = algorithm
        self.expected = expected
        self.actual = actual
        self.url = url
        headline = (
            f"Asset {asset!r}: file {file} downloaded from {url} failed verification: "
            f"{algorithm} expected {expected}, actual {actual}. Nothing was kept in the cache."
        )
        super().__init__(asset, sources, headline=headline)


class AssetCacheError(AssetNotFoundError):
    """A cached asset no longer matches what was pinned (changed, truncated, planted).

    Attributes:
        folder: the cache folder; deleting it makes the next use download the files again.
        file: the first file that does not match, inside ``folder``.
        expected, actual: what was pinned and what is there (a digest, a size, "absent").
    """

    def __init__(self, asset: str, folder: Path, file: str, *, what: str, expected: str, actual: str,
                 reference: str) -> None:
        self.folder, self.file, self.expected, self.actual = Path(folder), file, expected, actual
        headline = (
            f"Asset {asset!r}: cached file {file} in {folder} does not match {reference}: {what} expected "
            f"{expected}, found {actual}. The cache was changed after download; delete the folder "
            f"(rm -rf '{folder}') and the next use downloads and verifies it again."
        )
        super().__init__(asset, (), headline=headline, hint=f"Delete {folder} to download it again.")


class AssetParseError(ValueError):
    """A model or data file of an asset could not be parsed; names the file and its source."""

    def __init__(self, asset: str, path: Path, source: str, detail: str) -> None:
        self.asset, self.path, self.source = asset, Path(path), source
        super().__init__(
            f"Asset {asset!r}: cannot parse {path} (from {source}): {detail}. "
            + (f"Unset or fix {ENV_ASSETS}, or delete the cache folder {path.parent} to download it again."
               if source != "caller" else "Check the file.")
        )

    def __reduce__(self) -> tuple[Callable[..., BaseException], tuple]:
        return _restore_exception, (type(self), self.args, self.__dict__)


class AssetOverrideWarning(UserWarning):
    """Files of a ``MUSCLEBENCH_ASSETS`` folder differ from the pinned ones (results say so)."""


class UnknownAssetError(KeyError, ValueError):
    """An asset name this module does not know; the message lists the known ones."""

    def __init__(self, name: str, known: Sequence[str]) -> None:
        self.name = name
        self.known = tuple(known)
        super().__init__(f"Unknown asset {name!r}; known assets: {', '.join(self.known)}.")

    def __str__(self) -> str:
        # KeyError.__str__ would repr() the message, quoting it.
        return str(self.args[0])

    def __reduce__(self) -> tuple[Callable[..., BaseException], tuple]:
        return _restore_exception, (type(self), self.args, self.__dict__)
