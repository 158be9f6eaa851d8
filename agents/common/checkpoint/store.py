"""The checkpoint root: writing step directories, the ``latest.json`` pointer, pruning, candidates.

A chunk none of whose rows were written since the buffer saved the previous complete checkpoint
of ``D`` (the one ``latest.json`` names) is hardlinked from it (``os.link``) instead of written,
and its manifest entry carries the previous manifest's size and SHA-256 once the link is checked
to be the same inode. When linking fails (no previous checkpoint, another filesystem, a previous
manifest that does not list the chunk at the size on disk) the chunk is written: every step
directory is complete on its own, and deleting one never breaks another (docs/agents.md,
"Checkpoints").

A checkpoint is written into a hidden temporary directory, every file flushed and fsynced, then
renamed into place (``os.replace``: atomic on POSIX); ``latest.json`` is replaced the same way
last. A process killed mid-write leaves a ``.tmp-*`` directory that the next save removes and
``latest.json`` still names the previous complete checkpoint. Older checkpoints beyond
``checkpoint_keep`` are deleted after the pointer moved. A step directory already there when a
save reaches its step is kept only if it is the one the agent was loaded from or saved itself;
any other (one a fallback refused, or of an abandoned history) is moved aside as
``refused-step_*`` and written anew. A full disk or a folder that cannot be written is one
:class:`CheckpointError` line naming the folder, and the previous checkpoint stays intact.
"""
from __future__ import annotations

import errno
import json
import os
import shutil
import sys
from pathlib import Path
from typing import Any

from agents.common.checkpoint.format import (
    CHUNKED_FORMATS, FORMAT_VERSION, MANIFEST, POLICY_ONLY_STATE, CheckpointError, file_table, verify_checkpoint,
)
from musclebench import fileio


def write_step_directory(directory: Path, step: int, write, fields: dict[str, Any], keep: int,
                         own: set[Path] | frozenset[Path] = frozenset()) -> Path:
    """The steps of every checkpoint: ``write(tmp, linker)`` fills a temporary directory (replay
    buffers pass ``linker`` to :meth:`CompactReplayBuffer.save`), which is fsynced, given its
    manifest (``fields`` and the table of files; linked chunks carry their previous entries),
    renamed to ``step_<step>``; ``latest.json`` moves to it and all but the newest ``keep``
    step directories up to ``step`` are deleted (later ones, of an abandoned history, wait until
    the run reaches them). A step directory already there is kept as it is when it is one of
    ``own`` (resolved paths: the checkpoint the agent was loaded from, those it saved); any
    other is moved aside (:func:`_move_aside`) and written anew. Used by :func:`.sb3.save_checkpoint`
    and benchmarks/bench_checkpoint.py.

    Raises:
        CheckpointError: the folder cannot be written (read-only, full disk, no permission), in
            one line naming it; the temporary directory is removed and ``latest.json`` still
            names the previous checkpoint.
    """
    final = directory / f"step_{step:012d}"
    tmp = directory / f".tmp-{final.name}-{os.getpid()}"
    try:
        directory.mkdir(parents=True, exist_ok=True)
        if not os.access(directory, os.W_OK):
            raise OSError(errno.EACCES, "permission denied")  # before any file: named at once
        for stale in directory.glob(".tmp-*"):
            shutil.rmtree(stale, ignore_errors=True) if stale.is_dir() else stale.unlink(missing_ok=True)
        if final.exists() or final.is_symlink():
            if final.resolve() in own and (final / MANIFEST).is_file():
                _point_latest(directory, final, step)
                return final
            _move_aside(final)
        tmp.mkdir()
        linker = ChunkLinker(directory, tmp)
        write(tmp, linker)
        _fsync_tree(tmp)
        manifest = {
            "format": FORMAT_VERSION, **fields, "num_timesteps": step,
            "files": file_table(tmp, linker.linked),  # written last: a checkpoint without it is incomplete
        }
        with open(tmp / MANIFEST, "w") as handle:
            json.dump(manifest, handle, indent=1, sort_keys=True, default=str)
        _fsync_tree(tmp)
        os.replace(tmp, final)
        _point_latest(directory, final, step)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        if exc.errno in _CANNOT_WRITE:
            raise CheckpointError(_cannot_write(directory, step, exc)) from None
        raise
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    reached = [p for p in sorted(directory.glob("step_*")) if _step_of(p) is not None and _step_of(p) <= step]
    for old in reached[:-keep]:
        if old.name != final.name:
            shutil.rmtree(old, ignore_errors=True)
    return final


class ChunkLinker:
    """Hardlinks chunk files of the previous complete checkpoint into a new one.

    The previous checkpoint is the one ``latest.json`` names, if its manifest reads as this
    format's. A chunk is linked only when that manifest lists it at the size it has on disk; its
    SHA-256 is carried, not recomputed (reading it again is what the links save).
    """

    def __init__(self, directory: Path, tmp: Path):
        self.tmp, self.previous, self.files = tmp, None, {}
        self.linked: dict[str, tuple[Path, dict[str, Any]]] = {}
        try:
            named = json.loads((directory / "latest.json").read_text())["step_dir"]
            if not (isinstance(named, str) and named.startswith("step_") and "/" not in named):
                return
            manifest = json.loads((directory / named / MANIFEST).read_text())
        except (OSError, ValueError, KeyError, TypeError):
            return  # no previous checkpoint to link from: every chunk is written
        if isinstance(manifest, dict) and manifest.get("format") in CHUNKED_FORMATS \
                and isinstance(manifest.get("files"), dict):
            self.previous, self.files = directory / named, manifest["files"]

    def replay_dir(self, name: str) -> Path | None:
        return None if self.previous is None else self.previous / name

    def __call__(self, source: Path, dest: Path) -> bool:
        """Link ``dest`` to ``source``; False (and nothing at ``dest``) when that cannot be trusted."""
        name = source.relative_to(self.previous).as_posix()
        entry = self.files.get(name)
        if not (isinstance(entry, dict) and isinstance(entry.get("size"), int)
                and isinstance(entry.get("sha256"), str) and len(entry["sha256"]) == 64):
            return False
        try:
            before = source.stat()
            if before.st_size != entry["size"]:
                return False
            os.link(source, dest)
            after = dest.stat()
        except OSError:
            dest.unlink(missing_ok=True)
            return False
        if (after.st_ino, after.st_dev) != (before.st_ino, before.st_dev):
            dest.unlink()
            return False
        self.linked[dest.relative_to(self.tmp).as_posix()] = (source, entry)
        return True


def _fsync_tree(directory: Path) -> None:
    for path in directory.rglob("*"):
        if path.is_file():
            with open(path, "rb") as handle:
                os.fsync(handle.fileno())
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


_CANNOT_WRITE = {errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EFBIG}


def _cannot_write(directory: Path, step: int, exc: OSError) -> str:
    """One line: which folder, why (a full disk with what is free), what to do."""
    try:
        free = f"{shutil.disk_usage(directory if directory.exists() else directory.parent).free / 2**20:,.0f} MiB free"
    except OSError:
        free = "free space unknown"
    why = {errno.ENOSPC: f"the disk is full ({free})", errno.EDQUOT: f"the disk quota is used up ({free})",
           errno.EFBIG: "a file would exceed the file-size limit",
           errno.EROFS: "the folder is on a read-only file system"}.get(exc.errno, "the folder is not writable")
    return (f"cannot write the checkpoint of step {step} in {directory}: {why} ({exc.strerror or exc}); make room "
            "or choose a writable --out, then rerun with --resume (the previous checkpoint, if any, is intact)")


def _point_latest(directory: Path, final: Path, step: int) -> None:
    fileio.write_json_atomic(directory / "latest.json", {"step_dir": final.name, "num_timesteps": step},
                             indent=1, sort_keys=True)


def _step_of(path: Path) -> int | None:
    digits = path.name[len("step_"):]
    return int(digits) if path.name.startswith("step_") and digits.isdigit() else None


def _move_aside(final: Path) -> Path:
    """Rename a step directory this agent neither loaded nor saved to ``refused-<name>`` (``.2``,
    ``.3``, ... when taken), with one line on stderr; nothing in it is deleted or read."""
    aside = final.with_name(f"refused-{final.name}")
    n = 1
    while aside.exists() or aside.is_symlink():
        n += 1
        aside = final.with_name(f"refused-{final.name}.{n}")
    os.replace(final, aside)
    print(f"warning: checkpoint {final} is not one this run loaded or saved (a fallback refused it, or it is "
          f"of an abandoned history): moved aside to {aside.name} and written anew; delete it once inspected",
          file=sys.stderr)
    return aside


def prune_checkpoints(directory: Path, keep: int = 1) -> list[Path]:
    """Delete all but the ``keep`` newest step directories (never the one ``latest.json`` names).

    For a finished run, whose checkpoint is only needed to extend its budget later: a
    checkpoint holds the replay buffer (about 7 GB for Legs-Walk at 3e6 steps). Returns what
    was deleted.
    """
    directory = Path(directory)
    if keep < 1:
        raise ValueError(f"keep must be >= 1, got {keep}")
    pointer = directory / "latest.json"
    latest = json.loads(pointer.read_text()).get("step_dir") if pointer.is_file() else None
    removed = []
    for old in sorted(directory.glob("step_*"))[:-keep]:
        if old.name != latest:
            shutil.rmtree(old, ignore_errors=True)
            removed.append(old)
    return removed


REPLAY_PREFIX = "replay_"


def replay_files(manifest: dict[str, Any]) -> dict[str, Any]:
    """The manifest's entries of the replay buffers' files."""
    return {name: entry for name, entry in manifest["files"].items()
            if name.split("/", 1)[0].startswith(REPLAY_PREFIX)}


def replay_dropped(manifest: dict[str, Any]) -> dict[str, int]:
    """The ``replay_dropped`` field of the manifest once its replay files are gone: what it
    already records plus their number and bytes."""
    replay = replay_files(manifest)
    dropped = dict(manifest.get("replay_dropped") or {"files": 0, "bytes": 0})
    return {"files": int(dropped["files"]) + len(replay),
            "bytes": int(dropped["bytes"]) + sum(int(entry.get("size", 0)) for entry in replay.values())}


def drop_replay(step_dir: Path) -> int:
    """Delete the replay buffers of a finished run's checkpoint ``step_dir``, keep its policy.

    A reference run at the paper's budget keeps one checkpoint per seed whose replay buffer is
    gigabytes (about 7 GB for Legs-Walk at 3e6 steps); a published result plays its policy
    (``state.pt``) and never needs the buffer, which only extending the run's budget would. Its
    ``state.pt`` is verified first; the manifest is then rewritten (atomically) without the
    replay files and with ``replay_dropped`` (their number and bytes), and the ``replay_*``
    folders are deleted. A load for training refuses such a checkpoint in one line; a policy-only
    load reads it as before. Safe to repeat: a second call (or one after a crash between the
    manifest and the deletion) deletes what is left and changes nothing else. Returns the bytes
    freed by this call.

    Raises:
        CheckpointError: ``step_dir`` is not a checkpoint whose ``state.pt`` verifies.
    """
    step_dir = Path(step_dir)
    manifest = verify_checkpoint(step_dir, only=(POLICY_ONLY_STATE,))
    files = manifest["files"]
    replay = replay_files(manifest)
    if replay:
        manifest = {**manifest, "files": {n: e for n, e in files.items() if n not in replay},
                    "replay_dropped": replay_dropped(manifest)}
        fileio.write_text_atomic(step_dir / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True, default=str))
    freed = 0
    for folder in sorted(step_dir.glob(REPLAY_PREFIX + "*")):
        if folder.is_symlink() or not folder.is_dir():
            continue  # only the checkpoint's own folders; a link is left for verify_checkpoint to name
        for path in folder.rglob("*"):
            if path.is_file() and not path.is_symlink():
                stat = path.stat()
                freed += stat.st_size if stat.st_nlink == 1 else 0  # a hardlinked chunk frees nothing yet
        shutil.rmtree(folder)
    return freed


def checkpoint_candidates(directory: Path) -> list[Path]:
    """Step directories to try, best first: the one ``latest.json`` names, then the other kept
    ones from the newest. A step directory given directly is the only candidate."""
    directory = Path(directory)
    if directory.name.startswith("step_") or (directory / MANIFEST).is_file():
        return [directory]
    candidates = []
    pointer = directory / "latest.json"
    if pointer.is_file():
        try:
            named = json.loads(pointer.read_text())["step_dir"]
            if isinstance(named, str) and named.startswith("step_") and "/" not in named:
                candidates.append(directory / named)
        except (OSError, ValueError, KeyError, TypeError):
            pass  # a damaged pointer: the kept step directories still say what exists
    candidates += [p for p in sorted(directory.glob("step_*"), reverse=True) if p not in candidates and p.is_dir()]
    return candidates


def checkpoint_agent(directory: Path, *, policy_only: bool = False) -> str:
    """The agent name the newest verified checkpoint under ``directory`` records in its manifest
    (``policy_only``: verified as a policy-only load reads it, ``state.pt`` alone).

    Raises:
        CheckpointError: no candidate is complete and uncorrupted.
    """
    return str(newest_verified(directory, policy_only=policy_only)[1]["agent"])


def newest_verified(directory: Path, *, policy_only: bool = False) -> tuple[Path, dict[str, Any]]:
    """(step directory, manifest) of the first candidate under ``directory`` that verifies
    (``policy_only``: its ``state.pt`` alone).

    Raises:
        CheckpointError: no candidate is complete and uncorrupted, naming why for each.
    """
    directory = Path(directory)
    problems: list[str] = []
    for step_dir in checkpoint_candidates(directory):
        try:
            return step_dir, verify_checkpoint(step_dir, only=(POLICY_ONLY_STATE,) if policy_only else None)
        except CheckpointError as exc:
            problems.append(str(exc))
    raise CheckpointError(none_usable(directory, problems))


def none_usable(directory: Path, problems: list[str]) -> str:
    if not problems:
        return (f"no checkpoint in {directory}: neither latest.json nor any step_* directory exists; "
                "start the run again without --resume (or with a fresh --out)")
    return (f"no usable checkpoint in {directory}: " + "; ".join(problems)
            + ". Restore the files from a backup, or delete the run's folder and start it again")
