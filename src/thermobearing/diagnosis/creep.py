"""Outer-ring creep speed from a vibration record (docs/howto/creep.rst).

Two estimates of the outer ring's speed n_o, by different routes:

* **fault-line ratio**: a race defect's impact rate scales with the rings' relative speed,
  f_def = m (f_i - f_o) (docs/model.rst §10, docs/diagnosis.rst §1, m the fixed-ring multiple of
  the geometry), so n_o = 60 (f_i - f_def / m). f_def is measured on the squared envelope
  spectrum (SES) from several harmonics, f_i from the record's 1x line (or a tachometer).
* **load-zone sidebands** (outer-race defect only): the defect turns with the outer ring, so the
  ring's turn modulates the impacts (the load zone and, for a one-axis sensor, the projection of
  the impact direction) and the acceleration spectrum holds pairs k f_O +- abs(f_o). Half the
  spacing of each pair is abs(f_o): it needs no shaft speed and no geometry, and it does not depend
  on the carrier's estimate to first order (each pair member is refined on its own). It gives the
  magnitude; the sign is that of the fault-line estimate when that one is decided, otherwise
  backward (the thermal creep direction of docs/model.rst §10), and the report says which.

Frequencies come from :mod:`thermobearing.analysis.tones` (DTFT maximum-likelihood estimate over
several harmonics, with its Cramér-Rao bound; the standard error holds the correlation of the
harmonics' errors, or its worst case when it cannot be measured, and a bound for the neighbouring
lines' shift of each maximum is added to each side). The two estimates share no shaft-speed
error (the sidebands use none) but share the record's noise: their combination uses the measured
covariance of their errors (:func:`estimate_covariance`), or its worst case, and says which
(``Estimate.correlation``). Intervals are two-sided at ``confidence_level``; the verdict
per estimate is ``creeping`` (the interval excludes 0), ``not creeping`` (the interval lies within
+- ``tolerance_rpm``) or ``cannot tell``.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import asdict

import numpy as np
from scipy import signal as _sig

from thermobearing.analysis.checks import check_band, check_fs, check_int, check_number, check_signal
from thermobearing.analysis.envelope import analytic_band
from thermobearing.analysis.tones import (CORRELATION_MEASURED, CORRELATION_WORST, HarmonicFit, Line, Spectrum,
                                          combine, cross_correlation, harmonic_fit, peak_threshold, student_quantile,
                                          worst_case_covariance)
from thermobearing.errors import InputError
from thermobearing.diagnosis.settings import DEFAULTS
from thermobearing.diagnosis.speed import contradicts, series_fit
from thermobearing.diagnosis.creep_result import CreepResult, Estimate  # noqa: F401  (public here)
from thermobearing.renames import renamed_kwargs
from thermobearing.model.kinematics import bearing_frequencies
from thermobearing.model.params import Bearing

VERDICTS = ("creeping", "not creeping", "cannot tell")
#: Creep searched, as a fraction of the shaft speed: backward up to 6 %, forward up to 2 %
#: (the tables' law gives -3.3 % at 600 K; docs/model.rst §10).
MAX_BACKWARD, MAX_FORWARD = 0.06, 0.02
#: Shortest record, in shaft turns.
MIN_TURNS = 20
#: A sideband must exceed the spectrum one bin either side by this factor (a line, not a skirt).
PEAK_CONTRAST = 2.0
#: Default kinematic uncertainty of a fault multiple on a real bearing (slip, load-dependent
#: contact angle, geometry tolerances): measured race-fault lines lie within a few tenths of a
#: percent, up to 1-2 %, of the kinematic value (Randall & Antoni 2011, section 2.2).
DEFAULT_SLIP = 0.01


def fault_multiples(bearing: Bearing) -> dict[str, float]:
    """Fault rate per Hz of relative ring speed: {"outer": m_O, "inner": m_I}.

    Zero contact angle: the simulator's form N d_i / (d_i + d_o) with raceway diameters
    including the internal clearance (docs/model.rst §10), which is what a simulated record
    carries; otherwise the classical gamma = (d/D) cos(alpha) form (docs/diagnosis.rst §1).
    """
    if bearing.contact_angle_deg == 0:
        di, do = bearing.inner_race_diameter_m, bearing.outer_race_diameter_m
        n = bearing.n_balls
        return {"outer": n * di / (di + do), "inner": n * do / (di + do)}
    fq = bearing_frequencies(bearing, 60.0, 0.0)  # 60 rpm: multiples per Hz
    return {"outer": fq.bpfo_Hz, "inner": fq.bpfi_Hz}


def _verdict(low, high, tol):
    if low > 0 or high < 0:
        return "creeping", "the interval excludes 0"
    if -tol <= low and high <= tol:
        return "not creeping", f"the interval lies within +-{tol:g} rpm"
    return "cannot tell", f"the interval holds 0 but is wider than +-{tol:g} rpm"


def _estimate(method, value, std, crb, z, tol, sign_source=None, lines=(), bound=0.0, interference=0.0,
              correlation=CORRELATION_MEASURED):
    lo, hi = value - z * std - bound, value + z * std + bound
    v, why = _verdict(lo, hi, tol)
    return Estimate(method=method, available=True, verdict=v, reason=why, outer_rpm=value, std_rpm=std,
                    low_rpm=lo, high_rpm=hi, crb_rpm=crb, sign_source=sign_source, bound_rpm=bound,
                    interference_rpm=interference, correlation=correlation, lines=[asdict(ln) for ln in lines])


def squared_envelope(x, fs, band=None, max_Hz=None):
    """Squared envelope of ``x`` in ``band``, decimated to a rate that keeps ``max_Hz``."""
    e = np.abs(analytic_band(x, fs, band)) ** 2
    q = 1 if max_Hz is None else max(1, int(fs / (2.5 * max_Hz)))
    if q > 1:
        e = _sig.resample_poly(e - e.mean(), 1, q, window=("kaiser", 8.0))
    return e, fs / q


def shaft_speed(spec: Spectrum, hint_Hz, settings=DEFAULTS):
    """Shaft rate from the 1x line and its harmonics (raw spectrum) near ``hint_Hz``, as the diagnosis
    measures it (:func:`thermobearing.diagnosis.speed.series_fit`, the ``speed_*`` settings):
    HarmonicFit or None."""
    s = settings
    return series_fit(spec, hint_Hz * (1 - s.speed_search), hint_Hz * (1 + s.speed_search),
                      n_harmonics=s.speed_harmonics, min_lines=s.speed_min_lines, false_alarm=s.false_alarm)


def mean_coefficients(fit: HarmonicFit):
    """(lines, a): the significant lines of a :func:`~thermobearing.analysis.tones.harmonic_fit` and
    the coefficients a_k of the fundamental on their frequencies, f = sum a_k f_k (the weights of
    :func:`~thermobearing.analysis.tones.combine`, carried by the fit)."""
    return [ln for ln in fit.lines if ln.significant], np.array(fit.coefficients)


def sideband_spacing(spec: Spectrum, carrier_Hz, s_lo, s_hi, n_harmonics=10, false_alarm=1e-3):
    """abs(f_o) from pairs k f_c +- s in the raw spectrum, or None.

    Returns (fit, lines, members, a): the combination (a HarmonicFit of pseudo-lines at the half
    spacings), every line examined, the pair members used (up, down, up, down, ...) and the
    coefficients of the estimate on the members' frequencies (half spacing = sum a_j f_j)."""
    top = spec.fs / 2 - spec.df
    ks = [k for k in range(1, n_harmonics + 1) if k * carrier_Hz + s_hi < top]
    if not ks or s_hi <= s_lo:
        return None
    step = spec.df / 8
    grid = np.arange(s_lo, s_hi + step, step)
    noise = {k: spec.noise(k * carrier_Hz) for k in ks}
    score = sum((spec.power(k * carrier_Hz + grid) + spec.power(k * carrier_Hz - grid)) / noise[k] for k in ks)
    s = float(grid[int(np.argmax(score))])
    thr = peak_threshold((s_hi - s_lo) / spec.df + 1, false_alarm)
    pairs, lines, members = [], [], []
    for k in ks:
        up = spec.line(k, k * carrier_Hz + s, threshold=thr, peak_contrast=PEAK_CONTRAST)
        dn = spec.line(-k, k * carrier_Hz - s, threshold=thr, peak_contrast=PEAK_CONTRAST)
        lines += [up, dn]
        if up.significant and dn.significant:
            half = (up.frequency_Hz - dn.frequency_Hz) / 2
            std = 0.5 * math.hypot(up.std_Hz, dn.std_Hz)
            # A pseudo-line of order 1 at the half spacing, for the weighted combination; each
            # member's neighbour bound enters it by half.
            pairs.append(Line(order=1, frequency_Hz=half, amplitude=min(up.amplitude, dn.amplitude),
                              snr_dB=min(up.snr_dB, dn.snr_dB), std_Hz=std, significant=True,
                              bias_Hz=0.5 * (up.bias_Hz + dn.bias_Hz)))
            members += [up, dn]
    if len(pairs) < 2:
        return None
    # Covariance of the half spacings from that of the pair members (their noise is correlated:
    # analysis.tones.Spectrum.error_correlation): half = (f_up - f_dn) / 2. When the correlation
    # cannot be measured, the worst case for this estimate: each pair's members fully
    # anti-correlated (the difference's variance is largest) and the pairs fully correlated.
    sd = np.array([ln.std_Hz for ln in members])
    A = np.zeros((len(pairs), len(members)))
    for i in range(len(pairs)):
        A[i, 2 * i], A[i, 2 * i + 1] = 0.5, -0.5
    rho = spec.error_correlation(members)
    if rho is None:
        cov, how = worst_case_covariance(sd, np.tile([1.0, -1.0], len(pairs))), CORRELATION_WORST
    else:
        cov, how = rho * np.outer(sd, sd), CORRELATION_MEASURED
    fit = combine(pairs, pairs, spec, covariance=A @ cov @ A.T, correlation=how)
    return fit, lines, members, A.T @ np.array(fit.coefficients)


def line_covariance(spec_a: Spectrum, lines_a, spec_b: Spectrum, lines_b):
    """Covariance (Hz^2) of the frequency errors of two sets of lines, from their standard
    deviations and measured correlation (:meth:`Spectrum.error_correlation` within one spectrum,
    :func:`~thermobearing.analysis.tones.cross_correlation` across two); None when unknown."""
    if spec_a is spec_b:
        R = spec_a.error_correlation(list(lines_a) + list(lines_b))
        R = None if R is None else R[:len(lines_a), len(lines_a):]
    else:
        R = cross_correlation(spec_a, lines_a, spec_b, lines_b)
    if R is None:
        return None
    return R * np.outer([ln.std_Hz for ln in lines_a], [ln.std_Hz for ln in lines_b])


@renamed_kwargs(fs="fs_Hz", rpm="speed_rpm", rpm_std="speed_rpm_std", rpm_source="speed_rpm_source",
                level="confidence_level", band="band_Hz")
def estimate_creep(x, fs_Hz, *, bearing: Bearing | str, speed_rpm=None, speed_rpm_std=0.0,
                   speed_rpm_source="tachometer", defect="auto", confidence_level=0.9, tolerance_rpm=1.0,
                   slip=DEFAULT_SLIP, band_Hz=None, n_harmonics=5, false_alarm=1e-3) -> CreepResult:
    """Outer-ring creep from one record: fault-line ratio and load-zone sideband estimates.

    Parameters
    ----------
    x, fs_Hz : array_like, float
        Acceleration (any unit) and sampling rate, Hz.
    bearing : Bearing or str
        Geometry (the fault multiples of :func:`fault_multiples`), or a catalogue name or TOML file
        for :func:`~thermobearing.model.catalogue.get_bearing` (e.g. ``"6205-2RS"``).
    speed_rpm : float, optional
        Shaft speed, rpm (required: a blind search for the 1x line takes fault lines for it).
    speed_rpm_std : float
        Standard uncertainty of ``speed_rpm``, rpm (0: exact, e.g. a simulation). The record's 1x
        line is measured within +- ``speed_search`` (5 %) of ``speed_rpm``, as the diagnosis does
        (docs/diagnosis.rst §3, "Shaft speed"); with ``speed_rpm_source`` other than ``tachometer``
        it replaces ``speed_rpm`` when found, and a tachometer's reading when it is off the line by
        more than ``speed_replace`` (0.5 %) and ``speed_replace_sigma`` (5) combined standard errors.
    defect : "auto", "outer" or "inner"
        Which fault series; ``auto`` takes the more significant.
    confidence_level : float
        Two-sided confidence level of the intervals.
    tolerance_rpm : float
        Half-width inside which an interval means ``not creeping``.
    slip : float
        Kinematic uncertainty of the fault multiple, a fraction: the fault-line interval is widened
        on each side by ``slip`` x the relative ring speed (a bound, not a standard deviation).
        0 for a record simulated by this package (pure rolling, eq 14), :data:`DEFAULT_SLIP` for a
        real bearing unless the multiple was measured at zero creep.
    band_Hz : (float, float), optional
        Demodulation band (low, high) of the squared envelope, Hz; default the whole band.
    n_harmonics : int
        Harmonics of the fault series fitted (at least 2).
    false_alarm : float
        False-alarm probability of the line search, between 0 and 1.
    fs, rpm, rpm_std, rpm_source, level, band
        Deprecated spellings of ``fs_Hz``, ``speed_rpm``, ``speed_rpm_std``, ``speed_rpm_source``,
        ``confidence_level``, ``band_Hz`` (a DeprecationWarning).

    Raises
    ------
    InputError
        A record shorter than 20 shaft turns, no fault series found, bad arguments.
    """
    from thermobearing.model.catalogue import get_bearing

    fs, rpm, rpm_std, level, band = fs_Hz, speed_rpm, speed_rpm_std, confidence_level, band_Hz
    x = check_signal(x, ndim=1, min_samples=64)
    fs = check_fs(fs)
    bearing = get_bearing(bearing)
    rpm_std = check_number(rpm_std, "speed_rpm_std", lo=0, allowed="a standard uncertainty >= 0 rpm")
    n_harmonics = check_int(n_harmonics, "n_harmonics", 2, 50)
    false_alarm = check_number(false_alarm, "false_alarm", lo=0, hi=1, lo_open=True, hi_open=True,
                               allowed="a probability between 0 and 1")
    if band is not None:
        check_band(band, fs, "band_Hz")
    if defect not in ("auto", "outer", "inner"):
        raise InputError(f"defect = {defect!r} is not allowed: auto, outer or inner")
    level = check_number(level, "confidence_level", lo=0, hi=1, lo_open=True, hi_open=True,
                         allowed="a confidence level between 0 and 1")
    tolerance_rpm = check_number(tolerance_rpm, "tolerance_rpm", lo=0, lo_open=True, allowed="a number > 0")
    slip = check_number(slip, "slip", lo=0, hi=0.2, hi_open=True, allowed="a fraction, 0 <= slip < 0.2")
    z = student_quantile(level)
    raw = Spectrum(x, fs)
    # Shaft speed: tachometer as given, otherwise the record's 1x line.
    fr, fr_std, src, shaft_fit = None, 0.0, speed_rpm_source, None
    if rpm is None:
        # A search of 5-200 Hz with no speed to start from took a fault line or a sideband for the 1x
        # line on every drive-end CWRU record tried (8862-11498 rpm for 1796-1797) and called four of
        # six "creeping": refuse, as diagnose does without a speed.
        raise InputError("no shaft speed: the record states none and none was given: pass --speed-rpm "
                         "(speed_rpm), a tachometer reading or the nominal speed")
    rpm = check_number(rpm, "speed_rpm", lo=0, lo_open=True, allowed="the shaft speed must be a finite number > 0")
    fr, fr_std = rpm / 60.0, rpm_std / 60.0
    fit = shaft_speed(raw, fr)
    if fit is not None:
        # A tachometer is kept unless the record's 1x line contradicts it: off by more than
        # speed_replace and speed_replace_sigma combined standard errors (a nominal 1770 rpm for CWRU 130, which
        # turns at 1795.7, read "creeping" at -32 rpm).
        off = (fr - fit.frequency_Hz) / fit.frequency_Hz
        contradicted = contradicts(fr, fit.frequency_Hz, math.hypot(fr_std, fit.std_Hz), DEFAULTS.speed_replace,
                                   DEFAULTS.speed_replace_sigma)
        if speed_rpm_source != "tachometer" or contradicted:
            src = f"the record's 1x line ({len(fit.orders)} harmonics)"
            if speed_rpm_source == "tachometer":
                src += (f"; the speed given, {rpm:g} rpm, is {100 * off:+.2g} % off it (more than speed_replace, "
                        f"{100 * DEFAULTS.speed_replace:g} %)")
            fr, fr_std, shaft_fit = fit.frequency_Hz, fit.std_Hz, fit
    T = raw.duration_s
    if T * fr < MIN_TURNS:
        raise InputError(f"record of {T:.3g} s is too short: the creep estimate needs at least {MIN_TURNS} shaft "
                         f"turns ({MIN_TURNS / fr:.3g} s at {60 * fr:.4g} rpm)")
    mult = fault_multiples(bearing)
    wanted = ("outer", "inner") if defect == "auto" else (defect,)
    top = max(mult[d] for d in wanted) * fr * (1 + MAX_BACKWARD) * (n_harmonics + 1)
    if band is not None:
        # A squared envelope holds no line above the band's width: in a narrower band the "series"
        # found is rounding noise (--band 0 1 reported creeping at +17.7 rpm).
        need = 2 * max(mult[d] for d in wanted) * fr * (1 + MAX_BACKWARD)
        width = float(band[1]) - float(band[0])
        if math.isfinite(width) and 0 < width < need:  # other bad bands: analytic_band says why
            raise InputError(f"band_Hz = {tuple(band)!r} is not allowed: its squared envelope holds lines up to "
                             f"{width:.4g} Hz only, and the fault series searched needs 2 harmonics, i.e. a band at "
                             f"least {need:.4g} Hz wide")
    env, fs_env = squared_envelope(x, fs, band, max_Hz=min(top, fs / 2.5))
    ses = Spectrum(env, fs_env)
    fits = {}
    for d in wanted:
        lo, hi = mult[d] * fr * (1 - MAX_FORWARD), mult[d] * fr * (1 + MAX_BACKWARD)
        # The shaft comb (k f_i, strong when a loose ring rattles) is not a fault series: fundamentals
        # within 3 bins of a shaft harmonic are not searched (a creep of about 60 (f_i - k f_i / m) rpm).
        f = harmonic_fit(ses, lo, hi, n_harmonics=n_harmonics, false_alarm=false_alarm, avoid_Hz=fr)
        if f is not None:
            fits[d] = f
    if not fits:
        names = " or ".join(f"{'BPFO' if d == 'outer' else 'BPFI'} ({mult[d] * fr:.4g} Hz -2..+6 %)" for d in wanted)
        raise InputError(f"no fault line found: no {names} series of at least 2 harmonics above the noise "
                         f"in the squared envelope spectrum; creep needs a race-defect line")
    if len(fits) > 1:
        score = {d: sum(10 ** (ln.snr_dB / 10) for ln in f.lines if ln.significant) for d, f in fits.items()}
        d_found = max(score, key=score.get)
        d_src = "auto (stronger series)"
    else:
        d_found = next(iter(fits))
        d_src = "auto" if defect == "auto" else "given"
    fit = fits[d_found]
    m = mult[d_found]
    # n_o = 60 (f_i - f_def / m)
    no = 60.0 * (fr - fit.frequency_Hz / m)
    # A shaft speed from the record's 1x line shares the record's noise with the fault lines: the
    # covariance of the two (raw spectrum against squared envelope) enters, or its worst case
    # (full anti-correlation of f_i and f_def / m) when it cannot be measured.
    c_sf, shaft_how = 0.0, CORRELATION_MEASURED
    if shaft_fit is not None:
        (sg, sa), (fg, fa) = mean_coefficients(shaft_fit), mean_coefficients(fit)
        Csf = line_covariance(raw, sg, ses, fg)
        if Csf is None:
            c_sf, shaft_how = -fr_std * fit.std_Hz / m, CORRELATION_WORST
        else:
            c_sf = shaft_fit.birge_ratio * fit.birge_ratio * float(sa @ Csf @ fa) / m
            c_sf = float(np.clip(c_sf, -fr_std * fit.std_Hz / m, fr_std * fit.std_Hz / m))
    std = 60.0 * math.sqrt(max(fr_std**2 + (fit.std_Hz / m) ** 2 - 2 * c_sf, 0.0))
    crb = 60.0 * fit.crb_Hz / m
    # Systematic bounds, added to each side: the kinematic slip and the neighbouring lines' shift
    # of the fault line (analysis.tones.Spectrum.neighbour_bias).
    unknown = [f.correlation for f in (fit, shaft_fit) if f is not None and f.correlation != CORRELATION_MEASURED]
    unknown += [shaft_how] if shaft_how != CORRELATION_MEASURED else []
    ratio = _estimate("fault-line ratio", no, std, crb, z, tolerance_rpm, lines=fit.lines,
                      bound=slip * 60.0 * fit.frequency_Hz / m + 60.0 * fit.bias_Hz / m,
                      interference=60.0 * fit.bias_Hz / m,
                      correlation=unknown[0] if unknown else CORRELATION_MEASURED)
    # Sidebands
    cross = None  # covariance of the two estimates' errors (rpm^2), None: unknown
    if d_found != "outer":
        side = Estimate(method="load-zone sidebands", available=False, verdict="cannot tell",
                        reason="an inner-race defect carries no outer-ring sidebands (docs/diagnosis.rst §1)")
    else:
        s_lo, s_hi = 2.5 / T, MAX_BACKWARD * fr
        res = sideband_spacing(raw, fit.frequency_Hz, s_lo, s_hi, false_alarm=false_alarm) if s_hi > s_lo else None
        if res is None:
            why = (f"record too short to resolve sidebands (needs {2.5 / s_hi:.3g} s)" if s_hi <= s_lo else
                   f"no pairs k f_O +- s above the noise for s in {s_lo:.3g}-{s_hi:.3g} Hz: "
                   f"abs(n_o) below {60 * s_lo:.3g} rpm or no modulation")
            side = Estimate(method="load-zone sidebands", available=False, verdict="cannot tell", reason=why)
        else:
            sf, lines, members, coef = res
            if ratio.verdict == "creeping":
                sign, ssrc = math.copysign(1.0, no), "the fault-line estimate"
            else:
                sign, ssrc = -1.0, "assumed backward (thermal creep; the sidebands give only abs(n_o))"
            side = _estimate("load-zone sidebands", sign * 60 * sf.frequency_Hz, 60 * sf.std_Hz, 60 * sf.crb_Hz,
                             z, tolerance_rpm, sign_source=ssrc, lines=lines, bound=60 * sf.bias_Hz,
                             interference=60 * sf.bias_Hz, correlation=sf.correlation)
            cross = estimate_covariance(raw, ses, fit, m, shaft_fit, members, coef, sign * 60 * sf.birge_ratio)
    agree, combined = combine_estimates(ratio, side, z, tolerance_rpm, cross_rpm2=cross)
    return CreepResult(defect=d_found, defect_source=d_src, speed_rpm=60 * fr, speed_rpm_std=60 * fr_std,
                       speed_rpm_source=src, fault_Hz=fit.frequency_Hz, fault_std_Hz=fit.std_Hz, confidence_level=level,
                       tolerance_rpm=tolerance_rpm, ratio=ratio, sidebands=side, combined=combined, agree=agree)


def estimate_covariance(raw: Spectrum, ses: Spectrum, fit: HarmonicFit, m, shaft_fit, members, coef, side_scale):
    """Covariance (rpm^2) of the errors of the fault-line-ratio and the sideband estimates, or None
    when a correlation it needs cannot be measured (the caller then takes the worst case).

    ratio = 60 f_i - 60 f_def / m; sideband = ``side_scale`` x sum_j coef_j g_j over the pair
    members g_j (``side_scale`` = sign x 60 x its Birge ratio). The sideband estimate uses neither
    the shaft speed nor f_def (each pair member is refined on its own), so a tachometer's error is
    not shared and enters only the fault-line ratio. What the two share is the record's noise: the
    squared-envelope fault lines against the raw-spectrum pair members
    (:func:`~thermobearing.analysis.tones.cross_correlation`) and, when the shaft speed is the
    record's 1x line, its lines against the members (the same spectrum).
    """
    good, a = mean_coefficients(fit)
    C = line_covariance(ses, good, raw, members)
    if C is None:
        return None
    cov = -(60.0 / m) * fit.birge_ratio * float(a @ C @ coef)
    if shaft_fit is not None:
        sg, sa = mean_coefficients(shaft_fit)
        Cs = line_covariance(raw, sg, raw, members)
        if Cs is None:
            return None
        cov += 60.0 * shaft_fit.birge_ratio * float(sa @ Cs @ coef)
    return side_scale * cov


def combine_estimates(ratio: Estimate, side: Estimate, z, tol, cross_rpm2=None):
    """(agree, combined): inverse-variance mean when the sideband estimate exists and agrees.

    Conservative: the combination says ``creeping`` only when both estimates do; a sideband
    estimate alone never decides (an unexplained modulation could fake it). Each estimate's
    systematic bound (kinematic slip, neighbouring lines) enters its weight as a uniform law,
    variance bound^2 / 3 (for the weights only); the combination carries the weighted mean of the
    bounds, added in full to each side of its interval.

    Both estimates come from the same record, so their errors are not independent:
    ``cross_rpm2`` is the covariance of their errors (:func:`estimate_covariance`, measured on the
    record), and the standard error of the mean is sqrt(w1^2 s1^2 + w2^2 s2^2 + 2 w1 w2 c) /
    (w1 + w2). When it is None (unknown) the worst case is taken: c = s1 s2 (full correlation)
    for the mean, and c = -s1 s2 for their difference. They agree when they differ by less than
    the quantile times the standard deviation of the difference, sqrt(s1^2 + s2^2 - 2 c), plus both
    bounds.
    """
    if not side.available:
        return None, ratio
    s1, s2 = ratio.std_rpm, side.std_rpm
    if cross_rpm2 is None:
        c_mean, c_diff, how = s1 * s2, -s1 * s2, CORRELATION_WORST
    else:
        c_mean = c_diff = float(np.clip(cross_rpm2, -s1 * s2, s1 * s2))
        how = CORRELATION_MEASURED
    var_r = s1**2 + ratio.bound_rpm**2 / 3
    var_s = s2**2 + side.bound_rpm**2 / 3
    gap = abs(ratio.outer_rpm - side.outer_rpm)
    agree = bool(gap <= z * math.sqrt(max(s1**2 + s2**2 - 2 * c_diff, 0.0)) + ratio.bound_rpm + side.bound_rpm)
    if not agree:
        return agree, Estimate(method="combined", available=False, verdict="cannot tell",
                               reason=f"the two estimates disagree by {gap:.3g} rpm, more than their intervals allow",
                               correlation=how)
    if ratio.verdict != "creeping":
        return agree, dataclasses.replace(ratio, method="combined", reason=(
            ratio.reason + f"; the sidebands alone say {abs(side.outer_rpm):.3g} rpm, which the fault-line "
            "estimate cannot confirm"))
    w1, w2 = 1 / var_r, 1 / var_s
    v = (w1 * ratio.outer_rpm + w2 * side.outer_rpm) / (w1 + w2)
    # The bounds are biases, not noise: the mean carries their weighted mean, added to each side.
    bound = (w1 * ratio.bound_rpm + w2 * side.bound_rpm) / (w1 + w2)
    lines = (w1 * ratio.interference_rpm + w2 * side.interference_rpm) / (w1 + w2)
    std = math.sqrt(max(w1**2 * s1**2 + w2**2 * s2**2 + 2 * w1 * w2 * c_mean, 0.0)) / (w1 + w2)
    worst = [e.correlation for e in (ratio, side) if e.correlation != CORRELATION_MEASURED]
    return agree, _estimate("combined", v, std, 1 / math.sqrt(1 / ratio.crb_rpm**2 + 1 / side.crb_rpm**2), z, tol,
                            bound=bound, interference=lines,
                            correlation=how if how != CORRELATION_MEASURED or not worst else worst[0])


@renamed_kwargs(rpm="speed_rpm", rpm_std="speed_rpm_std", level="confidence_level", band="band_Hz")
def creep_from_file(path, *, bearing=None, speed_rpm=None, speed_rpm_std=0.0, defect="auto", confidence_level=0.9,
                    tolerance_rpm=1.0, slip=None, band_Hz=None, channel=None, fs_Hz=None):
    """:func:`estimate_creep` of a file, with the defaults ``thermobearing creep`` uses.

    The bearing is the one given or the one the recording names (else an :class:`InputError`). The shaft speed
    is ``speed_rpm`` (a tachometer, exact unless ``speed_rpm_std``); for a simulation of this package its
    imposed speed; otherwise the record's 1x line near the speed the file states. ``slip``
    defaults to 0 for a simulation (pure rolling, eq 14) and :data:`DEFAULT_SLIP` for a recording.
    ``rpm``, ``rpm_std``, ``level``, ``band``: deprecated spellings of ``speed_rpm``, ``speed_rpm_std``,
    ``confidence_level``, ``band_Hz``.

    Returns
    -------
    (CreepResult, Signal, Bearing, dict)
        The dict says where the bearing, shaft speed (``speed_rpm_source``) and slip came from, and a simulation's own
        mean spin (``simulated_mean_omega_o_rpm``, None for a recording).
    """
    from thermobearing.io.readers import read_signal
    from thermobearing.model.catalogue import get_bearing, recording_bearing

    b = None if bearing is None else get_bearing(bearing)
    sig = read_signal(path, channel=channel, fs_Hz=fs_Hz)
    simulated = sig.metadata.get("attrs", {}).get("title") == "thermobearing simulation"
    if b is not None:
        bsrc = "--bearing"  # as diagnose says it, and speed_rpm_source "--speed-rpm" below
    else:
        named = recording_bearing(sig.metadata, sig.channel)
        if not named:
            # As diagnose: a guessed geometry puts the fault lines, hence the creep, somewhere else.
            raise InputError(f"{path}: the recording names no bearing: pass --bearing (a catalogue name such as "
                             "6205-2RS, or a TOML file with a [bearing] table)")
        b, bsrc = named
    if speed_rpm is not None:
        speed, source = speed_rpm, "tachometer"
    else:
        # A simulation's speed is imposed exactly; its pedestal signal may carry no 1x line.
        speed, source = sig.speed_rpm, ("tachometer" if simulated else "file")
    s = slip if slip is not None else (0.0 if simulated else DEFAULT_SLIP)
    res = estimate_creep(sig.samples, sig.fs_Hz, bearing=b, speed_rpm=speed, speed_rpm_std=speed_rpm_std,
                         speed_rpm_source=source, defect=defect, confidence_level=confidence_level,
                         tolerance_rpm=tolerance_rpm, slip=s, band_Hz=band_Hz)
    shaft = ("--speed-rpm" if speed_rpm is not None else "the simulation (imposed)" if simulated
             else res.speed_rpm_source if res.speed_rpm_source != "file" else "the file's stated speed (no 1x line found)")
    notes = dict(bearing=b.name, bearing_source=bsrc, speed_rpm_source=shaft, slip=s,
                 slip_source="--slip" if slip is not None else
                 ("simulation: pure rolling" if simulated else "default for a recording"),
                 simulated_mean_omega_o_rpm=sig.metadata.get("mean_omega_o_rpm") if simulated else None)
    return res, sig, b, notes
