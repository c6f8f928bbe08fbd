"""The outer ring's rolling pendulum in the dynamic spin mode (docs/model.rst §10, "The rolling
pendulum"): with its spin free (eq 22) the loose outer ring, carrying the rotor, rolls without slip
to and fro along the bottom of the bore. That swing is a pendulum of length c_r + s (radial room
plus the rotor's static sag in the bearing), softened by its amplitude, and its vertical motion is
the large line near 2 x 40 Hz of ``vz_outer`` at 600 K. Short runs (0.3-0.6 s) on the record."""
import numpy as np
import pytest
from scipy.special import ellipk

from thermobearing.model import dynamics as dyn
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import derive, integrate_record

#: No defect and no unbalance: the swing is the free mode released by the initial condition.
FREE = {"defect": "none", "unbalance_offset_m": 0.0}


def _swing(t0, t1, **kw):
    p = with_overrides(preset(), duration_s=t1, settle_time_s=min(t0, 0.1), **kw)  # settle: analysis only
    dv = derive(p)
    rec, _, _, _ = integrate_record(p, dv, progress=False)
    fs = p.numerics.record_rate_Hz
    t = (np.arange(rec.shape[0]) + 1) / fs
    r, tt = rec[t > t0], t[t > t0]
    psi = np.arctan2(r[:, dyn.R_ZO], r[:, dyn.R_YO]) + np.pi / 2  # ring-centre swing from the bottom
    up = np.where((psi[:-1] < 0) & (psi[1:] >= 0))[0]
    tz = tt[up] - psi[up] * (tt[up + 1] - tt[up]) / (psi[up + 1] - psi[up])
    f_swing = (len(tz) - 1) / (tz[-1] - tz[0]) if len(tz) > 2 else float("nan")
    amp = 0.5 * (psi.max() - psi.min())
    vz = r[:, dyn.R_VZO] - r[:, dyn.R_VZO].mean()
    win = np.hanning(len(vz))
    spec = np.abs(np.fft.rfft(vz * win)) * 2 / win.sum()
    freq = np.fft.rfftfreq(len(vz), 1 / fs)
    k = np.argmax(np.where(freq > 5, spec, 0))
    dpsi = np.gradient(psi, 1 / fs)
    return dict(p=p, dv=dv, amp=amp, f_swing=f_swing, vz_line_Hz=freq[k], vz_line=spec[k], bin_Hz=freq[1],
                roll=np.polyfit(dpsi, r[:, dyn.R_WO], 1)[0], contact=r[:, dyn.R_CONTACT].mean())


def _pendulum_Hz(s):
    # small-amplitude frequency of length c_r + sag, times the exact amplitude factor pi / (2 K(k^2))
    g, length = s["p"].model.gravity_m_s2, s["dv"].radial_room_m + s["dv"].sag_m
    return np.sqrt(g / length) / (2 * np.pi) * np.pi / (2 * ellipk(np.sin(s["amp"] / 2) ** 2))


@pytest.mark.parametrize("T", [300.0, 600.0])
def test_free_swing_is_the_pendulum_in_the_bore(T):
    # Measured 60.9 Hz (61.5 predicted) at 300 K and 40.2 Hz (40.6) at 600 K, amplitude about 60 deg;
    # sqrt(g/c_r)/2pi alone would say 71.7 and 44.9 Hz.
    s = _swing(0.3, 0.6, temperature_K=T, **FREE)
    assert s["contact"] > 0.99  # it rolls on the bore, it does not bounce
    assert np.radians(30) < s["amp"] < np.radians(90)
    assert s["f_swing"] == pytest.approx(_pendulum_Hz(s), rel=0.03)
    # the ring rolls without slip: omega_o = -(c_r / r_o) dpsi/dt
    r_o = s["p"].bearing.outer_diameter_m / 2
    assert s["roll"] == pytest.approx(-s["dv"].radial_room_m / r_o, rel=0.03)
    # the vertical velocity carries it at twice the swing frequency (z is even in the swing angle)
    assert abs(s["vz_line_Hz"] - 2 * s["f_swing"]) <= 1.5 * s["bin_Hz"]
    assert s["vz_line"] > 5e-3  # m/s: 8 mm/s at 300 K, 15 mm/s at 600 K


def test_at_rest_and_balanced_nothing_swings():
    # Resting at the bottom (initial_condition "static") with no unbalance the mode is never excited.
    s = _swing(0.1, 0.3, temperature_K=600.0, initial_condition="static", **FREE)
    assert s["amp"] < np.radians(1.0)
    assert s["vz_line"] < 1e-4


def test_the_balanced_rotor_pumps_the_swing_at_600K_only_with_the_spin_free():
    # At 600 K the 6.4 N unbalance turns at f_r = 40 Hz, near the swing (43.5 Hz small, lower when
    # large): from rest it drives the ring past 60 deg within 0.2 s (73 deg measured, with the 1 us
    # reference scheme likewise), then over the top into a rattle. With the spin imposed the ring cannot
    # roll, the pedestal friction opposes the swing and it stays within a few degrees.
    dynamic = _swing(0.1, 0.2, temperature_K=600.0, defect="none", initial_condition="static")
    imposed = _swing(0.1, 0.2, temperature_K=600.0, defect="none", initial_condition="static",
                     spin_mode="prescribed")
    assert dynamic["amp"] > np.radians(60)
    assert imposed["amp"] < np.radians(10)


@pytest.mark.parametrize("T", [400.0, 500.0])
def test_from_rest_the_unbalance_drives_it_as_an_undamped_forced_pendulum(T):
    # Below 600 K the swing stays small and linear: started at rest it is the forced response at f_r
    # plus an equal free one at f_p that the tiny damping does not remove, so its peak is twice
    # (F_u/W) / (1 - (f_r/f_p)^2): 15.4 and 23.1 deg predicted, 16.0 and 23.7 deg measured.
    s = _swing(0.0, 0.6, temperature_K=T, defect="none", initial_condition="static")
    p, dv = s["p"], s["dv"]
    w_i = p.operating.speed_rpm * np.pi / 30
    w_p2 = p.model.gravity_m_s2 / (dv.radial_room_m + dv.sag_m)
    f_u_over_w = dv.m_i * p.model.unbalance_offset_m * w_i ** 2 / ((dv.m_i + dv.m_o) * p.model.gravity_m_s2)
    assert s["amp"] == pytest.approx(2 * f_u_over_w / (1 - w_i ** 2 / w_p2), rel=0.10)
