"""Temperature-related fit clearance between the outer ring and the pedestal (docs/model.rst §2).

The Si3N4 rings and balls expand with lambda_o, the steel pedestal with lambda_p > lambda_o, so
the diametral fit clearance delta_0' grows with temperature (eqs 1-3).
"""
from __future__ import annotations

import numpy as np

from thermobearing.errors import InputError
from thermobearing.model.params import RunParams, check_run_params


def scale_factors(temperature_K, reference_temperature_K, bearing_expansion_per_K, pedestal_expansion_per_K):
    """Thermal scale factors s_T = 1 + lambda_o dT (bearing) and s_p = 1 + lambda_p dT (pedestal).

    docs/model.rst §0, eq 3: dT = T - T_0.
    """
    dT = np.asarray(temperature_K, dtype=float) - reference_temperature_K
    return 1.0 + bearing_expansion_per_K * dT, 1.0 + pedestal_expansion_per_K * dT


def pedestal_bore_m(temperature_K, *, bore_m, pedestal_outer_diameter_m, reference_temperature_K,
                    pedestal_expansion_per_K, formula="paper"):
    """Pedestal bore D_0' at temperature T (docs/model.rst eq 2, reconstructed).

    ``formula="paper"``: the material volume grows with 3 lambda_p dT while the envelope grows
    homothetically, D_0' = sqrt((D_1^2 s_p^3 - (D_1^2 - D_0^2)(1 + 3 eps)) / s_p), eps = lambda_p dT.
    ``formula="linear"``: exact homothetic expansion, D_0' = D_0 s_p.
    """
    if formula not in ("paper", "linear"):
        raise ValueError(f"formula = {formula!r} is not allowed: 'paper' or 'linear'")
    eps = pedestal_expansion_per_K * (np.asarray(temperature_K, dtype=float) - reference_temperature_K)
    s_p = 1.0 + eps
    if formula == "linear":
        return bore_m * s_p
    d1 = pedestal_outer_diameter_m
    return np.sqrt((d1 * d1 * s_p**3 - (d1 * d1 - bore_m * bore_m) * (1.0 + 3.0 * eps)) / s_p)


def fit_clearance_m(temperature_K, *, outer_diameter_m, fit_clearance_ref_m, pedestal_outer_diameter_m,
                    reference_temperature_K, bearing_expansion_per_K, pedestal_expansion_per_K,
                    formula="paper"):
    """Diametral fit clearance delta_0'(T) = D_0' - d_0 (1 + lambda_o dT) (docs/model.rst eqs 1-3).

    D_0 = d_0 + delta_0 at T_0 (eq 1). Returns metres; the radial room is half of it.
    """
    bore = outer_diameter_m + fit_clearance_ref_m
    d0p = pedestal_bore_m(temperature_K, bore_m=bore, pedestal_outer_diameter_m=pedestal_outer_diameter_m,
                          reference_temperature_K=reference_temperature_K,
                          pedestal_expansion_per_K=pedestal_expansion_per_K, formula=formula)
    s_T, _ = scale_factors(temperature_K, reference_temperature_K, bearing_expansion_per_K, 0.0)
    return d0p - outer_diameter_m * s_T


def fit_clearance_for(p: RunParams, temperature_K=None):
    """:func:`fit_clearance_m` with the constants of a :class:`~thermobearing.model.params.RunParams`."""
    check_run_params(p)
    if temperature_K is None:
        T = p.operating.temperature_K
    else:  # one temperature or an array of them, each in the model's range (> 0 K)
        T = np.asarray(temperature_K)
        if T.dtype.kind not in "iuf" or not np.all(np.isfinite(T)) or np.any(T <= 0):
            shown = T.tolist() if T.ndim == 0 else temperature_K  # -5, not array(-5.)
            raise InputError(f"temperature_K = {shown!r} is not allowed: a temperature in K, finite and > 0 "
                             "(or an array of them)")
        T = float(T) if T.ndim == 0 else T.astype(float)
    return fit_clearance_m(T, outer_diameter_m=p.bearing.outer_diameter_m,
                           fit_clearance_ref_m=p.pedestal.fit_clearance_m,
                           pedestal_outer_diameter_m=p.pedestal.outer_diameter_m,
                           reference_temperature_K=p.pedestal.reference_temperature_K,
                           bearing_expansion_per_K=p.bearing_material.expansion_per_K,
                           pedestal_expansion_per_K=p.pedestal_material.expansion_per_K,
                           formula=p.model.clearance_formula)


def bearing_scale_for(p: RunParams, temperature_K=None) -> float:
    """s_T of a run: every bearing dimension is multiplied by it (docs/model.rst §0)."""
    T = p.operating.temperature_K if temperature_K is None else temperature_K
    return float(1.0 + p.bearing_material.expansion_per_K * (T - p.pedestal.reference_temperature_K))
