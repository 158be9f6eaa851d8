"""DEP, differential extrinsic plasticity (Der & Martius 2015), batched over environments, numpy only.

The exploration controller of DEP-RL (Schumacher et al., ICLR 2023). Each environment ``e`` has
its own controller; sensors ``x`` mirror the actuators one to one (here: the muscle-tendon
lengths, one per muscle), and the inverse model is ``M = -I`` (exciting a muscle shortens it).

At control step ``t``, with the raw sensors ``l_t`` (muscle lengths):

0. scaling: ``x_t = 2 ((l_t - l_min) / (l_max - l_min + 0.1) - 0.5)`` with the smallest and
   largest reading of each sensor seen so far by the environment's controller (DEP-RL's input
   without its muscle-force term);
1. smoothing (``s4avg``): ``xs_t = xs_{t-1} + (x_t - xs_{t-1}) / s4avg`` (``xs_0 = x_0``; ``s4avg``
   1: no smoothing), and the sensor velocity ``v_t = xs_t - xs_{t-1}``;
2. learning (``with_learning``, from ``t >= time_dist + 2``): the controller matrix is the
   time-lagged correlation of sensor velocities over the last ``tau`` steps,

       C_t = sum_{k=1}^{K} (M v_{t-k}) v_{t-k-time_dist}^T,     K = min(t - time_dist, tau) - 2,

   normalized (``normalization``) with the row norms ``|R_k|`` of the linear response
   ``R = C M^T`` (here ``|C_k|``): ``independent``, the ``deprl`` package's (0.3.2, every
   released version), scales each *column* ``k`` of ``C`` by ``kappa / (|R_k| + reg)``, the norm
   of the row with the same index (``C_norm_jk = kappa C_jk / (|R_k| + reg)``);
   ``independent_rows`` scales each motor's row to norm ``kappa``
   (``C_norm_jk = kappa C_jk / (|R_j| + reg)``, this project's earlier reading of "Independent",
   kept as a named option; docs/decisions.md); ``global`` the whole matrix of an environment by
   ``kappa / (|R| + reg)``; ``none`` leaves it; ``reg = 10 ** -regularization``. The bias follows the
   previous excitation: ``h -= clip(bias_rate y_{t-1}, -0.05, 0.05) + 0.001 h``;
3. the excitation ``q = C_norm xs_{t - sensor_delay + 1}``, normalized per environment
   (``q_norm``: ``l2`` divides by ``|q|_2 + reg``, ``max`` by ``max |q_i| + reg``, ``none`` not),
   and ``y_t = clip(tanh(kappa q + h), -1, 1)``.

Only the newest ``tau + time_dist - 2`` velocities ever enter ``C``; they are kept in a ring
written twice (slots ``p`` and ``p + W``), so that every window is one contiguous slice and
``C`` is one batched matrix product. ``buffer_size`` (the sensor history of upstream) must hold
that window. :meth:`act` (steps 1 and 3) and :meth:`learn` (step 2 for the next step, which uses
only data up to the current step) are separate so that a sampler can run the learning while the
environments step. :meth:`state` is plain arrays and numbers; the normalized matrix is
recomputed from them by :meth:`load_state`.
"""
from __future__ import annotations

from typing import Any

import numpy as np

NORMALIZATIONS = ("independent", "independent_rows", "global", "none")
Q_NORMS = ("l2", "max", "none")
# The bias step is clipped and the bias decays (the DEP-RL controller's fixed constants).
BIAS_STEP_LIMIT = 0.05
BIAS_DECAY = 0.001
# The sensor scaling's margin: (l - l_min) / (l_max - l_min + SENSOR_MARGIN), as DEP-RL's input.
SENSOR_MARGIN = 0.1


class DEP:
    """``n_env`` independent DEP controllers of ``n`` sensors and ``n`` motors (module docstring)."""

    def __init__(self, n_env: int, n: int, *, kappa: float, tau: int, time_dist: int, buffer_size: int,
                 bias_rate: float, s4avg: float, sensor_delay: int, regularization: float,
                 normalization: str = "independent", q_norm: str = "l2", with_learning: bool = True):
        if normalization not in NORMALIZATIONS:
            raise ValueError(f"DEP normalization must be one of {', '.join(NORMALIZATIONS)}, got {normalization!r}")
        if q_norm not in Q_NORMS:
            raise ValueError(f"DEP q_norm must be one of {', '.join(Q_NORMS)}, got {q_norm!r}")
        if n_env < 1 or n < 1:
            raise ValueError(f"DEP needs at least one env and one sensor, got n_env={n_env}, n={n}")
        if tau < 3 or time_dist < 0 or sensor_delay < 1 or s4avg < 1 or bias_rate < 0 or kappa <= 0:
            raise ValueError("DEP needs tau >= 3, time_dist >= 0, sensor_delay >= 1, s4avg >= 1, bias_rate >= 0 "
                             f"and kappa > 0; got tau={tau}, time_dist={time_dist}, sensor_delay={sensor_delay}, "
                             f"s4avg={s4avg}, bias_rate={bias_rate}, kappa={kappa}")
        if buffer_size < tau + time_dist:
            raise ValueError(f"DEP buffer_size {buffer_size} cannot hold the tau + time_dist = {tau + time_dist} "
                             "sensor readings that C is computed from")
        self.n_env, self.n = int(n_env), int(n)
        self.kappa, self.tau, self.time_dist = float(kappa), int(tau), int(time_dist)
        self.buffer_size, self.bias_rate, self.s4avg = int(buffer_size), float(bias_rate), float(s4avg)
        self.sensor_delay, self.normalization, self.q_norm = int(sensor_delay), normalization, q_norm
        self.regularization, self.with_learning = float(regularization), bool(with_learning)
        self.reg = 10.0 ** (-self.regularization)
        self.window = self.tau + self.time_dist - 2  # velocities that enter C
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget everything: C = 0, h = 0, no history."""
        shape = (self.n_env, self.n)
        self.t = 0
        self.smoothed = np.zeros(shape)
        self.velocities = np.zeros((self.n_env, 2 * self.window, self.n))
        self.velocity_pos = 0
        self.history = np.zeros((self.sensor_delay, *shape))  # smoothed sensors, for the delay
        self.history_pos = 0
        self.last_action = np.zeros(shape)
        self.bias = np.zeros(shape)
        self.C_norm = np.zeros((self.n_env, self.n, self.n))
        self.sensor_min = np.full(shape, np.inf)
        self.sensor_max = np.full(shape, -np.inf)

    def state(self) -> dict[str, Any]:
        """Plain arrays and numbers (checkpoints hold no code)."""
        return {"t": self.t, "smoothed": self.smoothed.copy(), "velocities": self.velocities.copy(),
                "velocity_pos": self.velocity_pos, "history": self.history.copy(), "history_pos": self.history_pos,
                "last_action": self.last_action.copy(), "bias": self.bias.copy(),
                "sensor_min": self.sensor_min.copy(), "sensor_max": self.sensor_max.copy()}

    def load_state(self, state: dict[str, Any]) -> None:
        for name in ("smoothed", "velocities", "history", "last_action", "bias", "sensor_min", "sensor_max"):
            value = np.asarray(state[name], dtype=np.float64)
            if value.shape != getattr(self, name).shape:
                raise ValueError(f"DEP state {name!r} has shape {value.shape}, this controller's is "
                                 f"{getattr(self, name).shape}")
            setattr(self, name, value.copy())
        self.t, self.velocity_pos, self.history_pos = int(state["t"]), int(state["velocity_pos"]), int(state["history_pos"])
        self.C_norm = self._normalized_C() if self._learns(self.t) else np.zeros_like(self.C_norm)

    # ------------------------------------------------------------------ the controller
    def step(self, sensors: np.ndarray) -> np.ndarray:
        """One control step: :meth:`act` then :meth:`learn`; excitations in [-1, 1], shape (n_env, n)."""
        action = self.act(sensors)
        self.learn()
        return action

    def act(self, sensors: np.ndarray) -> np.ndarray:
        """Steps 0, 1 and 3 of the module docstring for the raw sensors ``l_t`` (shape (n_env, n))."""
        x = self.scale(sensors)
        if self.t > 0:
            previous = self.smoothed.copy()
            if self.s4avg > 1:
                self.smoothed += (x - self.smoothed) / self.s4avg
            else:
                self.smoothed[:] = x
            p, w = self.velocity_pos, self.window
            np.subtract(self.smoothed, previous, out=self.velocities[:, p])
            self.velocities[:, p + w] = self.velocities[:, p]
            self.velocity_pos = (p + 1) % w
        else:
            self.smoothed[:] = x
        self.history[self.history_pos] = self.smoothed
        self.history_pos = (self.history_pos + 1) % self.sensor_delay
        # history_pos now names the oldest reading: sensor_delay - 1 steps back (the first one early on)
        delayed = self.history[self.history_pos] if self.t >= self.sensor_delay - 1 else self.history[0]
        q = np.matmul(self.C_norm, delayed[:, :, None])[:, :, 0]
        if self.q_norm == "l2":
            q /= (np.linalg.norm(q, axis=1) + self.reg)[:, None]
        elif self.q_norm == "max":
            q /= (np.abs(q).max(axis=1) + self.reg)[:, None]
        action = np.tanh(self.kappa * q + self.bias)
        np.clip(action, -1.0, 1.0, out=action)
        self.last_action = action
        self.t += 1
        return action.copy()

    def scale(self, sensors: np.ndarray) -> np.ndarray:
        """Step 0: the raw sensors scaled by the range seen so far (which they extend)."""
        raw = np.asarray(sensors, dtype=np.float64).reshape(self.n_env, self.n)
        finite = np.isfinite(raw).all(axis=1)
        np.minimum(self.sensor_min, raw, out=self.sensor_min, where=finite[:, None])
        np.maximum(self.sensor_max, raw, out=self.sensor_max, where=finite[:, None])
        span = self.sensor_max - self.sensor_min + SENSOR_MARGIN
        return 2.0 * ((raw - self.sensor_min) / span - 0.5)

    def learn(self) -> None:
        """Step 2 of the module docstring for the next control step (it uses data up to this one)."""
        if not self._learns(self.t):
            return
        self.C_norm = self._normalized_C()
        step = np.clip(self.bias_rate * self.last_action, -BIAS_STEP_LIMIT, BIAS_STEP_LIMIT)
        self.bias -= step + BIAS_DECAY * self.bias

    def _learns(self, t: int) -> bool:
        return self.with_learning and t >= self.time_dist + 2

    def correlation(self, t: int | None = None) -> np.ndarray:
        """The unnormalized C of step ``t`` (default: the next step), shape (n_env, n, n)."""
        t = self.t if t is None else t
        terms = min(t - self.time_dist, self.tau) - 2
        if terms <= 0:
            return np.zeros((self.n_env, self.n, self.n))
        end = self.velocity_pos + self.window  # one past the newest velocity v_{t-1}
        recent = self.velocities[:, end - terms:end]  # v_{t-K} .. v_{t-1}
        lagged = self.velocities[:, end - terms - self.time_dist:end - self.time_dist]
        # M = -I: C_ij = -sum_k v_i(t-k) v_j(t-k-time_dist)
        return -np.matmul(recent.transpose(0, 2, 1), lagged)

    def _normalized_C(self) -> np.ndarray:
        C = self.correlation()
        if self.normalization in ("independent", "independent_rows"):
            factor = self.kappa / (np.linalg.norm(C, axis=2) + self.reg)  # kappa / |R_k|, R = C M^T = -C
            if self.normalization == "independent":
                return C * factor[:, None, :]  # column k scaled by row k's factor (deprl 0.3.2)
            return C * factor[:, :, None]  # each row to norm kappa
        if self.normalization == "global":
            norms = np.linalg.norm(C.reshape(self.n_env, -1), axis=1)
            return C * (self.kappa / (norms + self.reg))[:, None, None]
        return C


class InterventionSchedule:
    """Which environments DEP drives at each step: stochastic switching, per environment.

    At each step an environment that is not intervening starts an intervention with
    probability ``probability``; an intervention lasts exactly ``length`` steps, the first being
    the step it starts at (with ``probability`` 1 DEP drives every step). In a DEP-free episode
    (``dep_free_every`` k > 0: episodes 0, k, 2k... of each environment, counted from its first
    reset) none starts; one already running finishes. One uniform number per environment is
    drawn at every step from the schedule's own generator, so the draws do not depend on which
    environments intervene.
    """

    def __init__(self, n_env: int, probability: float, length: int, dep_free_every: int, seed: int):
        if not 0.0 <= probability <= 1.0:
            raise ValueError(f"intervention probability must lie in [0, 1], got {probability!r}")
        if length < 1 or dep_free_every < 0:
            raise ValueError(f"intervention length must be >= 1 and dep_free_every >= 0, got {length}, {dep_free_every}")
        self.n_env, self.probability, self.length = int(n_env), float(probability), int(length)
        self.dep_free_every = int(dep_free_every)
        self.rng = np.random.Generator(np.random.PCG64(int(seed)))
        self.remaining = np.zeros(self.n_env, dtype=np.int64)  # DEP steps left, this one included
        self.episode = np.full(self.n_env, -1, dtype=np.int64)  # index of each env's current episode

    def new_episodes(self, started: np.ndarray) -> None:
        """The environments where ``started`` is true begin a new episode."""
        self.episode[np.asarray(started, dtype=bool)] += 1

    def dep_free(self) -> np.ndarray:
        if self.dep_free_every == 0:
            return np.zeros(self.n_env, dtype=bool)
        return self.episode % self.dep_free_every == 0

    def step(self, force: bool = False) -> np.ndarray:
        """The boolean mask of environments DEP drives at this step (``force``: all, counters untouched)."""
        draws = self.rng.random(self.n_env)
        if force:
            return np.ones(self.n_env, dtype=bool)
        start = (self.remaining == 0) & ~self.dep_free() & (draws < self.probability)
        self.remaining[start] = self.length
        active = self.remaining > 0
        self.remaining[active] -= 1
        return active

    def state(self) -> dict[str, Any]:
        return {"remaining": self.remaining.copy(), "episode": self.episode.copy(),
                "rng": self.rng.bit_generator.state}

    def load_state(self, state: dict[str, Any]) -> None:
        self.remaining = np.asarray(state["remaining"], dtype=np.int64).copy()
        self.episode = np.asarray(state["episode"], dtype=np.int64).copy()
        if self.remaining.shape != (self.n_env,) or self.episode.shape != (self.n_env,):
            raise ValueError(f"intervention schedule state is for {self.remaining.shape} envs, not {self.n_env}")
        self.rng.bit_generator.state = state["rng"]
