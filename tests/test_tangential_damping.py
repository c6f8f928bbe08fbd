"""The tangential damping at the fit, ``pedestal.tangential_damping_N_s_m`` (docs/model.rst §4 and
§10, "The rolling pendulum"): a viscous force -c_t v_c on the outer ring's centre against its
velocity along the bore, while the ring is in contact. 0, the default, is the paper.

The free rolling swing is a pendulum of length c_r + s (radial room plus the rotor's static sag):
the rotor's mass m_i swings, and the ring's centre moves at u = c_r / (c_r + s) of the rotor's
displacement. The damper on the ring centre is then a modal damping c_t u^2 on a modal mass
M = m_i + (m_o + J_o / r_o^2) u^2 (ring translation, and its spin as it rolls, omega_o = -(c_r/r_o) dpsi/dt),
and the swing decays as exp(-sigma t) with sigma = c_t u^2 / (2 M), whatever its frequency.
Short runs (0.02-0.3 s) on the record.
"""
import numpy as np
import pytest
from scipy.optimize import curve_fit

from thermobearing.errors import InputError
from thermobearing.model import dynamics as dyn
from thermobearing.model.energy import power_balance
from thermobearing.model.params import ParameterError, preset, with_overrides
from thermobearing.model.simulate import derive, integrate_record

#: No defect and no unbalance: the swing is the free mode released by the initial condition.
FREE = {"defect": "none", "unbalance_offset_m": 0.0, "temperature_K": 600.0, "settle_time_s": 0.0}
#: About a 5 % damping ratio of the small swing at 600 K (docs/model.rst §10).
C_T = 320.0

#: The final state (y_i ... omega_o) of 0.02 s of the 600 K outer-defect run (dynamic spin) by the code
#: before pedestal.tangential_damping_N_s_m existed (commit 31f250e): the default must still give it.
BEFORE = [-2.8443984569534613e-05, -0.00011944804192601129, 0.047157017319098965, -0.007123759673758294,
          -3.1782357899674966e-05, -0.00011881653445435116, 0.03817402478144121, -0.01023747073111701,
          0.013370932424803873, -1.6409795584688496]


def _outer_600(**kw):
    p = with_overrides(preset(), defect="outer", temperature_K=600.0, duration_s=0.02, settle_time_s=0.0, **kw)
    rec, _, _, x = integrate_record(p, progress=False)
    return rec, x


def test_the_default_is_the_paper_and_unchanged():
    rec, x = _outer_600()
    rec0, x0 = _outer_600(tangential_damping_N_s_m=0.0)
    assert rec.tobytes() == rec0.tobytes()
    # the code path before the parameter: the same state to the last digits (bit-identical here;
    # the tolerance leaves room for another platform's libm)
    assert x[:10] == pytest.approx(BEFORE, rel=1e-10, abs=1e-18)
    # and the parameter reaches the kernel: a small damping moves the same state well beyond that
    _, x1 = _outer_600(tangential_damping_N_s_m=1.0)
    assert np.max(np.abs(x1[:10] - BEFORE) / np.abs(BEFORE)) > 1e-6


def _free_swing(c_t, duration_s):
    p = with_overrides(preset(), duration_s=duration_s, tangential_damping_N_s_m=c_t, **FREE)
    rec, _, _, _ = integrate_record(p, progress=False)
    return p, derive(p), rec


def _predicted_sigma(p, dv, c_t):
    u = dv.radial_room_m / (dv.radial_room_m + dv.sag_m)
    r_o = p.bearing.outer_diameter_m / 2
    modal_mass = dv.m_i + (dv.m_o + dv.j_o / r_o**2) * u**2
    return c_t * u**2 / (2 * modal_mass)


def test_the_free_swing_decays_at_the_rate_of_the_damped_rolling_pendulum():
    # Measured: sigma = 13.95 /s against 13.74 /s predicted (zeta = sigma / omega_p = 0.051 at 43.3 Hz);
    # without the damping the swing keeps about 60 deg (zeta 2.6e-4).
    p, dv, rec = _free_swing(C_T, 0.3)
    t = (np.arange(rec.shape[0]) + 1) / p.numerics.record_rate_Hz
    psi = np.arctan2(rec[:, dyn.R_ZO], rec[:, dyn.R_YO]) + np.pi / 2  # ring-centre swing from the bottom
    psi = (psi + np.pi) % (2 * np.pi) - np.pi
    assert rec[t > 0.05, dyn.R_CONTACT].mean() > 0.99  # it rolls on the bore
    # the window where the swing has fallen from 20 to 2 deg: linear (pendulum factor within 1 %)
    a = np.abs(psi)
    peaks = np.where((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]))[0] + 1
    t0 = t[peaks[np.argmax(a[peaks] < np.radians(20))]]
    t1 = t[peaks[np.argmax(a[peaks] < np.radians(2))]]
    assert t1 - t0 > 0.1  # some 7 cycles
    k = (t >= t0) & (t <= t1)
    x, y = t[k] - t0, psi[k]

    def damped(x, amp, sigma, w, ph, off):
        return amp * np.exp(-sigma * x) * np.cos(w * x + ph) + off

    w_p = np.sqrt(p.model.gravity_m_s2 / (dv.radial_room_m + dv.sag_m))
    fits = []
    for ph in np.linspace(0, 2 * np.pi, 4, endpoint=False):
        try:
            popt, _ = curve_fit(damped, x, y, p0=[np.radians(20), 10.0, w_p, ph, 0.0], maxfev=4000)
        except RuntimeError:
            continue
        fits.append((np.sum((damped(x, *popt) - y) ** 2), popt))
    popt = min(fits, key=lambda f: f[0])[1]
    assert popt[2] == pytest.approx(w_p, rel=0.02)  # it is the pendulum of length c_r + s
    assert popt[1] == pytest.approx(_predicted_sigma(p, dv, C_T), rel=0.05)


def test_the_energy_lost_is_the_work_of_the_damping():
    # After the release (0.1 s), 0.91 mJ of swing is lost in 0.2 s, 0.90 mJ of it to the damper;
    # the rest to the Hertz damping (0.03 mJ), against the traction and the turning ball set.
    p, _, rec = _free_swing(C_T, 0.3)
    b = power_balance(p, rec, t_from_s=0.1)
    total = sum(abs(w) for w in b.work_J.values())
    assert abs(b.residual_J) < 1e-4 * total  # the balance closes: measured 1e-8 of it
    assert b.energy_change_J < 0
    assert b.work_J["tangential_damping"] == pytest.approx(b.energy_change_J, rel=0.05)
    # the damping only takes energy: -c_t v_c^2
    assert b.work_J["tangential_damping"] < 0
    p0, _, rec0 = _free_swing(0.0, 0.3)
    b0 = power_balance(p0, rec0, t_from_s=0.1)
    assert b0.work_J["tangential_damping"] == 0.0
    # without it the same window still holds the release's impacts on the bore, lost to the Hertz
    # damping; the 50 kHz record resolves them less well (residual 0.2 % of the work measured)
    assert abs(b0.residual_J) < 1e-2 * sum(abs(w) for w in b0.work_J.values())


def test_the_power_balance_refuses_what_it_does_not_account_for():
    p = with_overrides(preset(), defect="outer", duration_s=0.01, settle_time_s=0.0)
    with pytest.raises(InputError, match=r"defect\.location = 'outer'"):
        power_balance(p, np.zeros((10, dyn.N_RECORD)))


@pytest.mark.parametrize("value", [-1.0, 2e7])
def test_out_of_range_is_refused_with_the_range(value):
    with pytest.raises(ParameterError) as err:
        with_overrides(preset(), tangential_damping_N_s_m=value)
    msg = str(err.value)
    assert "\n" not in msg
    assert f"pedestal.tangential_damping_N_s_m = {value!r}" in msg and ">= 0 and <= 1e+07" in msg


def test_cli_refuses_a_negative_value_with_exit_2(tmp_path, capsys):
    from thermobearing.cli import main

    out = tmp_path / "run.nc"
    rc = main(["simulate", "--duration-s", "0.01", "--set", "pedestal.tangential_damping_N_s_m=-5",
               "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert err.count("\n") == 0 and "pedestal.tangential_damping_N_s_m = -5" in err and ">= 0 and <= 1e+07" in err
    assert not out.exists()
