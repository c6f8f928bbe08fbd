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

Three general rules, each in :class:`Settings` (DIAGNOSIS.md section 2):

* the record's ends are tapered (``edge_taper``): all processing is circular, and the jump from
  the last sample to the first would otherwise be an impulse that pre-whitening magnifies into the
  most impulsive band of the kurtogram;
* the kurtogram band must lie above the envelope frequencies searched (``kurtogram_min_factor``):
  below them sit the shaft-rate harmonics and the fault lines themselves, not a resonance;
* a fault seen in the raw SES alone, with neither the CPW nor the DRS + kurtogram SES (which
  remove discrete components) showing the family, is a beat of discrete components and gives
  ``not diagnosable`` (``corroborate_raw``).

The ball family has a second detector (``ball_pattern``, :func:`ball_pattern_evidence`): ball lines
are smeared by random slip and modulated at the cage rate, so in the CPW and kurtogram SES their
energy is integrated over a slip-wide window at every BSF harmonic, FTF harmonic and +-FTF sideband,
with lines explained by the shaft, BPFI or BPFO left out.

One set of defaults, :data:`DEFAULTS`, is used for every record; nothing depends on file names.
"""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.fft as _fft
from scipy import signal as _sig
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
    min_score : float
        Smallest decoy-corrected family score (dB-sum units) for a fault verdict.
    kurtogram_max_fraction : float
        Kurtogram bands reaching above this fraction of fs/2 are not chosen (anti-alias roll-off,
        where pre-whitening lifts the noise).
    kurtogram_min_factor : float
        Kurtogram bands reaching below this times the highest SES frequency searched (``fmax``, about
        (n_harmonics + 1.5) x the highest fault fundamental) are not chosen: below it lie the
        shaft-rate harmonics and the fault lines themselves, whose squared envelope is a beat of
        discrete components, not a demodulated resonance (DIAGNOSIS.md section 2 step 3).
    min_band_factor : float
        Kurtogram bands narrower than this times the highest fault fundamental are not chosen.
    corroborate_raw : bool
        A fault found in the raw SES alone (method 1, discrete components still in) counts only if
        the same family qualifies (``min_harmonics``, ``min_score``) in the CPW or the DRS +
        kurtogram SES, where the discrete components are removed; otherwise ``not diagnosable``.
    edge_taper : float
        Fraction of the record, at each end, tapered to zero (Tukey) before the circular (FFT)
        processing, so that the wrap-around from the last sample to the first is not an impulse.
    resolution_factor : float
        The SES resolution fs/N must be at most the smallest sideband spacing divided by this.
    ball_pattern : bool
        Score the ball family, in the CPW and DRS + kurtogram SES, with the slip-integrated
        ball-pattern detector (:func:`ball_pattern_evidence`) as well as with the peak comb of
        :func:`family_evidence`; the stronger decoy-corrected score is kept. A ball defect strikes
        both races once per ball revolution (lines at the harmonics of BSF, the even ones strongest)
        and orbits with the cage through the load zone (lines at FTF and its harmonics, sidebands at
        +-FTF); its lines are smeared by random slip far more than a race fault's (Randall & Antoni
        2011, section 2.2), so single-bin peaks miss them while the energy in a slip-wide window does not.
    ball_harmonics : int
        BSF harmonics searched by the ball-pattern detector (k x BSF, k = 1..ball_harmonics).
    ball_smear : float
        Relative half-width of the energy window around each expected ball line (k x BSF, m x FTF):
        the random-slip smearing of the line, at least ``min_bins`` bins.
    ball_cage_orders : int
        Harmonics of FTF searched (cage-rate modulation of the load zone).
    ball_line_dB : float
        A window counts when its mean SES power stands this far over the mean power of the floor,
        10 log10(mean S^2 / mean floor^2). A window of pure noise reads about 1.6 dB (exponential
        power over a Rayleigh median), its 1 % tail about 7 dB for a 5-bin window.
    ball_explain : float
        A ball line within this relative distance (or its window) of a shaft harmonic, of a BPFI
        harmonic or its +-shaft sidebands, or of a BPFO harmonic is explained by them and not used
        (on the 6205, 3 x BSF ~ 7 x shaft, 5 x BSF ~ 2 x BPFI + shaft, 6 x BSF ~ 14 x shaft).
    ball_min_cage : int
        Cage lines (m x FTF or +-FTF sidebands of 2k x BSF) over ``ball_line_dB`` the pattern needs,
        besides ``min_harmonics`` BSF lines: the cage modulation is what tells a ball from a comb.
    ball_min_score : float
        Smallest decoy-corrected ball-pattern score (sum of ``ball_line_dB`` excesses) for a ball
        verdict. Calibrated on synthetic signals only (tests/test_diagnosis.py): white and coloured
        noise and the synthetic inner and outer trains stay below it, a slipping, cage-modulated
        ball train at SNR 0.2-1 lies above it.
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
    min_score: float = 10.0
    kurtogram_max_fraction: float = 0.9
    kurtogram_min_factor: float = 1.0
    min_band_factor: float = 3.0
    resolution_factor: float = 4.0
    corroborate_raw: bool = True
    edge_taper: float = 0.01
    ball_pattern: bool = True
    ball_harmonics: int = 6
    ball_smear: float = 0.005
    ball_cage_orders: int = 3
    ball_line_dB: float = 3.0
    ball_explain: float = 0.01
    ball_min_cage: int = 1
    ball_min_score: float = 10.0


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
    detector: str = "comb"      # "comb" (family_evidence) or "ball pattern" (ball_pattern_evidence)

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
    abs(f_i - f_o) when the temperature moves by +-temperature_uncertainty_K around ``temperature_K``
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
        Modulation frequency (shaft for inner, FTF for ball, abs(f_o) for outer), Hz; 0 for none.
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
    return FamilyEvidence(fault=fault, method=method, fundamental_Hz=float(fundamental_Hz),
                          tolerance=float(tolerance), lines=tuple(lines), n_significant=n_sig,
                          n_sidebands=n_sb, score=float(score), ratio=float(ratio))


#: Decoy fundamentals, as ratios to the kinematic one: off every physical ratio of the families and
#: far outside any search tolerance. Their median score measures how readily a comb "hits" lines
#: of this SES by chance (a dense forest of lines in a raw SES), and is subtracted.
DECOY_RATIOS = (0.79, 0.84, 0.89, 0.94, 1.06, 1.11, 1.16, 1.21)


def family_contrast(f, S, floor, *, fundamental_Hz, decoys=DECOY_RATIOS, **kw):
    """:func:`family_evidence` at the kinematic fundamental, and its score less the decoys' median."""
    ev = family_evidence(f, S, floor, fundamental_Hz=fundamental_Hz, **kw)
    dec = [family_evidence(f, S, floor, fundamental_Hz=fundamental_Hz * r, **kw).score for r in decoys]
    return ev, float(ev.score - np.median(dec))


def ball_pattern_evidence(f, S, floor, *, bsf_Hz, ftf_Hz, shaft_Hz, bpfi_Hz, bpfo_Hz, tolerance,
                          settings: Settings = DEFAULTS, method="", n_ratios=41) -> FamilyEvidence:
    """Slip-integrated ball-defect pattern in an SES (Randall & Antoni 2011, section 2.2).

    Physics. A spall on a ball strikes the inner and the outer race once each per ball revolution
    (relative to the cage): the squared envelope repeats at BSF, with its even harmonics (2 x BSF,
    the two strikes) usually strongest and the odd ones present because the two strikes differ.
    The ball orbits with the cage, so it passes through the load zone once per cage revolution:
    the impacts are amplitude-modulated at FTF, giving lines at m x FTF and sidebands at +-FTF
    around 2k x BSF. The ball also skids and spins about a wandering axis, so its lines are smeared
    by random slip much more than race-fault lines: a single-bin peak over a running median (the
    comb of :func:`family_evidence`) misses them.

    Detector. One common ratio r (actual / kinematic, the slip) is searched on a grid over
    +-``tolerance``, as for the other families. For each r the mean SES power in a window of
    relative half-width ``ball_smear`` around every expected line (k x BSF x r, k = 1..``ball_harmonics``;
    m x FTF x r, m = 1..``ball_cage_orders``; 2k x BSF x r +- FTF x r) is compared with the mean
    power of the floor in that window, 10 log10(mean S^2 / mean floor^2); every line over
    ``ball_line_dB`` adds its excess to the score. Lines explained by the shaft, BPFI (with its
    shaft sidebands) or BPFO (``ball_explain``), at their kinematic values and at the ratio their
    comb measured in this SES (``bpfi_Hz``, ``bpfo_Hz`` may be sequences), are skipped, so that an inner- or outer-race comb
    does not read as a ball pattern. The r with the largest score is kept.

    Returns
    -------
    FamilyEvidence
        ``fault="ball"``, ``detector="ball pattern"``, ``fundamental_Hz`` = BSF; ``n_significant``
        counts BSF-harmonic windows over ``ball_line_dB``, ``n_sidebands`` cage lines (m x FTF and
        +-FTF sidebands); lines use kinds ``harmonic``, ``cage``, ``lower/upper sideband``, with the
        window's power ratio (dB) as ``prominence_dB`` and the window centre as ``found_Hz``.
    """
    s = settings
    df = f[1] - f[0]
    n = S.size
    P = np.concatenate([[0.0], np.cumsum(S.astype(float) ** 2)])
    Q = np.concatenate([[0.0], np.cumsum(floor.astype(float) ** 2)])
    K, M = s.ball_harmonics, s.ball_cage_orders
    kinds, orders, base, half = [], [], [], []
    for k in range(1, K + 1):
        kinds.append("harmonic"); orders.append(k); base.append((k * bsf_Hz, 0.0))
        half.append(max(s.ball_smear * k * bsf_Hz, s.min_bins * df))
    for m in range(1, M + 1):
        kinds.append("cage"); orders.append(m); base.append((0.0, m * ftf_Hz))
        half.append(max(s.ball_smear * m * ftf_Hz, s.min_bins * df))
    for k in range(2, K + 1, 2):
        for sign, name in ((-1, "lower sideband"), (1, "upper sideband")):
            kinds.append(name); orders.append(k); base.append((k * bsf_Hz, sign * ftf_Hz))
            half.append(max(s.ball_smear * k * bsf_Hz, s.min_bins * df))
    kinds = np.array(kinds)
    base = np.array(base).sum(axis=1)
    half = np.array(half)
    r = np.linspace(1 - tolerance, 1 + tolerance, n_ratios)[:, None]
    c = r * base[None, :]                                   # (ratios, lines)
    fmax = f[-1]
    expl = [j * shaft_Hz for j in range(1, int(fmax / shaft_Hz) + 2)] if shaft_Hz > 0 else []
    for fi in np.atleast_1d(bpfi_Hz):
        expl += [j * fi + sb for j in range(1, int(fmax / fi) + 2) for sb in (-shaft_Hz, 0.0, shaft_Hz)]
    for fo in np.atleast_1d(bpfo_Hz):
        expl += [j * fo for j in range(1, int(fmax / fo) + 2)]
    expl = np.array(expl)
    dist = np.min(np.abs(c[..., None] - expl[None, None, :]), axis=-1) if expl.size else np.full(c.shape, np.inf)
    lo = np.clip(np.floor((c - half) / df).astype(int), 1, n - 1)
    hi = np.clip(np.ceil((c + half) / df).astype(int), 1, n - 1)
    valid = ((c + half) / df < n - 1) & (dist > np.maximum(s.ball_explain * c, half))
    with np.errstate(divide="ignore", invalid="ignore"):
        e = 10 * np.log10((P[hi + 1] - P[lo]) / np.maximum(Q[hi + 1] - Q[lo], np.finfo(float).tiny))
    e = np.where(valid & np.isfinite(e), e, -np.inf)
    over = np.where(e > s.ball_line_dB, e - s.ball_line_dB, 0.0)
    total = over.sum(axis=1)
    i = int(np.argmax(total))
    lines, n_sig, n_cage = [], 0, 0
    for j in range(base.size):
        if not valid[i, j]:
            continue
        sig = bool(e[i, j] > s.ball_line_dB)
        lines.append(Line(str(kinds[j]), int(orders[j]), float(c[i, j]), float(c[i, j]), float(e[i, j]), sig))
        if sig and kinds[j] == "harmonic":
            n_sig += 1
        elif sig:
            n_cage += 1
    return FamilyEvidence(fault="ball", method=method, fundamental_Hz=float(bsf_Hz), tolerance=float(tolerance),
                          lines=tuple(lines), n_significant=n_sig, n_sidebands=n_cage, score=float(total[i]),
                          ratio=float(r[i, 0]), detector="ball pattern")


def ball_pattern_contrast(f, S, floor, *, bsf_Hz, ftf_Hz, decoys=DECOY_RATIOS, **kw):
    """:func:`ball_pattern_evidence` and its score less the median at decoy BSF and FTF (both scaled)."""
    ev = ball_pattern_evidence(f, S, floor, bsf_Hz=bsf_Hz, ftf_Hz=ftf_Hz, **kw)
    dec = [ball_pattern_evidence(f, S, floor, bsf_Hz=bsf_Hz * d, ftf_Hz=ftf_Hz * d, **kw).score for d in decoys]
    return ev, float(ev.score - np.median(dec))


def _qualifies(ev: FamilyEvidence, contrast: float, s: Settings) -> bool:
    """Enough evidence for a fault verdict: harmonics and score (and cage lines for the ball pattern)."""
    if ev.detector == "ball pattern":
        return (ev.n_significant >= s.min_harmonics and ev.n_sidebands >= s.ball_min_cage
                and contrast >= s.ball_min_score)
    return ev.n_significant >= s.min_harmonics and contrast >= s.min_score


@dataclass(frozen=True)
class MethodResult:
    """One of Smith & Randall's three methods: its SES and the evidence of each family."""

    method: str
    band_Hz: tuple[float, float]
    f_Hz: np.ndarray = field(repr=False)
    ses: np.ndarray = field(repr=False)
    floor: np.ndarray = field(repr=False)
    evidence: dict          # fault -> FamilyEvidence
    contrast: dict          # fault -> score less the decoys' median
    verdict: str            # this method alone: a fault, "healthy" or "not diagnosable"
    margin: float           # best score less the next family's (>= 0)


@dataclass(frozen=True, eq=False)
class Diagnosis:
    """Result of :func:`diagnose` (DIAGNOSIS.md section 3).

    Attributes
    ----------
    verdict : str
        ``healthy``, ``inner``, ``outer``, ``ball`` or ``not diagnosable``.
    scores : dict
        Score per class. Faults: the best decoy-corrected family score over the three methods
        (sum of dB over the threshold of the significant harmonics, plus ``sideband_weight`` times
        that of the sidebands, less the median of the same at decoy fundamentals). ``healthy``:
        ``min_score`` less the best fault score, clipped at 0.
    method : str or None
        The method that carried the evidence of the verdict (``raw``, ``cpw``, ``kurtogram``).
    band_Hz : (float, float)
        Demodulation band of that method (the kurtogram's band for ``kurtogram``), Hz.
    frequencies : dict
        Kinematic fault frequencies used (Hz), with the outer-ring spin.
    tolerance : float
        Relative half-width of the first-harmonic search window.
    ratio, slip, outer_spin_rpm : float or None
        For the verdict family: measured / kinematic frequency, apparent slip 1 - ratio, and the
        outer-ring speed (rpm) that would explain the ratio with no slip.
    methods : dict
        method -> :class:`MethodResult`.
    kurtogram : Kurtogram
    reason : str
        One line saying why this verdict.
    """

    verdict: str
    scores: dict
    method: str | None
    band_Hz: tuple
    frequencies: dict
    tolerance: float
    ratio: float | None
    slip: float | None
    outer_spin_rpm: float | None
    methods: dict
    kurtogram: Kurtogram
    reason: str
    fs_Hz: float
    rpm: float
    temperature_K: float | None
    settings: Settings

    def evidence(self) -> dict:
        """fault -> evidence dict of the method that carried that fault's best score."""
        out = {}
        for fault in FAULTS:
            best = max(self.methods.values(), key=lambda m: m.contrast[fault])
            d = best.evidence[fault].to_dict()
            d["contrast"] = best.contrast[fault]
            d["found"] = [{"order": ln["order"], "kind": ln["kind"], "Hz": ln["found_Hz"],
                           "prominence_dB": ln["prominence_dB"]} for ln in d["lines"] if ln["significant"]]
            out[fault] = d
        return out

    def to_dict(self) -> dict:
        """Plain JSON-able dict: verdict, scores, band_Hz, evidence, and the rest."""
        kg = self.kurtogram
        d = {
            "verdict": self.verdict,
            "scores": {k: round(float(v), 3) for k, v in self.scores.items()},
            "method": self.method,
            "band_Hz": [float(self.band_Hz[0]), float(self.band_Hz[1])],
            "reason": self.reason,
            "rpm": self.rpm, "fs_Hz": self.fs_Hz, "temperature_K": self.temperature_K,
            "frequencies_Hz": self.frequencies,
            "tolerance": self.tolerance,
            "ratio": self.ratio, "slip": self.slip, "outer_spin_rpm": self.outer_spin_rpm,
            "kurtogram": {"centre_Hz": kg.centre_Hz, "bandwidth_Hz": kg.bandwidth_Hz,
                          "level": kg.level, "kurtosis_max": kg.kurtosis_max,
                          "kurtosis": "excess (Gaussian = 0)" if kg.excess else "raw (Gaussian = 2)"},
            "methods": {m: {"verdict": r.verdict, "margin": r.margin, "band_Hz": list(r.band_Hz),
                            "scores": r.contrast} for m, r in self.methods.items()},
            "evidence": self.evidence(),
            "settings": dataclasses.asdict(self.settings),
        }
        return json.loads(json.dumps(d, default=float))

    def plot(self, path, *, overwrite=False):
        """SES with fault-frequency cursors and the kurtogram with the band (diagnosis_plots)."""
        from .diagnosis_plots import plot_diagnosis
        return plot_diagnosis(self, path, overwrite=overwrite)


def _method_verdict(ev, contrast, s: Settings):
    qualified = {k: c for k, c in contrast.items() if _qualifies(ev[k], c, s)}
    if not qualified:
        single = any(ev[k].n_significant >= 1 and c >= s.min_score for k, c in contrast.items()
                     if ev[k].detector == "comb")
        return ("not diagnosable" if single else "healthy"), 0.0
    best = max(qualified, key=qualified.get)
    second = max([max(c, 0.0) for k, c in contrast.items() if k != best] or [0.0])
    if second >= s.ambiguity_ratio * qualified[best]:
        return "not diagnosable", 0.0
    return best, float(qualified[best] - second)


def diagnose(x, fs, *, bearing: Bearing, rpm: float, temperature_K: float | None = None,
             outer_rpm: float | None = None, settings: Settings = DEFAULTS,
             resolution_Hz: float | None = None) -> Diagnosis:
    """Diagnose one vibration record (DIAGNOSIS.md sections 2-3; Smith & Randall 2015).

    Parameters
    ----------
    x : array_like, shape (N,)
        Acceleration in physical units (g or m/s^2), constant speed.
    fs : float
        Sampling rate, Hz.
    bearing : Bearing
        Geometry (e.g. ``catalogue.get_bearing("6205-2RS")``).
    rpm : float
        Shaft (inner-ring) speed, rpm.
    temperature_K : float, optional
        Operating temperature: the outer-ring spin then follows ``kinematics.spin_law_rpm`` and its
        spread over +- ``settings.temperature_uncertainty_K`` widens the search window.
    outer_rpm : float, optional
        Known outer-ring speed, rpm (instead of the spin law).
    settings : Settings
        Thresholds; :data:`DEFAULTS` for every record.
    resolution_Hz : float, optional
        SES resolution asked, Hz; default the smallest sideband spacing / ``resolution_factor``.

    Returns
    -------
    Diagnosis

    Raises
    ------
    InputError
        fs <= 0, rpm <= 0, NaN/inf samples, a signal too short for the resolution asked.
    """
    s = settings
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise InputError(f"signal shape {x.shape} is not allowed: one channel (1-D) is needed")
    if not (np.isfinite(fs) and fs > 0):
        raise InputError(f"fs = {fs!r} is not allowed: the sampling rate must be a finite number > 0 Hz")
    if not (np.isfinite(rpm) and rpm > 0):
        raise InputError(f"rpm = {rpm!r} is not allowed: the shaft speed must be a finite number > 0")
    if not np.all(np.isfinite(x)):
        raise InputError(f"signal contains {int(np.sum(~np.isfinite(x)))} NaN or inf samples: only finite "
                         f"values are allowed")
    fr = rpm / 60.0
    tol, fo = search_tolerance(bearing, rpm, temperature_K, s,
                               None if outer_rpm is None else outer_rpm / 60.0)
    fq = bearing_frequencies(bearing, fr, fo)
    # Sidebands (DIAGNOSIS.md section 1): the load zone is fixed to the ground, so an inner defect
    # is modulated at f_i, a ball defect at the (ground-frame) FTF, an outer defect at |f_o|.
    spacing = min(fr, abs(fq.ftf_Hz))
    need = spacing / s.resolution_factor if resolution_Hz is None else float(resolution_Hz)
    if not (np.isfinite(need) and need > 0):
        raise InputError(f"resolution_Hz = {resolution_Hz!r} is not allowed: a number > 0 Hz")
    if fs / x.size > need:
        raise InputError(f"signal of {x.size} samples ({x.size / fs:.3g} s) is too short for the resolution "
                         f"asked, {need:.3g} Hz: at least {math.ceil(fs / need)} samples "
                         f"({1 / need:.3g} s) are needed")
    # Spin sidebands closer than the record resolves are not searched.
    sb_outer = abs(fo) if abs(fo) >= s.resolution_factor * fs / x.size else 0.0
    fams = {"outer": (fq.bpfo_Hz, sb_outer), "inner": (fq.bpfi_Hz, fr), "ball": (fq.ball_defect_Hz, abs(fq.ftf_Hz))}
    top = max(v for v, _ in fams.values())
    fmax = (s.n_harmonics + 1.5) * top * (1 + tol) + max(sb for _, sb in fams.values())
    if fmax >= fs / 2:
        raise InputError(f"fs = {fs:g} Hz is too low for this bearing at {rpm:g} rpm: the SES must reach "
                         f"{fmax:.4g} Hz, i.e. fs > {2 * fmax:.4g} Hz")
    # Trim to the longest 5-smooth length (a few samples at most): FFTs of a length with a large
    # prime factor (CWRU: 121991 = 43 x 2837) are several times slower.
    n_fast = x.size
    while _fft.next_fast_len(n_fast, real=True) != n_fast:
        n_fast -= 1
    x = x[:n_fast] - x[:n_fast].mean()
    # Every step below is circular (FFT): the jump from the last sample back to the first would be
    # an impulse, which pre-whitening magnifies into the most impulsive band of the kurtogram.
    # A short Tukey taper brings both ends smoothly to zero.
    x = x * _sig.windows.tukey(x.size, 2 * s.edge_taper)
    resid, _ = discrete_random_separation(x, fs)
    y3 = cepstral_prewhitening(resid)
    # The demodulation band must lie above the envelope frequencies searched (fmax): a band reaching
    # down into them holds the shaft-rate harmonics and the fault lines themselves as base-band
    # content, whose squared envelope is their beat, not a modulation of a resonance.
    kg = fast_kurtogram(y3, fs, min_bandwidth_Hz=s.min_band_factor * top,
                        min_frequency_Hz=s.kurtogram_min_factor * fmax,
                        max_frequency_Hz=s.kurtogram_max_fraction * fs / 2)
    runs = {"raw": (x, (0.0, fs / 2)), "cpw": (cepstral_prewhitening(x), (0.0, fs / 2)),
            "kurtogram": (y3, kg.band_Hz)}
    methods = {}
    for name, (sig, band) in runs.items():
        f, S = squared_envelope_spectrum(sig, fs, band)
        keep = f <= fmax
        f, S = f[keep], S[keep]
        df = f[1] - f[0]
        floor = running_floor(S, max(31, s.floor_width_Hz_per_shaft * fr / df))
        ev, con = {}, {}
        for fault, (f0, sb) in fams.items():
            ev[fault], con[fault] = family_contrast(f, S, floor, fault=fault, fundamental_Hz=f0,
                                                    sideband_Hz=sb, shaft_Hz=fr, tolerance=tol,
                                                    settings=s, method=name)
        if s.ball_pattern and name != "raw":
            # Ball lines are slip-smeared and weak: integrate their energy (ball_pattern_evidence).
            # Not in the raw SES, whose discrete lines (shaft harmonics, their beats) fill the
            # slip-wide windows; there the peak comb alone is used, and needs corroboration anyway.
            bev, bcon = ball_pattern_contrast(f, S, floor, bsf_Hz=fq.bsf_Hz, ftf_Hz=abs(fq.ftf_Hz),
                                              shaft_Hz=fr,
                                              bpfi_Hz=(fq.bpfi_Hz, fq.bpfi_Hz * ev["inner"].ratio),
                                              bpfo_Hz=(fq.bpfo_Hz, fq.bpfo_Hz * ev["outer"].ratio),
                                              tolerance=tol, settings=s, method=name)
            # Kept only where it qualifies and beats the comb, so a sub-threshold pattern never
            # raises the ball score against another family (ambiguity_ratio).
            if _qualifies(bev, bcon, s) and (bcon > con["ball"] or not _qualifies(ev["ball"], con["ball"], s)):
                ev["ball"], con["ball"] = bev, bcon
        v, margin = _method_verdict(ev, con, s)
        methods[name] = MethodResult(name, tuple(float(b) for b in band), f, S, floor, ev, con, v, margin)
    # The raw SES still holds the discrete components (shaft-locked, electrical): a comb there that
    # neither method that removes them (CPW, DRS + CPW) shows is a beat of discrete lines, not a
    # bearing signal, which slips 1-2 % at random and so survives the removal (DIAGNOSIS.md
    # section 2 step 2). Such a raw verdict stands only when corroborated.
    uncorroborated = None
    raw = methods["raw"]
    if s.corroborate_raw and raw.verdict in FAULTS and not any(
            _qualifies(methods[m].evidence[raw.verdict], methods[m].contrast[raw.verdict], s)
            for m in ("cpw", "kurtogram")):
        uncorroborated = raw.verdict
        methods["raw"] = dataclasses.replace(raw, verdict="not diagnosable", margin=0.0)
    best_scores = {k: max(m.contrast[k] for m in methods.values()) for k in FAULTS}
    scores = {k: max(0.0, v) for k, v in best_scores.items()}
    scores["healthy"] = max(0.0, s.min_score - max(scores.values()))
    decided = [m for m in methods.values() if m.verdict in FAULTS]
    ratio = slip = spin = None
    if decided:
        win = max(decided, key=lambda m: m.margin)
        rivals = [m for m in decided if m.verdict != win.verdict and m.margin >= s.ambiguity_ratio * win.margin]
        if rivals:
            verdict, method = "not diagnosable", None
            reason = (f"methods disagree: {win.method} says {win.verdict}, "
                      + ", ".join(f"{m.method} says {m.verdict}" for m in rivals))
        else:
            verdict, method = win.verdict, win.method
            e = win.evidence[verdict]
            ratio = e.ratio
            slip = 1.0 - ratio
            spin = 60.0 * (fr - ratio * (fr - fo))
            found = ", ".join(f"{ln.order}x at {ln.found_Hz:.1f} Hz ({ln.prominence_dB:.0f} dB)"
                              for ln in e.lines if ln.significant and ln.kind == "harmonic")
            if e.detector == "ball pattern":
                reason = (f"{verdict}: {e.n_significant} slip-smeared BSF harmonics ({found}) and "
                          f"{e.n_sidebands} cage-rate lines in the {win.method} SES (ball-pattern detector)")
            else:
                reason = (f"{verdict}: {e.n_significant} harmonics ({found}) and {e.n_sidebands} sidebands "
                          f"in the {win.method} SES")
    elif uncorroborated is not None:
        verdict, method = "not diagnosable", None
        e = raw.evidence[uncorroborated]
        reason = (f"the raw SES shows a {uncorroborated} comb ({e.n_significant} harmonics at "
                  f"{e.ratio:.4f} x the kinematic value) that neither the CPW nor the DRS + kurtogram "
                  f"SES confirms: discrete components, not a bearing signal")
    elif any(m.verdict == "not diagnosable" for m in methods.values()):
        verdict, method = "not diagnosable", None
        reason = "ambiguous: two families of similar strength, or a single harmonic only"
    else:
        verdict, method = "healthy", None
        reason = "no family has significant harmonics in any of the three SES"
    band = methods[method].band_Hz if method else kg.band_Hz
    freqs = {"shaft": fr, "outer_ring": fo, "ftf": fq.ftf_Hz, "bpfo": fq.bpfo_Hz, "bpfi": fq.bpfi_Hz,
             "bsf": fq.bsf_Hz, "ball_defect": fq.ball_defect_Hz}
    return Diagnosis(verdict=verdict, scores=scores, method=method, band_Hz=band, frequencies=freqs,
                     tolerance=tol, ratio=ratio, slip=slip, outer_spin_rpm=spin, methods=methods,
                     kurtogram=kg, reason=reason, fs_Hz=float(fs), rpm=float(rpm),
                     temperature_K=None if temperature_K is None else float(temperature_K), settings=s)
