"""Limits derived from a parameter set: the outer ring's mass and inertia, the RK4 step limit of its
stiffest mode (docs/model.rst §8) and the step a speed profile allows (docs/model.rst §6)."""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # annotations only: params imports this module
    from thermobearing.model.params import RunParams


def outer_ring_mass_inertia(p: "RunParams") -> tuple[float, float]:
    """Outer-ring mass m_o and polar inertia J_o (docs/model.rst §1).

    A hollow cylinder of OD d_0, bore D_2 (the shoulder) and width B: m_o = rho pi (d_0^2 - D_2^2) B / 4,
    J_o = m_o (d_0^2 + D_2^2) / 8, unless given in ``model``.
    """
    b = p.bearing
    d0, d2 = b.outer_diameter_m, b.outer_ring_bore_m
    m_o = p.model.outer_ring_mass_kg
    if m_o is None:
        m_o = p.bearing_material.density_kg_m3 * math.pi * (d0 * d0 - d2 * d2) * b.width_m / 4
    j_o = p.model.outer_ring_inertia_kg_m2
    if j_o is None:
        j_o = m_o * (d0 * d0 + d2 * d2) / 8
    return m_o, j_o


def ring_step_limit_s(p: "RunParams", contact_force_N: float | None = None) -> float:
    """Largest stable RK4 step (docs/model.rst §8).

    Two limits: the highest mode (outer ring between balls and pedestal, taken as 25 kHz, the
    design value f_max, or sqrt(2 k_p / m_o) if higher; abs(lambda dt) < 2.83 on the imaginary axis) and the regularised pedestal
    friction, a real eigenvalue f_p Q_p / (v_eps_p m_eff) with abs(lambda dt) < 2.78. The pedestal
    force is taken as 5 W (the rattling peaks seen at 600 K), which gives about 1.3 us for the
    paper's case; with ``numerics.friction_regularization = "adaptive"`` the regularisation keeps
    that eigenvalue stable at any step and only the oscillation limit remains. The 5 W figure is
    a design value: while the outer ring rattles (200-600 K under the ``"ei"`` unbalance law) Q_p
    peaks at 600-850 N (300 K) and above, where the fixed regularisation at 1 us is briefly outside RK4's real-axis stability
    region; the adaptive form does not have that weakness. Pedestal contact damping c_p adds the real eigenvalue c_p / m_o,
    the tangential damping c_t likewise c_t / m_o.
    """
    m_o, j_o = outer_ring_mass_inertia(p)
    # sqrt(2 k_p / m_o) is the outer ring between pedestal and balls (k_b <= k_p at kN loads); it
    # equals the design value for the paper's case and follows a user's stiffer pedestal.
    omega_max = max(2 * math.pi * 25e3, math.sqrt(2 * p.pedestal.contact_stiffness_N_m / m_o))
    dt_osc = 2.83 / omega_max
    r = p.bearing.outer_diameter_m / 2
    m_eff = 1.0 / (1.0 / m_o + r * r / j_o)
    q = 5.0 * p.static_load_N if contact_force_N is None else contact_force_N
    fp = p.pedestal.friction_coefficient
    adaptive = p.numerics.friction_regularization == "adaptive"
    dt_fric = math.inf if fp == 0 or adaptive or q == 0 else 2.78 * p.pedestal.friction_velocity_m_s * m_eff / (fp * q)
    # Contact damping c_p adds a real eigenvalue -c_p/m_o along the normal, the tangential damping
    # c_t one of -c_t/m_o along the bore (it acts through the ring centre: no torque).
    cp = max(p.pedestal.contact_damping_N_s_m, p.pedestal.tangential_damping_N_s_m)
    dt_damp = math.inf if cp == 0 else 2.78 * m_o / cp
    return min(dt_osc, dt_fric, dt_damp)


#: Fewest steps in which a ball may cross a localized defect window (docs/model.rst §8): fewer and the
#: loss of contact inside the window is not resolved by the fixed step.
MIN_STEPS_PER_WINDOW = 2.0


def speed_step_limit(p: "RunParams") -> tuple[float, str]:
    """Largest step that resolves every localized defect window at the run's highest speed.

    A ball crosses a race defect of width theta_s at the relative speed of the race and the cage
    (inner: omega_i - omega_m, outer: omega_m - omega_o), and a ball spot of width theta_b passes a
    race contact at the ball's spin relative to the cage, omega_b = (omega_i - omega_m) d_i / d_b
    (rolling, both rings turning). Each crossing must last at least :data:`MIN_STEPS_PER_WINDOW`
    steps. Returns (step limit in s, which window sets it); inf without localized defects or at rest.
    The outer ring's spin is taken as zero here (its few-percent shift does not matter for a bound).
    """
    b, d = p.bearing, p.defect
    w = p.operating.max_speed_rpm * 2 * math.pi / 60
    if w <= 0.0:
        return math.inf, ""
    d_i, d_o = b.inner_race_diameter_m, b.outer_race_diameter_m
    wm = w * d_i / (d_i + d_o)
    rates = {"inner": (w - wm, math.radians(d.size_deg), "the inner defect (defect.size_deg)"),
             "outer": (wm, math.radians(d.size_deg), "the outer defect (defect.size_deg)"),
             "ball": ((w - wm) * d_i / b.ball_diameter_m, math.radians(ball_spot_size_deg(p)),
                      "the ball spot (defect.ball_size_deg)")}
    best, what = math.inf, ""
    for kind in d.parts:
        rate, width, name = rates[kind]
        limit = width / rate / MIN_STEPS_PER_WINDOW
        if limit < best:
            best, what = limit, name
    return best, what


def ball_spot_size_deg(p: "RunParams") -> float:
    """The ball spot's angular width: ``defect.ball_size_deg``, or unset the chord of
    ``defect.size_deg`` on the inner race seen from the ball centre (2 theta_i, eq 13)."""
    d, b = p.defect, p.bearing
    if d.ball_size_deg is not None:
        return d.ball_size_deg
    ratio = b.inner_race_diameter_m / b.ball_diameter_m * math.sin(math.radians(d.size_deg) / 2)
    return 2 * math.degrees(math.asin(min(ratio, 1.0)))
