"""Automatic diagnosis of a measured vibration signal (docs/diagnosis.rst §2 and 3).

The reference procedure of Randall & Antoni (MSSP 25 (2011) 485-520) is run three ways, Smith &
Randall's benchmark methods (MSSP 64-65 (2015) 100-131):

1. ``raw`` -- squared envelope spectrum (SES) of the raw signal, whole band;
2. ``cpw`` -- cepstral pre-whitening, then the SES, whole band;
3. ``kurtogram`` -- discrete/random separation (DRS), cepstral pre-whitening, Antoni's fast
   kurtogram to choose the band, SES of that band.

In each SES the families of docs/diagnosis.rst §3 are searched: harmonics of BPFO (sidebands at
the outer-ring spin, if it turns), of BPFI with shaft-rate sidebands, of 2 x BSF with FTF sidebands
(:func:`family_evidence`). A peak counts when it stands ``threshold_dB`` over a running-median
noise floor. The first harmonic is searched in a window set by the speed uncertainty, +-2 % slip
and the spread of the outer-ring spin over the stated temperature range (:func:`search_tolerance`);
each peak found re-centres the search, and its measured ratio to the kinematic value is carried to
the next harmonic, which is then searched in a narrow window. The ratio gives the apparent slip and
the outer-ring spin that would explain it.

Four general rules, each in :class:`Settings`; the first three apply docs/diagnosis.rst §2, the
fourth is this package's (its physics is in the ``Settings`` docstring):

* the record's least-squares line is removed (a sensor's offset and drift) and its ends are
  tapered (``edge_taper``): all processing is circular, and the jump from
  the last sample to the first would otherwise be an impulse that pre-whitening magnifies into the
  most impulsive band of the kurtogram;
* the kurtogram band must lie above the envelope frequencies searched (``kurtogram_min_factor``):
  below them sit the shaft-rate harmonics and the fault lines themselves, not a resonance;
* a fault seen in the raw SES alone, with neither the CPW nor the DRS + kurtogram SES (which
  remove discrete components) showing the family, is a beat of discrete components and gives
  ``not diagnosable`` (``corroborate_raw``);
* a comb counts only with its fundamental (``require_fundamental``): in a race fault's SES the
  first harmonic is the strongest line, so harmonics 2, 4, 5 without 1 belong to another source
  and give neither a score nor a rival; a fundamental on a shaft harmonic cannot be told from the
  shaft line, and one more significant harmonic stands in for it (on CWRU's channels searched for
  the healthy fan-end bearing, whose signal carries the drive-end fault's comb and sidebands, 14
  such false combs in 210 diagnoses before this rule, 2 after).

The ball family has a second detector (``ball_pattern``, :func:`ball_pattern_evidence`): ball lines
are smeared by random slip and modulated at the cage rate, so in the CPW and kurtogram SES their
energy is integrated over a slip-wide window at every BSF harmonic, FTF harmonic and +-FTF sideband,
with lines explained by the shaft, BPFI or BPFO left out, and those of any comb of another source
(:func:`foreign_combs`).

No verdict is not yet ``healthy`` (docs/diagnosis.rst §5; :mod:`thermobearing.diagnosis.levels`):
each family's harmonics get a false-alarm probability against the local noise floor
(:mod:`thermobearing.diagnosis.significance`), the cage comb (FTF harmonics) is searched as ball
evidence, and a record is ``healthy`` only when no family is significant and no impulsive band is
left unexplained; otherwise ``not diagnosable`` with its level (``suspect``, ``impulsive``,
``ambiguous``), or the family when it is the only significant one. Fault bands and band metrics
(as MATLAB's ``bearingFaultBands`` / ``faultBandMetrics``) are in the result.

A healthy bearing's deterministic lines (varying compliance at the BPFO harmonics, shaft harmonics
and their intermodulation, which fall on the inner family since BPFI + BPFO = Z (f_i - f_o)) are
kept from being named by three rules (docs/diagnosis.rst §5): a raw-SES verdict needs the CPW or
DRS + kurtogram SES to give the same family as its own verdict (``corroborate_verdict``), the
2 x BSF comb needs cage-rate sidebands no stronger than their carriers (``ball_comb_cage``), and,
where the outer ring turns, the ground-frame varying-compliance comb at Z f_c and its shaft
products explain the inner combs and ball-pattern lines made of them (``varying_compliance``,
:func:`thermobearing.diagnosis.patterns.vc_explains`).

Four rules are available but off by default (docs/diagnosis.rst §5, with the measurements that keep
them off): ``carriers`` (a comb made of a stronger family's harmonics and sidebands is that
family's: :mod:`thermobearing.diagnosis.patterns`), ``shaft_resolved`` (a fundamental on a shaft
harmonic is judged on the harmonics the record resolves from the shaft lines), ``intermodulation``
(an inner comb made of the outer comb's shaft intermodulation products) and ``require_impulsive``
(a fault verdict needs an impulsive band).

One set of defaults, :data:`DEFAULTS`, is used for every record; nothing depends on file names.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from thermobearing.analysis.envelope import (analytic_band, cepstral_prewhitening,  # noqa: F401
                       discrete_random_separation, squared_envelope_spectrum)
from thermobearing.errors import InputError
from thermobearing.renames import renamed_kwargs
from thermobearing.model.kinematics import bearing_frequencies
from thermobearing.analysis.kurtogram import Kurtogram, fast_kurtogram  # noqa: F401
from thermobearing.diagnosis import blocks as _blocks
from thermobearing.diagnosis.blocks import block_spectra
from thermobearing.diagnosis.spin_source import recording_spin_law
from thermobearing.diagnosis.speed import measure_shaft_speed
from thermobearing.diagnosis.settings import CLASSES, DEFAULTS, FAULTS, METHODS, Settings  # noqa: F401  (public here)
from thermobearing.diagnosis.evidence import (DECOY_RATIOS, FamilyEvidence, Line, ball_pattern_contrast,  # noqa: F401
                       ball_pattern_evidence, family_contrast, family_evidence, foreign_combs, running_floor,
                       search_tolerance, spin_Hz)
from thermobearing.model.params import Bearing
from thermobearing.diagnosis.levels import (family_significance, has_fundamental, impulsive_band, method_decision,
                                            impact_source, impulsive_reason, qualifies, record_length_notes,
                                            suspect_of, with_article)
from thermobearing.diagnosis.patterns import (carried_combs, explaining_family, intermodulation_of,
                                              vc_ball_lines, vc_comb, vc_explains, vc_note)
from thermobearing.diagnosis.significance import band_metrics, fault_bands
from thermobearing.diagnosis.result import Diagnosis, MethodResult  # noqa: F401  (public here)
from thermobearing.diagnosis.inputs import _inputs, check_temperature, stated_temperature  # noqa: F401  (public here)


#: Lowest defect frequency accepted, as a multiple of the shaft rate (any catalogue bearing with a
#: fixed or temperature-spun outer ring has 3 or more).
MIN_DEFECT_ORDER = 0.1

#: Largest sample magnitude accepted: fourth powers (kurtosis) must stay finite in double precision.
MAX_ABS_SAMPLE = 1e60


@renamed_kwargs(rpm="speed_rpm")
def diagnose(x, fs_Hz: float | None = None, *, bearing: Bearing | str | None = None, speed_rpm: float | None = None,
             temperature_K: float | None = None, outer_rpm: float | None = None, settings: Settings = DEFAULTS,
             resolution_Hz: float | None = None, spin_law=None) -> Diagnosis:
    """Diagnose one vibration record (docs/diagnosis.rst §2-3; Smith & Randall 2015).

    >>> from thermobearing import read_signal, diagnose            # doctest: +SKIP
    >>> diagnose(read_signal("130.mat")).verdict                   # doctest: +SKIP
    'outer'
    >>> diagnose(samples, 12000.0, bearing="6205-2RS", speed_rpm=1797)   # doctest: +SKIP

    Parameters
    ----------
    x : Signal or array_like, shape (N,)
        A :class:`~thermobearing.io.readers.Signal` (from :func:`~thermobearing.io.readers.read_signal`),
        whose sampling rate, shaft speed and, where the file names it, bearing are used unless given
        here; or the acceleration in physical units (g or m/s^2), constant speed, with ``fs_Hz``.
    fs_Hz : float
        Sampling rate, Hz; required with an array.
    bearing : Bearing or str
        Geometry, or a catalogue name or TOML file for
        :func:`~thermobearing.model.catalogue.get_bearing` (e.g. ``"6205-2RS"``). Default with a
        Signal: the bearing its file names (CWRU, MFPT, IMS, a simulation).
    speed_rpm : float
        Shaft (inner-ring) speed, rpm; default with a Signal: the speed its file states (``rpm``: the
        deprecated spelling, accepted with a DeprecationWarning).
    temperature_K : float, optional
        Operating temperature: the outer-ring spin then follows ``spin_law`` and its spread over
        +- ``settings.temperature_uncertainty_K`` widens the search window. Default
        with a Signal (and no ``outer_rpm``): the temperature its file states (a simulation).
    outer_rpm : float, optional
        Known outer-ring speed, rpm (instead of the spin law).
    settings : Settings
        Thresholds; :data:`DEFAULTS` for every record.
    resolution_Hz : float, optional
        Coarsest SES resolution accepted, Hz; default the smallest sideband spacing /
        ``resolution_factor``. It sets the shortest record accepted and the least block length
        (blocks are never shorter than ``diagnosis.blocks.BLOCK_SAMPLES``), so the bin used,
        ``to_dict()["methods"][m]["bin_Hz"]``, may be finer.
    spin_law : str or callable, optional
        Named law of :mod:`thermobearing.model.spin` (default ``rolling``) for the bearing's own
        materials, or ``(rpm, temperature_K) -> outer rpm`` (see ``evidence.spin_Hz``).

    Returns
    -------
    Diagnosis

    Raises
    ------
    InputError
        fs <= 0, speed_rpm <= 0, NaN/inf samples, a signal too short for the resolution asked (or, with
        none asked, the one the sidebands at this speed need).
    """
    rpm = speed_rpm
    s = settings
    if not isinstance(s, Settings):
        raise InputError(f"settings = {s!r} is not allowed: a thermobearing.Settings, e.g. "
                         "Settings(threshold_dB=12) (docs/diagnosis.rst §3)")
    if hasattr(x, "samples") and spin_law is None and outer_rpm is None:
        # A Signal: its own spin law where it is a simulation, as the command line does.
        sig = x
        x, fs, bearing, rpm, temperature_K = _inputs(x, fs_Hz, bearing, rpm, temperature_K, outer_rpm)
        spin_law = recording_spin_law(sig.metadata, bearing, rpm, temperature_K)[0]
    else:
        x, fs, bearing, rpm, temperature_K = _inputs(x, fs_Hz, bearing, rpm, temperature_K, outer_rpm)
    if x.ndim != 1:
        raise InputError(f"signal shape {x.shape} is not allowed: one channel (1-D) is needed")
    if not (np.isfinite(fs) and fs > 0):
        raise InputError(f"fs_Hz = {fs!r} is not allowed: the sampling rate must be a finite number > 0 Hz")
    if not (np.isfinite(rpm) and rpm > 0):
        raise InputError(f"speed_rpm = {rpm!r} is not allowed: the shaft speed must be a finite number > 0")
    if not np.all(np.isfinite(x)):
        raise InputError(f"signal contains {int(np.sum(~np.isfinite(x)))} NaN or inf samples: only finite "
                         f"values are allowed")
    peak = float(np.max(np.abs(x))) if x.size else 0.0
    if peak > MAX_ABS_SAMPLE:
        # Squared envelopes and kurtosis (fourth powers) of such values overflow double precision.
        raise InputError(f"signal peak {peak:.3g} is not allowed: at most {MAX_ABS_SAMPLE:g} in magnitude "
                         "(check the unit or the --sensitivity)")
    # Every line is placed from the shaft rate. The record's own 1x series checks the speed given and
    # replaces it where it is off by more than speed_replace and speed_replace_sigma standard errors
    # (diagnosis.speed; a nameplate speed 2 % off turned outer-race faults into other families).
    given_rpm = float(rpm)
    measured = (measure_shaft_speed(x, fs, rpm, search=s.speed_search, n_harmonics=s.speed_harmonics,
                                    min_lines=s.speed_min_lines, false_alarm=s.false_alarm,
                                    keep_within=s.speed_replace)
                if s.measure_speed else None)
    if measured is not None and measured.contradicts(s.speed_replace, s.speed_replace_sigma):
        rpm = measured.speed_rpm
    fr = rpm / 60.0
    tol, fo = search_tolerance(bearing, rpm, temperature_K, s,
                               None if outer_rpm is None else outer_rpm / 60.0, spin_law)
    fq = bearing_frequencies(bearing, rpm, 60.0 * fo)
    # Sidebands (docs/diagnosis.rst §1): the load zone is fixed to the ground, so an inner defect
    # is modulated at f_i, a ball defect at the (ground-frame) FTF, an outer defect at |f_o|.
    spacing = min(fr, abs(fq.ftf_Hz))
    need = spacing / s.resolution_factor if resolution_Hz is None else float(resolution_Hz)
    if not (np.isfinite(need) and need > 0):
        raise InputError(f"resolution_Hz = {resolution_Hz!r} is not allowed: a number > 0 Hz")
    if x.size == 0 or fs / x.size > need:
        n_need = math.ceil(fs / need)
        which = (f"asked, {need:.3g} Hz" if resolution_Hz is not None else
                 f"the sidebands at {rpm:g} rpm need, {need:.3g} Hz (their smallest spacing, {spacing:.3g} Hz, / "
                 f"resolution_factor {s.resolution_factor:g})")
        raise InputError(f"signal of {x.size} samples ({x.size / fs:.3g} s) is too short for the resolution "
                         f"{which}: at least {n_need if n_need < 1e12 else format(n_need, '.3g')} "
                         f"samples ({1 / need:.3g} s) are needed")
    # A long record is analysed in blocks of n_block samples whose spectra are averaged
    # (diagnosis.blocks): the resolution is that of one block.
    n_block = min(x.size, max(_blocks.BLOCK_SAMPLES, math.ceil(fs / need)))
    # Spin sidebands closer than the record resolves are not searched.
    sb_outer = abs(fo) if abs(fo) >= s.resolution_factor * fs / n_block else 0.0
    fams = {"outer": (fq.bpfo_Hz, sb_outer), "inner": (fq.bpfi_Hz, fr), "ball": (fq.bdf_Hz, abs(fq.ftf_Hz))}
    lowest = min(v for v, _ in fams.values())
    if not lowest >= MIN_DEFECT_ORDER * fr:
        # Defect lines this close to DC (an outer ring turning almost with the shaft) lie inside the
        # noise floor's running-median window, and their harmonic search explodes in size.
        why = (f"the rings turn too nearly together ({rpm:.10g} and {60 * fo:.10g} rpm)" if fo != 0
               else f"bearing {bearing.name!r} has a defect frequency too low for envelope analysis")
        raise InputError(f"{why}: the lowest defect frequency, {lowest:.3g} Hz, must be at least "
                         f"{MIN_DEFECT_ORDER:g} x the shaft rate, {MIN_DEFECT_ORDER * fr:.3g} Hz")
    top = max(v for v, _ in fams.values())
    fmax = (s.n_harmonics + 1.5) * top * (1 + tol) + max(sb for _, sb in fams.values())
    if fmax * x.size / fs < 16:
        raise InputError(f"signal of {x.size} samples ({x.size / fs:.3g} s) is too short for {rpm:g} rpm: the SES "
                         f"up to {fmax:.3g} Hz needs at least {math.ceil(16 * fs / fmax)} samples")
    if fmax >= fs / 2:
        raise InputError(f"fs = {fs:g} Hz is too low for this bearing at {rpm:g} rpm: the SES must reach "
                         f"{fmax:.4g} Hz, i.e. fs > {2 * fmax:.4g} Hz (a simulation: re-run it with a higher "
                         f"--output-rate-Hz)")
    kg, spectra = block_spectra(x, fs, s, n_block, top, fmax, fr)
    z_fc = bearing.n_balls * abs(fq.ftf_Hz)  # the balls passing the ground-fixed load zone
    methods = {}
    for name, (band, f, S) in spectra.items():
        # A band of width B demodulates envelope content up to B only: above it the SES holds
        # rounding noise (1e-16 of the lines), which must not be read as lines or as their floor.
        keep = f <= min(fmax, band[1] - band[0])
        f, S = f[keep], S[keep]
        df = f[1] - f[0]
        floor = running_floor(S, max(31, s.floor_width_Hz_per_shaft * fr / df))
        ev, con = {}, {}
        for fault, (f0, sb) in fams.items():
            ev[fault], con[fault] = family_contrast(f, S, floor, fault=fault, fundamental_Hz=f0,
                                                    sideband_Hz=sb, shaft_Hz=fr, tolerance=tol,
                                                    settings=s, method=name,
                                                    modulation_Hz=abs(fo) if fault == "outer" else None,
                                                    # not in the raw SES: beside its shaft lines
                                                    # stand their sidebands and beats
                                                    resolve_shaft=name != "raw")
            if not has_fundamental(ev[fault], s):
                # Lines of another source, not this family: no score, no rival (require_fundamental).
                con[fault] = min(con[fault], 0.0)
        # The outer comb's lines modulated by the shaft, not an inner-race defect (patterns): one
        # source, which this SES cannot name (varying compliance or an outer-race defect, both
        # under a load turning with the shaft).
        intermod = s.intermodulation and intermodulation_of(ev["inner"], ev["outer"], fr,
                                                            fq.bpfi_Hz + fq.bpfo_Hz, s, df)
        # The ground-frame VC comb at Z f_c and its shaft products explain an inner comb that does
        # not share its cage speed (varying_compliance; diagnosis.patterns), where the ring turns.
        window, vc = vc_comb(f, S, floor, z_fc, fq.bpfo_Hz, fr, s, name) if s.varying_compliance else (None, None)
        vc_explained = []
        if vc is not None and vc_explains(ev["inner"], vc, fr, bearing.n_balls * fr, s, df):
            con["inner"] = min(con["inner"], 0.0)
            vc_explained.append("inner")
        if intermod:
            con["inner"] = min(con["inner"], 0.0)
        # A comb made of a stronger family's lines (its harmonics and their modulation sidebands)
        # is that family's: which carriers are there tells them apart (carriers, ball_carriers).
        explained = carried_combs(ev, con, fams, s, df)
        if s.ball_pattern and name != "raw":
            # Ball lines are slip-smeared and weak: integrate their energy (ball_pattern_evidence).
            # Not in the raw SES, whose discrete lines (shaft harmonics, their beats) fill the
            # slip-wide windows; there the peak comb alone is used, and needs corroboration anyway.
            # Combs of another source (ball_foreign). Not one whose fundamental could be this
            # bearing's BSF harmonic (its ratio is not known yet: within tol) or race fundamental.
            # The cage comb's own harmonics (up to twice those searched) are not another source.
            own = (*(k * fq.bsf_Hz for k in range(1, s.ball_harmonics + 1)), fq.bpfi_Hz, fq.bpfo_Hz,
                   *(k * abs(fq.ftf_Hz) for k in range(2, 2 * s.cage_harmonics + 1)))
            others = foreign_combs(f, S, floor, shaft_Hz=fr, tolerance=tol, settings=s, own_Hz=own) \
                if s.ball_foreign else []
            foreign = tuple(others)
            # Explaining lines also empties decoy windows, which could raise the contrast: the
            # foreign combs may only lower the ball evidence, never raise it.
            patterns = [ball_pattern_contrast(f, S, floor, bsf_Hz=fq.bsf_Hz, ftf_Hz=abs(fq.ftf_Hz), shaft_Hz=fr,
                                              bpfi_Hz=(fq.bpfi_Hz, fq.bpfi_Hz * ev["inner"].ratio, *extra),
                                              bpfo_Hz=(fq.bpfo_Hz, fq.bpfo_Hz * ev["outer"].ratio),
                                              tolerance=tol, settings=s, method=name)
                        for extra in ([(), tuple(others)] if others else [()])]
            if window is not None:
                # Read without the VC comb's lines too (a healthy bearing's), the lower score kept.
                lattice = vc_ball_lines(z_fc, vc, fr, s, f[-1])
                patterns.append(ball_pattern_contrast(
                    f, S, floor, bsf_Hz=fq.bsf_Hz, ftf_Hz=abs(fq.ftf_Hz), shaft_Hz=fr,
                    bpfi_Hz=(fq.bpfi_Hz, fq.bpfi_Hz * ev["inner"].ratio, *others),
                    bpfo_Hz=(fq.bpfo_Hz, fq.bpfo_Hz * ev["outer"].ratio), explained_Hz=lattice,
                    tolerance=tol, settings=s, method=name))
                if not qualifies(*patterns[-1], s) and any(qualifies(*pt, s) for pt in patterns[:-1]):
                    vc_explained.append("ball")
            bev, bcon = min(patterns, key=lambda pattern: pattern[1])
            # Kept only where it qualifies and beats the comb, so a sub-threshold pattern never
            # raises the ball score against another family (ambiguity_ratio).
            if qualifies(bev, bcon, s) and (bcon > con["ball"] or not qualifies(ev["ball"], con["ball"], s)):
                ev["ball"], con["ball"] = bev, bcon
        else:
            foreign = ()
        # The explained combs are left out of this method's verdict only; as evidence against the
        # noise floor (levels.family_significance) they still count, so a family named on
        # significance alone still needs no other significant family.
        v, margin, cause = method_decision(ev, {k: (min(c, 0.0) if k in explained else c) for k, c in con.items()}, s)
        if intermod and v in ("outer", "inner"):
            v, margin, cause = "not diagnosable", 0.0, "the inner comb is the outer comb's shaft products (intermodulation)"
        # The cage comb: a damaged ball crosses the load zone once per cage turn, so its impacts
        # are modulated at FTF even where slip smears the 2 x BSF lines away (levels.significant_cage).
        cage = family_evidence(f, S, floor, fault="cage", fundamental_Hz=abs(fq.ftf_Hz), sideband_Hz=0.0,
                               shaft_Hz=fr, tolerance=tol, method=name,
                               settings=dataclasses.replace(s, n_harmonics=s.cage_harmonics,
                                                            min_harmonics=min(s.min_harmonics, s.cage_harmonics)))
        methods[name] = MethodResult(name, tuple(float(b) for b in band), f, S, floor, ev, con, v, margin, cage, foreign,
                                     vc, tuple(vc_explained), cause)
    # The raw SES still holds the discrete components (shaft-locked, electrical): a comb there that
    # neither method that removes them (CPW, DRS + CPW) shows is a beat of discrete lines, not a
    # bearing signal, which slips 1-2 % at random and so survives the removal (docs/diagnosis.rst
    # section 2 step 2). Such a raw verdict stands only when corroborated.
    uncorroborated = None
    raw = methods["raw"]
    # A method in which the family qualifies but a rival family comes as near (its own verdict
    # ambiguous) does not tell the family from the beats of discrete lines: with
    # corroborate_verdict it must give the family as its own verdict (docs/diagnosis.rst §5).
    if s.corroborate_raw and raw.verdict in FAULTS and not any(
            qualifies(methods[m].evidence[raw.verdict], methods[m].contrast[raw.verdict], s)
            and (methods[m].verdict == raw.verdict or not s.corroborate_verdict)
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
            why = explaining_family(e, verdict, methods, fams, s) if s.explained_verdict else None
            if why is not None:
                # Withdrawn, not renamed: the comb's lines are another family's (explained_verdict).
                reason = (f"{reason}, but every one of them lies on the {why[0]} comb's pattern in the {why[1]} "
                          f"SES: not told apart from it")
                verdict, method, ratio, slip, spin = "not diagnosable", None, None, None, None
    elif uncorroborated is not None:
        verdict, method = "not diagnosable", None
        e = raw.evidence[uncorroborated]
        reason = (f"the raw SES shows {with_article(uncorroborated)} comb ({e.n_significant} harmonics at "
                  f"{e.ratio:.4f} x the kinematic value) that neither the CPW nor the "
                  f"{'DRS + ' if s.drs else ''}kurtogram "
                  f"SES confirms as its verdict: discrete components (strictly periodic), not a bearing "
                  f"signal, whose impacts jitter with a 1-2 % random slip (docs/diagnosis.rst §2)")
    elif any(m.verdict == "not diagnosable" for m in methods.values()):
        verdict, method = "not diagnosable", None
        causes = [f"{m.method} SES: {m.ambiguity}" for m in methods.values()
                  if m.verdict == "not diagnosable" and m.ambiguity]
        reason = "ambiguous: " + ("; ".join(causes) if causes else
                                  "two families of similar strength, or a single harmonic only")
    else:
        verdict, method = "healthy", None
        reason = "no family has significant evidence in any of the three SES"
    # Levels (diagnosis.levels): no verdict is not yet 'healthy'. A family significant against the
    # noise floor is named when it is the only one (name_significant) and the methods did not
    # already find the evidence ambiguous; otherwise it is the suspect of a 'not diagnosable'.
    significance = family_significance(methods, s)
    suspect = None
    if verdict not in FAULTS:
        sus = suspect_of(significance)
        rivals = [k for k in FAULTS if k != sus and significance[k]["significant"]]
        if sus is not None:
            info = significance[sus]
            m = methods[info["method"]]
            e = m.cage if info["via"] == "cage" else m.evidence[sus]
            lines = ", ".join(f"{ln.order}x at {ln.found_Hz:.1f} Hz ({ln.prominence_dB:.0f} dB)"
                              for ln in e.lines if ln.significant and ln.kind == "harmonic")
            what = ("cage-rate (FTF) comb" if info["via"] == "cage" else f"{sus} comb")
            text = (f"{what} significant against the noise floor (p = {10 ** -info['strength']:.1g}: {lines}) "
                    f"in the {info['method']} SES")
            # A weak comb is named only where no comb of another source shares its SES (another
            # bearing's fault lends its harmonics and sidebands to any family searched near them);
            # a cage comb only where no such comb is a multiple of it (another bearing's outer-race
            # fault, BPFO = Z x FTF, brings its own cage-rate lines).
            if info["via"] == "cage":
                fc = e.ratio * e.fundamental_Hz
                clean = not any(round(q / fc) >= 2 and abs(q / fc - round(q / fc)) <= 2 * s.local_tolerance * round(q / fc)
                                for q in m.foreign)
            else:
                clean = s.name_significant and not m.foreign
            if verdict == "healthy" and not rivals and clean:
                verdict, method = sus, info["method"]
                ratio = e.ratio
                slip = 1.0 - ratio
                # The cage comb's ratio is the cage's slip, which no outer-ring spin can be told from.
                spin = None if info["via"] == "cage" else 60.0 * (fr - ratio * (fr - fo))
                reason = f"{sus}: {text}, the only family that is" + (
                    " (its ratio is the cage's slip, not an outer-ring spin)" if info["via"] == "cage" else "")
            else:
                suspect = sus
                why = (f"{', '.join(rivals)} also significant" if rivals else reason)
                verdict, method = "not diagnosable", None
                reason = f"suspect {sus}: {text}; not named: {why}"
    impulsive, kz = impulsive_band(kg, x.size / fs, s)
    if verdict in FAULTS and s.require_impulsive and not impulsive:
        # A localized defect is a train of impacts: no impulsive band, no impacts. The comb is then
        # made of deterministic lines (varying compliance at the BPFO harmonics, shaft harmonics and
        # their intermodulation, which land on the inner family: BPFI + BPFO = Z (f_i - f_o)).
        suspect, method = verdict, None
        reason = (f"suspect {verdict}: {reason}; not named: no impulsive band (kurtogram band "
                  f"{kg.band_Hz[0]:.0f}-{kg.band_Hz[1]:.0f} Hz, excess kurtosis {kg.kurtosis_max:.3g}, "
                  f"under {s.impulsive_kurtosis:g} or not significant over Gaussian noise): a comb without "
                  f"impacts is deterministic lines (varying compliance, shaft harmonics and their "
                  f"intermodulation), not a localized defect")
        verdict, ratio, slip, spin = "not diagnosable", None, None, None
    unexplained = False
    source = impact_source(methods, s) if verdict == "healthy" and impulsive else None
    if verdict == "healthy" and impulsive and (source is None or source[0] != "foreign"):
        # Impacts at random intervals (a ball defect that strikes only when its spin axis brings it
        # into contact, looseness, electrical discharges), or at the rate of one of this bearing's
        # families whose comb is too weak to name: evidence of impacts, not of health.
        verdict, method, unexplained = "not diagnosable", None, True
        reason = impulsive_reason(kg, kz, source, s)
    if verdict in ("healthy", "not diagnosable"):
        reason += vc_note(methods, z_fc)
        reason += record_length_notes(fams, fr, fo, fs, n_block, x.size / fs, s)
    band = methods[method].band_Hz if method else kg.band_Hz
    freqs = fq.as_dict()
    # Fault bands and their metrics (as MATLAB bearingFaultBands / faultBandMetrics), in the SES
    # that carried the verdict (the CPW one otherwise), for trending.
    carrier = methods[method or "cpw"]
    bands = fault_bands({"outer": fq.bpfo_Hz, "inner": fq.bpfi_Hz, "ball": fq.bdf_Hz, "cage": abs(fq.ftf_Hz)},
                        n_harmonics=s.n_harmonics, tolerance=tol,
                        sidebands={"outer": sb_outer, "inner": fr, "ball": abs(fq.ftf_Hz)},
                        min_width_Hz=2 * s.min_bins * fs / n_block)  # the SES resolution: one block
    metrics = band_metrics(carrier.f_Hz, carrier.ses, carrier.floor, bands)
    d = Diagnosis(verdict=verdict, scores=scores, method=method, band_Hz=band, frequencies=freqs,
                  tolerance=tol, ratio=ratio, apparent_slip=slip, apparent_outer_rpm=spin, methods=methods,
                  kurtogram=kg, reason=reason, fs_Hz=float(fs), speed_rpm=float(rpm),
                  speed_rpm_given=given_rpm, speed_measurement=measured,
                  temperature_K=None if temperature_K is None else float(temperature_K), settings=s,
                  suspect=suspect, significance=significance, fault_bands=bands, band_metrics=metrics,
                  band_metrics_method=carrier.method, impulsive=unexplained)
    if (verdict == "healthy" and s.speed_recheck and s.measure_speed and measured is None
            and s.speed_search > s.speed_uncertainty):
        # `healthy` must mean no family has evidence; with a speed the record could not check, that
        # holds only over the speeds it could be (diagnosis.speed: MFPT given 3 % high read healthy).
        wide = diagnose(x, fs, bearing=bearing, speed_rpm=given_rpm, temperature_K=temperature_K, outer_rpm=outer_rpm,
                        resolution_Hz=resolution_Hz, spin_law=spin_law,
                        settings=dataclasses.replace(s, speed_uncertainty=s.speed_search, speed_recheck=False,
                                                     measure_speed=False))
        family = wide.verdict if wide.verdict in FAULTS else wide.suspect
        comb = _wide_comb(wide, family) if family is not None else None
        if comb is None or abs(1.0 - comb.ratio) > s.speed_search or _on_vc_comb(comb, methods, s):
            # Only a comb that a speed error within the range searched explains counts (a comb 7 %
            # off is another source's: a drive-end fault's lines beside the fan-end bearing's BPFI),
            # and not the ground-frame varying-compliance comb, Z f_c, which lies a few per cent
            # from BPFO where the ring turns: this record's located comb, not a defect.
            family = None
        if family is None:
            d = dataclasses.replace(d, reason=d.reason + (
                f"; the speed given could not be checked on the record (no shaft series), and with "
                f"+-{100 * s.speed_search:g} % on it no family has evidence either"))
        else:
            d = dataclasses.replace(
                wide, verdict="not diagnosable", suspect=family, method=None, ratio=None, apparent_slip=None,
                apparent_outer_rpm=None, settings=s, speed_measurement=None, impulsive=False,
                reason=(f"suspect {family}: no family at the speed given, {given_rpm:g} rpm, which the record "
                        f"could not check (no shaft series), but with +-{100 * s.speed_search:g} % on it "
                        f"(speed_search, as speed_uncertainty), at {comb.ratio:.4f} x its kinematic value (a "
                        f"shaft at about {comb.ratio * given_rpm:.0f} rpm, or slip): {wide.reason}"))
    return d


def _wide_comb(wide: Diagnosis, family: str):
    """The evidence of ``family``'s comb in the SES that carried it in the widened diagnosis, or None."""
    name = wide.method or wide.significance.get(family, {}).get("method")
    if name is None or name not in wide.methods:
        return None
    ev = wide.methods[name].evidence[family]
    return ev if ev.ratio else None


def _on_vc_comb(ev, methods: dict, s: Settings) -> bool:
    """Does the comb ``ev`` lie on the varying-compliance comb that the first pass located
    (``MethodResult.vc``), within ``local_tolerance``?"""
    found = ev.ratio * ev.fundamental_Hz
    for r in methods.values():
        if r.vc is not None and r.vc.ratio:
            vc = r.vc.ratio * r.vc.fundamental_Hz
            if abs(found - vc) <= max(s.local_tolerance * vc, 2 * (r.f_Hz[1] - r.f_Hz[0])):
                return True
    return False
