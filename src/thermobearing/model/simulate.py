"""Simulation driver: parameters in, labelled :class:`xarray.Dataset` out (docs/model.rst §1-9).

:func:`simulate` fills the constant vector of :mod:`thermobearing.model.dynamics`, sets the initial
state (section 9) and integrates in chunks (so that a progress bar can run);
:func:`thermobearing.model.assembly.assemble` then decimates the 50 kHz record to the output rate
(section 8) and adds the pedestal accelerometer signal. The assembly's names
(:func:`pedestal_acceleration`, :func:`params_from_dataset`, the ``ds.bearing`` accessor) are
re-exported here.
"""
from __future__ import annotations

import dataclasses
import math
import sys
from dataclasses import dataclass

import numpy as np
import xarray as xr

from thermobearing.model import dynamics as dyn
from thermobearing.model.assembly import (BearingRun, _decimate, _sensor_filter, _var, assemble,  # noqa: F401
                                          params_from_dataset, pedestal_acceleration)
from thermobearing.model.contact import hertz_constants_for, static_deflection
from thermobearing.errors import DivergenceError, InputError
from thermobearing.model.kinematics import RPM, cage_speed, prescribed_spin_rad_s
from thermobearing.model.params import (ParameterError, RunParams, check_run_params, outer_ring_mass_inertia,
                                        ring_step_limit_s)
from thermobearing.model.thermal import bearing_scale_for, fit_clearance_for
from thermobearing.model.defects import (cage_slip, defect_rows, geometric_drops_m, impact_summary,  # noqa: F401
                                         race_profile_m, shaft_motion_np, speed_table)

#: Bound on abs(lambda dt) kept by the adaptive friction regularisation (RK4 real-axis limit 2.78).
#: At 2.0 RK4 damps the friction mode by 3 per step; a bound of 2.5 damps it by only 1.5, which
#: shows in regular motion (measured at 100 K, 4 us: the 2x line 6 % and the defect line 9 % off the
#: 1 us reference, against 0.2 % and 1 % at 2.0).
ADAPTIVE_STABILITY = 2.0
#: Largest excursion (m) beyond the clearances before a run counts as diverged.
DIVERGENCE_LIMIT_M = 5e-4


@dataclass(frozen=True)
class Derived:
    """Quantities derived from the parameters of one run, at its temperature (SI)."""

    scale: float  # s_T
    fit_clearance_m: float  # delta_0'
    d_i: float
    d_o: float
    d_m: float
    d_b: float
    hertz_K: float
    m_i: float
    m_o: float
    j_o: float
    omega_i: float  # shaft speed; under a speed profile its highest (reference) speed
    omega_o_nominal: float  # prescribed value, or 0 for the dynamic and fixed modes
    theta_i: float  # eq 13 inclination (rad)
    theta_o: float  # eq 18 inclination (rad)
    impact_inner_N: float
    impact_outer_N: float
    impact_ball_inner_N: float  # ball spot striking the inner race
    impact_ball_outer_N: float  # ... the outer race
    sag_m: float  # static relative deflection under W
    pedestal_mass_kg: float
    #: delta_0' < 0 (an interference fit) with model.interference_fit = "held": the ring sits
    #: line-to-line in the bore (radial room 0) and does not spin.
    ring_held: bool = False

    @property
    def radial_room_m(self) -> float:
        """delta_0' / 2, the ring's radial room in the bore (eqs 23-24); 0 for a held ring."""
        return max(self.fit_clearance_m, 0.0) / 2


def derive(p: RunParams) -> Derived:
    """Evaluate the derived constants of docs/model.rst §1, 2, 4, 6 and 10 for one run."""
    b, op, d = p.bearing, p.operating, p.defect
    s = bearing_scale_for(p)
    d_i, d_o = b.inner_race_diameter_m * s, b.outer_race_diameter_m * s
    d_m, d_b = b.pitch_diameter_m * s, b.ball_diameter_m * s
    _, _, k = hertz_constants_for(p)
    m_i = p.rotor_mass_kg
    m_o, j_o = outer_ring_mass_inertia(p)
    # Under a speed profile the constants are those at its highest speed (the reference speed);
    # the integrator scales the speed-dependent forces from there (docs/model.rst §3).
    omega_i = op.max_speed_rpm * RPM
    mode = p.model.spin_mode
    omega_o = float(prescribed_spin_rad_s(_at_constant_speed(p, op.max_speed_rpm))) if mode == "prescribed" else 0.0
    half = math.radians(d.size_deg) / 2
    sin_i, sin_o = d_i / d_b * math.sin(half), d_o / d_b * math.sin(half)
    if sin_o >= 1.0:
        raise ParameterError(f"defect.size_deg = {d.size_deg:g} is not allowed: a ball of {d_b * 1e3:.3g} mm "
                             f"cannot span it (must be < {2 * math.degrees(math.asin(d_b / d_o)):.3g})")
    th_i, th_o = math.asin(sin_i), math.asin(sin_o)
    omega_m = cage_speed(omega_i, omega_o, d_i, d_o, d_m)
    if p.model.eq14_literal:
        omega_m *= s
    m_b = p.bearing_material.density_kg_m3 * math.pi * b.ball_diameter_m**3 / 6
    m_imp_i = m_b if d.impact_mass == "ball" else m_i
    m_imp_o = m_b if d.impact_mass == "ball" else m_o
    # eqs 15 and 19; d_i and d_o already carry s_T.
    f_in = m_imp_i * (omega_i - omega_m) ** 2 * d_i * math.cos(half) / (2 * math.cos(th_i))
    f_out = m_imp_o * (omega_m - omega_o) ** 2 * d_o * math.cos(half) / (2 * math.cos(th_o))
    # Ball spot (section 6): rolling gives the spot's edge the speed v = omega_b r_b of the race
    # surface relative to the cage, on a path of radius r_b: the m v^2 / r of eqs 15 and 19 with the
    # inclination equal to half the spot angle, whose cosines cancel.
    omega_b = (omega_i - omega_m) * d_i / d_b
    m_imp_bi = m_b if d.impact_mass == "ball" else m_i
    m_imp_bo = m_b if d.impact_mass == "ball" else m_o
    f_bi = m_imp_bi * omega_b**2 * d_b / 2
    f_bo = m_imp_bo * omega_b**2 * d_b / 2
    if p.model.gravity_m_s2 > 0:
        sag = static_deflection(m_i * p.model.gravity_m_s2, stiffness=k, n_balls=b.n_balls,
                                clearance_m=b.internal_clearance_m * s)["deflection_m"]
    else:
        sag = 0.0
    ped = p.pedestal
    bore = b.outer_diameter_m + ped.fit_clearance_m
    m_p = p.sensor.mass_kg
    if m_p is None:
        m_p = p.pedestal_material.density_kg_m3 * math.pi * (ped.outer_diameter_m**2 - bore**2) * ped.width_m / 4
    fit = float(fit_clearance_for(p))
    held = fit < 0.0
    if held and p.model.interference_fit == "refuse":
        raise ParameterError(
            f"operating.temperature_K = {op.temperature_K:g} is not allowed with model.interference_fit = 'refuse': "
            f"the fit clearance delta_0' is {fit * 1e6:.3g} um there (an interference fit, eq 2); it closes at "
            f"{fit_closing_temperature_K(p):.4g} K, so allowed: temperature_K above that, or interference_fit = 'held' "
            "(docs/model.rst §2)")
    return Derived(scale=s, fit_clearance_m=fit, ring_held=held, d_i=d_i, d_o=d_o, d_m=d_m, d_b=d_b,
                   hertz_K=k, m_i=m_i, m_o=m_o, j_o=j_o, omega_i=omega_i, omega_o_nominal=omega_o,
                   theta_i=th_i, theta_o=th_o, impact_inner_N=f_in, impact_outer_N=f_out,
                   impact_ball_inner_N=f_bi, impact_ball_outer_N=f_bo, sag_m=sag,
                   pedestal_mass_kg=m_p)


def fit_closing_temperature_K(p: RunParams) -> float:
    """The temperature below which delta_0'(T) < 0 (eq 2), or nan when the fit does not close above 1 K."""
    from scipy.optimize import brentq

    t0 = p.pedestal.reference_temperature_K

    def f(t):
        return float(fit_clearance_for(p, t))

    if f(t0) < 0.0 or f(1.0) >= 0.0:
        return float("nan") if f(t0) >= 0.0 else t0
    return float(brentq(f, 1.0, t0, xtol=1e-6))


def _at_constant_speed(p: RunParams, speed_rpm: float) -> RunParams:
    """``p`` at the constant shaft speed ``speed_rpm`` (for the constants given at a reference speed)."""
    if p.operating.speed_profile == "constant" and p.operating.speed_rpm == speed_rpm:
        return p
    op = dataclasses.replace(p.operating, speed_profile="constant", speed_rpm=speed_rpm)
    return dataclasses.replace(p, operating=op)


def constants(p: RunParams, dv: Derived) -> np.ndarray:
    """The constant vector ``c`` of :func:`thermobearing.model.dynamics.rhs`."""
    b, ped, m, d = p.bearing, p.pedestal, p.model, p.defect
    s = dv.scale
    c = np.zeros(dyn.N_CONST)
    c[dyn.C_MI], c[dyn.C_MO], c[dyn.C_JO] = dv.m_i, dv.m_o, dv.j_o
    c[dyn.C_K], c[dyn.C_BETA], c[dyn.C_PD2] = dv.hertz_K, m.contact_damping_s, b.internal_clearance_m * s / 2
    c[dyn.C_RHO_I] = (dv.d_i + dv.d_b) / 2
    c[dyn.C_WI] = dv.omega_i
    c[dyn.C_DI], c[dyn.C_DO] = dv.d_i, dv.d_o
    c[dyn.C_DM] = dv.d_m / s if m.eq14_literal else dv.d_m
    c[dyn.C_RACE_O] = (dv.d_m + dv.d_b) / 2  # eq 22 lever arm
    c[dyn.C_D0] = b.outer_diameter_m * s
    c[dyn.C_CR] = dv.radial_room_m
    c[dyn.C_KP], c[dyn.C_CP] = ped.contact_stiffness_N_m, ped.contact_damping_N_s_m
    c[dyn.C_CT] = ped.tangential_damping_N_s_m
    c[dyn.C_FP], c[dyn.C_VEP] = ped.friction_coefficient, ped.friction_velocity_m_s
    c[dyn.C_MUT] = min(m.traction_coefficient, m.friction_limit)
    c[dyn.C_VEB] = m.traction_velocity_m_s
    c[dyn.C_G] = m.gravity_m_s2
    c[dyn.C_FE_MODE] = dyn.FE_CODES[m.unbalance_mode]
    c[dyn.C_EU0], c[dyn.C_PHE0] = m.unbalance_offset_m, math.radians(m.unbalance_phase_deg)
    c[dyn.C_FE_CLEAR] = dv.radial_room_m + b.internal_clearance_m * s / 2
    # A held ring (an interference fit, model.interference_fit) does not spin in any mode.
    spin_mode = "fixed" if dv.ring_held else m.spin_mode
    c[dyn.C_SPIN_MODE] = dyn.SPIN_CODES[spin_mode]
    c[dyn.C_WO_PRESC] = dv.omega_o_nominal
    c[dyn.C_TAU] = d.impact_duration_s
    c[dyn.C_SHAPE] = dyn.SHAPE_CODES[d.impulse_shape]
    c[dyn.C_CONTACT] = dyn.CONTACT_CODES[d.contact]
    c[dyn.C_MOMENT] = 1.0 if d.impact_moment else 0.0
    if m.ball_centrifugal:
        m_b = p.bearing_material.density_kg_m3 * math.pi * dv.d_b**3 / 6
        omega_m = cage_speed(dv.omega_i, dv.omega_o_nominal, dv.d_i, dv.d_o, dv.d_m)
        c[dyn.C_FCENT] = m_b * omega_m**2 * dv.d_m / 2
    c[dyn.C_PSI_DIR] = 1.0 if m.outer_contact_direction == "psi" else 0.0
    if p.numerics.friction_regularization == "adaptive":
        # The friction acts on the slip through the ring's mass and, where the spin is a state
        # (eq 22), its inertia too; a prescribed or fixed spin leaves only the mass.
        m_eff = 1.0 / (1.0 / dv.m_o + (b.outer_diameter_m * s / 2) ** 2 / dv.j_o) if spin_mode == "dynamic" \
            else dv.m_o
        c[dyn.C_VEP_PER_N] = ped.friction_coefficient * p.numerics.time_step_s / (ADAPTIVE_STABILITY * m_eff)
    c[dyn.C_SPIN_SLIP] = 0.0 if (spin_mode == "prescribed" and m.prescribed_spin_slip == "rolling") else 1.0
    rows = defect_rows(p, dv)
    tables = [np.asarray(rows, dtype=float).ravel()]
    c[dyn.C_N_DEF] = len(rows)
    offset = dyn.N_CONST + tables[0].size
    tab = speed_table(p)
    if tab is not None:
        c[dyn.C_PROF_N], c[dyn.C_PROF_OFF] = tab[0].size, offset
        tables.append(np.concatenate(tab))
        offset += tables[-1].size
    prof = race_profile_m(p)
    if prof is not None:
        c[dyn.C_DIST] = dyn.DIST_CODES[d.distributed_race]
        c[dyn.C_DIST_N], c[dyn.C_DIST_OFF] = prof.size, offset
        tables.append(prof)
        offset += prof.size
    slip = cage_slip(p)
    if slip is not None:
        c[dyn.C_SLIP_DT] = slip[0]
        c[dyn.C_SLIP_N], c[dyn.C_SLIP_OFF] = slip[1].size, offset
        tables.append(slip[1])
    return np.concatenate([c, *tables])


def initial_state(p: RunParams, dv: Derived) -> np.ndarray:
    """Initial state of docs/model.rst §9 (``paper``, ``static``) or all zero (``centred``)."""
    x = np.zeros(dyn.N_STATE)
    cr = dv.radial_room_m
    ic = p.model.initial_condition
    if ic == "paper":
        x[dyn.YO] = cr
    elif ic == "static":
        x[dyn.ZO] = -cr - (dv.m_i + dv.m_o) * p.model.gravity_m_s2 / p.pedestal.contact_stiffness_N_m
    if ic != "centred":
        x[dyn.YI], x[dyn.ZI] = x[dyn.YO], x[dyn.ZO] - dv.sag_m
    x[dyn.WO] = dv.omega_o_nominal
    return x


def _progress(total_s, enabled):
    if enabled is None:
        enabled = total_s > 3.0 and sys.stderr.isatty()
    if not enabled:
        return None
    from tqdm import tqdm
    return tqdm(total=round(total_s, 6), unit="sim s", desc="simulate", file=sys.stderr,
                bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} sim s [{elapsed}<{remaining}]")


def integrate_record(p: RunParams, dv: Derived | None = None, progress: bool | None = None):
    """Run the compiled integrator; returns (record, ball_record, events, x_final).

    ``record`` has one row per internal record interval (columns ``dynamics.R_*``).
    Raises :class:`~thermobearing.errors.DivergenceError` with the time and a suggestion.
    """
    dv = dv or derive(p)
    n = p.numerics
    c = constants(p, dv)
    x = initial_state(p, dv)
    dt = n.time_step_s
    spr = int(round(1.0 / (dt * n.record_rate_Hz)))
    n_rows = int(round(n.duration_s * n.record_rate_Hz))
    nb = p.bearing.n_balls
    offsets = 2 * np.pi * np.arange(nb) / nb
    cos_j, sin_j = np.cos(offsets), np.sin(offsets)
    record = np.empty((n_rows, dyn.N_RECORD))
    balls = np.empty((n_rows if n.store_ball_forces else 0, nb))
    events = dyn.new_events(c)
    limit = divergence_limit_m(p)
    rows_per_chunk = max(1, int(round(0.02 * n.record_rate_Hz)))
    bar = _progress(n.duration_s, progress)
    try:
        row = 0
        while row < n_rows:
            rows = min(rows_per_chunk, n_rows - row)
            t0 = row * spr * dt
            status, s = dyn.integrate(x, t0, rows * spr, dt, spr, c, cos_j, sin_j, events,
                                      record[row:row + rows], balls[row:row + rows] if balls.size else balls,
                                      limit)
            if status != dyn.OK:
                raise divergence_error(p, status, t0 + (s + 1) * dt)
            row += rows
            if bar is not None:
                bar.update(rows / n.record_rate_Hz)
    finally:
        if bar is not None:
            bar.close()
    return record, balls, events, x


def _runaway_message(p: RunParams, t_fail: float, limit: float) -> str:
    """One line for a ring that left the clearance with a stable step: the model's motion, not the step.

    The step has passed the RK4 stability check of docs/model.rst §8; a smaller one runs away at
    the same time (measured: mu_t = 0.1 at 300 K leaves at 0.1232 s with 1 us and 0.1227 s with 0.5 us).
    """
    m = p.model
    head = (f"the model ran away at t = {t_fail:.6f} s: a ring moved more than {limit * 1e3:.2g} mm beyond its "
            f"clearance. This is the modelled motion, not the step (numerics.time_step_s = "
            f"{p.numerics.time_step_s:g} s is within the stability limit of docs/model.rst §8; a smaller one "
            "runs away too)")
    if m.traction_coefficient > 0.01:
        return (head + f": model.traction_coefficient = {m.traction_coefficient:g} drags the outer ring forward "
                "with about 100 times a real running torque and drives a dry-friction whirl (docs/model.rst §4); "
                "the default 0.002 matches a catalogue running torque")
    if m.spin_mode == "prescribed" and m.prescribed_spin_slip == "sliding":
        return (head + ": model.prescribed_spin_slip = \"sliding\" lets the imposed spin feed a whirl "
                "(docs/model.rst §10); the default \"rolling\" does not")
    return head + ": check the parameters that feed energy into the rings (traction, unbalance, impact mass)"


def divergence_limit_m(p: RunParams) -> float:
    """Excursion beyond the clearances (m) at which :func:`integrate_record` stops a run."""
    return DIVERGENCE_LIMIT_M + p.bearing.internal_clearance_m


def divergence_error(p: RunParams, status: int, t_fail: float) -> DivergenceError:
    """The one-line error of a run whose integration stopped with ``status`` at ``t_fail`` (s).

    NaN, or a step beyond the RK4 stability limit, is the step's fault; a ring that leaves its
    clearance with a stable step is the modelled motion (:func:`_runaway_message`).
    """
    limit = divergence_limit_m(p)
    if status == dyn.DIVERGED_NAN or p.numerics.time_step_s > ring_step_limit_s(p):
        what = "NaN or inf in the state" if status == dyn.DIVERGED_NAN else \
            f"a ring moved more than {limit * 1e3:.2g} mm beyond its clearance"
        return DivergenceError(
            f"integration diverged at t = {t_fail:.6f} s ({what}); reduce numerics.time_step_s "
            f"(now {p.numerics.time_step_s:g} s) or raise pedestal.friction_velocity_m_s (now "
            f"{p.pedestal.friction_velocity_m_s:g} m/s)")
    return DivergenceError(_runaway_message(p, t_fail, limit))


def simulate(p: RunParams, progress: bool | None = None, integrated=None) -> xr.Dataset:
    """Simulate one run of the model of docs/model.rst and return a labelled dataset.

    See :func:`simulate_unchecked` for the contents. Extreme but valid parameters that break the
    arithmetic (a singular filter, an overflow) become a one-line
    :class:`~thermobearing.errors.InputError`, and a result holding NaN or inf a
    :class:`~thermobearing.errors.DivergenceError`: never a traceback, never NaN in an output.
    ``integrated``: see :func:`simulate_unchecked`.
    """
    check_run_params(p)
    try:
        ds = simulate_unchecked(p, progress, integrated)
    except (ArithmeticError, np.linalg.LinAlgError) as exc:
        msg = " ".join(str(exc).split())
        raise InputError(f"these parameters make the computation fail ({type(exc).__name__}: {msg}); "
                         "check extreme values") from None
    for name, var in ds.data_vars.items():
        if not np.all(np.isfinite(var.values)):
            raise DivergenceError(f"the result holds NaN or inf in {name}: the parameters are outside what the "
                                  "model can integrate; check extreme values")
    return ds


def simulate_unchecked(p: RunParams, progress: bool | None = None, integrated=None) -> xr.Dataset:
    """Simulate one run of the model of docs/model.rst and return a labelled dataset.

    Parameters
    ----------
    p : RunParams
        Validated parameters, e.g. ``with_overrides(preset("paper2021"), temperature_K=600)``.
    progress : bool, optional
        Show a progress bar; default: when stderr is a terminal and the run lasts over 3 s.
    integrated : tuple, optional
        The output of :func:`integrate_record` for ``p`` when it was already integrated (by the
        batched integrator :mod:`thermobearing.model.batch`); None integrates here.

    Returns
    -------
    xarray.Dataset
        Ring displacements (m), velocities (m/s), accelerations (m/s^2), ``omega_o`` (rad/s),
        ``theta_o`` (rad), pedestal force (N) and pedestal acceleration (m/s^2) at
        ``numerics.output_rate_Hz`` on ``time`` (s); every parameter and the package version in
        the attributes (``config_toml`` re-creates the run, see :func:`params_from_dataset`).
    """
    dv = derive(p)
    record, balls, events, _ = integrate_record(p, dv, progress) if integrated is None else integrated
    return assemble(p, dv, record, balls, events)
