"""The physics: parameters, thermal fit clearance, Hertzian contact, kinematics, the compiled
dynamics of the paper's eqs 1-16, the simulation driver and the bearing catalogue."""

from thermobearing.model import _numba_cache  # noqa: F401,E402  (a writable numba cache before dynamics)
