"""Evidence levels of a diagnosis: verdict rules per method and the significance of each family.

docs/diagnosis.rst §3 and §5. A verdict needs a *consistent pattern* (``_qualifies``: harmonics
with their fundamental, a score over the decoys); ``healthy`` needs *no significant evidence*,
which is a weaker condition than "no verdict": a family may be significant against the noise
floor (:mod:`thermobearing.diagnosis.significance`) without a pattern strong or clean enough to
name it. Such a record is ``not diagnosable`` with that family as the ``suspect``, never
``healthy``; where exactly one family is significant and no rival comes near, it is named.
"""
from __future__ import annotations

from thermobearing.diagnosis.settings import FAULTS, Settings
from thermobearing.diagnosis.significance import strength

#: Methods in which significance is assessed: those that remove the discrete components (the raw
#: SES holds shaft-locked and electrical lines whose beats form combs of their own).
SIGNIFICANCE_METHODS = ("cpw", "kurtogram")


def qualifies(ev, contrast: float, s: Settings) -> bool:
    """Enough evidence for a fault verdict: harmonics and score (and cage lines for the ball pattern)."""
    if ev.detector == "ball pattern":
        return (ev.n_significant >= s.min_harmonics and ev.n_sidebands >= s.ball_min_cage
                and contrast >= s.ball_min_score)
    if ev.fault == "ball" and s.ball_comb_cage and cage_sidebands(ev) < s.ball_min_cage:
        return False  # no cage modulation: a comb near 2 x BSF, not a ball orbiting the load zone
    return ev.n_significant >= s.min_harmonics and contrast >= s.min_score and has_fundamental(ev, s)


def cage_sidebands(ev) -> int:
    """Significant sidebands of a comb no more prominent than the harmonic they flank: the load
    zone's modulation q(t) >= 0 has Fourier coefficients no larger in modulus than its mean, so a
    modulation sideband never exceeds its carrier line (``ball_comb_cage``). The comparison is of
    prominences over the local SES floor, an approximation of the amplitude comparison where the
    floor differs little between the carrier and its +-FTF sidebands (FTF is a few bins)."""
    carrier = {ln.order: ln.prominence_dB for ln in ev.lines if ln.kind == "harmonic" and ln.significant}
    return sum(1 for ln in ev.lines if ln.kind.endswith("sideband") and ln.significant
               and ln.order in carrier and ln.prominence_dB <= carrier[ln.order])


def has_fundamental(ev, s: Settings) -> bool:
    """require_fundamental: the comb's fundamental is there; on a shaft harmonic it cannot be told
    from the shaft line, and one more significant harmonic stands in for it."""
    if not s.require_fundamental or ev.detector != "comb":
        return True
    return ev.fundamental_dB >= s.threshold_dB and (
        not ev.fundamental_on_shaft or ev.n_significant >= s.min_harmonics + 1)


def with_article(word: str) -> str:
    """``word`` after its indefinite article ("an inner", "a ball"), for the reasons."""
    return f"{'an' if word[:1] in 'aeiou' else 'a'} {word}"


def method_decision(ev, contrast, s: Settings):
    """One method's (verdict, margin, cause) from its families' evidence and decoy-corrected scores:
    ``cause`` says why it is ``not diagnosable`` (which families, their scores, what a comb lacks),
    "" otherwise."""
    qualified = {k: c for k, c in contrast.items() if qualifies(ev[k], c, s)}
    if not qualified:
        single = [k for k, c in contrast.items()
                  if ev[k].detector == "comb" and ev[k].n_significant >= 1 and c >= s.min_score]
        if not single:
            return "healthy", 0.0, ""
        return "not diagnosable", 0.0, "; ".join(
            f"{with_article(k)} comb scoring {contrast[k]:.1f} that does not qualify "
            f"({_lacks(ev[k], s)})" for k in single)
    best = max(qualified, key=qualified.get)
    rivals = {k: max(c, 0.0) for k, c in contrast.items() if k != best}
    second = max(rivals.values() or [0.0])
    if second >= s.ambiguity_ratio * qualified[best]:
        rival = max(rivals, key=rivals.get)
        return "not diagnosable", 0.0, (f"{best} ({qualified[best]:.1f}) and {rival} ({second:.1f}) of similar "
                                        f"strength (within ambiguity_ratio {s.ambiguity_ratio:g})")
    return best, float(qualified[best] - second), ""


def _lacks(ev, s: Settings) -> str:
    """What keeps a comb from qualifying, in words (:func:`qualifies`)."""
    if ev.n_significant < s.min_harmonics:
        return f"{ev.n_significant} significant harmonic, {s.min_harmonics} needed"
    if not has_fundamental(ev, s):
        return ("its fundamental lies on a shaft harmonic and one more harmonic is needed"
                if ev.fundamental_on_shaft and ev.fundamental_dB >= s.threshold_dB else "no fundamental")
    if ev.fault == "ball" and s.ball_comb_cage and cage_sidebands(ev) < s.ball_min_cage:
        return f"{cage_sidebands(ev)} cage sideband, {s.ball_min_cage} needed"
    return "too weak"


def family_alpha(s: Settings) -> float:
    """Per-test level of a family in one method: ``false_alarm`` over families x methods (Bonferroni)."""
    return s.false_alarm / (len(FAULTS) * len(SIGNIFICANCE_METHODS))


def cage_alpha(s: Settings) -> float:
    """Per-test level of the cage comb in one method (``cage_false_alarm`` over the methods)."""
    return s.cage_false_alarm / len(SIGNIFICANCE_METHODS)


def significant_comb(ev, contrast: float, s: Settings) -> bool:
    """A family's comb is significant evidence: combined p under the family level, at least
    ``min_harmonics + 1`` harmonics over ``threshold_dB`` with the fundamental (one more than a
    verdict needs, since the score is not asked for: two lines of another bearing's comb and its
    sidebands fall within a 3 % window readily, three seldom), and more than the decoys' median
    score (lines that any fundamental would hit are not evidence for this one)."""
    if ev.detector != "comb":
        return False
    return (ev.p_value < family_alpha(s) and ev.n_significant >= s.min_harmonics + 1
            and has_fundamental(ev, s) and contrast > 0.0)


def significant_cage(cage, outer_ev, outer_contrast: float, s: Settings) -> bool:
    """The cage comb (FTF harmonics) is significant ball evidence: p under the cage level, at least
    ``min_harmonics`` lines over ``threshold_dB`` with the fundamental, and no significant BPFO comb
    (:func:`significant_comb`) in the same SES, which would explain cage-rate lines (BPFO = Z x FTF
    for a fixed outer ring)."""
    if cage is None:
        return False
    return (cage.p_value < cage_alpha(s) and cage.n_significant >= s.min_harmonics
            and cage.fundamental_dB >= s.threshold_dB and not cage.fundamental_on_shaft
            and not significant_comb(outer_ev, outer_contrast, s))


def family_significance(methods: dict, s: Settings) -> dict:
    """fault -> {"strength", "significant", "method", "via"} over the significance methods.

    ``strength`` is -log10 of the smallest combined p-value of the family in those SES (for the
    ball family, of its 2 x BSF comb or its cage comb); ``significant`` whether one of them passes
    :func:`significant_comb` (or :func:`significant_cage`); ``via`` the evidence that did
    (``comb``, ``cage``, ``ball pattern``) and ``method`` the SES.
    """
    out = {}
    for fault in FAULTS:
        best = {"strength": 0.0, "significant": False, "method": None, "via": None}
        for name in SIGNIFICANCE_METHODS:
            m = methods.get(name)
            if m is None:
                continue
            ev, con = m.evidence[fault], m.contrast[fault]
            cands = []
            if ev.detector == "ball pattern":
                cands.append((qualifies(ev, con, s), strength(ev.p_value), "ball pattern"))
            else:
                cands.append((significant_comb(ev, con, s), strength(ev.p_value), "comb"))
            if fault == "ball" and m.cage is not None:
                cands.append((significant_cage(m.cage, m.evidence["outer"], m.contrast["outer"], s),
                              strength(m.cage.p_value), "cage"))
            for sig, st, via in cands:
                if (sig, st) > (best["significant"], best["strength"]):
                    best = {"strength": st, "significant": bool(sig), "method": name, "via": via}
        out[fault] = best
    return out


def suspect_of(sig: dict) -> str | None:
    """The significant family of greatest strength, or None."""
    cands = [(v["strength"], k) for k, v in sig.items() if v["significant"]]
    return max(cands)[1] if cands else None


def impulsive_band(kg, duration_s: float, s: Settings) -> tuple[bool, float]:
    """Is the kurtogram's chosen band impulsive? (flag, z-score of its kurtosis).

    Under stationary Gaussian noise the excess kurtosis of a band's complex envelope, estimated from
    M = bandwidth x duration independent samples, has mean 0 and standard deviation 2 / sqrt(M)
    (Antoni, MSSP 20 (2006) 282-307). The band is impulsive when its kurtosis is at least
    ``impulsive_kurtosis`` (a size of effect: real machines are never exactly Gaussian) and
    significant at ``false_alarm`` over the number of bands of the map (Bonferroni).
    """
    from scipy.stats import norm

    if not kg.excess:
        return False, 0.0
    m = max(kg.bandwidth_Hz * duration_s, 1.0)
    z = kg.kurtosis_max / (2.0 / m ** 0.5)
    n_bands = int(sum(kg.n_bands))
    return bool(kg.kurtosis_max >= s.impulsive_kurtosis and z >= norm.isf(s.false_alarm / n_bands)), float(z)


def impact_source(methods: dict, s: Settings):
    """The periodic pattern in the CPW or kurtogram SES that could be the source of an impulsive band:
    ``("foreign", method, None, None)`` for another source's comb (another bearing, a gear: it explains
    the impacts), else ``("comb", method, fault, evidence)`` for a comb of one of this bearing's
    families with ``min_harmonics`` harmonics and its fundamental (significant or not), or
    ``("cage", method, "ball", evidence)`` for a cage comb; None when there is none.

    Another source's comb is looked for first, in both SES: where it is, a weak comb of this
    bearing's may be its lines (its harmonics and sidebands fall in our windows), as for naming."""
    spectra = [(name, methods[name]) for name in SIGNIFICANCE_METHODS if methods.get(name) is not None]
    for name, m in spectra:
        if m.foreign:
            return ("foreign", name, None, None)
    for name, m in spectra:
        for fault, e in m.evidence.items():
            if e.detector == "comb" and e.n_significant >= s.min_harmonics and has_fundamental(e, s):
                return ("comb", name, fault, e)
        if m.cage is not None and m.cage.n_significant >= s.min_harmonics and m.cage.fundamental_dB >= s.threshold_dB:
            return ("cage", name, "ball", m.cage)
    return None


def impulsive_reason(kg, kz: float, source, s: Settings) -> str:
    """The reason of a ``not diagnosable`` verdict at level ``impulsive``: the kurtogram band ``kg``
    is impulsive (``kz`` standard errors over Gaussian noise) and ``source`` (:func:`impact_source`)
    is None or a comb of this bearing's own families, too weak for a verdict or for significance."""
    band = (f"impulsive band {kg.band_Hz[0]:.0f}-{kg.band_Hz[1]:.0f} Hz (excess kurtosis "
            f"{kg.kurtosis_max:.3g}, {kz:.0f} standard errors over Gaussian noise)")
    if source is None:
        return f"{band} with no fault family and no other periodic source in its SES: impacts at irregular intervals"
    kind, method, fault, e = source
    lines = ", ".join(f"{ln.order}x at {ln.found_Hz:.1f} Hz ({ln.prominence_dB:.0f} dB)"
                      for ln in e.lines if ln.significant and ln.kind == "harmonic")
    what = "a cage-rate (FTF) comb" if kind == "cage" else f"{with_article(fault)} comb"
    return (f"{band} and {what} in the {method} SES ({lines}; p = {e.p_value:.2g}) too weak to name "
            f"(significance needs {s.min_harmonics + 1} harmonics, a verdict a score of {s.min_score:g}): "
            f"impacts at a rate of this bearing, not evidence of health")


def record_length_notes(fams: dict, fr: float, fo: float, fs: float, n_block: int, duration_s: float,
                        s: Settings) -> str:
    """What a longer record would show, for a verdict with no fault: a family fundamental within
    ``min_bins + 1`` SES bins of a shaft harmonic, and a record shorter than one turn of a creeping
    outer ring. ``fams`` maps each family to (fundamental, sideband spacing) in Hz."""
    reason = ""
    # A fundamental this record cannot tell from a shaft harmonic is worth saying: a longer
    # record would resolve it (the paper's bearing: BPFO ~ 3.05 x shaft, BPFI ~ 5.01 x shaft).
    df_rec = fs / n_block
    close = [(fault, f0, round(f0 / fr)) for fault, (f0, _) in fams.items()
             if round(f0 / fr) >= 1 and abs(f0 - round(f0 / fr) * fr) <= (s.min_bins + 1) * df_rec]
    if close:
        fault, f0, k = close[0]
        gap = abs(f0 - k * fr)
        reason += (f"; the {fault} fundamental, {f0:.1f} Hz, lies within {s.min_bins + 1} bins of the "
                   f"{k}x shaft line at this resolution ({df_rec:.2g} Hz): "
                   + (f"a record longer than {(s.min_bins + 1) / gap:.2g} s would resolve it"
                      if gap > 1e-6 * fr else "it is a multiple of the shaft rate, no record separates them"))
    # A creeping outer ring carries an outer-race defect through the load zone once per turn: a
    # record shorter than one turn can hold none of its impacts (docs/diagnosis.rst §5).
    if abs(fo) > 1e-6 * fr and duration_s < 1.0 / abs(fo):  # not the rounding of a fixed ring's law
        reason += (f"; the outer ring turns at {60.0 * fo:.3g} rpm, once every {1.0 / abs(fo):.3g} s: an "
                   f"outer-race defect passes the load zone once per turn, so this {duration_s:.3g} s record "
                   "can miss it; record at least one turn")
    return reason
