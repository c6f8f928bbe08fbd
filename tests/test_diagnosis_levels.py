"""Evidence levels, significance, fault-band metrics and the kurtogram's defaults (issue 12;
docs/diagnosis.rst §5)."""
from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from test_diagnosis import B6205, FS, RPM, ball_train, freqs, impulse_train
from thermobearing.analysis.kurtogram import fast_kurtogram, spectral_kurtosis_of_envelopes
from thermobearing.analysis.envelope import analytic_band
from thermobearing.cli import main
from thermobearing.diagnosis.significance import combined_p_value, line_p_value
from thermobearing.diagnosis.verdict import DEFAULTS, diagnose
from thermobearing.model.kinematics import bearing_frequencies


def test_line_p_value_matches_rayleigh_noise_over_its_median():
    """The null model: SES bins of noise are Rayleigh; the largest of W bins over the median."""
    rng = np.random.default_rng(0)
    W, trials = 9, 40000
    a = np.abs(rng.standard_normal((trials, W)) + 1j * rng.standard_normal((trials, W)))
    ratio = a.max(axis=1) / np.median(a)
    for dB in (6.0, 8.0, 10.0):
        measured = np.mean(20 * np.log10(ratio) >= dB)
        assert measured == pytest.approx(line_p_value(dB, W), rel=0.1, abs=2e-4)
    # Fisher's combination is uniform under the null: about 1 % of noise families under 0.01.
    p = rng.uniform(size=(20000, 5))
    comb = np.array([combined_p_value(row) for row in p[:4000]])
    assert np.mean(comb < 0.01) == pytest.approx(0.01, abs=0.005)
    # One huge line cannot carry a family alone (p_line_floor).
    assert combined_p_value([1e-30, 0.5, 0.5, 0.5, 0.5]) > DEFAULTS.false_alarm


def test_noise_is_healthy_with_no_significant_family():
    """False alarms on noise: no family significant in 12 independent records (per-record rate 1e-3)."""
    for seed in range(12):
        x = np.random.default_rng(100 + seed).standard_normal(24000)
        d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
        assert d.verdict == "healthy" and d.level == "healthy", (seed, d.reason)
        assert not any(v["significant"] for v in d.significance.values())


def test_weak_but_significant_outer_comb_is_not_healthy():
    """Three BPFO harmonics with the fundamental, p ~ 4e-8 against the floor, but a score under
    min_score (the issue's simulated outer defect read `healthy` so): named `outer`, as the only
    significant family with no other source's comb beside it; with name_significant=False the
    suspect of a `not diagnosable`."""
    x = impulse_train(freqs().bpfo_Hz * 0.99, snr=0.17, seed=1, jitter=0.01, duration_s=4.0)
    d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
    assert d.scores["outer"] < DEFAULTS.min_score
    assert (d.verdict, d.level) == ("outer", "fault"), d.reason
    assert d.ratio == pytest.approx(0.99, abs=0.005)
    assert d.significance["outer"]["significant"] and d.significance["outer"]["strength"] > 5
    held = diagnose(x, FS, bearing=B6205, speed_rpm=RPM, settings=dataclasses.replace(DEFAULTS, name_significant=False))
    assert (held.verdict, held.level, held.suspect) == ("not diagnosable", "suspect", "outer"), held.reason
    out = held.to_dict()
    assert out["suspect"] == "outer" and out["level"] == "suspect"


def test_cage_modulated_ball_with_smeared_lines_is_ball():
    """A ball fault whose 2 x BSF lines are smeared away by slip still leaves the cage modulation:
    the FTF comb names it (and it is not healthy)."""
    x = ball_train(snr=0.5, slip_sd=0.08, depth=1.0, duration_s=6.0, seed=4)
    d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
    assert d.verdict != "healthy", d.reason
    assert d.verdict in ("ball", "not diagnosable")
    if d.verdict == "not diagnosable":
        assert d.suspect == "ball", d.reason


def test_fault_bands_and_metrics_in_result_and_json():
    d = diagnose(impulse_train(freqs().bpfo_Hz * 0.99), FS, bearing=B6205, speed_rpm=RPM)
    assert d.verdict == "outer"
    out = json.loads(json.dumps(d.to_dict(), allow_nan=False))
    bands = out["fault_bands_Hz"]
    assert set(bands) == {"outer", "inner", "ball", "cage"}
    first = [b for b in bands["outer"] if b["order"] == 1 and b["kind"] == "harmonic"][0]
    assert first["low_Hz"] < freqs().bpfo_Hz < first["high_Hz"]
    assert first["high_Hz"] - first["low_Hz"] == pytest.approx(2 * d.tolerance * freqs().bpfo_Hz)
    m = out["band_metrics"]
    assert m["method"] == d.method
    # The outer family's bands hold its lines: far more power over the floor than the inner ones.
    assert m["outer"]["total_band_power_dB"] > m["inner"]["total_band_power_dB"] + 6
    peak = [b for b in m["outer"]["bands"] if b["order"] == 1 and b["kind"] == "harmonic"][0]
    assert peak["peak_Hz"] == pytest.approx(0.99 * freqs().bpfo_Hz, rel=0.005) and peak["peak_dB"] > 10


def test_cli_refuses_a_recording_that_names_no_bearing(tmp_path, capsys):
    csv = tmp_path / "rig.csv"
    np.savetxt(csv, impulse_train(freqs().bpfi_Hz, am_Hz=RPM / 60, am_depth=0.9, seed=2))
    assert main(["diagnose", str(csv), "--fs", str(FS), "--speed-rpm", str(RPM)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--bearing" in err


def _antoni_signal(fs=20000.0, n=2 ** 16, resonance_Hz=4000.0, rate_Hz=97.0, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    t0 = np.arange(1 / rate_Hz, n / fs - 0.02, 1 / rate_Hz) * (1 + 0.003 * rng.standard_normal())
    imp = np.zeros(n)
    imp[(t0 * fs).astype(int)] = 1.0
    tau = np.arange(int(0.01 * fs)) / fs
    h = np.exp(-800.0 * tau) * np.sin(2 * np.pi * resonance_Hz * tau)
    x = np.convolve(imp, h)[:n]
    return x / x.std(), rng.standard_normal(n) * noise


def test_kurtogram_finds_the_resonance_with_antonis_noise_law():
    """Antoni (MSSP 21 (2007); MSSP 20 (2006) 282-307): an impulse train exciting a resonance in
    noise; the kurtogram's band holds the resonance, and its kurtosis follows the additive-noise
    law K_y = K_x / (1 + rho)^2, rho = noise-to-signal power ratio in the band."""
    fs = 20000.0
    s, w = _antoni_signal(noise=1.0)
    kg = fast_kurtogram(s + w, fs)
    lo, hi = kg.band_Hz
    assert lo < 4000.0 < hi and kg.bandwidth_Hz <= 2500.0
    # Same band, each part alone: the law predicts the kurtosis of the sum.
    cs, cw = analytic_band(s, fs, (lo, hi)), analytic_band(w, fs, (lo, hi))
    k_x = spectral_kurtosis_of_envelopes(cs)
    rho = np.mean(np.abs(cw) ** 2) / np.mean(np.abs(cs) ** 2)
    k_y = spectral_kurtosis_of_envelopes(cs + cw)
    assert k_y == pytest.approx(k_x / (1 + rho) ** 2, rel=0.15)
    assert kg.kurtosis_max == pytest.approx(k_y, rel=0.25)
    # Noise alone: no band beyond a few standard errors (2 / sqrt(M)) of zero.
    kn = fast_kurtogram(w, fs)
    m = kn.bandwidth_Hz * w.size / fs
    assert abs(kn.kurtosis_max) < 6 * 2 / np.sqrt(m)


def test_kurtogram_defaults_keep_away_from_dc_and_nyquist():
    """An impulsive narrow band at the Nyquist edge (CWRU 105's trap) and one at DC are shown but
    not chosen by default; the result says which band is the map's maximum and why it was not taken."""
    fs = 12000.0
    s, w = _antoni_signal(fs=fs, resonance_Hz=3000.0, noise=0.5, n=2 ** 16)
    rng = np.random.default_rng(3)
    spikes = np.zeros(s.size)
    spikes[rng.integers(0, s.size, 4)] = 400.0
    edge = np.real(analytic_band(spikes, fs, (5900.0, 6000.0)))
    kg = fast_kurtogram(s + w + edge, fs)
    lo, hi = kg.band_Hz
    assert lo >= 0.02 * fs / 2 and hi <= 0.9 * fs / 2 + 1e-9
    assert lo < 3000.0 < hi
    gc, gb, _, gk = kg.global_max
    assert gc + gb / 2 > 0.9 * fs / 2 and gk > kg.kurtosis_max
    assert "reaches above" in kg.why
    everything = fast_kurtogram(s + w + edge, fs, min_frequency_Hz=0.0, max_frequency_Hz=fs / 2, min_bandwidth_Hz=0.0)
    assert everything.band_Hz[1] > 0.9 * fs / 2


def _paper_inner(seed, *, fault=True, fs=12500.0, duration_s=1.0):
    """1 s of the paper's bearing at 2400 rpm with a creeping outer ring (BPFI = 199.2 Hz, within one
    1-Hz bin of the 5th shaft harmonic): shaft-modulated inner-race impacts with 1 % random slip
    ringing a 2.5 kHz resonance (or none), noise and strong shaft harmonics (tones at 1x-10x)."""
    rng = np.random.default_rng(seed)
    n = int(duration_s * fs)
    t = np.arange(n) / fs
    fr, bpfi = 40.0, 199.2
    x = rng.standard_normal(n) * 0.5
    if fault:
        times, tt = [], rng.uniform() / bpfi
        while tt < duration_s - 0.01:
            times.append(tt)
            tt += (1 + 0.01 * rng.standard_normal()) / bpfi
        times = np.array(times)
        amp = 1 + 0.8 * np.cos(2 * np.pi * fr * times)
        imp = np.zeros(n)
        np.add.at(imp, (times * fs).astype(int), amp)
        tau = np.arange(int(0.01 * fs)) / fs
        ring = np.convolve(imp, np.exp(-800 * tau) * np.sin(2 * np.pi * 2500 * tau))[:n]
        x = x + ring / ring.std()
    return x + sum(1.0 / k * np.sin(2 * np.pi * k * fr * t + k) for k in range(1, 11))


def test_a_fundamental_on_a_shaft_harmonic_is_judged_on_the_resolved_harmonics():
    """BPFI within a bin of 5 x shaft (the paper's bearing in 1 s records): the harmonics that the
    record resolves from the shaft lines (the 3rd to 6th, 2-5 Hz away) carry the family
    (``shaft_resolved``, off by default); without the rule the comb is discounted with its
    fundamental. The same shaft harmonics (tones up to 10x, whose lines leak over several bins) and
    noise with no fault stay ``healthy``."""
    from thermobearing.model.params import preset

    b = preset().bearing
    outer_rpm = 60 * 40.0 * (1 - 199.2 / bearing_frequencies(b, 2400.0, 0.0).bpfi_Hz)
    assert bearing_frequencies(b, 2400.0, outer_rpm).bpfi_Hz == pytest.approx(199.2, abs=1e-6)
    x = _paper_inner(0)
    on = dataclasses.replace(DEFAULTS, shaft_resolved=True)
    d = diagnose(x, 12500.0, bearing=b, speed_rpm=2400.0, outer_rpm=outer_rpm, settings=on)
    assert d.verdict == "inner", d.reason
    ev = d.methods[d.method].evidence["inner"]
    assert ev.fundamental_on_shaft
    assert all(ln.order >= 2 for ln in ev.lines if ln.kind == "harmonic" and ln.significant)
    off = dataclasses.replace(DEFAULTS, shaft_resolved=False)
    assert diagnose(x, 12500.0, bearing=b, speed_rpm=2400.0, outer_rpm=outer_rpm, settings=off).verdict != "inner"
    for seed in (1, 2):
        h = diagnose(_paper_inner(seed, fault=False), 12500.0, bearing=b, speed_rpm=2400.0, outer_rpm=outer_rpm,
                     settings=on)
        assert h.verdict == "healthy", h.reason


def test_the_ses_bin_used_is_reported_and_no_coarser_than_asked():
    """``resolution_Hz`` is the coarsest resolution accepted: a 2 s record asked for 1 Hz is
    analysed at its own 0.5 Hz bin, which the JSON reports per method (``bin_Hz``)."""
    x = np.random.default_rng(3).standard_normal(int(2 * FS))
    d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM, resolution_Hz=1.0)
    for name, m in d.methods.items():
        got = d.to_dict()["methods"][name]["bin_Hz"]
        assert got == pytest.approx(m.f_Hz[1] - m.f_Hz[0])
        assert got <= 1.0
        assert got == pytest.approx(FS / x.size, rel=0.05)
