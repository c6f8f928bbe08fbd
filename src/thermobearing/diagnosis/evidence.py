"""Evidence for one candidate fault family in a squared envelope spectrum (docs/diagnosis.rst §3).

Harmonic families with sidebands and carried ratios (:func:`family_evidence`), the smeared,
cage-modulated ball pattern (:func:`ball_pattern_evidence`), decoy contrasts, the running-median
noise floor and the search tolerance. Used by :func:`thermobearing.diagnosis.verdict.diagnose`.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import median_filter

from thermobearing.diagnosis.settings import DEFAULTS, Settings
from thermobearing.diagnosis.significance import combined_p_value, line_p_value
from thermobearing.errors import InputError
from thermobearing.model.params import Bearing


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
    #: Bins of the window the line was the maximum of (0: not a peak search, e.g. ball pattern).
    window_bins: int = 0
    #: Probability that noise alone puts a line this prominent in that window
    #: (:func:`thermobearing.diagnosis.significance.line_p_value`); 1 for a shaft-coincident line.
    p_value: float = 1.0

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
    #: Prominence (dB) of the SES peak where the comb puts its fundamental, ratio x fundamental_Hz
    #: within the narrow (local) window; -inf if none (require_fundamental).
    fundamental_dB: float = -math.inf
    #: That peak sits on a shaft harmonic: the fundamental cannot be told from the shaft line.
    fundamental_on_shaft: bool = False
    #: False-alarm probability of the harmonics together against the local noise floor
    #: (:func:`thermobearing.diagnosis.significance.combined_p_value`); 1 when not computed.
    p_value: float = 1.0

    def to_dict(self):
        d = dataclasses.asdict(self)
        d["lines"] = [ln.to_dict() for ln in self.lines]
        if not math.isfinite(d["fundamental_dB"]):
            d["fundamental_dB"] = None  # strict JSON has no -Infinity
        return d


def running_floor(S, width_bins):
    """Running median of a spectrum over ``width_bins`` (odd) bins: the local noise floor."""
    width = int(width_bins) | 1
    floor = median_filter(S, size=width, mode="nearest")
    pos = floor[floor > 0]
    eps = pos.min() if pos.size else 1.0
    return np.maximum(floor, eps)


def spin_Hz(bearing: Bearing, rpm: float, temperature_K: float | None, spin_law=None):
    """Outer-ring spin of a named temperature law (model.spin, docs/model.rst §10), Hz; 0 without T.

    ``spin_law``: a law name (default ``model.spin.DEFAULT_LAW``), evaluated for the bearing's
    catalogue materials (a bearing without known materials is refused), or a callable
    ``(rpm, temperature_K) -> outer rpm`` (e.g. a simulation's own law and materials).
    """
    if temperature_K is None:
        return 0.0
    if callable(spin_law):
        return float(spin_law(float(rpm), float(temperature_K))) / 60.0
    from thermobearing.model.spin import spin_for_bearing

    return spin_for_bearing(bearing, float(rpm), float(temperature_K), spin_law).outer_rpm / 60.0


def search_tolerance(bearing: Bearing, rpm: float, temperature_K: float | None = None,
                     settings: Settings = DEFAULTS, outer_Hz: float | None = None,
                     spin_law=None) -> tuple[float, float]:
    """Relative half-width of the first-harmonic search window, and the outer-ring spin (Hz).

    tol = speed_uncertainty + slip + spread, where spread is the largest relative change of
    abs(f_i - f_o) when the temperature moves by +-temperature_uncertainty_K around ``temperature_K``
    (outer-ring spin law ``spin_law`` of docs/model.rst §10, :func:`spin_Hz`). Without a temperature
    the outer ring is taken
    as fixed (or turning at ``outer_Hz``) and the spread is zero (docs/diagnosis.rst §3).
    """
    fi = rpm / 60.0
    if outer_Hz is not None:
        return settings.speed_uncertainty + settings.slip, float(outer_Hz)
    fo = spin_Hz(bearing, rpm, temperature_K, spin_law)
    spread = 0.0
    if temperature_K is not None:
        dT = settings.temperature_uncertainty_K
        for T in (max(temperature_K - dT, 1.0), temperature_K + dT):
            try:
                fo_t = spin_Hz(bearing, rpm, T, spin_law)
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


def shaft_line_bins(f, S, shaft_Hz, settings: Settings = DEFAULTS):
    """Bins of an SES that belong to the shaft harmonics' lines: those within the coincidence
    distance of k x shaft (``shaft_exclusion``, ``min_bins`` bins), and the monotone skirt on either
    side (the leakage of a strong line falls off over several bins; a line of its own beside it
    rises again)."""
    s = settings
    df = f[1] - f[0]
    mask = np.zeros(S.size, dtype=bool)
    if not shaft_Hz > 0:
        return mask
    for k in range(1, int(f[-1] / shaft_Hz) + 1):
        c = k * shaft_Hz
        d = max(s.shaft_exclusion * c, s.min_bins * df)
        lo, hi = max(int(np.ceil((c - d) / df)), 0), min(int(np.floor((c + d) / df)), S.size - 1)
        if hi < lo:
            continue
        while lo > 0 and S[lo - 1] < S[lo]:
            lo -= 1
        while hi < S.size - 1 and S[hi + 1] < S[hi]:
            hi += 1
        mask[lo:hi + 1] = True
    return mask


def family_evidence(f, S, floor, *, fault, fundamental_Hz, sideband_Hz, shaft_Hz, tolerance,
                    settings: Settings = DEFAULTS, method="", resolve_shaft=False,
                    modulation_Hz: float | None = None) -> FamilyEvidence:
    """Search harmonics (and sidebands) of one fault frequency in an SES (docs/diagnosis.rst §2 step 5).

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
    resolve_shaft : bool
        Apply ``settings.shaft_resolved`` (a fundamental on a shaft harmonic is judged on the
        harmonics resolved from the shaft lines); the kinematic search only, not the decoys.
    modulation_Hz : float, optional
        A modulation whose sidebands of the first harmonic may be taken for it (abs(f_o) for the
        outer family of a creeping ring, searched for even where too close to count as sidebands);
        default ``sideband_Hz``. The comb seeded on those neighbours is followed too.

    Returns
    -------
    FamilyEvidence
    """
    s = settings
    df = f[1] - f[0]
    thr = s.threshold_dB

    def on_shaft(fk):
        k = round(fk / shaft_Hz) if shaft_Hz > 0 else 0
        return k >= 1 and abs(fk - k * shaft_Hz) <= max(s.shaft_exclusion * fk, s.min_bins * df)

    # A fundamental this record cannot tell from a shaft harmonic (shaft_resolved): the harmonics
    # that also coincide are skipped and replaced by the next ones, and each window is searched
    # beside the shaft harmonics (their bins masked), so that the comb is judged on the lines the
    # record resolves from the shaft (the paper's bearing: BPFI ~ 5.01 x shaft, its 5th and 6th
    # harmonics 2-3 Hz from the shaft lines in a 1 s record).
    resolve = resolve_shaft and s.shaft_resolved and on_shaft(fundamental_Hz)
    S_search = S
    if resolve:
        S_search = np.where(shaft_line_bins(f, S, shaft_Hz, s), 0.0, S)
    def follow(seed):
        # One comb, followed from its first harmonic (the window's largest peak, or ``seed``).
        ratio, located, first = 1.0, False, None
        lines, n_sig, n_sb, score = [], 0, 0, 0.0
        n_searched, h = 0, 0
        counted = set()  # SES bins already counted as a harmonic of this comb
        while n_searched < s.n_harmonics and h < s.n_harmonics + s.shaft_extra_harmonics:
            h += 1
            centre = h * fundamental_Hz * ratio
            tol = s.local_tolerance if located else tolerance
            half = max(tol * h * fundamental_Hz, s.min_bins * df)
            if (centre + half) / df >= S.size - 1:
                break
            if resolve and (h == 1 or on_shaft(centre)):
                continue  # on a shaft harmonic at this resolution: no evidence either way
            n_searched += 1
            i = _window_max(S_search, np.floor((centre - half) / df), np.ceil((centre + half) / df))
            if i is None:
                break
            if h == 1:
                i = i if seed is None else seed
                first = (i, centre, half)
            if resolve and S_search[i] <= 0:
                i = _window_max(S, np.floor((centre - half) / df), np.ceil((centre + half) / df))
            prom = 20 * math.log10(S[i] / floor[i]) if S[i] > 0 else -np.inf
            fk = f[i]
            # Beside a shaft line, only a peak of its own (a local maximum outside the line's skirt)
            # is a line of the family.
            coincident = on_shaft(fk) or (resolve and (S_search[i] <= 0 or S[i] < S[i - 1]
                                                       or (i + 1 < S.size and S[i] < S[i + 1])))
            # One line is one harmonic: where the windows overlap (a fundamental of a few bins, min_bins
            # wide windows) the same bin was found again as 2x and 3x ("1x, 2x, 3x at 4.8 Hz": a cage
            # comb, hence a ball fault, in white noise).
            # A harmonic lies within the tolerance of its kinematic frequency, give or take the bin it
            # falls in. The windows are at least min_bins wide: for a fundamental of a few bins they
            # reach tens of per cent from it, and the located ratio drifted with them (in white noise
            # at 1.2 Hz bins, '1x at 3.8 Hz, 3x at 8.8 Hz' was a cage comb of FTF 5 Hz: a ball fault).
            far = abs(fk - h * fundamental_Hz) > (tolerance + s.local_tolerance) * h * fundamental_Hz + df
            repeat = i in counted or far
            sig = prom >= thr and not coincident and not repeat
            w_bins = int(np.ceil((centre + half) / df)) - max(int(np.floor((centre - half) / df)), 1) + 1
            if resolve:
                w_bins = max(int(np.count_nonzero(S_search[max(int(np.floor((centre - half) / df)), 1):
                                                           int(np.ceil((centre + half) / df)) + 1])), 1)
            p_line = 1.0 if coincident or repeat else line_p_value(prom, w_bins)
            lines.append(Line("harmonic", h, float(centre), float(fk), float(prom), bool(sig), bool(coincident),
                              w_bins, p_line))
            if sig:
                n_sig += 1
                score += prom - thr
                ratio = fk / (h * fundamental_Hz)
                located = True
                counted.add(i)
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
        return lines, n_sig, n_sb, score, ratio, located, first

    lines, n_sig, n_sb, score, ratio, located, first = follow(None)
    n_seeds = 1
    modulation = sideband_Hz if modulation_Hz is None else modulation_Hz
    if modulation > 0 and located and first is not None and lines and lines[0].significant:
        # Carrier or sideband? Where the modulation is slow (abs(f_o) of a creeping ring: the defect
        # passes the load zone once per turn) a sideband of the first harmonic lies in its window
        # and can be the larger peak; followed as the fundamental it drifts off the higher
        # harmonics. The comb seeded on the first harmonic's +-sideband neighbours is followed too;
        # the family p is paid for the seeds tried (Bonferroni).
        i1, c1, h1 = first
        for sign in (-1, 1):
            c = f[i1] + sign * modulation
            if abs(c - f[i1]) < s.min_bins * df or abs(c - c1) > h1:
                continue
            # The neighbour's peak, within min_bins bins of where it should be and clear of i1 itself.
            ks = np.arange(max(int(np.floor((c - s.min_bins * df) / df)), 1),
                           min(int(np.ceil((c + s.min_bins * df) / df)), S.size - 1) + 1)
            ks = ks[np.abs(ks - i1) >= s.min_bins]
            if ks.size == 0:
                continue
            j = int(ks[np.argmax(S_search[ks])])
            n_seeds += 1
            alt = follow(j)
            # Kept where it holds more harmonics and lies nearer the kinematic value than the first
            # comb (with the spin known, a sideband stands abs(f_o) off it; a comb strung across
            # another source's lines by a weaker seed lies further off).
            if alt[1] > n_sig and abs(alt[4] - 1.0) < abs(ratio - 1.0):
                lines, n_sig, n_sb, score, ratio, located, first = alt
    # The fundamental where the comb's measured ratio puts it (require_fundamental); on a shaft
    # harmonic it cannot be told from the shaft line, which the verdict then has to allow for.
    fund_dB, fund_on_shaft = -math.inf, False
    if located:
        c1 = ratio * fundamental_Hz
        half = max(s.local_tolerance * fundamental_Hz, s.min_bins * df)
        i = _window_max(S, np.floor((c1 - half) / df), np.ceil((c1 + half) / df))
        if i is not None and S[i] > 0:
            fund_dB = 20 * math.log10(S[i] / floor[i])
            # With shaft_resolved the fundamental is on a shaft harmonic by construction, whatever
            # bin beside it the carried ratio points to.
            fund_on_shaft = resolve or on_shaft(f[i])
    p_fam = min(1.0, n_seeds * combined_p_value([ln.p_value for ln in lines if ln.kind == "harmonic"],
                                                s.p_line_floor))
    return FamilyEvidence(fault=fault, method=method, fundamental_Hz=float(fundamental_Hz),
                          tolerance=float(tolerance), lines=tuple(lines), n_significant=n_sig,
                          n_sidebands=n_sb, score=float(score), ratio=float(ratio), fundamental_dB=float(fund_dB),
                          fundamental_on_shaft=bool(fund_on_shaft), p_value=float(p_fam))


#: Decoy fundamentals, as ratios to the kinematic one: off every physical ratio of the families and
#: far outside any search tolerance. Their median score measures how readily a comb "hits" lines
#: of this SES by chance (a dense forest of lines in a raw SES), and is subtracted.
DECOY_RATIOS = (0.79, 0.84, 0.89, 0.94, 1.06, 1.11, 1.16, 1.21)


def family_contrast(f, S, floor, *, fundamental_Hz, decoys=DECOY_RATIOS, **kw):
    """:func:`family_evidence` at the kinematic fundamental, and its score less the decoys' median."""
    ev = family_evidence(f, S, floor, fundamental_Hz=fundamental_Hz, **kw)
    kw.pop("resolve_shaft", None)  # decoys are searched as always (they measure chance hits)
    dec = [family_evidence(f, S, floor, fundamental_Hz=fundamental_Hz * r, **kw).score for r in decoys]
    return ev, float(ev.score - np.median(dec))


def ball_pattern_evidence(f, S, floor, *, bsf_Hz, ftf_Hz, shaft_Hz, bpfi_Hz, bpfo_Hz, tolerance,
                          settings: Settings = DEFAULTS, method="", n_ratios=41, explained_Hz=()) -> FamilyEvidence:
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
    comb measured in this SES (``bpfi_Hz``, ``bpfo_Hz`` may be sequences), and the lines
    ``explained_Hz`` of another located source (the varying-compliance lattice), are skipped, so
    that an inner- or outer-race comb does not read as a ball pattern. The r with the largest score
    is kept.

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
    expl = np.concatenate([np.array(expl, dtype=float), np.asarray(explained_Hz, dtype=float).ravel()])
    dist = np.min(np.abs(c[..., None] - expl[None, None, :]), axis=-1) if expl.size else np.full(c.shape, np.inf)
    lo = np.clip(np.floor((c - half) / df).astype(int), 1, n - 1)
    hi = np.clip(np.ceil((c + half) / df).astype(int), 1, n - 1)
    valid = ((c + half) / df < n - 1) & (dist > np.maximum(s.ball_explain * c, half + s.min_bins * df))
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



def foreign_combs(f, S, floor, *, shaft_Hz, own_Hz=(), tolerance=0.03, settings: Settings = DEFAULTS,
                  max_candidates=None):
    """Fundamentals of harmonic combs in an SES that belong to no searched family ("another source").

    The strongest significant peaks p of the SES (``threshold_dB`` over the floor; at most
    ``max_candidates``, default 4 x ``n_harmonics``, strongest first) are tried as the fundamental
    of a comb with shaft-rate sidebands, searched in the narrow ``local_tolerance`` window. A peak
    is not tried when it lies below the shaft rate, on a shaft harmonic, within ``tolerance`` of a
    line in ``own_Hz`` (the searched bearing's fundamentals: BSF harmonics, BPFI, BPFO), or on a
    harmonic or shaft sideband of a comb already kept. The ball's own FTF sidebands are not
    excluded: 2 x BSF - FTF of one bearing can lie within a per cent of another's BPFO (CWRU:
    6203-2RS and 6205-2RS), and excluding them there lets the other bearing's comb through. It is kept when its comb would qualify as a fault of its own: the
    fundamental, ``min_harmonics`` significant harmonics and a decoy-corrected score of
    ``min_score`` or more (:func:`family_contrast`). Another bearing's race fault, a gear mesh or
    an electrical line family forms such a comb; the ball-pattern detector must not read its lines
    and their sidebands as slip-smeared ball lines (``ball_foreign``).
    """
    from scipy.signal import find_peaks

    s = settings
    df = f[1] - f[0]
    if not shaft_Hz > 0:
        return []
    with np.errstate(divide="ignore"):
        prom = 20 * np.log10(np.maximum(S, np.finfo(float).tiny) / floor)
    peaks, _ = find_peaks(prom, height=s.threshold_dB)
    peaks = peaks[np.argsort(-prom[peaks], kind="stable")][:max_candidates or 4 * s.n_harmonics]
    own = np.asarray(own_Hz, dtype=float)
    kept: list[float] = []

    def near(p, lines, rel):
        return lines.size > 0 and bool(np.any(np.abs(p - lines) <= np.maximum(rel * lines, s.min_bins * df)))

    for i in peaks:
        p = float(f[i])
        if p < shaft_Hz or 2 * p > f[-1] or near(p, own, tolerance):
            continue
        k = round(p / shaft_Hz)
        if k >= 1 and abs(p - k * shaft_Hz) <= max(s.shaft_exclusion * p, s.min_bins * df):
            continue
        family = np.array([h * q + sb for q in kept for h in range(1, s.n_harmonics + 1)
                           for sb in (-shaft_Hz, 0.0, shaft_Hz)])
        if near(p, family, s.local_tolerance):
            continue
        ev, con = family_contrast(f, S, floor, fault="foreign", fundamental_Hz=p, sideband_Hz=shaft_Hz,
                                  shaft_Hz=shaft_Hz, tolerance=s.local_tolerance, settings=s)
        if (ev.n_significant >= s.min_harmonics and con >= s.min_score and ev.fundamental_dB >= s.threshold_dB
                and not ev.fundamental_on_shaft):
            kept.append(p * ev.ratio)
    return sorted(kept)
