"""Simulation driver: parameters in, labelled :class:`xarray.Dataset` out (docs/model.rst §1-9).

:func:`simulate` fills the constant vector of :mod:`thermobearing.model.dynamics`, sets the initial
state (section 9), integrates in chunks (so that a progress bar can run), decimates the 50 kHz
record to the output rate (section 8) and adds the pedestal accelerometer signal.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import sys
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy import signal

from thermobearing._version import __version__
from thermobearing.model import dynamics as dyn
from thermobearing.model.config import _toml_value, to_toml
from thermobearing.model.contact import hertz_constants_for, static_deflection
from thermobearing.model.decimation import decimate
from thermobearing.errors import DivergenceError, InputError
from thermobearing.model.kinematics import RPM, cage_speed, prescribed_spin_rad_s, race_frequencies
from thermobearing.model.params import (ParameterError, RunParams, outer_ring_mass_inertia,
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


def _decimate(x, factor, output):
    if factor == 1:
        return x
    if output == "sample":
        return x[factor - 1::factor]
    return decimate(x, factor)  # resample_poly's filter and "line" ends, only the kept samples computed


def pedestal_acceleration(force_N, fs_Hz, mass_kg, resonance_Hz, damping_ratio):
    """Vertical pedestal acceleration from the vertical contact force: a = s^2 F / (m (s^2 + 2 zeta w s + w^2)).

    A single-degree-of-freedom pedestal (the sensor model of issue 2), discretised with the
    bilinear transform, pre-warped at the resonance: the resonance is exact, and away from it the
    response is low by (w_n / w_warped)^2, 2.4 % for 3 kHz at the 50 kHz record rate. The filter
    starts in its steady state for the first force sample, so the static weight causes no start-up
    transient.
    """
    b, a, zi = _sensor_filter(float(fs_Hz), float(mass_kg), float(resonance_Hz), float(damping_ratio))
    out, _ = signal.lfilter(b, a, force_N, zi=zi * force_N[0])
    return out


@functools.lru_cache(maxsize=64)
def _sensor_filter(fs_Hz, mass_kg, resonance_Hz, damping_ratio):
    """(b, a, steady-state initial conditions per unit input) of :func:`pedestal_acceleration`
    (the same for every run of a sweep point's sensor: designed once)."""
    w = 2 * math.pi * resonance_Hz
    ww = 2 * fs_Hz * math.tan(w / (2 * fs_Hz)) if resonance_Hz < fs_Hz / 2 else w
    b, a = signal.bilinear([1.0 / mass_kg, 0.0, 0.0], [1.0, 2 * damping_ratio * ww, ww * ww], fs=fs_Hz)
    zi = signal.lfilter_zi(b, a)
    for arr in (b, a, zi):
        arr.setflags(write=False)
    return b, a, zi


def _var(data, dims, units, long_name):
    return xr.Variable(dims, data, attrs={"units": units, "long_name": long_name})


def simulate(p: RunParams, progress: bool | None = None, integrated=None) -> xr.Dataset:
    """Simulate one run of the model of docs/model.rst and return a labelled dataset.

    See :func:`simulate_unchecked` for the contents. Extreme but valid parameters that break the
    arithmetic (a singular filter, an overflow) become a one-line
    :class:`~thermobearing.errors.InputError`, and a result holding NaN or inf a
    :class:`~thermobearing.errors.DivergenceError`: never a traceback, never NaN in an output.
    ``integrated``: see :func:`simulate_unchecked`.
    """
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
    n = p.numerics
    record, balls, events, _ = integrate_record(p, dv, progress) if integrated is None else integrated
    fs_rec = n.record_rate_Hz
    t_rec = (np.arange(record.shape[0]) + 1) / fs_rec
    # Interval-mean accelerations: (v_k - v_{k-1}) / T_record is exact for each record interval.
    vel = record[:, [dyn.R_VYI, dyn.R_VZI, dyn.R_VYO, dyn.R_VZO]]
    acc = np.diff(np.vstack([np.zeros((1, 4)), vel]), axis=0) * fs_rec
    sens = p.sensor
    a_ped = pedestal_acceleration(record[:, dyn.R_FPZ], fs_rec, dv.pedestal_mass_kg, sens.resonance_Hz,
                                  sens.damping_ratio)
    factor = int(round(fs_rec / n.output_rate_Hz))
    time = t_rec[factor - 1::factor] if n.output == "sample" else t_rec[::factor]
    dec = _decimate(np.column_stack([record, acc, a_ped]), factor, n.output)[:time.size]
    # Contact force and contact fraction are non-negative interval means: a FIR would ring below
    # zero, so they are averaged over each output interval instead.
    n_blocks = record.shape[0] // factor
    for col in (dyn.R_QP, dyn.R_CONTACT):
        block = record[:n_blocks * factor, col].reshape(n_blocks, factor).mean(axis=1)
        dec[:min(n_blocks, time.size), col] = block[:time.size]
    a_out = dec[:, -1]
    rng = np.random.default_rng(sens.noise_seed)
    if sens.snr_dB is not None:
        sigma = np.sqrt(np.mean((a_out - a_out.mean()) ** 2)) / 10 ** (sens.snr_dB / 20)
        a_out = a_out + rng.normal(0.0, sigma, a_out.size)
    r = dyn
    na = dyn.N_RECORD
    v = {
        "y_inner": _var(dec[:, r.R_YI], "time", "m", "inner-ring horizontal displacement y_i"),
        "z_inner": _var(dec[:, r.R_ZI], "time", "m", "inner-ring vertical displacement z_i"),
        "vy_inner": _var(dec[:, r.R_VYI], "time", "m/s", "inner-ring horizontal velocity"),
        "vz_inner": _var(dec[:, r.R_VZI], "time", "m/s", "inner-ring vertical velocity"),
        "ay_inner": _var(dec[:, na], "time", "m/s^2", "inner-ring horizontal acceleration (record-interval mean)"),
        "az_inner": _var(dec[:, na + 1], "time", "m/s^2", "inner-ring vertical acceleration"),
        "y_outer": _var(dec[:, r.R_YO], "time", "m", "outer-ring horizontal displacement y_o"),
        "z_outer": _var(dec[:, r.R_ZO], "time", "m", "outer-ring vertical displacement z_o"),
        "vy_outer": _var(dec[:, r.R_VYO], "time", "m/s", "outer-ring horizontal velocity"),
        "vz_outer": _var(dec[:, r.R_VZO], "time", "m/s", "outer-ring vertical velocity"),
        "ay_outer": _var(dec[:, na + 2], "time", "m/s^2", "outer-ring horizontal acceleration"),
        "az_outer": _var(dec[:, na + 3], "time", "m/s^2", "outer-ring vertical acceleration"),
        "omega_o": _var(dec[:, r.R_WO], "time", "rad/s", "outer-ring spin speed omega_o"),
        "theta_o": _var(dec[:, r.R_THO], "time", "rad", "outer-ring spin angle theta_o"),
        "pedestal_force": _var(dec[:, r.R_QP], "time", "N",
                               "pedestal normal contact force Q_p (eq 24), mean over the output interval"),
        "pedestal_force_z": _var(dec[:, r.R_FPZ], "time", "N", "vertical force of the outer ring on the pedestal"),
        "pedestal_force_y": _var(dec[:, r.R_FPY], "time", "N", "horizontal force of the outer ring on the pedestal"),
        "pedestal_contact": _var(dec[:, r.R_CONTACT], "time", "1",
                                 "fraction of steps in pedestal contact over the output interval"),
        "pedestal_acceleration": _var(a_out, "time", "m/s^2", "pedestal vertical acceleration (sensor)"),
    }
    if n.store_ball_forces:
        bq = balls[factor - 1::factor] if n.output == "sample" else balls[::factor]
        v["ball_force"] = _var(bq[:time.size], ("time", "ball"), "N", "ball contact force Q_j at the sample instant")
    if n.keep_record:
        v["vz_inner_record"] = _var(record[:, r.R_VZI], "time_record", "m/s", "inner-ring vertical velocity, record rate")
        v["vz_outer_record"] = _var(record[:, r.R_VZO], "time_record", "m/s", "outer-ring vertical velocity, record rate")
        v["pedestal_acceleration_record"] = _var(a_ped, "time_record", "m/s^2",
                                                 "pedestal vertical acceleration, record rate, no noise")
    coords = {"time": _var(time, "time", "s", "time")}
    if n.keep_record:
        coords["time_record"] = _var(t_rec, "time_record", "s", "time at the internal record rate")
    if n.store_ball_forces:
        coords["ball"] = _var(np.arange(1, p.bearing.n_balls + 1), "ball", "1", "ball number j")
    th_s, w_s = shaft_motion_np(p, time)
    tach_on = np.mod(th_s, 2 * np.pi) < math.radians(sens.tachometer_pulse_deg)
    v["tachometer"] = _var(np.where(tach_on, sens.tachometer_high_V, 0.0), "time", "V",
                           "once-per-revolution tachometer (rising edge at shaft angle 0, 2 pi, ...)")
    v["shaft_angle"] = _var(th_s, "time", "rad", "shaft (inner-ring) angle, integrated speed profile")
    v["shaft_speed"] = _var(w_s, "time", "rad/s", "shaft (inner-ring) speed omega_i")
    ds = xr.Dataset(v, coords=coords)
    analysed = t_rec > n.settle_time_s
    mean_wo = float(np.mean(record[analysed, r.R_WO])) if analysed.any() else float(record[-1, r.R_WO])
    # Kinematic frequencies at the mean shaft speed after settling (the constant speed, or the
    # profile's mean: a profile's lines sweep, see the shaft_speed channel).
    t_an = t_rec[analysed] if analysed.any() else t_rec[-1:]
    mean_wi = float(np.mean(shaft_motion_np(p, t_an)[1]))
    f_in, f_out = race_frequencies(mean_wi, mean_wo, n_balls=p.bearing.n_balls, d_i=dv.d_i, d_o=dv.d_o)
    wm = cage_speed(mean_wi, mean_wo, dv.d_i, dv.d_o, dv.d_m)
    f_bsf = (mean_wi - wm) * dv.d_i / dv.d_b / (2 * np.pi)
    attrs = {f"param.{k}": (str(v).lower() if isinstance(v, bool) else _toml_value(v) if isinstance(v, tuple) else v)
             for k, v in p.flat().items()}
    attrs.update({
        "title": "thermobearing simulation", "thermobearing_version": __version__,
        "config_toml": to_toml(p, comments=False),
        "fit_clearance_m": dv.fit_clearance_m, "hertz_constant_N_m1_5": dv.hertz_K,
        "outer_ring_fit": ("interference: held line-to-line in the bore, no spin (model.interference_fit, "
                           "docs/model.rst §2)") if dv.ring_held else "clearance",
        "inner_mass_kg": dv.m_i, "outer_mass_kg": dv.m_o, "outer_inertia_kg_m2": dv.j_o,
        "impact_force_inner_N": dv.impact_inner_N, "impact_force_outer_N": dv.impact_outer_N,
        "impact_force_ball_inner_N": dv.impact_ball_inner_N, "impact_force_ball_outer_N": dv.impact_ball_outer_N,
        "mean_omega_o_rad_s": mean_wo, "mean_omega_o_rpm": mean_wo / RPM,
        "f_inner_defect_Hz": f_in, "f_outer_defect_Hz": f_out, "shaft_Hz": mean_wi / (2 * np.pi),
        "f_ball_spin_Hz": f_bsf, "f_ball_defect_Hz": 2 * f_bsf, "f_cage_Hz": wm / (2 * np.pi),
    })
    attrs.update(impact_summary(p, events))
    ds.attrs.update(attrs)
    return ds


def params_from_dataset(ds: xr.Dataset) -> RunParams:
    """Re-create the :class:`RunParams` of a simulation from its ``config_toml`` attribute."""
    from thermobearing.model.config import loads_toml

    return loads_toml(ds.attrs["config_toml"])


@xr.register_dataset_accessor("bearing")
class BearingRun:
    """``ds.bearing``: the result-object view of a simulation dataset (from :func:`simulate` or a file).

    ``ds.bearing.plot()`` (a matplotlib Figure; ``ds.bearing.plot("run.png")`` also writes it),
    ``ds.bearing.to_netcdf("run.nc")`` (atomic, no overwrite without ``overwrite=True``), ``ds.bearing.params()`` (the :class:`RunParams` that re-create it) and
    ``ds.bearing.features()`` (:func:`thermobearing.analysis.spectra.features`).
    """

    def __init__(self, ds: xr.Dataset):
        self._ds = ds

    def params(self) -> RunParams:
        """The :class:`RunParams` that re-create this run."""
        return params_from_dataset(self._ds)

    def features(self) -> dict:
        """Per-run summary (:func:`thermobearing.analysis.spectra.features`)."""
        from thermobearing.analysis.spectra import features

        return features(self._ds)

    def plot(self, path=None, overwrite: bool = False):
        """The run over time as a matplotlib Figure (:func:`thermobearing.model.plots.plot_run`);
        written to ``path`` too if given (an existing file only with ``overwrite=True``)."""
        from thermobearing.model.plots import plot_run

        return plot_run(self._ds, path, overwrite)

    def to_netcdf(self, path, overwrite: bool = False):
        """Write the dataset to ``path`` (NetCDF4, h5netcdf), atomically; returns the path."""
        from thermobearing.io.outputs import write_netcdf

        return write_netcdf(self._ds, path, overwrite)
