"""A vectorized env with few worker processes, each stepping several environments.

The paper trains with 80 environments. SB3's ``SubprocVecEnv`` would start 80 processes, which
on a machine with a few cores costs memory (80 MuJoCo models and Python interpreters) and
context switches without adding throughput. :class:`BatchedSubprocVecEnv` starts at most one
worker per usable core; worker ``k`` owns a contiguous block of environments and steps them in
a loop. Actions, observations, rewards and done flags travel through shared memory (one array
each, every worker writing its own rows); the pipe carries only the command and the ``info``
dicts. Behaviour matches SB3's vec envs: auto-reset, ``info["terminal_observation"]``,
``info["TimeLimit.truncated"]``, ``reset_infos``, seeds and options from ``seed()``/``set_options()``.
"""
from __future__ import annotations

import ctypes
import multiprocessing as mp
import os
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper, VecEnv, VecEnvIndices, VecEnvWrapper

from agents.common.sampler_state import NotRestorable, env_state, restore_env_state
from musclebench.envs.state import SimStateError


def usable_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _as_array(raw, dtype, shape) -> np.ndarray:
    return np.frombuffer(raw, dtype=dtype).reshape(shape)


IDLE_CLASS = ("never", "capped", "always")
"""When :func:`lower_priority` puts a worker into Linux's ``SCHED_IDLE`` class: never, only when
niceness alone cannot put it ``nice`` levels below the learner (the learner itself niced past
19 - ``nice``, as under ``nice -n 19``), or always."""


def lower_priority(nice: int, idle: str = "never") -> None:
    """Put this process ``nice`` levels below its parent's priority, through niceness and, where
    ``idle`` says (:data:`IDLE_CLASS`), Linux's ``SCHED_IDLE`` class, which runs only on a core that
    nothing of normal priority wants. Niceness stops at 19: under ``nice -n 19`` a worker niced +5
    would weigh as much as the learner; in the idle class it weighs a fifth of a nice-19 process.
    The idle class also yields to every other niced process of the machine, so it is not taken
    where niceness suffices."""
    if idle not in IDLE_CLASS:
        raise ValueError(f"idle must be one of {IDLE_CLASS}, got {idle!r}")
    if nice <= 0 and idle != "always":
        return
    before = os.getpriority(os.PRIO_PROCESS, 0)
    try:
        after = os.nice(nice) if nice > 0 else before
    except OSError:
        after = before
    if (idle == "always" or (idle == "capped" and after - before < nice)) and hasattr(os, "SCHED_IDLE"):
        try:
            os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
        except OSError:  # refused by a sandbox: niceness alone then
            pass


def _guarded(work: Callable[[], Any]) -> tuple[str, Any]:
    """("ok", the result) or ("error", a one-line reason): a worker answers the state commands
    with the reason rather than dying, so the learner can resume from fresh episodes or say why not."""
    try:
        return "ok", work()
    except (NotRestorable, SimStateError) as exc:
        return "error", f"{type(exc).__name__}: {exc}"


def _worker(remote, parent_remote, env_fns_wrapper, start, buffers, layout, nice: int = 0,
            idle: str = "never") -> None:
    from stable_baselines3.common.env_util import is_wrapped

    from musclebench.models import reuse_compiled

    parent_remote.close()
    lower_priority(nice, idle)  # below the learner's priority: it keeps its core while it computes
    with reuse_compiled():  # identical envs: compile each model once in this worker, copy it for the rest
        envs = [fn() for fn in env_fns_wrapper.var]
    stop = start + len(envs)
    obs_all = _as_array(buffers["obs"], *layout["obs"])
    actions = _as_array(buffers["actions"], *layout["actions"])[start:stop]
    rewards = _as_array(buffers["rewards"], *layout["rewards"])[start:stop]
    dones = _as_array(buffers["dones"], *layout["dones"])[start:stop]
    observations = obs_all[start:stop]
    reset_infos: list[dict] = [{} for _ in envs]
    try:
        while True:
            cmd, data = remote.recv()
            if cmd == "step":
                infos = []
                reset_done = []
                for i, env in enumerate(envs):
                    observation, reward, terminated, truncated, info = env.step(actions[i])
                    done = terminated or truncated
                    info["TimeLimit.truncated"] = truncated and not terminated
                    if done:
                        info["terminal_observation"] = observation
                        observation, reset_infos[i] = env.reset()
                        reset_done.append((i, reset_infos[i]))
                    observations[i] = observation
                    rewards[i] = reward
                    dones[i] = done
                    infos.append(info)
                remote.send((infos, reset_done))
            elif cmd == "reset":
                for i, (env, (seed, options)) in enumerate(zip(envs, data, strict=True)):
                    kwargs = {"options": options} if options else {}
                    observations[i], reset_infos[i] = env.reset(seed=seed, **kwargs)
                remote.send(list(reset_infos))
            elif cmd == "get_attr":
                index, name = data
                remote.send(envs[index].get_wrapper_attr(name))
            elif cmd == "has_attr":
                try:
                    envs[0].get_wrapper_attr(data)
                    remote.send(True)
                except AttributeError:
                    remote.send(False)
            elif cmd == "set_attr":
                index, name, value = data
                remote.send(setattr(envs[index], name, value))
            elif cmd == "env_method":
                index, name, args, kwargs = data
                remote.send(envs[index].get_wrapper_attr(name)(*args, **kwargs))
            elif cmd == "get_states":
                remote.send(_guarded(lambda: [env_state(env) for env in envs]))
            elif cmd == "set_states":
                remote.send(_guarded(lambda: [restore_env_state(env, state)
                                              for env, state in zip(envs, data, strict=True)]))
            elif cmd == "is_wrapped":
                index, wrapper_class = data
                remote.send(is_wrapped(envs[index], wrapper_class))
            elif cmd == "render":
                remote.send(envs[data].render())
            elif cmd == "close":
                for env in envs:
                    env.close()
                remote.close()
                break
            else:
                raise NotImplementedError(f"BatchedSubprocVecEnv worker: unknown command {cmd!r}")
    except (EOFError, KeyboardInterrupt, BrokenPipeError):
        pass


class SamplerWorkerDied(RuntimeError):
    """A worker process of :class:`BatchedSubprocVecEnv` is gone; the message says how it ended."""


class BatchedSubprocVecEnv(VecEnv):
    """SB3 ``VecEnv`` over ``len(env_fns)`` environments stepped by ``n_workers`` processes.

    ``n_workers`` defaults to ``min(len(env_fns), usable CPU cores)``. ``start_method`` defaults
    to ``forkserver`` (thread-safe with torch in the parent, as SB3's ``SubprocVecEnv``).
    ``nice``: how much lower than this process's the workers' scheduling priority is (0: the
    same); ``idle``: when the workers also take Linux's ``SCHED_IDLE`` class (:func:`lower_priority`).
    With updates overlapped on as many workers as cores, the learner then keeps its core while
    it computes and the workers take it while it waits (``agents.common.agent``).
    One env is built in the calling process to read the spaces, then closed.
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], gym.Env]],
        n_workers: int | None = None,
        start_method: str | None = None,
        nice: int = 0,
        idle: str = "never",
    ):
        n_envs = len(env_fns)
        if idle not in IDLE_CLASS:
            raise ValueError(f"idle must be one of {IDLE_CLASS}, got {idle!r}")
        if n_envs == 0:
            raise ValueError("BatchedSubprocVecEnv needs at least one env function")
        n_workers = min(n_envs, usable_cores()) if n_workers is None else int(n_workers)
        if not 1 <= n_workers <= n_envs:
            raise ValueError(f"n_workers must be between 1 and the number of envs ({n_envs}), got {n_workers}")
        probe = env_fns[0]()
        observation_space, action_space = probe.observation_space, probe.action_space
        render_mode = getattr(probe, "render_mode", None)
        probe.close()
        if not isinstance(observation_space, gym.spaces.Box) or not isinstance(action_space, gym.spaces.Box):
            raise TypeError("BatchedSubprocVecEnv supports Box observation and action spaces only")

        if start_method is None:
            start_method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
        ctx = mp.get_context(start_method)
        self._layout = {
            "obs": (observation_space.dtype, (n_envs, *observation_space.shape)),
            "actions": (action_space.dtype, (n_envs, *action_space.shape)),
            "rewards": (np.float64, (n_envs,)),
            "dones": (np.bool_, (n_envs,)),
        }
        self._buffers = {
            key: ctx.RawArray(ctypes.c_char, int(np.dtype(dtype).itemsize * np.prod(shape)))
            for key, (dtype, shape) in self._layout.items()
        }
        self._obs = _as_array(self._buffers["obs"], *self._layout["obs"])
        self._actions = _as_array(self._buffers["actions"], *self._layout["actions"])
        self._rewards = _as_array(self._buffers["rewards"], *self._layout["rewards"])
        self._dones = _as_array(self._buffers["dones"], *self._layout["dones"])

        bounds = np.linspace(0, n_envs, n_workers + 1).round().astype(int)
        self._slices = [(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
        self._owner = np.concatenate([np.full(b - a, k) for k, (a, b) in enumerate(self._slices)])
        self.remotes, work_remotes = zip(*[ctx.Pipe() for _ in range(n_workers)], strict=True)
        self.processes = []
        for (start, stop), work_remote, remote in zip(self._slices, work_remotes, self.remotes, strict=True):
            args = (work_remote, remote, CloudpickleWrapper(list(env_fns[start:stop])), start,
                    self._buffers, self._layout, int(nice), idle)
            process = ctx.Process(target=_worker, args=args, daemon=True)
            process.start()
            self.processes.append(process)
            work_remote.close()
        self.n_workers = n_workers
        self.nice, self.idle = int(nice), idle
        self.waiting = False
        self.closed = False
        super().__init__(n_envs, observation_space, action_space)
        self.render_mode = render_mode
        self.reset_infos = [{} for _ in range(n_envs)]

    def _recv(self, worker: int) -> Any:
        """The next message of ``worker``, or :class:`SamplerWorkerDied` when its pipe ended."""
        try:
            return self.remotes[worker].recv()
        except (EOFError, ConnectionResetError, BrokenPipeError):
            raise self._died(worker) from None

    def _send(self, worker: int, message: tuple[str, Any]) -> None:
        try:
            self.remotes[worker].send(message)
        except (ConnectionResetError, BrokenPipeError):
            raise self._died(worker) from None

    def _died(self, worker: int) -> SamplerWorkerDied:
        """One line on how a worker whose pipe ended finished: a worker killed by the kernel's
        out-of-memory killer otherwise surfaces as a bare ``EOFError``."""
        process = self.processes[worker]
        process.join(timeout=5)
        code = process.exitcode
        if code is None:
            how = "closed its pipe but is still running"
        elif code < 0:
            how = f"was killed by signal {-code}"
            if -code == 9:
                how += " (SIGKILL: on Linux most often the kernel's out-of-memory killer; see dmesg)"
        else:
            how = f"exited with status {code}"
        first, last = self._slices[worker]
        return SamplerWorkerDied(f"sampler worker {worker} (pid {process.pid}, envs {first}-{last - 1}) {how}")

    # ------------------------------------------------------------------ stepping
    def step_async(self, actions: np.ndarray) -> None:
        self._actions[...] = np.asarray(actions).reshape(self._actions.shape)
        for k in range(len(self.remotes)):
            self._send(k, ("step", None))
        self.waiting = True

    def step_wait(self):
        infos: list[dict] = []
        for k in range(len(self.remotes)):
            worker_infos, resets = self._recv(k)
            infos.extend(worker_infos)
            start = self._slices[k][0]
            for i, reset_info in resets:
                self.reset_infos[start + i] = reset_info
        self.waiting = False
        return self._obs.copy(), self._rewards.astype(np.float32), self._dones.copy(), infos

    def reset(self):
        for k in range(len(self.remotes)):
            start, stop = self._slices[k]
            self._send(k, ("reset", [(self._seeds[i], self._options[i]) for i in range(start, stop)]))
        for k in range(len(self.remotes)):
            start, stop = self._slices[k]
            self.reset_infos[start:stop] = self._recv(k)
        self._reset_seeds()
        self._reset_options()
        return self._obs.copy()

    def close(self) -> None:
        if self.closed:
            return
        if self.waiting:
            for remote in self.remotes:
                try:
                    remote.recv()
                except (EOFError, ConnectionResetError, BrokenPipeError):
                    pass  # a dead worker: nothing to wait for
        for remote in self.remotes:
            try:
                remote.send(("close", None))
            except BrokenPipeError:
                pass
        for process in self.processes:
            process.join(timeout=10)
            if process.is_alive():
                process.terminate()
        self.closed = True

    # ------------------------------------------------------------------ attributes
    def _targets(self, indices: VecEnvIndices) -> list[tuple[int, int]]:
        """(worker, local index) of each requested env."""
        result = []
        for i in self._get_indices(indices):
            worker = int(self._owner[i])
            result.append((worker, i - self._slices[worker][0]))
        return result

    def _ask(self, indices: VecEnvIndices, make_message: Callable[[int], tuple[str, Any]]) -> list[Any]:
        targets = self._targets(indices)
        for worker, local in targets:
            self._send(worker, make_message(local))
        return [self._recv(worker) for worker, _ in targets]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return self._ask(indices, lambda local: ("get_attr", (local, attr_name)))

    def has_attr(self, attr_name: str) -> bool:
        self._send(0, ("has_attr", attr_name))
        return bool(self._recv(0))

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        self._ask(indices, lambda local: ("set_attr", (local, attr_name, value)))

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs) -> list[Any]:
        return self._ask(indices, lambda local: ("env_method", (local, method_name, method_args, method_kwargs)))

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        return self._ask(indices, lambda local: ("is_wrapped", (local, wrapper_class)))

    def get_env_states(self) -> list[dict[str, Any]]:
        """Every env's episode in progress (``agents.common.sampler_state.env_state``), in env order."""
        return [state for worker_states in self._all("get_states", [None] * len(self.remotes)) for state in worker_states]

    def set_env_states(self, states: Sequence[dict[str, Any]]) -> None:
        """Continue each env's episode from ``states`` (:meth:`get_env_states`'s, of a vec env built the same way)."""
        self._all("set_states", [list(states[start:stop]) for start, stop in self._slices])

    def _all(self, command: str, payloads: Sequence[Any]) -> list[Any]:
        """Send ``command`` with one payload to each worker; their answers in worker order, or
        the first worker's reason for refusing, raised as the error it was."""
        for k, payload in enumerate(payloads):
            self._send(k, (command, payload))
        answers = [self._recv(k) for k in range(len(self.remotes))]
        for status, value in answers:
            if status != "ok":
                kind, _, message = value.partition(": ")
                raise (SimStateError if kind == "SimStateError" else NotRestorable)(message)
        return [value for _, value in answers]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return self._ask(None, lambda local: ("render", local))


class OverlapVecEnv(VecEnvWrapper):
    """Top of a training env chain: runs queued work between ``step_async`` and ``step_wait``.

    ``step_async`` hands the actions to the workers, which start stepping at once; the work
    queued with :meth:`defer` (the learner's gradient updates of the previous vectorized step)
    then runs in this process while they step, and ``step_wait`` collects their results. With
    nothing queued it is a plain pass-through, so ``overlap: false`` steps exactly as before.
    With in-process envs (``DummyVecEnv``, ``n_workers: 0``) the envs step inside ``step_wait``,
    after the work, and nothing overlaps (the results are the same).
    """

    def __init__(self, venv: VecEnv):
        super().__init__(venv)
        self._deferred: Callable[[], None] | None = None

    @property
    def pending(self) -> bool:
        return self._deferred is not None

    def defer(self, work: Callable[[], None]) -> None:
        if self._deferred is not None:
            raise RuntimeError("OverlapVecEnv: work is already queued; run it (flush) before queueing more")
        self._deferred = work

    def flush(self) -> None:
        """Run the queued work now, if any."""
        work, self._deferred = self._deferred, None
        if work is not None:
            work()

    def reset(self):
        return self.venv.reset()

    def step_async(self, actions: np.ndarray) -> None:
        self.venv.step_async(actions)

    def step_wait(self):
        self.flush()
        return self.venv.step_wait()
