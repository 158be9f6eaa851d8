"""``musclebench <command> ...``: one console command in front of the project's tools.

=================  ===================================================  ==========================
command            the same as                                          needs
=================  ===================================================  ==========================
``evaluate``       ``python -m agents.evaluate`` (train, evaluate,      ``musclebench[agents]``
                   score: the harness)
``leaderboard``    ``python -m musclebench.leaderboard``                the core install
``synergy``        ``python -m synergy`` (DynSyn's representation)      ``musclebench[synergy]``
``cards``          ``python -m musclebench.cards`` (the env cards)      the core install
=================  ===================================================  ==========================

Each command is imported only when it is asked for, so ``musclebench leaderboard validate`` runs
on the core install, without torch. A command whose extra is missing ends in one line naming the
extra to install (exit status 2), not in a traceback.
"""
from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Sequence

# command -> (module, what it does, the extra its imports need)
COMMANDS: dict[str, tuple[str, str, str | None]] = {
    "evaluate": ("harness.cli", "train, evaluate and score an agent (python -m agents.evaluate)", "agents"),
    "leaderboard": ("musclebench.leaderboard.cli", "validate, submit and render leaderboards", None),
    "synergy": ("synergy.cli", "generate and analyze DynSyn's representation", "synergy"),
    "cards": ("musclebench.cards", "write the environment cards", None),
}
# Third-party packages that only an extra brings: a missing one is an install to do, not a bug.
EXTRA_PACKAGES = {
    "torch": "agents", "stable_baselines3": "agents", "tensorboard": "agents", "threadpoolctl": "agents",
    "kmedoids": "synergy", "sklearn": "synergy", "ray": "ray",
}


def usage() -> str:
    width = max(map(len, COMMANDS))
    lines = ["usage: musclebench <command> [options]   (musclebench <command> --help for its options)", "", "commands:"]
    lines += [f"  {name:<{width}}  {what}" for name, (_module, what, _extra) in COMMANDS.items()]
    return "\n".join(lines)


def _command_main(name: str) -> Callable[..., int]:
    module = importlib.import_module(COMMANDS[name][0])
    return module.main


def _missing_extra(error: ModuleNotFoundError) -> str | None:
    top = (error.name or "").partition(".")[0]
    return EXTRA_PACKAGES.get(top)


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ("-h", "--help"):
        print(usage())
        return 0 if args else 2
    name, rest = args[0], args[1:]
    if name not in COMMANDS:
        print(f"musclebench: unknown command {name!r}; choose one of {', '.join(COMMANDS)}", file=sys.stderr)
        return 2
    try:
        command = _command_main(name)
        if name == "synergy":
            return int(command(rest, prog="musclebench synergy") or 0)
        return int(command(rest) or 0)
    except ModuleNotFoundError as error:
        extra = _missing_extra(error)
        if extra is None:
            raise
        print(
            f"musclebench {name}: needs the package {error.name!r}, which the core install leaves out; "
            f"install the extra: pip install 'musclebench[{extra}]'",
            file=sys.stderr,
        )
        return 2


if __name__ == "__main__":
    sys.exit(main())
