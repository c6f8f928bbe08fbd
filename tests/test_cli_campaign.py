"""A black-box campaign against the command line (a careless or hostile user): each test is one
finding, the command that showed it, and what it must do now. Every refusal is one ``error:``
line with exit code 2 (``refused`` of test_fuzz_hostile), and nothing the user had is lost.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from test_fuzz_hostile import refused, run

CALIBRATE_SPEC = """[calibrate]
kind = "spin-law"
name = "rig"
[[point]]
series = "inner"
temperature_K = 100
frequency_Hz = 197.80
[[point]]
series = "inner"
temperature_K = 200
frequency_Hz = 199.00
[[point]]
series = "inner"
temperature_K = 300
frequency_Hz = 200.40
"""


# ---------------------------------------------------------------------------------- calibrate
def test_calibrate_never_writes_its_outputs_over_the_spec(tmp_path):
    """`calibrate spec.toml --spin-law-out spec.toml --overwrite` replaced the spec by the law (exit 0)."""
    spec = tmp_path / "spec.toml"
    spec.write_text(CALIBRATE_SPEC)
    refused(["calibrate", spec, "--spin-law-out", spec, "--overwrite"], "campaign.calibrate", "same file", "SPEC")
    refused(["calibrate", spec, "--plot", tmp_path / "spec.png", "--spin-law-out", tmp_path / "spec.png"],
            "campaign.calibrate", "same file")
    assert spec.read_text() == CALIBRATE_SPEC
    rc, out, _ = run(["calibrate", spec, "--spin-law-out", tmp_path / "law.toml"])
    assert rc == 0 and "[spin_law]" in (tmp_path / "law.toml").read_text()


def test_calibrate_options_of_the_other_kind_are_refused(tmp_path):
    """--out with a spin-law spec was silently ignored (no folder, exit 0)."""
    spec = tmp_path / "spec.toml"
    spec.write_text(CALIBRATE_SPEC)
    refused(["calibrate", spec, "--out", tmp_path / "cal"], "campaign.calibrate", "--out", "--spin-law-out")
    assert not (tmp_path / "cal").exists()


@pytest.mark.parametrize("edit, needle", [
    (("frequency_Hz = 197.80", "frequency_Hz = 197.80\nstd_Hz = -1"), "std_Hz = -1"),
    (("frequency_Hz = 197.80", "frequency_Hz = 197.80\nstd_hz = 0.1"), "did you mean 'std_Hz'"),
    (('name = "rig"', 'name = "rig"\nconfg = "rig.toml"'), "unknown key 'confg'"),
])
def test_calibrate_spec_typos_and_negative_uncertainties_are_refused(tmp_path, edit, needle):
    """A negative std_Hz and a misspelt key (std_hz: the uncertainty silently dropped) gave a fit."""
    spec = tmp_path / "spec.toml"
    spec.write_text(CALIBRATE_SPEC.replace(*edit, 1))
    refused(["calibrate", spec], "campaign.calibrate", needle)


# ------------------------------------------------------------------------------------- dask
def test_a_scheduler_that_cannot_be_reached_leaves_no_default_client(tmp_path):
    """`sweep --scheduler garbage` left dask's default scheduler set to the failed client: the next
    command in the same process (a notebook, a test session) failed writing its NetCDF files."""
    dask = pytest.importorskip("dask")
    pytest.importorskip("distributed")
    spec = tmp_path / "spec.toml"
    spec.write_text("[base]\nduration_s = 0.02\nsettle_time_s = 0\nrecord_rate_Hz = 50000\noutput_rate_Hz = 2500\n"
                    "[grid]\ntemperature_K = [300]\n")
    before = dask.config.get("scheduler", None)
    refused(["sweep", spec, "--out", tmp_path / "s", "--scheduler", "garbage"], "campaign.dask", "garbage")
    assert dask.config.get("scheduler", None) == before
    rc, _, err = run(["sweep", spec, "--out", tmp_path / "s2", "--workers", "0", "--quiet"])
    assert rc == 0, err
    status = [json.loads(x)["status"] for x in (tmp_path / "s2" / "index.jsonl").read_text().splitlines()]
    assert status == ["ok"]


# ------------------------------------------------------------------------------------ creep
@pytest.mark.parametrize("command", [["creep"], ["thermometry", "--spin-law", "tables"]])
def test_creep_of_a_recording_that_names_no_bearing_is_refused(tmp_path, command):
    """`creep rec.csv --fs-Hz 12000 --speed-rpm 1797` looked for paper2021's lines (BPFO 91.38 Hz) in a record
    of an unnamed bearing: a guessed geometry, refused by diagnose, was used silently by creep."""
    rec = tmp_path / "rec.csv"
    rec.write_text("\n".join(f"{v:.6f}" for v in np.random.default_rng(0).standard_normal(30000)))
    refused([command[0], rec, "--fs-Hz", "12000", "--speed-rpm", "1797", *command[1:]], "campaign.creep",
            "names no bearing", "--bearing")


# --------------------------------------------------------------------------------- diagnose
def _noise_csv(tmp_path, sidecar=None, name="rec.csv", n=30000):
    rec = tmp_path / name
    rec.write_text("\n".join(f"{v:.6f}" for v in np.random.default_rng(1).standard_normal(n)))
    if sidecar is not None:
        (tmp_path / f"{name}.json").write_text(json.dumps(sidecar))
    return rec


@pytest.mark.parametrize("value", ["inf", "1e9", "5000"])
def test_diagnose_temperature_beyond_the_models_range_is_refused(tmp_path, value):
    """`diagnose ... --temperature-K inf` printed 'inf K', NaN spin and numpy warnings, exit 0."""
    rec = _noise_csv(tmp_path)
    refused(["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1797", "--bearing", "6205-2RS", "--temperature-K", value],
            "campaign.diagnose", "--temperature-K", "<= 3000")


def test_a_sidecar_temperature_that_is_no_temperature_is_refused_not_skipped(tmp_path):
    """A sidecar stating temperature_K = -5 was silently ignored (outer ring taken as fixed)."""
    from thermobearing.diagnosis.verdict import diagnose
    from thermobearing.errors import InputError
    from thermobearing.io.readers import read_signal

    rec = _noise_csv(tmp_path, {"fs_Hz": 12000, "speed_rpm": 1797, "bearing": "6205-2RS", "temperature_K": -5})
    refused(["diagnose", rec], "campaign.diagnose", "rec.csv.json", "temperature_K -5")
    with pytest.raises(InputError, match="temperature_K -5"):
        diagnose(read_signal(rec))
    rc, out, _ = run(["diagnose", rec, "--temperature-K", "300"])  # an explicit value settles it
    assert rc == 0 and "300 K (--temperature-K)" in out


def test_an_absurd_speed_gets_a_readable_message(tmp_path):
    """`diagnose ... --speed-rpm 1e-300` printed a 307-digit sample count."""
    rec = _noise_csv(tmp_path)
    err = refused(["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1e-300", "--bearing", "6205-2RS"],
                  "campaign.diagnose", "too short for the resolution", "e+")
    assert len(err) < 300


# ------------------------------------------------------------------------------ read it right
def test_values_near_the_float_limit_give_the_error_alone(tmp_path, capfd):
    """A CSV of +-1e308 printed numpy's 'overflow encountered in subtract' (2 lines) before the error."""
    rec = tmp_path / "big.csv"
    rec.write_text("\n".join("1e308" if i % 2 else "-1e308" for i in range(3000)))
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning would be an exception here
        refused(["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1797", "--bearing", "6205-2RS"],
                "campaign.read", "signal peak 1e+308")


@pytest.mark.parametrize("times, needle", [
    (lambda i: (i + 0.3 * (i % 2)) / 12000, "is not uniformly sampled"),
    (lambda i: -i / 12000, "does not increase"),
    (lambda i: 0.0, "does not increase"),
])
def test_a_time_column_that_gives_no_rate_is_named(tmp_path, times, needle):
    """A CSV with an irregular time column was refused with 'no sampling rate in the file'."""
    x = np.random.default_rng(2).standard_normal(3000)
    rec = tmp_path / "t.csv"
    rec.write_text("time,accel\n" + "\n".join(f"{times(i):.9g},{v:.6f}" for i, v in enumerate(x)))
    refused(["diagnose", rec, "--speed-rpm", "1797", "--bearing", "6205-2RS"], "campaign.read", "time column 'time'", needle)


def test_a_corrupt_stored_configuration_names_the_file(tmp_path):
    """A simulation file whose config_toml attribute is broken: 'error: <string>: not valid TOML'."""
    import xarray as xr
    n = 6000
    for name, cfg, needle in (("bad.nc", "garbage [[[", "not valid TOML"),
                              ("balls.nc", "[bearing]\nn_balls = 2\n", "n_balls = 2")):
        ds = xr.Dataset({"pedestal_acceleration": ("time", np.random.default_rng(0).standard_normal(n))},
                        coords={"time": ("time", np.arange(n) / 12000.0, {"units": "s"})},
                        attrs={"operating.speed_rpm": 1797.0, "config_toml": cfg})
        ds.to_netcdf(tmp_path / name, engine="h5netcdf")
        refused(["diagnose", tmp_path / name], "campaign.read", f"{name}: attribute config_toml", needle)


# ------------------------------------------------------------------------------ command line
@pytest.mark.parametrize("argv, needle", [
    (["frequencies", "--speed-rpm", "-inf"], "--speed-rpm '-inf'"),
    (["frequencies", "--speed-rpm", "1797", "--outer-rpm", "-nan"], "--outer-rpm '-nan'"),
    (["simulate", "--snr-dB", "-inf", "--out", "o.nc"], "--snr-dB -inf is not allowed"),
])
def test_negative_infinity_is_a_value_not_an_option(tmp_path, monkeypatch, argv, needle):
    """`--speed-rpm -inf` gave 'argument --speed-rpm: expected one argument' (argparse took it for an option)."""
    monkeypatch.chdir(tmp_path)
    refused(argv, "campaign.argv", needle)


def test_an_output_that_is_a_folder_is_not_offered_overwrite(tmp_path):
    """`--plot DIR` said 'already exists: pass --overwrite'; with --overwrite: 'is a directory'."""
    err = refused(["simulate", "--out", tmp_path, "--quiet"], "campaign.argv", "is a directory")
    assert "--overwrite" not in err


@pytest.mark.parametrize("argv, needle", [
    (["diagnose", ""], "the name is empty"),            # was ".: is not a regular file"
    (["calibrate", ""], "the name is empty"),           # was "'.' is a directory"
    (["simulate", "--config", "", "--out", "o.nc", "--quiet"], "the name is empty"),  # ran the preset, exit 0
    (["sweep", "spec.toml", "--out", "s", "--scheduler", ""], "--scheduler ''"),      # ran locally, exit 0
])
def test_an_empty_name_is_refused(tmp_path, monkeypatch, argv, needle):
    """An unset shell variable (`--config "$CFG"`) is a mistake, not a request for the default."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "spec.toml").write_text("[base]\nduration_s = 0.02\nsettle_time_s = 0\n[grid]\ntemperature_K = [300]\n")
    refused(argv, "campaign.argv", needle)
    assert not (tmp_path / "o.nc").exists() and not (tmp_path / "s").exists()


def test_a_demodulation_band_above_nyquist_is_refused(tmp_path):
    """`creep --band 0 1e9` ran, though the message for a bad band says high <= fs/2."""
    from thermobearing.analysis.envelope import analytic_band
    from thermobearing.errors import InputError

    with pytest.raises(InputError, match="fs_Hz/2 = 500 Hz"):
        analytic_band(np.ones(64), 1000.0, (0.0, 1e9))
    assert analytic_band(np.arange(64.0), 1000.0, (0.0, 500.0)).shape == (64,)


# ---------------------------------------------------------------------- one value per setting
TINY = ["--duration-s", "0.02", "--set", "settle_time_s=0", "--set", "record_rate_Hz=50000",
        "--output-rate-Hz", "2500", "--quiet"]


@pytest.mark.parametrize("extra, needles", [
    (["--temperature-K", "300", "--set", "operating.temperature_K=400"], ("300", "400", "same parameter")),
    (["--temperature-K", "300", "--set", "temperature_K=400"], ("--temperature-K", "same parameter")),
    (["--defect", "outer", "--set", "defect.location=inner"], ("'outer'", "'inner'")),
    (["--set", "defect.size_deg=1", "--set", "defect.size_deg=3"], ("given twice", "1", "3")),
])
def test_two_values_for_one_parameter_are_refused(tmp_path, extra, needles):
    """`simulate --temperature-K 300 --set operating.temperature_K=400` simulated 400 K, silently."""
    refused(["simulate", "--out", tmp_path / "o.nc", *TINY, *extra], "campaign.once", *needles)
    assert not (tmp_path / "o.nc").exists()


def test_two_values_for_one_parameter_in_the_api_are_refused():
    from thermobearing.model.params import ParameterError, preset, with_overrides

    with pytest.raises(ParameterError, match="same parameter operating.temperature_K"):
        with_overrides(preset(), {"temperature_K": 300}, **{"operating.temperature_K": 400})
    assert with_overrides(preset(), {"temperature_K": 350}, **{"operating.temperature_K": 350}).operating.temperature_K == 350


def test_a_diagnosis_setting_given_twice_is_refused(tmp_path):
    rec = _noise_csv(tmp_path)
    refused(["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1797", "--bearing", "6205-2RS",
             "--set", "threshold_dB=12", "--set", "threshold_dB=13"], "campaign.once", "given twice")


# ---------------------------------------------------------------------------------- bearings
@pytest.mark.parametrize("text, needle", [
    ('[bearing]\nname = "6205-2RS"\n', 'add base = "6205-2RS"'),
    ('[bearing]\nbase = "6205-2RS"\nname = "6205-2RS"\nn_balls = 10\n', "another name"),
    ('[bearing]\nname = "SKF 6205-2RS JEM"\n', "catalogue's 6205-2RS"),
])
def test_a_bearing_file_may_not_borrow_a_catalogue_name_for_another_geometry(tmp_path, text, needle):
    """`[bearing] name = "6205-2RS"` alone was the paper's geometry reported as 'bearing 6205-2RS'."""
    b = tmp_path / "b.toml"
    b.write_text(text)
    refused(["frequencies", "--bearing", b, "--speed-rpm", "1797"], "campaign.bearing", "b.toml", needle)


def test_a_bearing_file_with_a_catalogue_name_and_its_geometry_is_fine(tmp_path):
    from thermobearing.model.catalogue import BEARINGS, get_bearing

    b = tmp_path / "b.toml"
    b.write_text('[bearing]\nbase = "6205-2RS"\nname = "6205-2RS"\n')
    got = get_bearing(b)
    assert got.name == "6205-2RS" and got.n_balls == BEARINGS["6205-2RS"].n_balls == 9
    b.write_text('[bearing]\nname = "my rig"\nn_balls = 9\n')
    assert get_bearing(b).n_balls == 9


# ---------------------------------------------------------------------------------- examples
def test_the_simulate_then_diagnose_example_of_the_help_works(tmp_path, monkeypatch):
    """`thermobearing simulate --help` showed `simulate --defect outer --temperature-K 600 --out
    outer600.nc` then `diagnose outer600.nc`, which was refused: 2500 Hz (the default output
    rate) is too low for the SES the diagnosis needs."""
    import shlex

    from thermobearing.cli import simulate as sim_cli

    lines = [ln.split("#")[0].split() for ln in sim_cli.EXAMPLES.splitlines()[1:]]
    first = next(ln for ln in lines if ln[:2] == ["thermobearing", "simulate"] and "--plot" in ln)
    argv = first[1:first.index("--plot")] + ["--duration-s", "0.5", "--set", "settle_time_s=0.05", "--quiet"]
    then = next(ln for ln in lines if ln[:2] == ["thermobearing", "diagnose"])
    monkeypatch.chdir(tmp_path)
    rc, _, err = run(argv)
    assert rc == 0, (shlex.join(argv), err)
    rc, out, err = run(then[1:])
    assert rc == 0, err  # a verdict (at 600 K the ring rattles: 'not diagnosable', with its reason), not a refusal
    assert out.startswith(f"{then[2]}: ") and "bearing paper2021 (the simulation's configuration)" in out, out


# -------------------------------------------------------------------------------- thermometry
def test_a_law_file_that_is_a_fifo_is_refused_without_blocking(tmp_path):
    """`thermometry rec --spin-law law.toml` with law.toml a FIFO blocked for ever (Path.read_text)."""
    import os
    import time

    from test_fuzz_hostile import unblocker

    fifo = tmp_path / "law.toml"
    os.mkfifo(fifo)
    rec = _noise_csv(tmp_path)
    t0 = time.monotonic()
    with unblocker(fifo) as fired:
        refused(["thermometry", rec, "--fs-Hz", "12000", "--speed-rpm", "1797", "--spin-law", fifo], "campaign.law",
                "not a regular file")
    assert not fired[0] and time.monotonic() - t0 < 5


@pytest.mark.parametrize("text, needle", [
    ('[bearing]\nname = "x"\n', "has no [spin_law] table"),      # was "is not readable: KeyError: 'law'"
    ('[spin_law]\ncoefficient = "big"\nstd = 0.1\n', "coefficient = 'big'"),
    ("[law\n", "not valid TOML"),
])
def test_law_files_that_hold_no_law_say_so(tmp_path, text, needle):
    law = tmp_path / "law.toml"
    law.write_text(text)
    rec = _noise_csv(tmp_path)
    refused(["thermometry", rec, "--fs-Hz", "12000", "--speed-rpm", "1797", "--spin-law", law], "campaign.law", needle)


def test_a_bad_thermometry_config_is_refused_before_the_record_is_processed(tmp_path, monkeypatch):
    """`thermometry rec --spin-law tables --config missing.toml` estimated the creep (seconds) first."""
    import thermobearing.cli.creep as creep_cli

    def no_measure(*a, **k):
        raise AssertionError("the record was processed before --config was checked")
    monkeypatch.setattr(creep_cli, "measure", no_measure)
    import thermobearing.cli.thermometry as th_cli
    monkeypatch.setattr(th_cli, "measure", no_measure)
    refused(["thermometry", tmp_path / "rec.csv", "--spin-law", "tables", "--config", tmp_path / "missing.toml"],
            "campaign.law", "does not exist")


def test_a_simulation_may_not_be_named_like_another_format(tmp_path):
    """`simulate --out run.csv` wrote NetCDF into run.csv; `diagnose run.csv` then failed to read it as text."""
    refused(["simulate", "--out", tmp_path / "run.csv", *TINY], "campaign.names", "run.csv", "name it .nc")
    assert not (tmp_path / "run.csv").exists()


# ---------------------------------------------------------------------------------- reproduce
@pytest.mark.parametrize("extra, needle", [
    (["--spin-law", "tables", "tables"], "each at most once"),        # TypeError traceback after ~30 s
    (["--duration-s", "1e9"], "--duration-s 1000000000.0 is not allowed"),         # '180 reproduction run(s) failed'
    (["--spin-mode", "dynamic", "--spin-law", "tables"], "--spin-mode dynamic"),  # the law silently unused
])
def test_reproduce_refuses_before_it_runs(tmp_path, extra, needle):
    refused(["reproduce", "--out", tmp_path / "rep", "--quiet", *extra], "campaign.reproduce", needle)
    assert not (tmp_path / "rep").exists()


def test_dataset_folder_is_checked_like_the_sweeps(tmp_path, monkeypatch):
    """`dataset spec --out ""` said "'/current/folder' exists and is not a sweep store"."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "spec.toml").write_text("[base]\nduration_s = 0.02\nsettle_time_s = 0\n[grid]\ntemperature_K = [300]\n")
    refused(["dataset", "spec.toml", "--out", ""], "campaign.dataset", "give a folder name")
    refused(["dataset", "spec.toml", "--out", "spec.toml"], "campaign.dataset", "not a folder")


@pytest.mark.parametrize("extra, needle", [
    (["--temperature-K", "600", "--outer-rpm", "5"], "not allowed together"),  # 600 K printed, not used
    (["--housing-material", "steel"], "without --temperature-K"),             # silently unused
])
def test_frequencies_refuses_inputs_it_would_not_use(extra, needle):
    refused(["frequencies", "--speed-rpm", "1797", *extra], "campaign.frequencies", needle)


def test_a_nan_cell_in_a_csv_is_said_to_be_one(tmp_path):
    """A CSV cell 'nan' was reported as 'row 1 has 0 of 1 values' (a missing cell)."""
    rec = tmp_path / "n.csv"
    rec.write_text("nan\n" + "\n".join(f"{v:.5f}" for v in np.random.default_rng(0).standard_normal(2000)))
    refused(["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1797", "--bearing", "6205"], "campaign.read", "NaN")


def test_a_demodulation_band_too_narrow_for_the_fault_lines_is_refused():
    """`creep outer300.nc --band 0 1` reported 'creeping, +17.7 rpm' from the rounding noise of an
    envelope that holds nothing above 1 Hz."""
    from thermobearing.diagnosis.creep import estimate_creep
    from thermobearing.errors import InputError
    from thermobearing.model.catalogue import get_bearing

    x = np.random.default_rng(0).standard_normal(10000)
    with pytest.raises(InputError, match="at least .* Hz wide"):
        estimate_creep(x, 10000.0, bearing=get_bearing("paper2021"), speed_rpm=2400.0, speed_rpm_source="tachometer",
                       band_Hz=(0.0, 1.0))


def test_an_mfpt_file_without_its_rate_fields_says_which(tmp_path):
    """An MFPT struct without 'sr' was refused with 'sampling rate fs_Hz = nan', without 'rate' with
    'rpm = nan'; a .mat without a rate was told to add a JSON sidecar, which only text files read."""
    import scipy.io

    gs = np.random.default_rng(0).standard_normal(5000)
    scipy.io.savemat(tmp_path / "nosr.mat", {"bearing": {"gs": gs, "rate": 25.0, "load": 0.0}})
    scipy.io.savemat(tmp_path / "norate.mat", {"bearing": {"gs": gs, "sr": 48828.0, "load": 0.0}})
    scipy.io.savemat(tmp_path / "plain.mat", {"acc": gs})
    refused(["diagnose", tmp_path / "nosr.mat"], "campaign.read", "no numeric field 'sr'", "--fs-Hz")
    refused(["diagnose", tmp_path / "norate.mat"], "campaign.read", "no shaft speed: pass --speed-rpm")
    err = refused(["diagnose", tmp_path / "plain.mat", "--speed-rpm", "1500", "--bearing", "MFPT"], "campaign.read",
                  "no sampling rate")
    assert "sidecar" not in err


@pytest.mark.parametrize("option", ["--from", "--cache", "--url"])
def test_data_fetch_refuses_an_empty_folder_or_url(tmp_path, monkeypatch, option):
    """`data fetch cwru/130.mat --from ""` copied from the current folder (Path("") is ".")."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("THERMOBEARING_CACHE", str(tmp_path / "cache"))
    refused(["data", "fetch", "cwru/130.mat", option, ""], "campaign.data", f"{option} ''")
    assert not (tmp_path / "cache").exists()


def test_calibrate_writes_no_law_file_that_thermometry_refuses(tmp_path):
    """Frequencies falling with temperature fit c_s = -6.0; --spin-law-out wrote it (exit 0) and
    `thermometry --spin-law` then refused the file (coefficient > 0)."""
    spec = tmp_path / "spec.toml"
    spec.write_text(CALIBRATE_SPEC.replace("197.80", "200.60").replace("200.40", "197.80"))
    refused(["calibrate", spec, "--spin-law-out", tmp_path / "law.toml"], "campaign.calibrate", "c_s = -", "c_s > 0")
    assert not (tmp_path / "law.toml").exists()
    rc, out, _ = run(["calibrate", spec])  # the fit itself is still reported
    assert rc == 0 and "c_s = -" in out


# ------------------------------------------------------------------------- diagnosis itself
def test_one_ses_line_is_never_two_harmonics_of_a_comb():
    """White noise, 20000 samples at 48 kHz (2.4 Hz bins), 6205-2RS at 1797 rpm: the cage comb
    (FTF 11.9 Hz, windows min_bins wide) found the same 4.8 Hz bin as 1x, 2x and 3x and the
    record was diagnosed 'ball' (fault) with a slip of 87 %."""
    from thermobearing.diagnosis.verdict import diagnose

    x = np.random.default_rng(0).standard_normal(20000)
    d = diagnose(x, 48000.0, bearing="6205-2RS", speed_rpm=1797)
    assert d.verdict == "healthy", d.reason
    for m in d.methods.values():
        for ev in (*m.evidence.values(), m.cage):
            found = [ln.found_Hz for ln in ev.lines if ln.kind == "harmonic" and ln.significant]
            assert len(found) == len(set(found)), (ev.fault, found)


def test_the_text_report_of_a_ratio_without_an_outer_ring_spin(tmp_path, monkeypatch):
    """A ball named on its cage comb has a ratio (the cage's slip) but no outer-ring spin (None):
    the text report raised TypeError (a traceback) formatting None."""
    import dataclasses

    import thermobearing.diagnosis.verdict as verdict

    real = verdict.diagnose

    def cage_named(*a, **k):
        return dataclasses.replace(real(*a, **k), ratio=0.99, apparent_slip=0.01, apparent_outer_rpm=None)
    monkeypatch.setattr(verdict, "diagnose", cage_named)
    rec = _noise_csv(tmp_path)
    rc, out, err = run(["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1797", "--bearing", "6205-2RS"])
    assert rc == 0, err
    assert "apparent slip 1.00 %" in out and "outer-ring spin" not in out


@pytest.mark.parametrize("fs, n, bearing, rpm, seed", [
    (48000.0, 28599, "6204", 1334.1, 50755713),        # was ball: '1x at 3.4 Hz, 3x at 8.5 Hz' (FTF 8.9 Hz)
    (25600.0, 9092, "6203-2RS", 2335.3, 421348436),    # was ball: '1x at 11.4 Hz, 3x at 31.3 Hz'
    (20000.0, 14942, "MFPT", 1087.7, 1014712489),      # was ball: '1x at 5.5 Hz, 2x at 9.6 Hz'
    (25600.0, 14004, "MFPT", 1501.0, 883107850),       # was ball: '1x at 9.3 Hz, 2x at 14.8 Hz'
])
def test_white_noise_is_no_comb_whose_lines_drift_from_their_harmonics(fs, n, bearing, rpm, seed):
    """Harmonics found up to 60 % from k x FTF (windows min_bins wide around a fundamental of a
    few bins, the located ratio drifting with them) made cage combs, hence ball faults, of white
    noise: each harmonic must lie within the tolerance of k x f, give or take its bin."""
    from thermobearing.diagnosis.verdict import diagnose

    d = diagnose(np.random.default_rng(seed).standard_normal(n), fs, bearing=bearing, speed_rpm=rpm)
    assert d.verdict not in ("inner", "outer", "ball"), d.reason
    df = d.methods["raw"].f_Hz[1] - d.methods["raw"].f_Hz[0]
    for m in d.methods.values():
        for ev in (*m.evidence.values(), m.cage):
            for ln in ev.lines:
                if ln.kind == "harmonic" and ln.significant:
                    f_k = ln.order * ev.fundamental_Hz
                    assert abs(ln.found_Hz - f_k) <= (ev.tolerance + 0.005) * f_k + df, (ev.fault, ln)


@pytest.mark.parametrize("sidecar, needle", [
    ({"fs_hz": 12000, "speed_rpm": 1797, "bearing": "6205"}, "did you mean 'fs_Hz'"),     # 'no sampling rate'
    ({"fs_Hz": 12000, "speed_rpm": 1797, "bearng": "6205"}, "did you mean 'bearing'"),    # 'names no bearing'
    ({"fs_Hz": 12000, "speed_rpm": 1797, "bearing": ["6205"]}, "bearing = ['6205']"),     # 'names no bearing'
    ({"fs_Hz": 12000, "speed_rpm": 1797, "bearing": "6205", "unit": {"a": 1}}, "unit = {'a': 1}"),
])
def test_sidecar_typos_and_wrong_types_are_refused(tmp_path, sidecar, needle):
    rec = _noise_csv(tmp_path, sidecar)
    refused(["diagnose", rec], "campaign.sidecar", "rec.csv.json", needle)


def test_sidecar_metadata_keys_are_kept(tmp_path):
    from thermobearing.io.readers import read_signal

    rec = _noise_csv(tmp_path, {"fs_Hz": 12000, "speed_rpm": 1797, "bearing": "6205", "load_N": 5, "fault": "inner"})
    s = read_signal(rec)
    assert s.metadata["load_N"] == 5 and s.metadata["fault"] == "inner"


def test_a_parameters_spec_with_a_misspelt_key_is_refused(tmp_path):
    """`generation = 10` (for generations) was ignored: the calibration ran the default 2."""
    from pathlib import Path as _P
    text = (_P(__file__).resolve().parents[1] / "examples" / "calibrate_tables34.toml").read_text()
    spec = tmp_path / "cal.toml"
    spec.write_text(text.replace("generations = 2", "generation = 10", 1))
    refused(["calibrate", spec, "--out", tmp_path / "cal"], "campaign.calibrate", "did you mean 'generations'")
    spec.write_text(text.replace('scale = "log"}', 'scale = "log", step = 2}', 1))
    refused(["calibrate", spec, "--out", tmp_path / "cal"], "campaign.calibrate", "unknown key 'step'")
    assert not (tmp_path / "cal").exists()


def test_a_european_csv_is_read_with_its_decimal_commas(tmp_path):
    """'0,12573;0,25146' rows were refused with "column '12573;0' is not numeric"."""
    from thermobearing.io.readers import read_signal

    x = np.random.default_rng(0).standard_normal(3000)
    rec = tmp_path / "eu.csv"
    rec.write_text("time;accel\n" + "\n".join(f"{i / 8000:.9f};{v:.5f}".replace(".", ",") for i, v in enumerate(x)))
    s = read_signal(rec)
    assert s.fs_Hz == pytest.approx(8000, rel=1e-6) and s.channel == "accel"
    np.testing.assert_allclose(s.samples, np.round(x, 5))
    plain = tmp_path / "plain.csv"  # a comma-separated file is still one
    plain.write_text("\n".join(f"{v:.5f},{2 * v:.5f}" for v in x))
    assert read_signal(plain, fs_Hz=1000, channel="ch2").samples[1] == float(f"{2 * x[1]:.5f}")


def test_rows_of_different_lengths_are_said_to_be(tmp_path):
    """A one-value first row then 'a,b' rows: "column 'ch1' is not numeric (row 2: 'a,b')"."""
    rec = tmp_path / "r.csv"
    rec.write_text("0.5\n" + "\n".join(f"{v:.4f},{v:.4f}" for v in np.random.default_rng(0).standard_normal(500)))
    refused(["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1797", "--bearing", "6205"], "campaign.read",
            "Expected 1 fields in line 2, saw 2")


# ------------------------------------------------------------------------- release campaign
def test_a_shaft_speed_no_recording_could_carry_is_refused_naming_the_option(tmp_path):
    """`diagnose rec.csv --speed-rpm 1e7` (or inf) said 'rec.csv: rpm = 10000000.0 is not allowed':
    the old spelling, and the file blamed for a value typed on the command line."""
    rec = _noise_csv(tmp_path)
    base = [rec, "--fs-Hz", "12000", "--bearing", "6205-2RS"]
    for value in ("1e7", "inf"):
        err = refused(["diagnose", *base, "--speed-rpm", value], "campaign.speed", "--speed-rpm", "<= 1e+06 rpm")
        assert "rpm =" not in err and "rec.csv" not in err
        refused(["creep", *base, "--speed-rpm", value], "campaign.speed", "--speed-rpm", "finite")
    # the old spelling: its notice, then the same refusal
    rc, _, err = run(["diagnose", *base, "--rpm", "1e7"])
    assert rc == 2 and err.splitlines() == ["warning: --rpm is deprecated: use --speed-rpm",
                                            "error: --speed-rpm 10000000.0 is not allowed: a finite shaft speed > 0 "
                                            "and <= 1e+06 rpm"]


def test_a_speed_uncertainty_without_a_speed_is_refused(tmp_path):
    """`creep 130.mat --speed-rpm-std 1`: the speed came from the record's 1x line, with its own
    uncertainty, and the 1 rpm given was dropped silently (same output as without it)."""
    rec = _noise_csv(tmp_path)
    for command in (["creep"], ["thermometry", "--spin-law", "tables"]):
        refused([command[0], rec, "--fs-Hz", "12000", "--bearing", "paper2021", "--speed-rpm-std", "1", *command[1:]],
                "campaign.creep", "--speed-rpm-std 1.0", "without --speed-rpm")


def _creep_mat(path, fs=12000.0, fr=40.0, fo=-1.0, duration_s=3.0):
    """A CWRU-layout .mat of fan-end record 302 holding outer-race bursts of the paper's bearing at
    m_O (f_r - f_o), the ring creeping at 60 rpm (tests/test_spellings._creep_record)."""
    import scipy.io

    from test_spellings import _creep_record

    x = _creep_record(duration_s, 0, fs, fr, fo)[:, None]
    rng = np.random.default_rng(1)
    scipy.io.savemat(path, {"X302_DE_time": rng.standard_normal((x.size, 1)), "X302_FE_time": x,
                            "X302_BA_time": rng.standard_normal((x.size, 1)), "X302RPM": 60 * fr})


def test_creep_and_thermometry_name_the_channel_they_read(tmp_path):
    """`creep 294.mat` chose the FE channel of a fan-end record without saying so (diagnose says which
    channel and why), its JSON had no channel_source, thermometry's JSON no channel at all; and a
    record without sideband estimate printed its fault-line estimate twice, the second time as if
    it were the combination."""
    rec = tmp_path / "rec.mat"
    _creep_mat(rec)
    argv = [rec, "--bearing", "paper2021", "--speed-rpm", "2400", "--slip", "0", "--band", "0", "6000"]
    rc, out, err = run(["creep", *argv])
    assert rc == 0, err
    assert ("channel X302_FE_time (the faulted bearing's: CWRU fan-end fault record 302; also in the file: "
            "X302_BA_time, X302_DE_time)") in out
    lines = [ln.strip() for ln in out.splitlines()]
    ratio = next(ln for ln in lines if ln.startswith("fault-line ratio:"))
    assert float(ratio.split()[2]) == pytest.approx(-60.0, abs=1.0)  # the creep put into the record
    assert sum(ln.startswith("fault-line ratio:") for ln in lines) == 1
    assert any(ln.startswith("combined: ") for ln in lines)
    rc, out, err = run(["creep", *argv, "--json"])
    d = json.loads(out)
    assert (d["channel"], d["channel_source"]) == ("X302_FE_time", "the faulted bearing's: CWRU fan-end fault record 302")
    rc, out, err = run(["thermometry", *argv, "--spin-law", "tables", "--json"])
    assert rc == 0, err
    d = json.loads(out)
    assert (d["channel"], d["channel_source"]) == ("X302_FE_time", "the faulted bearing's: CWRU fan-end fault record 302")
    rc, out, err = run(["creep", *argv, "--channel", "FE"])
    assert "channel X302_FE_time;" in out  # chosen by the user: no reason to give


@pytest.mark.parametrize("mode", ["fixed", "dynamic"])
def test_a_simulation_that_followed_no_spin_law_is_diagnosed_with_its_own_spin(tmp_path, monkeypatch, mode):
    """`simulate --spin-mode fixed --temperature-K 600` then `diagnose`: the search used the rolling law's
    -12.4 rpm ('the outer ring turns at -12.4 rpm, once every 4.84 s') for a ring the run held fixed
    (mean omega_o = 0.00 rpm), and put the outer comb at 0.994 x its kinematic value (main's 7ee967d
    fixed it for both modes, 'as simulated'; this is the command-line check of it)."""
    import xarray as xr

    from thermobearing import diagnose, read_signal

    monkeypatch.chdir(tmp_path)
    rc, _, err = run(["simulate", "--defect", "outer", "--temperature-K", "600", "--spin-mode", mode,
                      "--output-rate-Hz", "10000", "--duration-s", "0.5", "--set", "settle_time_s=0.05",
                      "--out", "run.nc", "--quiet"])
    assert rc == 0, err
    with xr.open_dataset("run.nc") as ds:
        own = float(ds.attrs["mean_omega_o_rpm"])
    assert own == 0.0 if mode == "fixed" else abs(own) < 5.0  # the rolling law: -12.41 rpm at 600 K
    rc, out, err = run(["diagnose", "run.nc", "--json"])
    assert rc == 0, err
    d = json.loads(out)
    assert d["spin_law"]["outer_rpm"] == pytest.approx(own)
    assert d["spin_law"]["name"] == "as simulated"
    assert d["frequencies"]["outer_Hz"] == pytest.approx(own / 60)
    assert "-12.4 rpm" not in d["reason"]
    assert diagnose(read_signal("run.nc")).frequencies["outer_Hz"] == pytest.approx(own / 60)  # the API agrees
    # a law asked for by name is that law
    rc, out, err = run(["diagnose", "run.nc", "--spin-law", "rolling", "--json"])
    assert json.loads(out)["spin_law"]["outer_rpm"] == pytest.approx(-12.41, abs=0.01)


def test_reproduce_names_its_option_in_a_bad_spin_law():
    """`reproduce --spin-law bogus` said "spin law 'bogus' is not allowed" (every other command: --spin-law)."""
    refused(["reproduce", "--spin-law", "bogus", "--out", "never"], "campaign.reproduce", "--spin-law 'bogus'")
    err = refused(["reproduce", "--duration-s", "0.4", "--out", "never"], "campaign.reproduce", "longer than 0.4 s")
    assert "at least" not in err  # 0.4 s does exceed 0.2 s by 0.2 s: the old message contradicted the refusal


def test_the_base_plate_channel_is_not_called_the_fan_end_channel(tmp_path):
    """`diagnose 317.mat --channel BA` said 'bearing SKF 6203-2RS JEM (CWRU fan-end channel)' for the
    base-plate accelerometer."""
    import scipy.io

    from thermobearing import read_signal
    from thermobearing.model.catalogue import BEARINGS, recording_bearing

    x = np.random.default_rng(0).standard_normal((4000, 1))
    for rec, bearing in ((302, "6203-2RS"), (105, "6205-2RS")):
        p = tmp_path / f"{rec}.mat"
        scipy.io.savemat(p, {f"X{rec}_DE_time": x, f"X{rec}_FE_time": x, f"X{rec}_BA_time": x, f"X{rec}RPM": 1797})
        b, why = recording_bearing(read_signal(p, channel="BA").metadata, f"X{rec}_BA_time")
        assert b == BEARINGS[bearing] and why.startswith("CWRU base-plate channel, ")
        assert recording_bearing(read_signal(p).metadata, "")[1] == ("CWRU fan-end channel" if rec == 302
                                                                     else "CWRU drive-end channel")


@pytest.mark.parametrize("flag", ["--confidence-level", "--level"])
def test_a_bad_creep_confidence_level_is_named_by_its_option(tmp_path, flag):
    """`creep rec --level 1.5` said 'confidence_level = 1.5 is not allowed' (calibrate: '--confidence-level 1.5')."""
    rec = _noise_csv(tmp_path)
    rc, _, err = run(["creep", rec, "--fs-Hz", "12000", "--bearing", "paper2021", flag, "1.5"])
    assert rc == 2 and err.splitlines()[-1] == ("error: --confidence-level 1.5 is not allowed: a confidence level "
                                                "between 0 and 1")


def test_a_sidecar_key_built_on_a_read_key_is_no_typo_of_it(tmp_path):
    """A sidecar with "speed_rpm_std": 2 was refused with "did you mean 'speed_rpm'?" (the key it
    holds beside speed_rpm); a key of one's own is metadata, a near-miss is still a typo."""
    from thermobearing import read_signal

    rec = _noise_csv(tmp_path, {"fs_Hz": 12000, "speed_rpm": 1797, "speed_rpm_std": 2, "bearing": "6205-2RS"})
    s = read_signal(rec)
    assert s.speed_rpm == 1797.0 and s.metadata["speed_rpm_std"] == 2
    rec = _noise_csv(tmp_path, {"fs_Hz": 12000, "speed_rmp": 1797, "bearing": "6205-2RS"})
    refused(["diagnose", rec], "campaign.sidecar", "'speed_rmp'", "did you mean 'speed_rpm'")


def test_a_fan_end_file_name_does_not_overrule_the_record_it_holds(tmp_path, capsys):
    """`diagnose 12k_Fan_End_OR007_130.mat` (drive-end fault record 130 under a fan-end name) opened on
    FE, the undamaged 6203-2RS: the contents, which name the record, must decide."""
    import scipy.io

    from thermobearing import read_signal
    from thermobearing.model.catalogue import BEARINGS, recording_bearing

    x = np.random.default_rng(0).standard_normal((4000, 1))
    p = tmp_path / "12k_Fan_End_OR007_130.mat"
    scipy.io.savemat(p, {"X130_DE_time": x, "X130_FE_time": 2 * x, "X130_BA_time": 3 * x, "X130RPM": 1797})
    s = read_signal(p)
    assert s.channel == "X130_DE_time" and recording_bearing(s.metadata, s.channel)[0] == BEARINGS["6205-2RS"]
    assert "record 130 is none, whatever 'fan end' in the file name says" in s.metadata["channel_source"]
    # a fan-end fault record under that name: FE, as its contents say
    q = tmp_path / "12k_Fan_End_IR007_0_278.mat"
    scipy.io.savemat(q, {"X278_DE_time": x, "X278_FE_time": 2 * x, "X278_BA_time": 3 * x, "X278RPM": 1797})
    assert read_signal(q).channel == "X278_FE_time"


def test_a_calibration_record_that_cannot_be_read_names_its_point_and_key(tmp_path):
    """A spin-law spec of recordings said 'pass --bearing' and 'pass --speed-rpm', options calibrate
    does not have (a [[point]] gives bearing / speed_rpm keys), without saying which point."""
    rec = _noise_csv(tmp_path, {"fs_Hz": 12000})
    spec = tmp_path / "cal.toml"
    points = "".join(f'[[point]]\nrecord = "{rec.name}"\ntemperature_K = {t}\n{{extra}}\n' for t in (300, 400))
    spec.write_text('[calibrate]\nkind = "spin-law"\n' + points.format(extra=""))
    err = refused(["calibrate", spec], "campaign.calibrate", "point 1", "give the point a bearing key")
    assert "--bearing" not in err
    spec.write_text('[calibrate]\nkind = "spin-law"\n' + points.format(extra='bearing = "paper2021"'))
    err = refused(["calibrate", spec], "campaign.calibrate", "point 1", "give the point a speed_rpm key")
    assert "--speed-rpm" not in err


def test_calibrate_options_the_fit_would_ignore_are_refused(tmp_path):
    """`calibrate table5 --workers 2` and `calibrate params.toml --out d --confidence-level 0.95` ran,
    the option silently unused (a spin-law fit runs no simulations; a parameter fit states no interval)."""
    spec = tmp_path / "spec.toml"
    spec.write_text(CALIBRATE_SPEC)
    refused(["calibrate", spec, "--workers", "2"], "campaign.calibrate", "--workers 2", 'kind = "spin-law"')
    refused(["calibrate", "table5", "--scheduler", "tcp://127.0.0.1:1"], "campaign.calibrate", "--scheduler")
    params = tmp_path / "params.toml"
    params.write_text('[calibrate]\nkind = "parameters"\ngenerations = 1\npopsize = 2\n[base]\nduration_s = 0.5\n'
                      '[parameters]\n"model.traction_coefficient" = {range = [1e-4, 0.05], scale = "log"}\n')
    refused(["calibrate", params, "--out", tmp_path / "cal", "--confidence-level", "0.95"], "campaign.calibrate",
            "--confidence-level 0.95", 'kind = "parameters"')
    assert not (tmp_path / "cal").exists()


# ------------------------------------------------------------------ the option, not the keyword
@pytest.mark.parametrize("cmd, option, said, allowed", [
    ("creep", ["--slip", "2"], "--slip 2.0 is not allowed", "0 <= slip < 0.2"),          # was "slip = 2.0"
    ("creep", ["--slip", "nan"], "--slip nan is not allowed", "a fraction"),
    ("creep", ["--tolerance-rpm", "-1"], "--tolerance-rpm -1.0 is not allowed", "> 0"),  # was "tolerance_rpm ="
    ("creep", ["--band", "5", "1"], "--band 5.0 1.0 is not allowed", "low < high"),      # was "band_Hz = (5.0, 1.0)"
    ("thermometry", ["--slip", "0.5"], "--slip 0.5 is not allowed", "0 <= slip < 0.2"),
    ("thermometry", ["--band", "0", "1e9"], "--band 0.0 1000000000.0 is not allowed", "fs_Hz/2 = 6000 Hz"),
    ("creep", ["--fs-Hz", "0.5"], "--fs-Hz 0.5 is not allowed", ">= 1 and <= 1e+08 Hz"),  # was "rec.csv: ... fs_Hz ="
    ("diagnose", ["--fs-Hz", "1e12"], "--fs-Hz 1000000000000.0 is not allowed", ">= 1 and <= 1e+08 Hz"),
    ("diagnose", ["--sensitivity", "0"], "--sensitivity 0.0 is not allowed", "non-zero"),  # was "sensitivity ="
    ("diagnose", ["--resolution-Hz", "-1"], "--resolution-Hz -1.0 is not allowed", "> 0 Hz"),
])
def test_cli_errors_name_the_option_typed(tmp_path, cmd, option, said, allowed):
    rec = _noise_csv(tmp_path)
    base = {"creep": ["creep", rec, "--fs-Hz", "12000", "--bearing", "6205-2RS", "--speed-rpm", "1797"],
            "thermometry": ["thermometry", rec, "--fs-Hz", "12000", "--bearing", "paper2021", "--speed-rpm", "2400",
                            "--spin-law", "tables"],
            "diagnose": ["diagnose", rec, "--fs-Hz", "12000", "--bearing", "6205-2RS", "--speed-rpm", "1797"]}[cmd]
    flag = option[0]
    if flag in base:
        i = base.index(flag)
        del base[i:i + 2]
    err = refused(base + option, f"campaign.{cmd}", said, allowed)
    assert err.startswith(f"error: {flag} "), err


@pytest.mark.parametrize("option, said", [
    (["--load-N", "0"], "--load-N 0.0 is not allowed: >= 0.001"),           # was "operating.load_N = 0.0"
    (["--noise-seed", "-1"], "--noise-seed -1 is not allowed: >= 0"),       # was "sensor.noise_seed = -1"
    (["--temperature-K", "nan"], "--temperature-K nan is not allowed: > 0 and <= 3000"),
    (["--set", "operating.load_N=0"], "operating.load_N = 0 is not allowed"),  # --set names the key: left so
])
def test_simulate_errors_name_the_option_typed(tmp_path, option, said):
    refused(["simulate", "--out", tmp_path / "x.nc", *option], "campaign.simulate", said)
    assert not (tmp_path / "x.nc").exists()


def test_the_python_api_still_names_its_keywords():
    from thermobearing.diagnosis.creep import estimate_creep
    from thermobearing.errors import InputError
    from thermobearing.model.catalogue import get_bearing

    with pytest.raises(InputError, match=r"^slip = 2 is not allowed: a fraction, 0 <= slip < 0.2$"):
        estimate_creep(np.zeros(60000), 12000.0, bearing=get_bearing("6205-2RS"), speed_rpm=1797.0, slip=2)


def test_simulate_too_short_for_its_settling_time_names_both(tmp_path):
    """`simulate --duration-s 0.02` said only 'numerics.settle_time_s = 0.2 is not allowed'."""
    err = refused(["simulate", "--out", tmp_path / "x.nc", "--duration-s", "0.02"], "campaign.simulate",
                  "--duration-s 0.02 is not allowed with numerics.settle_time_s = 0.2 (preset paper2021)",
                  "give --duration-s more than 0.2", "--set numerics.settle_time_s=")
    err = refused(["simulate", "--out", tmp_path / "x.nc", "--set", "numerics.settle_time_s=2"], "campaign.simulate",
                  "--set numerics.settle_time_s=2 is not allowed with numerics.duration_s = 1 (preset paper2021)",
                  "give --duration-s more than 2")
    cfg = tmp_path / "run.toml"
    cfg.write_text("[numerics]\nduration_s = 0.5\n")
    refused(["simulate", "--out", tmp_path / "x.nc", "--config", cfg, "--set", "numerics.settle_time_s=0.6"],
            "campaign.simulate", f"--set numerics.settle_time_s=0.6 is not allowed with numerics.duration_s = 0.5 "
            f"(--config {cfg})")
    assert not (tmp_path / "x.nc").exists()


def test_diagnose_too_short_says_which_resolution(tmp_path):
    """`diagnose ... --speed-rpm 0.5` said 'too short for the resolution asked' with none asked."""
    rec = _noise_csv(tmp_path)
    base = ["diagnose", rec, "--fs-Hz", "12000", "--bearing", "6205-2RS"]
    err = refused(base + ["--speed-rpm", "0.5"], "campaign.diagnose",
                  "too short for the resolution the sidebands at 0.5 rpm need", "resolution_factor 4")
    assert "asked" not in err
    # the FTF of the 6205 at 0.5 rpm: 0.3983 x 0.5/60 Hz; a quarter of it is the resolution needed
    assert "0.00083 Hz" in err and "0.00332 Hz" in err
    refused(base + ["--speed-rpm", "1797", "--resolution-Hz", "0.01"], "campaign.diagnose",
            "too short for the resolution asked, 0.01 Hz", "1200000 samples (100 s)")


def test_calibrate_prints_the_plot_it_writes(tmp_path):
    """`calibrate table5 --plot F` wrote F without a `plot:` line (diagnose prints one)."""
    fig = tmp_path / "t5.png"
    rc, out, err = run(["calibrate", "table5", "--plot", fig, "--spin-law-out", tmp_path / "t5.toml"])
    assert rc == 0 and err == "" and fig.stat().st_size > 0
    assert out.splitlines()[-2:] == [f"law: {tmp_path / 't5.toml'}", f"plot: {fig}"]
