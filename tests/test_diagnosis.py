"""Synthetic-signal tests of the diagnosis chain (docs/diagnosis.rst §2-3), with known answers."""
from __future__ import annotations

import json

import numpy as np
import pytest

from thermobearing.model.catalogue import get_bearing
from thermobearing.cli import main
from thermobearing.analysis.spectra import amplitude_spectrum
from thermobearing.diagnosis.verdict import (DEFAULTS, ball_pattern_contrast,
                                     cepstral_prewhitening, diagnose,
                                     discrete_random_separation, search_tolerance,
                                     squared_envelope_spectrum)
from thermobearing.errors import InputError
from thermobearing.model.kinematics import bearing_frequencies
from thermobearing.analysis.kurtogram import fast_kurtogram, kurtogram_levels

FS = 12000.0
RPM = 1797.0
B6205 = get_bearing("6205-2RS")


def impulse_train(rate_Hz, *, fs=FS, duration_s=2.0, resonance_Hz=3500.0, damping=600.0, jitter=0.01,
                  am_Hz=0.0, am_depth=0.0, snr=1.0, seed=0, tones=True):
    """Impacts at ``rate_Hz`` (random +-jitter of the period: slip) ringing a resonance, plus noise."""
    rng = np.random.default_rng(seed)
    n = int(duration_s * fs)
    t = np.arange(n) / fs
    period = 1.0 / rate_Hz
    times = np.arange(period, duration_s - 0.05, period)
    times = times + rng.uniform(-jitter, jitter, times.size) * period
    amp = 1.0 + am_depth * np.cos(2 * np.pi * am_Hz * times)
    imp = np.zeros(n)
    np.add.at(imp, (times * fs).astype(int), amp)
    tau = np.arange(int(0.02 * fs)) / fs
    h = np.exp(-damping * tau) * np.sin(2 * np.pi * resonance_Hz * tau)
    x = np.convolve(imp, h)[:n]
    x = x / x.std()
    x = x + rng.standard_normal(n) / snr
    if tones:  # shaft harmonics, as on a real machine
        x = x + 2.0 * np.sin(2 * np.pi * RPM / 60 * t) + 0.7 * np.sin(2 * np.pi * 2 * RPM / 60 * t + 1)
    return x


def freqs():
    return bearing_frequencies(B6205, RPM)


def ball_train(*, snr=0.3, slip_sd=0.03, ratio=0.99, depth=0.9, duration_s=2.0, seed=0, fs=FS,
               resonance_Hz=3500.0, damping=600.0):
    """A ball defect: strikes on both races at 2 x BSF (alternately 1 and 0.6: inner and outer race),
    random slip (each interval drawn with relative spread ``slip_sd``, so the phase wanders: a
    smeared line), load-zone modulation at the cage rate FTF (the ball orbits with the cage),
    +-20 % impact scatter, a resonance, noise and shaft tones."""
    fq = freqs()
    rng = np.random.default_rng(seed)
    n = int(duration_s * fs)
    t = np.arange(n) / fs
    period = 1.0 / (2 * fq.bsf_Hz * ratio)
    times, tt = [], period * rng.uniform()
    while tt < duration_s - 0.05:
        times.append(tt)
        tt += period * (1 + slip_sd * rng.standard_normal())
    times = np.array(times)
    strike = np.where(np.arange(times.size) % 2 == 0, 1.0, 0.6)
    load = np.clip(1 - depth + depth * np.cos(2 * np.pi * fq.ftf_Hz * ratio * times + rng.uniform(0, 2 * np.pi)),
                   0, None)
    imp = np.zeros(n)
    np.add.at(imp, (times * fs).astype(int), strike * load * (1 + 0.2 * rng.standard_normal(times.size)))
    tau = np.arange(int(0.02 * fs)) / fs
    x = np.convolve(imp, np.exp(-damping * tau) * np.sin(2 * np.pi * resonance_Hz * tau))[:n]
    x = x / x.std() + rng.standard_normal(n) / snr
    return x + 2.0 * np.sin(2 * np.pi * RPM / 60 * t) + 0.7 * np.sin(2 * np.pi * 2 * RPM / 60 * t + 1)


def test_outer_impulse_train_is_outer():
    d = diagnose(impulse_train(freqs().bpfo_Hz * 0.99), FS, bearing=B6205, speed_rpm=RPM)
    assert d.verdict == "outer", d.reason
    assert d.scores["outer"] > 3 * max(d.scores["inner"], d.scores["ball"])
    assert abs(d.apparent_slip - 0.01) < 0.003  # the 1 % slip put in is measured back
    ev = d.evidence()["outer"]
    assert len([ln for ln in ev["found"] if ln["kind"] == "harmonic"]) >= 3


def test_a_comb_without_its_fundamental_is_not_that_fault():
    """Impacts at twice BPFO (another source) put SES lines on the even BPFO harmonics only. A race
    fault's SES has its fundamental as the strongest line (``require_fundamental``); without the
    rule the even harmonics alone would read as an outer-race fault."""
    import dataclasses
    x = impulse_train(2 * freqs().bpfo_Hz * 0.99, seed=3)
    assert diagnose(x, FS, bearing=B6205, speed_rpm=RPM).verdict == "healthy"
    loose = dataclasses.replace(DEFAULTS, require_fundamental=False)
    assert diagnose(x, FS, bearing=B6205, speed_rpm=RPM, settings=loose).verdict == "outer"
    d = diagnose(impulse_train(freqs().bpfo_Hz * 0.99, seed=3), FS, bearing=B6205, speed_rpm=RPM)
    assert d.verdict == "outer" and d.methods[d.method].evidence["outer"].fundamental_dB > DEFAULTS.threshold_dB


def test_a_comb_without_its_fundamental_is_no_rival():
    """An inner-race train plus impacts at twice BPFO (lines on the even BPFO harmonics only): the
    BPFO comb lacks its fundamental, so it neither scores nor makes the inner verdict ambiguous."""
    x = impulse_train(freqs().bpfi_Hz, am_Hz=RPM / 60, am_depth=0.9, seed=4, snr=0.7)
    y = x + impulse_train(2 * freqs().bpfo_Hz * 0.99, seed=5, tones=False)
    d = diagnose(y, FS, bearing=B6205, speed_rpm=RPM)
    assert d.verdict == "inner", d.reason
    assert d.scores["outer"] == 0.0
    # the JSON is strict RFC 8259: no NaN or Infinity anywhere
    json.loads(json.dumps(d.to_dict()), parse_constant=lambda c: pytest.fail(f"non-finite {c} in JSON"))


def test_inner_with_shaft_modulation_is_inner():
    x = impulse_train(freqs().bpfi_Hz, am_Hz=RPM / 60, am_depth=0.9, seed=1)
    d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
    assert d.verdict == "inner", d.reason
    assert d.evidence()["inner"]["n_sidebands"] >= 2


def test_slipping_cage_modulated_ball_train_is_ball():
    """A heavily slipping ball defect (3 % interval spread) that the peak comb misses is found by the
    slip-integrated ball-pattern detector (diagnosis.ball_pattern_evidence), with its cage lines."""
    import dataclasses
    comb_only = dataclasses.replace(DEFAULTS, ball_pattern=False)
    for seed in (0, 1):
        x = ball_train(seed=seed)
        d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
        assert d.verdict == "ball", d.reason
        ev = d.evidence()["ball"]
        assert ev["detector"] == "ball pattern" and ev["n_significant"] >= 2 and ev["n_sidebands"] >= 1
        assert abs(d.apparent_slip - 0.01) < 0.01  # the 1 % slip put in is measured back
        assert diagnose(x, FS, bearing=B6205, speed_rpm=RPM, settings=comb_only).verdict != "ball"
    # a mildly slipping one at higher SNR is ball with or without the pattern detector
    assert diagnose(ball_train(snr=0.5, slip_sd=0.01), FS, bearing=B6205, speed_rpm=RPM).verdict == "ball"


def test_ball_pattern_stays_below_threshold_on_noise_and_race_faults():
    """Calibration of Settings.ball_min_score: white and coloured noise and the synthetic inner and
    outer trains keep the decoy-corrected ball-pattern score under half of it in the CPW and the
    kurtogram SES, and none is called ``ball``."""
    from scipy import signal as sg
    rng = np.random.default_rng(7)
    b, a = sg.butter(2, [500 / 6000, 3000 / 6000], "band")
    w = rng.standard_normal(int(4 * FS))
    fq = freqs()
    cases = [rng.standard_normal(int(2 * FS)), sg.lfilter(b, a, w) + 0.1 * w,
             np.cumsum(rng.standard_normal(int(2 * FS))) * 0.05 + rng.standard_normal(int(2 * FS)),
             impulse_train(fq.bpfo_Hz * 0.99, seed=3), impulse_train(fq.bpfo_Hz, seed=2),
             impulse_train(fq.bpfi_Hz, am_Hz=RPM / 60, am_depth=0.9, seed=1), impulse_train(fq.bpfi_Hz, seed=5)]
    for x in cases:
        d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
        assert d.verdict != "ball", d.reason
        for m in ("cpw", "kurtogram"):
            r = d.methods[m]
            _, c = ball_pattern_contrast(r.f_Hz, r.ses, r.floor, bsf_Hz=fq.bsf_Hz, ftf_Hz=fq.ftf_Hz,
                                         shaft_Hz=RPM / 60, tolerance=d.tolerance,
                                         bpfi_Hz=(fq.bpfi_Hz, fq.bpfi_Hz * r.evidence["inner"].ratio),
                                         bpfo_Hz=(fq.bpfo_Hz, fq.bpfo_Hz * r.evidence["outer"].ratio))
            assert c < 0.5 * DEFAULTS.ball_min_score, (m, c)


def test_a_ball_window_beside_a_shaft_line_does_not_integrate_its_main_lobe():
    """A ball window must not reach an explaining line's main lobe (Hann: +-min_bins bins): in an
    SES holding only shaft harmonics, BSF placed 2.75 bins from 2 x f_r (the paper's bearing at
    300 K, 2400 rpm, in a 2.5 s record: BSF 80.6 Hz, 2 f_r 80 Hz) gives no significant ball line.
    The window used to be valid once its centre cleared its own half-width, and its outward-rounded
    edge then took in the shaft line's peak bin."""
    from thermobearing.diagnosis.evidence import ball_pattern_evidence
    df, fr = 0.4, 40.0
    f = np.arange(0, 2000, df)
    S, floor = np.ones_like(f), np.ones_like(f)
    for k in range(1, 40):
        i = int(round(k * fr / df))
        S[i - 1:i + 2] += [500.0, 1000.0, 500.0]
    ev = ball_pattern_evidence(f, S, floor, bsf_Hz=81.1, ftf_Hz=14.95, shaft_Hz=fr, bpfi_Hz=(), bpfo_Hz=(),
                               tolerance=1e-4, settings=DEFAULTS, n_ratios=1)
    assert not [ln for ln in ev.lines if ln.significant], ev.lines
    # a ball line clear of the main lobe is still read
    S[int(round(2 * 81.6 / df))] += 1000.0
    ev = ball_pattern_evidence(f, S, floor, bsf_Hz=81.6, ftf_Hz=14.95, shaft_Hz=fr, bpfi_Hz=(), bpfo_Hz=(),
                               tolerance=1e-4, settings=DEFAULTS, n_ratios=1)
    assert [ln.order for ln in ev.lines if ln.significant and ln.kind == "harmonic"] == [2], ev.lines


def test_white_noise_is_healthy():
    for seed in range(3):
        x = np.random.default_rng(seed).standard_normal(int(2 * FS))
        d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
        assert d.verdict == "healthy", d.reason


def test_discrete_comb_in_the_raw_ses_alone_is_not_a_fault():
    """A strictly periodic (phase-locked) modulation at BPFI is a set of discrete lines: the raw SES
    shows the comb, CPW and DRS remove it, so no fault verdict (diagnosis.Settings.corroborate_raw)."""
    rng = np.random.default_rng(3)
    n = int(2 * FS)
    t = np.arange(n) / FS
    fi = freqs().bpfi_Hz
    am = 1 + sum(0.5 / k * np.cos(2 * np.pi * k * fi * t) for k in range(1, 6))
    x = 3.0 * am * np.sin(2 * np.pi * 3000.0 * t) + rng.standard_normal(n)
    d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
    assert d.methods["raw"].evidence["inner"].n_significant >= 3  # the raw SES does show it
    assert d.verdict == "not diagnosable", d.reason
    assert "strictly periodic" in d.reason and "slip" in d.reason  # says why, for a user's synthetic test
    # the same comb as a slipping impulse train (a bearing signal) survives CPW and is "inner"
    assert diagnose(impulse_train(fi), FS, bearing=B6205, speed_rpm=RPM).verdict == "inner"


def test_kurtogram_band_lies_above_the_ses_range_and_ignores_the_wrap_around():
    """The demodulation band starts above the highest envelope frequency searched, and a jump
    between the last and the first sample (circular FFT) does not become the most impulsive band."""
    x = impulse_train(freqs().bpfo_Hz, resonance_Hz=4000.0)
    x[-200:] += 30.0  # a step at the end: an impulse at the wrap-around without the taper
    d = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
    lo, hi = d.kurtogram.band_Hz
    assert lo >= 6.5 * freqs().bpfi_Hz and lo <= 4000.0 <= hi, (lo, hi)
    assert d.methods["kurtogram"].verdict == "outer"


def test_kurtogram_finds_the_injected_resonance():
    for fc in (1800.0, 2700.0, 4200.0):
        x = impulse_train(50.0, resonance_Hz=fc, damping=1500.0, tones=False, seed=int(fc))
        x = x + 3.0 * np.sin(2 * np.pi * 5000.0 * np.arange(x.size) / FS)  # a strong tone elsewhere
        kg = fast_kurtogram(x, FS)
        lo, hi = kg.band_Hz
        assert lo <= fc <= hi and kg.bandwidth_Hz <= FS / 4, (fc, kg.band_Hz)
        assert kg.kurtosis_max > 3.0
    rng = np.random.default_rng(0)
    assert abs(np.nanmean(fast_kurtogram(rng.standard_normal(24000), FS).kurtosis)) < 0.1  # excess: 0
    raw = fast_kurtogram(rng.standard_normal(24000), FS, excess=False)
    assert abs(np.nanmean(raw.kurtosis) - 2.0) < 0.1  # raw kurtosis of a complex Gaussian: 2


def test_kurtogram_tree_is_one_third_binary():
    lv = kurtogram_levels(3)
    assert [nb for _, nb in lv] == [1, 2, 3, 4, 6, 8]
    kg = fast_kurtogram(np.random.default_rng(1).standard_normal(4096), 1000.0)
    assert kg.levels[-1] == np.floor(np.log2(4096)) - 7


def test_spectra_units_and_axis():
    t = np.arange(4000) / 4000.0
    x = np.stack([2.0 * np.sin(2 * np.pi * 100 * t), 0.5 * np.sin(2 * np.pi * 300 * t)])
    f, A = amplitude_spectrum(x, 4000.0, window="hann", axis=-1)
    assert A.shape == (2, f.size)
    assert np.isclose(A[0, 100], 2.0, rtol=1e-6) and np.isclose(A[1, 300], 0.5, rtol=1e-6)
    car = np.sin(2 * np.pi * 1000 * t)
    xm = (1 + 0.4 * np.cos(2 * np.pi * 25 * t)) * car
    f, S = squared_envelope_spectrum(xm, 4000.0, band_Hz=(800, 1200))
    assert f[np.argmax(S)] == 25.0 and S[0] < 1e-9  # mean removed
    y = cepstral_prewhitening(x, axis=-1)
    assert y.shape == x.shape and np.all(np.isfinite(y))


def test_signal_band_finds_the_empty_top_band_at_any_sampling_rate():
    """Content up to 4 kHz with a sensor floor 60 dB down: the same edge at 12 and 48 kHz (to a few
    bins of fs/2048); content up to Nyquist (white noise) has no empty band; depth 0 keeps fs/2."""
    from thermobearing.analysis.envelope import signal_band
    rng = np.random.default_rng(0)
    for fs in (12000.0, 48000.0):
        n = int(2 * fs)
        f = np.fft.rfftfreq(n, 1 / fs)
        x = np.fft.irfft(np.fft.rfft(rng.standard_normal(n)) * (f < 4000.0) * (1 + (f > 2500) * (f < 3500)), n)
        x = x + 1e-3 * x.std() * rng.standard_normal(n)
        assert abs(signal_band(x, fs) - 4000.0) <= 3 * fs / 2048, fs  # Hann leakage: a few bins
        assert signal_band(x, fs, depth_dB=0.0) == fs / 2
        assert signal_band(rng.standard_normal(n), fs) == fs / 2


def test_verdict_and_bands_follow_the_record_not_the_sampling_rate():
    """An outer-race impulse train ringing a 3.5 kHz resonance, sampled at 12 kHz and resampled to
    48 kHz with a noise floor 40 dB down (an empty band over three quarters of the spectrum): the
    whole-band SES stops at the record's edge (signal_band_dB), the DRS window spans the same
    shaft revolutions, so the kurtogram chooses the same band and the verdicts agree. Without the
    edge, pre-whitening lifts the empty band to the signal's level and the CPW SES loses the comb
    (docs/diagnosis.rst §5, "Sampling rate")."""
    import dataclasses

    from scipy.signal import resample_poly
    x = impulse_train(freqs().bpfo_Hz * 0.99, snr=0.5, seed=0)
    y = resample_poly(x, 4, 1)
    y = y + 0.01 * x.std() * np.random.default_rng(0).standard_normal(y.size)
    d12 = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
    d48 = diagnose(y, 4 * FS, bearing=B6205, speed_rpm=RPM)
    assert d12.verdict == d48.verdict == "outer", d48.reason
    edge = d48.methods["cpw"].band_Hz[1]
    assert FS / 2 <= edge <= 1.2 * FS / 2  # the resampling filter's transition, far under 24 kHz
    assert d12.methods["cpw"].band_Hz == (0.0, FS / 2)  # content up to Nyquist: nothing left out
    assert d12.kurtogram.band_Hz == d48.kurtogram.band_Hz
    assert d12.methods["cpw"].verdict == d48.methods["cpw"].verdict == "outer"
    whole = diagnose(y, 4 * FS, bearing=B6205, speed_rpm=RPM, settings=dataclasses.replace(DEFAULTS, signal_band_dB=0.0))
    assert whole.methods["cpw"].band_Hz == (0.0, 2 * FS)
    assert whole.methods["cpw"].verdict != "outer"
    assert whole.methods["cpw"].contrast["outer"] < 0.5 * d48.methods["cpw"].contrast["outer"]
    # a weaker train (SNR 0.3), carried by the kurtogram's band: the same band at both rates
    x = impulse_train(freqs().bpfo_Hz * 0.99, snr=0.3, seed=0)
    y = resample_poly(x, 4, 1) + 0.01 * x.std() * np.random.default_rng(1).standard_normal(4 * x.size)
    d12, d48 = (diagnose(z, fs, bearing=B6205, speed_rpm=RPM) for z, fs in ((x, FS), (y, 4 * FS)))
    assert d12.kurtogram.band_Hz == d48.kurtogram.band_Hz
    assert d12.verdict == d48.verdict == "outer", d48.reason


def test_drs_separates_tones_from_noise():
    rng = np.random.default_rng(0)
    n = 120000
    t = np.arange(n) / FS
    tone = np.sin(2 * np.pi * 60.3 * t) + 0.5 * np.sin(2 * np.pi * 377.7 * t)
    noise = 0.3 * rng.standard_normal(n)
    rnd, det = discrete_random_separation(tone + noise, FS)
    assert np.std(det - tone) < 0.15 * np.std(tone)
    assert abs(np.std(rnd) - 0.3) < 0.03


def test_tolerance_follows_the_uncertainties():
    tol, fo = search_tolerance(B6205, RPM)
    assert fo == 0.0 and tol == pytest.approx(DEFAULTS.slip + DEFAULTS.speed_uncertainty)
    paper = get_bearing("paper2021")
    tol_T, fo_T = search_tolerance(paper, 2400.0, temperature_K=600.0)
    assert fo_T < 0 and tol_T > tol  # backward spin, and its spread over +-20 K widens the window


@pytest.mark.parametrize("bad, match", [
    (dict(fs=0.0), "fs_Hz"), (dict(fs=-5.0), "fs_Hz"), (dict(speed_rpm=0.0), "speed_rpm"), (dict(nan=True), "NaN"),
    (dict(short=True), "too short"),
])
def test_bad_input_is_one_line_error(bad, match):
    x = impulse_train(100.0, duration_s=1.0)
    if bad.get("nan"):
        x[10] = np.nan
    if bad.get("short"):
        x = x[:1000]
    with pytest.raises(InputError, match=match) as e:
        diagnose(x, bad.get("fs", FS), bearing=B6205, speed_rpm=bad.get("speed_rpm", RPM))
    assert "\n" not in str(e.value)


def test_result_dict_and_plot(tmp_path):
    d = diagnose(impulse_train(freqs().bpfo_Hz), FS, bearing=B6205, speed_rpm=RPM)
    out = d.to_dict()
    json.dumps(out)
    assert {"verdict", "scores", "band_Hz", "evidence"} <= set(out)
    assert set(out["scores"]) == {"healthy", "inner", "outer", "ball"}
    png = tmp_path / "d.png"
    fig = d.plot(png)
    assert type(fig).__name__ == "Figure" and len(fig.axes) == 3  # SES, kurtogram, its colour bar
    assert png.stat().st_size > 10000
    with pytest.raises(InputError, match="pass overwrite=True") as e:
        d.plot(png)
    assert "--" not in str(e.value)
    d.plot(png, overwrite=True)
    assert d.plot().axes[0].get_title().startswith(f"verdict: {d.verdict}")


def test_cli_json_and_errors(tmp_path, capsys):
    x = impulse_train(freqs().bpfi_Hz, am_Hz=RPM / 60, am_depth=0.9, seed=2)
    csv = tmp_path / "sig.csv"
    np.savetxt(csv, x)
    args = ["diagnose", str(csv), "--fs-Hz", str(FS), "--speed-rpm", str(RPM), "--bearing", "6205-2RS"]
    assert main(args + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["verdict"] == "inner" and len(out["band_Hz"]) == 2
    png = tmp_path / "p.png"
    png.write_bytes(b"keep me")
    assert main(args + ["--plot", str(png)]) == 2
    assert png.read_bytes() == b"keep me"
    capsys.readouterr()
    for bad in (["diagnose", str(tmp_path / "missing.mat")], args[:-1] + ["nosuchbearing"],
                ["diagnose", str(csv), "--fs-Hz", "0", "--speed-rpm", "1797"],
                ["diagnose", str(csv), "--fs-Hz", str(FS), "--speed-rpm", "1797", "--resolution-Hz", "0.01"],
                args + ["--set", "threshold_dB=loud"], args + ["--set", "nosuchkey=1"],
                args + ["--set", "slip=0.9"], args + ["--set", "drs"]):
        assert main(bad) == 2
        err = capsys.readouterr().err
        assert err.startswith("error:") and err.count("\n") == 1
    nan = tmp_path / "nan.csv"
    y = x.copy()
    y[5] = np.nan
    np.savetxt(nan, y)
    assert main(["diagnose", str(nan), "--fs-Hz", str(FS), "--speed-rpm", "1797"]) == 2


def test_settings_are_validated_and_reach_the_diagnosis(tmp_path, capsys):
    from thermobearing.diagnosis.verdict import Settings
    assert Settings.from_strings(["threshold_dB=12", "drs=false"]) == Settings(threshold_dB=12.0, drs=False)
    numpy_typed = Settings(n_harmonics=np.int64(4), threshold_dB=np.float32(9), drs=np.bool_(False))
    assert json.loads(json.dumps(numpy_typed.__dict__)) == {**DEFAULTS.__dict__, "n_harmonics": 4,
                                                            "threshold_dB": 9.0, "drs": False}
    for bad, match in ((dict(n_harmonics=2.5), "integer"), (dict(slip=-0.1), r"\[0, 0.1\]"),
                       (dict(min_bins=10 ** 400), r"\.\.\. is not allowed"),
                       (dict(min_harmonics=6, n_harmonics=5), "min_harmonics must be <= n_harmonics"),
                       (dict(ambiguity_ratio=0.0), r"\(0, 1\]"), (dict(threshold_dB=float("nan")), "number"),
                       (dict(drs="no"), "true or false")):
        with pytest.raises(InputError, match=match):
            Settings(**bad)
    # The even-BPFO-harmonic comb of test_a_comb_without_its_fundamental_is_not_that_fault, by the CLI.
    csv = tmp_path / "even.csv"
    np.savetxt(csv, impulse_train(2 * freqs().bpfo_Hz * 0.99, seed=3))
    args = ["diagnose", str(csv), "--fs-Hz", str(FS), "--speed-rpm", str(RPM), "--bearing", "6205-2RS", "--json"]
    verdicts = []
    for extra in ([], ["--set", "require_fundamental=false"], ["--set", "require_fundamental=false",
                                                                   "--set", "drs=false"]):
        assert main(args + extra) == 0
        out = json.loads(capsys.readouterr().out)
        verdicts.append(out["verdict"])
        assert out["settings"]["require_fundamental"] is (not extra)
    assert verdicts == ["healthy", "outer", "outer"]


def test_temperature_spin_law_is_used_and_measured_back():
    from thermobearing.diagnosis.verdict import spin_Hz
    paper = get_bearing("paper2021")
    rpm, T = 2400.0, 600.0
    fo = spin_Hz(paper, rpm, T)
    assert fo < 0  # backward spin above the reference temperature (docs/model.rst §10)
    bpfo = bearing_frequencies(paper, rpm, 60 * fo).bpfo_Hz
    x = impulse_train(bpfo, jitter=0.005, seed=4, tones=False)
    d = diagnose(x, FS, bearing=paper, speed_rpm=rpm, temperature_K=T)
    assert d.verdict == "outer", d.reason
    assert d.frequencies["outer_Hz"] == pytest.approx(fo)
    assert abs(d.apparent_outer_rpm - 60 * fo) < 0.3 * abs(60 * fo) + 2.0


def test_foreign_combs_finds_another_sources_comb_only():
    from thermobearing.diagnosis.verdict import foreign_combs, running_floor
    rng = np.random.default_rng(7)
    f = np.arange(0, 1000, 0.1)
    noise = rng.rayleigh(1.0, f.size)  # SES amplitude of Gaussian noise
    S = noise.copy()
    fr, p = 29.95, 73.3
    for k in range(1, 7):
        for sb, a in ((0.0, 30.0), (-fr, 10.0), (fr, 10.0)):
            S[int(round((k * p + sb) / 0.1))] += a
    floor = running_floor(S, 151)
    found = foreign_combs(f, S, floor, shaft_Hz=fr)
    assert any(abs(v - p) <= 0.005 * p for v in found), found
    # the searched family's own fundamental is not foreign, and noise holds no comb
    assert not any(abs(v - p) <= 0.005 * p for v in foreign_combs(f, S, floor, shaft_Hz=fr, own_Hz=(p,)))
    assert foreign_combs(f, noise, running_floor(noise, 151), shaft_Hz=fr) == []


def test_a_record_shorter_than_one_outer_ring_turn_says_so():
    """A creeping outer ring carries an outer-race defect through the load zone once per turn: a
    verdict without a fault on a record shorter than one turn says how long a record would hold one
    (at -30 rpm a turn lasts 2 s; a fixed ring or a 3 s record: no such remark)."""
    fs = 12000.0
    x = np.random.default_rng(3).standard_normal(int(1.0 * fs))
    b = get_bearing("6205-2RS")
    d = diagnose(x, fs, bearing=b, speed_rpm=1797.0, outer_rpm=-30.0)
    assert d.verdict == "healthy"
    assert "once every 2 s" in d.reason and "record at least one turn" in d.reason
    assert "turn" not in diagnose(x, fs, bearing=b, speed_rpm=1797.0).reason
    x3 = np.random.default_rng(3).standard_normal(int(3.0 * fs))
    assert "record at least one turn" not in diagnose(x3, fs, bearing=b, speed_rpm=1797.0, outer_rpm=-30.0).reason


def test_a_creeping_rings_sideband_larger_than_its_carrier_is_not_taken_for_the_comb():
    """With the outer ring turning at f_o the outer comb carries sidebands at +-abs(f_o) (the
    defect passes the load zone once per turn), too close to count as sidebands at this
    resolution but inside the first harmonic's window. Where the upper sideband of the first
    harmonic is the window's largest peak, the comb seeded there drifts off the higher harmonics
    (k (F + f_o) is k f_o from k F + f_o); the comb seeded on its neighbour at -abs(f_o), the
    carrier, holds every harmonic and is kept, with its p paid for the seeds tried."""
    from thermobearing.diagnosis.evidence import family_evidence
    df, F, fo = 0.5, 126.0, 1.5
    f = np.arange(0, 1000, df)
    S, floor = np.ones_like(f), np.ones_like(f)
    for k in range(1, 6):
        S[int(round(k * F / df))] = 10 ** (12 / 20)
        for sign in (-1, 1):
            S[int(round((k * F + sign * fo) / df))] = 10 ** ((16 if (k == 1 and sign > 0) else 8) / 20)
    kw = dict(fault="outer", fundamental_Hz=F, sideband_Hz=0.0, shaft_Hz=40.0, tolerance=0.03, settings=DEFAULTS)
    greedy = family_evidence(f, S, floor, **kw)
    assert greedy.lines[0].found_Hz == F + fo and greedy.n_significant == 1  # the sideband, followed
    ev = family_evidence(f, S, floor, modulation_Hz=fo, **kw)
    assert [ln.found_Hz for ln in ev.lines if ln.kind == "harmonic" and ln.significant] == [k * F for k in range(1, 6)]
    assert ev.ratio == pytest.approx(1.0)
    from thermobearing.diagnosis.significance import combined_p_value
    p_lines = combined_p_value([ln.p_value for ln in ev.lines if ln.kind == "harmonic"], DEFAULTS.p_line_floor)
    assert ev.p_value == pytest.approx(min(1.0, 3 * p_lines))  # both neighbours tried
