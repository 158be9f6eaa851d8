"""Environment cards: one Markdown page per registered id, generated from the registry and the env.

Each card carries the registry facts (paper name, model, sizes, episode length), the env
class's docstring (its observation and reward tables), the observation layout read from a
live instance (names, sizes, index ranges), the reward terms with their default weights, and
the constructor parameters with their defaults, and the id's version history. ``--images`` also renders each model in its
scene (``render_mode="rgb_array"``; needs ``MUJOCO_GL=egl`` or ``osmesa`` on a headless
machine).

    python -m musclebench.cards [--out docs/envs] [--images] [--env ID ...]
"""
from __future__ import annotations

import argparse
import inspect
import textwrap
from pathlib import Path

import gymnasium

import musclebench  # noqa: F401  (registers the ids)
from musclebench import registry


def _parameters(env_class: type, registry_kwargs: dict) -> list[tuple[str, str]]:
    """(name, default) of every constructor keyword argument, the registry's value where it sets one."""
    return [(name, repr(registry_kwargs.get(name, default))) for name, default in env_class.parameters().items()]


def card(entry: registry.EnvironmentEntry, image: str | None = None) -> str:
    """The Markdown card of one registry entry."""
    env = gymnasium.make(entry.id)
    base = env.unwrapped
    lines = [
        f"# {entry.paper_name} (`{entry.id}`)",
        "",
        "| | |",
        "|---|---|",
        f"| model | `{entry.model}` ({entry.n_muscles} muscles, nq={base.model.nq}, nv={base.model.nv}) |",
        f"| action | Box(-1, 1, ({entry.n_muscles},)), excitation = 1 / (1 + exp(-5 (a - 0.5))) |",
        f"| observation | {base.observation_layout.size} float32 values |",
        f"| control step | {base.dt} s ({base.frame_skip} x {base.model.opt.timestep:g} s physics steps) |",
        f"| episode | {entry.max_episode_steps} steps |",
        f"| class | `{entry.entry_point}` |",
    ]
    if entry.aliases:
        lines.append(f"| aliases | {', '.join(f'`musclebench/{a}-v0`' for a in entry.aliases)} |")
    if entry.standard is not None:
        lines.append(f"| generalization task of | `{entry.standard_id}` (reuses its representation) |")
    lines.append("")
    if image:
        lines += [f"![{entry.paper_name}]({image})", ""]
    doc = inspect.getdoc(type(base)) or ""
    lines += ["## Description", "", textwrap.dedent(doc), ""]
    lines += ["## Observation layout (from a live instance)", "", "| block | size | indices | content |", "|---|---|---|---|"]
    for name, size, indices, description in base.observation_layout.table():
        lines.append(f"| `{name}` | {size} | {indices} | {description} |")
    lines += ["", "## Reward terms (default weights)", "", "| term | signed weight | meaning |", "|---|---|---|"]
    for name, weight, description in base.reward_table():
        lines.append(f"| `{name}` | {weight:g} | {description} |")
    lines += [
        "",
        "`info` carries `reward_<term>` (the weighted, signed contribution) and `<term>` (the raw value) for every term, and `sim_unstable`.",
        "",
        "## Parameters (constructor keyword arguments)",
        "",
        "| name | default |",
        "|---|---|",
    ]
    for name, value in _parameters(type(base), entry.kwargs):
        lines.append(f"| `{name}` | `{value}` |")
    lines += ["", "```python", "import gymnasium, musclebench", f'env = gymnasium.make("{entry.id}")', "obs, info = env.reset(seed=0)", "```", ""]
    lines += ["## Version history", "", registry.VERSION_POLICY, "", "| version | change |", "|---|---|"]
    lines += [f"| {version} | {change} |" for version, change in entry.history]
    lines.append("")
    env.close()
    return "\n".join(lines)


def render_image(entry: registry.EnvironmentEntry, path: Path, steps: int = 5) -> None:
    """Save a picture of the model in its scene after a few zero-action steps."""
    import imageio.v3 as iio
    import numpy as np

    env = gymnasium.make(entry.id, render_mode="rgb_array", width=480, height=360)
    env.reset(seed=0)
    for _ in range(steps):
        env.step(np.zeros(entry.n_muscles, dtype=np.float32))
    frame = env.render()
    env.close()
    path.parent.mkdir(parents=True, exist_ok=True)
    iio.imwrite(path, frame)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Write the environment cards.")
    parser.add_argument("--out", type=Path, default=Path("docs/envs"))
    parser.add_argument("--images", action="store_true", help="render each model to docs/figures/envs/")
    parser.add_argument("--env", action="append", help="only this id (repeatable)")
    args = parser.parse_args(argv)
    entries = [registry.get(e) for e in args.env] if args.env else list(registry.entries())
    args.out.mkdir(parents=True, exist_ok=True)
    index = ["# Environments", "", "| paper task | id | muscles | observation | steps |", "|---|---|---|---|---|"]
    for entry in entries:
        image = None
        if args.images:
            image_path = args.out.parent / "figures" / "envs" / f"{entry.name}.png"
            render_image(entry, image_path)
        candidate = args.out.parent / "figures" / "envs" / f"{entry.name}.png"
        if candidate.exists():
            image = f"../figures/envs/{entry.name}.png"
        (args.out / f"{entry.name}.md").write_text(card(entry, image))
        index.append(
            f"| {entry.paper_name} | [`{entry.id}`]({entry.name}.md) | {entry.n_muscles} | {entry.observation_size} | {entry.max_episode_steps} |"
        )
        print(f"wrote {args.out / (entry.name + '.md')}")
    if not args.env:
        (args.out / "README.md").write_text("\n".join(index) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
