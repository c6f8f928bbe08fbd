"""Open model parameters fitted to measured features by optimisation over simulations (docs/howto/calibrate.rst).

Each candidate parameter vector is a set of simulations (the operating points of the target);
the candidates are evaluated in batches on the sweep machinery
(:func:`thermobearing.sweep.run.run_sweep`: a local process pool by default, a Dask cluster with
``client=``). The optimiser is scipy's differential evolution, seeded, with deferred updating so
that a whole generation is one batch, followed by a compass (pattern) search from the best
candidate, one batch of 2 x dim neighbours per round; every batch is a sweep store named by the digest of its
points, inside the calibration folder. Running the same calibration again replays the same
seeded search and finds every finished simulation in its store, so a run killed at any moment
(SIGKILL included) resumes with no evaluation lost.

Objective: the mean squared log ratio of simulated to target amplitudes, sum (ln(a_sim/a_target))^2 / n.
Log ratios because the amplitudes span orders of magnitude and the paper's FFT scaling is unknown
(docs/model.rst §12): a factor 2 too high or too low counts the same. The report gives every ratio.

Sensitivity: at the optimum each parameter is moved by +-``sensitivity_step`` in its own scale
(log or linear, as a fraction of its range) and the change of each ln(amplitude) is reported as an
elasticity d ln a / d ln theta (log scale) or d ln a / d (theta / range) (linear scale).
"""
from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from scipy import optimize

from thermobearing.errors import InputError
from thermobearing.model.params import FIELD_INDEX, RunParams

#: Open modelling choices of docs/model.rst §13 (and the damping the calibration issue names) that
#: take a number, by parameter key. Categorical open choices (spin_mode, impact_mass, contact,
#: unbalance_mode, ...) are fixed in [base], not optimised.
OPEN_PARAMETERS = (
    "model.traction_coefficient", "model.traction_velocity_m_s", "pedestal.friction_velocity_m_s",
    "pedestal.contact_damping_N_s_m", "bearing.internal_clearance_m", "bearing.groove_conformity_inner",
    "bearing.groove_conformity_outer", "model.unbalance_offset_m", "model.unbalance_phase_deg",
    "defect.impact_duration_s", "model.spin_coefficient", "model.outer_ring_mass_kg",
    "model.outer_ring_inertia_kg_m2", "model.contact_damping_s", "pedestal.friction_coefficient",
    "pedestal.tangential_damping_N_s_m",
)

#: Tables 3-4 of the paper (docs/model.rst §12), mm/s: feature key -> six values at 100..600 K.
PAPER_TEMPERATURES_K = (100.0, 200.0, 300.0, 400.0, 500.0, 600.0)
PAPER_TARGETS = {
    "inner": {"amp_1x_mm_s": (1.70, 1.75, 1.86, 1.99, 2.14, 2.35), "amp_2x_mm_s": (0.30, 0.42, 0.50, 0.58, 0.68, 0.80),
              "amp_defect_mm_s": (0.72, 1.08, 1.21, 1.24, 1.39, 1.87)},
    "outer": {"amp_1x_mm_s": (1.89, 2.02, 2.19, 2.40, 2.61, 2.83), "amp_2x_mm_s": (1.04, 1.14, 1.22, 1.35, 1.48, 1.58),
              "amp_3x_mm_s": (0.34, 0.62, 0.42, 0.62, 0.81, 0.92), "amp_4x_mm_s": (0.18, 0.21, 0.25, 0.34, 0.39, 0.42),
              "amp_defect_mm_s": (1.49, 1.95, 2.11, 1.67, 2.36, 2.89)},
}


@dataclass(frozen=True)
class Parameter:
    key: str
    low: float
    high: float
    scale: str = "log"

    def value(self, u: float) -> float:
        """Unit-cube coordinate u in [0, 1] -> parameter value."""
        if self.scale == "log":
            return float(math.exp(math.log(self.low) + u * (math.log(self.high) - math.log(self.low))))
        return float(self.low + u * (self.high - self.low))


@dataclass(frozen=True)
class Target:
    """Operating points (overrides) and, for each, the features and the values to match."""

    name: str
    cases: tuple  # of (overrides dict, {feature: value})

    @property
    def n_values(self) -> int:
        return sum(len(v) for _, v in self.cases)


def paper_tables_target(defects=("inner", "outer"), temperatures_K=PAPER_TEMPERATURES_K) -> Target:
    """Tables 3-4 amplitudes at 100-600 K (or a subset), one simulation per defect and temperature."""
    cases = []
    for d in defects:
        for i, T in enumerate(PAPER_TEMPERATURES_K):
            if T not in temperatures_K:
                continue
            cases.append(({"defect": d, "temperature_K": T}, {k: v[i] for k, v in PAPER_TARGETS[d].items()}))
    return Target(name="paper-tables-3-4", cases=tuple(cases))


def check_parameters(params) -> list[Parameter]:
    out = []
    for p in params:
        if p.key not in FIELD_INDEX:
            raise InputError(f"unknown parameter {p.key!r}: see `thermobearing config` for the keys")
        key = ".".join(FIELD_INDEX[p.key])
        if key not in OPEN_PARAMETERS:
            raise InputError(f"parameter {p.key!r} is not an open model parameter (docs/model.rst §13): allowed are "
                             + ", ".join(OPEN_PARAMETERS))
        if not (math.isfinite(p.low) and math.isfinite(p.high) and p.low < p.high):
            raise InputError(f"parameter {p.key!r}: range [{p.low!r}, {p.high!r}] is not allowed: low < high, finite")
        if p.scale not in ("log", "linear") or (p.scale == "log" and p.low <= 0):
            raise InputError(f"parameter {p.key!r}: scale {p.scale!r} with low {p.low!r} is not allowed: linear, "
                             "or log with low > 0")
        out.append(Parameter(key, float(p.low), float(p.high), p.scale))
    if not out:
        raise InputError("no parameters to calibrate: give at least one open model parameter")
    return out


@dataclass
class Evaluation:
    index: int
    values: dict
    objective: float
    ratios: dict
    failed: int


@dataclass(frozen=True)
class CalibrationResult:
    parameters: list
    target: str
    best: dict
    best_objective: float
    best_rms_factor: float
    best_ratios: dict
    evaluations: list = field(default_factory=list)
    sensitivity: dict = field(default_factory=dict)
    n_simulations: int = 0
    n_run: int = 0
    n_read_back: int = 0
    wall_s: float = 0.0
    reached: bool = False
    note: str = ""

    def to_dict(self) -> dict:
        d = asdict(self)
        d["evaluations"] = [asdict(e) if not isinstance(e, dict) else e for e in self.evaluations]
        return d


class _Evaluator:
    """Runs batches of candidate vectors as sweeps; caches by vector (resumable through the stores)."""

    def __init__(self, base: RunParams, params, target: Target, folder: Path, workers, client, progress):
        self.base, self.params, self.target = base, params, target
        self.folder, self.workers, self.client, self.progress = folder, workers, client, progress
        self.evaluations: list[Evaluation] = []
        self.n_sim = 0
        self.n_run = 0  # simulated by this call
        self.n_read = 0  # found finished in a store (an earlier, possibly killed, call)

    def overrides(self, u) -> dict:
        return {p.key: p.value(float(x)) for p, x in zip(self.params, np.clip(u, 0, 1))}

    def batch(self, us) -> list[float]:
        from thermobearing.sweep.run import run_sweep

        us = [np.asarray(u, dtype=float) for u in us]
        points = []
        for u in us:
            ov = self.overrides(u)
            for case, _ in self.target.cases:
                points.append({**ov, **case})
        digest = hashlib.sha256(json.dumps(points, sort_keys=True).encode()).hexdigest()[:16]
        store = self.folder / "batches" / digest
        res = run_sweep(points, self.base, store, workers=self.workers, client=self.client, progress=self.progress,
                        keep_datasets=False)
        self.n_sim += len(points)
        self.n_run += res.done + res.failed
        self.n_read += res.skipped
        table = res.features
        out = []
        nc = len(self.target.cases)
        for i, u in enumerate(us):
            rows = table.iloc[i * nc:(i + 1) * nc]
            ratios, logs, failed = {}, [], 0
            for (case, wanted), (_, row) in zip(self.target.cases, rows.iterrows()):
                label = "/".join(f"{v}" for v in case.values())
                for feat, val in wanted.items():
                    sim = row.get(feat) if row.get("status") == "ok" else None
                    if sim is None or not np.isfinite(sim) or sim <= 0:
                        failed += 1
                        logs.append(math.log(1e3))  # a failed run counts as a factor 1000 off
                        ratios[f"{label}/{feat}"] = None
                    else:
                        ratios[f"{label}/{feat}"] = float(sim / val)
                        logs.append(math.log(sim / val))
            obj = float(np.mean(np.square(logs)))
            self.evaluations.append(Evaluation(len(self.evaluations), self.overrides(u), obj, ratios, failed))
            out.append(obj)
        return out


def _unit(values: dict, params) -> np.ndarray:
    out = []
    for p in params:
        v = values[p.key]
        out.append((math.log(v) - math.log(p.low)) / (math.log(p.high) - math.log(p.low)) if p.scale == "log"
                   else (v - p.low) / (p.high - p.low))
    return np.clip(np.array(out), 0.0, 1.0)


def _neighbours(u, step) -> list:
    """The 2 x dim compass neighbours of ``u`` at ``step`` (unit-cube coordinates, clipped)."""
    out = []
    for j in range(len(u)):
        for s in (-step, step):
            v = np.array(u, dtype=float)
            v[j] = min(1.0, max(0.0, v[j] + s))
            out.append(v)
    return out


def calibrate_parameters(base: RunParams, params, target: Target, folder, *, generations=2, popsize=4, seed=1,
                         pattern_rounds=6, pattern_step=0.1, workers=None, client=None, progress=None,
                         sensitivity_step=0.05) -> CalibrationResult:
    """Fit ``params`` (list of :class:`Parameter`, open parameters only) to ``target`` (see the module).

    Seeded differential evolution (``generations`` after the Latin-hypercube start, ``popsize`` x
    dim candidates each), then ``pattern_rounds`` rounds of compass search from the best.
    """
    params = check_parameters(params)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    ev = _Evaluator(base, params, target, folder, workers, client, progress)
    t0 = time.perf_counter()
    dim = len(params)

    def mapper(func, iterable):
        # DE hands over a whole generation: one sweep batch.
        return ev.batch(list(iterable))

    optimize.differential_evolution(lambda u: ev.batch([u])[0], bounds=[(0.0, 1.0)] * dim, maxiter=generations,
                                    popsize=popsize, seed=seed, workers=mapper, updating="deferred",
                                    polish=False, init="latinhypercube", tol=0.0)
    # Local refinement: a compass (pattern) search from the best candidate, one batch of 2 x dim
    # neighbours per round, the step halved when no neighbour improves.
    best = min(ev.evaluations, key=lambda e: e.objective)
    best_u = _unit(best.values, params)
    step = pattern_step
    for _ in range(pattern_rounds):
        cand = _neighbours(best_u, step)
        objs = ev.batch(cand)
        k = int(np.argmin(objs))
        if objs[k] < best.objective:
            best_u = cand[k]
            best = min(ev.evaluations, key=lambda e: e.objective)
        else:
            step /= 2
    # Sensitivity: one batch of +- steps around the best vector.
    sens = {}
    n_before = len(ev.evaluations)
    ev.batch(_neighbours(best_u, sensitivity_step))
    sweep_ev = ev.evaluations[n_before:]
    for j, p in enumerate(params):
        lo, hi = sweep_ev[2 * j], sweep_ev[2 * j + 1]
        x_lo, x_hi = lo.values[p.key], hi.values[p.key]
        dx = (math.log(x_hi) - math.log(x_lo)) if p.scale == "log" else (x_hi - x_lo) / (p.high - p.low)
        el = {}
        for k in best.ratios:
            a, b = lo.ratios.get(k), hi.ratios.get(k)
            el[k] = None if (a is None or b is None or dx == 0) else float((math.log(b) - math.log(a)) / dx)
        vals = [abs(v) for v in el.values() if v is not None]
        sens[p.key] = {"objective_low": lo.objective, "objective_high": hi.objective,
                       "rms_elasticity": float(math.sqrt(np.mean(np.square(vals)))) if vals else None,
                       "per_target": el, "step_in": "ln value" if p.scale == "log" else "fraction of range"}
    rms = math.sqrt(best.objective)
    factor = math.exp(rms)
    reached = factor < 1.25
    note = (f"best fit: the simulated amplitudes are within a typical factor {factor:.3g} (rms of ln ratios {rms:.3g}) "
            f"of the targets; " + ("the model reaches the targets within 25 %" if reached else
                                  "the model does NOT reach the targets with these parameters and ranges"))
    return CalibrationResult(parameters=[asdict(p) for p in params], target=target.name, best=best.values,
                             best_objective=best.objective, best_rms_factor=factor, best_ratios=best.ratios,
                             evaluations=ev.evaluations, sensitivity=sens, n_simulations=ev.n_sim,
                             n_run=ev.n_run, n_read_back=ev.n_read,
                             wall_s=time.perf_counter() - t0, reached=reached, note=note)
