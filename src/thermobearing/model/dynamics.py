"""Compiled right-hand side and fixed-step RK4 integrator (docs/model.rst §3-6 and 8).

Plain functions over arrays, compiled with numba (``cache=True``). The physical constants of one
run travel in a float64 vector ``c`` whose slots are the module constants ``C_*``; the driver
:mod:`thermobearing.model.simulate` fills it. The state vector is docs/model.rst §3's

    x = (y_i, z_i, vy_i, vz_i, y_o, z_o, vy_o, vz_o, theta_o, omega_o, theta_c)

Defect crossings, impact pulses and contact states are handled once per step, so results do not
depend on where the output samples fall (docs/model.rst §8, "Integrator and events").
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

# --- state slots (docs/model.rst §3) ---
YI, ZI, VYI, VZI, YO, ZO, VYO, VZO, THO, WO, THC = range(11)
N_STATE = 11

# --- constant slots ---
(C_MI, C_MO, C_JO, C_K, C_BETA, C_PD2, C_RHO_I, C_WI, C_DI, C_DO, C_DM, C_RACE_O, C_D0, C_CR,
 C_KP, C_CP, C_FP, C_VEP, C_MUT, C_VEB, C_G, C_FE_MODE, C_EU0, C_PHE0, C_FE_CLEAR,
 C_SPIN_MODE, C_WO_PRESC, C_DEFECT, C_HALFW, C_PSI_SI0, C_PHI_SO0, C_THI, C_THO_INC, C_FIMP_IN,
 C_FIMP_OUT, C_TAU, C_SHAPE, C_CONTACT, C_H_IN, C_H_OUT, C_RHO_SO, C_MOMENT, C_FCENT,
 C_PSI_DIR, C_SPIN_SLIP, C_VEP_PER_N) = range(46)
N_CONST = 46

DEFECT_CODES = {"none": 0, "inner": 1, "outer": 2}
SPIN_CODES = {"dynamic": 0, "prescribed": 1, "fixed": 2}
FE_CODES = {"ei": 0, "clearance": 1, "constant": 2}
SHAPE_CODES = {"rect": 0, "halfsine": 1}
CONTACT_CODES = {"lose": 0, "geometric": 1}

# --- record columns at the internal record rate ---
(R_YI, R_ZI, R_VYI, R_VZI, R_YO, R_ZO, R_VYO, R_VZO, R_THO, R_WO, R_QP, R_FPZ, R_FPY,
 R_CONTACT) = range(14)
N_RECORD = 14

# --- status codes returned by integrate ---
OK, DIVERGED_NAN, DIVERGED_RANGE = 0, 1, 2

TWO_PI = 2.0 * math.pi


@njit(cache=True, inline="always")
def _wrap(a):
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % TWO_PI - math.pi


@njit(cache=True, inline="always")
def _sigma(v):
    """Regularised sign v / sqrt(1 + v^2) of docs/model.rst §4."""
    return v / math.sqrt(1.0 + v * v)


@njit(cache=True, inline="always")
def _pulse(t, t0, tau, shape):
    """Unit-impulse-area-preserving pulse factor: 1 (rect) or (pi/2) sin (halfsine) inside [t0, t0 + tau)."""
    s = t - t0
    if s < 0.0 or s >= tau:
        return 0.0
    if shape == 0:
        return 1.0
    return 0.5 * math.pi * math.sin(math.pi * s / tau)


@njit(cache=True, inline="always")
def _phi_direction(ry, rz, rho_i, cp, sp):
    """(cos phi_j, sin phi_j): direction O_o -> B_j (eqs 11-12, sign-safe form), without trigonometry."""
    by = ry + rho_i * cp
    bz = rz + rho_i * sp
    inv = 1.0 / math.sqrt(by * by + bz * bz)
    return by * inv, bz * inv


@njit(cache=True, inline="always")
def omega_outer(x, c):
    """omega_o by spin mode: the state (eq 22), the prescribed law (section 10) or zero."""
    mode = c[C_SPIN_MODE]
    if mode == 0.0:
        return x[WO]
    if mode == 1.0:
        return c[C_WO_PRESC]
    return 0.0


@njit(cache=True, error_model="numpy")
def rhs(t, x, c, cos_j, sin_j, t_in, t_out, dx, ball_q):
    """dx/dt of docs/model.rst eqs 4-8, 16-17, 20-25; also returns (Q_p, F_pz, F_py) on the pedestal.

    ``cos_j, sin_j`` are cos and sin of the ball offsets 2 pi (j-1)/N; ``t_in, t_out`` the start
    times of the latest inner and outer impact pulses; ``ball_q`` receives Q_j (N).
    """
    phe = c[C_WI] * t + c[C_PHE0]
    return _rhs(t, x, c, cos_j, sin_j, t_in, t_out, dx, ball_q, math.cos(x[THC]), math.sin(x[THC]),
                math.cos(phe), math.sin(phe))


@njit(cache=True, inline="always")
def _rotate(c0, s0, d):
    """cos and sin of (a + d) from those of a by Taylor series to d^5: the error is below d^6/720,
    1e-22 at the paper's step (d ~ 2.5e-4 rad) and 2e-11 at |d| = 0.05 (1e5 rpm at 4 us). This
    saves the integrator 12 of its 16 trigonometric calls per step."""
    d2 = d * d
    cd = 1.0 - 0.5 * d2 + d2 * d2 / 24.0
    sd = d * (1.0 - d2 / 6.0 + d2 * d2 / 120.0)
    return c0 * cd - s0 * sd, s0 * cd + c0 * sd


@njit(cache=True, error_model="numpy", inline="always")
def _rhs(t, x, c, cos_j, sin_j, t_in, t_out, dx, ball_q, ct, st, cphe, sphe):
    """:func:`rhs` with cos/sin of the cage angle (ct, st) and of the unbalance phase (cphe, sphe) given."""
    nb = cos_j.shape[0]
    yi, zi, vyi, vzi = x[YI], x[ZI], x[VYI], x[VZI]
    yo, zo, vyo, vzo = x[YO], x[ZO], x[VYO], x[VZO]
    tho, thc = x[THO], x[THC]
    wi = c[C_WI]
    wo = omega_outer(x, c)
    wm = (wi * c[C_DI] + wo * c[C_DO]) / (2.0 * c[C_DM])  # eq 14
    ry, rz = yi - yo, zi - zo
    rvy, rvz = vyi - vyo, vzi - vzo
    K, beta, pd2 = c[C_K], c[C_BETA], c[C_PD2]
    rho_i = c[C_RHO_I]
    # Ball-raceway traction (section 4): the slip speeds are set by the kinematics, not the state.
    mut = c[C_MUT]
    f_ri = mut * _sigma((wm - wi) * c[C_DI] * 0.5 / c[C_VEB])
    f_ro = mut * _sigma((wm - wo) * c[C_DO] * 0.5 / c[C_VEB])
    defect = c[C_DEFECT]
    halfw = c[C_HALFW]
    psi_si = c[C_PSI_SI0] + wi * t
    phi_so = c[C_PHI_SO0] + tho
    # Wrapped once here; per ball only a conditional shift remains (offsets lie in [0, 2 pi)).
    a_in = _wrap(thc - psi_si) if defect == 1.0 else 0.0
    a_out = _wrap(thc - phi_so) if defect == 2.0 else 0.0
    step = TWO_PI / nb
    geometric = c[C_CONTACT] == 1.0
    fyi = 0.0
    fzi = 0.0
    fyo = 0.0
    fzo = 0.0
    torque = 0.0
    fcent = c[C_FCENT]
    race_o = c[C_RACE_O]
    psi_dir = c[C_PSI_DIR] == 1.0
    for j in range(nb):
        cp = ct * cos_j[j] - st * sin_j[j]  # cos psi_j
        sp = st * cos_j[j] + ct * sin_j[j]  # sin psi_j
        delta = ry * cp + rz * sp - pd2
        # The direction phi_j is needed only near the outer defect or when the ball carries load:
        # most balls are unloaded, and skipping them saves a square root and a division each.
        have_phi = False
        cphi, sphi = cp, sp
        in_window = False
        if defect == 1.0:
            w = a_in + step * j
            if w >= math.pi:
                w -= TWO_PI
            in_window = abs(w) < halfw
            if in_window and geometric:
                delta -= c[C_H_IN]
                in_window = False
        elif defect == 2.0:
            w0 = a_out + step * j
            if w0 >= math.pi:
                w0 -= TWO_PI
            if abs(w0) < halfw + 0.05:  # only near the defect is the exact phi_j needed
                if not psi_dir:
                    cphi, sphi = _phi_direction(ry, rz, rho_i, cp, sp)
                have_phi = True
                dphi = math.atan2(cphi * sp - sphi * cp, cphi * cp + sphi * sp)
                in_window = abs(_wrap(w0 - dphi)) < halfw
                if in_window and geometric:
                    delta -= c[C_H_OUT]
                    in_window = False
        q = 0.0
        if delta > 0.0 and not in_window:
            sq = math.sqrt(delta)
            ddelta = rvy * cp + rvz * sp + wm * (rz * cp - ry * sp)
            q = K * delta * sq + beta * 1.5 * K * sq * ddelta
            if q < 0.0:
                q = 0.0
        ball_q[j] = q
        if in_window or (q == 0.0 and fcent == 0.0):
            continue
        if not have_phi and not psi_dir:
            cphi, sphi = _phi_direction(ry, rz, rho_i, cp, sp)
        fr_i = f_ri * q
        fyi -= q * cp + fr_i * sp
        fzi -= q * sp - fr_i * cp
        qo = q + fcent
        fr_o = f_ro * q
        fyo += qo * cphi - fr_o * sphi
        fzo += qo * sphi + fr_o * cphi
        torque += fr_o * race_o
    # Unbalance force rotating with the shaft (section 5).
    mode = c[C_FE_MODE]
    if mode == 0.0:
        e_f = math.sqrt(yi * yi + zi * zi) + c[C_EU0]
    elif mode == 1.0:
        e_f = c[C_FE_CLEAR] + c[C_EU0]
    else:
        e_f = c[C_EU0]
    fe = c[C_MI] * e_f * wi * wi
    fyi += fe * cphe
    fzi += fe * sphe
    # Impact pulses (eqs 15, 19): inward on the inner ring, outward on the outer ring.
    if defect == 1.0:
        amp = c[C_FIMP_IN] * _pulse(t, t_in, c[C_TAU], c[C_SHAPE])
        if amp != 0.0:
            ang = psi_si - c[C_THI]
            fyi -= amp * math.cos(ang)
            fzi -= amp * math.sin(ang)
    elif defect == 2.0:
        amp = c[C_FIMP_OUT] * _pulse(t, t_out, c[C_TAU], c[C_SHAPE])
        if amp != 0.0:
            ang = phi_so + c[C_THO_INC]
            fyo += amp * math.cos(ang)
            fzo += amp * math.sin(ang)
            torque += c[C_MOMENT] * amp * c[C_RHO_SO] * math.sin(c[C_THO_INC])
    # Pedestal contact (eqs 23-25).
    eo = math.sqrt(yo * yo + zo * zo)
    qp = 0.0
    fp = 0.0
    cpo = 1.0
    spo = 0.0
    if eo >= c[C_CR] and eo > 0.0:
        cpo, spo = yo / eo, zo / eo
        deo = vyo * cpo + vzo * spo
        qp = c[C_KP] * (eo - c[C_CR]) + c[C_CP] * deo
        if qp < 0.0:
            qp = 0.0
        # C_SPIN_SLIP = 0 leaves a prescribed spin out of the slip: that spin is taken as rolling.
        vt = vzo * cpo - vyo * spo + c[C_SPIN_SLIP] * wo * c[C_D0] * 0.5
        # Adaptive regularisation (numerics.friction_regularization = "adaptive"): v_eps grows with
        # Q_p so that the friction eigenvalue f_p Q_p / (v_eps m_eff) stays inside RK4's stability
        # region at the chosen step (docs/model.rst §8); C_VEP_PER_N is 0 for the fixed form.
        vep = c[C_VEP]
        vep_q = c[C_VEP_PER_N] * qp
        if vep_q > vep:
            vep = vep_q
        fp = c[C_FP] * qp * _sigma(vt / vep)
        fyo += -qp * cpo + fp * spo
        fzo += -qp * spo - fp * cpo
        torque -= fp * c[C_D0] * 0.5
    g = c[C_G]
    dx[YI] = vyi
    dx[ZI] = vzi
    dx[VYI] = fyi / c[C_MI]
    dx[VZI] = fzi / c[C_MI] - g
    dx[YO] = vyo
    dx[ZO] = vzo
    dx[VYO] = fyo / c[C_MO]
    dx[VZO] = fzo / c[C_MO] - g
    dx[THO] = wo
    dx[WO] = torque / c[C_JO] if c[C_SPIN_MODE] == 0.0 else 0.0
    dx[THC] = wm
    # Force of the ring on the pedestal, for the sensor model.
    return qp, qp * spo + fp * cpo, qp * cpo - fp * spo


@njit(cache=True, error_model="numpy")
def _crossing(thc0, thc1, ref0, ref1, nb, direction):
    """Index of the ball whose angle relative to a moving reference crosses 0 in this step, or -1.

    ``direction`` +1: from - to + (outer defect); -1: from + to - (inner defect, docs/model.rst §6).
    Returns (ball, fraction of the step at the crossing). The outer crossing is taken on the ball
    azimuth psi_j rather than phi_j of eqs 11-12: they differ by at most e_io / rho_i ~ 2e-3 rad, a
    start-time offset under 20 us against tau_imp = 400 us, and the rate is unaffected; the
    contact-loss window itself uses the exact phi_j.
    """
    base0 = _wrap(thc0 - ref0)
    base1 = _wrap(thc1 - ref1)
    step = TWO_PI / nb
    for j in range(nb):
        w0 = base0 + step * j
        if w0 >= math.pi:
            w0 -= TWO_PI
        w1 = base1 + step * j
        if w1 >= math.pi:
            w1 -= TWO_PI
        if abs(w1 - w0) < math.pi:
            if (direction < 0 and w0 > 0.0 and w1 <= 0.0) or (direction > 0 and w0 < 0.0 and w1 >= 0.0):
                return j, w0 / (w0 - w1)
    return -1, 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _rk4_step(t, h, x, xs, k1, k2, k3, k4, q, c, cos_j, sin_j, t_in, t_out):
    """One classical RK4 step of ``h`` from ``t``, ``x`` updated in place.

    Returns the Simpson (RK4-weight) means over the step of Q_p, F_pz and F_py and whether the
    first stage was in pedestal contact.
    """
    n = x.shape[0]
    wi = c[C_WI]
    # Trigonometry once per step; the stages rotate from it (see _rotate).
    ct, st = math.cos(x[THC]), math.sin(x[THC])
    phe = wi * t + c[C_PHE0]
    cph, sph = math.cos(phe), math.sin(phe)
    cph2, sph2 = _rotate(cph, sph, 0.5 * wi * h)
    cph4, sph4 = _rotate(cph, sph, wi * h)
    qp, fz, fy = _rhs(t, x, c, cos_j, sin_j, t_in, t_out, k1, q, ct, st, cph, sph)
    for i in range(n):
        xs[i] = x[i] + 0.5 * h * k1[i]
    c2, s2 = _rotate(ct, st, 0.5 * h * k1[THC])
    qp2, fz2, fy2 = _rhs(t + 0.5 * h, xs, c, cos_j, sin_j, t_in, t_out, k2, q, c2, s2, cph2, sph2)
    for i in range(n):
        xs[i] = x[i] + 0.5 * h * k2[i]
    c3, s3 = _rotate(ct, st, 0.5 * h * k2[THC])
    qp3, fz3, fy3 = _rhs(t + 0.5 * h, xs, c, cos_j, sin_j, t_in, t_out, k3, q, c3, s3, cph2, sph2)
    for i in range(n):
        xs[i] = x[i] + h * k3[i]
    c4, s4 = _rotate(ct, st, h * k3[THC])
    qp4, fz4, fy4 = _rhs(t + h, xs, c, cos_j, sin_j, t_in, t_out, k4, q, c4, s4, cph4, sph4)
    for i in range(n):
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return ((qp + 2.0 * qp2 + 2.0 * qp3 + qp4) / 6.0, (fz + 2.0 * fz2 + 2.0 * fz3 + fz4) / 6.0,
            (fy + 2.0 * fy2 + 2.0 * fy3 + fy4) / 6.0, qp > 0.0)


@njit(cache=True, error_model="numpy")
def integrate(x, t0, n_steps, dt, steps_per_record, c, cos_j, sin_j, events, record, ball_record,
              limit_m):
    """Advance ``x`` in place by ``n_steps`` RK4 steps of ``dt`` from ``t0``.

    Writes one row of ``record`` (see R_*) every ``steps_per_record`` steps; rows hold the state at
    the end of each record interval and the interval means of the pedestal forces and contact
    fraction. ``events`` = [t_in, t_out, n_inner_impacts, n_outer_impacts, t_first_in,
    t_first_out] is carried between calls. Returns (status, step index of failure).
    """
    n = x.shape[0]
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xs = np.empty(n)
    nb = cos_j.shape[0]
    q = np.empty(nb)
    acc_qp = 0.0
    acc_fz = 0.0
    acc_fy = 0.0
    acc_contact = 0.0
    row = 0
    defect = c[C_DEFECT]
    wi = c[C_WI]
    store_balls = ball_record.shape[0] > 0
    for s in range(n_steps):
        t = t0 + s * dt
        t_in, t_out = events[0], events[1]
        thc0 = x[THC]
        tho0 = x[THO]
        qp_m, fz_m, fy_m, touch = _rk4_step(t, dt, x, xs, k1, k2, k3, k4, q, c, cos_j, sin_j, t_in, t_out)
        acc_qp += qp_m
        acc_fz += fz_m
        acc_fy += fy_m
        if touch:
            acc_contact += 1.0
        # Defect crossings start an impact pulse at the interpolated crossing time.
        if defect == 1.0:
            j, frac = _crossing(thc0, x[THC], c[C_PSI_SI0] + wi * t, c[C_PSI_SI0] + wi * (t + dt), nb, -1)
            if j >= 0:
                events[0] = t + frac * dt
                events[2] += 1.0
                if events[4] < 0.0:
                    events[4] = events[0]
        elif defect == 2.0:
            j, frac = _crossing(thc0, x[THC], c[C_PHI_SO0] + tho0, c[C_PHI_SO0] + x[THO], nb, 1)
            if j >= 0:
                events[1] = t + frac * dt
                events[3] += 1.0
                if events[5] < 0.0:
                    events[5] = events[1]
        if (s + 1) % steps_per_record == 0:
            finite = True
            for i in range(n):
                if not math.isfinite(x[i]):
                    finite = False
            if not finite:
                return DIVERGED_NAN, s
            ri = math.sqrt((x[YI] - x[YO]) ** 2 + (x[ZI] - x[ZO]) ** 2)
            ro = math.sqrt(x[YO] ** 2 + x[ZO] ** 2)
            if ri > limit_m or ro > c[C_CR] + limit_m:
                return DIVERGED_RANGE, s
            record[row, R_YI] = x[YI]
            record[row, R_ZI] = x[ZI]
            record[row, R_VYI] = x[VYI]
            record[row, R_VZI] = x[VZI]
            record[row, R_YO] = x[YO]
            record[row, R_ZO] = x[ZO]
            record[row, R_VYO] = x[VYO]
            record[row, R_VZO] = x[VZO]
            record[row, R_THO] = x[THO]
            record[row, R_WO] = omega_outer(x, c)
            inv = 1.0 / steps_per_record
            record[row, R_QP] = acc_qp * inv
            record[row, R_FPZ] = acc_fz * inv
            record[row, R_FPY] = acc_fy * inv
            record[row, R_CONTACT] = acc_contact * inv
            if store_balls:
                for j in range(nb):
                    ball_record[row, j] = q[j]
            acc_qp = 0.0
            acc_fz = 0.0
            acc_fy = 0.0
            acc_contact = 0.0
            row += 1
    return OK, n_steps
