"""Automatic diagnosis of a measured vibration signal (DIAGNOSIS.md sections 2 and 3).

The reference procedure of Randall & Antoni (MSSP 25 (2011) 485-520) is run three ways, Smith &
Randall's benchmark methods (MSSP 64-65 (2015) 100-131):

1. ``raw`` -- squared envelope spectrum (SES) of the raw signal, whole band;
2. ``cpw`` -- cepstral pre-whitening, then the SES, whole band;
3. ``kurtogram`` -- discrete/random separation (DRS), cepstral pre-whitening, Antoni's fast
   kurtogram to choose the band, SES of that band.

In each SES the families of DIAGNOSIS.md section 3 are searched: harmonics of BPFO (sidebands at
the outer-ring spin, if it turns), of BPFI with shaft-rate sidebands, of 2 x BSF with FTF sidebands
(:func:`family_evidence`). A peak counts when it stands ``threshold_dB`` over a running-median
noise floor. The first harmonic is searched in a window set by the speed uncertainty, +-2 % slip
and the spread of the outer-ring spin over the stated temperature range (:func:`search_tolerance`);
each peak found re-centres the search, and its measured ratio to the kinematic value is carried to
the next harmonic, which is then searched in a narrow window. The ratio gives the apparent slip and
the outer-ring spin that would explain it.

One set of defaults, :data:`DEFAULTS`, is used for every record; nothing depends on file names.
"""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import median_filter

from .envelope import (amplitude_spectrum, analytic_band, cepstral_prewhitening,  # noqa: F401
                       discrete_random_separation, squared_envelope_spectrum)
from .errors import InputError
from .kinematics import bearing_frequencies
from .kurtogram import Kurtogram, fast_kurtogram
from .params import Bearing

CLASSES = ("healthy", "inner", "outer", "ball")
FAULTS = ("outer", "inner", "ball")
METHODS = ("raw", "cpw", "kurtogram")


@dataclass(frozen=True)
class Settings:
    """The one set of documented thresholds used for every record (DIAGNOSIS.md section 3).

    Attributes
    ----------
    n_harmonics : int
        Harmonics searched per family (DIAGNOSIS.md: at least 3).
    min_harmonics : int
        Significant harmonics a family needs for a verdict; one alone gives ``not diagnosable``.
    threshold_dB : float
        A peak is significant when the SES stands this far over the running-median floor,
        20 log10(S_peak / floor) (the SES holds amplitudes of the squared envelope).
    slip : float
        Random slip allowed between the kinematic and the actual defect frequency (+-2 %).
    speed_uncertainty : float
        Relative uncertainty of the stated shaft speed.
    temperature_uncertainty_K : float
        Half-width of the temperature range over which the outer-ring spin spread is taken, K.
    local_tolerance : float
        Relative half-width of the window for a harmonic once the ratio is carried (smearing of the
        line by speed fluctuation), at least ``min_bins`` bins.
    min_bins : int
        Smallest search half-window, in SES bins.
    floor_width_Hz_per_shaft : float
        Running-median window, as a fraction of the shaft frequency (at least 31 bins).
    shaft_exclusion : float
        A peak within this relative distance (and ``min_bins``) of a shaft harmonic is explained by
        the shaft and does not count for a fault family.
    sideband_weight : float
        Weight of a significant sideband relative to a harmonic in the family score.
    ambiguity_ratio : float
        ``not diagnosable`` when the second family's score reaches this fraction of the best one.
    min_band_factor : float
        Kurtogram bands narrower than this times the highest fault fundamental are not chosen.
    resolution_factor : float
        The SES resolution fs/N must be at most the smallest sideband spacing divided by this.
    """

    n_harmonics: int = 5
    min_harmonics: int = 2
    threshold_dB: float = 10.0
    slip: float = 0.02
    speed_uncertainty: float = 0.01
    temperature_uncertainty_K: float = 20.0
    local_tolerance: float = 0.005
    min_bins: int = 2
    floor_width_Hz_per_shaft: float = 0.5
    shaft_exclusion: float = 0.001
    sideband_weight: float = 0.5
    ambiguity_ratio: float = 0.6
    min_band_factor: float = 3.0
    resolution_factor: float = 4.0


DEFAULTS = Settings()


@dataclass(frozen=True)
class Line:
    """One searched line of a family: a harmonic or a sideband of it."""

    kind: str            # "harmonic", "lower sideband", "upper sideband"
    order: int           # harmonic number
    expected_Hz: float   # where it was searched (re-centred, ratio carried)
    found_Hz: float      # the SES maximum in the window
    prominence_dB: float  # 20 log10(SES / running-median floor) at found_Hz
    significant: bool
    shaft_coincident: bool = False

    def to_dict(self):
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class FamilyEvidence:
    """Evidence for one fault family in one SES."""

    fault: str
    method: str
    fundamental_Hz: float       # kinematic value
    tolerance: float            # relative half-width of the first search window
    lines: tuple[Line, ...]
    n_significant: int          # significant harmonics
    n_sidebands: int            # significant sidebands
    score: float
    ratio: float                # measured / kinematic frequency (1 if nothing found)

    def to_dict(self):
        d = dataclasses.asdict(self)
        d["lines"] = [ln.to_dict() for ln in self.lines]
        return d


def running_floor(S, width_bins):
    """Running median of a spectrum over ``width_bins`` (odd) bins: the local noise floor."""
    width = int(width_bins) | 1
    floor = median_filter(S, size=width, mode="nearest")
    pos = floor[floor > 0]
    eps = pos.min() if pos.size else 1.0
    return np.maximum(floor, eps)


def spin_Hz(bearing: Bearing, rpm: float, temperature_K: float | None):
    """Outer-ring spin of the temperature-driven law (kinematics.spin_law_rpm), Hz; 0 without T."""
    if temperature_K is None:
        return 0.0
    from .kinematics import spin_law_rpm
    from .params import preset, with_overrides
    p = dataclasses.replace(preset(), bearing=bearing)
    p = with_overrides(p, temperature_K=float(temperature_K), speed_rpm=float(rpm))
    return float(spin_law_rpm(p)) / 60.0


def search_tolerance(bearing: Bearing, rpm: float, temperature_K: float | None = None,
                     settings: Settings = DEFAULTS, outer_Hz: float | None = None) -> tuple[float, float]:
    """Relative half-width of the first-harmonic search window, and the outer-ring spin (Hz).

    tol = speed_uncertainty + slip + spread, where spread is the largest relative change of
    |f_i - f_o| when the temperature moves by +-temperature_uncertainty_K around ``temperature_K``
    (outer-ring spin law of MODEL.md section 10). Without a temperature the outer ring is taken
    as fixed (or turning at ``outer_Hz``) and the spread is zero (DIAGNOSIS.md section 3).
    """
    fi = rpm / 60.0
    if outer_Hz is not None:
        return settings.speed_uncertainty + settings.slip, float(outer_Hz)
    fo = spin_Hz(bearing, rpm, temperature_K)
    spread = 0.0
    if temperature_K is not None:
        dT = settings.temperature_uncertainty_K
        for T in (max(temperature_K - dT, 1.0), temperature_K + dT):
            try:
                fo_t = spin_Hz(bearing, rpm, T)
            except InputError:
                continue
            spread = max(spread, abs(abs(fi - fo_t) - abs(fi - fo)) / max(abs(fi - fo), 1e-12))
    return settings.speed_uncertainty + settings.slip + spread, fo


def _window_max(S, lo, hi):
    lo = max(int(lo), 1)
    hi = min(int(hi), S.size - 1)
    if hi < lo:
        return None
    return lo + int(np.argmax(S[lo:hi + 1]))


def family_evidence(f, S, floor, *, fault, fundamental_Hz, sideband_Hz, shaft_Hz, tolerance,
                    settings: Settings = DEFAULTS, method="") -> FamilyEvidence:
    """Search harmonics (and sidebands) of one fault frequency in an SES (DIAGNOSIS.md section 2 step 5).

    Parameters
    ----------
    f, S, floor : ndarray
        SES frequencies (Hz, uniform from 0), SES amplitude and its running-median floor.
    fault : str
        Family name, for the report.
    fundamental_Hz : float
        Kinematic fault frequency (BPFO, BPFI or 2 x BSF), Hz.
    sideband_Hz : float
        Modulation frequency (shaft for inner, FTF for ball, |f_o| for outer), Hz; 0 for none.
    shaft_Hz : float
        Shaft frequency, Hz: peaks on its harmonics do not count.
    tolerance : float
        Relative half-width of the window for the first harmonic found (:func:`search_tolerance`).

    Returns
    -------
    FamilyEvidence
    """
    s = settings
    df = f[1] - f[0]
    thr = s.threshold_dB
    ratio, located = 1.0, False
    lines, n_sig, n_sb, score = [], 0, 0, 0.0
    last_ok = 0
    for h in range(1, s.n_harmonics + 1):
        centre = h * fundamental_Hz * ratio
        tol = s.local_tolerance if located else tolerance
        half = max(tol * h * fundamental_Hz, s.min_bins * df)
        if (centre + half) / df >= S.size - 1:
            break
        i = _window_max(S, np.floor((centre - half) / df), np.ceil((centre + half) / df))
        if i is None:
            break
        prom = 20 * math.log10(S[i] / floor[i]) if S[i] > 0 else -np.inf
        fk = f[i]
        k = round(fk / shaft_Hz) if shaft_Hz > 0 else 0
        coincident = k >= 1 and abs(fk - k * shaft_Hz) <= max(s.shaft_exclusion * fk, s.min_bins * df)
        sig = prom >= thr and not coincident
        lines.append(Line("harmonic", h, float(centre), float(fk), float(prom), bool(sig), bool(coincident)))
        if sig:
            n_sig += 1
            score += prom - thr
            ratio = fk / (h * fundamental_Hz)
            located = True
            last_ok = h
        if sideband_Hz > 0:
            for sign, name in ((-1, "lower sideband"), (1, "upper sideband")):
                c = fk + sign * sideband_Hz if sig else centre + sign * sideband_Hz
                hw = max(s.local_tolerance * h * fundamental_Hz + s.speed_uncertainty * sideband_Hz,
                         s.min_bins * df)
                j = _window_max(S, np.floor((c - hw) / df), np.ceil((c + hw) / df))
                if j is None:
                    continue
                p = 20 * math.log10(S[j] / floor[j]) if S[j] > 0 else -np.inf
                ok = p >= thr and sig
                lines.append(Line(name, h, float(c), float(f[j]), float(p), bool(ok)))
                if ok:
                    n_sb += 1
                    score += s.sideband_weight * (p - thr)
    del last_ok
    return FamilyEvidence(fault=fault, method=method, fundamental_Hz=float(fundamental_Hz),
                          tolerance=float(tolerance), lines=tuple(lines), n_significant=n_sig,
                          n_sidebands=n_sb, score=float(score), ratio=float(ratio))
