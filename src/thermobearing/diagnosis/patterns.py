"""Which family's pattern a line belongs to (docs/diagnosis.rst §5, "Families whose lines coincide").

A comb found at one family's frequency may be made of another family's lines. On the 6203 (CWRU fan
end) BPFI - f_i lies within 1 % of 2 x BSF, and the harmonics of that line keep falling on the
inner-race pattern m x BPFI + j x f_i: an inner-race fault, modulated by the shaft through the load
zone, then also "has" a 2 x BSF comb. The two are told apart by their **carriers**: an inner fault's
lines are the BPFI harmonics with shaft-rate sidebands around them; a ball fault's the 2k x BSF
harmonics with cage-rate (FTF) sidebands. A comb every significant harmonic of which lies on the
other family's pattern (its carriers measured in the same SES, with sidebands up to
``pattern_sidebands`` orders) while that family's own harmonics do not lie on the first one's, is
the other family's (:func:`explained_by`).

On every bearing BPFI + BPFO = Z (f_i - f_o), so the shaft's intermodulation of the BPFO comb that
a healthy bearing makes (varying compliance) falls on the inner family's pattern; such an inner
comb is told from an inner-race defect by the cage speed that both would share
(:func:`intermodulation_of`).

The varying-compliance (VC) vibration is the balls passing the load zone, which is fixed to the
ground: its comb is at Z f_c (ground-frame cage rate), BPFO = Z (f_c - f_o) only for a fixed outer
ring. Modulated by a load turning with the shaft it makes lines b Z f_c + a f_i, and since
BPFI = Z (f_i - f_c) every inner-race line m BPFI + j f_i is such a product (b = -m,
a = m Z + j). An inner comb made of the products with small abs(a) and whose fundamental does not
add up with the VC fundamental to Z f_i (which an inner defect sharing the cage speed would give
exactly) is the VC source (:func:`vc_window`, :func:`vc_lattice`; ``varying_compliance``).
"""
from __future__ import annotations

import numpy as np

from thermobearing.diagnosis.evidence import family_evidence
from thermobearing.diagnosis.levels import has_fundamental, qualifies
from thermobearing.diagnosis.settings import Settings


def _lattice(f0: float, sideband_Hz: float, orders: int, f_max: float) -> np.ndarray:
    """h x f0 + j x sideband, h = 1 .. past f_max, abs(j) <= orders (j = 0 without a sideband), Hz."""
    if not f0 > 0:
        return np.empty(0)
    hs = np.arange(1, int(f_max / f0) + 2)
    js = np.arange(-orders, orders + 1) if sideband_Hz > 0 else np.zeros(1)
    return (hs[:, None] * f0 + js[None, :] * sideband_Hz).ravel()


def pattern_lines(ev, sideband_Hz: float, orders: int, f_max: float) -> np.ndarray:
    """Lines of a family's pattern as measured: h x f0 x ratio + j x sideband, abs(j) <= orders, Hz."""
    return _lattice(ev.fundamental_Hz * ev.ratio, sideband_Hz, orders, f_max)


def on_pattern(freqs, lines: np.ndarray, s: Settings, df: float) -> np.ndarray:
    """Which of ``freqs`` lie on one of ``lines`` (within the narrow window: ``local_tolerance``,
    at least ``min_bins`` bins)."""
    freqs = np.atleast_1d(np.asarray(freqs, dtype=float))
    if lines.size == 0 or freqs.size == 0:
        return np.zeros(freqs.shape, dtype=bool)
    gap = np.min(np.abs(freqs[:, None] - lines[None, :]), axis=1)
    return gap <= np.maximum(s.local_tolerance * freqs, s.min_bins * df)


def _harmonics(ev):
    return [ln.found_Hz for ln in ev.lines if ln.kind == "harmonic" and ln.significant]


def explained_by(ev, other, sideband_Hz: float, other_sideband_Hz: float, s: Settings, df: float) -> bool:
    """Is the comb ``ev`` made of the lines of the family ``other``?

    True when ``other`` is a comb in its own right (its fundamental and ``min_harmonics``
    significant harmonics: ``levels.has_fundamental``), every significant harmonic of ``ev`` lies on
    ``other``'s measured pattern (harmonics with ``other_sideband_Hz`` sidebands up to
    ``pattern_sidebands`` orders), and not every significant harmonic of ``other`` lies on ``ev``'s
    pattern (then neither explains the other and both stand).
    """
    mine, theirs = _harmonics(ev), _harmonics(other)
    if ev.detector != "comb" or other.detector != "comb" or not mine:
        return False
    if len(theirs) < s.min_harmonics or not has_fundamental(other, s) or other.fundamental_dB < s.threshold_dB:
        return False
    top = max(mine + theirs) * 1.1
    if not np.all(on_pattern(mine, pattern_lines(other, other_sideband_Hz, s.pattern_sidebands, top), s, df)):
        return False
    return not np.all(on_pattern(theirs, pattern_lines(ev, sideband_Hz, s.pattern_sidebands, top), s, df))


def intermodulation_of(inner, outer, shaft_Hz: float, pass_sum_Hz: float, s: Settings, df: float) -> bool:
    """Is the inner-race comb ``inner`` made of the outer comb's lines modulated by the shaft?

    The balls pass the outer race at BPFO = Z (f_c - f_o) and the inner race at BPFI = Z (f_i - f_c):
    BPFI + BPFO = Z (f_i - f_o) (``pass_sum_Hz``) whatever the cage's slip, so an inner-race
    defect and the varying-compliance (or an outer-race) comb of the same bearing have measured
    fundamentals that add up to it. The same relation puts every intermodulation product
    b x BPFO + a x f_i of that comb with the shaft on the inner family's pattern. An inner comb is
    such products, not a defect, when both combs are located (``min_harmonics`` significant
    harmonics each), their measured fundamentals do not add up to ``pass_sum_Hz`` (within the
    narrow window), and every significant harmonic of the inner comb lies on b x F_o + a x f_i,
    abs(a) <= ``pattern_sidebands`` (docs/diagnosis.rst §5).
    """
    mine, theirs = _harmonics(inner), _harmonics(outer)
    if (inner.detector != "comb" or outer.detector != "comb" or not mine or len(theirs) < s.min_harmonics
            or not shaft_Hz > 0):
        return False
    fi, fo = inner.ratio * inner.fundamental_Hz, outer.ratio * outer.fundamental_Hz
    if abs(fi + fo - pass_sum_Hz) <= max(s.local_tolerance * pass_sum_Hz, s.min_bins * df):
        return False  # one cage speed for both: an inner-race defect beside the outer comb
    lines = pattern_lines(outer, shaft_Hz, s.pattern_sidebands, max(mine) * 1.1)
    return bool(np.all(on_pattern(mine, lines, s, df)))


def vc_window(z_fc_Hz: float, bpfo_Hz: float, s: Settings, df: float):
    """Search window of the ground-frame varying-compliance comb: (centre Hz, relative half-width),
    or None where the record cannot tell it from the outer family.

    The cage only slips backwards, so Z f_c is searched from (1 - ``slip`` - ``speed_uncertainty``)
    to (1 + ``speed_uncertainty``) times its kinematic value. The comb is told from BPFO only where
    that window, widened by the narrow window (``local_tolerance``, ``min_bins`` bins), excludes the
    kinematic BPFO: the outer ring turns by more than the window (f_o = 0 makes them one line).
    """
    lo, hi = z_fc_Hz * (1 - s.slip - s.speed_uncertainty), z_fc_Hz * (1 + s.speed_uncertainty)
    pad = max(s.local_tolerance * bpfo_Hz, s.min_bins * df)
    if not z_fc_Hz > 0 or lo - pad <= bpfo_Hz <= hi + pad:
        return None
    centre = (lo + hi) / 2
    return centre, (hi - lo) / (2 * centre)


def vc_explains(inner, vc, shaft_Hz: float, z_fi_Hz: float, s: Settings, df: float) -> bool:
    """Is the inner-race comb ``inner`` the varying-compliance comb ``vc``'s shaft products?

    An inner-race defect and the VC comb share the cage: BPFI + Z f_c = Z f_i (``z_fi_Hz``)
    whatever the slip. The inner comb is the VC source, not a defect, when the VC comb is located
    (:func:`vc_located`), the measured fundamentals do not add up to Z f_i (within the narrow
    window), and the inner comb's fundamental and at least ``min_harmonics`` of its significant
    harmonics lie on the products b x F_vc + a x f_i, abs(a) <= ``pattern_sidebands``
    (:func:`vc_lattice`). Its other lines, if any, then have no fundamental: no comb
    (``require_fundamental``).
    """
    mine = _harmonics(inner)
    if inner.detector != "comb" or not vc_located(vc, s) or len(mine) < s.min_harmonics or not shaft_Hz > 0:
        return False
    fi, fv = inner.ratio * inner.fundamental_Hz, vc.ratio * vc.fundamental_Hz
    if abs(fi + fv - z_fi_Hz) <= max(s.local_tolerance * z_fi_Hz, s.min_bins * df):
        return False  # one cage speed for both: an inner-race defect beside the VC comb
    lattice = vc_lattice(fv, shaft_Hz, s, max(mine) * 1.1)
    if not on_pattern(fi, lattice, s, df)[0]:
        return False
    return int(np.count_nonzero(on_pattern(mine, lattice, s, df))) >= s.min_harmonics


def vc_located(vc, s: Settings) -> bool:
    """The varying-compliance comb is located: its fundamental and ``min_harmonics`` significant
    harmonics (off the shaft harmonics)."""
    return (vc is not None and vc.n_significant >= s.min_harmonics and vc.fundamental_dB >= s.threshold_dB
            and not vc.fundamental_on_shaft)


def vc_lattice(fundamentals_Hz, shaft_Hz: float, s: Settings, f_max: float) -> np.ndarray:
    """Lines b x F + a x f_i of varying-compliance combs at the fundamentals F (Hz; the kinematic
    Z f_c and the measured one), b >= 1, abs(a) <= ``pattern_sidebands``, up to ``f_max``, Hz."""
    lines = np.concatenate([np.empty(0)] + [_lattice(f0, shaft_Hz, s.pattern_sidebands, f_max)
                                            for f0 in np.atleast_1d(np.asarray(fundamentals_Hz, dtype=float))])
    return lines[(lines > 0) & (lines <= f_max)]


def vc_comb(f, S, floor, z_fc_Hz: float, bpfo_Hz: float, shaft_Hz: float, s: Settings, method: str = ""):
    """(window, comb) of the varying-compliance comb in one SES: the :func:`vc_window` (None where
    the record cannot tell Z f_c from BPFO) and the comb searched there with shaft sidebands
    (:func:`thermobearing.diagnosis.evidence.family_evidence`), None unless :func:`vc_located`."""
    window = vc_window(z_fc_Hz, bpfo_Hz, s, f[1] - f[0])
    if window is None:
        return None, None
    vc = family_evidence(f, S, floor, fault="varying compliance", fundamental_Hz=window[0], sideband_Hz=shaft_Hz,
                         shaft_Hz=shaft_Hz, tolerance=window[1], settings=s, method=method)
    return window, (vc if vc_located(vc, s) else None)


def vc_ball_lines(z_fc_Hz: float, vc, shaft_Hz: float, s: Settings, f_max: float) -> np.ndarray:
    """Lines the ball-pattern detector leaves out as the VC comb's (its ``explained_Hz``).

    The lattice at the kinematic Z f_c and, where located, at the measured one (as BPFO's lines
    are, which for a fixed outer ring are the same). A VC line is the cage's, smeared by its random
    slip as a ball line is by the ball's (``ball_smear``): its smear's edges are explained too, so
    a window within ``ball_explain`` of any part of it is.
    """
    lattice = vc_lattice((z_fc_Hz, *(() if vc is None else (vc.ratio * vc.fundamental_Hz,))), shaft_Hz, s, f_max)
    return np.concatenate([lattice * (1 - s.ball_smear), lattice, lattice * (1 + s.ball_smear)])


def vc_note(methods: dict, z_fc_Hz: float) -> str:
    """The clause of a reason that says which combs the VC comb explained, in which SES ("" if none)."""
    said = {fam: [m.method for m in methods.values() if fam in m.vc_explained] for fam in ("inner", "ball")}
    said = {fam: ms for fam, ms in said.items() if ms}
    if not said:
        return ""
    located = [m.vc.ratio * m.vc.fundamental_Hz for m in methods.values() if m.vc is not None]
    return ("; " + " and ".join(f"the {fam} {'comb' if fam == 'inner' else 'pattern'} of the {', '.join(ms)} SES"
                                for fam, ms in said.items())
            + f" lie{'s' if len(said) == 1 else ''} on the varying-compliance comb (the balls passing the load "
            f"zone: Z f_c = {z_fc_Hz:.1f} Hz kinematic" + (f", {located[0]:.1f} Hz measured" if located else "")
            + ") and its shaft products b Z f_c + a f_i, a healthy bearing's lines, not a defect's "
            "(varying_compliance)")


def stronger_explains(ev, other, contrast: float, other_contrast: float, sideband_Hz: float,
                      other_sideband_Hz: float, s: Settings, df: float) -> bool:
    """The comb ``other``, a verdict-grade comb (``levels.qualifies``) stronger than ``ev`` (its
    decoy-corrected score), explains ``ev`` (:func:`explained_by`): the test of ``carriers`` and of
    ``explained_verdict`` (a comb of a verdict's own products is weaker than the verdict's comb)."""
    return (qualifies(other, other_contrast, s) and other_contrast > contrast
            and explained_by(ev, other, sideband_Hz, other_sideband_Hz, s, df))


def carried_combs(ev: dict, contrast: dict, families: dict, s: Settings, df: float) -> list:
    """Families whose comb in one SES is a stronger family's lines (:func:`stronger_explains`):
    no score and no rival in that SES's verdict.

    With ``carriers`` every family is judged; with ``ball_carriers`` (on by default) the ball
    family only. A race fault's modulation sidebands can fall near 2 x BSF harmonics (on the 6203
    BPFI - f_i lies within 1 % of 2 x BSF), while a race comb read on another race's pattern is what a healthy bearing's
    varying-compliance comb and its shaft products look like where BPFO lies near BPFI - 2 f_r
    (the paper's bearing at 2400 rpm): there ``carriers`` names the products ``inner``
    (docs/diagnosis.rst §5). ``families`` maps each family to its (fundamental, sideband spacing) Hz.
    """
    judged = [a for a in families if s.carriers or (s.ball_carriers and a == "ball")]
    return [a for a in judged for b in families if a != b
            and (s.carriers or _fundamental_significant(ev[b]))
            and stronger_explains(ev[a], ev[b], contrast[a], contrast[b], families[a][1], families[b][1], s, df)]


def _fundamental_significant(ev) -> bool:
    """The comb's first harmonic is itself a significant line (not only over ``threshold_dB``)."""
    return any(ln.kind == "harmonic" and ln.order == 1 and ln.significant for ln in ev.lines)


def explaining_family(ev, fault: str, methods, families: dict, s: Settings):
    """(family, method) whose comb, in the CPW or kurtogram SES, :func:`stronger_explains` the comb
    ``ev`` of ``fault``, or None; ``families`` maps each family to its (fundamental, sideband
    spacing) in Hz. The raw SES explains nothing: its combs may be beats of discrete lines."""
    for name, m in methods.items():
        if name == "raw":
            continue  # its combs may be beats of discrete lines (corroborate_raw): no explanation
        df = float(m.f_Hz[1] - m.f_Hz[0])
        for other, (_, sideband) in families.items():
            if other != fault and stronger_explains(ev, m.evidence[other], m.contrast[fault], m.contrast[other],
                                                    families[fault][1], sideband, s, df):
                return other, name
    return None
