"""The single table of musclebench environment ids.

Registration with Gymnasium, the env cards in ``docs/``, the tests and the benchmarks all
iterate over :data:`ENVIRONMENTS`; nothing else lists the ids.
"""
from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium

NAMESPACE = "musclebench"

VERSION_POLICY = (
    "musclebench is unreleased: until its first release a `-v0` may still change in place "
    "(each such change is listed here). From the first release on, an id's version is bumped "
    "whenever its behaviour changes (observation, reward, termination, reset, model), as "
    "Gymnasium does, and the change is listed under the new version."
)
"""How ids are versioned; printed in every env card above its version history."""

FIRST_VERSION = "First version (unreleased)."

MYOLEGS_STRIDE_START = (
    " Changed in place before the first release: the walk starts as MyoSuite's does, from its walk "
    "keyframe 2 (the right leg in mid-swing, 1.5 m/s forward; `start=\"stride\"`); it started standing "
    "still (the standing pose, U(±0.01) rad on the joints), which is now `start=\"stand\"`."
)
LEGS_STRIDE_START = (
    " Changed in place before the first release: the walk starts in a stride, from a frame of the shipped "
    "gait cycle with its velocities (`start=\"stride\"`); it started standing still (the standing pose, "
    "U(±0.01) rad on the joints), which is now `start=\"stand\"`."
)


@dataclasses.dataclass(frozen=True)
class EnvironmentEntry:
    """One row of the registry.

    ``name`` is the id without namespace and version (``MyoLegsWalk``); ``paper_name`` the task
    as the paper labels it; ``model`` the key of the musculoskeletal model, shared by tasks
    that use the same body (DynSyn groupings are keyed by it); ``standard`` is the id whose
    representation and configuration a generalization task reuses (itself for standard tasks).
    ``history`` lists ``(version, change)`` pairs, oldest first; the last names the current
    version (see :data:`VERSION_POLICY`).
    """

    name: str
    paper_name: str
    entry_point: str
    model: str
    n_muscles: int
    observation_size: int
    max_episode_steps: int
    kwargs: dict[str, Any] = dataclasses.field(default_factory=dict)
    aliases: tuple[str, ...] = ()
    standard: str | None = None
    slow: bool = False  # too costly for the per-commit test matrix (e.g. the 700-muscle body)
    history: tuple[tuple[str, str], ...] = (("v0", FIRST_VERSION),)

    @property
    def id(self) -> str:
        return f"{NAMESPACE}/{self.name}-v0"

    @property
    def standard_id(self) -> str:
        return self.id if self.standard is None else f"{NAMESPACE}/{self.standard}-v0"

    @property
    def all_ids(self) -> tuple[str, ...]:
        return (self.id, *(f"{NAMESPACE}/{alias}-v0" for alias in self.aliases))


ENVIRONMENTS: tuple[EnvironmentEntry, ...] = (
    EnvironmentEntry(
        name="MyoLegsWalk",
        paper_name="MyoLegs-Walk",
        entry_point="musclebench.envs.walk:WalkEnv",
        model="myolegs",
        n_muscles=80,
        observation_size=403,
        max_episode_steps=1000,
        kwargs={"body": "myolegs"},
        history=(("v0", FIRST_VERSION + MYOLEGS_STRIDE_START),),
    ),
    EnvironmentEntry(
        name="MyoLegsWalkHilly",
        paper_name="MyoLegs-Walk-Hilly",
        entry_point="musclebench.envs.walk:WalkEnv",
        model="myolegs",
        n_muscles=80,
        observation_size=403,
        max_episode_steps=1000,
        kwargs={"body": "myolegs", "terrain": "hilly"},
        standard="MyoLegsWalk",
        history=(("v0", FIRST_VERSION + " Changed in place before the first release: the body starts with "
                  "its feet 2 mm above the terrain under them (it was raised by the highest terrain cell "
                  "within 0.4 m of the start, leaving the feet 5 cm in the air)." + MYOLEGS_STRIDE_START),),
    ),
    EnvironmentEntry(
        name="MyoLegsWalkRough",
        paper_name="MyoLegs-Walk-Rough",
        entry_point="musclebench.envs.walk:WalkEnv",
        model="myolegs",
        n_muscles=80,
        observation_size=403,
        max_episode_steps=1000,
        kwargs={"body": "myolegs", "terrain": "rough"},
        standard="MyoLegsWalk",
        history=(("v0", FIRST_VERSION + " Changed in place before the first release: the body starts with "
                  "its feet 2 mm above the terrain under them (it was raised by the highest bump within "
                  "0.4 m of the start, up to 6 cm)." + MYOLEGS_STRIDE_START),),
    ),
    EnvironmentEntry(
        name="MyoHandReorient100",
        paper_name="MyoHand-Reorient100",
        entry_point="musclebench.envs.reorient:ReorientEnv",
        model="myohand",
        n_muscles=39,
        observation_size=200,
        max_episode_steps=50,
    ),
    # -- MS-Human-700 family: Legs-Walk (flat, Fast, Diagnal), Arm-Locate, FullBody-Gait --
    EnvironmentEntry(
        name="LegsWalk",
        paper_name="Legs-Walk",
        entry_point="musclebench.envs.walk:WalkEnv",
        model="legs",
        n_muscles=100,
        observation_size=488,
        max_episode_steps=1000,
        kwargs={"body": "legs", "action_regularization_weight": 0.0},
        history=(("v0", FIRST_VERSION + LEGS_STRIDE_START),),
    ),
    EnvironmentEntry(
        name="LegsWalkFast",
        paper_name="Legs-Walk-Fast",
        entry_point="musclebench.envs.walk:WalkEnv",
        model="legs",
        n_muscles=100,
        observation_size=488,
        max_episode_steps=1000,
        kwargs={"body": "legs", "action_regularization_weight": 0.0, "target_forward_velocity": 3.0},
        standard="LegsWalk",
        history=(("v0", FIRST_VERSION + LEGS_STRIDE_START),),
    ),
    EnvironmentEntry(
        name="LegsWalkDiagnal",  # the paper's spelling
        paper_name="Legs-Walk-Diagnal",
        entry_point="musclebench.envs.walk:WalkEnv",
        model="legs",
        n_muscles=100,
        observation_size=488,
        max_episode_steps=1000,
        kwargs={"body": "legs", "action_regularization_weight": 0.0, "target_lateral_velocity": 1.2},
        aliases=("LegsWalkDiagonal",),
        standard="LegsWalk",
        history=(("v0", FIRST_VERSION + LEGS_STRIDE_START),),
    ),
    EnvironmentEntry(
        name="ArmLocate",
        paper_name="Arm-Locate",
        entry_point="musclebench.envs.locate:LocateEnv",
        model="arm",
        n_muscles=81,
        observation_size=442,
        max_episode_steps=200,
        history=(("v0", FIRST_VERSION + " Changed in place before the first release (its leaderboard was "
                  "empty): the orientation in R_o and in the observation is the bottle's tilt, invariant to "
                  "rotation about the world vertical (paper, Appendix B), and the target's two offsets are "
                  "drawn on the two tilt angles; it was the bottle's x and y hinge angles, of which the y "
                  "hinge turns the lying bottle about the vertical. Then, also in place (the board still "
                  "empty), `info` gained `is_success` (the bottle within 0.025 m and 0.262 rad of the target) "
                  "and `drop` (the bottle off the table), which the harness's task metrics read; observation, "
                  "reward, termination and reset are unchanged (the env's behaviour record is bit-identical "
                  "apart from the two keys)."),),
    ),
    EnvironmentEntry(
        name="FullBodyGait",
        paper_name="FullBody-Gait",
        entry_point="musclebench.envs.gait:GaitEnv",
        model="fullbody",
        n_muscles=700,
        observation_size=2971,
        max_episode_steps=3000,
        slow=True,
    ),
    # -- Ostrich-Run --
    EnvironmentEntry(
        name="OstrichRun",
        paper_name="Ostrich-Run",
        entry_point="musclebench.envs.ostrich:OstrichRunEnv",
        model="ostrich",
        n_muscles=120,
        observation_size=596,
        max_episode_steps=1000,
    ),
)


class UnknownEnvironmentError(KeyError):
    """An environment id that the registry does not know."""

    def __str__(self) -> str:  # KeyError would print the repr of the message
        return str(self.args[0])


def entries() -> tuple[EnvironmentEntry, ...]:
    return ENVIRONMENTS


def ids() -> tuple[str, ...]:
    return tuple(entry.id for entry in ENVIRONMENTS)


def get(env_id: str) -> EnvironmentEntry:
    """The registry entry of an id (with or without the ``musclebench/`` namespace and ``-v0``)."""
    key = env_id.split(":", 1)[-1]
    for entry in ENVIRONMENTS:
        names = set(entry.all_ids) | {entry.name, *entry.aliases}
        names |= {i.split("/", 1)[1] for i in entry.all_ids}
        if key in names:
            return entry
    raise UnknownEnvironmentError(
        f"unknown musclebench environment {env_id!r}; known ids: {', '.join(ids())}"
    )


def model_provenance(env_id: str) -> dict[str, Any]:
    """The ``assets`` provenance a result of ``env_id`` records of its model, as of this process:
    which asset folders the model is built from, their digests and verification status, or its
    myo-sim version and XML digest (:func:`musclebench.models.provenance.model_provenance`, where
    each model key declares its folders)."""
    from musclebench.models.provenance import model_provenance as of_model

    return of_model(get(env_id).model)


def register_all() -> None:
    """Register every id (and alias) with Gymnasium; safe to call more than once."""
    for entry in ENVIRONMENTS:
        for env_id in entry.all_ids:
            if env_id in gymnasium.registry:
                continue
            gymnasium.register(
                id=env_id,
                entry_point=entry.entry_point,
                max_episode_steps=entry.max_episode_steps,
                kwargs=dict(entry.kwargs),
            )
