"""Speed profiles (docs/model.rst §3): the defect timing follows the integrated shaft angle, the
tachometer gives one pulse per revolution, and bad profiles are one-line errors."""
import math

import numpy as np
import pytest

from thermobearing.cli import main
from thermobearing.model.params import ParameterError, preset, with_overrides
from thermobearing.model.simulate import derive, shaft_motion_np, simulate

RUN = dict(defect="inner", spin_mode="prescribed", temperature_K=300.0, duration_s=0.4, settle_time_s=0.0)


def test_a_flat_table_is_the_constant_speed_run():
    a = simulate(with_overrides(preset(), **RUN))
    b = simulate(with_overrides(preset(), speed_profile="table", speed_table_s=[0.0, 0.2],
                                speed_table_rpm=[2400.0, 2400.0], **RUN))
    assert a.attrs["n_impacts_inner"] == b.attrs["n_impacts_inner"]
    np.testing.assert_allclose(b["vz_inner"].values, a["vz_inner"].values, rtol=1e-6, atol=1e-9)


def test_run_up_impacts_follow_the_integrated_angle_and_the_tachometer_counts_revolutions():
    """A ramp 600 -> 3000 rpm: the inner-defect impacts number N (theta_shaft - theta_cage) / 2 pi
    (one per ball passing the turning defect), and the tachometer's rising edges the revolutions."""
    p = with_overrides(preset(), speed_profile="ramp", speed_rpm=600.0, ramp_end_rpm=3000.0, ramp_start_s=0.05,
                       ramp_duration_s=0.3, output_rate_Hz=10000.0, **RUN)
    ds = simulate(p)
    dv = derive(p)
    t = ds["time"].values
    theta, w = shaft_motion_np(p, t)
    assert w[0] == pytest.approx(600 * 2 * math.pi / 60) and w[-1] == pytest.approx(3000 * 2 * math.pi / 60)
    # exact integral of the ramp
    expect = 62.832 * 0.05 + 0.5 * (62.832 + 314.159) * 0.3 + 314.159 * (t[-1] - 0.35)
    assert theta[-1] == pytest.approx(expect, rel=1e-4)
    # impacts: cage angle from eq 14 with the prescribed spin proportional to the speed
    wo_ratio = dv.omega_o_nominal / dv.omega_i
    relative = theta[-1] * (1 - (dv.d_i + wo_ratio * dv.d_o) / (2 * dv.d_m))
    assert abs(ds.attrs["n_impacts_inner"] - 8 * relative / (2 * math.pi)) <= 1.0
    tach = ds["tachometer"].values
    rising = np.count_nonzero((tach[1:] > 2.5) & (tach[:-1] < 2.5))
    assert abs(rising - theta[-1] / (2 * math.pi)) <= 1.0
    # The speed channel is the profile.
    assert ds["shaft_speed"].values[t > 0.36].min() == pytest.approx(3000 * 2 * math.pi / 60)


@pytest.mark.parametrize("kw, key", [
    (dict(speed_profile="table", speed_table_s=[-0.1, 0.5], speed_table_rpm=[100.0, 200.0]), "speed_table_s"),
    (dict(speed_profile="table", speed_table_s=[0.0, 0.5, 0.4], speed_table_rpm=[1.0, 2.0, 3.0]), "speed_table_s"),
    (dict(speed_profile="table", speed_table_s=[0.0, 0.5], speed_table_rpm=[1.0]), "speed_table_rpm"),
    (dict(speed_profile="table", speed_table_s=[0.0, 0.5], speed_table_rpm=[0.0, 0.0]), "speed_profile"),
    (dict(speed_profile="ramp", ramp_end_rpm=90000.0, size_deg=0.2), "numerics.time_step_s"),
])
def test_bad_profiles_are_one_line_errors(kw, key):
    with pytest.raises(ParameterError) as exc:
        with_overrides(preset(), **kw)
    assert "\n" not in str(exc.value) and key in str(exc.value)


def test_cli_bad_profile_exits_2_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "run.nc"
    code = main(["simulate", "--out", str(out), "--set", "operating.speed_profile=\"table\"",
                 "--set", "operating.speed_table_s=[0.0, 0.3, 0.2]", "--set", "operating.speed_table_rpm=[1, 2, 3]"])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists()
    assert err.count("\n") == 1 and "speed_table_s" in err
