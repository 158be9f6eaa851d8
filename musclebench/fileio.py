"""The project's one atomic-write and lock helper.

Every file musclebench and the harness publish (boards, rendered pages, figures, manifests,
run records) is written through :func:`write_bytes_atomic` / :func:`write_text_atomic` /
:func:`write_json_atomic` or :func:`atomic_output`: the bytes go to a temporary file in the
target's folder, are flushed and fsynced, the temporary file is renamed over the target with
``os.replace`` and the folder is fsynced. A reader therefore sees the old file or the new one,
never a partial one, and a failure at any step removes the temporary file.

:func:`exclusive_lock` is the one inter-process lock: the kernel's ``flock`` on a lock file that
is never deleted (deleting it after release would let a waiter lock the old, unlinked inode
while a newcomer locks a fresh one). The kernel releases it when the holder's process ends,
however it ends, so a killed process never leaves a stale lock. A lock path may sit in a folder
that came from elsewhere (a clone's ``leaderboards/``, a copied run folder), so the lock file is
opened without following a symbolic link (:class:`LockRefused`: one line) and the holder line is
written only into a lock file: one this call created, or a single-link regular file holding
nothing but an earlier holder line. Any other file at the path is locked but never truncated
or written.

Standard library only (``filelock`` is imported on platforms without ``fcntl``).
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import re
import secrets
import shutil
import socket
import stat
import time
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import IO, Any

__all__ = [
    "LockBusy",
    "LockRefused",
    "atomic_output",
    "exclusive_lock",
    "replace_dir_atomic",
    "write_all_atomic",
    "write_bytes_atomic",
    "write_json_atomic",
    "write_text_atomic",
]

PathLike = str | os.PathLike[str]
_POLL_S = 0.05


# ------------------------------------------------------------------------------ atomic writes


def _fsync_dir(folder: Path) -> None:
    """Make a rename in ``folder`` durable (a no-op where folders cannot be opened: Windows)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - Windows
        return
    try:
        with contextlib.suppress(OSError):
            os.fsync(fd)
    finally:
        os.close(fd)


def _temp_beside(path: Path, suffix: str = ".tmp") -> tuple[int, Path]:
    """Create ``.<name>.<random><suffix>`` beside ``path``; its mode follows the umask."""
    path.parent.mkdir(parents=True, exist_ok=True)
    while True:
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}{suffix}")
        try:
            return os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666), tmp
        except FileExistsError:  # pragma: no cover - 32 random bits collided
            continue


def _stage(path: Path, write: Callable[[IO[bytes]], Any]) -> Path:
    """Write a temporary file beside ``path`` with ``write``, flushed and fsynced; its path."""
    fd, tmp = _temp_beside(path)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return tmp


def write_bytes_atomic(path: PathLike, data: bytes) -> Path:
    """Replace ``path`` with ``data`` atomically (parent folders created); returns the path."""
    path = Path(path)
    data = bytes(data)
    tmp = _stage(path, lambda fh: fh.write(data))
    try:
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)
    return path


def write_text_atomic(path: PathLike, text: str) -> Path:
    """:func:`write_bytes_atomic` of ``text`` as UTF-8 (newlines written as given)."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_json_atomic(path: PathLike, obj: Any, **json_dumps_kwargs: Any) -> Path:
    """``json.dumps(obj, **json_dumps_kwargs)`` plus a final newline, written atomically.

    The object is serialized before any file is created, so an unserializable one leaves
    the target untouched and no temporary file behind.
    """
    return write_text_atomic(path, json.dumps(obj, **json_dumps_kwargs) + "\n")


def write_all_atomic(contents: Mapping[PathLike, bytes | str]) -> list[Path]:
    """Write several files: every one is staged and fsynced beside its target before the first
    is moved into place, so a failure while writing changes none of them. (The renames
    themselves are one after another, each atomic.) ``str`` contents are written as UTF-8.
    """
    staged: list[tuple[Path, Path]] = []
    try:
        for target, data in contents.items():
            payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
            target = Path(target)
            staged.append((_stage(target, lambda fh, payload=payload: fh.write(payload)), target))
        for tmp, target in staged:
            os.replace(tmp, target)
    finally:
        for tmp, _ in staged:
            tmp.unlink(missing_ok=True)
    for folder in {target.parent for _, target in staged}:
        _fsync_dir(folder)
    return [target for _, target in staged]


@contextlib.contextmanager
def atomic_output(path: PathLike, *, suffix: str | None = None) -> Iterator[Path]:
    """A temporary path beside ``path`` for writers that want a file name (``fig.savefig``,
    ``torch.save``); when the block ends without an exception the file is fsynced and moved
    onto ``path``, otherwise it is removed.

    ``suffix`` (default: ``path``'s own) is the temporary name's extension, for writers that
    choose a format from it.
    """
    path = Path(path)
    fd, tmp = _temp_beside(path, suffix if suffix is not None else (path.suffix or ".tmp"))
    os.close(fd)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    _fsync_dir(path.parent)


def replace_dir_atomic(staging: Path, target: Path) -> None:
    """Publish the folder ``staging`` as ``target`` (same filesystem), replacing any old one.

    A missing target is published with one rename. An existing one is first renamed aside,
    then ``staging`` is renamed into place and the old folder deleted; if the second rename
    fails the old folder is put back. On failure ``staging`` is left where it was.
    """
    staging, target = Path(staging), Path(target)
    if not staging.is_dir():
        raise NotADirectoryError(f"staging folder {staging} does not exist")
    aside: Path | None = None
    if target.exists() or target.is_symlink():
        aside = target.with_name(f".{target.name}.{secrets.token_hex(4)}.old")
        os.replace(target, aside)
    try:
        os.replace(staging, target)
    except BaseException:
        if aside is not None:
            with contextlib.suppress(OSError):
                os.replace(aside, target)
        raise
    _fsync_dir(target.parent)
    if aside is not None:
        if aside.is_dir() and not aside.is_symlink():
            shutil.rmtree(aside, ignore_errors=True)
        else:
            aside.unlink(missing_ok=True)


# ------------------------------------------------------------------------------------ lock


class LockBusy(RuntimeError):
    """Another process holds the lock. ``path`` is the lock file, ``holder`` what the holder
    recorded in it (``"<pid> <host>"``) or ``None``."""

    def __init__(self, path: PathLike, holder: str | None = None, *, waited_s: float | None = None):
        self.path = Path(path)
        self.holder = holder or None
        self.pid: int | None = None
        with contextlib.suppress(ValueError, IndexError, AttributeError):
            self.pid = int(self.holder.split()[0])  # type: ignore[union-attr]
        who = f"another process (pid {self.holder})" if self.holder else "another process"
        after = f" after waiting {waited_s:g} s" if waited_s else ""
        super().__init__(f"lock file {self.path} is held by {who}{after}")


class LockRefused(OSError):
    """The lock path is not a lock file this process may use: a symbolic link (never followed,
    so a planted link cannot point the lock at another file) or not a regular file. One line
    naming the path and the fix."""


_HOLDER = re.compile(rb"[0-9]{1,10} [^\s]{1,200}\n?")  # what a holder writes: "<pid> <host>\n"
_HOLDER_BYTES = 256


def _read_holder(fd: int) -> str | None:
    with contextlib.suppress(OSError, UnicodeDecodeError):
        raw = os.pread(fd, _HOLDER_BYTES + 1, 0)
        if _HOLDER.fullmatch(raw):  # anything else is not a holder line: not shown as one
            return raw.decode("utf-8").strip()
    return None


def _open_lock_file(path: Path) -> tuple[int, bool]:
    """``(fd, created)``: the lock file opened read-write, never through a symbolic link.

    ``created``: this call made the file (``O_CREAT | O_EXCL``). An existing path is opened with
    ``O_NOFOLLOW`` and must be a regular file; a link or anything else is :class:`LockRefused`.
    """
    nofollow = getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
    for _ in range(10):  # a lock file deleted between the two opens: create it again
        try:
            return os.open(path, os.O_RDWR | os.O_CREAT | os.O_EXCL | nofollow, 0o644), True
        except FileExistsError:
            pass
        try:
            fd = os.open(path, os.O_RDWR | os.O_NONBLOCK | nofollow)
        except FileNotFoundError:
            continue
        except OSError as exc:
            if exc.errno == errno.EISDIR:
                raise LockRefused(f"lock file {path} is a folder, not a lock file; remove it and retry") from None
            if exc.errno == errno.ELOOP or path.is_symlink():
                target = os.readlink(path) if path.is_symlink() else "?"
                raise LockRefused(f"lock file {path} is a symbolic link (to {target}); a lock never "
                                  f"follows a link, so nothing was written through it: delete the link "
                                  f"(rm '{path}') and retry") from None
            raise
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            os.close(fd)
            raise LockRefused(f"lock file {path} is not a regular file; delete it (it holds no "
                              "data of musclebench's) and retry")
        return fd, False
    raise LockRefused(f"lock file {path} keeps disappearing while it is opened; retry")  # pragma: no cover


def _is_lock_file(fd: int, created: bool) -> bool:
    """Whether the holder line may be written into ``fd``: a file this call created, or a
    single-link regular file that holds nothing but a holder line (or nothing at all). A
    hardlink to, or a copy of, any other file is never truncated."""
    if created:
        return True
    info = os.fstat(fd)
    if info.st_nlink != 1 or info.st_size > _HOLDER_BYTES:
        return False
    try:
        raw = os.pread(fd, _HOLDER_BYTES + 1, 0)
    except OSError:
        return False
    return raw == b"" or _HOLDER.fullmatch(raw) is not None


@contextlib.contextmanager
def exclusive_lock(path: PathLike, *, blocking: bool = True, timeout: float | None = None) -> Iterator[Path]:
    """Hold an exclusive ``flock`` on the lock file ``path`` (created, with its folders, if
    missing; never deleted) for the duration of the block; yields the lock file's path.

    ``blocking=True`` waits for the lock (the kernel wakes the next waiter at once when the
    holder releases it or dies); with ``timeout`` seconds it waits at most that long.
    ``blocking=False`` tries once. Either way a lock not obtained raises :class:`LockBusy`,
    whose message names the lock file and the holder's pid. The holder writes
    ``"<pid> <host>"`` into the file while it holds it, when the file is a lock file (see the
    module docstring); a symbolic link at ``path`` raises :class:`LockRefused` and is not
    followed.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: filelock's msvcrt lock, also never deleted
        with _filelock(path, blocking, timeout):
            yield path
        return
    fd, created = _open_lock_file(path)
    try:
        if blocking and timeout is None:
            fcntl.flock(fd, fcntl.LOCK_EX)
        else:
            deadline = time.monotonic() + (timeout if blocking else 0.0)
            while True:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    break
                except BlockingIOError:
                    if time.monotonic() >= deadline:
                        raise LockBusy(path, _read_holder(fd), waited_s=timeout if blocking else None) from None
                    time.sleep(_POLL_S)
        try:
            if _is_lock_file(fd, created):  # checked under the lock: no other holder writes now
                with contextlib.suppress(OSError):
                    os.ftruncate(fd, 0)
                    os.pwrite(fd, f"{os.getpid()} {socket.gethostname()}\n".encode(), 0)
            yield path
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)


@contextlib.contextmanager
def _filelock(path: Path, blocking: bool, timeout: float | None) -> Iterator[None]:  # pragma: no cover
    import filelock

    wait = (-1 if timeout is None else timeout) if blocking else 0
    try:
        lock = filelock.FileLock(str(path), timeout=wait)
        lock.acquire()
    except filelock.Timeout:
        raise LockBusy(path, waited_s=timeout if blocking else None) from None
    try:
        yield
    finally:
        lock.release()
