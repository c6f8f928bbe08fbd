"""Spin-law constants with their uncertainty, and their calibration (docs/howto/thermometry.rst, calibrate.rst).

The named spin laws of :mod:`thermobearing.model.spin` (docs/model.rst §10) all read

    n_o = -c_s n_i (delta_0'(T) - delta_0) / d_0

with the clearance growth of the actual ring and housing materials. Thermometry and calibration
need the constant as a random quantity: :class:`LawConstant` holds c_s, its standard uncertainty
and its degrees of freedom. :func:`law_constant` gives it for a named law (``rolling`` and
``tables-2pi``: exact; ``tables``: uniform over its fitted interval; ``experiment``: Student t from
its 95 % interval, 3 degrees of freedom) or reads a law file (TOML ``[spin_law]``, written by
``thermobearing calibrate --spin-law-out``).

Calibration (:func:`fit_frequencies`, :func:`fit_creep`): least squares with the residual
variance (or the measurement uncertainties, whichever is larger), a Student-t interval with n - p
degrees of freedom, and leave-one-out predictions. :func:`table5_fit` is the built-in example: the
paper's Table 5 experiment with the zero-creep frequency of each series fitted, not taken from its
100 K point (the ``experiment`` law of :mod:`~thermobearing.model.spin` takes it from that point).
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from scipy import optimize, stats

from thermobearing.errors import InputError
from thermobearing.io.results import SavedAsJson
from thermobearing.renames import LAW_FILE_KEYS, rename_keys, renamed_attr, renamed_kwargs
from thermobearing.model.params import RunParams
from thermobearing.model.thermal import fit_clearance_for


@dataclass(frozen=True)
class LawConstant:
    """c_s of n_o = -c_s n_i growth / d_0: ``coefficient`` +- ``std`` (Student t with ``dof``; None: normal).

    ``bound``: a systematic bound on c_s (a bias, e.g. the calibration records' kinematic slip),
    added to each side of an interval rather than drawn."""

    name: str
    coefficient: float
    std: float
    source: str
    dof: int | None = None
    bound: float = 0.0

    @renamed_kwargs(shaft_rpm="speed_rpm")
    def spin_rpm(self, growth_m, speed_rpm, outer_diameter_m, coefficient=None):
        c = self.coefficient if coefficient is None else coefficient
        return -c * speed_rpm * np.asarray(growth_m) / outer_diameter_m

    def draws(self, n, rng) -> np.ndarray:
        """Random constants for uncertainty propagation (kept > 0)."""
        t = rng.standard_t(self.dof, n) if self.dof else rng.standard_normal(n)
        return np.maximum(self.coefficient + self.std * t, 1e-6 * self.coefficient)

    def to_toml(self) -> str:
        lines = ["[spin_law]", f'name = "{self.name}"', f"coefficient = {self.coefficient!r}", f"std = {self.std!r}",
                 f'source = "{self.source}"']
        if self.dof:
            lines.append(f"dof = {self.dof}")
        if self.bound:
            lines.append(f"bound = {self.bound!r}")
        return "\n".join(lines) + "\n"


#: The paper's Table 5 (Hz): temperature, inner exp, outer exp (docs/model.rst §12).
TABLE5 = ((100.0, 197.80, 122.80), (200.0, 199.00, 123.20), (300.0, 200.40, 124.00))
TABLE5_RPM = 2400.0


def run_clearance_growth_m(p: RunParams, temperature_K):
    """Clearance growth delta_0'(T) - delta_0 of the run's materials (docs/model.rst eqs 1-3), m."""
    return np.asarray(fit_clearance_for(p, np.asarray(temperature_K, dtype=float))) - p.pedestal.fit_clearance_m


def check_growth(p: RunParams, what: str = "this bearing") -> None:
    """One-line refusal when the materials give no clearance growth with temperature."""
    lo, lp = p.bearing_material.expansion_per_K, p.pedestal_material.expansion_per_K
    if abs(lp - lo) < 1e-9:
        raise InputError(f"{what}: {p.bearing_material.name} rings in a {p.pedestal_material.name} housing "
                         f"(expansion {lo:g} and {lp:g} 1/K) grow no fit clearance with temperature: no creep "
                         "law, no thermometry")


@dataclass(frozen=True)
class LeaveOneOut:
    """One point predicted by the fit without it: ``measured``, ``predicted`` and the prediction
    interval ``low`` / ``high``, in the unit of the fit's ``quantity`` (Hz for frequencies, rpm for
    creep records), at ``temperature_K``; ``label`` names the series (``inner``, ``outer``, a record)."""

    label: str
    temperature_K: float
    measured: float
    predicted: float
    low: float
    high: float

    @property
    def inside(self) -> bool:
        return self.low <= self.measured <= self.high


@dataclass(frozen=True, eq=False)
class LawFit(SavedAsJson):
    """Result of a spin-law calibration (:func:`fit_frequencies`, :func:`fit_creep`; docs/howto/calibrate.rst).

    ``spin_law`` is the fitted :class:`LawConstant`, ``low`` / ``high`` its ``confidence_level``
    interval (c_s is dimensionless), ``offsets`` the fitted zero-creep frequency per series (Hz),
    ``residuals`` and the leave-one-out predictions ``loo`` in the unit of ``quantity``
    (``frequency_Hz``, or ``outer_rpm`` for creep records). :meth:`plot` draws the fit;
    :meth:`save` / :meth:`load` a JSON file.
    """

    spin_law: LawConstant
    confidence_level: float
    low: float
    high: float
    n_points: int
    n_parameters: int
    offsets: dict  # zero-creep frequency per series (frequency fits), Hz
    residuals: list
    loo: list = field(default_factory=list)
    quantity: str = "frequency_Hz"

    level = property(lambda self: renamed_attr(self, "level", "confidence_level"))  # deprecated spelling
    law = property(lambda self: renamed_attr(self, "law", "spin_law"))  # deprecated spelling

    def to_dict(self) -> dict:
        d = asdict(self)
        d["loo_inside"] = sum(x.inside for x in self.loo)
        return d

    @classmethod
    def from_fields(cls, data: dict):
        data = dict(data)
        data["spin_law"] = LawConstant(**data["spin_law"])
        data["loo"] = [LeaveOneOut(**x) for x in data.get("loo", [])]
        return super().from_fields(data)

    def plot(self, p: RunParams | None = None, path=None, *, overwrite=False):
        """The fitted law against temperature with the points and their leave-one-out predictions,
        as a matplotlib Figure. ``p``: the run parameters whose materials, housing and fit the
        calibration used (``config`` of the spec; default the paper's, as ``thermobearing calibrate``).
        ``path`` also writes it (an existing file only with ``overwrite=True``)."""
        from thermobearing.calibrate.plots import plot_law_fit
        from thermobearing.model.params import preset
        return plot_law_fit(self, preset() if p is None else p, path, overwrite)


def _series_check(temps):
    if len(set(np.round(temps, 6))) < 2:
        raise InputError(f"calibration data at a single temperature ({temps[0]:g} K) is not allowed: a spin law "
                         "needs points at two or more temperatures")


@renamed_kwargs(rpm="speed_rpm", level="confidence_level")
def fit_frequencies(points, p: RunParams, speed_rpm, confidence_level=0.9, name="calibrated", source="",
                    loo=True) -> LawFit:
    """c_s from defect frequencies at known temperatures: f = a_s (1 + c_s x), x = growth / d_0.

    ``points``: (series, temperature_K, frequency_Hz[, std_Hz]) with one zero-creep frequency
    a_s fitted per series (the 100 K offset of docs/model.rst §10, removed by the fit) and one
    shared c_s. The relation holds because every defect frequency scales with n_i - n_o.
    ``confidence_level``: of the interval (``level``: its deprecated spelling).
    """
    level = confidence_level
    check_growth(p)
    pts = [tuple(pt) + ((0.0,) if len(pt) == 3 else ()) for pt in points]
    series = sorted({s for s, *_ in pts})
    temps = np.array([t for _, t, _, _ in pts], dtype=float)
    _series_check(temps)
    y = np.array([f for *_, f, _ in pts], dtype=float)
    sy = np.array([s for *_, s in pts], dtype=float)
    d0 = p.bearing.outer_diameter_m
    x = run_clearance_growth_m(p, temps) / d0
    idx = np.array([series.index(s) for s, *_ in pts])
    n, k = len(pts), len(series) + 1
    if n <= k:
        raise InputError(f"{n} calibration points for {k} unknowns (c_s and one zero-creep frequency per series) "
                         "are too few: add points")

    def solve(mask):
        a0 = np.array([y[mask & (idx == j)].min() if np.any(mask & (idx == j)) else y.mean() for j in range(len(series))])
        res = optimize.least_squares(lambda q: (q[idx[mask]] * (1 + q[-1] * x[mask]) - y[mask]),
                                     np.append(a0, 5.0), method="lm")
        J = res.jac
        dof = int(mask.sum()) - k
        s2 = float(np.sum(res.fun**2)) / dof if dof > 0 else math.nan
        # The residual variance, unless the stated measurement uncertainties are larger.
        s2 = max(s2, float(np.mean(sy[mask] ** 2))) if np.any(sy[mask] > 0) else s2
        cov = np.linalg.pinv(J.T @ J) * s2
        return res.x, cov, dof, s2

    q, cov, dof, s2 = solve(np.ones(n, bool))
    c, sc = float(q[-1]), float(math.sqrt(cov[-1, -1]))
    tq = stats.t.ppf(0.5 + level / 2, dof)
    law = LawConstant(name=name, coefficient=c, std=sc, dof=dof, source=source or f"fitted on {n} defect frequencies")
    resid = [float(r) for r in (q[idx] * (1 + c * x) - y)]
    out = []
    if loo and n - 1 > k:
        for i in range(n):
            m = np.ones(n, bool)
            m[i] = False
            qi, ci, di, s2i = solve(m)
            pred = float(qi[idx[i]] * (1 + qi[-1] * x[i]))
            g = np.zeros(k)
            g[idx[i]], g[-1] = 1 + qi[-1] * x[i], qi[idx[i]] * x[i]
            se = math.sqrt(float(g @ ci @ g) + s2i)
            t_i = stats.t.ppf(0.5 + level / 2, di)
            out.append(LeaveOneOut(label=pts[i][0], temperature_K=float(temps[i]), measured=float(y[i]),
                                   predicted=pred, low=float(pred - t_i * se), high=float(pred + t_i * se)))
    return LawFit(spin_law=law, confidence_level=level, low=float(c - tq * sc), high=float(c + tq * sc), n_points=n, n_parameters=k,
                  offsets={s: float(q[j]) for j, s in enumerate(series)}, residuals=resid, loo=out)


@renamed_kwargs(level="confidence_level")
def fit_creep(points, p: RunParams, confidence_level=0.9, name="calibrated", source="", loo=True) -> LawFit:
    """c_s from measured creep at known temperatures: -n_o = c_s n_i growth / d_0 (through the origin).

    ``points``: (label, temperature_K, speed_rpm, outer_rpm, std_rpm[, bound_rpm]); ``bound_rpm``
    is the estimate's systematic bound (kinematic slip, neighbouring lines; 0 when left out).
    Weighted least squares with weights 1 / (std^2 + bound^2 / 3) (the bound as a uniform law, for
    the weights only); the standard error from the stds, inflated by the Birge ratio when the
    points scatter more than std^2 + bound^2 / 3 allows; Student t with n - 1 degrees of freedom.
    The bounds are biases that need not average out over the points (a kinematic slip has one
    sign on one machine): they give a bound on c_s, sum w_i abs(x_i) bound_i / sum w_i x_i^2,
    added to each side of its interval and carried by the law (``LawConstant.bound``).
    ``confidence_level``: of the interval (``level``: its deprecated spelling).
    """
    level = confidence_level
    check_growth(p)
    temps = np.array([pt[1] for pt in points], dtype=float)
    _series_check(temps)
    d0 = p.bearing.outer_diameter_m
    xs = np.array([pt[2] for pt in points]) * run_clearance_growth_m(p, temps) / d0
    ys = -np.array([pt[3] for pt in points], dtype=float)
    sd = np.maximum(np.array([pt[4] for pt in points], dtype=float), 1e-12)
    bd = np.array([float(pt[5]) if len(pt) > 5 else 0.0 for pt in points])
    ss = np.sqrt(sd**2 + bd**2 / 3)
    n = len(points)
    if not np.any(np.abs(xs) > 0):
        raise InputError("calibration data only at the reference temperature, where the clearance does not grow: "
                         "add points at other temperatures")

    def solve(m):
        w = 1 / ss[m] ** 2
        sxx = float(np.sum(w * xs[m] ** 2))
        c = float(np.sum(w * xs[m] * ys[m]) / sxx)
        dof = int(m.sum()) - 1
        chi2 = float(np.sum(w * (ys[m] - c * xs[m]) ** 2))
        birge = max(1.0, math.sqrt(chi2 / dof)) if dof > 0 else 1.0
        se = birge * math.sqrt(float(np.sum(w**2 * xs[m] ** 2 * sd[m] ** 2))) / sxx
        return c, se, dof, float(np.sum(w * np.abs(xs[m]) * bd[m]) / sxx)

    c, sc, dof, bc = solve(np.ones(n, bool))
    tq = stats.t.ppf(0.5 + level / 2, max(dof, 1))
    law = LawConstant(name=name, coefficient=c, std=sc, dof=max(dof, 1), bound=bc,
                      source=source or f"fitted on {n} creep estimates")
    out = []
    if loo and n > 2:
        for i in range(n):
            m = np.ones(n, bool)
            m[i] = False
            ci, si, di, bi = solve(m)
            if not np.any(np.abs(xs[m]) > 0):
                continue
            pred = -ci * xs[i]
            se = math.hypot(si * xs[i], sd[i])
            t_i = stats.t.ppf(0.5 + level / 2, max(di, 1))
            half = t_i * se + bi * abs(xs[i]) + bd[i]
            out.append(LeaveOneOut(label=str(points[i][0]), temperature_K=float(temps[i]), measured=-float(ys[i]),
                                   predicted=float(pred), low=float(pred - half), high=float(pred + half)))
    return LawFit(spin_law=law, confidence_level=level, low=float(c - tq * sc - bc), high=float(c + tq * sc + bc), n_points=n,
                  n_parameters=1, offsets={}, residuals=[float(r) for r in (c * xs - ys)], loo=out, quantity="outer_rpm")


@renamed_kwargs(level="confidence_level")
def table5_fit(confidence_level=0.9, loo=True) -> LawFit:
    """The built-in example: Table 5's experiment, both series, one shared c_s (docs/model.rst §10, §12)."""
    from thermobearing.model.params import preset

    pts = [("inner", t, fi) for t, fi, _ in TABLE5] + [("outer", t, fo) for t, _, fo in TABLE5]
    return fit_frequencies(pts, preset("paper2021"), TABLE5_RPM, confidence_level=confidence_level, name="table5", loo=loo,
                           source="fitted on the paper's Table 5 experiment (inner and outer, 100-300 K)")


def law_constant(name_or_path) -> LawConstant:
    """A named law of :mod:`thermobearing.model.spin` as a :class:`LawConstant`, or a law file (TOML ``[spin_law]``;
    the old table name ``[law]`` is read with a notice)."""
    from thermobearing.model.spin import LAW_NAMES, get_law

    key = str(name_or_path).strip()
    if key.lower() in LAW_NAMES:
        law = get_law(key)
        std, dof = 0.0, None
        if law.name == "tables" and law.interval:
            # Every c_s in the fitted interval reproduces the same bins: a uniform law on it.
            std = (law.interval[1] - law.interval[0]) / (2 * math.sqrt(3))
        elif law.name == "experiment" and law.interval:
            dof = 3
            std = (law.interval[1] - law.interval[0]) / 2 / float(stats.t.ppf(0.975, dof))
        return LawConstant(law.name, float(law.coefficient), float(std), f"{law.summary}; {law.provenance}", dof)
    path = Path(key)
    if key.lower().endswith(".toml") or path.is_file():
        from thermobearing.model.config import read_text

        # read_text: a regular file of bounded size (a FIFO named law.toml blocked read_text() for ever)
        text = read_text(path, "law file")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"law file {key!r} is not valid TOML ({' '.join(str(exc).split())})") from None
        data = rename_keys(data, LAW_FILE_KEYS, str(key))
        d = data.get("spin_law")
        if not isinstance(d, dict) or "coefficient" not in d or "std" not in d:
            raise InputError(f"law file {key!r} has no [spin_law] table with coefficient and std: write one with "
                             "`thermobearing calibrate SPEC --spin-law-out FILE`")
        try:
            law = LawConstant(name=str(d.get("name", path.stem)), coefficient=float(d["coefficient"]),
                              std=float(d["std"]), source=str(d.get("source", str(path))),
                              dof=int(d["dof"]) if d.get("dof") else None, bound=float(d.get("bound", 0.0)))
        except (ValueError, TypeError) as exc:
            raise InputError(f"law file {key!r}: [spin_law] coefficient = {d['coefficient']!r}, std = {d['std']!r}, "
                             f"dof = {d.get('dof')!r}, bound = {d.get('bound')!r} are not allowed: numbers "
                             f"({' '.join(str(exc).split())[:80]})") from None
        if not (math.isfinite(law.coefficient) and law.coefficient > 0 and math.isfinite(law.std) and law.std >= 0
                and math.isfinite(law.bound) and law.bound >= 0):
            raise InputError(f"law file {key!r}: coefficient {law.coefficient!r}, std {law.std!r} and bound "
                             f"{law.bound!r} are not allowed: coefficient > 0, std >= 0, bound >= 0")
        return law
    raise InputError(f"unknown law {key!r}: one of {', '.join(LAW_NAMES)} or a law file (.toml) from "
                     "`thermobearing calibrate --spin-law-out`")
