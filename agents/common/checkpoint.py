"""Checkpoints that survive being killed at any moment, and that are only data.

Layout of a checkpoint directory ``D``::

    D/latest.json                  {"step_dir": "step_000123456", "num_timesteps": 123456}
    D/step_000123456/state.pt      policy (actor, critics, target critics), optimizers, entropy
                                   coefficient, step/update counters, VecNormalize statistics,
                                   RNG states (python, numpy, torch, action-space sampler), extras
    D/step_000123456/replay_<m>/   the filled part of each replay buffer: every array as chunk
                                   files <array>.<k>.npy of a fixed number of rows, and
                                   replay.json (shapes, chunking, position, snapshot id)
    D/step_000123456/manifest.json agent name, env id, seed, resolved config, step counter, and
                                   the size and SHA-256 of every other file; written last

A chunk none of whose rows were written since the buffer saved the previous complete checkpoint
of ``D`` (the one ``latest.json`` names) is hardlinked from it (``os.link``) instead of written,
and its manifest entry carries the previous manifest's size and SHA-256 once the link is checked
to be the same inode. When linking fails (no previous checkpoint, another filesystem, a previous
manifest that does not list the chunk at the size on disk) the chunk is written: every step
directory is complete on its own, and deleting one never breaks another (docs/agents.md,
"Checkpoints"). Checkpoints of format 2 (one whole ``.npy`` per array) still load.

A checkpoint is written into a hidden temporary directory, every file flushed and fsynced, then
renamed into place (``os.replace``: atomic on POSIX); ``latest.json`` is replaced the same way
last. A process killed mid-write leaves a ``.tmp-*`` directory that the next save removes and
``latest.json`` still names the previous complete checkpoint. Older checkpoints beyond
``checkpoint_keep`` are deleted after the pointer moved. A step directory already there when a
save reaches its step is kept only if it is the one the agent was loaded from or saved itself;
any other (one a fallback refused, or of an abandoned history) is moved aside as
``refused-step_*`` and written anew. A full disk or a folder that cannot be written is one
:class:`CheckpointError` line naming the folder, and the previous checkpoint stays intact.

Loading trusts nothing of what it reads (see docs/trust.md): every file is checked against the
manifest's size and SHA-256 before it is opened, ``state.pt`` is read with
``torch.load(weights_only=True)`` (tensors and plain containers only: nothing is unpickled as
code; numpy arrays are stored as tensors of their bytes with dtype and shape), and the replay
arrays with ``numpy.load(allow_pickle=False)``. A corrupt or incomplete latest checkpoint is
reported and the previous kept one is used instead; when none is usable, the error lists why.

Resuming restores everything above; the envs themselves are reset (episodes in progress at the
checkpoint are restarted, with seeds derived from the seed and the step counter), since MuJoCo
state in worker processes is not part of a checkpoint.
"""
from __future__ import annotations

import errno
import io
import json
import os
import pickle
import random
import shutil
import sys
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from agents.common.replay import ReplayFormatError
from musclebench import fileio
from musclebench.assets import sha256_file


# 2: manifest lists every file's SHA-256; state.pt holds tensors and plain data only.
# 3: replay arrays as chunk files, unchanged chunks hardlinked from the previous checkpoint.
FORMAT_VERSION = 3
READABLE_FORMATS = (2, 3)
MANIFEST = "manifest.json"


class CheckpointError(RuntimeError):
    """A checkpoint is missing, incomplete, corrupt, or holds something other than data."""


# ------------------------------------------------------------------------- plain data only

_NDARRAY = "__ndarray__"
_PLAIN = (bool, int, float, str, type(None))


class WrongAgentError(CheckpointError):
    """The checkpoint is sound but of another agent than the class asked to load it."""


def _encode(value: Any, where: str = "state") -> Any:
    """``value`` with every numpy array as ``{__ndarray__: bytes tensor, dtype, shape}`` and every
    numpy scalar as a Python number, so that ``torch.load(weights_only=True)`` reads it back."""
    if isinstance(value, np.generic):  # before the plain types: np.float64 is a float subclass
        return value.item()
    if isinstance(value, th.Tensor) or isinstance(value, _PLAIN):
        return value
    if isinstance(value, np.ndarray):
        if value.dtype.hasobject:
            raise TypeError(f"{where}: a numpy array of objects cannot go into a checkpoint")
        data = np.ascontiguousarray(value)
        return {_NDARRAY: th.from_numpy(data.view(np.uint8).reshape(-1).copy()),
                "dtype": data.dtype.str, "shape": list(data.shape)}
    if isinstance(value, dict):
        return {key: _encode(item, f"{where}.{key}") for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        items = [_encode(item, f"{where}[{i}]") for i, item in enumerate(value)]
        return items if isinstance(value, list) else tuple(items)
    raise TypeError(f"{where}: a {type(value).__name__} cannot go into a checkpoint (tensors, numpy arrays "
                    "and plain data only)")


def _decode(value: Any) -> Any:
    if isinstance(value, dict):
        if _NDARRAY in value:
            dtype = np.dtype(str(value["dtype"]))
            if dtype.hasobject:
                raise CheckpointError("a stored array claims an object dtype")
            raw = value[_NDARRAY].numpy().tobytes()
            return np.frombuffer(raw, dtype=dtype).reshape([int(n) for n in value["shape"]]).copy()
        return {key: _decode(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_decode(item) for item in value]
    if isinstance(value, tuple):
        return tuple(_decode(item) for item in value)
    return value


def _file_table(step_dir: Path, linked: dict[str, tuple[Path, dict[str, Any]]] | None = None) -> dict[str, dict[str, Any]]:
    """Size and SHA-256 of every file under ``step_dir``. A file of ``linked`` (its name: the
    file it was hardlinked from and that file's manifest entry) takes the entry without being
    read when it is the same inode at the entry's size; any other file is hashed."""
    linked = linked or {}
    table = {}
    for path in sorted(step_dir.rglob("*")):
        if not path.is_file() or path.name == MANIFEST:
            continue
        name = path.relative_to(step_dir).as_posix()
        stat = path.stat()
        if name in linked:
            source, entry = linked[name]
            try:
                before = source.stat()
            except OSError:
                before = None
            if before is not None and (before.st_ino, before.st_dev) == (stat.st_ino, stat.st_dev) \
                    and stat.st_size == entry["size"]:
                table[name] = {"size": entry["size"], "sha256": entry["sha256"]}
                continue
        table[name] = {"size": stat.st_size, "sha256": sha256_file(path)}
    return table


class _ChunkLinker:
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
        if isinstance(manifest, dict) and manifest.get("format") == FORMAT_VERSION \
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


def _model_state(model, vec_normalize) -> dict[str, Any]:
    state = {
        "policy": model.policy.state_dict(),
        "actor_optimizer": model.actor.optimizer.state_dict(),
        "critic_optimizer": model.critic.optimizer.state_dict(),
        "num_timesteps": int(model.num_timesteps),
        "n_updates": int(model._n_updates),
        "episode_num": int(model._episode_num),
        "vecnormalize": {
            "obs_mean": vec_normalize.obs_rms.mean, "obs_var": vec_normalize.obs_rms.var,
            "obs_count": vec_normalize.obs_rms.count,
            "ret_mean": vec_normalize.ret_rms.mean, "ret_var": vec_normalize.ret_rms.var,
            "ret_count": vec_normalize.ret_rms.count,
        },
    }
    if getattr(model, "log_ent_coef", None) is not None:
        state["log_ent_coef"] = model.log_ent_coef.detach().clone()
        state["ent_coef_optimizer"] = model.ent_coef_optimizer.state_dict()
    return state


def _restore_model_state(model, vec_normalize, state: dict[str, Any]) -> None:
    model.policy.load_state_dict(state["policy"])
    model.actor.optimizer.load_state_dict(state["actor_optimizer"])
    model.critic.optimizer.load_state_dict(state["critic_optimizer"])
    model.num_timesteps = state["num_timesteps"]
    model._n_updates = state["n_updates"]
    model._episode_num = state["episode_num"]
    if "log_ent_coef" in state:
        with th.no_grad():
            model.log_ent_coef.copy_(state["log_ent_coef"])
        model.ent_coef_optimizer.load_state_dict(state["ent_coef_optimizer"])
    stats = state["vecnormalize"]
    vec_normalize.obs_rms.mean, vec_normalize.obs_rms.var = stats["obs_mean"], stats["obs_var"]
    vec_normalize.obs_rms.count = stats["obs_count"]
    vec_normalize.ret_rms.mean, vec_normalize.ret_rms.var = stats["ret_mean"], stats["ret_var"]
    vec_normalize.ret_rms.count = stats["ret_count"]
    # The next learn() resets the envs (SB3 resets when _last_obs is None), with fresh seeds.
    model._last_obs = None
    model._last_original_obs = None


def save_checkpoint(agent, directory: Path) -> Path:
    """Write a complete checkpoint of ``agent`` under ``directory``; returns the step directory."""
    agent.flush_updates()  # updates queued by ``overlap`` belong to the state being saved
    models = agent._models()

    def write(tmp: Path, linker: _ChunkLinker) -> None:
        state = {
            "format": FORMAT_VERSION,
            "models": {name: _model_state(model, vecnorm) for name, model, vecnorm in models},
            "rng": rng_states(models[0][1]),
            "extra": agent._extra_state(),
        }
        buffer = io.BytesIO()  # serialized first: a full disk is then an OSError naming ENOSPC
        th.save(_encode(state), buffer)
        with open(tmp / "state.pt", "wb") as handle:
            handle.write(buffer.getbuffer())
        for name, model, _ in models:
            model.replay_buffer.save(tmp / f"replay_{name}", previous=linker.replay_dir(f"replay_{name}"),
                                     link=linker)

    fields = {
        "agent": agent.name, "env_id": agent.env_id, "seed": agent.seed,
        "config": agent.config.as_dict(), "config_hash": agent.config_hash,
        "models": [name for name, _, _ in models],
        "log_dir": None if agent.log_dir is None else str(agent.log_dir),
    }
    own = getattr(agent, "_checkpoints_of_its_own", None)
    if own is None:
        own = agent._checkpoints_of_its_own = set()
    final = write_step_directory(Path(directory), agent.num_timesteps, write, fields,
                                 keep=max(int(agent.config.checkpoint_keep), 1), own=own)
    own.add(final.resolve())
    return final


def write_step_directory(directory: Path, step: int, write, fields: dict[str, Any], keep: int,
                         own: set[Path] | frozenset[Path] = frozenset()) -> Path:
    """The steps of every checkpoint: ``write(tmp, linker)`` fills a temporary directory (replay
    buffers pass ``linker`` to :meth:`CompactReplayBuffer.save`), which is fsynced, given its
    manifest (``fields`` and the table of files; linked chunks carry their previous entries),
    renamed to ``step_<step>``; ``latest.json`` moves to it and all but the newest ``keep``
    step directories up to ``step`` are deleted (later ones, of an abandoned history, wait until
    the run reaches them). A step directory already there is kept as it is when it is one of
    ``own`` (resolved paths: the checkpoint the agent was loaded from, those it saved); any
    other is moved aside (:func:`_move_aside`) and written anew. Used by :func:`save_checkpoint`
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
        linker = _ChunkLinker(directory, tmp)
        write(tmp, linker)
        _fsync_tree(tmp)
        manifest = {
            "format": FORMAT_VERSION, **fields, "num_timesteps": step,
            "files": _file_table(tmp, linker.linked),  # written last: a checkpoint without it is incomplete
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


def resolve_checkpoint(directory: Path) -> Path:
    """The step directory for ``directory`` (a checkpoint root with latest.json, or a step
    directory): the newest candidate whose files match its manifest."""
    candidates = checkpoint_candidates(Path(directory))
    problems = []
    for step_dir in candidates:
        try:
            verify_checkpoint(step_dir)
            return step_dir
        except CheckpointError as exc:
            problems.append(str(exc))
    raise CheckpointError(_none_usable(Path(directory), problems))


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


def _none_usable(directory: Path, problems: list[str]) -> str:
    if not problems:
        return (f"no checkpoint in {directory}: neither latest.json nor any step_* directory exists; "
                "start the run again without --resume (or with a fresh --out)")
    return (f"no usable checkpoint in {directory}: " + "; ".join(problems)
            + ". Restore the files from a backup, or delete the run's folder and start it again")


POLICY_ONLY_STATE = "state.pt"  # the one file a policy-only load reads


def verify_checkpoint(step_dir: Path, only: tuple[str, ...] | None = None) -> dict[str, Any]:
    """The manifest of ``step_dir`` after checking every file it lists (size and SHA-256) and
    that no file is missing from it.

    ``only``: check just these listed files (a policy-only load reads ``state.pt`` alone; the
    replay arrays, gigabytes at the paper's budgets, are neither hashed nor read).

    Raises:
        CheckpointError: naming the file and what is wrong with it.
    """
    manifest_path = step_dir / MANIFEST
    if not step_dir.is_dir():
        raise CheckpointError(f"{step_dir} is missing")
    try:
        manifest = json.loads(manifest_path.read_text())
    except FileNotFoundError:
        raise CheckpointError(f"{step_dir} is incomplete: it has no {MANIFEST} (written last)") from None
    except (OSError, ValueError) as exc:
        raise CheckpointError(f"{manifest_path} is unreadable: {exc}") from None
    if not isinstance(manifest, dict) or manifest.get("format") not in READABLE_FORMATS:
        found = manifest.get("format") if isinstance(manifest, dict) else None
        raise CheckpointError(f"{step_dir} has checkpoint format {found!r}, not one of {READABLE_FORMATS} (a "
                              "checkpoint from before verified checkpoints cannot be loaded safely; start the run "
                              "again)")
    files = manifest.get("files")
    if not isinstance(files, dict) or "state.pt" not in files:
        raise CheckpointError(f"{manifest_path} lists no files")
    for name, expected in files.items():
        path = step_dir / name
        if ".." in Path(name).parts or Path(name).is_absolute():
            raise CheckpointError(f"{manifest_path} names a file outside the checkpoint: {name!r}")
        if only is not None and name not in only:
            continue
        if not path.is_file():
            raise CheckpointError(f"{path} is missing")
        size = path.stat().st_size
        if size != expected.get("size"):
            raise CheckpointError(f"{path} has {size} bytes, the manifest says {expected.get('size')} (truncated "
                                  "or changed)")
        digest = sha256_file(path)
        if digest != expected.get("sha256"):
            shared = (" (a chunk hardlinked from or into another checkpoint: that one holds the same damage)"
                      if path.stat().st_nlink > 1 else "")
            raise CheckpointError(f"{path} is corrupt: sha256 {digest}, the manifest says "
                                  f"{expected.get('sha256')}{shared}")
    unlisted = sorted(set(_listed_files(step_dir)) - set(files)) if only is None else []
    if unlisted:
        raise CheckpointError(f"{step_dir} holds files its manifest does not list: {', '.join(unlisted[:5])}")
    return manifest


def _listed_files(step_dir: Path) -> list[str]:
    return [p.relative_to(step_dir).as_posix() for p in step_dir.rglob("*") if p.is_file() and p.name != MANIFEST]


def _read_state(step_dir: Path) -> dict[str, Any]:
    path = step_dir / "state.pt"
    try:
        state = th.load(path, weights_only=True, map_location="cpu")
    except pickle.UnpicklingError as exc:
        lines = [line.strip() for line in str(exc).splitlines() if "WeightsUnpickler error" in line]
        detail = lines[0].replace("WeightsUnpickler error: ", "").split(". Please use")[0] if lines else type(exc).__name__
        raise CheckpointError(f"{path} holds objects other than tensors and plain data; refused without running "
                              f"anything ({detail[:200]})") from None
    except Exception as exc:  # noqa: BLE001 - whatever a crafted file makes the reader raise is a refusal
        raise CheckpointError(f"{path} cannot be read: {type(exc).__name__}: {_one_line(exc)}") from None
    if not isinstance(state, dict) or state.get("format") not in READABLE_FORMATS:
        raise CheckpointError(f"{path} is not a checkpoint state of format {' or '.join(map(str, READABLE_FORMATS))}")
    try:
        return _decode(state)
    except CheckpointError as exc:
        raise CheckpointError(f"{path}: {exc}") from None
    except Exception as exc:  # noqa: BLE001 - an array whose dtype or shape does not fit its bytes
        raise CheckpointError(f"{path} holds an array that cannot be decoded: {type(exc).__name__}: "
                              f"{_one_line(exc)}") from None


def _one_line(exc: BaseException, limit: int = 200) -> str:
    return " ".join(str(exc).split())[:limit]


def load_checkpoint(directory: Path, agent_class: type, *, policy_only: bool = False, **agent_kwargs):
    """Rebuild an ``agent_class`` agent from a checkpoint and restore its state; training continues with ``learn``.

    ``directory``: a checkpoint root (the newest verified step directory is used, with a message
    on stderr when that is not the one ``latest.json`` names) or one step directory. The
    checkpoint must be of ``agent_class`` (its manifest names the agent); the class to use for
    any checkpoint is ``agents.registry.load_agent``'s business, not this module's.

    ``policy_only``: the agent to *play* the saved policy (``predict``), not to train on: one env
    in this process, an empty one-transition replay buffer, and of the files only ``state.pt``
    verified and read (:func:`policy_config`). Its ``predict`` gives the full load's actions;
    ``learn`` and ``save_checkpoint`` refuse. Loading the final checkpoint of a 3e6-step
    Legs-Walk run this way needs no 7 GB buffer and no 80 envs (a video, a reward breakdown,
    beside a training run).

    Raises:
        CheckpointError: no candidate is complete, uncorrupted and plain data, or the checkpoint
            is of another agent.
    """
    directory = Path(directory)
    problems: list[str] = []
    for step_dir in checkpoint_candidates(directory):
        try:
            agent = _load_step(step_dir, agent_class, agent_kwargs, policy_only)
        except CheckpointError as exc:
            if isinstance(exc, WrongAgentError):
                raise
            problems.append(str(exc))
            print(f"warning: checkpoint {step_dir} is not usable: {exc}", file=sys.stderr)
            continue
        if problems:
            print(f"warning: resuming from the previous checkpoint {step_dir} (step {agent.num_timesteps}) "
                  f"instead", file=sys.stderr)
        return agent
    raise CheckpointError(_none_usable(directory, problems))


def checkpoint_agent(directory: Path, *, policy_only: bool = False) -> str:
    """The agent name the newest verified checkpoint under ``directory`` records in its manifest
    (``policy_only``: verified as a policy-only load reads it, ``state.pt`` alone).

    Raises:
        CheckpointError: no candidate is complete and uncorrupted.
    """
    directory = Path(directory)
    problems: list[str] = []
    for step_dir in checkpoint_candidates(directory):
        try:
            return str(verify_checkpoint(step_dir, only=(POLICY_ONLY_STATE,) if policy_only else None)["agent"])
        except CheckpointError as exc:
            problems.append(str(exc))
    raise CheckpointError(_none_usable(directory, problems))


def policy_config(config: dict[str, Any]) -> dict[str, Any]:
    """A checkpoint's config for playing its policy: one env in this process, a one-transition
    replay buffer. Nothing here shapes the networks, the observation normalization or an
    action: those come from the checkpoint unchanged."""
    return {**config, "n_envs": 1, "n_workers": 0, "buffer_size": 1}


def _load_step(step_dir: Path, agent_class: type, agent_kwargs: dict[str, Any], policy_only: bool = False):
    manifest = verify_checkpoint(step_dir, only=(POLICY_ONLY_STATE,) if policy_only else None)
    if manifest["agent"] != agent_class.name:
        raise WrongAgentError(f"checkpoint {step_dir} holds a {manifest['agent']!r} agent, not {agent_class.name!r}: "
                              f"load it with agents.registry.load_agent, or the {manifest['agent']!r} agent's "
                              "load_checkpoint")
    state = _read_state(step_dir)
    if state["format"] != manifest["format"]:
        raise CheckpointError(f"{step_dir / 'state.pt'} has format {state['format']}, its manifest says "
                              f"{manifest['format']}")
    layout = "whole" if manifest["format"] == 2 else "chunks"
    try:
        if policy_only:
            manifest = {**manifest, "config": policy_config(manifest["config"])}
        agent = agent_class._for_restore(manifest, state["extra"], **agent_kwargs)
    except _DOES_NOT_FIT as exc:
        raise CheckpointError(f"{step_dir} does not fit the {manifest.get('agent')} agent it names: "
                              f"{type(exc).__name__}: {_one_line(exc)}") from None
    try:
        for name, model, vecnorm in agent._models():
            _restore_model_state(model, vecnorm, state["models"][name])
            if not policy_only:
                model.replay_buffer.load(step_dir / f"replay_{name}", layout=layout)
            vecnorm.seed(agent.seed + agent.num_timesteps)
        if policy_only:
            agent._restore_policy_state(state["extra"])
            agent.policy_only = True
        else:
            restore_rng_states(agent._models()[0][1], state["rng"])
            agent._restore_extra_state(state["extra"])
    except ReplayFormatError as exc:
        agent.close()
        raise CheckpointError(str(exc)) from None
    except _DOES_NOT_FIT as exc:
        agent.close()
        raise CheckpointError(f"{step_dir} does not fit the {manifest['agent']} agent it names: "
                              f"{type(exc).__name__}: {_one_line(exc)}") from None
    agent._last_checkpoint_step = agent.num_timesteps
    agent._checkpoints_of_its_own = {step_dir.resolve()}  # a later save at this step keeps it
    return agent


# What restoring a verified but re-signed state of the wrong shapes or types raises.
_DOES_NOT_FIT = (KeyError, ValueError, RuntimeError, TypeError, AttributeError, IndexError, OverflowError)


class PeriodicCheckpoint(BaseCallback):
    """Save every ``interval`` environment steps, at the start of a rollout.

    At that point the step counter, the replay buffer, the last observation and the number of
    gradient updates agree (the previous step's training has run), so a resumed run repeats no
    update and skips none.
    """

    def __init__(self, agent, directory: Path, interval: int):
        super().__init__()
        self.agent, self.directory, self.interval = agent, Path(directory), int(interval)

    def _on_rollout_start(self) -> None:
        step = self.agent.num_timesteps
        if step - self.agent._last_checkpoint_step >= self.interval:
            save_checkpoint(self.agent, self.directory)
            self.agent._last_checkpoint_step = step

    def _on_step(self) -> bool:
        return True


def rng_states(model) -> dict[str, Any]:
    return {
        "python": random.getstate(),
        "numpy": np.random.get_state(),
        "torch": th.get_rng_state(),
        "action_space": model.action_space.np_random.bit_generator.state,
    }


def restore_rng_states(model, states: dict[str, Any]) -> None:
    random.setstate(states["python"])
    np.random.set_state(states["numpy"])
    th.set_rng_state(states["torch"])
    model.action_space.np_random.bit_generator.state = states["action_space"]
