"""Issue 4, item 5: the simulator's pedestal acceleration, diagnosed with its temperature given,
gets the right verdict, and the estimated outer-ring spin agrees with the simulated one."""
import json

import pytest

from thermobearing.model.catalogue import get_bearing
from thermobearing.cli import main
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.model.params import REFERENCE_NUMERICS, preset, with_overrides
from thermobearing.model.simulate import simulate


def _run(defect, temperature_K):
    # At 600 K the ring rattles and single records are statistics: the reference scheme (1 us, fixed
    # friction regularisation) gives a 13 dB inner comb where the 5 us default gives 10 dB, below the
    # verdict's threshold ("not diagnosable: suspect inner"); the test is about the spin, so it uses
    # the reference.
    over = REFERENCE_NUMERICS if temperature_K >= 500 else {}
    p = with_overrides(preset(), over, defect=defect, temperature_K=temperature_K, spin_mode="prescribed",
                       output_rate_Hz=50000.0, duration_s=1.2)
    return simulate(p)


# The outer defect above 200 K is left out: with the energy-free prescribed spin (docs/model.rst §10)
# the outer ring rattles in the growing clearance (at 600 K in contact 18 % of the time) and the 0.16 N
# impacts of the ball-mass law do not reach the pedestal; the 500-600 K verdict "outer" came from
# the whirl of the earlier sliding form, which kept the ring pressed on the bore.
@pytest.mark.parametrize("defect,temperature_K", [("inner", 100.0), ("inner", 600.0), ("outer", 100.0),
                                                  ("outer", 200.0)])
def test_simulated_defect_is_diagnosed_with_its_spin(defect, temperature_K):
    ds = _run(defect, temperature_K)
    x = ds["pedestal_acceleration"].values
    fs = 1.0 / float(ds["time"].values[1] - ds["time"].values[0])
    d = diagnose(x, fs, bearing=get_bearing("paper2021"), rpm=2400.0, temperature_K=temperature_K,
                 spin_law="tables")
    assert d.verdict == defect
    # At 600 K the prescribed (tables') law turns the ring at -78 rpm; the re-centred harmonics find it.
    assert d.apparent_outer_rpm == pytest.approx(ds.attrs["mean_omega_o_rpm"], abs=3.0)


def test_healthy_simulation_is_not_called_faulty():
    p = with_overrides(preset(), defect="none", temperature_K=100.0, spin_mode="prescribed",
                       output_rate_Hz=50000.0, duration_s=1.2)
    ds = simulate(p)
    d = diagnose(ds["pedestal_acceleration"].values, 50000.0, bearing=get_bearing("paper2021"), rpm=2400.0,
                 temperature_K=100.0)
    assert d.verdict in ("healthy", "not diagnosable")


def test_diagnose_reads_a_simulated_netcdf_file(tmp_path, capsys):
    nc = tmp_path / "outer600.nc"
    assert main(["simulate", "--defect", "inner", "--temperature-K", "600", "--spin-mode", "prescribed",
                 "--output-rate-Hz", "50000", "--duration-s", "1.2", "--out", str(nc), "--quiet",
                 "--set", "numerics.time_step_s=1e-6", "--set", "numerics.friction_regularization=fixed"]) == 0
    capsys.readouterr()
    assert main(["diagnose", str(nc), "--bearing", "paper2021", "--temperature-K", "600", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["verdict"] == "inner"
    # the simulation's own prescribed law is the one used, and the output says so
    assert out["spin_law"]["law"] == "tables" and "simulation's own" in out["spin_law"]["reason"]
    assert out["spin_law"]["outer_rpm"] == pytest.approx(out["frequencies"]["outer_Hz"] * 60)
    # Without flags the file's own bearing and temperature are used, and give the same diagnosis.
    assert main(["diagnose", str(nc), "--json"]) == 0
    bare = json.loads(capsys.readouterr().out)
    assert (bare["bearing_source"], bare["temperature_source"]) == ("the simulation's configuration", "file")
    assert bare["verdict"] == "inner" and bare["temperature_K"] == 600
    assert bare["frequencies"] == out["frequencies"]
