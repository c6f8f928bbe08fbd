"""thermobearing: full-ceramic ball bearings with temperature-related fit clearance.

Simulation of the fault dynamic model of Shock and Vibration 2021, 6650798
(see ``shared/design/MODEL.md``) and diagnosis of measured vibration signals.
"""
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("thermobearing")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
