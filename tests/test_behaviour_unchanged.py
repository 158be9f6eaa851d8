"""No refactoring changes behaviour: every env and every agent against their recorded fingerprints.

``tests/data/behaviour_fingerprints.json`` was written by ``tests/behaviour_record.py`` at the
commit before the re-cut of ``agents/`` and of the env base into floors, except SAR's agent record: it was taken again when SAR's synergy fit
was pinned to one BLAS thread (docs/decisions.md, "SAR's fit on one BLAS thread"), the one
intended change of behaviour since; before it, SAR's record held only with the BLAS threads of
the recording (the 2-core default), not under ``OMP_NUM_THREADS=1``; and every agent's record when
the SAC update's replay fetch moved to float32 and Adam to its fused kernel (docs/agents.md, "The
learner's update"), each taken on its own machine kind (the entry's ``machine``); and Arm-Locate's
env record when its ``info`` gained ``is_success`` and ``drop`` (docs/decisions.md, "Arm-Locate's
success"), every other value of the new record equal to the old one's bit for bit. On the machine kind of
the recording (same SIMD flags, numpy and MuJoCo) every observation and weight must match bit
for bit; elsewhere, within a tolerance that only rounding explains.
"""
from __future__ import annotations

import json
import math

import pytest

import behaviour_record  # tests/ is on the path of pytest's test modules

from musclebench.registry import ENVIRONMENTS

RECORDED = json.loads(behaviour_record.FIXTURE.read_text())
SAME_MACHINE = behaviour_record.machine() == RECORDED["machine"]
RTOL = 1e-6


def close(a: float, b: float, rtol: float = RTOL) -> bool:
    return math.isclose(a, b, rel_tol=rtol, abs_tol=rtol) or (math.isnan(a) and math.isnan(b))


def same(a: list[float], b: list[float]) -> bool:
    """Bit-for-bit equal float lists, NaN equal to NaN (an undefined term stays undefined)."""
    return len(a) == len(b) and all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b))


def compare_info(live, recorded, where: str, same_machine: bool = SAME_MACHINE) -> None:
    assert sorted(live) == sorted(recorded), f"{where}: info keys changed"
    for key, value in recorded.items():
        here = live[key]
        if isinstance(value, dict):
            compare_info(here, value, f"{where}.{key}", same_machine)
        elif isinstance(value, list):
            assert len(here) == len(value), f"{where}.{key}: length changed"
            if same_machine:
                assert same(here, value), f"{where}.{key} changed"
            else:
                assert all(close(a, b, 1e-4) for a, b in zip(here, value)), f"{where}.{key} changed"
        else:
            assert here == value, f"{where}.{key} changed"


def compare_records(live: list[dict], recorded: list[dict], where: str, same_machine: bool = SAME_MACHINE) -> None:
    assert len(live) == len(recorded), f"{where}: episode boundaries changed"
    for step, (now, before) in enumerate(zip(live, recorded)):
        at = f"{where} step {step}"
        assert now.get("reset") == before.get("reset"), f"{at}: reset changed"
        for flag in ("terminated", "truncated"):
            assert now.get(flag) == before.get(flag), f"{at}: {flag} changed"
        if same_machine:
            assert now["obs"] == before["obs"], f"{at}: observation changed"
            assert now.get("reward") == before.get("reward"), f"{at}: reward changed"
        else:
            for key in ("obs_sum", "obs_abs", "reward"):
                if key in before:
                    assert close(now[key], before[key], 1e-4), f"{at}: {key} {now[key]} != {before[key]}"
        if "info" in before:
            compare_info(now["info"], before["info"], at, same_machine)


@pytest.mark.parametrize(
    "entry",
    [pytest.param(entry, id=entry.name, marks=[pytest.mark.slow] if entry.slow else []) for entry in ENVIRONMENTS],
)
def test_env_trajectory_unchanged(entry):
    if entry.id not in RECORDED["envs"]:
        pytest.fail(f"{entry.id} has no recorded fingerprint in {behaviour_record.FIXTURE.name}; record it with: "
                    f"{behaviour_record.record_command(envs=[entry.id])}")
    recorded = RECORDED["envs"][entry.id]
    live = behaviour_record.record_env(entry.id, seed=recorded["seed"], steps=recorded["steps"])
    # An env recorded again after an intended change (the walks' stride start) keeps its own machine.
    same_machine = behaviour_record.machine() == recorded.get("machine", RECORDED["machine"])
    compare_records(live["records"], recorded["records"], entry.id, same_machine)


def compare_fingerprints(live: dict, recorded: dict, where: str, same_machine: bool = True, rtol: float = 5e-2) -> None:
    assert sorted(live) == sorted(recorded), f"{where}: keys changed"
    for key, value in recorded.items():
        here = live[key]
        if isinstance(value, dict):
            if "digest" in value and same_machine:
                assert here["digest"] == value["digest"], f"{where}.{key} changed"
            else:
                compare_fingerprints(here, value, f"{where}.{key}", same_machine, rtol)
        elif key == "digest":
            continue  # another machine: the sums below carry the comparison
        elif isinstance(value, float):
            # another machine kind: its rounding (the env's, before any update); bit equality is
            # the real check, on the recording's machine kind
            assert same_machine or close(here, value, rtol), f"{where}.{key}: {here} != {value}"
            if same_machine:
                assert here == value, f"{where}.{key}: {here} != {value}"
        else:
            assert here == value, f"{where}.{key}: {here} != {value}"


@pytest.mark.parametrize("name", sorted(RECORDED["agents"]))
def test_agent_first_training_steps_unchanged(name):
    """Up to the first gradient update on every machine kind (within the env's rounding), and
    all 2,000 steps bit for bit on a kind that holds a full record. Measured on an AMD EPYC with
    AVX512-VP2INTERSECT against the agents' records of a Zen 4 EPYC: SAC's weight sums stayed
    within 0.33 %, DynSyn's moved by up to 168 % and SAR's replay actions' sum (near zero) by 27
    times its recorded value. The agents' env, MyoHand-Reorient100, left its record (of an Intel
    CPU with AMX) at its 30th step there by rounding; open loop, as the random actions before
    the first update are, a perturbation of that size (1e-14 to 1e-10 on every joint at step 30)
    moved 200 steps' reward and observation sums by at most 5e-9, so a policy acting on what it
    sees and SGD are what amplify it. Across kinds the full run's weights therefore say nothing;
    the first update's state says whether the run is the same."""
    recorded = RECORDED["agents"][name]
    here = behaviour_record.machine()
    start = recorded["at_first_update"]
    live = behaviour_record.record_agent(name, env_id=recorded["env"], steps=recorded["steps"], seed=recorded["seed"],
                                         learn=start["learn"])
    assert live["overrides"] == recorded["overrides"]
    compare_fingerprints(live["fingerprint"], start["fingerprint"], f"{name} at its first update",
                         here == start["machine"], rtol=1e-4)
    full = [r for r in behaviour_record.agent_records(recorded, RECORDED["machine"]) if r["machine"] == here]
    if not full:
        print(f"{name}: no full record of this machine kind; record one with "
              f"python tests/behaviour_record.py --out tests/data/behaviour_fingerprints.json --this-machine "
              f"--agents {name}")
        return
    live = behaviour_record.record_agent(name, env_id=recorded["env"], steps=recorded["steps"], seed=recorded["seed"])
    compare_fingerprints(live["fingerprint"], full[0]["fingerprint"], name, True)
