"""Anti-alias decimation of the internal record to the output rate (docs/model.rst §8), compiled.

The filter is scipy's :func:`scipy.signal.resample_poly` filter (a Kaiser-windowed sinc of
``20 q + 1`` taps, beta 8, cutoff at the output Nyquist rate) with its ``padtype="line"`` ends
(the signal continued beyond each end by the straight line through its first and last samples),
but only the kept output samples are computed, all channels of a sample at once. The result
equals ``resample_poly(x, 1, q, axis=0, window=("kaiser", 8.0), padtype="line")`` to rounding
(the sums are taken in another order; a test checks it), at a fraction of the cost.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from numba import njit
from scipy import signal

#: Kaiser window parameter of the anti-alias filter (resample_poly's choice in this package).
KAISER_BETA = 8.0


@lru_cache(maxsize=16)
def fir_taps(factor: int) -> np.ndarray:
    """resample_poly's anti-alias filter for decimation by ``factor``: 20 factor + 1 taps."""
    half = 10 * factor
    taps = signal.firwin(2 * half + 1, 1.0 / factor, window=("kaiser", KAISER_BETA))
    taps.setflags(write=False)
    return taps


@njit(cache=True)
def _at(x, j, slope, c):
    """Sample j of channel c, continued beyond the ends along the line of the first and last samples."""
    n = x.shape[0]
    if j < 0:
        return x[0, c] + slope[c] * j
    if j >= n:
        return x[n - 1, c] + slope[c] * (j - (n - 1))
    return x[j, c]


@njit(cache=True)
def _decimate_kernel(x, h, factor, out):
    n, m = x.shape
    half = (h.shape[0] - 1) // 2
    slope = np.empty(m)
    for c in range(m):
        slope[c] = (x[n - 1, c] - x[0, c]) / (n - 1) if n > 1 else 0.0
    acc = np.empty(m)
    for i in range(out.shape[0]):
        centre = i * factor
        for c in range(m):
            acc[c] = 0.0
        lo = centre - half
        if lo >= 0 and centre + half < n:
            # Interior: no extension; the channels of one sample are contiguous (vectorised).
            for k in range(h.shape[0]):
                hk = h[k]
                row = centre + half - k
                for c in range(m):
                    acc[c] += hk * x[row, c]
        else:
            for k in range(h.shape[0]):
                hk = h[k]
                for c in range(m):
                    acc[c] += hk * _at(x, centre + half - k, slope, c)
        for c in range(m):
            out[i, c] = acc[c]


def decimate(x: np.ndarray, factor: int) -> np.ndarray:
    """Every ``factor``-th sample of the low-passed columns of ``x`` (rows: time), first at row 0."""
    x = np.ascontiguousarray(x, dtype=float)
    if factor == 1:
        return x.copy()
    out = np.empty((-(-x.shape[0] // factor), x.shape[1]))
    _decimate_kernel(x, fir_taps(factor), factor, out)
    return out
