"""What the walk reward pays for standing, for the stride start and for a human gait, per step.

    python benchmarks/standing_optimum.py [--env musclebench/LegsWalk-v0] [--steps 1000] [--frame-step 1]

Evaluates the env's own reward (its terms and weights, ``WalkEnv.evaluate_reward_terms``) on
states written kinematically, without physics, for ``--steps`` control steps with the gait phase
advancing one step at a time:

- ``standing pose, held still``: the standing start's pose (no noise), velocity zero, for
  every step;
- ``standing start`` and ``stride start``: the reset state of ``start="stand"`` and of the
  default start (step 0 only: what each start offers at once);
- ``gait replay``: the shipped motion-capture gait cycle (``walking_gait.npz``, the first nq
  coordinates, the central-difference velocities FullBody-Gait uses, the cycle repeated
  forward), from each start frame of the cycle (every ``--frame-step``-th): the mean per step
  over the replay; printed as min / max over the start frames and at the stride start's frame
  (the hip reference's phase 0), with the env's hip period and with the gait's own period.

Legs bodies only (the gait cycle is MS-Human-700's). Prints one table; docs/decisions.md quotes
it ("The walks' standing optimum").
"""
from __future__ import annotations

import argparse

import gymnasium
import mujoco
import numpy as np

import musclebench  # noqa: F401  (registers the ids)
from musclebench.envs.gait import GaitReference
from musclebench.envs.walk_bodies import satisfy_joint_couplings


def _reward_of_state(env, step: int) -> float:
    """The env's reward for the state in ``env.data`` at step ``step`` (no termination)."""
    mujoco.mj_forward(env.model, env.data)
    env._after_physics()
    env.step_count = step
    env._terminated = False
    return env._reward.compute(env._write_reward_terms)


def _set_reference(env) -> None:
    """Take the state in ``env.data`` as the reset state (reference rotation and heading)."""
    mujoco.mj_kinematics(env.model, env.data)
    env._root_quat0[:] = env.data.xquat[env._root_id]


def standing_held(env, steps: int) -> float:
    data = env.data
    data.qpos[:] = env._standing_qpos
    data.qvel[:] = 0.0
    _set_reference(env)
    return float(np.mean([_reward_of_state(env, t) for t in range(steps)]))


def start_reward(env_id: str, start: str, seed: int = 0) -> float:
    env = gymnasium.make(env_id, start=start).unwrapped
    env.reset(seed=seed)
    reward = _reward_of_state(env, 0)
    env.close()
    return reward


def gait_replay(env, reference: GaitReference, start_frame: int, steps: int) -> float:
    """Mean reward per step of the gait cycle replayed from ``start_frame`` at the env's control step."""
    model, data = env.model, env.data
    nq = model.nq
    qpos, qvel = np.empty(reference.nq), np.empty(reference.nq)
    rewards = []
    for t in range(steps):
        time = (start_frame + t) / reference.framerate
        reference.qpos_at(time, out=qpos)
        reference.qvel_at(time, out=qvel)
        data.qpos[:] = qpos[:nq]
        data.qvel[:] = qvel[:nq]
        satisfy_joint_couplings(model, data.qpos)
        if t == 0:
            _set_reference(env)
        rewards.append(_reward_of_state(env, t))
    return float(np.mean(rewards))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="musclebench/LegsWalk-v0")
    parser.add_argument("--steps", type=int, default=1000, help="control steps per held pose or replay")
    parser.add_argument("--frame-step", type=int, default=1, help="replay from every n-th frame of the cycle")
    args = parser.parse_args(argv)
    if args.steps < 1 or args.frame_step < 1:
        parser.error("--steps and --frame-step must be positive")
    env = gymnasium.make(args.env).unwrapped
    if env.body.stride != "gait_cycle":
        parser.error(f"{args.env} is not a walk of a gait-cycle body (Legs): the gait cycle does not apply")
    reference = GaitReference.from_file()
    hip_period = env.hip_period
    rows = [
        ("standing pose, held still", standing_held(env, args.steps)),
        ("standing start (start='stand'), step 0", start_reward(args.env, "stand")),
        (f"stride start (start='stride', frame {env.stride_frame}), step 0", start_reward(args.env, "stride")),
    ]
    frames = range(0, reference.n_frames, args.frame_step)
    for period in (hip_period, reference.n_frames):
        replay_env = gymnasium.make(args.env, hip_period=period).unwrapped
        per_frame = {k: gait_replay(replay_env, reference, k, args.steps) for k in frames}
        if env.stride_frame not in per_frame:
            per_frame[env.stride_frame] = gait_replay(replay_env, reference, env.stride_frame, args.steps)
        replay_env.close()
        values = np.array(list(per_frame.values()))
        label = f"gait replay, hip period {period} steps"
        rows.append((f"{label}: min over {len(per_frame)} start frames", float(values.min())))
        rows.append((f"{label}: max over {len(per_frame)} start frames", float(values.max())))
        rows.append((f"{label}: from the stride frame {env.stride_frame} (phase 0)", per_frame[env.stride_frame]))
    env.close()
    print(f"{args.env}: reward per step, {args.steps} steps (weights {env.reward_weights})")
    print("| state | reward per step |")
    print("|---|---|")
    for label, value in rows:
        print(f"| {label} | {value:.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
