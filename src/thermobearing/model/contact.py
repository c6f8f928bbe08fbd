"""Hertzian point contact of a ball on its raceways (docs/model.rst §4).

Q = K delta^(3/2). K follows Hamrock & Brewe's (1983) approximations of the ellipticity k and the
elliptic integrals, with the exact complete elliptic integrals (scipy.special) as a check.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import optimize, special

from thermobearing.model.params import RunParams


def effective_modulus_Pa(youngs_a, poisson_a, youngs_b=None, poisson_b=None) -> float:
    """E' = 2 / [(1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b] (docs/model.rst §4); equal bodies if b is omitted."""
    youngs_b = youngs_a if youngs_b is None else youngs_b
    poisson_b = poisson_a if poisson_b is None else poisson_b
    return 2.0 / ((1 - poisson_a**2) / youngs_a + (1 - poisson_b**2) / youngs_b)


def curvature_radii_m(ball_diameter_m, race_diameter_m, conformity, race: str):
    """Effective radii R_x (rolling direction) and R_y (transverse) of a ball-race contact.

    1/R_x = 2/d_b +- 2/d_race (+ inner, - outer) and 1/R_y = 2/d_b - 1/(f d_b) (docs/model.rst §4).
    """
    if race not in ("inner", "outer"):
        raise ValueError(f"race = {race!r} is not allowed: 'inner' or 'outer'")
    sign = 1.0 if race == "inner" else -1.0
    rx = 1.0 / (2.0 / ball_diameter_m + sign * 2.0 / race_diameter_m)
    ry = 1.0 / (2.0 / ball_diameter_m - 1.0 / (conformity * ball_diameter_m))
    return rx, ry


def ellipticity_hamrock_brewe(alpha_r):
    """Hamrock-Brewe approximations: k = alpha_r^(2/pi), E = 1 + (pi/2 - 1)/alpha_r, F = pi/2 + (pi/2 - 1) ln alpha_r."""
    k = alpha_r ** (2.0 / math.pi)
    e_int = 1.0 + (math.pi / 2 - 1.0) / alpha_r
    f_int = math.pi / 2 + (math.pi / 2 - 1.0) * math.log(alpha_r)
    return k, e_int, f_int


def ellipticity_exact(alpha_r):
    """Exact ellipticity k = a/b and complete elliptic integrals E(m), K(m), m = 1 - 1/k^2.

    Solves the Hertz relation alpha_r = R_y/R_x = (k^2 E(m) - K(m)) / (K(m) - E(m)) (Johnson,
    Contact Mechanics, eq 4.39) for k with a bracketing root finder.
    """
    if alpha_r == 1.0:
        return 1.0, math.pi / 2, math.pi / 2

    def residual(log_k):
        k = math.exp(log_k)
        m = 1.0 - 1.0 / (k * k)
        big_k, big_e = special.ellipk(m), special.ellipe(m)
        return (k * k * big_e - big_k) / (big_k - big_e) - alpha_r

    log_k = optimize.brentq(residual, 1e-9, 10.0, xtol=1e-14)
    k = math.exp(log_k)
    m = 1.0 - 1.0 / (k * k)
    return k, float(special.ellipe(m)), float(special.ellipk(m))


def hertz_constant(ball_diameter_m, race_diameter_m, conformity, race, e_prime_Pa, method="hamrock-brewe"):
    """K in Q = K delta^(3/2), N/m^1.5: K = pi k E' sqrt(E R / (4.5 F^3)) (docs/model.rst §4)."""
    rx, ry = curvature_radii_m(ball_diameter_m, race_diameter_m, conformity, race)
    r = 1.0 / (1.0 / rx + 1.0 / ry)
    alpha_r = ry / rx
    if method == "hamrock-brewe":
        k, e_int, f_int = ellipticity_hamrock_brewe(alpha_r)
    elif method == "exact":
        k, e_int, f_int = ellipticity_exact(alpha_r)
    else:
        raise ValueError(f"method = {method!r} is not allowed: 'hamrock-brewe' or 'exact'")
    return math.pi * k * e_prime_Pa * math.sqrt(e_int * r / (4.5 * f_int**3))


def series_constant(k_inner, k_outer) -> float:
    """Two Hertz contacts in series: K = (K_i^(-2/3) + K_o^(-2/3))^(-3/2) (docs/model.rst §4)."""
    return (k_inner ** (-2.0 / 3.0) + k_outer ** (-2.0 / 3.0)) ** -1.5


def hertz_constants_for(p: RunParams, method="hamrock-brewe") -> tuple[float, float, float]:
    """(K_i, K_o, K) of a run, from the reference geometry (temperature effects < 2 % are ignored)."""
    b, mat = p.bearing, p.bearing_material
    e_prime = effective_modulus_Pa(mat.youngs_modulus_Pa, mat.poisson_ratio)
    k_i = hertz_constant(b.ball_diameter_m, b.inner_race_diameter_m, b.groove_conformity_inner, "inner", e_prime, method)
    k_o = hertz_constant(b.ball_diameter_m, b.outer_race_diameter_m, b.groove_conformity_outer, "outer", e_prime, method)
    return k_i, k_o, series_constant(k_i, k_o)


def ball_loads(deflection_m, *, stiffness, n_balls, clearance_m, load_angle_deg=270.0, ball0_deg=270.0):
    """Ball loads Q_j for a rigid relative ring displacement of ``deflection_m`` along ``load_angle_deg``.

    delta_j = e cos(psi_j - load angle) - P_d/2 (docs/model.rst §4), Q_j = K delta_j^1.5 where positive.
    Returns (psi_j in rad, Q_j in N).
    """
    psi = np.deg2rad(ball0_deg) + 2 * np.pi * np.arange(n_balls) / n_balls
    delta = deflection_m * np.cos(psi - np.deg2rad(load_angle_deg)) - clearance_m / 2
    return psi, stiffness * np.clip(delta, 0.0, None) ** 1.5


def static_deflection(load_N, *, stiffness, n_balls, clearance_m, ball0_deg=270.0):
    """Static solution under a radial load along -Z (docs/model.rst §4, static check).

    Returns a dict: relative deflection (m), number of loaded balls, Q_max and sum Q (N), and the
    linearised radial stiffness k_b = dW/de (N/m).
    """
    if load_N <= 0:
        raise ValueError(f"load_N = {load_N!r} is not allowed: must be > 0")

    def supported(e):
        psi, q = ball_loads(e, stiffness=stiffness, n_balls=n_balls, clearance_m=clearance_m, ball0_deg=ball0_deg)
        return float(np.sum(q * np.cos(psi - np.deg2rad(270.0))))

    hi = clearance_m / 2 + (load_N / stiffness) ** (2 / 3) + 1e-9
    while supported(hi) < load_N:
        hi *= 2
    e = optimize.brentq(lambda x: supported(x) - load_N, clearance_m / 2, hi, xtol=1e-15)
    _, q = ball_loads(e, stiffness=stiffness, n_balls=n_balls, clearance_m=clearance_m, ball0_deg=ball0_deg)
    de = e * 1e-6
    k_b = (supported(e + de) - supported(e - de)) / (2 * de)
    return {"deflection_m": e, "n_loaded": int(np.count_nonzero(q > 0)), "q_max_N": float(q.max()),
            "q_sum_N": float(q.sum()), "stiffness_N_m": k_b}
