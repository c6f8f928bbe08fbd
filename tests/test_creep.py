"""Creep speed from a record (docs/howto/creep.rst): the tone estimator, both creep estimates, bad input.

Synthetic records (impact trains exciting a resonance) are cheap and have a known truth; one short
simulation checks the estimator on the model's own pedestal signal.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from thermobearing.analysis.tones import Spectrum, harmonic_fit, tone_crb_Hz
from thermobearing.diagnosis.creep import estimate_creep, fault_multiples
from thermobearing.errors import InputError
from thermobearing.model.catalogue import get_bearing

from datafiles import DATA, need

BEARING = get_bearing("paper2021")


def impact_train(defect="outer", fr=40.0, fo=-1.0, fs=5000.0, duration_s=10.0, noise=0.5, seed=0, shaft=0.0):
    """Resonance bursts (1.6 kHz, 2 ms decay) at the defect rate; an outer defect's bursts are
    projected on a vertical sensor as the ring turns (cos of its angle), as in the model."""
    rng = np.random.default_rng(seed)
    m = fault_multiples(BEARING)[defect]
    fd = m * (fr - fo)
    n = int(fs * duration_s)
    t = np.arange(n) / fs
    x = np.zeros(n)
    tk = np.arange(0.01, duration_s - 0.01, 1.0 / fd)
    amp = np.cos(2 * np.pi * fo * tk + 0.3) if defect == "outer" else 1 + 0.5 * np.cos(2 * np.pi * fr * tk)
    idx = np.round(tk * fs).astype(int)
    np.add.at(x, idx, amp)
    th = np.arange(int(0.01 * fs)) / fs
    h = np.exp(-th / 2e-3) * np.sin(2 * np.pi * 1600 * th)
    x = np.convolve(x, h)[:n]
    x += shaft * sum(np.cos(2 * np.pi * k * fr * t + k) / k for k in (1, 2, 3))
    return x + noise * x.std() * rng.standard_normal(n), fs


def test_crb_matches_the_spread_of_the_estimator():
    """The interval uses sqrt(c_w) x CRB: over 150 noisy tones the spread matches it within 20 %."""
    fs, n, f0 = 1000.0, 2000, 123.4567
    t = np.arange(n) / fs
    rng = np.random.default_rng(1)
    est, std = [], []
    for _ in range(150):
        x = np.cos(2 * np.pi * f0 * t + rng.uniform(0, 6.3)) + 2.0 * rng.standard_normal(n)
        sp = Spectrum(x, fs)
        ln = sp.line(1, f0 + rng.uniform(-0.2, 0.2))
        est.append(ln.frequency_Hz)
        std.append(ln.std_Hz)
    crb = math.sqrt(Spectrum(np.ones(n), fs).c_w) * tone_crb_Hz(1 / 8, n, fs)  # eta = 1 / (2 * 2^2)
    assert abs(np.mean(est) - f0) < 3 * crb / math.sqrt(150)
    assert 0.8 < np.std(est) / crb < 1.2
    assert 0.8 < np.median(std) / crb < 1.25


def test_harmonic_fit_is_sub_bin_and_uses_every_harmonic():
    fs, n, f0 = 2000.0, 10000, 61.2345  # bin 0.2 Hz
    t = np.arange(n) / fs
    rng = np.random.default_rng(2)
    x = sum(np.cos(2 * np.pi * k * f0 * t + k) / k for k in range(1, 6)) + rng.standard_normal(n)
    fit = harmonic_fit(Spectrum(x, fs), 60.0, 63.0, n_harmonics=5)
    assert fit.orders == (1, 2, 3, 4, 5)
    assert abs(fit.frequency_Hz - f0) < 3 * fit.std_Hz
    assert fit.std_Hz < 0.2 / 100 and fit.crb_Hz <= fit.std_Hz


def test_intervals_cover_a_series_whose_harmonics_share_their_noise():
    """Noise carried by the impacts (cyclostationary, as in a squared envelope) correlates the
    harmonics' errors: the standard error uses that correlation, and the 90 % interval covers the
    known frequency in at least 34 of 40 seeds without being more than 1.6 times the spread."""
    fs, n, f0 = 1000.0, 4000, 61.2345
    t = np.arange(n) / fs
    pulse = np.maximum(np.cos(2 * np.pi * f0 * t), 0) ** 8
    err, std, ind, rho = [], [], [], []
    for s in range(40):
        rng = np.random.default_rng(s)
        x = pulse * (1 + rng.standard_normal(n)) + 0.3 * rng.standard_normal(n)
        fit = harmonic_fit(Spectrum(x, fs), 60.0, 63.0, n_harmonics=5)
        err.append(fit.frequency_Hz - f0)
        std.append(fit.std_Hz)
        ind.append(fit.std_independent_Hz)
        rho.append(fit.mean_correlation)
    err, std = np.array(err), np.array(std)
    assert np.mean(rho) > 0.2 and np.mean(std) > 1.2 * np.mean(ind)
    assert np.sum(np.abs(err) <= 1.645 * std) >= 34
    assert 0.6 < np.std(err) / np.mean(std) < 1.25


def test_neighbour_bound_holds_the_shift_of_the_maximum():
    """A second line r = 0.8 at 2.5 bins (the load-zone comb of a creeping ring) moves the DTFT
    maximum; at every relative phase the shift stays within its first-order bound (5 %), and the
    bound is not more than 1.6 times the worst shift."""
    fs, n, f0 = 1000.0, 4000, 100.03
    t = np.arange(n) / fs
    df = fs / n
    for d_bins, r in ((2.5, 0.8), (3.3, 0.5), (5.0, 1.0)):
        shifts, bounds = [], []
        for ph in np.linspace(0, 2 * np.pi, 12, endpoint=False):
            x = np.cos(2 * np.pi * f0 * t) + r * np.cos(2 * np.pi * (f0 + d_bins * df) * t + ph)
            x += 1e-6 * np.random.default_rng(0).standard_normal(n)
            ln = Spectrum(x, fs).line(1, f0, threshold=10.0)
            shifts.append(abs(ln.frequency_Hz - f0))
            bounds.append(ln.bias_Hz)
        assert all(sh <= 1.05 * b for sh, b in zip(shifts, bounds)), (d_bins, r)
        assert max(bounds) <= 1.6 * max(shifts), (d_bins, r)


def test_outer_race_creep_two_estimates_agree_with_the_truth():
    fo = -1.0  # Hz = -60 rpm
    x, fs = impact_train("outer", fo=fo)
    r = estimate_creep(x, fs, bearing=BEARING, speed_rpm=2400.0, slip=0.0)
    assert r.defect == "outer" and r.verdict == "creeping" and r.agree
    for e in (r.ratio, r.sidebands, r.combined):
        assert abs(e.outer_rpm - 60 * fo) < 1.0, e
        assert e.low_rpm <= 60 * fo <= e.high_rpm, e
        assert e.crb_rpm <= e.std_rpm
    assert r.sidebands.sign_source == "the fault-line estimate"


def test_a_fixed_ring_is_not_creeping_and_shows_no_sidebands():
    x, fs = impact_train("outer", fo=0.0)
    r = estimate_creep(x, fs, bearing=BEARING, speed_rpm=2400.0, slip=0.0)
    assert r.ratio.verdict == "not creeping"
    assert not r.sidebands.available and r.verdict == "not creeping"


def test_the_kinematic_bound_turns_a_small_creep_into_cannot_tell():
    x, fs = impact_train("outer", fo=-0.05)  # -3 rpm, inside 1 % of 2400 rpm
    r = estimate_creep(x, fs, bearing=BEARING, speed_rpm=2400.0, slip=0.01)
    assert r.ratio.bound_rpm - r.ratio.interference_rpm == pytest.approx(0.01 * 2403, rel=1e-3)
    assert r.ratio.verdict == "cannot tell"


def test_inner_race_has_only_the_ratio_estimate_and_shaft_from_the_record():
    x, fs = impact_train("inner", fo=-0.5, shaft=0.3)
    # a nominal speed 1 % off, as a file states it: the record's 1x line gives the speed
    r = estimate_creep(x, fs, bearing=BEARING, speed_rpm=2424.0, speed_rpm_source="file", slip=0.0)
    assert r.defect == "inner" and not r.sidebands.available
    assert "1x line" in r.speed_rpm_source and abs(r.speed_rpm - 2400.0) < 0.05
    assert abs(r.ratio.outer_rpm + 30.0) < 1.0


def test_bad_input_is_one_line():
    x, fs = impact_train("outer", duration_s=0.4)
    with pytest.raises(InputError, match="too short"):
        estimate_creep(x, fs, bearing=BEARING, speed_rpm=2400.0)
    noise = np.random.default_rng(0).standard_normal(50000)
    with pytest.raises(InputError, match="no fault line found"):
        estimate_creep(noise, 5000.0, bearing=BEARING, speed_rpm=2400.0)
    with pytest.raises(InputError, match="slip"):
        estimate_creep(noise, 5000.0, bearing=BEARING, speed_rpm=2400.0, slip=0.5)


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    """A 5 s prescribed-spin record at 300 K (outer defect, 0 dB sensor noise), written by simulate."""
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate

    p = with_overrides(preset(), defect="outer", temperature_K=300.0, spin_mode="prescribed", duration_s=5.2,
                       settle_time_s=0.2, snr_dB=0.0, noise_seed=1)  # the default scheme (5 us, adaptive)
    path = tmp_path_factory.mktemp("creep") / "outer300.nc"
    simulate(p, progress=False).bearing.to_netcdf(path)
    return path


def test_creep_of_a_simulated_record_within_one_rpm(simulated, capsys):
    from thermobearing.cli import main

    assert main(["creep", str(simulated), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    truth = d["simulated_mean_omega_o_rpm"]
    assert d["slip"] == 0.0 and d["verdict"] == "creeping"
    assert abs(d["ratio"]["outer_rpm"] - truth) < 1.0
    assert abs(d["combined"]["outer_rpm"] - truth) < 1.0
    assert d["sidebands"]["available"] and abs(d["sidebands"]["outer_rpm"] - truth) < 1.0


def test_thermometry_of_a_simulated_record(simulated, capsys):
    from thermobearing.cli import main

    assert main(["thermometry", str(simulated), "--spin-law", "tables", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    th = d["thermometry"]
    assert abs(th["temperature_K"] - 300.0) < 20.0 and th["low_K"] < th["temperature_K"] < th["high_K"]
    assert th["materials"] == "Si3N4 in steel"


def test_thermometry_refuses_a_bearing_without_clearance_growth(simulated, capsys):
    from thermobearing.cli import main

    assert main(["thermometry", str(simulated), "--spin-law", "tables", "--bearing", "6205-2RS"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "grows no fit clearance" in err
    assert main(["thermometry", str(simulated), "--spin-law", "nonsense"]) == 2
    assert "unknown law" in capsys.readouterr().err


def test_cli_creep_refuses_a_short_record_in_one_line(tmp_path, capsys):
    from thermobearing.cli import main

    x, fs = impact_train("outer", duration_s=0.3)
    f = tmp_path / "short.csv"
    np.savetxt(f, x)
    assert main(["creep", str(f), "--fs-Hz", str(fs), "--speed-rpm", "2400", "--bearing", "paper2021"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "too short" in err


def _real(path):
    return need(path)  # skip with the fetch instruction, or fail with THERMOBEARING_REQUIRE_DATA=1


@pytest.mark.parametrize("rel", ["cwru/130.mat", "mfpt/OuterRaceFault_vload_1.mat"])
def test_fixed_outer_rings_of_real_rigs_are_never_creeping(rel):
    from thermobearing.diagnosis.creep import creep_from_file

    res, *_ = creep_from_file(_real(DATA / rel))
    assert res.verdict in ("not creeping", "cannot tell")
    assert res.combined.low_rpm <= 0 <= res.combined.high_rpm


def test_a_record_stating_no_speed_is_refused_not_searched_blind(tmp_path, capsys):
    """`creep 105.csv --bearing 6205-2RS --fs-Hz 12000` (no speed in a CSV) searched 5-200 Hz for the 1x
    line, took a fault sideband at 191.6 Hz for it (11498 rpm for 1797) and answered "creeping" with an
    interval of +57..+284 rpm; the same on 130, 169 and 212. A train with a 1x line (and its harmonics)
    at 40 Hz and an outer-ring creep of -60 rpm must be refused without --speed-rpm, as diagnose does."""
    from thermobearing.cli import main

    x, fs = impact_train("outer", duration_s=3.0, shaft=0.3)
    f = tmp_path / "rec.csv"
    np.savetxt(f, x)
    assert main(["creep", str(f), "--fs-Hz", str(fs), "--bearing", "paper2021"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no shaft speed" in err and "--speed-rpm" in err
    with pytest.raises(InputError, match="no shaft speed"):
        estimate_creep(x, fs, bearing=BEARING)
    # with the speed, the same record is measured
    assert main(["creep", str(f), "--fs-Hz", str(fs), "--bearing", "paper2021", "--speed-rpm", "2400"]) == 0
