"""What each musculoskeletal model is built from, as a result records it (``assets`` of an entry).

The registry names every environment's model by a key (:attr:`musclebench.registry.EnvironmentEntry.model`);
this module declares, per key, the third-party folders of :mod:`musclebench.assets` that model
is built from, or that it is a ``myo-sim`` model. A new body declares its folders here, and the
harness records them through :func:`musclebench.registry.model_provenance` without a change of
its own.
"""
from __future__ import annotations

import hashlib
from typing import Any

import musclebench.assets as assets  # not `from musclebench import`: the registry imports this module

# Third-party asset folders each model key is built from (myo-sim models: none; their package is
# recorded instead). In the order a result lists them.
MODEL_ASSETS: dict[str, tuple[str, ...]] = {
    "myolegs": (),
    "myohand": (),
    "legs": (assets.MS_HUMAN_700, "motion"),  # the walks' stride start is a frame of the gait cycle
    "arm": (assets.MS_HUMAN_700,),
    "fullbody": (assets.MS_HUMAN_700, "motion"),
    "ostrich": ("ostrich",),
}


def model_provenance(model: str) -> dict[str, Any]:
    """Checksums of what a model is built from, as of this process (``assets`` of a result).

    * ``model`` and ``mujoco_version``.
    * a myo-sim model: under its key, ``source: myo-sim``, the myo-sim version and the sha256 of
      the model's XML as MuJoCo writes it (``MjSpec.to_xml()`` of
      :func:`musclebench.assets.load_myo_sim_spec`).
    * each downloaded folder of :data:`MODEL_ASSETS`: under its name, ``source:
      musclebench.assets``, the file count, :func:`musclebench.assets.asset_tree_digest` of
      :func:`musclebench.assets.asset_checksums` and ``verified``, which
      :func:`musclebench.assets.verification_status` gives (false when the files differ from the
      pinned ones or nothing pins them; docs/trust.md).

    A key that declares nothing records the first two alone.
    """
    import mujoco

    info: dict[str, Any] = {"model": model, "mujoco_version": mujoco.__version__}
    if model in assets.MYO_SIM_MODELS:
        import myo_sim

        with assets.quiet_spec_attach():
            xml = assets.load_myo_sim_spec(model).to_xml()
        info[model] = {
            "source": "myo-sim",
            "myo_sim_version": getattr(myo_sim, "__version__", "unknown"),
            "model_xml_sha256": hashlib.sha256(xml.encode()).hexdigest(),
        }
    for name in MODEL_ASSETS.get(model, ()):
        checksums = assets.asset_checksums(name)
        info[name] = {"source": "musclebench.assets", "files": len(checksums),
                      "tree_sha256": assets.asset_tree_digest(checksums)}
        info[name]["verified"] = bool(assets.verification_status().get(name, {}).get("verified", False))
    return info
