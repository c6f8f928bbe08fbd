"""Signs and directions of the force terms of docs/model.rst §4-6, read off the compiled
right-hand side, and the pedestal sensor filter against the analytic single-degree-of-freedom response."""
import math

import numpy as np
import pytest

from thermobearing.model import dynamics as dyn
from thermobearing.model.params import REFERENCE_NUMERICS, preset, with_overrides
from thermobearing.model.simulate import constants, derive, pedestal_acceleration

QUIET = {"gravity_m_s2": 0.0, "unbalance_mode": "constant", "unbalance_offset_m": 0.0, "traction_coefficient": 0.0,
         "contact_damping_s": 0.0, "initial_condition": "centred"}


def _rhs(p, x, t=0.0, t_in=-1e9, t_out=-1e9):
    """The right-hand side with the first defect's latest pulse started at t_in (inner) or t_out (outer)."""
    dv = derive(p)
    c = constants(p, dv)
    nb = p.bearing.n_balls
    off = 2 * np.pi * np.arange(nb) / nb
    dx = np.zeros(dyn.N_STATE)
    q = np.zeros(nb)
    events = dyn.new_events(c)
    events[dyn.E_T_A] = t_in if "inner" in p.defect.parts else t_out
    forces = dyn.rhs(t, x, c, np.cos(off), np.sin(off), events, dx, q)
    return dx, q, forces, c, dv


def test_inner_impact_pushes_the_inner_ring_inward_along_psi_si_minus_theta_i():
    p = with_overrides(preset(), {**QUIET, "defect": "inner"})
    x = np.zeros(dyn.N_STATE)
    t = 1.234e-3
    on, _, _, c, dv = _rhs(p, x, t=t, t_in=t - 1e-4)
    off, _, _, _, _ = _rhs(p, x, t=t)
    ang = c[dyn.N_CONST + dyn.D_POS] + dv.omega_i * t - dv.theta_i  # eqs 15-17
    kick = dv.impact_inner_N / dv.m_i
    np.testing.assert_allclose(on[[dyn.VYI, dyn.VZI]] - off[[dyn.VYI, dyn.VZI]],
                               [-kick * math.cos(ang), -kick * math.sin(ang)], rtol=1e-12)
    # After tau_imp the pulse is over.
    late, _, _, _, _ = _rhs(p, x, t=t, t_in=t - 5e-4)
    np.testing.assert_array_equal(late, off)


def test_outer_impact_pushes_the_outer_ring_outward_with_its_moment():
    p = with_overrides(preset(), {**QUIET, "defect": "outer"})
    x = np.zeros(dyn.N_STATE)
    x[dyn.THO] = 0.3
    on, _, _, c, dv = _rhs(p, x, t=0.01, t_out=0.01 - 1e-4)
    off, _, _, _, _ = _rhs(p, x, t=0.01)
    ang = c[dyn.N_CONST + dyn.D_POS] + 0.3 + dv.theta_o  # eqs 19-21: exit edge of the defect on the turned ring
    kick = dv.impact_outer_N / dv.m_o
    np.testing.assert_allclose(on[[dyn.VYO, dyn.VZO]] - off[[dyn.VYO, dyn.VZO]],
                               [kick * math.cos(ang), kick * math.sin(ang)], rtol=1e-12)
    moment = dv.impact_outer_N * c[dyn.N_CONST + dyn.D_RHO] * math.sin(dv.theta_o) / dv.j_o  # eq 22
    assert on[dyn.WO] - off[dyn.WO] == pytest.approx(moment, rel=1e-12)
    assert on[dyn.WO] - off[dyn.WO] > 0


def test_pedestal_contact_pushes_up_and_friction_opposes_the_spin():
    # The literal eq 25 (fixed v_eps_p = 5 mm/s): the reference scheme's friction regularisation.
    p = with_overrides(preset(), {**QUIET, "defect": "none", "spin_mode": "dynamic", **REFERENCE_NUMERICS})
    dv = derive(p)
    cr = dv.fit_clearance_m / 2
    x = np.zeros(dyn.N_STATE)
    x[dyn.ZO] = x[dyn.ZI] = -cr - 10e-6  # resting 10 um into the bore bottom, balls unloaded
    x[dyn.WO] = 1.0  # spinning forward
    dx, q, (qp, fpz, fpy), c, _ = _rhs(p, x)
    assert np.all(q == 0)
    assert qp == pytest.approx(2.5e8 * 10e-6, rel=1e-12)  # eq 24
    assert dx[dyn.VZO] == pytest.approx(qp / dv.m_o, rel=1e-12)  # pushed up, towards O
    r = c[dyn.C_D0] / 2
    fp = 0.2 * qp * (1.0 * r / 5e-3) / math.sqrt(1 + (1.0 * r / 5e-3) ** 2)  # eq 25, v_t = omega_o r
    assert dx[dyn.WO] == pytest.approx(-fp * r / dv.j_o, rel=1e-12)  # eq 22: the bore brakes the spin
    # At the bottom the tangent t(phi_o = -90 deg) is +Y, so the friction on the ring points to -Y.
    assert dx[dyn.VYO] == pytest.approx(-fp / dv.m_o, rel=1e-9)
    assert fpz == pytest.approx(-qp, rel=1e-9)  # the ring presses the pedestal down


def test_hertz_contact_pushes_the_rings_apart():
    p = with_overrides(preset(), {**QUIET, "defect": "none"})
    dv = derive(p)
    pd2 = p.bearing.internal_clearance_m * dv.scale / 2
    x = np.zeros(dyn.N_STATE)
    x[dyn.ZI] = -(pd2 + 3e-6)  # inner ring 3 um into the ball at 270 deg (ball 7 of 8 at theta_c = 0)
    dx, q, _, c, _ = _rhs(p, x)
    psi = 2 * np.pi * np.arange(8) / 8
    delta = x[dyn.ZI] * np.sin(psi) - pd2  # section 4 deformation
    expected = c[dyn.C_K] * np.clip(delta, 0, None) ** 1.5
    assert q[6] == pytest.approx(c[dyn.C_K] * (3e-6) ** 1.5, rel=1e-12)
    np.testing.assert_allclose(q, expected, rtol=1e-12)
    lift = float(np.sum(-expected * np.sin(psi)))
    assert lift > 0
    assert dx[dyn.VZI] == pytest.approx(lift / dv.m_i, rel=1e-12)  # inner ring pushed up
    assert dx[dyn.VZO] == pytest.approx(-lift / dv.m_o, rel=1e-3)  # outer ring pushed down (phi_j ~ psi_j)
    assert abs(dx[dyn.VYI]) < 1e-9 * abs(dx[dyn.VZI])  # symmetric about the vertical


@pytest.mark.parametrize("f_Hz", [300.0, 3000.0, 8000.0])
def test_sensor_filter_matches_the_sdof_response(f_Hz):
    fs, m, fn, zeta, f0 = 50000.0, 0.075, 3000.0, 0.05, 10.0
    t = np.arange(int(0.5 * fs)) / fs
    a = pedestal_acceleration(f0 * np.sin(2 * np.pi * f_Hz * t), fs, m, fn, zeta)
    w, wn = 2 * np.pi * f_Hz, 2 * np.pi * fn
    analytic = f0 * w * w / (m * math.hypot(wn * wn - w * w, 2 * zeta * wn * w))
    steady = a[len(a) // 2:]
    # Bilinear transform pre-warped at the resonance: exact there; elsewhere the warping costs
    # (w_n / w_warped)^2 - 1 = -2.4 % at fs / f_n = 16.7.
    warp = (wn / (2 * fs * math.tan(wn / (2 * fs)))) ** 2
    rel = 1e-3 if f_Hz == fn else 3e-3
    expected = analytic if f_Hz == fn else analytic * warp
    assert np.max(np.abs(steady)) == pytest.approx(expected, rel=rel)


def test_unbalance_under_acceleration_is_the_reaction_of_the_eccentric_mass():
    # A rotor whose centre of mass sits e_F from the ring centre at the shaft angle phi: Newton
    # gives m_i r_i'' = F_ext - m_i d2/dt2 (e_F u(phi)) = F_ext + m_i e_F (w^2 u(phi) - w' t(phi)),
    # so while the shaft speeds up the inertia of the eccentric mass pulls the ring backwards
    # along the tangent (docs/model.rst §3, §5). Rings centred, balls and bore out of contact.
    e = 1e-4
    p = with_overrides(preset(), {**QUIET, "defect": "none", "unbalance_offset_m": e, "speed_profile": "ramp",
                                  "speed_rpm": 600.0, "ramp_end_rpm": 3000.0, "ramp_start_s": 0.0,
                                  "ramp_duration_s": 0.1})
    x = np.zeros(dyn.N_STATE)
    t = 0.0321
    dx, q, (qp, _, _), c, _ = _rhs(p, x, t=t)
    assert np.all(q == 0) and qp == 0
    th, w, acc = dyn.shaft_motion(t, c)
    assert acc == pytest.approx((3000.0 - 600.0) * 2 * math.pi / 60 / 0.1, rel=1e-12)
    u, tang = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
    np.testing.assert_allclose(dx[[dyn.VYI, dyn.VZI]], e * (w * w * u - acc * tang), rtol=1e-12)
    # Decelerating, the tangential part turns over.
    p_down = with_overrides(p, speed_rpm=3000.0, ramp_end_rpm=600.0)
    dx, _, _, c, _ = _rhs(p_down, x, t=t)
    th, w, acc = dyn.shaft_motion(t, c)
    assert acc < 0
    u, tang = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
    np.testing.assert_allclose(dx[[dyn.VYI, dyn.VZI]], e * (w * w * u - acc * tang), rtol=1e-12)
