"""Fingerprints of every env's trajectory and of every agent's first training steps.

A refactoring (such as the re-cut of ``agents/`` and of the env base into floors) must not change behaviour. This module
computes, for the same seed, a fingerprint of what each registered env returns (observation,
reward, termination, truncation and every ``info`` value, step by step) and of what each
reference agent has learned after its first 2,000 training steps (the weights of every network,
the replay buffer, the observation normalization). ``tests/test_behaviour_unchanged.py``
compares the live fingerprints against :data:`FIXTURE` (``tests/data/behaviour_fingerprints.json``),
written at the commit before the change by::

    python tests/behaviour_record.py --out tests/data/behaviour_fingerprints.json

An intended change of the agents' numerics records the agents alone again (``--agents-only``:
the env records stay; each agent entry keeps the ``machine`` it was recorded on, which the test
uses for its bit-for-bit comparison). A new env, or one whose behaviour changed on purpose, is
recorded alone the same way (``--envs ID[,ID...]``: the other records stay). ``--this-machine``
adds, for each agent, the full fingerprint of this machine kind (``other_machines``, taken at a
commit whose behaviour is the recorded one's) and the fingerprint at the first gradient update
(``at_first_update``), which every machine kind compares.

Floats are compared bit for bit when the CPU and the numeric libraries are those of the
recording (digests), and otherwise through summaries with a tolerance: another CPU's SIMD paths
(numpy's ``exp``, MuJoCo's solver) may round differently, which is not a change of behaviour.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import platform
import warnings
from pathlib import Path
from typing import Any

import numpy as np

ENV_STEPS = 40  # control steps per env: enough to leave the reset pose and exercise every term
AGENT_ENV = "musclebench/MyoHandReorient100-v0"  # a light model with a shipped DynSyn grouping
AGENT_STEPS = 2_000
AGENT_CONFIG = dict(net_arch=[64, 64], gradient_steps=1, n_workers=0, buffer_size=10_000, learning_starts=200,
                    batch_size=64, torch_threads=1, overlap=False, precision="fp32")
AGENT_N_ENVS = 4


def machine() -> dict[str, Any]:
    """What decides whether floats can be compared bit for bit."""
    import mujoco

    flags = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                flags = line
                break
    except OSError:
        pass
    simd = sorted(flag for flag in flags.split() if flag.startswith(("avx", "amx", "fma", "sse4")))
    return {"machine": platform.machine(), "simd": simd, "numpy": np.__version__, "mujoco": mujoco.__version__}


def _digest(array: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()[:16]


def _info_values(info: dict[str, Any]) -> dict[str, Any]:
    """Every ``info`` value as floats (scalars, arrays flattened) or a string, key-sorted."""
    out: dict[str, Any] = {}
    for key in sorted(info):
        value = info[key]
        if isinstance(value, (bool, np.bool_, str)):
            out[key] = value if isinstance(value, str) else bool(value)
        elif isinstance(value, dict):
            out[key] = _info_values(value)
        else:
            try:
                out[key] = np.asarray(value, dtype=np.float64).ravel().tolist()
            except (TypeError, ValueError):
                out[key] = repr(value)
    return out


def record_env(env_id: str, seed: int = 0, steps: int = ENV_STEPS) -> dict[str, Any]:
    """Reset with ``seed`` and step ``steps`` seeded random actions; one record per step."""
    import gymnasium as gym

    import musclebench  # noqa: F401  registers the ids

    env = gym.make(env_id)
    try:
        env.action_space.seed(seed)
        observation, info = env.reset(seed=seed)
        records = [{"obs": _digest(observation), "obs_sum": float(np.sum(observation, dtype=np.float64)),
                    "obs_abs": float(np.sum(np.abs(observation), dtype=np.float64)), "info": _info_values(info)}]
        for _ in range(steps):
            action = env.action_space.sample()
            observation, reward, terminated, truncated, info = env.step(action)
            records.append({"obs": _digest(observation), "obs_sum": float(np.sum(observation, dtype=np.float64)),
                            "obs_abs": float(np.sum(np.abs(observation), dtype=np.float64)),
                            "reward": float(reward), "terminated": bool(terminated), "truncated": bool(truncated),
                            "info": _info_values(info)})
            if terminated or truncated:
                observation, info = env.reset()
                records.append({"obs": _digest(observation), "reset": True,
                                "obs_sum": float(np.sum(observation, dtype=np.float64)),
                                "obs_abs": float(np.sum(np.abs(observation), dtype=np.float64))})
        return {"steps": steps, "seed": seed, "records": records}
    finally:
        env.close()


def agent_fingerprint(agent) -> dict[str, Any]:
    """Weights of every network, the stored transitions and the normalizer, after training."""
    out: dict[str, Any] = {"num_timesteps": int(agent.num_timesteps)}
    for label, model, vec_normalize in agent._models():
        state = model.policy.state_dict()
        out[f"{label}.policy"] = {
            key: {"digest": _digest(value.detach().cpu().numpy()),
                  "sum": float(value.detach().double().sum()), "abs": float(value.detach().double().abs().sum())}
            for key, value in sorted(state.items())
        }
        buffer = model.replay_buffer
        size = buffer.buffer_size if buffer.full else buffer.pos
        stored = {name: np.asarray(getattr(buffer, name))[:size] for name in ("actions", "rewards", "dones")}
        out[f"{label}.replay"] = {
            "size": int(size),
            **{name: {"digest": _digest(array), "sum": float(np.sum(array, dtype=np.float64))}
               for name, array in stored.items()},
        }
        if vec_normalize is not None and vec_normalize.obs_rms is not None:
            rms = vec_normalize.obs_rms
            out[f"{label}.obs_rms"] = {"mean": float(np.sum(rms.mean)), "var": float(np.sum(rms.var)),
                                       "count": float(rms.count)}
    return out


def record_agent(name: str, env_id: str = AGENT_ENV, steps: int = AGENT_STEPS, seed: int = 0,
                 learn: int | None = None) -> dict[str, Any]:
    """The fingerprint of agent ``name`` after ``learn`` of its ``steps`` (all of them by default)."""
    from agents.registry import make_agent

    overrides = dict(AGENT_CONFIG, total_timesteps=steps)
    if name == "sar":
        overrides["play_timesteps"] = steps // 2
    agent = make_agent(name, env_id, seed=seed, config_overrides=overrides, n_envs=AGENT_N_ENVS)
    try:
        agent.learn(steps if learn is None else learn)
        return {"env": env_id, "steps": steps, "seed": seed, "overrides": overrides, "n_envs": AGENT_N_ENVS,
                "fingerprint": agent_fingerprint(agent)}
    finally:
        agent.close()


def record_agent_start(name: str, recorded: dict[str, Any]) -> dict[str, Any]:
    """The fingerprint of agent ``name`` at its first gradient update (``learning_starts`` steps:
    the initial weights, the prefill's transitions, the normalizer), for the run ``recorded``
    describes. Nothing before the first update is fed back through SGD, so another CPU's rounding
    stays at the env's own (:func:`record_env`), where the 2,000 steps' weights can diverge."""
    steps = int(AGENT_CONFIG["learning_starts"])
    record = record_agent(name, env_id=recorded["env"], steps=recorded["steps"], seed=recorded["seed"], learn=steps)
    return {"learn": steps, "fingerprint": record["fingerprint"], "machine": machine()}


def record_agent_here(name: str, recorded: dict[str, Any]) -> dict[str, Any]:
    """The full fingerprint of agent ``name`` on this machine kind, for ``recorded``'s run: the
    bit-for-bit record of a kind other than the one of ``recorded``."""
    record = record_agent(name, env_id=recorded["env"], steps=recorded["steps"], seed=recorded["seed"])
    return {"fingerprint": record["fingerprint"], "machine": machine()}


def agent_records(recorded: dict[str, Any], default_machine: dict[str, Any]) -> list[dict[str, Any]]:
    """Every full fingerprint of an agent entry, each with the machine kind it was taken on."""
    return [{"fingerprint": recorded["fingerprint"], "machine": recorded.get("machine", default_machine)},
            *recorded.get("other_machines", [])]


def record_all(env_ids: list[str], agents: list[str]) -> dict[str, Any]:
    return {"machine": machine(), "envs": {env_id: record_env(env_id) for env_id in env_ids},
            "agents": {name: record_agent(name) for name in agents}}


FIXTURE = Path(__file__).resolve().parent / "data" / "behaviour_fingerprints.json"
"""The recorded fingerprints that ``tests/test_behaviour_unchanged.py`` compares against."""


def record_command(*, envs: list[str] | None = None, agents: list[str] | None = None) -> str:
    """The command that records ``envs`` (or ``agents``) again into :data:`FIXTURE`, keeping the other records."""
    command = "python tests/behaviour_record.py --out tests/data/behaviour_fingerprints.json"
    if envs:
        return f"{command} --envs {','.join(envs)}"
    if agents:
        return f"{command} --agents-only --agents {','.join(agents)}"
    return command


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--agents", default="sac,dynsyn,sar")
    parser.add_argument("--agents-only", action="store_true",
                        help="record the agents again into the existing --out, keeping its env records; each "
                             "agent entry keeps the machine it was recorded on")
    parser.add_argument("--this-machine", action="store_true",
                        help="add this machine kind's full fingerprint of each agent to the existing --out "
                             "(other_machines), and record every agent's fingerprint at its first update")
    parser.add_argument("--envs", default="",
                        help="record these env ids (comma-separated) again into the existing --out, keeping the "
                             "other records; each env entry keeps the machine it was recorded on")
    args = parser.parse_args(argv)
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    from musclebench.registry import ENVIRONMENTS

    names = [name for name in args.agents.split(",") if name]
    env_ids = [env_id for env_id in args.envs.split(",") if env_id]
    if env_ids:
        if not args.out.is_file():
            raise SystemExit(f"--envs updates an existing recording; {args.out} does not exist")
        known = {entry.id for entry in ENVIRONMENTS}
        unknown = [env_id for env_id in env_ids if env_id not in known]
        if unknown:
            raise SystemExit(f"--envs names ids the registry does not hold: {', '.join(unknown)}")
        data = json.loads(args.out.read_text())
        data["envs"].update({env_id: {**record_env(env_id), "machine": machine()} for env_id in env_ids})
        args.out.write_text(json.dumps(data, indent=None, separators=(",", ":")) + "\n")
        print(f"wrote {args.out}: {len(env_ids)} envs recorded again")
        return
    if args.this_machine:
        data = json.loads(args.out.read_text())
        here = machine()
        for name in names:
            entry = data["agents"][name]
            entry["at_first_update"] = record_agent_start(name, entry)
            kept = [r for r in entry.get("other_machines", []) if r["machine"] != here]
            if all(r["machine"] != here for r in agent_records({**entry, "other_machines": kept}, data["machine"])):
                entry["other_machines"] = [*kept, record_agent_here(name, entry)]
        args.out.write_text(json.dumps(data, indent=None, separators=(",", ":")) + "\n")
        print(f"wrote {args.out}: {len(names)} agents recorded at their first update and on this machine kind")
        return
    if args.agents_only:
        if not args.out.is_file():
            raise SystemExit(f"--agents-only updates an existing recording; {args.out} does not exist")
        data = json.loads(args.out.read_text())
        data["agents"].update({name: {**record_agent(name), "machine": machine()} for name in names})
        args.out.write_text(json.dumps(data, indent=None, separators=(",", ":")) + "\n")
        print(f"wrote {args.out}: {len(data['agents'])} agents recorded again")
        return
    env_ids = [entry.id for entry in ENVIRONMENTS]
    data = record_all(env_ids, names)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(data, indent=None, separators=(",", ":")) + "\n")
    print(f"wrote {args.out}: {len(data['envs'])} envs, {len(data['agents'])} agents")


if __name__ == "__main__":
    main()
