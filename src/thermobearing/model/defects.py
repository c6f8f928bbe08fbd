"""Tables of the defect models for the compiled right-hand side (docs/model.rst §3 and 6).

Pure functions of the parameters: the defect table (race defects and ball spots), the speed
profile and its exact shaft angle, the distributed race profile, the cage slip, the geometric
drops, and the impact summary read back from the integrator's events.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import signal

from thermobearing.model import dynamics as dyn
from thermobearing.model.kinematics import RPM
from thermobearing.model.params import RunParams, ball_spot_size_deg
from thermobearing.model.thermal import bearing_scale_for


def ball_spot_drops_m(p: RunParams) -> tuple[float, float]:
    """Ball-centre drop when a spot of half-angle a on the ball meets the inner and the outer race.

    The spot's edges, c = r_b sin a off the contact normal, rest on the race: h = r_b (1 - cos a)
    plus (inner race, convex) or minus (outer race, concave) the race's sagitta over c
    (option ``contact="geometric"``, docs/model.rst §6).
    """
    b = p.bearing
    s = bearing_scale_for(p)
    a = math.radians(ball_spot_size_deg(p)) / 2
    r_b, r_i, r_o = b.ball_diameter_m * s / 2, b.inner_race_diameter_m * s / 2, b.outer_race_diameter_m * s / 2
    chord = r_b * math.sin(a)
    cap = r_b * (1 - math.cos(a))
    return cap + r_i - math.sqrt(r_i**2 - chord**2), cap - (r_o - math.sqrt(r_o**2 - chord**2))


def speed_table(p: RunParams):
    """(times s, speeds rad/s, shaft angles rad at those times) of the speed profile, or None.

    The angle is the exact integral of the piecewise-linear speed, 0 at t = 0 (speed held before
    the first point and after the last).
    """
    pts = p.operating.speed_points()
    if pts is None:
        return None
    ts = np.asarray(pts[0], dtype=float)
    ws = np.asarray(pts[1], dtype=float) * RPM
    ang = np.empty_like(ts)
    ang[0] = ws[0] * ts[0]
    ang[1:] = ang[0] + np.cumsum(0.5 * (ws[1:] + ws[:-1]) * np.diff(ts))
    return ts, ws, ang


def shaft_motion_np(p: RunParams, t) -> tuple[np.ndarray, np.ndarray]:
    """Shaft angle (rad) and speed (rad/s) at times ``t``: what the integrator uses (numpy form)."""
    t = np.asarray(t, dtype=float)
    tab = speed_table(p)
    if tab is None:
        w = p.operating.speed_rpm * RPM
        return w * t, np.full_like(t, w)
    ts, ws, ang = tab
    w = np.interp(t, ts, ws)
    k = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, ts.size - 1)
    before = t < ts[0]
    s = t - ts[k]
    # angle = angle_k + w_k s + (w - w_k) s / 2 inside a segment (and after the last point, w = w_k)
    theta = ang[k] + 0.5 * (ws[k] + w) * s
    theta = np.where(before, ws[0] * t, theta)
    return theta, w


def race_profile_m(p: RunParams) -> np.ndarray | None:
    """The distributed defect's radial race profile r(angle) on its table grid, or None.

    Waviness: r = A cos(n angle). Roughness: orders 1..M with equal amplitudes sqrt(2/M) RMS and
    phases drawn with ``roughness_seed``, so that the profile's RMS is ``roughness_rms_m``. The
    table has at least 32 points per wavelength of the highest order (linear interpolation error
    below 0.5 % of the amplitude).
    """
    d = p.defect
    if d.distributed == "none":
        return None
    top = d.waviness_order if d.distributed == "waviness" else d.roughness_max_order
    m = max(4096, 32 * top)
    ang = 2 * np.pi * np.arange(m) / m
    if d.distributed == "waviness":
        return d.waviness_amplitude_m * np.cos(d.waviness_order * ang)
    rng = np.random.default_rng(d.roughness_seed)
    phases = rng.uniform(0.0, 2 * np.pi, top)
    spec = np.zeros(m // 2 + 1, dtype=complex)
    spec[1:top + 1] = 0.5 * m * d.roughness_rms_m * math.sqrt(2.0 / top) * np.exp(1j * phases)
    return np.fft.irfft(spec, n=m)


def geometric_drops_m(p: RunParams) -> tuple[float, float]:
    """Ball-centre drop h_i, h_o into the defect (docs/model.rst §6, option ``contact="geometric"``)."""
    b = p.bearing
    s = bearing_scale_for(p)
    half = math.radians(p.defect.size_deg) / 2
    r_b, r_i, r_o = b.ball_diameter_m * s / 2, b.inner_race_diameter_m * s / 2, b.outer_race_diameter_m * s / 2
    h_i = r_i * (1 - math.cos(half)) + r_b - math.sqrt(r_b**2 - (r_i * math.sin(half)) ** 2)
    h_o = r_b - math.sqrt(max(0.0, r_b**2 - (r_o * math.sin(half)) ** 2)) - r_o * (1 - math.cos(half))
    return h_i, h_o


#: Most points of the cage-slip table (its grid coarsens beyond, for very long runs).
MAX_SLIP_POINTS = 2_000_000


def cage_slip(p: RunParams):
    """(grid step s, relative slip values) of the ball set's random slip, or None without slip.

    A first-order (Ornstein-Uhlenbeck) process of correlation time ``model.cage_slip_time_s``,
    sampled at an eighth of it, zero mean, scaled to the RMS ``model.cage_slip_rms`` over the run:
    the random 1-2 % slip that makes real bearing signals cyclostationary rather than periodic
    (Randall & Antoni 2011), seeded by ``model.cage_slip_seed``.
    """
    m = p.model
    if m.cage_slip_rms == 0.0:
        return None
    step = max(m.cage_slip_time_s / 8, p.numerics.duration_s / MAX_SLIP_POINTS)
    n = int(math.ceil(p.numerics.duration_s / step)) + 2
    a = math.exp(-step / m.cage_slip_time_s)
    rng = np.random.default_rng(m.cage_slip_seed)
    w = rng.normal(0.0, 1.0, n)
    x = signal.lfilter([math.sqrt(1 - a * a)], [1.0, -a], w, zi=[a * w[0]])[0]
    x -= x.mean()
    x *= m.cage_slip_rms / max(np.sqrt(np.mean(x * x)), 1e-300)
    return step, x


def defect_rows(p: RunParams, dv) -> list[list[float]]:
    """The rows of the defect table of :mod:`thermobearing.model.dynamics` (``D_*`` columns), in the
    order inner defects, outer defects, ball spots; ``dv`` is the run's
    :class:`~thermobearing.model.simulate.Derived`."""
    d = p.defect
    h_in, h_out = geometric_drops_m(p)
    h_bi, h_bo = ball_spot_drops_m(p)
    half = math.radians(d.size_deg) / 2
    rows = []

    def row(kind, pos, halfw, inc, f_a, f_b=0.0, h_a=0.0, h_b=0.0, rho=0.0, chi0=0.0, ratio=0.0):
        r = [0.0] * dyn.D_STRIDE
        r[dyn.D_KIND], r[dyn.D_POS], r[dyn.D_HALFW], r[dyn.D_INC] = kind, pos, halfw, inc
        r[dyn.D_F_A], r[dyn.D_F_B], r[dyn.D_H_A], r[dyn.D_H_B] = f_a, f_b, h_a, h_b
        r[dyn.D_RHO], r[dyn.D_CHI0], r[dyn.D_RATIO] = rho, chi0, ratio
        rows.append(r)

    if "inner" in d.parts:
        for pos in (d.inner_position_deg, *d.inner_extra_positions_deg):
            row(dyn.KIND_INNER, math.radians(pos), half, dv.theta_i, dv.impact_inner_N, h_a=h_in)
    if "outer" in d.parts:
        rho_so = dv.d_o / 2 - dv.d_b / 2 * math.cos(dv.theta_o)
        for pos in (d.outer_position_deg, *d.outer_extra_positions_deg):
            row(dyn.KIND_OUTER, math.radians(pos), half, dv.theta_o, dv.impact_outer_N, h_a=h_out, rho=rho_so)
    a = math.radians(ball_spot_size_deg(p)) / 2
    for num in d.ball_numbers():
        row(dyn.KIND_BALL, float(num - 1), a, a, dv.impact_ball_inner_N, dv.impact_ball_outer_N, h_bi, h_bo,
            rho=dv.d_o / 2 - dv.d_b / 2 * math.cos(a), chi0=math.radians(d.ball_spot_angle_deg),
            ratio=dv.d_i / dv.d_b)
    return rows


def impact_summary(p: RunParams, events: np.ndarray) -> dict:
    """Impact counts and first/last impact times per kind from the integrator's ``events``.

    Keys ``n_impacts_K``, ``first_impact_K_s``, ``last_impact_K_s`` (NaN when none) for K = inner,
    outer (race defects, all of a race together), ball_on_inner and ball_on_outer (ball spots
    striking each race); ``n_impacts_ball`` counts both strikes of every spot.
    """
    kinds = ["inner"] * (1 + len(p.defect.inner_extra_positions_deg) if "inner" in p.defect.parts else 0)
    kinds += ["outer"] * (1 + len(p.defect.outer_extra_positions_deg) if "outer" in p.defect.parts else 0)
    kinds += ["ball"] * len(p.defect.ball_numbers())
    acc = {k: [0, math.inf, -1.0] for k in ("inner", "outer", "ball_on_inner", "ball_on_outer")}
    for i, kind in enumerate(kinds):
        e = i * dyn.E_STRIDE
        pulses = [("inner" if kind == "inner" else "outer", 0)] if kind != "ball" else \
            [("ball_on_inner", 0), ("ball_on_outer", 1)]
        for name, which in pulses:
            n_hit = int(events[e + dyn.E_N_A + which])
            if n_hit:
                a = acc[name]
                a[0] += n_hit
                a[1] = min(a[1], float(events[e + dyn.E_FIRST_A + which]))
                a[2] = max(a[2], float(events[e + dyn.E_T_A + which]))
    out = {}
    for name, (n_hit, first, last) in acc.items():
        out[f"n_impacts_{name}"] = n_hit
        out[f"first_impact_{name}_s"] = first if n_hit else math.nan
        out[f"last_impact_{name}_s"] = last if n_hit else math.nan
    out["n_impacts_ball"] = out["n_impacts_ball_on_inner"] + out["n_impacts_ball_on_outer"]
    return out
