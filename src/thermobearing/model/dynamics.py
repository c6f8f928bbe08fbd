"""Compiled right-hand side and fixed-step RK4 integrator (docs/model.rst §3-5 and 8).

Plain functions over arrays, compiled with numba (``cache=True``). The physical constants of one
run travel in a float64 vector ``c`` whose slots, like those of the state vector and of the record
columns, are the constants of :mod:`thermobearing.model.slots` (re-exported here: ``dynamics.C_WI``,
``dynamics.N_STATE`` ...); the driver :mod:`thermobearing.model.simulate` fills it. The state
vector is docs/model.rst §3's

    x = (y_i, z_i, vy_i, vz_i, y_o, z_o, vy_o, vz_o, theta_o, omega_o, theta_c)

Defect windows, crossings and impact pulses are the kernels of :mod:`thermobearing.model.impacts`
(:func:`new_events` is re-exported here); crossings are handled once per step, so results do not
depend on where the output samples fall (docs/model.rst §8, "Integrator and events").
The shaft angle is the exact integral of the speed profile (:func:`shaft_motion`), and a ball
spot's angle follows from the shaft and cage angles, so none of them adds a state entry.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from thermobearing.model import impacts, slots
from thermobearing.model._numba_cache import depends_on
from thermobearing.model.impacts import (_impacts, _mark_windows, _phi_direction, detect_impacts,  # noqa: F401
                                        new_events)
from thermobearing.model.slots import (CONTACT_CODES, C_BETA, C_CONTACT, C_CP, C_CR, C_D0, C_DI, C_DIST, C_DIST_N,
    C_DIST_OFF, C_DM, C_DO, C_EU0, C_FCENT, C_FE_CLEAR, C_FE_MODE, C_FP, C_G, C_JO, C_K, C_KP, C_MI, C_MO,
    C_MOMENT, C_MUT, C_N_DEF, C_PD2, C_PHE0, C_PROF_N, C_PROF_OFF, C_PSI_DIR, C_RACE_O, C_RHO_I, C_SHAPE,
    C_CT, C_SLIP_DT, C_SLIP_N, C_SLIP_OFF, C_SPIN_MODE, C_SPIN_SLIP, C_TAU, C_VEB, C_VEP, C_VEP_PER_N, C_WI, C_WO_PRESC,
    DEFECT_CODES, DIST_CODES, DIVERGED_NAN, DIVERGED_RANGE, D_CHI0, D_F_A, D_F_B, D_HALFW, D_H_A, D_H_B, D_INC,
    D_KIND, D_POS, D_RATIO, D_RHO, D_STRIDE, E_FIRST_A, E_FIRST_B, E_N_A, E_N_B, E_STRIDE, E_T_A, E_T_B, FE_CODES,
    KIND_BALL, KIND_INNER, KIND_OUTER, N_CONST, N_RECORD, N_STATE, OK, R_CONTACT, R_FPY, R_FPZ, R_QP, R_THO,
    R_VYI, R_VYO, R_VZI, R_VZO, R_WO, R_YI, R_YO, R_ZI, R_ZO, SHAPE_CODES, SPIN_CODES, THC, THO, TWO_PI, VYI, VYO,
    VZI, VZO, WO, YI, YO, ZI, ZO)  # noqa: F401  (the layout, re-exported)


@njit(cache=True, inline="always")
def _sigma(v):
    """Regularised sign v / sqrt(1 + v^2) of docs/model.rst §4."""
    return v / math.sqrt(1.0 + v * v)


@njit(cache=True, inline="always")
def omega_outer(x, c):
    """omega_o by spin mode: the state (eq 22), the prescribed law (section 10) or zero."""
    mode = c[C_SPIN_MODE]
    if mode == 0.0:
        return x[WO]
    if mode == 1.0:
        return c[C_WO_PRESC]
    return 0.0


@njit(cache=True)
def shaft_motion(t, c):
    """(angle, speed, acceleration) of the shaft at time t: constant speed, or the piecewise-linear
    profile of the table at C_PROF_OFF, integrated exactly (angle 0 at t = 0, speeds held outside)."""
    n = int(c[C_PROF_N])
    if n == 0:
        return c[C_WI] * t, c[C_WI], 0.0
    o = int(c[C_PROF_OFF])
    if t <= c[o]:
        return c[o + n] * t, c[o + n], 0.0
    if t >= c[o + n - 1]:
        return c[o + 3 * n - 1] + c[o + 2 * n - 1] * (t - c[o + n - 1]), c[o + 2 * n - 1], 0.0
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if c[o + mid] <= t:
            lo = mid
        else:
            hi = mid
    s = t - c[o + lo]
    w0 = c[o + n + lo]
    acc = (c[o + n + hi] - w0) / (c[o + hi] - c[o + lo])
    return c[o + 2 * n + lo] + w0 * s + 0.5 * acc * s * s, w0 + acc * s, acc


@njit(cache=True, inline="always")
def _slip(t, c):
    """Relative cage slip s(t), linear between the points of its table (held after the last)."""
    u = t / c[C_SLIP_DT]
    n = int(c[C_SLIP_N])
    i = int(u)
    if i >= n - 1:
        return c[int(c[C_SLIP_OFF]) + n - 1]
    o = int(c[C_SLIP_OFF]) + i
    return c[o] + (u - i) * (c[o + 1] - c[o])


@njit(cache=True, inline="always")
def _spin_at(x, c, wi):
    """omega_o at shaft speed wi: a prescribed spin scales with the shaft speed (section 10)."""
    wo = omega_outer(x, c)
    if c[C_SPIN_MODE] == 1.0 and c[C_PROF_N] > 0.0:
        wo *= wi / c[C_WI]
    return wo


@njit(cache=True, error_model="numpy")
def rhs(t, x, c, cos_j, sin_j, events, dx, ball_q):
    """dx/dt of docs/model.rst eqs 4-8, 16-17, 20-25; also returns (Q_p, F_pz, F_py) on the pedestal.

    ``cos_j, sin_j`` are cos and sin of the ball offsets 2 pi (j-1)/N; ``events`` holds the start
    times of each defect's latest impact pulses (``E_T_A``, ``E_T_B`` of each ``E_STRIDE`` row);
    ``ball_q`` receives Q_j (N).
    """
    th_s, _, _ = shaft_motion(t, c)
    phe = th_s + c[C_PHE0]
    return _rhs(t, x, c, cos_j, sin_j, events, dx, ball_q, math.cos(x[THC]), math.sin(x[THC]),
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


@njit(cache=True, inline="always")
def _wrap_pos(a):
    """Angle wrapped to [0, 2 pi)."""
    return a % TWO_PI


@njit(cache=True, error_model="numpy", inline="always")
def _rhs(t, x, c, cos_j, sin_j, events, dx, ball_q, ct, st, cphe, sphe):
    """:func:`rhs` with cos/sin of the cage angle (ct, st) and of the unbalance phase (cphe, sphe) given."""
    nb = cos_j.shape[0]
    yi, zi, vyi, vzi = x[YI], x[ZI], x[VYI], x[VZI]
    yo, zo, vyo, vzo = x[YO], x[ZO], x[VYO], x[VZO]
    tho, thc = x[THO], x[THC]
    wo = omega_outer(x, c)
    if c[C_PROF_N] > 0.0:
        th_s, wi, acc_s = shaft_motion(t, c)
        s2 = (wi / c[C_WI]) ** 2  # impact and centrifugal forces scale with the speed squared
        if c[C_SPIN_MODE] == 1.0:
            wo *= wi / c[C_WI]
    else:
        wi = c[C_WI]
        th_s, acc_s, s2 = wi * t, 0.0, 1.0
    wm = (wi * c[C_DI] + wo * c[C_DO]) / (2.0 * c[C_DM])  # eq 14
    ry, rz = yi - yo, zi - zo
    rvy, rvz = vyi - vyo, vzi - vzo
    K, beta, pd2 = c[C_K], c[C_BETA], c[C_PD2]
    rho_i = c[C_RHO_I]
    # Ball-raceway traction (section 4): the slip speeds are set by the kinematics, not the state.
    mut = c[C_MUT]
    f_ri = mut * _sigma((wm - wi) * c[C_DI] * 0.5 / c[C_VEB])
    f_ro = mut * _sigma((wm - wo) * c[C_DO] * 0.5 / c[C_VEB])
    # ball_q first holds the defect-window flags of each ball, then Q_j.
    if c[C_N_DEF] > 0.0:
        _mark_windows(c, ct, st, cos_j, sin_j, ry, rz, th_s, tho, thc, ball_q)
    else:
        for j in range(nb):
            ball_q[j] = 0.0
    # Distributed defect (section 6): a race profile r(angle on the race), tabulated at C_DIST_N
    # points, adds to the deformation; its slope times the ball's speed over the race to its rate.
    dist = c[C_DIST]
    m_tab, d_off, d_base, d_step, d_rate = 1.0, 0, 0.0, 0.0, 0.0
    if dist != 0.0:
        m_tab = c[C_DIST_N]
        d_off = int(c[C_DIST_OFF])
        to_index = m_tab / TWO_PI
        d_base = _wrap_pos(thc - (th_s if dist == 1.0 else tho)) * to_index
        d_step = m_tab / nb
        d_rate = (wm - wi if dist == 1.0 else wm - wo) * to_index
    fyi = 0.0
    fzi = 0.0
    fyo = 0.0
    fzo = 0.0
    torque = 0.0
    fcent = c[C_FCENT] * s2
    race_o = c[C_RACE_O]
    psi_dir = c[C_PSI_DIR] == 1.0
    for j in range(nb):
        cp = ct * cos_j[j] - st * sin_j[j]  # cos psi_j
        sp = st * cos_j[j] + ct * sin_j[j]  # sin psi_j
        flag = ball_q[j]
        ball_q[j] = 0.0
        if flag < 0.0:
            continue
        delta = ry * cp + rz * sp - pd2 - flag
        ddelta_race = 0.0
        if dist != 0.0:
            u = d_base + d_step * j
            if u >= m_tab:
                u -= m_tab
            i0 = int(u)
            i1 = i0 + 1 if i0 + 1 < m_tab else 0
            r0 = c[d_off + i0]
            dr = c[d_off + i1] - r0
            delta += r0 + (u - i0) * dr
            ddelta_race = dr * d_rate
        if delta <= 0.0 and fcent == 0.0:
            continue
        q = 0.0
        if delta > 0.0:
            sq = math.sqrt(delta)
            ddelta = rvy * cp + rvz * sp + wm * (rz * cp - ry * sp) + ddelta_race
            q = K * delta * sq + beta * 1.5 * K * sq * ddelta
            if q < 0.0:
                q = 0.0
        ball_q[j] = q
        if q == 0.0 and fcent == 0.0:
            continue
        cphi, sphi = cp, sp
        if not psi_dir:
            cphi, sphi = _phi_direction(ry, rz, rho_i, cp, sp)
        fr_i = f_ri * q
        fyi -= q * cp + fr_i * sp
        fzi -= q * sp - fr_i * cp
        qo = q + fcent
        fr_o = f_ro * q
        fyo += qo * cphi - fr_o * sphi
        fzo += qo * sphi + fr_o * cphi
        torque += fr_o * race_o
    # Unbalance force rotating with the shaft (section 5); under a speed profile also its
    # tangential part: the eccentric mass's inertia resists the acceleration, -m_i e_F d(omega_i)/dt
    # along the tangent t(phi_i) = (-sin, cos) (its reaction on the ring, as m_i e_F omega_i^2 is).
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
    if acc_s != 0.0:
        ft = c[C_MI] * e_f * acc_s
        fyi += ft * sphe
        fzi -= ft * cphe
    if c[C_N_DEF] > 0.0:
        dyi, dzi, dyo, dzo, dtq = _impacts(t, c, events, nb, th_s, tho, thc, s2)
        fyi += dyi
        fzi += dzi
        fyo += dyo
        fzo += dzo
        torque += dtq
    # Pedestal contact (eqs 23-25).
    eo = math.sqrt(yo * yo + zo * zo)
    qp = 0.0
    fp = 0.0
    ft = 0.0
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
        # Tangential damping at the fit (pedestal.tangential_damping_N_s_m): against the ring
        # centre's velocity along the bore, through the centre (no torque), so that it damps the
        # rolling pendulum, which has no slip for a slip damper to act on (docs/model.rst §10).
        if c[C_CT] != 0.0 and qp > 0.0:
            ft = c[C_CT] * (vzo * cpo - vyo * spo)
            fyo += ft * spo
            fzo -= ft * cpo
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
    if c[C_SLIP_N] > 0.0:
        dx[THC] = wm * (1.0 - _slip(t, c))
    else:
        dx[THC] = wm
    # Force of the ring on the pedestal, for the sensor model.
    if ft != 0.0:
        return qp, qp * spo + (fp + ft) * cpo, qp * cpo - (fp + ft) * spo
    return qp, qp * spo + fp * cpo, qp * cpo - fp * spo


@njit(cache=True, error_model="numpy")
def integrate(x, t0, n_steps, dt, steps_per_record, c, cos_j, sin_j, events, record, ball_record,
              limit_m):
    """Advance ``x`` in place by ``n_steps`` RK4 steps of ``dt`` from ``t0``.

    Writes one row of ``record`` (see R_*) every ``steps_per_record`` steps; rows hold the state at
    the end of each record interval and the interval means of the pedestal forces and contact
    fraction. ``events`` (``E_STRIDE`` entries per defect: latest pulse starts, impact counts,
    first impact times; see :func:`new_events`) is carried between calls. Returns (status, step
    index of failure).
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
    wi = c[C_WI]
    profile = c[C_PROF_N] > 0.0
    store_balls = ball_record.shape[0] > 0
    has_defects = c[C_N_DEF] > 0.0
    to_record = steps_per_record  # steps left to the next record row (a countdown, not a modulo)
    for s in range(n_steps):
        t = t0 + s * dt
        # Trigonometry once per step; the stages rotate from it (see _rotate).
        ct, st = math.cos(x[THC]), math.sin(x[THC])
        if profile:
            ths0, _, _ = shaft_motion(t, c)
            ths2, _, _ = shaft_motion(t + 0.5 * dt, c)
            ths1, _, _ = shaft_motion(t + dt, c)
        else:
            ths0, ths2, ths1 = wi * t, wi * (t + 0.5 * dt), wi * (t + dt)
        phe = ths0 + c[C_PHE0]
        cph, sph = math.cos(phe), math.sin(phe)
        cph2, sph2 = _rotate(cph, sph, ths2 - ths0)
        cph4, sph4 = _rotate(cph, sph, ths1 - ths0)
        qp, fz, fy = _rhs(t, x, c, cos_j, sin_j, events, k1, q, ct, st, cph, sph)
        for i in range(n):
            xs[i] = x[i] + 0.5 * dt * k1[i]
        c2, s2 = _rotate(ct, st, 0.5 * dt * k1[THC])
        qp2, fz2, fy2 = _rhs(t + 0.5 * dt, xs, c, cos_j, sin_j, events, k2, q, c2, s2, cph2, sph2)
        for i in range(n):
            xs[i] = x[i] + 0.5 * dt * k2[i]
        c3, s3 = _rotate(ct, st, 0.5 * dt * k2[THC])
        qp3, fz3, fy3 = _rhs(t + 0.5 * dt, xs, c, cos_j, sin_j, events, k3, q, c3, s3, cph2, sph2)
        for i in range(n):
            xs[i] = x[i] + dt * k3[i]
        c4, s4 = _rotate(ct, st, dt * k3[THC])
        qp4, fz4, fy4 = _rhs(t + dt, xs, c, cos_j, sin_j, events, k4, q, c4, s4, cph4, sph4)
        thc0 = x[THC]
        tho0 = x[THO]
        for i in range(n):
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        # Simpson weights of RK4 give the step mean of the pedestal forces.
        acc_qp += (qp + 2.0 * qp2 + 2.0 * qp3 + qp4) / 6.0
        acc_fz += (fz + 2.0 * fz2 + 2.0 * fz3 + fz4) / 6.0
        acc_fy += (fy + 2.0 * fy2 + 2.0 * fy3 + fy4) / 6.0
        if qp > 0.0:
            acc_contact += 1.0
        # Defect crossings start an impact pulse at the interpolated crossing time.
        if has_defects:
            detect_impacts(c, events, nb, t, dt, thc0, x[THC], tho0, x[THO], ths0, ths1)
        to_record -= 1
        if to_record == 0:
            to_record = steps_per_record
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
            if profile:
                _, wi_end, _ = shaft_motion(t + dt, c)
                record[row, R_WO] = _spin_at(x, c, wi_end)
            else:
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


# numba stamps a cached function with its own file only; these compile in the kernels of
# impacts.py and the constants of slots.py, and must go stale with them too.
for _kernel in (_sigma, omega_outer, shaft_motion, _slip, _spin_at, rhs, _rotate, _wrap_pos, _rhs, integrate):
    depends_on(_kernel, impacts, slots)
