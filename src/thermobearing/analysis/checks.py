"""Argument checks shared by the scipy.signal-style functions (arrays in, ``fs_Hz=``, ``axis=``).

Each turns what numpy, scipy or Python would answer with a deep traceback (a string for a rate,
an axis out of range, a complex or empty array, a window name that scipy does not know) into one
:class:`~thermobearing.errors.InputError` naming the keyword and its value as given, and what is
allowed (docs/howto/limits.rst).
"""
from __future__ import annotations

import math
import numbers

import numpy as np

from thermobearing.errors import InputError


def check_number(value, name: str, *, lo=None, hi=None, lo_open=False, hi_open=False, allowed: str = "") -> float:
    """``value`` as a float, a real number (not a bool, a string or an array) within the limits given.

    >>> check_number(2, "n", lo=0, lo_open=True)
    2.0
    """
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value.item()
    ok = isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
    v = float(value) if ok else math.nan
    ok = ok and math.isfinite(v)
    ok = ok and (lo is None or (v > lo if lo_open else v >= lo)) and (hi is None or (v < hi if hi_open else v <= hi))
    if not ok:
        if not allowed:
            parts = []
            if lo is not None:
                parts.append(f"{'>' if lo_open else '>='} {lo:g}")
            if hi is not None:
                parts.append(f"{'<' if hi_open else '<='} {hi:g}")
            allowed = "a finite number" + (" " + " and ".join(parts) if parts else "")
        raise InputError(f"{name} = {short_repr(value)} is not allowed: {allowed}")
    return v


def check_fs(fs_Hz, name: str = "fs_Hz") -> float:
    """The sampling rate as a float: a finite real number > 0 Hz."""
    return check_number(fs_Hz, name, lo=0, lo_open=True,
                        allowed="the sampling rate must be a finite number > 0 Hz")


def check_int(value, name: str, lo: int, hi: int | None = None, allowed: str = "") -> int:
    """``value`` as an int (a Python or numpy integer, not a bool or a float) in [lo, hi]."""
    ok = isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))
    if not (ok and int(value) >= lo and (hi is None or int(value) <= hi)):
        raise InputError(f"{name} = {short_repr(value)} is not allowed: "
                         + (allowed or f"an integer >= {lo}" + ("" if hi is None else f" and <= {hi}")))
    return int(value)


def check_signal(x, *, axis: int = -1, min_samples: int = 1, name: str = "x", ndim: int | None = None) -> np.ndarray:
    """``x`` as a float array of real, finite samples with at least ``min_samples`` along ``axis``.

    A list is taken as an array; a string, an object array or complex samples (whose imaginary part
    numpy would discard with a warning) are refused, as is an ``axis`` the array does not have.
    ``ndim=1`` asks for one channel.
    """
    a = np.asarray(x)
    if a.dtype.kind not in "biuf":
        what = "complex" if a.dtype.kind == "c" else f"of type {type(x).__name__}" + \
            ("" if a.dtype.kind == "O" or not hasattr(x, "dtype") else f" ({a.dtype})")
        raise InputError(f"{name} {what} samples are not allowed: real numbers (an array or a list of floats)"
                         if a.dtype.kind == "c" else
                         f"{name} = {short_repr(x)} is not allowed: an array of real samples (floats), not {what}")
    a = a.astype(float, copy=False)
    if ndim is not None and a.ndim != ndim:
        raise InputError(f"signal shape {a.shape} is not allowed: one channel (1-D) is needed" if ndim == 1 else
                         f"signal shape {a.shape} is not allowed: {ndim} dimensions are needed")
    if a.ndim == 0:
        raise InputError(f"{name} = {short_repr(x)} is not allowed: an array of samples, not a single number")
    if not isinstance(axis, numbers.Integral) or isinstance(axis, bool) or not -a.ndim <= int(axis) < a.ndim:
        raise InputError(f"axis = {short_repr(axis)} is not allowed: an integer from {-a.ndim} to {a.ndim - 1} for "
                         f"{name} of shape {a.shape}")
    n = a.shape[axis]
    if n < min_samples:
        raise InputError(f"signal of {n} samples is too short: at least {min_samples} are needed")
    bad = int(np.size(a) - np.count_nonzero(np.isfinite(a)))
    if bad:
        raise InputError(f"signal contains {bad} NaN or inf samples: only finite values are allowed")
    return a


def check_band(band_Hz, fs_Hz: float, name: str = "band_Hz") -> tuple[float, float]:
    """A demodulation band (low, high) in Hz with 0 <= low < high <= fs/2."""
    try:
        lo, hi = (float(v) for v in band_Hz)
        ok = not isinstance(band_Hz, (str, bytes))
    except (TypeError, ValueError):
        lo = hi = math.nan
        ok = False
    if not (ok and 0 <= lo < hi <= fs_Hz / 2 * (1 + 1e-9)):  # the tolerance: band edges computed from fs
        raise InputError(f"{name} = {short_repr(band_Hz)} is not allowed: (low, high) with 0 <= low < high <= fs_Hz/2 = "
                         f"{fs_Hz / 2:g} Hz")
    return lo, hi


def check_window(window, n: int):
    """The window of :func:`scipy.signal.get_window` for ``n`` samples, or a one-line error."""
    from scipy import signal

    try:
        return signal.get_window(window, n, fftbins=True)
    except (ValueError, TypeError) as exc:
        raise InputError(f"window = {window!r} is not allowed: a scipy.signal.get_window window such as 'boxcar', "
                         f"'hann' or ('tukey', 0.1) ({' '.join(str(exc).split())})") from None


def short_repr(x, limit: int = 60) -> str:
    """``repr(x)`` on one line (an array's or a dataset's repr spans several), at most ``limit`` characters."""
    r = " ".join(repr(x).split())
    return r if len(r) <= limit else r[:limit - 3] + "..."
