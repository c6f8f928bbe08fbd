"""Invariants, convergence and event timing of the compiled integrator (docs/model.rst §3-9)."""
import math

import numpy as np
import pytest

from thermobearing.model import dynamics as dyn
from thermobearing.model import params as params_mod
from thermobearing.errors import DivergenceError
from thermobearing.model.params import REFERENCE_NUMERICS, ParameterError, preset, with_overrides
from thermobearing.model.simulate import constants, derive, initial_state, simulate
from thermobearing.analysis.spectra import amplitude_spectrum, peak_near


def _run_raw(p, x, t_end):
    """Integrate from state ``x`` to ``t_end`` with the run's constants; returns (record, final x)."""
    dv = derive(p)
    c = constants(p, dv)
    n = p.numerics
    nb = p.bearing.n_balls
    off = 2 * np.pi * np.arange(nb) / nb
    spr = int(round(1 / (n.time_step_s * n.record_rate_Hz)))
    steps = int(round(t_end / n.time_step_s))
    rec = np.empty((steps // spr, dyn.N_RECORD))
    events = dyn.new_events(c)
    status, _ = dyn.integrate(x, 0.0, steps, n.time_step_s, spr, c, np.cos(off), np.sin(off), events, rec,
                              np.empty((0, nb)), 1e-3)
    assert status == dyn.OK
    return rec, x, c


def _energy(rows, c, nb):
    """Kinetic + Hertz (2/5 K delta^2.5) + pedestal (k_p/2 overlap^2) energy of record rows."""
    off = 2 * np.pi * np.arange(nb) / nb
    ry = rows[:, dyn.R_YI] - rows[:, dyn.R_YO]
    rz = rows[:, dyn.R_ZI] - rows[:, dyn.R_ZO]
    delta = np.clip(ry[:, None] * np.cos(off) + rz[:, None] * np.sin(off) - c[dyn.C_PD2], 0, None)
    eo = np.hypot(rows[:, dyn.R_YO], rows[:, dyn.R_ZO])
    kin = 0.5 * c[dyn.C_MI] * (rows[:, dyn.R_VYI] ** 2 + rows[:, dyn.R_VZI] ** 2) \
        + 0.5 * c[dyn.C_MO] * (rows[:, dyn.R_VYO] ** 2 + rows[:, dyn.R_VZO] ** 2) \
        + 0.5 * c[dyn.C_JO] * rows[:, dyn.R_WO] ** 2
    return kin + 0.4 * c[dyn.C_K] * (delta ** 2.5).sum(1) + 0.5 * c[dyn.C_KP] * np.clip(eo - c[dyn.C_CR], 0, None) ** 2


CONSERVATIVE = {"speed_rpm": 0.0, "gravity_m_s2": 0.0, "traction_coefficient": 0.0, "contact_damping_s": 0.0,
                "friction_coefficient": 0.0, "unbalance_mode": "constant", "unbalance_offset_m": 0.0,
                "defect": "none",
                "initial_condition": "centred", "temperature_K": 600.0, "outer_contact_direction": "psi",
                "time_step_s": 1e-6}  # RK4's own dissipation at the 20 kHz mode is ~2 % per 0.1 s at 5 us


def _state_row(x):
    row = np.zeros((1, dyn.N_RECORD))
    for r, s in [(dyn.R_YI, dyn.YI), (dyn.R_ZI, dyn.ZI), (dyn.R_VYI, dyn.VYI), (dyn.R_VZI, dyn.VZI),
                 (dyn.R_YO, dyn.YO), (dyn.R_ZO, dyn.ZO), (dyn.R_VYO, dyn.VYO), (dyn.R_VZO, dyn.VZO),
                 (dyn.R_WO, dyn.WO)]:
        row[0, r] = x[s]
    return row


def test_energy_conserved_without_dissipation():
    """Friction, damping, gravity, unbalance and defects off: energy is conserved to 2e-4 over 0.1 s.

    The inner ring starts 8 um low, compressing the balls, and the outer ring moves: Hertz contacts
    open and close at ~20 kHz. With the outer-ring force along phi_j (eqs 11-12, the default) the
    pair of ball forces is not exactly opposed and energy drifts by ~1e-4, so the conservative
    ``psi`` direction is used here.
    """
    p = with_overrides(preset(), CONSERVATIVE)
    dv = derive(p)
    x = initial_state(p, dv)
    x[dyn.ZI], x[dyn.YI], x[dyn.VYO] = -8e-6, 2e-6, 0.01
    e0 = _energy(_state_row(x), constants(p, dv), 8)[0]
    rec, _, c = _run_raw(p, x, 0.1)
    e = _energy(rec, c, 8)
    assert np.max(np.abs(e - e0)) / e0 < 2e-4
    # The check can fail: a dissipative contact loses far more.
    p2 = with_overrides(p, contact_damping_s=1e-6)
    x2 = initial_state(p2, derive(p2))
    x2[dyn.ZI], x2[dyn.YI], x2[dyn.VYO] = -8e-6, 2e-6, 0.01
    rec2, _, c2 = _run_raw(p2, x2, 0.1)
    assert (e0 - _energy(rec2, c2, 8)[-1]) / e0 > 1e-2


def test_concentric_rings_without_load_stay_put():
    p = with_overrides(preset(), gravity_m_s2=0.0, unbalance_mode="constant", unbalance_offset_m=0.0, defect="none",
                       initial_condition="centred", duration_s=0.05, settle_time_s=0.0)
    ds = simulate(p)
    for v in ("y_inner", "z_inner", "y_outer", "z_outer", "omega_o"):
        assert np.all(ds[v].values == 0.0), v


def test_static_load_settles_to_static_solution():
    p = with_overrides(preset(), speed_rpm=0.0, defect="none", initial_condition="static", spin_mode="fixed",
                       unbalance_mode="constant", unbalance_offset_m=0.0, duration_s=0.4, settle_time_s=0.0,
                       store_ball_forces=True)
    ds = simulate(p)
    rel = ds["z_inner"].values[-1] - ds["z_outer"].values[-1]
    assert -rel == pytest.approx(8.24e-6, rel=0.01)
    q = ds["ball_force"].values[-1]
    assert np.count_nonzero(q > 0) == 3
    assert q.max() == pytest.approx(84.5, rel=0.01)
    # The outer ring rests on the bore bottom under both weights.
    dv = derive(p)
    z_o = -dv.fit_clearance_m / 2 - (dv.m_i + dv.m_o) * 9.81 / 2.5e8
    assert ds["z_outer"].values[-1] == pytest.approx(z_o, rel=1e-3)


def test_rk4_observed_order_is_four_on_a_smooth_case():
    """Standing bearing resting in the bore, a small kick: contacts never change state, so the
    right-hand side is smooth and the global error must fall as dt^4."""
    base = with_overrides(preset(), speed_rpm=0.0, defect="none", initial_condition="static", spin_mode="fixed",
                          unbalance_mode="constant", unbalance_offset_m=0.0, friction_regularization="fixed",
                          time_step_s=1e-6)

    def final(dt):
        p = with_overrides(base, time_step_s=dt, record_rate_Hz=1.0 / (dt * 10))
        x = initial_state(p, derive(p))
        x[dyn.VZI], x[dyn.VYO] = 1e-3, 2e-3
        _, xf, _ = _run_raw(p, x, 4e-3)
        return xf[[dyn.ZI, dyn.ZO, dyn.YO]]

    ref = final(1.25e-7)
    errs = [np.max(np.abs(final(dt) - ref)) for dt in (1e-6, 5e-7)]
    order = math.log2(errs[0] / errs[1])
    assert 3.5 < order < 4.6, (errs, order)


def _halving_pair(temperature_K):
    """The paper case (dynamic spin) at dt, v_eps_p and at dt/2, v_eps_p/2 (docs/model.rst §8)."""
    p = with_overrides(preset(), {"temperature_K": temperature_K, **REFERENCE_NUMERICS})
    q = with_overrides(p, time_step_s=5e-7, friction_velocity_m_s=2.5e-3)
    return simulate(p), simulate(q)


def _line_amplitudes(ds):
    f, amp = amplitude_spectrum(ds["vz_inner"].values * 1e3, 2500.0, n=2001)
    return [peak_near(f, amp, k * 40.0, bins=0)[1] for k in (1, 2)]


def test_step_halving_at_100K_changes_spin_and_lines_by_less_than_5_percent():
    a, b = _halving_pair(100.0)
    assert abs(a.attrs["mean_omega_o_rpm"] - b.attrs["mean_omega_o_rpm"]) < 0.05
    np.testing.assert_allclose(_line_amplitudes(b), _line_amplitudes(a), rtol=0.05)


def test_step_halving_at_300K_keeps_mean_spin():
    """At 300 K the outer ring already rattles (pedestal contact is lost now and then, Q_p peaks
    near 800 N), so single line amplitudes are not reproducible step to step (found 0.09-0.19
    mm/s at 1x for dt = 1, 0.5, 0.25 us); docs/model.rst §8's 5 % holds only at 100 K here.
    Statistics agree: the mean spin stays within the +-0.5 rpm band of section 12."""
    a, b = _halving_pair(300.0)
    for ds in (a, b):
        assert abs(ds.attrs["mean_omega_o_rpm"]) < 0.5
    assert abs(a.attrs["mean_omega_o_rpm"] - b.attrs["mean_omega_o_rpm"]) < 0.5


@pytest.mark.parametrize("defect,mode", [("inner", "prescribed"), ("outer", "prescribed"), ("inner", "dynamic"),
                                         ("outer", "dynamic")])
def test_impact_rate_equals_kinematic_defect_frequency(defect, mode):
    p = with_overrides(preset(), defect=defect, spin_mode=mode, temperature_K=600.0, duration_s=0.6,
                       settle_time_s=0.0, output_rate_Hz=50000.0)
    ds = simulate(p)
    a = ds.attrs
    n, t0, t1 = a[f"n_impacts_{defect}"], a[f"first_impact_{defect}_s"], a[f"last_impact_{defect}_s"]
    rate = (n - 1) / (t1 - t0)
    t = ds["time"].values
    w_o = float(ds["omega_o"].values[(t >= t0) & (t <= t1)].mean())
    from thermobearing.model.kinematics import race_frequencies

    dv = derive(p)
    f_i, f_o = race_frequencies(dv.omega_i, w_o, n_balls=8, d_i=dv.d_i, d_o=dv.d_o)
    assert rate == pytest.approx(f_i if defect == "inner" else f_o, rel=5e-4)


def test_results_do_not_depend_on_output_sampling():
    p = with_overrides(preset(), defect="outer", duration_s=0.1, settle_time_s=0.0, output="sample")
    a = simulate(p)
    b = simulate(with_overrides(p, output_rate_Hz=5000.0))
    assert a.attrs["n_impacts_outer"] == b.attrs["n_impacts_outer"]
    common = np.intersect1d(np.round(a["time"].values, 9), np.round(b["time"].values, 9))
    va = a["vz_outer"].sel(time=common, method="nearest").values
    vb = b["vz_outer"].sel(time=common, method="nearest").values
    np.testing.assert_array_equal(va, vb)


def test_unstable_step_rejected_before_the_run():
    with pytest.raises(ParameterError, match="time_step_s"):
        with_overrides(preset(), time_step_s=2e-5)


def test_divergence_stops_with_time_and_advice(monkeypatch):
    monkeypatch.setattr(params_mod, "ring_step_limit_s", lambda p, q=None: math.inf)
    p = with_overrides(preset(), time_step_s=4e-5, record_rate_Hz=25000.0, duration_s=0.05, settle_time_s=0.0)
    with pytest.raises(DivergenceError, match=r"diverged at t = [0-9.]+ s.*time_step_s"):
        simulate(p)


def test_adaptive_friction_at_4us_matches_the_1us_reference_at_100K():
    """The faster scheme (numerics.friction_regularization = "adaptive", dt = 4 us) agrees with
    the 1 us reference where the motion is regular: spin, 1x/2x lines and the defect frequency.

    The line amplitudes are compared as means over the unbalance phases 0-3 deg
    (:func:`~thermobearing.model.convergence.ensemble_features`): with the balanced rotor the raw-FFT
    defect-line amplitude moves by up to 20 % between phases 1 deg apart in the reference itself
    (0.039-0.051 mm/s), so one run's difference (9 % at phase 0) says nothing about the scheme;
    the means agree to 1 %."""
    from thermobearing.model.convergence import ensemble_features, reference_features

    p = with_overrides(preset(), temperature_K=100.0)
    ref = reference_features(p)
    fast = ensemble_features(p, {"numerics.time_step_s": 4e-6, "numerics.friction_regularization": "adaptive"})
    assert fast[0]["envelope_defect_frequency_Hz"] == ref[0]["envelope_defect_frequency_Hz"]

    def mean(runs, k):
        return float(np.mean([r[k] for r in runs]))

    assert abs(mean(fast, "mean_omega_o_rpm") - mean(ref, "mean_omega_o_rpm")) < 0.05
    for k in ("amp_1x_mm_s", "amp_2x_mm_s", "amp_defect_mm_s"):
        assert mean(fast, k) == pytest.approx(mean(ref, k), rel=0.05), k


def test_adaptive_friction_lifts_only_the_friction_step_limit():
    with pytest.raises(ParameterError):
        with_overrides(preset(), time_step_s=4e-6, friction_regularization="fixed")
    p = with_overrides(preset(), time_step_s=4e-6, friction_regularization="adaptive")
    assert p.numerics.time_step_s == 4e-6
    with pytest.raises(ParameterError, match="time_step_s"):  # the 25 kHz oscillation limit remains
        with_overrides(preset(), time_step_s=2e-5, friction_regularization="adaptive")
