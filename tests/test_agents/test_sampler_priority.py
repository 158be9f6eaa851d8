"""The sampler's workers stay below the learner: niced, and in Linux's idle scheduling class where niceness cannot go lower."""
from __future__ import annotations

import functools
import os
import subprocess
import sys

import gymnasium as gym
import pytest

from agents import toy_task
from agents.common.vec_env import BatchedSubprocVecEnv

pytestmark = pytest.mark.skipif(not hasattr(os, "SCHED_IDLE"), reason="SCHED_IDLE is Linux's")


def _venv(**kwargs) -> BatchedSubprocVecEnv:
    return BatchedSubprocVecEnv([functools.partial(gym.make, toy_task.ENV_ID) for _ in range(2)], n_workers=2,
                                **kwargs)


def _policies(venv: BatchedSubprocVecEnv) -> list[tuple[int, int]]:
    venv.get_attr("spec")  # a round trip to every worker: each has set its priority by then
    return [(os.sched_getscheduler(p.pid), os.getpriority(os.PRIO_PROCESS, p.pid)) for p in venv.processes]


def test_always_idle_workers_run_in_the_idle_class_and_niced():
    own = os.getpriority(os.PRIO_PROCESS, 0)
    venv = _venv(nice=5, idle="always")
    try:
        assert _policies(venv) == [(os.SCHED_IDLE, min(19, own + 5))] * 2
        venv.reset()
    finally:
        venv.close()


def test_workers_that_do_not_share_the_learners_core_keep_its_priority():
    own_policy, own = os.sched_getscheduler(0), os.getpriority(os.PRIO_PROCESS, 0)
    venv = _venv()
    try:
        assert _policies(venv) == [(own_policy, own)] * 2
    finally:
        venv.close()


def test_an_unknown_idle_policy_is_refused_before_any_worker_starts():
    with pytest.raises(ValueError, match="idle must be one of"):
        _venv(nice=5, idle="sometimes")


CHILD = """
import functools, os, sys
import gymnasium as gym
from agents import toy_task
from agents.common.vec_env import BatchedSubprocVecEnv
venv = BatchedSubprocVecEnv([functools.partial(gym.make, toy_task.ENV_ID)], n_workers=1, nice=5, idle="capped")
venv.get_attr("spec")
pid = venv.processes[0].pid
print(os.getpriority(os.PRIO_PROCESS, 0), os.getpriority(os.PRIO_PROCESS, pid), os.sched_getscheduler(pid) == os.SCHED_IDLE)
venv.close()
"""


@pytest.mark.parametrize("learner_nice", [0, 19])
def test_capped_workers_take_the_idle_class_only_where_niceness_cannot_go_five_lower(learner_nice):
    """Under ``nice -n 19`` a +5 worker would weigh as much as the learner: only then the idle class."""
    own = os.getpriority(os.PRIO_PROCESS, 0)
    out = subprocess.run(["nice", "-n", str(learner_nice), sys.executable, "-c", CHILD], capture_output=True,
                         text=True, timeout=300, check=True).stdout.split()
    learner, worker, idle = int(out[0]), int(out[1]), out[2] == "True"
    assert learner == min(19, own + learner_nice)
    assert worker == min(19, learner + 5)
    assert idle == (learner + 5 > 19)


def test_the_agents_shared_sampler_asks_for_the_capped_idle_class():
    from agents.common.agent import SAMPLER_IDLE
    from agents.sac import SACAgent

    agent = SACAgent(toy_task.ENV_ID, seed=0, n_envs=2,
                     config_overrides=dict(net_arch=[8], overlap=True, n_workers=2, buffer_size=100, torch_threads=1))
    try:
        venv = agent.model.env.venv.venv  # OverlapVecEnv -> VecNormalize -> BatchedSubprocVecEnv
        assert venv.idle == (SAMPLER_IDLE if agent.sampler_nice() > 0 else "never") == (
            "capped" if agent.sampler_nice() > 0 else "never")
    finally:
        agent.close()
