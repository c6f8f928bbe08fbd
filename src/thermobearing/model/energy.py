"""Power balance of a simulated record: the work of every force against the change of the
mechanical energy (docs/model.rst §10, "The rattle" and "The rolling pendulum").

The compiled dynamics do not keep an energy account; this module rebuilds one from the record
(:func:`thermobearing.model.simulate.integrate_record`) with the kernel's own force laws: the
ball contacts (Hertz springs, their damping beta, the ball-raceway traction), the unbalance, the
pedestal contact (spring k_p, damping c_p, friction f_p) and the tangential damping c_t at the fit.
The residual, change of energy minus the work, is what the integrator and the record's sampling
add or lose. The powers are taken at the record samples and integrated by the trapezoidal rule,
so a fine record (50 kHz and up) is needed where the motion is fast.

Runs with impacts, a speed profile, cage slip or the ball centrifugal force are refused: their
work is not accounted here.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thermobearing.errors import InputError
from thermobearing.model import dynamics as dyn
from thermobearing.model.params import RunParams
from thermobearing.model.simulate import constants, derive

#: The sources of work, in the order :class:`PowerBalance` reports them.
SOURCES = ("unbalance", "hertz_damping", "traction", "cage_and_direction", "pedestal_friction",
           "pedestal_damping", "tangential_damping")


@dataclass(frozen=True)
class PowerBalance:
    """Work (J) of each source over ``span_s`` and the change of mechanical energy (J)."""

    span_s: float
    work_J: dict
    energy_change_J: float

    @property
    def residual_J(self) -> float:
        """Change of energy minus the total work: what the numerics add (> 0) or lose."""
        return self.energy_change_J - sum(self.work_J.values())

    def mean_power_W(self, source: str) -> float:
        return self.work_J[source] / self.span_s


def _refuse_unaccounted(p: RunParams, c: np.ndarray) -> None:
    what = []
    if c[dyn.C_N_DEF] > 0 or c[dyn.C_DIST] != 0:
        what.append(f"defect.location = {p.defect.location!r} (impacts and race profiles)")
    if c[dyn.C_PROF_N] > 0:
        what.append(f"operating.speed_profile = {p.operating.speed_profile!r}")
    if c[dyn.C_SLIP_N] > 0:
        what.append(f"model.cage_slip_rms = {p.model.cage_slip_rms:g}")
    if c[dyn.C_FCENT] != 0:
        what.append("model.ball_centrifugal = true")
    if what:
        raise InputError("the power balance does not account for " + ", ".join(what)
                         + "; allowed: no defect, constant speed, no cage slip, no ball centrifugal force")


def power_series(p: RunParams, record: np.ndarray):
    """(t, energy, powers) at the record rows: t (s), mechanical energy (J) and the power (W) of
    each of :data:`SOURCES` on the rings' states (positive: into the rings)."""
    dv = derive(p)
    c = constants(p, dv)
    _refuse_unaccounted(p, c)
    r = record
    t = (np.arange(r.shape[0]) + 1) / p.numerics.record_rate_Hz
    yi, zi, vyi, vzi = r[:, dyn.R_YI], r[:, dyn.R_ZI], r[:, dyn.R_VYI], r[:, dyn.R_VZI]
    yo, zo, vyo, vzo = r[:, dyn.R_YO], r[:, dyn.R_ZO], r[:, dyn.R_VYO], r[:, dyn.R_VZO]
    tho, wo = r[:, dyn.R_THO], r[:, dyn.R_WO]
    dynamic = c[dyn.C_SPIN_MODE] == 0.0
    wi = c[dyn.C_WI]
    wm = (wi * c[dyn.C_DI] + wo * c[dyn.C_DO]) / (2 * c[dyn.C_DM])
    # theta_c is the integral of eq 14's omega_m; theta_o and theta_c start at 0 (docs/model.rst §9).
    thc = (wi * c[dyn.C_DI] * t + c[dyn.C_DO] * tho) / (2 * c[dyn.C_DM])
    ry, rz, rvy, rvz = yi - yo, zi - zo, vyi - vyo, vzi - vzo
    K, beta, pd2, rho_i = c[dyn.C_K], c[dyn.C_BETA], c[dyn.C_PD2], c[dyn.C_RHO_I]
    sig = lambda v: v / np.sqrt(1 + v * v)  # noqa: E731  (the kernel's regularised sign)
    f_ri = c[dyn.C_MUT] * sig((wm - wi) * c[dyn.C_DI] * 0.5 / c[dyn.C_VEB])
    f_ro = c[dyn.C_MUT] * sig((wm - wo) * c[dyn.C_DO] * 0.5 / c[dyn.C_VEB])
    zero = np.zeros_like(t)
    e_hertz, p_hd, p_tr, p_cd = zero.copy(), zero.copy(), zero.copy(), zero.copy()
    nb = p.bearing.n_balls
    for j in range(nb):
        psi = thc + 2 * np.pi * j / nb
        cp, sp = np.cos(psi), np.sin(psi)
        d = ry * cp + rz * sp - pd2
        dd = rvy * cp + rvz * sp + wm * (rz * cp - ry * sp)
        dp = np.maximum(d, 0.0)
        q_el = K * dp**1.5
        q = np.where(d > 0, np.maximum(q_el + beta * 1.5 * K * np.sqrt(dp) * dd, 0.0), 0.0)
        e_hertz += 0.4 * K * dp**2.5
        p_hd -= (q - q_el) * dd
        if c[dyn.C_PSI_DIR] == 1.0:
            cphi, sphi = cp, sp
        else:
            by, bz = ry + rho_i * cp, rz + rho_i * sp
            cphi, sphi = by / np.hypot(by, bz), bz / np.hypot(by, bz)
        # the ball set turning at omega_m over an unequal load, and the outer force along phi not psi
        p_cd += q * wm * (rz * cp - ry * sp) + q * ((cphi - cp) * vyo + (sphi - sp) * vzo)
        fr_i, fr_o = f_ri * q, f_ro * q
        p_tr += -fr_i * sp * vyi + fr_i * cp * vzi - fr_o * sphi * vyo + fr_o * cphi * vzo
        if dynamic:
            p_tr += fr_o * c[dyn.C_RACE_O] * wo
    mode = c[dyn.C_FE_MODE]
    e_f = np.hypot(yi, zi) + c[dyn.C_EU0] if mode == 0.0 else \
        (c[dyn.C_FE_CLEAR] + c[dyn.C_EU0] if mode == 1.0 else c[dyn.C_EU0]) + zero
    phe = wi * t + c[dyn.C_PHE0]
    p_unb = c[dyn.C_MI] * e_f * wi**2 * (np.cos(phe) * vyi + np.sin(phe) * vzi)
    eo = np.hypot(yo, zo)
    touch = (eo >= c[dyn.C_CR]) & (eo > 0)
    safe = np.where(eo > 0, eo, 1.0)
    cpo, spo = yo / safe, zo / safe
    pen = np.where(touch, eo - c[dyn.C_CR], 0.0)
    deo = vyo * cpo + vzo * spo
    q_spring = c[dyn.C_KP] * pen
    qp = np.where(touch, np.maximum(q_spring + c[dyn.C_CP] * deo, 0.0), 0.0)
    vc = vzo * cpo - vyo * spo  # the ring centre's velocity along the bore
    spin_rim = wo * c[dyn.C_D0] * 0.5
    vt = vc + c[dyn.C_SPIN_SLIP] * spin_rim
    vep = np.maximum(c[dyn.C_VEP], c[dyn.C_VEP_PER_N] * qp)
    fp = c[dyn.C_FP] * qp * sig(vt / vep)
    # on the states: the centre's translation, and the spin only where it is a state (eq 22)
    p_fric = -fp * (vc + (spin_rim if dynamic else 0.0))
    p_cp = -(qp - q_spring) * deo * touch
    p_ct = -c[dyn.C_CT] * vc * vc * (qp > 0)
    g = c[dyn.C_G]
    energy = (0.5 * c[dyn.C_MI] * (vyi**2 + vzi**2) + 0.5 * c[dyn.C_MO] * (vyo**2 + vzo**2)
              + (0.5 * c[dyn.C_JO] * wo**2 if dynamic else 0.0) + g * (c[dyn.C_MI] * zi + c[dyn.C_MO] * zo)
              + 0.5 * c[dyn.C_KP] * pen**2 + e_hertz)
    powers = dict(zip(SOURCES, (p_unb, p_hd, p_tr, p_cd, p_fric, p_cp, p_ct)))
    return t, energy, powers


def power_balance(p: RunParams, record: np.ndarray, t_from_s: float = 0.0) -> PowerBalance:
    """The work of each force and the change of mechanical energy over the record after ``t_from_s``."""
    t, energy, powers = power_series(p, record)
    k = t > t_from_s
    if k.sum() < 2:
        raise InputError(f"t_from_s = {t_from_s:g} is not allowed: the record ends at {t[-1]:g} s")
    work = {name: float(np.trapezoid(pw[k], t[k])) for name, pw in powers.items()}
    return PowerBalance(span_s=float(t[k][-1] - t[k][0]), work_J=work,
                        energy_change_J=float(energy[k][-1] - energy[k][0]))
