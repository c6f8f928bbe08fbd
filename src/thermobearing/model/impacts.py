"""Compiled defect kernels: contact-loss windows, defect crossings and impact pulses (docs/model.rst §6).

A localized defect (race defect or ball spot, one row of the defect table in the constant vector
``c``, :mod:`thermobearing.model.slots`) acts on the dynamics in two ways: a ball inside its window
loses contact (or, with ``model.contact_model = "geometric"``, drops by the defect's depth), and a
ball or spot crossing it starts an impact pulse. The right-hand side of
:mod:`thermobearing.model.dynamics` calls :func:`_mark_windows` and :func:`_impacts` at every stage;
its integrator calls :func:`detect_impacts` once per step, so the results do not depend on where
the output samples fall (docs/model.rst §8, "Integrator and events").
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from thermobearing.model import slots
from thermobearing.model._numba_cache import depends_on
from thermobearing.model.slots import (C_CONTACT, C_MOMENT, C_N_DEF, C_PSI_DIR, C_RHO_I, C_SHAPE, C_TAU, D_CHI0,
    D_F_A, D_F_B, D_HALFW, D_H_A, D_H_B, D_INC, D_KIND, D_POS, D_RATIO, D_RHO, D_STRIDE, E_FIRST_A, E_FIRST_B,
    E_N_A, E_STRIDE, E_T_A, E_T_B, KIND_BALL, KIND_INNER, KIND_OUTER, N_CONST, TWO_PI)


@njit(cache=True, inline="always")
def _wrap(a):
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % TWO_PI - math.pi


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


@njit(cache=True, error_model="numpy", inline="always")
def _mark_windows(c, ct, st, cos_j, sin_j, ry, rz, th_s, tho, thc, flags):
    """flags[j]: 0 in contact, -1 contact lost inside a defect window, > 0 the geometric drop (m).

    One pass per defect over the balls (docs/model.rst §6): race windows on wrap(psi_j - psi_si)
    (inner) or wrap(phi_j - phi_so) (outer, exact phi_j only near the window), a ball spot's
    windows on its angle chi from the inner-race contact (inner race at chi = 0, outer at pi).
    """
    nb = cos_j.shape[0]
    for j in range(nb):
        flags[j] = 0.0
    ndef = int(c[C_N_DEF])
    if ndef == 0:
        return
    geometric = c[C_CONTACT] == 1.0
    psi_dir = c[C_PSI_DIR] == 1.0
    rho_i = c[C_RHO_I]
    step = TWO_PI / nb
    for k in range(ndef):
        b = N_CONST + k * D_STRIDE
        kind = c[b + D_KIND]
        halfw = c[b + D_HALFW]
        if kind == KIND_BALL:
            j = int(c[b + D_POS])
            chi = c[b + D_CHI0] + (th_s - thc) * c[b + D_RATIO]
            # The nearest contact: chi = 2 m pi (inner race) or (2 m + 1) pi (outer race).
            k = math.floor(chi / math.pi + 0.5)
            if abs(chi - k * math.pi) >= halfw:
                continue
            h = c[b + D_H_A] if k % 2.0 == 0.0 else c[b + D_H_B]
            if not geometric:
                flags[j] = -1.0
            elif flags[j] >= 0.0:
                flags[j] += h
            continue
        # Window widths are below the ball spacing, so only the ball nearest the defect can be in it.
        # Unwrapped: the nearest ball's index and offset follow from one floor, without fmod.
        a = thc - c[b + D_POS] - (th_s if kind == KIND_INNER else tho)
        j0 = int(math.floor(0.5 - a / step))
        w = a + step * j0  # in [-step/2, step/2]
        j = j0 % nb
        if kind == KIND_OUTER:
            if abs(w) >= halfw + 0.05:
                continue
            if not psi_dir:  # the window is on phi_j of eqs 11-12, not psi_j
                cp = ct * cos_j[j] - st * sin_j[j]
                sp = st * cos_j[j] + ct * sin_j[j]
                cphi, sphi = _phi_direction(ry, rz, rho_i, cp, sp)
                w = _wrap(w - math.atan2(cphi * sp - sphi * cp, cphi * cp + sphi * sp))
        if abs(w) < halfw:
            if not geometric:
                flags[j] = -1.0
            elif flags[j] >= 0.0:
                flags[j] += c[b + D_H_A]


@njit(cache=True, error_model="numpy", inline="always")
def _impacts(t, c, events, nb, th_s, tho, thc, s2):
    """Forces (inner y, z; outer y, z) and moment of the impact pulses active at t."""
    # Impact pulses (eqs 15, 19 and their ball-spot analogue): inward on the inner ring, outward on
    # the outer ring, along the inclined line from the ball centre to the exit edge.
    tau, shape = c[C_TAU], c[C_SHAPE]
    fyi = 0.0
    fzi = 0.0
    fyo = 0.0
    fzo = 0.0
    torque = 0.0
    for k in range(int(c[C_N_DEF])):
        b = N_CONST + k * D_STRIDE
        e = k * E_STRIDE
        kind = c[b + D_KIND]
        amp_a = c[b + D_F_A] * s2 * _pulse(t, events[e + E_T_A], tau, shape)
        amp_b = 0.0
        psi_b = 0.0
        if kind == KIND_BALL:
            amp_b = c[b + D_F_B] * s2 * _pulse(t, events[e + E_T_B], tau, shape)
            psi_b = thc + TWO_PI * c[b + D_POS] / nb
        if amp_a != 0.0:
            if kind == KIND_INNER:
                ang = c[b + D_POS] + th_s - c[b + D_INC]
            elif kind == KIND_BALL:
                ang = psi_b - c[b + D_INC]
            else:
                ang = c[b + D_POS] + tho + c[b + D_INC]
            if kind == KIND_OUTER:
                fyo += amp_a * math.cos(ang)
                fzo += amp_a * math.sin(ang)
                torque += c[C_MOMENT] * amp_a * c[b + D_RHO] * math.sin(c[b + D_INC])
            else:
                fyi -= amp_a * math.cos(ang)
                fzi -= amp_a * math.sin(ang)
        if amp_b != 0.0:
            ang = psi_b + c[b + D_INC]
            fyo += amp_b * math.cos(ang)
            fzo += amp_b * math.sin(ang)
            torque += c[C_MOMENT] * amp_b * c[b + D_RHO] * math.sin(c[b + D_INC])
    return fyi, fzi, fyo, fzo, torque


@njit(cache=True, error_model="numpy")
def _crossing(thc0, thc1, ref0, ref1, nb, direction):
    """Index of the ball whose angle relative to a moving reference crosses 0 in this step, or -1.

    ``direction`` +1: from - to + (outer defect); -1: from + to - (inner defect, docs/model.rst §6).
    Returns (ball, fraction of the step at the crossing). The outer crossing is taken on the ball
    azimuth psi_j rather than phi_j of eqs 11-12: they differ by at most e_io / rho_i ~ 2e-3 rad, a
    start-time offset under 20 us against tau_imp = 400 us, and the rate is unaffected; the
    contact-loss window itself uses the exact phi_j.
    """
    # Only the ball nearest the reference at the end of the step can have crossed it: the step
    # moves the balls by far less than half their spacing (the step limit of docs/model.rst §8).
    base1 = thc1 - ref1
    step = TWO_PI / nb
    j0 = int(math.floor(0.5 - base1 / step))
    w1 = base1 + step * j0
    w0 = w1 - (base1 - (thc0 - ref0))
    if (direction < 0 and w0 > 0.0 and w1 <= 0.0) or (direction > 0 and w0 < 0.0 and w1 >= 0.0):
        return j0 % nb, w0 / (w0 - w1)
    return -1, 0.0


@njit(cache=True, inline="always")
def _start_pulse(events, e, which, t_hit):
    """Record an impact of pulse A (which = 0) or B (1) of the defect whose events start at e."""
    events[e + E_T_A + which] = t_hit
    events[e + E_N_A + which] += 1.0
    if events[e + E_FIRST_A + which] < 0.0:
        events[e + E_FIRST_A + which] = t_hit


@njit(cache=True, error_model="numpy", inline="always")
def detect_impacts(c, events, nb, t, dt, thc0, thc1, tho0, tho1, ths0, ths1):
    """Start the impact pulses of the defect crossings in the step [t, t + dt] (docs/model.rst §6).

    Race defects: a ball passing the defect (inner: wrap(psi_j - psi_si) from + to -, outer:
    wrap(phi_j - phi_so) from - to +). Ball spots: the spot angle chi passing the inner-race
    contact (chi = 0, pulse A) or the outer-race contact (chi = pi, pulse B).
    """
    for k in range(int(c[C_N_DEF])):
        b = N_CONST + k * D_STRIDE
        e = k * E_STRIDE
        kind = c[b + D_KIND]
        pos = c[b + D_POS]
        if kind == KIND_BALL:
            chi0 = c[b + D_CHI0] + (ths0 - thc0) * c[b + D_RATIO]
            chi1 = c[b + D_CHI0] + (ths1 - thc1) * c[b + D_RATIO]
            # A multiple of pi passed upwards: even, the inner-race contact (A); odd, the outer (B).
            k = math.floor(chi1 / math.pi)
            if chi0 < k * math.pi <= chi1:
                _start_pulse(events, e, 0 if k % 2.0 == 0.0 else 1,
                             t + (k * math.pi - chi0) / (chi1 - chi0) * dt)
        elif kind == KIND_INNER:
            j, frac = _crossing(thc0, thc1, pos + ths0, pos + ths1, nb, -1)
            if j >= 0:
                _start_pulse(events, e, 0, t + frac * dt)
        else:
            j, frac = _crossing(thc0, thc1, pos + tho0, pos + tho1, nb, 1)
            if j >= 0:
                _start_pulse(events, e, 0, t + frac * dt)


def new_events(c) -> np.ndarray:
    """The ``events`` array of :func:`integrate` for the constants ``c``: no pulse yet, no impacts."""
    n = max(1, int(c[C_N_DEF]))
    ev = np.zeros(n * E_STRIDE)
    for k in range(n):
        e = k * E_STRIDE
        ev[e + E_T_A] = ev[e + E_T_B] = -1e9
        ev[e + E_FIRST_A] = ev[e + E_FIRST_B] = -1.0
    return ev


# numba stamps a cached function with its own file only: these read slots.py's constants.
for _kernel in (_wrap, _pulse, _phi_direction, _mark_windows, _impacts, _crossing, _start_pulse, detect_impacts):
    depends_on(_kernel, slots)
