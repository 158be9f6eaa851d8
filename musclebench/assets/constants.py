"""Names, environment variables, hints and limits shared by the asset modules."""
from __future__ import annotations

ENV_ASSETS = "MUSCLEBENCH_ASSETS"
ENV_CACHE = "MUSCLEBENCH_CACHE"
ENV_URL = "MUSCLEBENCH_ASSET_URL"
DEFAULT_URL = "https://raw.githubusercontent.com"

MS_HUMAN_700 = "ms_human_700"
ASSET_NAMES: tuple[str, ...] = (MS_HUMAN_700, "ostrich", "motion")
MYO_SIM_MODELS: tuple[str, ...] = ("myolegs", "myohand")

OVERRIDE_HINT = (
    f"To use a local copy, set {ENV_ASSETS}=<folder laid out like the mirror: "
    "ms_human_700/, ostrich/, motion/>: a copy of the files the manifest musclebench_assets/upstream.json "
    "lists (source, size and digests of each), fetched once on a machine with network access (README, "
    "'Third-party models')."
)
MYO_SIM_HINT = "Install or repair the package with: pip install 'myo-sim>=0.2.3'."

# Files whose absence means a folder is not the asset at all (a wrong override, a broken
# cache), checked so that the user gets this module's error instead of a MuJoCo parse error.
_REQUIRED_FILES: dict[str, tuple[str, ...]] = {
    MS_HUMAN_700: (
        "MS-Human-700.xml",
        "MS-Human-700-Locomotion.xml",
        "MS-Human-700-Manipulation.xml",
        "scene.xml",
    ),
    "ostrich": ("ostrich.xml",),
    "motion": ("walking_gait.npz",),
}

_COMPLETE = ".complete"
_LOCKS = ".locks"
_TIMEOUT_S = 60.0
_ATTEMPTS = 3
_LOCK_TIMEOUT_S = 1800.0  # another process may be downloading ~60 MB over a slow link
_CHUNK = 1 << 20
