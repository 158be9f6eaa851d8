"""The grouping of a model for a given number of groups: shipped, cached, or generated once.

DynSyn's cluster-count ablation (paper Section 5, Figure 7a) trains on the representation of
Algorithm 1 for another number of groups K than the model's N_g. :func:`grouping_for` finds it
in this order:

1. the shipped grouping of the model (``synergy/groupings/<model>.json``) when K is its N_g, or a
   shipped sweep file ``synergy/groupings/<model>_k<K>.json`` (made by ``python -m synergy sweep``),
   when the generation parameters asked for are the ones those files were made with (the model's
   Table A.3 defaults, 5e5 frames, seed 0);
2. the per-user cache, ``<musclebench cache>/groupings/<model>_k<K>_<key>.json``, where ``<key>``
   is :func:`cache_key` of the generation parameters (``$MUSCLEBENCH_CACHE`` or the platform's
   cache folder, as for the downloaded models);
3. otherwise Algorithm 1 runs (``synergy.generate``; minutes at 5e5 frames, a progress message
   says so) and the result is written atomically into the cache, under a lock, so that the
   seeds of one harness run that start together generate it once.

Every file found is checked against what was asked (model, muscles, K, parameters); a cached file
that is not a valid grouping or does not match is regenerated.
"""
from __future__ import annotations

import hashlib
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from synergy.grouping import Grouping, GroupingFileError, default_path
from synergy.parameters import RESTARTS, check_group_count, defaults_for

GENERATION_SEED = 0  # the seed of the shipped groupings
LOCK_TIMEOUT_S = 4 * 3600.0  # another process may be generating the same grouping (minutes, on a busy machine hours)


def sweep_filename(model_key: str, n_groups: int) -> str:
    """The file name of a shipped sweep grouping: ``<model>_k<K>.json``."""
    return f"{model_key}_k{int(n_groups)}.json"


def shipped_sweep_path(model_key: str, n_groups: int):
    """A shipped sweep grouping (a ``Traversable`` inside the package ``synergy``; may not exist)."""
    return default_path(model_key).parent / sweep_filename(model_key, n_groups)


def generation_parameters(model_key: str, n_groups: int, steps: int | None = None, seed: int = GENERATION_SEED) -> dict[str, Any]:
    """Every parameter of Algorithm 1 that the grouping depends on, the model's defaults filled in."""
    base = defaults_for(model_key)
    return {
        "model": model_key,
        "groups": int(n_groups),
        "steps": int(base.steps if steps is None else steps),
        "seed": int(seed),
        "amplitude": float(base.amplitude),
        "period": int(base.period),
        "restarts": RESTARTS,
        "action": 0.0,
        "similarity": "cosine",
    }


def cache_key(parameters: dict[str, Any]) -> str:
    """First 12 hex characters of the sha256 of the parameters' canonical JSON."""
    canonical = json.dumps(parameters, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(canonical.encode()).hexdigest()[:12]


def cache_path(parameters: dict[str, Any]) -> Path:
    from musclebench.assets import cache_dir

    name = f"{parameters['model']}_k{parameters['groups']}_{cache_key(parameters)}.json"
    return cache_dir() / "groupings" / name


def _matches(grouping: Grouping, parameters: dict[str, Any], n_muscles: int) -> bool:
    params = grouping.params
    return (
        grouping.model == parameters["model"]
        and grouping.n_muscles == n_muscles
        and grouping.n_groups == parameters["groups"]
        and params.get("steps") == parameters["steps"]
        and params.get("seed") == parameters["seed"]
        and params.get("amplitude") == parameters["amplitude"]
        and params.get("period") == parameters["period"]
        and params.get("restarts") == parameters["restarts"]
        and params.get("action", 0.0) == parameters["action"]
        and "Equation 3" in str(params.get("similarity", ""))
    )


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def grouping_for(
    env_id: str,
    n_groups: int,
    *,
    steps: int | None = None,
    seed: int = GENERATION_SEED,
    say: Callable[[str], Any] | None = _say,
) -> tuple[Grouping, str]:
    """The grouping of the env's model into ``n_groups`` groups, and where it came from.

    ``steps`` is Algorithm 1's N_s (``None``: the model's, 5e5 frames); ``seed`` its seed. The
    second value is ``"shipped"``, ``"cache"`` or ``"generated"``. ``say`` receives the progress
    messages of a generation (``None``: silent).
    """
    from musclebench import registry
    from musclebench.fileio import exclusive_lock

    entry = registry.get(env_id)
    check_group_count(n_groups, entry.n_muscles, entry.id)
    parameters = generation_parameters(entry.model, n_groups, steps, seed)
    defaults = generation_parameters(entry.model, n_groups)
    if parameters == defaults:
        shipped = default_path(entry.model)
        for path in (shipped, shipped_sweep_path(entry.model, n_groups)):
            if path.is_file():
                grouping = Grouping.load(path)
                if _matches(grouping, parameters, entry.n_muscles):
                    return grouping, "shipped"
    path = cache_path(parameters)
    cached = _read_cached(path, parameters, entry.n_muscles)
    if cached is not None:
        return cached, "cache"
    with exclusive_lock(path.parent / ".locks" / f"{path.name}.lock", timeout=LOCK_TIMEOUT_S):
        cached = _read_cached(path, parameters, entry.n_muscles)  # another process may have made it meanwhile
        if cached is not None:
            return cached, "cache"
        grouping = _generate(entry.standard_id, parameters, say)
        grouping.save(path)
    return grouping, "generated"


def _read_cached(path: Path, parameters: dict[str, Any], n_muscles: int) -> Grouping | None:
    if not path.is_file():
        return None
    try:
        grouping = Grouping.load(path)
    except (GroupingFileError, FileNotFoundError):
        return None
    return grouping if _matches(grouping, parameters, n_muscles) else None


def _generate(env_id: str, parameters: dict[str, Any], say: Callable[[str], Any] | None) -> Grouping:
    from synergy.generate import generate

    steps = parameters["steps"]
    if say is not None:
        say(f"DynSyn: no {parameters['model']} grouping into {parameters['groups']} groups with these parameters "
            f"is shipped or cached; generating it (Algorithm 1, {steps:,} frames; about 5 minutes per 5e5 frames "
            f"on one core) into {cache_path(parameters)}")
    done = [0, 0]  # frames done, last tenth reported

    def progress(frames: int) -> None:
        done[0] += frames
        tenth = 10 * done[0] // max(steps, 1)
        if say is not None and tenth > done[1] and done[0] < steps:
            done[1] = tenth
            say(f"DynSyn: rollout {done[0]:,} of {steps:,} frames")

    start = time.perf_counter()
    grouping = generate(env_id, groups=parameters["groups"], steps=steps, seed=parameters["seed"], progress=progress)
    if say is not None:
        say(f"DynSyn: {grouping.n_muscles} muscles in {grouping.n_groups} groups, {time.perf_counter() - start:.0f} s")
    return grouping
