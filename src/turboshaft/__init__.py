"""turboshaft: an adaptive onboard model of a helicopter turboshaft engine.

The numerical core (engine physics, learning, adaptive model) imports with numpy and scipy
alone; the ROS 2 adapters live in :mod:`turboshaft.ros`, the only sub-package that imports
rclpy, and are never imported from here.
"""

from turboshaft._version import __version__
from turboshaft.errors import (
    ConvergenceError,
    DimensionError,
    EnvelopeError,
    ModelFileError,
    NotFittedError,
    TurboshaftError,
)

__all__ = [
    "__version__",
    "TurboshaftError",
    "ConvergenceError",
    "DimensionError",
    "EnvelopeError",
    "ModelFileError",
    "NotFittedError",
]
