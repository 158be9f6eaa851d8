"""Task metrics of the harness's evaluation episodes, read from the envs' ``info``.

Each metric exists for the envs whose ``info`` has the keys it reads; an env without them simply
has no such metric. Per episode:

==================  ===================================================================  ================
metric              per episode                                                          info keys read
==================  ===================================================================  ================
success_rate        1 when ``info["is_success"]`` is true at the last step (MyoHand;     ``is_success``
                    Arm-Locate: the bottle within 0.025 m and 0.262 rad of the target)
drop_rate           1 when the episode ends on the drop term (the object farther than    ``drop``
                    the drop threshold from its start, MyoHand; the bottle off the
                    table, Arm-Locate)
position_error      the object's distance to the target position at the last step (m;   ``position_distance``
                    Arm-Locate)
orientation_error   the norm of the object's wrapped tilt error at the last step (rad;   ``orientation_distance``
                    Arm-Locate)
forward_velocity    mean over the episode's steps of the COM's forward velocity (m/s)    ``forward_velocity``
distance            COM position along the forward heading at the last step minus at     ``com_forward_position``
                    reset (m; the walks)
fall_rate           1 when the episode ends with the COM below its fall limit (a         ``fallen``
                    termination by falling, not by turning away; the walks)
==================  ===================================================================  ================

An evaluation point's value of a metric is its mean over the point's episodes (the rates are
fractions of episodes); an entry reports each seed's value and mean ± SD over seeds.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

METRICS: dict[str, str] = {
    "success_rate": "fraction of episodes with info['is_success'] at the end",
    "drop_rate": "fraction of episodes ending with the object dropped",
    "forward_velocity": "mean forward COM velocity over the episode (m/s)",
    "distance": "forward COM displacement from reset to the last step (m)",
    "fall_rate": "fraction of episodes ending in a fall",
    "position_error": "distance of the object to the target position at the last step (m)",
    "orientation_error": "tilt error of the object at the last step (rad)",
}


class EpisodeMetrics:
    """Accumulates one episode's task metrics from its reset ``info`` and step ``info``\\ s."""

    def __init__(self, reset_info: Mapping[str, Any]):
        self.start_position = reset_info.get("com_forward_position")
        self.velocity_sum = 0.0
        self.velocity_steps = 0
        self.last: Mapping[str, Any] = reset_info
        self.terminated = False

    def step(self, info: Mapping[str, Any], terminated: bool) -> None:
        if "forward_velocity" in info:
            self.velocity_sum += float(info["forward_velocity"])
            self.velocity_steps += 1
        self.last = info
        self.terminated = bool(terminated)

    def result(self) -> dict[str, float]:
        last, out = self.last, {}
        if "is_success" in last:
            out["success_rate"] = float(bool(last["is_success"]))
        if "drop" in last:
            out["drop_rate"] = float(self.terminated and float(last["drop"]) > 0.5)
        if self.velocity_steps:
            out["forward_velocity"] = self.velocity_sum / self.velocity_steps
        if self.start_position is not None and "com_forward_position" in last:
            out["distance"] = float(last["com_forward_position"]) - float(self.start_position)
        if "fallen" in last:
            out["fall_rate"] = float(self.terminated and bool(last["fallen"]))
        if "position_distance" in last:
            out["position_error"] = float(last["position_distance"])
        if "orientation_distance" in last:
            out["orientation_error"] = float(last["orientation_distance"])
        return out


def mean_over_episodes(episodes: Sequence[Mapping[str, float]]) -> dict[str, float]:
    """Each metric's mean over the episodes that report it (all of them, for one env)."""
    names = [name for name in METRICS if episodes and all(name in e for e in episodes)]
    return {name: float(np.mean([e[name] for e in episodes])) for name in names}


class RewardTermSums:
    """One episode's sum of each reward term's signed, weighted contribution.

    The musclebench envs put every term's contribution to the step's reward in the step
    ``info`` as ``reward_<term>`` (:meth:`musclebench.envs.rewards.RewardSum.info`), so the
    sums add up to the episode's return. Not part of an entry's task metrics: it answers
    *what the return is made of* (``benchmarks/reward_breakdown.py``).
    """

    def __init__(self, names: Sequence[str]):
        self.names = tuple(names)
        self._keys = tuple(f"reward_{name}" for name in self.names)
        self.sums = [0.0] * len(self.names)

    @classmethod
    def of_env(cls, env: Any) -> "RewardTermSums":
        """For the terms ``env`` declares (``reward_terms`` of its unwrapped env; none for an env
        without them)."""
        return cls([term.name for term in getattr(env.unwrapped, "reward_terms", ())])

    def step(self, info: Mapping[str, Any]) -> None:
        sums = self.sums
        for slot, key in enumerate(self._keys):
            sums[slot] += float(info[key])

    def result(self) -> dict[str, float]:
        return dict(zip(self.names, self.sums))

