"""Antoni's fast kurtogram: spectral kurtosis on a 1/3-binary tree of frequency bands.

docs/diagnosis.rst §2 step 3. Reference: J. Antoni, "Fast computation of the kurtogram for the
detection of transient faults", Mechanical Systems and Signal Processing 21 (2007) 108-124.

The tree is Antoni's: level ``k`` (k = 0, 1, 2, ...) splits [0, fs_Hz/2] into ``2**k`` bands of width
fs_Hz / 2**(k+1); the intermediate level ``k + log2(3) - 1`` (printed as k.6, k >= 1) splits it into
``3 * 2**(k-1)`` bands of width fs_Hz / (3 * 2**k). Levels go up to ``log2(N) - 7`` so that the
narrowest band still holds about 64 complex-envelope samples.

Implementation: instead of Antoni's recursive quasi-analytic FIR filters and decimation, every band
is cut out of one FFT of the whole record (a flat pass band with raised-cosine edges, the band's
bins shifted to base band) and its complex envelope is the inverse FFT of those bins, i.e. it is
critically decimated like Antoni's filter-bank outputs. All bands of one level are processed in one
vectorised inverse FFT. The band partition, the statistic and the selection are Antoni's; only the
filter shape differs (no transition-band overlap between neighbouring bands).

Kurtosis convention
-------------------
The map holds the **excess** kurtosis of the complex envelope c of each band,
``K = E|c|^4 / (E|c|^2)^2 - 2``, which is 0 for a stationary complex Gaussian signal (Antoni's
convention for complex signals), negative (-1) for a pure tone and large for repetitive
transients. ``excess=False`` returns the raw value ``E|c|^4 / (E|c|^2)^2`` (2 for Gaussian noise).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.fft as _fft

from thermobearing.analysis.checks import check_fs, check_int, check_signal
from thermobearing.errors import InputError

MIN_SAMPLES = 256


@dataclass(frozen=True)
class Kurtogram:
    """Result of :func:`fast_kurtogram`.

    Attributes
    ----------
    kurtosis : ndarray, shape (n_levels, n_bands_max)
        Spectral kurtosis (excess unless ``excess=False``) per level (row) and band (column);
        NaN where a level has fewer bands than the finest level.
    levels : ndarray, shape (n_levels,)
        Level of each row: 0, 1, 1.585, 2, 2.585, ... (log2 of the number of bands plus one).
    n_bands : ndarray of int, shape (n_levels,)
        Number of bands in each row.
    fs_Hz : float
        Sampling rate, Hz.
    centre_Hz, bandwidth_Hz, level : float
        The band of largest kurtosis (among the bands allowed by the selection limits).
    kurtosis_max : float
        Its kurtosis.
    excess : bool
        True if the map holds excess kurtosis (Gaussian = 0), False for raw kurtosis (Gaussian = 2).
    """

    kurtosis: np.ndarray
    levels: np.ndarray
    n_bands: np.ndarray
    fs_Hz: float
    centre_Hz: float
    bandwidth_Hz: float
    level: float
    kurtosis_max: float
    excess: bool
    #: Selection limits actually applied: (lowest band edge, highest band edge, narrowest bandwidth), Hz.
    limits_Hz: tuple = (0.0, math.inf, 0.0)
    #: The unconstrained maximum of the map: (centre Hz, bandwidth Hz, level, kurtosis).
    global_max: tuple = (math.nan, math.nan, math.nan, math.nan)

    @property
    def why(self) -> str:
        """One line: which band was chosen and, if it is not the map's maximum, why not that one."""
        lo, hi, bw_min = self.limits_Hz
        text = (f"largest kurtosis ({self.kurtosis_max:.3g}) among bands within {lo:.0f}-{hi:.0f} Hz"
                + (f" and at least {bw_min:.0f} Hz wide" if bw_min > 0 else ""))
        gc, gb, gl, gk = self.global_max
        if math.isfinite(gk) and (abs(gc - self.centre_Hz) > 1e-9 or abs(gb - self.bandwidth_Hz) > 1e-9):
            reasons = []
            if gc - gb / 2 < lo - 1e-9:
                reasons.append(f"reaches below {lo:.0f} Hz")
            if gc + gb / 2 > hi + 1e-9:
                reasons.append(f"reaches above {hi:.0f} Hz")
            if gb < bw_min - 1e-9:
                reasons.append(f"is narrower than {bw_min:.0f} Hz")
            text += (f"; the map's maximum ({gk:.3g} at {gc - gb / 2:.0f}-{gc + gb / 2:.0f} Hz, level {gl:.1f}) "
                     f"{' and '.join(reasons) or 'is outside the limits'}")
        return text

    @property
    def band_Hz(self) -> tuple[float, float]:
        """(low, high) edges of the chosen band, Hz."""
        return (self.centre_Hz - self.bandwidth_Hz / 2, self.centre_Hz + self.bandwidth_Hz / 2)


def kurtogram_levels(n_levels: int) -> list[tuple[float, int]]:
    """(level, number of bands) of the 1/3-binary tree up to binary level ``n_levels``.

    >>> kurtogram_levels(2)
    [(0.0, 1), (1.0, 2), (1.585, 3), (2.0, 4)]
    """
    out = [(0.0, 1)]
    for k in range(1, n_levels + 1):
        out.append((float(k), 2 ** k))
        if k < n_levels:
            out.append((round(k + math.log2(3) - 1, 3), 3 * 2 ** (k - 1)))
    return out


def _band_envelopes(X: np.ndarray, n_bands: int, taper: float = 0.1) -> np.ndarray:
    """Complex envelopes of ``n_bands`` equal bands of the one-sided spectrum ``X`` (last axis).

    Returns an array (..., n_bands, m). Each band is a flat window with raised-cosine edges over
    ``taper`` of its width (on each side, inside the band); its bins are moved to base band.
    """
    n_pos = X.shape[-1]
    edges = np.round(np.linspace(0, n_pos, n_bands + 1)).astype(int)
    widths = np.diff(edges)
    m = int(widths.max())
    idx = edges[:-1, None] + np.arange(m)[None, :]
    inside = np.arange(m)[None, :] < widths[:, None]
    idx = np.minimum(idx, n_pos - 1)
    # Raised-cosine taper over the first and last `taper` fraction of each band.
    u = (np.arange(m)[None, :] + 0.5) / np.maximum(widths[:, None], 1)
    w = np.ones_like(u)
    if taper > 0:
        lo = u < taper
        hi = u > 1 - taper
        w[lo] = 0.5 - 0.5 * np.cos(np.pi * u[lo] / taper)
        w[hi] = 0.5 - 0.5 * np.cos(np.pi * (1 - u[hi]) / taper)
    w = np.where(inside, w, 0.0)
    bands = X[..., idx] * w
    # Centre the band on zero frequency so that the envelope is not a fast-rotating phasor.
    bands = np.roll(bands, -(m // 2), axis=-1)
    return _fft.ifft(bands, axis=-1)


def spectral_kurtosis_of_envelopes(c: np.ndarray, excess: bool = True) -> np.ndarray:
    """Kurtosis E|c|^4 / (E|c|^2)^2 (minus 2 if ``excess``) along the last axis."""
    p = np.abs(c) ** 2
    m2 = p.mean(axis=-1)
    m4 = (p * p).mean(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        k = m4 / (m2 * m2)
    k = np.where(m2 > 0, k, np.nan)
    return k - 2.0 if excess else k


#: Default selection limits of :func:`fast_kurtogram`, as fractions of fs/2: a chosen band must not
#: reach below ``DEFAULT_MIN_FRACTION`` (it would touch DC: shaft harmonics, drift, the fault lines
#: themselves, no resonance) nor above ``DEFAULT_MAX_FRACTION`` (the anti-alias roll-off, where
#: pre-whitening lifts the noise and bands hold few, highly variable samples).
DEFAULT_MIN_FRACTION = 0.02
DEFAULT_MAX_FRACTION = 0.9


def fast_kurtogram(x, fs_Hz: float = 1.0, *, n_levels: int | None = None, excess: bool = True,
                   min_bandwidth_Hz: float | None = None, min_frequency_Hz: float | None = None,
                   max_frequency_Hz: float | None = None) -> Kurtogram:
    """Antoni's fast kurtogram of a real signal (docs/diagnosis.rst §2 step 3; Antoni 2007).

    Parameters
    ----------
    x : array_like, shape (N,)
        Real signal in physical units (the kurtosis is dimensionless).
    fs_Hz : float
        Sampling rate, Hz; > 0.
    n_levels : int, optional
        Deepest binary level; default and maximum ``floor(log2(N)) - 7`` (at least 1).
    excess : bool
        Return excess kurtosis (Gaussian = 0, the default) or raw kurtosis (Gaussian = 2).
    min_bandwidth_Hz : float, optional
        Bands narrower than this are computed and shown but never chosen, Hz. Default: the band
        width of level ``n_levels - 1`` (the finest level's bands hold about 64 envelope samples,
        whose kurtosis varies by about +-0.25 on noise alone). Demodulation needs a band wider than
        about three times the fault frequency to keep its sidebands (``diagnose`` asks for that).
    min_frequency_Hz, max_frequency_Hz : float, optional
        Bands reaching below / above these limits are computed and shown but never chosen, Hz.
        Defaults ``DEFAULT_MIN_FRACTION`` (0.02) and ``DEFAULT_MAX_FRACTION`` (0.9) times fs/2:
        away from DC and from the Nyquist edge (anti-alias roll-off). Pass 0 and fs/2 to allow every
        band (Antoni's original selection).

    Returns
    -------
    Kurtogram
        The map and the chosen band (centre, bandwidth, level), the limits applied
        (``limits_Hz``), the map's unconstrained maximum (``global_max``) and ``why``.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> kg = fast_kurtogram(rng.standard_normal(8192), fs_Hz=1000.0)
    >>> bool(abs(np.nanmean(kg.kurtosis)) < 0.3)
    True
    """
    x = np.asarray(x) if isinstance(x, (list, tuple)) else x
    if np.ndim(x) != 1:
        raise InputError(f"signal shape {np.shape(x)} is not allowed: the kurtogram needs one channel (1-D)")
    fs_Hz = check_fs(fs_Hz)
    n = np.size(x)
    if n < MIN_SAMPLES:
        raise InputError(f"signal of {n} samples is too short for the kurtogram: at least {MIN_SAMPLES}")
    x = check_signal(x, min_samples=MIN_SAMPLES)
    max_levels = max(1, int(math.floor(math.log2(n))) - 7)
    if n_levels is None:
        n_levels = max_levels
    n_levels = check_int(n_levels, "n_levels", 1, max_levels, allowed=f"1 to {max_levels} for {n} samples")
    if min_frequency_Hz is None:
        min_frequency_Hz = DEFAULT_MIN_FRACTION * fs_Hz / 2
    if max_frequency_Hz is None:
        max_frequency_Hz = DEFAULT_MAX_FRACTION * fs_Hz / 2
    if min_bandwidth_Hz is None:
        min_bandwidth_Hz = fs_Hz / 2 ** n_levels  # band width of binary level n_levels - 1
    for name, v in (("min_frequency_Hz", min_frequency_Hz), ("max_frequency_Hz", max_frequency_Hz),
                    ("min_bandwidth_Hz", min_bandwidth_Hz)):
        if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v) and v >= 0):
            raise InputError(f"{name} = {v!r} is not allowed: a finite number >= 0 Hz")
    X = _fft.rfft(x - x.mean())
    X[0] = 0.0
    X = X[:-1] if n % 2 == 0 else X  # drop the Nyquist bin: bands tile [0, fs_Hz/2)
    tree = kurtogram_levels(n_levels)
    width_max = max(nb for _, nb in tree)
    kmap = np.full((len(tree), width_max), np.nan)
    for row, (_, nb) in enumerate(tree):
        kmap[row, :nb] = spectral_kurtosis_of_envelopes(_band_envelopes(X, nb), excess=excess)
    levels = np.array([lv for lv, _ in tree])
    n_bands = np.array([nb for _, nb in tree])
    fc, bw, lv, kbest = select_band(kmap, n_bands, levels, fs_Hz, min_bandwidth_Hz=min_bandwidth_Hz,
                                    min_frequency_Hz=min_frequency_Hz, max_frequency_Hz=max_frequency_Hz)
    glob = select_band(kmap, n_bands, levels, fs_Hz)
    return Kurtogram(kurtosis=kmap, levels=levels, n_bands=n_bands, fs_Hz=float(fs_Hz), centre_Hz=fc,
                     bandwidth_Hz=bw, level=lv, kurtosis_max=kbest, excess=excess,
                     limits_Hz=(float(min_frequency_Hz), float(min(max_frequency_Hz, fs_Hz / 2)), float(min_bandwidth_Hz)),
                     global_max=tuple(float(v) for v in glob))


def select_band(kmap, n_bands, levels, fs_Hz, *, min_bandwidth_Hz=0.0, min_frequency_Hz=0.0,
                max_frequency_Hz=None):
    """Band of largest kurtosis within the limits: (centre Hz, bandwidth Hz, level, kurtosis).

    Falls back to the whole band [0, fs_Hz/2] if no band satisfies the limits.
    """
    fmax = fs_Hz / 2 if max_frequency_Hz is None else max_frequency_Hz
    best = (fs_Hz / 4, fs_Hz / 2, 0.0, float(kmap[0, 0]))
    kbest = -np.inf
    for row, nb in enumerate(n_bands):
        bw = fs_Hz / 2 / nb
        if bw < min_bandwidth_Hz:
            continue
        lo = np.arange(nb) * bw
        ok = (lo >= min_frequency_Hz) & (lo + bw <= fmax + 1e-9)
        vals = np.where(ok, kmap[row, :nb], -np.inf)
        i = int(np.argmax(vals))
        if np.isfinite(vals[i]) and vals[i] > kbest:
            kbest = float(vals[i])
            best = (float(lo[i] + bw / 2), float(bw), float(levels[row]), kbest)
    return best
