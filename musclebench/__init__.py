"""musclebench: benchmark environments for motor control of overactuated musculoskeletal systems.

Importing the package registers every environment with Gymnasium as
``musclebench/<Name>-v0`` (see :mod:`musclebench.registry`)::

    import gymnasium
    env = gymnasium.make("musclebench:musclebench/MyoLegsWalk-v0")
"""
from importlib.metadata import PackageNotFoundError, version

from musclebench import registry

try:
    __version__ = version("musclebench")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0.0.0+unknown"

registry.register_all()

__all__ = ["registry", "__version__"]
