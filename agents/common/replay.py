"""A replay buffer that stores each observation once, in float32, and still bootstraps through time limits.

SB3's ``ReplayBuffer(optimize_memory_usage=True)`` keeps one observation array and reads the next
observation of transition ``t`` from slot ``t + 1``. With vectorized envs that auto-reset, slot
``t + 1`` of an env whose episode ended holds the first observation of the *next* episode, not
the terminal one. For a termination that is harmless (the target is masked by ``done``); for a
time-limit truncation the target must bootstrap from the true final observation, which is why
SB3 refuses ``handle_timeout_termination=True`` together with the optimization.

:class:`CompactReplayBuffer` lifts that restriction: truncated transitions (at most one per
episode) put their final observation in a small side store, and sampling substitutes it.
The side store is per env and sized ``ceil(buffer_size / min_episode_steps) + 2`` slots, which
is enough because an env can truncate at most once every ``min_episode_steps`` steps (the time
limit). An owner table checks every lookup, so a too-small side store fails loudly instead of
returning a wrong observation.
"""
from __future__ import annotations

import json
import secrets
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch as th
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.type_aliases import ReplayBufferSamples

CHUNK_BYTES = 32 * 2**20
"""The size a chunk file of the observations (and of the side store) is cut to: 32 MiB.

A checkpoint writes only the chunks whose rows changed since the previous one and hardlinks the
others (docs/agents.md, "Checkpoints"). At Legs-Walk's sizes (80 envs x 488 float32 per row,
156 KB) that is 214 rows per chunk, 176 chunks per array at 3e6 steps, and one harness
interval of 1e5 env steps (1,250 rows) dirties 6 to 8 of them: a few hundred MiB written
instead of the whole buffer. Smaller chunks would mean thousands of files (each one opened,
fsynced and listed in the manifest) for little less writing; larger ones would rewrite more
unchanged rows at each end of the dirty region. Every array of a buffer's rows is cut at the
same rows, so one set of dirty chunk numbers serves them all."""
LAYOUT_FILE = "replay.json"
LAYOUT_VERSION = 1


class ReplayFormatError(ValueError):
    """A stored replay buffer does not fit this buffer (missing chunk, wrong shape or dtype,
    chunk count mismatch): one line naming the file and the problem."""


class CompactReplayBuffer(ReplayBuffer):
    """Float32 observations stored once; exact next observations for truncated transitions.

    ``min_episode_steps`` is the shortest number of steps after which the env can be truncated
    (its time limit); it sizes the side store of final observations. ``chunk_bytes`` (default
    :data:`CHUNK_BYTES`) sets the rows per chunk file of :meth:`save`.

    ``add`` records which chunks it writes (a set of chunk numbers, so a ring buffer that wraps
    marks the chunks it overwrites); :meth:`save` hardlinks the others from the directory of the
    previous save. ``add`` is the only writer of the arrays: code that writes them otherwise must
    call :meth:`reset` or set ``_snapshot = None``, so that the next save writes every chunk.
    """

    def __init__(
        self,
        buffer_size: int,
        observation_space,
        action_space,
        device="auto",
        n_envs: int = 1,
        optimize_memory_usage: bool = True,
        handle_timeout_termination: bool = True,
        min_episode_steps: int = 1,
        chunk_bytes: int | None = None,
    ):
        if not optimize_memory_usage or not handle_timeout_termination:
            raise ValueError(
                "CompactReplayBuffer always stores observations once and handles time limits; "
                "use SB3's ReplayBuffer for other combinations"
            )
        if min_episode_steps < 1:
            raise ValueError(f"min_episode_steps must be >= 1, got {min_episode_steps}")
        super().__init__(
            buffer_size, observation_space, action_space, device, n_envs=n_envs,
            optimize_memory_usage=True, handle_timeout_termination=False,
        )
        self.handle_timeout_termination = True
        if self.observations.dtype == np.float64:  # halve memory; the networks compute in float32
            self.observations = np.zeros(self.observations.shape, dtype=np.float32)
        self.final_capacity = -(-self.buffer_size // min_episode_steps) + 2
        self.final_observations = np.zeros(
            (self.n_envs, self.final_capacity, *self.obs_shape), dtype=self.observations.dtype
        )
        # Which buffer slot owns each side-store entry (-1: none), and where each slot's final obs is.
        self.final_owner = np.full((self.n_envs, self.final_capacity), -1, dtype=np.int64)
        self.final_slot = np.full((self.buffer_size, self.n_envs), -1, dtype=np.int32)
        self.final_cursor = np.zeros(self.n_envs, dtype=np.int64)
        chunk_bytes = int(CHUNK_BYTES if chunk_bytes is None else chunk_bytes)
        self.chunk_rows = max(1, chunk_bytes // max(1, self.observations[0].nbytes))
        self.final_chunk_rows = max(1, chunk_bytes // max(1, self.final_observations[:, 0].nbytes))
        # Chunk numbers written since the last save or load, and that save's snapshot id (None:
        # nothing on disk holds this buffer's rows, the next save writes every chunk).
        self._dirty_rows: set[int] = set()
        self._dirty_final: set[int] = set()
        self._snapshot: str | None = None

    def add(self, obs, next_obs, action, reward, done, infos: list[dict[str, Any]]) -> None:
        pos = self.pos
        self.final_slot[pos] = -1
        super().add(obs, next_obs, action, reward, done, infos)
        # rows pos and pos + 1 (the next observation) were written, pos + 1 maybe after a wrap
        self._dirty_rows.add(pos // self.chunk_rows)
        self._dirty_rows.add((pos + 1) % self.buffer_size // self.chunk_rows)
        for env_index, info in enumerate(infos):
            truncated = bool(info.get("TimeLimit.truncated", False))
            self.timeouts[pos, env_index] = truncated
            if truncated:
                cursor = int(self.final_cursor[env_index])
                self.final_observations[env_index, cursor] = next_obs[env_index]
                self.final_owner[env_index, cursor] = pos
                self.final_slot[pos, env_index] = cursor
                self.final_cursor[env_index] = (cursor + 1) % self.final_capacity
                self._dirty_final.add(cursor // self.final_chunk_rows)

    def _restore_final_observations(self, next_obs: np.ndarray, rows: np.ndarray, env_indices: np.ndarray) -> None:
        """``next_obs[i]`` = the true final observation where transition (rows[i], env_indices[i])
        was truncated (the side store), in place."""
        truncated = np.flatnonzero(self.timeouts[rows, env_indices])
        if truncated.size:
            rows, envs = rows[truncated], env_indices[truncated]
            slots = self.final_slot[rows, envs]
            if np.any(slots < 0) or np.any(self.final_owner[envs, slots] != rows):
                raise RuntimeError(
                    f"{type(self).__name__}: a truncated transition lost its final observation; "
                    "min_episode_steps is larger than the env's shortest truncated episode"
                )
            next_obs[truncated] = self.final_observations[envs, slots]

    def _get_samples(self, batch_inds: np.ndarray, env=None) -> ReplayBufferSamples:
        env_indices = np.random.randint(0, high=self.n_envs, size=(len(batch_inds),))
        next_obs = self.observations[(batch_inds + 1) % self.buffer_size, env_indices]
        self._restore_final_observations(next_obs, batch_inds, env_indices)
        data = (
            self._normalize_obs(self.observations[batch_inds, env_indices], env),
            self.actions[batch_inds, env_indices],
            self._normalize_obs(next_obs, env),
            (self.dones[batch_inds, env_indices] * (1 - self.timeouts[batch_inds, env_indices])).reshape(-1, 1),
            self._normalize_reward(self.rewards[batch_inds, env_indices].reshape(-1, 1), env),
        )
        return ReplayBufferSamples(*tuple(map(self.to_torch, data)))

    def _draw_rows(self, batch_size: int) -> np.ndarray:
        """SB3's ``ReplayBuffer.sample`` draw of rows with ``optimize_memory_usage`` (never slot ``pos``)."""
        if self.full:
            return (np.random.randint(1, self.buffer_size, size=batch_size) + self.pos) % self.buffer_size
        return np.random.randint(0, self.pos, size=batch_size)

    def sample_steps(self, batch_size: int, steps: int, env=None) -> list[tuple]:
        """``steps`` batches as float32 tensors ``(observations, actions, next_observations, dones,
        rewards, None)``, the transitions SB3's ``steps`` calls of ``sample(batch_size, env)`` draw.

        The random draws are those calls' (rows, then envs, per batch, from numpy's global
        generator); the rows of all batches are gathered at once, and ``env``'s observation
        normalization is applied in float32 with a mean and inverse standard deviation computed
        once (SB3 normalizes each batch in float64 on a deep copy: the results differ by float32
        rounding). Rewards are normalized likewise where ``env`` normalizes them.
        """
        draws = []
        for _ in range(steps):
            rows = self._draw_rows(batch_size)
            draws.append((rows, np.random.randint(0, high=self.n_envs, size=(batch_size,))))
        rows = np.concatenate([r for r, _ in draws])
        envs = np.concatenate([e for _, e in draws])
        observations = self.observations[rows, envs]
        next_observations = self.observations[(rows + 1) % self.buffer_size, envs]
        self._restore_final_observations(next_observations, rows, envs)
        observations, next_observations = th.from_numpy(observations), th.from_numpy(next_observations)
        if observations.dtype != th.float32:
            observations, next_observations = observations.float(), next_observations.float()
        if env is not None and env.norm_obs:
            rms = env.obs_rms
            mean = th.from_numpy(np.asarray(rms.mean, dtype=np.float32))
            inverse_sd = th.from_numpy((1.0 / np.sqrt(rms.var + env.epsilon)).astype(np.float32))
            for obs in (observations, next_observations):
                obs.sub_(mean).mul_(inverse_sd).clamp_(-env.clip_obs, env.clip_obs)
        actions = th.from_numpy(self.actions[rows, envs]).float()
        dones = th.from_numpy((self.dones[rows, envs] * (1 - self.timeouts[rows, envs])).astype(np.float32))
        rewards = self.rewards[rows, envs].astype(np.float32)
        if env is not None and env.norm_reward:
            scale = np.float32(1.0 / np.sqrt(env.ret_rms.var + env.epsilon))
            rewards = np.clip(rewards * scale, -env.clip_reward, env.clip_reward).astype(np.float32)
        rewards = th.from_numpy(rewards)
        return [(observations[k * batch_size:(k + 1) * batch_size], actions[k * batch_size:(k + 1) * batch_size],
                 next_observations[k * batch_size:(k + 1) * batch_size],
                 dones[k * batch_size:(k + 1) * batch_size].reshape(-1, 1),
                 rewards[k * batch_size:(k + 1) * batch_size].reshape(-1, 1), None) for k in range(steps)]

    # ------------------------------------------------------------------ persistence
    # Every stored array, and how it is cut into chunk files (docs/agents.md, "Checkpoints"):
    # "rows" along axis 0, the buffer slot that ``add`` writes; "final" along axis 1, the side
    # store's cursor; "whole" is one small file, written at every save.
    _GROUPS = {"observations": "rows", "actions": "rows", "rewards": "rows", "dones": "rows", "timeouts": "rows",
               "final_slot": "rows", "final_observations": "final", "final_owner": "final",
               "final_cursor": "whole"}
    _ARRAYS = tuple(_GROUPS)

    def nbytes(self) -> int:
        """Bytes held by the stored arrays (what a full buffer occupies in memory)."""
        return int(sum(getattr(self, name).nbytes for name in self._ARRAYS))

    def reset(self) -> None:
        super().reset()
        self._snapshot = None  # the next save writes every chunk

    def _chunking(self, group: str, array: np.ndarray) -> tuple[int, int, int]:
        """(axis, rows per chunk, stored extent along that axis) of an array of ``group``."""
        if group == "rows":
            filled = self.buffer_size if self.full else self.pos
            # slot pos holds the next observation of the last transition: keep it too
            return 0, self.chunk_rows, min(filled + 1, self.buffer_size)
        if group == "final":
            return 1, self.final_chunk_rows, self.final_capacity
        return 0, max(1, array.shape[0]), array.shape[0]

    def _reusable(self, previous: Path | None) -> dict[str, int]:
        """For each array whose chunks in ``previous`` are this buffer's at its last save (same
        snapshot, dtype, chunking and row shape): its stored extent there. Empty otherwise."""
        if previous is None or self._snapshot is None:
            return {}
        try:
            layout = json.loads((previous / LAYOUT_FILE).read_text())
        except (OSError, ValueError):
            return {}
        if not isinstance(layout, dict) or layout.get("snapshot") != self._snapshot:
            return {}
        stored = layout.get("arrays")
        reusable = {}
        for name, group in self._GROUPS.items():
            entry = stored.get(name) if isinstance(stored, dict) else None
            array = getattr(self, name)
            axis, rows, _ = self._chunking(group, array)
            if group == "whole" or not isinstance(entry, dict) or not isinstance(entry.get("shape"), list):
                continue
            shape = list(array.shape)
            extent = entry["shape"][axis] if len(entry["shape"]) == len(shape) else None
            shape[axis] = extent
            if (entry.get("dtype") == array.dtype.str and entry.get("axis") == axis and entry.get("chunk_rows") == rows
                    and isinstance(extent, int) and entry["shape"] == shape):
                reusable[name] = extent
        return reusable

    def save(self, directory: Path, previous: Path | None = None,
             link: Callable[[Path, Path], bool] | None = None) -> None:
        """Write every array as chunk files ``<name>.<k>.npy`` and the layout ``replay.json`` into ``directory``.

        ``previous``: the directory of an earlier save; a chunk none of whose rows were written
        since this buffer saved ``previous`` (and which holds as many rows there) is passed to
        ``link(previous / file, directory / file)`` instead of being written, and written when
        that returns False. Slices of the live arrays are written; nothing is copied whole.
        """
        directory.mkdir(parents=True, exist_ok=True)
        reusable = self._reusable(previous) if link is not None else {}
        # SB3's learn(reset_num_timesteps=True) marks the newest transition done outside add:
        # its chunk is always written
        self._dirty_rows.add((self.pos - 1) % self.buffer_size // self.chunk_rows)
        arrays = {}
        for name, group in self._GROUPS.items():
            array = getattr(self, name)
            axis, rows, extent = self._chunking(group, array)
            dirty = self._dirty_rows if group == "rows" else self._dirty_final
            before = reusable.get(name)
            count = -(-extent // rows)
            for k in range(count):
                start, stop = k * rows, min((k + 1) * rows, extent)
                file = f"{name}.{k:05d}.npy"
                if (before is not None and k not in dirty and min((k + 1) * rows, before) == stop
                        and link(previous / file, directory / file)):
                    continue
                with open(directory / file, "wb") as handle:
                    np.save(handle, array[start:stop] if axis == 0 else array[:, start:stop], allow_pickle=False)
            shape = list(array.shape)
            shape[axis] = extent
            arrays[name] = {"dtype": array.dtype.str, "shape": shape, "axis": axis, "chunk_rows": rows,
                            "chunks": count}
        snapshot = secrets.token_hex(16)  # os entropy: no RNG of the run is touched
        layout = {"layout": "chunks", "version": LAYOUT_VERSION, "snapshot": snapshot, "pos": int(self.pos),
                  "full": bool(self.full), "arrays": arrays}
        with open(directory / LAYOUT_FILE, "w") as handle:
            json.dump(layout, handle, indent=1, sort_keys=True)
        self._snapshot = snapshot
        self._dirty_rows.clear()
        self._dirty_final.clear()

    def load(self, directory: Path, layout: str | None = None) -> None:
        """Fill this (freshly allocated, same-shaped) buffer from :meth:`save` output (``layout``
        "chunks") or from the whole-file layout of checkpoint format 2 ("whole"); None: the
        layout the directory holds.

        Raises:
            ReplayFormatError: one line naming the file and what does not fit.
        """
        if layout is None:
            layout = "chunks" if (directory / LAYOUT_FILE).is_file() else "whole"
        if layout == "whole":
            self._load_whole_files(directory)
            self._snapshot = None
        else:
            self._snapshot = self._load_chunks(directory)
        self._dirty_rows.clear()
        self._dirty_final.clear()

    def _load_chunks(self, directory: Path) -> str:
        path = directory / LAYOUT_FILE
        try:
            layout = json.loads(path.read_text())
        except FileNotFoundError:
            raise ReplayFormatError(f"{path} is missing: the chunked replay layout cannot be read") from None
        except (OSError, ValueError) as exc:
            raise ReplayFormatError(f"{path} is unreadable: {type(exc).__name__}: {exc}") from None
        arrays = layout.get("arrays") if isinstance(layout, dict) else None
        if (not isinstance(arrays, dict) or layout.get("layout") != "chunks" or layout.get("version") != LAYOUT_VERSION
                or not isinstance(layout.get("snapshot"), str)):
            raise ReplayFormatError(f"{path} is not a version-{LAYOUT_VERSION} chunked replay layout")
        if set(arrays) != set(self._GROUPS):
            raise ReplayFormatError(f"{path} lists the arrays {sorted(arrays)}, not {sorted(self._GROUPS)}")
        pos, full = layout.get("pos"), layout.get("full")
        if not isinstance(full, bool) or not isinstance(pos, int) or not 0 <= pos < self.buffer_size:
            raise ReplayFormatError(f"{path} has position {pos!r} (full {full!r}), outside this buffer of "
                                    f"{self.buffer_size} rows")
        for name, group in self._GROUPS.items():
            self._load_array(directory, path, name, group, arrays[name])
        expected = min((self.buffer_size if full else pos) + 1, self.buffer_size)
        for name in (name for name, group in self._GROUPS.items() if group == "rows"):
            if arrays[name]["shape"][0] != expected:
                raise ReplayFormatError(f"{path}: {name} stores {arrays[name]['shape'][0]} rows, but position {pos} "
                                        f"(full {full}) means {expected}")
        self.pos, self.full = pos, full
        return layout["snapshot"]

    def _load_array(self, directory: Path, path: Path, name: str, group: str, entry: Any) -> None:
        target = getattr(self, name)
        axis, _, _ = self._chunking(group, target)
        fields = ("dtype", "shape", "axis", "chunk_rows", "chunks")
        if not isinstance(entry, dict) or any(key not in entry for key in fields):
            raise ReplayFormatError(f"{path}: the entry of {name} lacks one of {', '.join(fields)}")
        shape, rows, count = entry["shape"], entry["chunk_rows"], entry["chunks"]
        try:
            dtype = np.dtype(entry["dtype"])
        except (TypeError, ValueError):
            raise ReplayFormatError(f"{path}: {name} has dtype {entry['dtype']!r}, not a numpy dtype") from None
        if dtype != target.dtype:
            raise ReplayFormatError(f"{path}: {name} has dtype {dtype}, this buffer stores {target.dtype} (wrong dtype)")
        expected = list(target.shape)
        extent = shape[axis] if isinstance(shape, list) and len(shape) == len(expected) else None
        expected[axis] = extent
        if (entry["axis"] != axis or not isinstance(extent, int) or shape != expected
                or not 0 < extent <= target.shape[axis]):
            raise ReplayFormatError(f"{path}: {name} has shape {shape} along axis {entry['axis']}, incompatible "
                                    f"with this buffer's {list(target.shape)} (wrong shape)")
        if not isinstance(rows, int) or rows < 1 or count != -(-extent // rows):
            raise ReplayFormatError(f"{path}: {name} claims {count!r} chunks of {rows!r} rows for {extent} rows "
                                    "(chunk count mismatch)")
        parts = [directory / f"{name}.{k:05d}.npy" for k in range(count)]
        for k, part in enumerate(parts):
            if not part.is_file():
                raise ReplayFormatError(f"{part} is missing (chunk {k} of the {count} of {name})")
        on_disk = sum(1 for _ in directory.glob(f"{name}.*.npy"))
        if on_disk != count:
            raise ReplayFormatError(f"{directory} holds {on_disk} chunk files of {name}, its layout says {count} "
                                    "(chunk count mismatch)")
        for k, part in enumerate(parts):
            start, stop = k * rows, min((k + 1) * rows, extent)
            try:
                stored = np.load(part, mmap_mode="r", allow_pickle=False)
            except (OSError, ValueError, EOFError) as exc:
                raise ReplayFormatError(f"{part} is not a readable .npy array: {type(exc).__name__}: "
                                        f"{str(exc)[:200]}") from None
            want = list(target.shape)
            want[axis] = stop - start
            if stored.dtype != target.dtype:
                raise ReplayFormatError(f"{part} has dtype {stored.dtype}, expected {target.dtype} (wrong dtype)")
            if list(stored.shape) != want:
                raise ReplayFormatError(f"{part} has shape {list(stored.shape)}, expected {want} (wrong shape)")
            if axis == 0:
                target[start:stop] = stored
            else:
                target[:, start:stop] = stored
            del stored

    def save_whole_files(self, directory: Path) -> None:
        """The layout of checkpoint format 2: the filled part of every array as one ``.npy`` file.

        No checkpoint is written this way any more; kept so that benchmarks/bench_checkpoint.py
        can time it against :meth:`save` and the tests can build a format-2 checkpoint.
        """
        directory.mkdir(parents=True, exist_ok=True)
        filled = self.buffer_size if self.full else self.pos
        for name in self._ARRAYS:
            array = getattr(self, name)
            if self._GROUPS[name] == "rows":
                array = array[: min(filled + 1, self.buffer_size)]
            with open(directory / f"{name}.npy", "wb") as handle:
                np.save(handle, array, allow_pickle=False)
                handle.flush()
        np.save(directory / "position.npy", np.array([self.pos, int(self.full)], dtype=np.int64))

    def _load_whole_files(self, directory: Path) -> None:
        for name in (*self._ARRAYS, "position"):
            path = directory / f"{name}.npy"
            if not path.is_file():
                raise ReplayFormatError(f"{path} is missing")
            try:
                stored = np.load(path, mmap_mode="r", allow_pickle=False)
            except (OSError, ValueError, EOFError) as exc:
                raise ReplayFormatError(f"{path} is not a readable .npy array: {type(exc).__name__}: "
                                        f"{str(exc)[:200]}") from None
            target = getattr(self, name) if name != "position" else np.zeros(2, dtype=np.int64)
            if stored.dtype != target.dtype:
                raise ReplayFormatError(f"{path} has dtype {stored.dtype}, expected {target.dtype} (wrong dtype)")
            if stored.shape[1:] != target.shape[1:] or stored.shape[0] > target.shape[0]:
                raise ReplayFormatError(f"{path} has shape {stored.shape}, incompatible with this buffer's "
                                        f"{target.shape} (wrong shape)")
            if name == "position":
                self.pos, full = (int(v) for v in stored)
                self.full = bool(full)
                if not 0 <= self.pos < self.buffer_size:
                    raise ReplayFormatError(f"{path} holds position {self.pos}, outside this buffer of "
                                            f"{self.buffer_size} rows")
            else:
                target[: stored.shape[0]] = stored
