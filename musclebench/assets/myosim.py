"""myo-sim's models (MyoLegs, MyoHand) and the one way to silence its harmless attach warning.

myo-sim composes its models from specs attached without a prefix. MuJoCo then warns
"Attaching a spec with an empty prefix ..." once through its C warning hook when the spec is
attached (printed to stderr) and again as a Python ``UserWarning`` on every ``compile()`` or
``to_xml()`` of the spec. :func:`quiet_spec_attach` drops exactly that message, inside a block,
and nothing else: no filter is installed for the whole process.
"""
from __future__ import annotations

import contextlib
import warnings
from collections.abc import Iterator
from typing import TYPE_CHECKING

from musclebench.assets.constants import MYO_SIM_HINT, MYO_SIM_MODELS
from musclebench.assets.errors import AssetNotFoundError, UnknownAssetError

if TYPE_CHECKING:
    import mujoco

EMPTY_PREFIX_WARNING = "Attaching a spec with an empty prefix"


@contextlib.contextmanager
def quiet_spec_attach() -> Iterator[None]:
    """Within the block, MuJoCo's empty-prefix warning is dropped, both from its C warning
    hook and as a Python ``UserWarning``; every other warning still reaches the user.

    Wrap the ``load_myo_sim_spec`` / ``spec.compile()`` / ``spec.to_xml()`` of a myo-sim model::

        with assets.quiet_spec_attach():
            model = spec.compile()
    """
    import mujoco

    previous = mujoco.get_mju_user_warning()

    def handler(message: str) -> None:
        if message.startswith(EMPTY_PREFIX_WARNING):
            return
        if previous is not None:
            previous(message)
        else:
            warnings.warn(message, UserWarning, stacklevel=2)

    mujoco.set_mju_user_warning(handler)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=EMPTY_PREFIX_WARNING, category=UserWarning)
            yield
    finally:
        mujoco.set_mju_user_warning(previous)


def load_myo_sim_spec(name: str) -> mujoco.MjSpec:
    """The uncompiled ``MjSpec`` of a myo-sim model (``"myolegs"`` or ``"myohand"``).

    Compile it inside :func:`quiet_spec_attach` to keep MuJoCo's empty-prefix warning out.

    Raises:
        UnknownAssetError: ``name`` is not one of :data:`MYO_SIM_MODELS`.
        AssetNotFoundError: ``myo-sim`` is missing or cannot build the model.
    """
    if name not in MYO_SIM_MODELS:
        raise UnknownAssetError(name, MYO_SIM_MODELS)
    source = "myo-sim package (myo_sim.load_spec)"
    try:
        import myo_sim
    except ImportError as exc:
        raise AssetNotFoundError(
            name, [(source, f"not importable: {exc}")], hint=MYO_SIM_HINT
        ) from exc
    source = f"myo-sim {getattr(myo_sim, '__version__', '?')} (myo_sim.load_spec({name!r}))"
    try:
        with quiet_spec_attach():
            return myo_sim.load_spec(name)
    # myo-sim reports missing files, unknown names and MuJoCo parse errors with these.
    except (ImportError, OSError, ValueError, KeyError, RuntimeError) as exc:
        raise AssetNotFoundError(
            name, [(source, f"{type(exc).__name__}: {exc}")], hint=MYO_SIM_HINT
        ) from exc
