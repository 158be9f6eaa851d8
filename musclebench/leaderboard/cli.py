"""``python -m musclebench.leaderboard validate|submit|render|init``."""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from musclebench.leaderboard.boards import init_boards, submit
from musclebench.leaderboard.paths import default_boards_dir
from musclebench.leaderboard.render import render
from musclebench.leaderboard.schema import MIN_BOARD_STEPS, ValidationError
from musclebench.leaderboard.validate import validate_paths

DESCRIPTION = "Leaderboards: the schema of a result entry, validation, submission and rendering."


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m musclebench.leaderboard", description=DESCRIPTION)
    boards_help = ("leaderboard folder (default: leaderboards/, the shipped boards, which take no entry under "
                   f"{MIN_BOARD_STEPS:,} steps per seed; a folder of your own takes any)")
    parser.add_argument("--boards", type=Path, default=None, help=boards_help)
    commands = parser.add_subparsers(dest="command", required=True)
    validate_cmd = commands.add_parser("validate", help="check boards or result files")
    validate_cmd.add_argument("paths", nargs="*", type=Path, help="default: every leaderboards/*.yaml")
    submit_cmd = commands.add_parser("submit", help="validate a result and merge it into its board")
    submit_cmd.add_argument("result", type=Path, help="a result entry written by python -m agents.evaluate")
    render_cmd = commands.add_parser("render", help="write docs/leaderboards.md and the figures")
    render_cmd.add_argument("--docs", type=Path, default=None, help="docs folder (default: docs/)")
    init_cmd = commands.add_parser("init", help="create an empty board for every registry id that has none")
    for command in (validate_cmd, submit_cmd, render_cmd, init_cmd):  # also after the command
        command.add_argument("--boards", type=Path, default=argparse.SUPPRESS, help=boards_help)
    args = parser.parse_args(argv)
    boards_dir = args.boards or default_boards_dir()
    try:
        if args.command == "validate":
            paths = args.paths or sorted(boards_dir.glob("*.yaml"))
            if not paths:
                print(f"no leaderboard files in {boards_dir}", file=sys.stderr)
                return 1
            problems = validate_paths(paths)
            for p in problems:
                print(p, file=sys.stderr)
            if problems:
                print(f"{len(problems)} problem(s) in {len(paths)} file(s)", file=sys.stderr)
                return 1
            print(f"{len(paths)} file(s) valid")
        elif args.command == "submit":
            path = submit(args.result, boards_dir)
            print(f"added {args.result} to {path}")
        elif args.command == "render":
            print(f"wrote {render(boards_dir, args.docs)}")
        elif args.command == "init":
            for path in init_boards(boards_dir):
                print(f"created {path}")
    except ValidationError as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0
