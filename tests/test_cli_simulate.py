"""The simulate and config commands: a NetCDF file whose attributes reproduce the run; bad input."""
import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

from thermobearing.cli import main
from thermobearing.errors import OutputExistsError
from thermobearing.model.config import load_toml, loads_toml, to_toml
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import params_from_dataset, simulate

SHORT = ["--duration-s", "0.05", "--set", "numerics.settle_time_s=0.01", "--quiet"]


def test_config_prints_a_complete_commented_file_that_reads_back(tmp_path, capsys):
    assert main(["config", "--preset", "paper2021"]) == 0
    text = capsys.readouterr().out
    assert text.count("\n# ") > 50 and "[numerics]" in text and "time_step_s = 6.666666666666667e-06" in text
    f = tmp_path / "run.toml"
    f.write_text(text)
    assert load_toml(f) == preset("paper2021")


def test_toml_round_trip_of_changed_parameters():
    p = with_overrides(preset(), temperature_K=456.0, defect="outer", spin_mode="prescribed", snr_dB=20.0,
                       noise_seed=7, rotor_mass_kg=3.0)
    assert loads_toml(to_toml(p)) == p


def test_netcdf_attributes_reproduce_the_run(tmp_path):
    out = tmp_path / "run.nc"
    assert main(["simulate", "--defect", "outer", "--temperature-K", "500", "--spin-mode", "prescribed",
                 "--out", str(out), "--plot", str(tmp_path / "run.png")] + SHORT) == 0
    assert (tmp_path / "run.png").stat().st_size > 10_000
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        ds = ds.load()
    for name, var in ds.data_vars.items():
        assert var.attrs.get("units") and var.attrs.get("long_name"), name
    assert ds.attrs["thermobearing_version"]
    assert ds.attrs["param.operating.temperature_K"] == 500.0
    p = params_from_dataset(ds)
    assert p.defect.location == "outer" and p.model.spin_mode == "prescribed"
    again = simulate(p)
    for name in ("vz_inner", "vz_outer", "omega_o", "pedestal_acceleration"):
        np.testing.assert_array_equal(again[name].values, ds[name].values)


@pytest.mark.parametrize("argv,needle", [
    # named by the option typed (the parameter it sets is operating.temperature_K, ...)
    (["--temperature-K", "0"], "--temperature-K 0.0 is not allowed: > 0"),
    (["--temperature-K", "-20"], "--temperature-K -20.0 is not allowed"),
    (["--time-step-s", "2e-5"], "--time-step-s 2e-05 is not allowed: must be <= 1.8e-05 s"),
    (["--time-step-s", "6.67e-6"], "time_step_s = 6.666666666666667e-06, i.e. 1/150000 s"),  # the nearest valid step
    (["--set", "bearing.ball_diameter_m=0.04"], "bearing.ball_diameter_m"),
    (["--set", "bearing.ball_diameter_m=-1"], "bearing.ball_diameter_m"),
    (["--set", "bearing.n_balls=14"], "bearing.n_balls"),
    (["--set", "defect.size_deg=50"], "defect.size_deg"),
    (["--set", "model.spin_mode=\"sideways\""], "model.spin_mode"),
    (["--set", "no_such_key=1"], "no_such_key"),
    (["--config", "/nonexistent/run.toml"], "does not exist"),
    (["--defect", "wood"], "--defect 'wood' is not allowed: none, inner"),
    (["--defect", "ball+ball"], "--defect 'ball+ball' is not allowed"),
    (["--set", "defect.location=\"wood\""], "defect.location = 'wood' is not allowed"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, needle):
    rc = main(["simulate", "--out", str(tmp_path / "x.nc")] + argv + SHORT)
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith("error: ") and err.count("\n") == 1 and needle in err
    assert not (tmp_path / "x.nc").exists()


def test_result_object_round_trip_through_a_file(tmp_path):
    p = with_overrides(preset(), defect="inner", duration_s=0.3, settle_time_s=0.1)
    ds = simulate(p)
    path = ds.bearing.to_netcdf(tmp_path / "r.nc")
    with pytest.raises(Exception, match="already exists"):
        ds.bearing.to_netcdf(path)
    with xr.open_dataset(path, engine="h5netcdf") as back:
        back = back.load()
    assert back.bearing.params() == p
    assert back.bearing.features() == ds.bearing.features()
    fig = ds.bearing.plot(tmp_path / "r.png")
    assert isinstance(fig, Figure) and len(fig.axes) == 4
    assert (tmp_path / "r.png").stat().st_size > 10_000
    with pytest.raises(OutputExistsError, match=r"pass overwrite=True$"):  # Python words, not --overwrite
        ds.bearing.plot(tmp_path / "r.png")
    assert isinstance(ds.bearing.plot(), Figure)  # no file needed


@pytest.mark.parametrize("text, suggestion", [
    ("[bearing]\nnballs = 9\n", "did you mean 'bearing.n_balls'?"),
    ("[operating]\ntemperatur_K = 300\n", "did you mean 'operating.temperature_K'?"),
    ("[operatng]\nspeed_rpm = 2000\n", "did you mean 'operating'?"),
])
def test_unknown_config_key_suggests_the_close_one(tmp_path, capsys, text, suggestion):
    cfg = tmp_path / "run.toml"
    cfg.write_text(text)
    assert main(["simulate", "--config", str(cfg), "--out", str(tmp_path / "x.nc")]) == 2
    err = capsys.readouterr().err
    assert suggestion in err and err.count("\n") == 1
    assert main(["simulate", "--set", "bearing.nballs=9", "--out", str(tmp_path / "x.nc")]) == 2
    assert "did you mean 'bearing.n_balls'?" in capsys.readouterr().err


def test_every_defect_kind_from_the_command_line(tmp_path):
    """--defect takes every kind of defect.location, several joined by '+' (docs/model.rst §6)."""
    out = tmp_path / "ib.nc"
    assert main(["simulate", "--defect", "inner+ball", "--out", str(out)] + SHORT) == 0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["n_impacts_inner"] > 0 and ds.attrs["n_impacts_ball"] > 0
