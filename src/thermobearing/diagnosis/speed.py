"""The shaft speed measured on the record itself (docs/diagnosis.rst §3, "Shaft speed").

Every line the diagnosis searches is placed from the shaft rate f_i: the defect fundamentals, the
shaft sidebands of the inner family, the shaft lines that explain peaks. A speed 2 % off the true one
(a nameplate 1800 rpm for a motor that turns at 1755) moves BPFO's fifth harmonic by 10 % of BPFO and
every shaft sideband off its line; measured on the CWRU fan-end records, it turned three outer-race
faults into ``inner`` or ``ball``. The 1x line and its harmonics are in the raw spectrum of nearly
every machine, so the rate is measured there, near the speed given, and the measured value is used.
Not on the squared envelope: there the power-line lines and the shaft's mix into a series at
30 Hz beside a 29.9 Hz shaft (measured with 60 and 120 Hz lines ten times the shaft's).

Method: the record is decimated to keep the first ``speed_harmonics`` harmonics; on a grid of a
quarter of the finest line width over f_given (1 +- ``speed_search``) the harmonic product
sum_k log(P(k f) / N_k) (P the zero-padded Hann power, N_k the local noise) is maximised. The
product, unlike a sum, needs every harmonic: the modulation sidebands beside a strong shaft comb do
not pose as a series. A maximum on the edge of
the range is the skirt of a series outside it and gives no measurement. Each harmonic is then
refined on the DTFT and counts when it exceeds its noise by the ``false_alarm`` threshold of its
whole search window and the spectrum one bin either side by ``PEAK_CONTRAST`` (a line, not the
skirt of a stronger one: power-line harmonics at 60 and 120 Hz, stronger than a 29.9 Hz shaft's
lines, pull the product's maximum towards 30 Hz, where harmonics 1 and 3 are then skirts). With
fewer than ``speed_min_lines`` such harmonics there is no measurement, and the speed given is used
(and said to be).

Power-line harmonics are not shaft harmonics: a harmonic within a bin of a whole multiple of 50 or
60 Hz (``MAINS_HZ``; not separable from it) gives no value; it counts towards ``speed_min_lines``
only beside two harmonics clear of the power line. The product is taken over the harmonics whose
whole search range is clear of the power line's where two or more are (a hole in one harmonic's
score, where it is near a mains line, put the maximum on the hole's edge: a 40 Hz shaft's 3x at
120 Hz); otherwise over all, each without its bins near a mains line. On a
2-pole motor the mains lines 60, 120, 180, 240 Hz are themselves a full series within the range
(3600 rpm beside a shaft at 3528), and replaced a correct speed by the synchronous one.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy import signal as _sig

from thermobearing.analysis.tones import HarmonicFit, Spectrum, combine, peak_threshold
from thermobearing.errors import InputError

#: A harmonic must exceed the spectrum one bin either side by this factor (a Hann line: 4).
PEAK_CONTRAST = 2.0
#: Power-line frequencies (Hz) whose whole multiples are not taken for shaft harmonics.
MAINS_HZ = (50.0, 60.0)


def near_mains(f_Hz, width_Hz):
    """True where ``f_Hz`` is within ``width_Hz`` of a whole multiple of a ``MAINS_HZ`` frequency."""
    f = np.asarray(f_Hz, dtype=float)
    return np.any([np.abs(f - np.maximum(np.round(f / m), 1) * m) < width_Hz for m in MAINS_HZ], axis=0)


def _mains_within(lo_Hz: float, hi_Hz: float) -> bool:
    """Does [lo_Hz, hi_Hz] hold a whole multiple of a ``MAINS_HZ`` frequency?"""
    return any(np.floor(hi_Hz / m) >= max(np.ceil(lo_Hz / m), 1) for m in MAINS_HZ)


def contradicts(given: float, measured: float, std: float, replace: float, sigma: float) -> bool:
    """Does a measured speed contradict the one given (both in one unit, rpm or Hz): off it by more
    than ``replace`` (a fraction of the measured speed) and by more than ``sigma`` standard errors
    ``std`` (docs/diagnosis.rst §3, "Shaft speed")?"""
    return abs(given - measured) > max(replace * measured, sigma * std)


@dataclass(frozen=True)
class ShaftSpeed:
    """The shaft speed measured on a record's raw spectrum (:func:`measure_shaft_speed`)."""

    speed_rpm: float
    std_rpm: float
    orders: tuple[int, ...]   # the harmonics that were significant
    given_rpm: float
    search: float             # relative half-width of the range searched
    #: A stronger series elsewhere in the range (another shaft, through a belt), not taken: the speed
    #: given has a series of its own, which is this one (``keep_within``); None otherwise.
    other_rpm: float | None = None

    @property
    def offset(self) -> float:
        """(given - measured) / measured: how far off the speed given was."""
        return (self.given_rpm - self.speed_rpm) / self.speed_rpm

    def contradicts(self, replace: float, sigma: float) -> bool:
        """Does this measurement contradict the speed given (:func:`contradicts`)?"""
        return contradicts(self.given_rpm, self.speed_rpm, self.std_rpm, replace, sigma)

    def to_dict(self) -> dict:
        return {"speed_rpm": self.speed_rpm, "std_rpm": self.std_rpm, "harmonics": list(self.orders),
                "given_rpm": self.given_rpm, "search": self.search, "other_rpm": self.other_rpm}


def measure_shaft_speed(x, fs_Hz: float, speed_rpm: float, *, search: float = 0.05, n_harmonics: int = 4,
                        min_lines: int = 3, false_alarm: float = 1e-3,
                        keep_within: float | None = None) -> ShaftSpeed | None:
    """Shaft speed (rpm) of the 1x harmonic series within ``speed_rpm`` (1 +- ``search``), or None.

    ``x`` the raw record (any unit), ``fs_Hz`` its sampling rate. None when its spectrum has no
    series of at least ``min_lines`` significant harmonics of the first ``n_harmonics`` with its
    harmonic-product maximum inside the range (module docstring). With ``keep_within``, a strongest
    series more than that fraction from ``speed_rpm`` is not taken where ``speed_rpm`` (1 +-
    ``keep_within``) holds a series of its own with as many significant harmonics: that one is
    returned, the other as ``other_rpm``
    (a second shaft within the range, through a belt of ratio near 1, is stronger than the one the
    speed given is for).
    """
    x = np.asarray(x, dtype=float)
    if not (0 < search < 1):
        raise InputError(f"search = {search!r} is not allowed: a fraction of the speed in (0, 1)")
    lo_Hz, hi_Hz = speed_rpm / 60.0 * (1 - search), speed_rpm / 60.0 * (1 + search)
    # Decimate so that the n-th harmonic is kept with a margin (the anti-alias filter's transition).
    q = fs_Hz / (2.5 * (n_harmonics + 0.5) * hi_Hz)
    if not (np.isfinite(q) and 64 * q <= x.size):
        return None  # the decimated record would be too short (or the speed is absurdly low)
    q = max(1, int(q))
    y = x - x.mean()
    if q > 1:
        y = _sig.resample_poly(y, 1, q, window=("kaiser", 8.0))
    spec = Spectrum(y, fs_Hz / q)
    kw = dict(n_harmonics=n_harmonics, min_lines=min_lines, false_alarm=false_alarm)
    fit = series_fit(spec, lo_Hz, hi_Hz, **kw)
    if fit is None:
        return None
    other = None
    if keep_within is not None and abs(60.0 * fit.frequency_Hz - speed_rpm) > keep_within * speed_rpm:
        own = series_fit(spec, speed_rpm / 60.0 * (1 - 2 * keep_within), speed_rpm / 60.0 * (1 + 2 * keep_within), **kw)
        # As complete as the strongest (as many significant harmonics): a speed 4 % off has beside it
        # the frequency-modulation sidebands k f_i (1 -+ 0.04) of 2x-4x (CWRU fan-end 313), no 1x.
        if (own is not None and abs(60.0 * own.frequency_Hz - speed_rpm) <= keep_within * speed_rpm
                and len(own.orders) >= len(fit.orders)):
            fit, other = own, 60.0 * fit.frequency_Hz
    return ShaftSpeed(speed_rpm=60.0 * fit.frequency_Hz, std_rpm=60.0 * fit.std_Hz,
                      orders=fit.orders, given_rpm=float(speed_rpm), search=float(search), other_rpm=other)


def series_fit(spec: Spectrum, lo_Hz: float, hi_Hz: float, *, n_harmonics: int = 4, min_lines: int = 3,
               false_alarm: float = 1e-3) -> HarmonicFit | None:
    """The harmonic series with fundamental in [lo_Hz, hi_Hz] on ``spec`` (module docstring's method),
    or None: its harmonic-product maximum on the range's edge, fewer than ``min_lines`` of its
    first ``n_harmonics`` harmonics significant lines (two clear of the power line's harmonics)."""
    ks = [k for k in range(1, n_harmonics + 1) if k * hi_Hz < spec.fs / 2 - spec.df]
    if len(ks) < min_lines or hi_Hz - lo_Hz < spec.df:
        return None  # too short a record to resolve the range, or too low a rate for the harmonics
    step = spec.df / (4 * max(ks))
    grid = np.arange(lo_Hz, hi_Hz + step, step)
    mid = 0.5 * (lo_Hz + hi_Hz)
    thr = {k: peak_threshold(k * (hi_Hz - lo_Hz) / spec.df + 1, false_alarm) for k in ks}
    # A harmonic within a bin of a power-line harmonic is not evidence of the shaft (module docstring).
    # Harmonics whose whole search range is clear of the power line's give the maximum where two or
    # more are; a hole in one harmonic's score would put the maximum at the hole's edge, on the
    # skirt of the line inside it (a 40 Hz shaft's 3x at 120 Hz).
    def level(k):  # log(P / N) of harmonic k on the grid
        return np.log(np.maximum(spec.power(k * grid), 1e-300) / spec.noise(k * mid))

    clear = [k for k in ks if not _mains_within(k * lo_Hz - spec.df, k * hi_Hz + spec.df)]
    if len(clear) >= 2:
        score = sum(level(k) for k in clear)
    else:  # every harmonic's range holds a power-line harmonic (a 2-pole motor): leave out its bins
        score = sum(np.where(near_mains(k * grid, spec.df), 0.0, level(k)) for k in ks)
    i = int(np.argmax(score))
    if i == 0 or i == grid.size - 1:
        return None
    fc = float(grid[i])
    # A harmonic is a local maximum: the skirt of a stronger line beside it (a power-line
    # harmonic half a bin from 2 f_i) is not.
    lines = [spec.line(k, k * fc, threshold=thr[k], peak_contrast=PEAK_CONTRAST) for k in ks]
    n = sum(ln.significant for ln in lines)
    # min_lines significant harmonics, of which two (one with min_lines 1) clear of the power line:
    # those give the value; the others (not separable from a power-line harmonic) only count.
    lines = [dataclasses.replace(ln, significant=False, bias_Hz=0.0)
             if ln.significant and near_mains(ln.frequency_Hz, spec.df) else ln for ln in lines]
    good = [ln for ln in lines if ln.significant]
    if n < min_lines or len(good) < min(2, min_lines):
        return None
    return combine(good, lines, spec)

