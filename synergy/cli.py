"""Command line of the DynSyn representation: ``python -m synergy``, the same as ``python -m agents.dynsyn``.

    PROG generate --env musclebench/LegsWalk-v0 [--groups K] [--steps N] [--seed S] --out FILE.json
    PROG sweep --env musclebench/LegsWalk-v0 --groups 10 20 30 [--steps N] --out-dir DIR
    PROG analyze --env musclebench/MyoLegsWalk-v0 --out DIR [--steps N] [--seeds 10] [--workers 2]
"""
from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from synergy.similarity import SIMILARITIES

SIMILARITY_CHOICES = tuple(SIMILARITIES)
PROG = "python -m synergy"


def _rollout_frames(args: argparse.Namespace) -> int:
    """The frames the rollout will take: ``--steps`` or the model's default (for the progress bar)."""
    from synergy.parameters import MODEL_DEFAULTS, STEPS

    defaults = MODEL_DEFAULTS.get(_model_key(args.env))
    return args.steps if args.steps is not None else (defaults.steps if defaults is not None else STEPS)


def _with_rollout_bar(args: argparse.Namespace, run) -> tuple[Any, float]:
    """``run(progress)`` under a progress bar of the rollout's frames; (its result, seconds)."""
    from tqdm import tqdm

    start = time.perf_counter()
    with tqdm(total=_rollout_frames(args), unit="frame", desc=f"rollout {args.env}", disable=args.quiet,
              mininterval=1.0) as bar:
        result = run(bar.update)
    return result, time.perf_counter() - start


def _generate(args: argparse.Namespace) -> int:
    from synergy.generate import generate

    grouping, seconds = _with_rollout_bar(args, lambda progress: generate(
        args.env, groups=args.groups, steps=args.steps, seed=args.seed, amplitude=args.amplitude,
        period=args.period, restarts=args.restarts, action=args.action, similarity=args.similarity,
        progress=progress,
    ))
    path = grouping.save(args.out)
    print(
        f"{grouping.env}: {grouping.n_muscles} muscles in {grouping.n_groups} groups (loss {grouping.loss:.6g}), "
        f"{grouping.params['steps']} frames, {seconds:.1f} s -> {path}"
    )
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from pathlib import Path

    from synergy.generate import generate_sweep
    from synergy.store import sweep_filename

    groupings, seconds = _with_rollout_bar(args, lambda progress: generate_sweep(
        args.env, args.groups, steps=args.steps, seed=args.seed, restarts=args.restarts, progress=progress,
    ))
    out = Path(args.out_dir)
    for grouping in groupings:
        path = grouping.save(out / sweep_filename(grouping.model, grouping.n_groups))
        print(f"{grouping.env}: {grouping.n_muscles} muscles in {grouping.n_groups} groups "
              f"(loss {grouping.loss:.6g}) -> {path}")
    print(f"{len(groupings)} groupings from one rollout of {_rollout_frames(args)} frames in {seconds:.1f} s "
          "(rollout, similarity and every clustering)")
    return 0


def _analyze(args: argparse.Namespace) -> int:
    from synergy import analysis

    summary = analysis.analyze(
        args.env, args.out, max_steps=args.steps, seeds=args.seeds, workers=args.workers, groups=args.groups,
        k_max=args.k_max, criterion_restarts=args.criterion_restarts, similarity=args.similarity,
        progress=not args.quiet,
    )
    print(analysis.summary_markdown(summary))
    return 0


def _model_key(env_id: str) -> str:
    from musclebench import registry

    return registry.get(env_id).model


def parser(prog: str = PROG) -> argparse.ArgumentParser:
    doc = __doc__.replace("    PROG ", f"    {prog} ")
    top = argparse.ArgumentParser(prog=prog, description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = top.add_subparsers(dest="command", required=True)

    gen = sub.add_parser("generate", help="generate a muscle grouping (Algorithm 1) and write it as JSON")
    gen.add_argument("--env", required=True, help="environment id, e.g. musclebench/MyoLegsWalk-v0")
    gen.add_argument("--groups", type=int, default=None, help="number of groups N_g (default: Table A.3)")
    gen.add_argument("--steps", type=int, default=None, help="rollout frames N_s (default 500000)")
    gen.add_argument("--seed", type=int, default=0, help="seed of the rollout and of the k-medoids restarts (default 0)")
    gen.add_argument("--amplitude", type=float, default=None, help="joint velocity amplitude A_c (default: Table A.3)")
    gen.add_argument("--period", type=int, default=None, help="frames between velocity draws T (default 10)")
    gen.add_argument("--restarts", type=int, default=20, help="k-medoids restarts (lowest loss kept)")
    gen.add_argument("--action", type=float, default=0.0, help="policy action held on every muscle (default 0: excitation 0.0759)")
    gen.add_argument("--similarity", choices=SIMILARITY_CHOICES, default="cosine",
                     help="cosine: Equation 3 (default); pearson: lengths centred per segment first")
    gen.add_argument("--out", required=True, help="output JSON file")
    gen.add_argument("--quiet", action="store_true", help="no progress bar")
    gen.set_defaults(func=_generate)

    swp = sub.add_parser("sweep", help="one rollout clustered for several numbers of groups (Figure 7a), "
                                       "one <model>_k<K>.json each")
    swp.add_argument("--env", required=True, help="environment id, e.g. musclebench/LegsWalk-v0")
    swp.add_argument("--groups", type=int, nargs="+", required=True, help="numbers of groups K")
    swp.add_argument("--steps", type=int, default=None, help="rollout frames N_s (default 500000)")
    swp.add_argument("--seed", type=int, default=0, help="seed of the rollout and of the k-medoids restarts (default 0)")
    swp.add_argument("--restarts", type=int, default=20, help="k-medoids restarts (lowest loss kept)")
    swp.add_argument("--out-dir", required=True, help="output folder (synergy/groupings to ship them)")
    swp.add_argument("--quiet", action="store_true", help="no progress bar")
    swp.set_defaults(func=_sweep)

    ana = sub.add_parser("analyze", help="stability, convergence, cluster-count and t-SNE figures")
    ana.add_argument("--env", required=True, help="environment id, e.g. musclebench/MyoLegsWalk-v0")
    ana.add_argument("--out", required=True, help="output folder for the PNG figures and summary")
    ana.add_argument("--steps", type=int, default=102_400, help="largest sample size (rollout frames per seed)")
    ana.add_argument("--seeds", type=int, default=10, help="independent rollouts, seeds 0..K-1 (default 10)")
    ana.add_argument("--workers", type=int, default=2, help="processes (one seed each at a time)")
    ana.add_argument("--groups", type=int, default=None, help="number of groups N_g (default: Table A.3)")
    ana.add_argument("--k-max", type=int, default=None, help="largest K of the cluster-count criterion (default n_muscles - 1)")
    ana.add_argument("--criterion-restarts", type=int, default=5, help="k-medoids restarts per K of the cluster-count criterion (default 5)")
    ana.add_argument("--similarity", choices=SIMILARITY_CHOICES, default="cosine",
                     help="cosine: Equation 3 (default); pearson: lengths centred per segment first")
    ana.add_argument("--quiet", action="store_true", help="no progress bars")
    ana.set_defaults(func=_analyze)
    return top


def main(argv: list[str] | None = None, prog: str = PROG) -> int:
    args = parser(prog).parse_args(argv)
    from musclebench.assets import AssetNotFoundError, quiet_spec_attach  # quiet: myo-sim's harmless warning

    try:
        with quiet_spec_attach():
            return args.func(args)
    except (KeyError, ValueError, TypeError, FileNotFoundError, AssetNotFoundError) as error:
        message = error.args[0] if isinstance(error, KeyError) and error.args else error
        print(f"error: {message}", file=sys.stderr)
        return 2
