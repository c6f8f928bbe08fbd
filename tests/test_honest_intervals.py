"""Intervals of the line estimates when errors are correlated (docs/howto/creep.rst, "Honest intervals").

Unknown correlation takes the worst case for what is computed (a mean: full positive correlation;
a sideband half-spacing: full anti-correlation of the pair), the Birge statistic is r' C^-1 r,
and the two creep estimates of one record are combined with the covariance of their errors.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from thermobearing.analysis import tones
from thermobearing.analysis.tones import (CORRELATION_MEASURED, CORRELATION_WORST, Line, Spectrum, combine,
                                          cross_correlation, gls_chi2, harmonic_fit)
from thermobearing.cli.creep import fmt_estimate
from thermobearing.diagnosis.creep import Estimate, combine_estimates, estimate_creep, fault_multiples, sideband_spacing

from test_creep import BEARING, impact_train


def _pulse_series(seed, fs=1000.0, n=4000, f0=61.2345):
    """Impacts whose noise is carried by the impacts: the harmonics' errors are positively correlated."""
    t = np.arange(n) / fs
    pulse = np.maximum(np.cos(2 * np.pi * f0 * t), 0) ** 8
    rng = np.random.default_rng(seed)
    return pulse * (1 + rng.standard_normal(n)) + 0.3 * rng.standard_normal(n), fs


def _diagonal_birge(vals, sd):
    w = 1 / sd**2
    f = np.sum(w * vals) / np.sum(w)
    return max(1.0, math.sqrt(np.sum((vals - f) ** 2 / sd**2) / (len(vals) - 1)))


def test_unknown_correlation_of_a_mean_is_full_positive_correlation(monkeypatch):
    """With too few line-free offsets the correlation is unknown (None, not the identity) and the
    mean of the harmonics gets the Cauchy-Schwarz bound sum_k w_k s_k, which is above the measured
    standard error and far above the independent one."""
    x, fs = _pulse_series(3)
    measured = harmonic_fit(Spectrum(x, fs), 60.0, 63.0, n_harmonics=5)
    assert measured.correlation == CORRELATION_MEASURED and measured.mean_correlation > 0.2
    monkeypatch.setattr(tones, "MIN_CLEAN_OFFSETS", 10**6)
    sp = Spectrum(x, fs)
    worst = harmonic_fit(sp, 60.0, 63.0, n_harmonics=5)
    good = [ln for ln in worst.lines if ln.significant]
    assert sp.error_correlation(good) is None
    vals = np.array([ln.frequency_Hz / ln.order for ln in good])
    sd = np.array([ln.std_Hz / ln.order for ln in good])
    w = sd**-2 / np.sum(sd**-2)
    assert worst.correlation == CORRELATION_WORST and worst.mean_correlation == pytest.approx(1.0)
    assert worst.std_Hz == pytest.approx(np.sum(w * sd) * _diagonal_birge(vals, sd), rel=1e-9)
    assert worst.std_Hz >= measured.std_Hz > 1.2 * measured.std_independent_Hz


def test_unknown_correlation_of_a_sideband_pair_is_full_anticorrelation(monkeypatch):
    """The half spacing (f_up - f_dn) / 2 with unknown correlation: each pair's standard deviation is
    (s_up + s_dn) / 2 (members fully anti-correlated), the pairs fully correlated; the estimate says so."""
    fr, fo = 40.0, -1.0
    x, fs = impact_train("outer", fr=fr, fo=fo)
    carrier = fault_multiples(BEARING)["outer"] * (fr - fo)
    sp = Spectrum(x, fs)
    fit_m, *_ = sideband_spacing(sp, carrier, 2.5 / sp.duration_s, 0.06 * fr)
    monkeypatch.setattr(tones, "MIN_CLEAN_OFFSETS", 10**6)
    fit, lines, members, coef = sideband_spacing(sp, carrier, 2.5 / sp.duration_s, 0.06 * fr)
    assert fit.correlation == CORRELATION_WORST and fit_m.correlation == CORRELATION_MEASURED
    sd = np.array([ln.std_Hz for ln in members])
    half = 0.5 * (sd[0::2] + sd[1::2])
    pseudo = 0.5 * np.hypot(sd[0::2], sd[1::2])
    w = pseudo**-2 / np.sum(pseudo**-2)
    vals = np.array([(u.frequency_Hz - d.frequency_Hz) / 2 for u, d in zip(members[0::2], members[1::2])])
    assert fit.std_Hz == pytest.approx(np.sum(w * half) * _diagonal_birge(vals, pseudo), rel=1e-9)
    assert fit.std_Hz > fit_m.std_Hz
    # the estimate's coefficients on the members: +w/2 on the upper, -w/2 on the lower line
    assert np.allclose(coef[0::2], w / 2) and np.allclose(coef[1::2], -w / 2)
    assert fit.frequency_Hz == pytest.approx(float(coef @ [ln.frequency_Hz for ln in members]), rel=1e-12)
    # the estimates say it, and the combination takes the worst case of the two estimates' covariance
    r = estimate_creep(x, fs, bearing=BEARING, speed_rpm=60 * fr, slip=0.0)
    assert r.sidebands.correlation == r.ratio.correlation == r.combined.correlation == CORRELATION_WORST
    assert "worst case taken" in fmt_estimate(r.sidebands) and "worst case taken" in fmt_estimate(r.combined)


def test_birge_ratio_of_equicorrelated_harmonics_is_the_full_chi_square():
    """For C = s^2 ((1 - rho) I + rho 1 1') the statistic r' C^-1 r about the common mean is
    sum (v - mean)^2 / (s^2 (1 - rho)): 1 / (1 - rho) times the diagonal one."""
    sp = Spectrum(np.random.default_rng(0).standard_normal(1000), 1000.0)
    s, rho, n = 0.01, 0.8, 5
    vals = 100.0 + s * np.array([0.9, -1.1, 0.4, 1.3, -0.8])
    good = [Line(order=1, frequency_Hz=v, amplitude=1.0, snr_dB=20.0, std_Hz=s, significant=True) for v in vals]
    C = s**2 * ((1 - rho) * np.eye(n) + rho * np.ones((n, n)))
    fit = combine(good, good, sp, covariance=C)
    chi2 = np.sum((vals - vals.mean()) ** 2) / (s**2 * (1 - rho))
    assert gls_chi2(vals, C) == pytest.approx(chi2, rel=1e-9)
    assert fit.birge_ratio == pytest.approx(math.sqrt(chi2 / (n - 1)), rel=1e-9)
    assert fit.birge_ratio == pytest.approx(_diagonal_birge(vals, np.full(n, s)) / math.sqrt(1 - rho), rel=1e-9)
    # the standard error: sqrt(w' C w) = s sqrt((1 + (n - 1) rho) / n), times the Birge ratio
    assert fit.std_Hz == pytest.approx(s * math.sqrt((1 + (n - 1) * rho) / n) * fit.birge_ratio, rel=1e-9)


def test_full_chi_square_has_n_minus_1_degrees_of_freedom_and_the_diagonal_one_not():
    """Gaussian errors with a correlation like the measured ones (0.5-0.9): the mean of r' C^-1 r
    is n - 1 (within 4 %); the diagonal statistic is far below, so its Birge ratio rarely inflates."""
    rng = np.random.default_rng(7)
    n = 5
    k = np.arange(1, n + 1)
    R = 0.9 ** np.abs(k[:, None] - k[None, :])  # neighbours 0.9, farthest 0.66
    sd = 0.01 / k
    C = R * np.outer(sd, sd)
    L = np.linalg.cholesky(C)
    full, diag = [], []
    for _ in range(4000):
        v = 50.0 + L @ rng.standard_normal(n)
        full.append(gls_chi2(v, C))
        diag.append((_diagonal_birge(v, sd) ** 2) * (n - 1) if _diagonal_birge(v, sd) > 1 else
                    np.sum((v - np.sum(v / sd**2) / np.sum(sd**-2)) ** 2 / sd**2))
    assert np.mean(full) == pytest.approx(n - 1, rel=0.04)
    assert np.mean(diag) < 0.4 * (n - 1)


def test_cross_correlation_of_two_spectra_measures_the_shared_noise():
    """Two records of one tone sharing half their noise (x = s + n0 + n1, y = s + n0 + n2), the
    second one decimated by 2 as the squared envelope is: the correlation measured off the lines
    is 0.5, and so is the correlation of the two frequency errors over 120 seeds."""
    from scipy.signal import resample_poly

    fs, n, f0 = 1000.0, 4000, 123.4567
    t = np.arange(n) / fs
    meas, ex, ey = [], [], []
    for seed in range(120):
        rng = np.random.default_rng(seed)
        s = np.cos(2 * np.pi * f0 * t + 0.7)
        n0, n1, n2 = (rng.standard_normal(n) for _ in range(3))
        x, y = s + n0 + n1, resample_poly(s + n0 + n2, 1, 2)
        sx, sy = Spectrum(x, fs), Spectrum(y, fs / 2)
        lx, ly = sx.line(1, f0), sy.line(1, f0)
        ex.append(lx.frequency_Hz - f0)
        ey.append(ly.frequency_Hz - f0)
        if seed < 30:
            meas.append(cross_correlation(sx, [lx], sy, [ly])[0, 0])
    assert np.mean(meas) == pytest.approx(0.5, abs=0.06)
    assert np.corrcoef(ex, ey)[0, 1] == pytest.approx(0.5, abs=0.15)


def _est(value, std, bound=0.0):
    return Estimate(method="m", available=True, verdict="creeping", reason="", outer_rpm=value, std_rpm=std,
                    low_rpm=value - 1.645 * std - bound, high_rpm=value + 1.645 * std + bound, crb_rpm=std / 2,
                    bound_rpm=bound, correlation=CORRELATION_MEASURED)


def test_combined_estimate_uses_the_covariance_of_the_two_or_its_worst_case():
    r, s = _est(-30.00, 0.02, bound=0.006), _est(-30.05, 0.05, bound=0.03)
    w1, w2 = 1 / (0.02**2 + 0.006**2 / 3), 1 / (0.05**2 + 0.03**2 / 3)
    for c in (-0.0004, 0.0, 0.0007):
        agree, comb = combine_estimates(r, s, 1.645, 1.0, cross_rpm2=c)
        assert comb.std_rpm == pytest.approx(math.sqrt(w1**2 * 0.02**2 + w2**2 * 0.05**2 + 2 * w1 * w2 * c) / (w1 + w2))
        assert comb.correlation == CORRELATION_MEASURED
        # the bounds are carried in full: the weighted mean of the two, added to each side
        b = (w1 * 0.006 + w2 * 0.03) / (w1 + w2)
        assert comb.high_rpm - comb.outer_rpm == pytest.approx(1.645 * comb.std_rpm + b)
    agree, worst = combine_estimates(r, s, 1.645, 1.0, cross_rpm2=None)
    assert worst.std_rpm == pytest.approx((w1 * 0.02 + w2 * 0.05) / (w1 + w2))
    assert worst.correlation == CORRELATION_WORST
    # agreement: their difference has std sqrt(s1^2 + s2^2 - 2c); unknown c: s1 + s2
    far = _est(-30.00 - 1.645 * 0.07 - 0.036 - 0.001, 0.05, bound=0.03)
    assert combine_estimates(r, far, 1.645, 1.0, cross_rpm2=None)[0] is False
    near = _est(-30.00 - 1.645 * 0.07 - 0.036 + 0.001, 0.05, bound=0.03)
    assert combine_estimates(r, near, 1.645, 1.0, cross_rpm2=None)[0] is True
    assert combine_estimates(r, near, 1.645, 1.0, cross_rpm2=0.0)[0] is False


def test_the_sideband_estimate_shares_no_shaft_speed_error():
    """The half spacing needs no shaft speed: moving the tachometer by 1.2 rpm moves the fault-line
    ratio by exactly 1.2 rpm and leaves the sideband estimate unchanged, so no shaft term is
    shared; the covariance of the two estimates is measured on the record."""
    x, fs = impact_train("outer", fo=-1.0)
    a = estimate_creep(x, fs, bearing=BEARING, speed_rpm=2400.0, slip=0.0)
    b = estimate_creep(x, fs, bearing=BEARING, speed_rpm=2401.2, slip=0.0)
    assert b.ratio.outer_rpm - a.ratio.outer_rpm == pytest.approx(1.2, abs=1e-4)  # f_def refined to 1e-4 bin
    # (the pair members are refined from the carrier, which moves within the refinement tolerance)
    assert b.sidebands.outer_rpm == pytest.approx(a.sidebands.outer_rpm, abs=1e-5)
    assert b.sidebands.std_rpm == pytest.approx(a.sidebands.std_rpm, rel=1e-4)
    assert a.combined.correlation == CORRELATION_MEASURED
