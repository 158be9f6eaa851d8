"""The core install steps an environment and validates the boards without torch (run by .ci/run in its own venv)."""
import importlib.util
import subprocess
import sys

import gymnasium

import musclebench  # noqa: F401  (registers the ids)
import numpy as np

for package in ("torch", "stable_baselines3", "sklearn", "tensorboard"):
    assert importlib.util.find_spec(package) is None, f"the core install brought {package}"

env = gymnasium.make("musclebench/MyoHandReorient100-v0")
obs, _ = env.reset(seed=0)
for _ in range(10):
    obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
    assert np.all(np.isfinite(obs)) and np.isfinite(reward)
    if terminated or truncated:
        env.reset()
env.close()
assert "torch" not in sys.modules, "stepping an env imported torch"

board_check = subprocess.run(["musclebench", "leaderboard", "validate", "--help"], capture_output=True, text=True)
assert board_check.returncode == 0, board_check.stderr
missing = subprocess.run(["musclebench", "evaluate", "sac"], capture_output=True, text=True)
assert missing.returncode == 2 and "musclebench[agents]" in missing.stderr, missing.stderr
print("env-only install: MyoHandReorient100-v0 steps without torch; the front door names the agents extra")
