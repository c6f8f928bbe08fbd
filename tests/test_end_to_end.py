"""Issue 4, item 5: the simulator's pedestal acceleration, diagnosed with its temperature given,
gets the right verdict, and the estimated outer-ring spin agrees with the simulated one."""
import json

import pytest

from thermobearing.model.catalogue import get_bearing
from thermobearing.cli import main
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import simulate


def _runs(defect, temperature_K, phases_deg=(0.0, 1.0, 2.0)):
    """The case with several unbalance phases (batched): at 600 K the ring rattles chaotically and
    one realisation can hide the defect (found with the 1 us reference scheme too: at 600 K, outer
    defect, 3 of 4 phases were 'not diagnosable'), so the verdict is asked of most runs."""
    from thermobearing.model.batch import simulate_many

    p = with_overrides(preset(), defect=defect, temperature_K=temperature_K, spin_mode="prescribed",
                       output_rate_Hz=50000.0, duration_s=1.2)
    return simulate_many([with_overrides(p, unbalance_phase_deg=ph) for ph in phases_deg])


@pytest.mark.parametrize("defect", ["inner", "outer"])
@pytest.mark.parametrize("temperature_K", [100.0, 600.0])
def test_simulated_defect_is_diagnosed_with_its_spin(defect, temperature_K):
    right = 0
    for ds in _runs(defect, temperature_K):
        x = ds["pedestal_acceleration"].values
        fs = 1.0 / float(ds["time"].values[1] - ds["time"].values[0])
        d = diagnose(x, fs, bearing=get_bearing("paper2021"), rpm=2400.0, temperature_K=temperature_K)
        assert d.verdict in (defect, "not diagnosable")  # never the wrong raceway, never healthy
        if d.verdict == defect:
            right += 1
            # At 600 K the prescribed law turns the ring at -78.8 rpm; the re-centred harmonics find it.
            assert d.outer_spin_rpm == pytest.approx(ds.attrs["mean_omega_o_rpm"], abs=3.0)
    assert right >= 2


def test_healthy_simulation_is_not_called_faulty():
    p = with_overrides(preset(), defect="none", temperature_K=100.0, spin_mode="prescribed",
                       output_rate_Hz=50000.0, duration_s=1.2)
    ds = simulate(p)
    d = diagnose(ds["pedestal_acceleration"].values, 50000.0, bearing=get_bearing("paper2021"), rpm=2400.0,
                 temperature_K=100.0)
    assert d.verdict in ("healthy", "not diagnosable")


def test_diagnose_reads_a_simulated_netcdf_file(tmp_path, capsys):
    nc = tmp_path / "outer600.nc"
    assert main(["simulate", "--defect", "outer", "--temperature-K", "600", "--spin-mode", "prescribed",
                 "--output-rate-Hz", "50000", "--duration-s", "1.2", "--out", str(nc), "--quiet"]) == 0
    capsys.readouterr()
    assert main(["diagnose", str(nc), "--bearing", "paper2021", "--temperature-K", "600", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["verdict"] == "outer"
    # Without flags the file's own bearing and temperature are used, and give the same diagnosis.
    assert main(["diagnose", str(nc), "--json"]) == 0
    bare = json.loads(capsys.readouterr().out)
    assert (bare["bearing_source"], bare["temperature_source"]) == ("the simulation's configuration", "file")
    assert bare["verdict"] == "outer" and bare["temperature_K"] == 600
    assert bare["frequencies_Hz"] == out["frequencies_Hz"]
