"""The Python API as a notebook user meets it: bad arguments give one InputError that names the
keyword and its value (never a numpy/scipy traceback or a silent NaN), numpy numbers are numbers,
and every result type has ``.plot()`` (a Figure) and a file round trip that gives an equal object."""
from __future__ import annotations

import warnings

import numpy as np
import pytest
from matplotlib.figure import Figure

import thermobearing as tb
from thermobearing.errors import InputError, OutputExistsError

from test_creep import BEARING, impact_train
from test_diagnosis import impulse_train

RNG = np.random.default_rng(0)
X = RNG.standard_normal(4096)


# --- scipy.signal-style functions ----------------------------------------------------------------

@pytest.mark.parametrize("call, match", [
    (lambda: tb.amplitude_spectrum(np.r_[X[:100], np.nan], 1000.0), "1 NaN or inf"),  # was a NaN spectrum
    (lambda: tb.amplitude_spectrum(np.r_[X[:100], np.inf], 1000.0), "1 NaN or inf"),
    (lambda: tb.amplitude_spectrum(X, "1000"), "fs_Hz = '1000'"),                      # was TypeError
    (lambda: tb.amplitude_spectrum(X, np.array([1e3, 2e3])), "fs_Hz = array"),         # was ValueError
    (lambda: tb.amplitude_spectrum(np.ones((3, 100)), 1e3, axis=5), "axis = 5"),        # was AxisError
    (lambda: tb.amplitude_spectrum(X, 1e3, n=2.5), "n = 2.5"),                          # was TypeError
    (lambda: tb.amplitude_spectrum(X, 1e3, window="hannn"), "window = 'hannn'"),       # was scipy ValueError
    (lambda: tb.amplitude_spectrum(X + 1j, 1e3), "complex samples"),                   # imaginary part dropped
    (lambda: tb.amplitude_spectrum(3.0, 1e3), "not a single number"),                  # was AxisError
    (lambda: tb.amplitude_spectrum("abc", 1e3), "x = 'abc'"),
    (lambda: tb.squared_envelope_spectrum(X, 1e3, band_Hz=100), "band_Hz = 100"),      # was TypeError
    (lambda: tb.squared_envelope_spectrum(np.ones((2, 512)), 1e3, axis=2), "axis = 2"),
    (lambda: tb.fast_kurtogram(X, 1e3, n_levels=2.5), "n_levels = 2.5"),
])
def test_signal_functions_refuse_bad_arguments_in_one_line(call, match):
    with pytest.raises(InputError, match=match) as exc:
        call()
    assert "\n" not in str(exc.value)


def test_amplitude_spectrum_of_columns_is_that_of_each_column():
    x2 = np.stack([X[:256], 2 * X[:256]], axis=1)
    f, A = tb.amplitude_spectrum(x2, 1e3, axis=0, window="hann")
    f1, A1 = tb.amplitude_spectrum(list(X[:256]), 1e3, window="hann")  # a list is an array
    assert A.shape == (129, 2) and np.allclose(A[:, 0], A1) and np.allclose(A[:, 1], 2 * A1)


# --- diagnose, kinematics, parameters ------------------------------------------------------------

@pytest.mark.parametrize("kw, match", [
    (dict(x=np.array([])), "0 samples"),                                 # was ZeroDivisionError
    (dict(settings={"threshold_dB": 12}), "settings = "),                # was AttributeError
    (dict(x=impulse_train(100.0) + 0j), "complex samples"),             # imaginary part dropped silently
    (dict(speed_rpm="1797"), "speed_rpm = '1797'"),
])
def test_diagnose_refuses_bad_arguments(kw, match):
    args = dict(x=impulse_train(100.0), fs_Hz=12000.0, bearing="6205-2RS", speed_rpm=1797, **{})
    args.update(kw)
    with pytest.raises(InputError, match=match):
        tb.diagnose(args.pop("x"), **args)


def test_diagnose_repr_is_a_summary():
    d = tb.diagnose(impulse_train(tb.bearing_frequencies("6205-2RS", 1797).bpfo_Hz), 12000.0,
                    bearing="6205-2RS", speed_rpm=1797)
    r = repr(d)
    assert r.startswith("Diagnosis(verdict='outer', level='fault'") and len(r) < 1000 and d.reason in r


@pytest.mark.parametrize("call, match", [
    (lambda: tb.bearing_frequencies("6205-2RS", np.nan), "speed_rpm = nan"),      # was all-NaN frequencies
    (lambda: tb.bearing_frequencies("6205-2RS", 1797, outer_rpm=np.inf), "outer_rpm = inf"),
    (lambda: tb.bearing_frequencies("6205-2RS", "1797"), "speed_rpm = '1797'"),   # was TypeError
    (lambda: tb.bearing_frequencies(None, 1797), "bearing = None"),                # was AttributeError
    (lambda: tb.defect_frequencies(1797, n_balls=-3, ball_diameter_m=8e-3, pitch_diameter_m=4e-2), "n_balls = -3"),
    (lambda: tb.defect_frequencies(1797, n_balls=9, ball_diameter_m=5e-2, pitch_diameter_m=4e-2), "ball_diameter_m"),
    (lambda: tb.defect_frequencies(1797, n_balls=9, ball_diameter_m=8e-3, pitch_diameter_m=4e-2,
                                   contact_angle_deg=95), "contact_angle_deg = 95"),
    (lambda: tb.outer_spin_rpm("tables", 2400, -5.0), r"temperature_K = -5\.0"),   # was 0 rpm
    (lambda: tb.spin_for_bearing("paper2021", 2400, np.nan), "temperature_K = nan"),
    (lambda: tb.fit_clearance_for(tb.preset(), -600), "temperature_K = -600"),     # was a negative clearance
    (lambda: tb.fit_clearance_for("paper2021", 600), "a RunParams"),               # was AttributeError
    (lambda: tb.simulate("paper2021"), "a RunParams"),
    (lambda: tb.with_overrides({"temperature_K": 300}), "a RunParams"),
])
def test_kinematics_and_parameters_refuse_bad_arguments(call, match):
    with pytest.raises(InputError, match=match):
        call()


def test_an_unknown_bearing_name_suggests_the_closest():
    with pytest.raises(InputError, match=r"unknown bearing '6205-2R'; did you mean '6205-2RS'\?"):
        tb.get_bearing("6205-2R")
    with pytest.raises(InputError, match="did you mean 'paper2021'"):
        tb.bearing_frequencies("paper2012", 2400)


def test_numpy_numbers_are_numbers_in_parameters():
    """np.arange gives np.int64: a sweep over the number of balls in a notebook was refused."""
    for n in np.arange(7, 10):
        p = tb.with_overrides(tb.preset(), n_balls=n, temperature_K=np.float32(400))
        assert p == tb.with_overrides(tb.preset(), n_balls=int(n), temperature_K=400.0)
        assert type(p.bearing.n_balls) is int and type(p.operating.temperature_K) is float
    with pytest.raises(InputError, match="an integer"):
        tb.with_overrides(tb.preset(), n_balls=np.float64(8.5))
    with pytest.raises(InputError, match="a number"):
        tb.with_overrides(tb.preset(), n_balls=np.True_)


# --- creep and thermometry -----------------------------------------------------------------------

@pytest.fixture(scope="module")
def creep():
    x, fs = impact_train("outer", fo=-1.0)
    return tb.estimate_creep(x, fs, bearing=BEARING, speed_rpm=2400.0, slip=0.0), x, fs


def test_estimate_creep_takes_a_bearing_name_and_band_Hz(creep):
    r, x, fs = creep
    assert tb.estimate_creep(x, fs, bearing="paper2021", speed_rpm=2400.0, slip=0.0) == r  # was AttributeError
    banded = tb.estimate_creep(x, fs, bearing=BEARING, speed_rpm=2400.0, slip=0.0, band_Hz=(800.0, 2400.0))
    with pytest.warns(DeprecationWarning, match=r"band=\) is deprecated: use band_Hz="):
        old = tb.estimate_creep(x, fs, bearing=BEARING, speed_rpm=2400.0, slip=0.0, band=(800.0, 2400.0))
    assert old == banded and abs(banded.ratio.outer_rpm + 60.0) < 1.0


@pytest.mark.parametrize("kw, match", [
    (dict(false_alarm=2.0), "false_alarm = 2.0"),           # was TypeError (complex) in the tone search
    (dict(speed_rpm_std=-1.0), "speed_rpm_std = -1.0"),     # was accepted: a negative uncertainty
    (dict(n_harmonics=1), "n_harmonics = 1"),
    (dict(band_Hz=(2400.0, 800.0)), r"band_Hz = \(2400.0, 800.0\)"),
])
def test_estimate_creep_checks_its_arguments(creep, kw, match):
    _, x, fs = creep
    with pytest.raises(InputError, match=match):
        tb.estimate_creep(x, fs, **{"bearing": BEARING, "speed_rpm": 2400.0, **kw})


def test_temperature_from_creep_takes_a_law_name_and_checks_its_arguments():
    p = tb.preset()
    by_name = tb.temperature_from_creep(-30.0, 0.1, 0.0, 2400.0, 0.0, "tables", p)  # was AttributeError
    assert by_name == tb.temperature_from_creep(-30.0, 0.1, 0.0, 2400.0, 0.0, tb.law_constant("tables"), p)
    assert 290 < by_name.temperature_K < 310
    for kw, match in ((dict(confidence_level=2), "confidence_level = 2"),   # was numpy's quantile error
                      (dict(fit="paper2021"), "fit = 'paper2021'"),           # was AttributeError
                      (dict(std_rpm=-0.1), "std_rpm = -0.1"),
                      (dict(speed_rpm=0.0), "speed_rpm = 0.0")):          # was "beyond 3000 K"
        args = dict(outer_rpm=-30.0, std_rpm=0.1, bound_rpm=0.0, speed_rpm=2400.0, speed_rpm_std=0.0,
                    spin_law="tables", fit=p)
        args.update(kw)
        with pytest.raises(InputError, match=match):
            tb.temperature_from_creep(**args)


def test_thermometry_from_file_is_the_command_line_chain(tmp_path, capsys):
    import json

    from thermobearing.cli import main

    p = tb.with_overrides(tb.preset(), defect="outer", temperature_K=300.0, spin_mode="prescribed",
                          duration_s=2.2, snr_dB=0.0, noise_seed=1)
    path = tmp_path / "outer300.nc"
    tb.simulate(p, progress=False).bearing.to_netcdf(path)
    th, res, fit = tb.thermometry_from_file(path, "tables")
    assert main(["thermometry", str(path), "--spin-law", "tables", "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)["thermometry"]
    assert th.to_dict() == cli and abs(th.temperature_K - 300.0) < 20.0 and fit.materials == "Si3N4 in steel"


# --- results: plot and round trip ----------------------------------------------------------------

def _round_trip(obj, tmp_path, name):
    path = obj.save(tmp_path / name)
    back = type(obj).load(path)
    assert back == obj and back is not obj
    before = path.read_bytes()
    with pytest.raises(OutputExistsError):
        obj.save(path)
    assert path.read_bytes() == before  # nothing the user had is overwritten
    obj.save(path, overwrite=True)
    return back


def test_every_result_plots_and_round_trips(tmp_path, creep):
    from thermobearing.diagnosis.spinlaw import table5_fit

    f = tb.bearing_frequencies("6205-2RS", 1797, outer_rpm=-20)
    t = tb.temperature_from_creep(-30.0, 0.1, 0.02, 2400.0, 0.0, "tables", tb.preset())
    d = tb.diagnose(impulse_train(tb.bearing_frequencies("6205-2RS", 1797).bpfi_Hz), 12000.0,
                    bearing="6205-2RS", speed_rpm=1797)
    for obj, name in ((f, "f.json"), (creep[0], "c.json"), (t, "t.json"), (table5_fit(), "law.json"),
                      (d, "d.nc")):
        back = _round_trip(obj, tmp_path, name)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a figure that lays out
            assert isinstance(back.plot(), Figure), name
    assert d.methods["kurtogram"].ses.size > 100  # the spectra came back, not only the verdict
    assert isinstance(f.plot(path=tmp_path / "f.png"), Figure) and (tmp_path / "f.png").stat().st_size > 0


def test_load_names_the_wrong_file(tmp_path):
    f = tb.bearing_frequencies("6205-2RS", 1797)
    f.save(tmp_path / "f.json")
    with pytest.raises(InputError, match="holds a DefectFrequencies, not a Thermometry"):
        tb.Thermometry.load(tmp_path / "f.json")
    with pytest.raises(InputError, match="does not exist"):
        tb.Diagnosis.load(tmp_path / "nope.nc")
    (tmp_path / "x.json").write_text("{}")
    with pytest.raises(InputError, match="not a thermobearing result"):
        tb.CreepResult.load(tmp_path / "x.json")


# --- reproduction and sweeps ---------------------------------------------------------------------

@pytest.mark.parametrize("kw, match", [
    (dict(duration_s=0.3), "duration_s = 0.3"),          # was a ValueError from the table builder
    (dict(temperatures=(250.0,)), "temperatures = "),
    (dict(temperatures=()), "temperatures = "),
    (dict(phases=(0.0, 400.0)), "phases = "),
    (dict(workers=-1), "workers = -1"),
    (dict(spin_modes="prescribed", duration_s=0.3), "duration_s = 0.3"),  # a string is one mode, not letters
])
def test_reproduce_refuses_a_case_set_before_any_run(tmp_path, kw, match):
    from thermobearing.reproduce import reproduce  # one import, as the top-level names

    with pytest.raises(InputError, match=match):
        reproduce(tmp_path / "rep", progress=False, **kw)
    assert not (tmp_path / "rep").exists()


def test_reproduction_tables_refuse_runs_without_features():
    import pandas as pd

    from thermobearing.reproduce.run import build_tables

    df = pd.DataFrame({"status": ["ok"], "defect": ["outer"], "temperature_K": [300.0],
                       "features_error": ["InputError: band holds no spectral bin"]})
    with pytest.raises(InputError, match="1 reproduction run.s. have no features"):
        build_tables(df, [("prescribed", "tables")])


def test_run_sweep_refuses_points_that_are_not_a_list_of_dicts(tmp_path):
    with pytest.raises(InputError, match="a list of dicts"):
        tb.run_sweep({"temperature_K": 300}, tb.preset(), tmp_path / "s", workers=0)  # was ValueError
    with pytest.raises(InputError, match="did you mean 'temperature_K'"):
        tb.run_sweep([{"temprature_K": 300}], tb.preset(), tmp_path / "s", workers=0)


# --- the documentation's Python blocks run as written --------------------------------------------

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]


def _python_blocks(rst: str) -> list[str]:
    import re
    import textwrap

    text = (ROOT / "docs" / rst).read_text(encoding="utf-8")
    return [textwrap.dedent(b) for b in re.findall(r"^\.\. code-block:: python\n\n((?:(?: {4}.*)?\n)+)", text, re.M)]


@pytest.mark.parametrize("rst", ["getting_started.rst", "howto/data.rst", "howto/sweep.rst", "howto/thermometry.rst"])
def test_docs_python_blocks_run_as_written(rst, tmp_path, monkeypatch, capsys):
    from datafiles import DATA, need

    from thermobearing import datasets
    from thermobearing.cli import main

    blocks = _python_blocks(rst)
    assert blocks, rst
    monkeypatch.chdir(tmp_path)
    if "datasets.path" in "".join(blocks):
        need("cwru/130.mat")
        monkeypatch.setenv(datasets.ENV_DATA, str(DATA))
    if rst == "howto/sweep.rst":  # the store that the page's command before the block writes
        assert main(["sweep", str(ROOT / "examples" / "sweep_small.toml"), "--out", "small.sweep", "--workers", "0",
                     "--quiet"]) == 0
    if rst == "howto/thermometry.rst":  # the record of docs/howto/creep.rst, shorter
        p = tb.with_overrides(tb.preset(), defect="outer", temperature_K=300.0, spin_mode="prescribed",
                              duration_s=2.2, snr_dB=0.0, noise_seed=1)
        tb.simulate(p, progress=False).bearing.to_netcdf("outer300.nc")
    for block in blocks:
        exec(compile(block, rst, "exec"), {})


def test_simulate_noise_seed_is_spelt_as_its_key(tmp_path, capsys):
    """``--seed`` set ``sensor.noise_seed``: one spelling, ``--noise-seed``; the old one still works."""
    import xarray as xr

    from thermobearing.cli import main

    common = ["simulate", "--duration-s", "0.3", "--snr-dB", "0", "--quiet"]
    assert main([*common, "--noise-seed", "3", "--out", str(tmp_path / "new.nc")]) == 0
    assert main([*common, "--seed", "3", "--out", str(tmp_path / "old.nc")]) == 0
    assert "warning: --seed is deprecated: use --noise-seed" in capsys.readouterr().err
    new, old = xr.load_dataset(tmp_path / "new.nc"), xr.load_dataset(tmp_path / "old.nc")
    assert new.attrs["param.sensor.noise_seed"] == 3 and new.identical(old)


@pytest.mark.parametrize("call, match", [
    (lambda: tb.features("run.nc"), "ds = 'run.nc' is not allowed"),                    # was AttributeError
    (lambda: tb.features(__import__("xarray").Dataset({"a": ("t", np.ones(3))})), "ds = <xarray.Dataset>"),
    (lambda: tb.params_from_dataset(__import__("xarray").Dataset()), "config_toml"),    # was KeyError
    (lambda: tb.to_toml("paper2021"), "a RunParams"),                                     # was AttributeError
    (lambda: tb.from_dict([1, 2]), r"d = \[1, 2\] is not allowed"),                       # was AttributeError
    (lambda: tb.read_signal(5), "of type int, not a str or a Path"),                     # was os.fspath's TypeError
    (lambda: tb.amplitude_spectrum(X, np.ones((3, 3))), r"fs_Hz = array\(\[\[1\., 1\."),  # a 2-D repr, on one line
])
def test_results_and_files_refuse_what_they_cannot_use(call, match):
    with pytest.raises(InputError, match=match) as exc:
        call()
    assert "\n" not in str(exc.value)
