"""Accuracy of a numerical scheme against the reference scheme, feature by feature (docs/model.rst §8).

Where the motion is chaotic (the outer ring rattling in its clearance, 200-600 K) single line
amplitudes differ from run to run even at the reference step, so two schemes are compared as
ensembles: the same point run with several unbalance phases (``model.unbalance_phase_deg``, a
phase the paper does not fix), by each scheme. A feature agrees when the two ensemble means
differ by less than three standard errors of that difference, or by less than a floor that
applies where the runs do not scatter at all (regular motion): half a spectral bin for the
defect frequency, 0.05 rpm for the spin, 10 % (plus 0.005 mm/s) for a line amplitude.
"""
from __future__ import annotations

import math

import numpy as np

from thermobearing.model.params import REFERENCE_NUMERICS, RunParams, with_overrides

#: The features that ``reproduce`` and ``diagnose`` use, compared by :func:`compare_ensembles`.
FEATURES = ("envelope_defect_frequency_Hz", "mean_omega_o_rpm", "amp_1x_mm_s", "amp_2x_mm_s", "amp_3x_mm_s",
            "amp_4x_mm_s", "amp_defect_mm_s", "envelope_defect_amp_mm_s")
#: Default unbalance phases (degrees) of an ensemble.
PHASES_DEG = (0.0, 1.0, 2.0, 3.0)
AMPLITUDE_FLOOR_REL = 0.10
AMPLITUDE_FLOOR_MM_S = 0.005
SPIN_FLOOR_RPM = 0.05


def ensemble_features(p: RunParams, numerics: dict | None = None, phases_deg=PHASES_DEG) -> list[dict]:
    """Features of ``p`` (with ``numerics`` overrides) run once per unbalance phase (batched)."""
    from thermobearing.analysis.spectra import features
    from thermobearing.model.batch import simulate_many

    runs = [with_overrides(p, {**(numerics or {}), "model.unbalance_phase_deg": p.model.unbalance_phase_deg + ph,
                               "numerics.keep_record": True}) for ph in phases_deg]
    out = []
    for ds in simulate_many(runs):
        if isinstance(ds, Exception):
            raise ds
        f = features(ds)
        out.append({k: float(f.get(k, math.nan)) for k in FEATURES} | {"bin_Hz": float(f["bin_Hz"])})
    return out


def reference_features(p: RunParams, phases_deg=PHASES_DEG) -> list[dict]:
    """:func:`ensemble_features` with the 1 us reference scheme (:data:`REFERENCE_NUMERICS`)."""
    return ensemble_features(p, REFERENCE_NUMERICS, phases_deg)


def compare_ensembles(ref: list[dict], other: list[dict]) -> dict[str, dict]:
    """Per feature: the two means, the allowed difference and whether they agree (see module notes)."""
    out = {}
    for k in FEATURES:
        a = np.array([r[k] for r in ref], dtype=float)
        b = np.array([r[k] for r in other], dtype=float)
        if np.all(np.isnan(a)) and np.all(np.isnan(b)):
            continue
        ma, mb = float(np.mean(a)), float(np.mean(b))
        se = math.sqrt((np.var(a, ddof=1) / a.size if a.size > 1 else 0.0)
                       + (np.var(b, ddof=1) / b.size if b.size > 1 else 0.0))
        if k == "envelope_defect_frequency_Hz":
            floor = 0.5 * ref[0]["bin_Hz"]
        elif k == "mean_omega_o_rpm":
            floor = SPIN_FLOOR_RPM
        else:
            floor = AMPLITUDE_FLOOR_REL * abs(ma) + AMPLITUDE_FLOOR_MM_S
        tol = max(3.0 * se, floor)
        out[k] = {"reference": ma, "other": mb, "difference": mb - ma, "allowed": tol,
                  "spread_ref": float(np.std(a, ddof=1)) if a.size > 1 else 0.0,
                  "agree": bool(abs(mb - ma) <= tol)}
    return out
