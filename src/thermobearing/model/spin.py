"""Outer-ring spin laws: named closures omega_o(T) with their evidence (docs/model.rst §10).

Every law has the same form,

    omega_o = -c_s * omega_i * g(T) / d_0,   g(T) = delta_0'(T) - delta_0,

where g is the growth of the diametral fit clearance between the outer ring and its housing
(eqs 1-3) for the *actual* ring and housing materials, and d_0 the ring's outside diameter. The
laws differ only in c_s and in where it comes from:

``rolling``
    Physics. A rigid ring rolling without slip in its bore while the load orbits at Omega_orb
    spins at -Omega_orb delta'/d_0' (hypocycloid), so c_s = Omega_orb / omega_i: 1 for a load that
    turns with the shaft (unbalance above the static load), 0 for a standing load (``orbit_ratio``).
    The dynamic model (``spin_mode = "dynamic"``) creeps at this value when the load turns
    (tests/test_spin.py).
``tables``
    A fit: the c_s that puts the most of the paper's twelve Tables 3-4 defect bins exact, the
    midpoint of that c_s interval. It was fitted on the very tables it reproduces; see
    :func:`leave_out_checks` for how it predicts bins it was not fitted on.
``tables-2pi``
    Hypothesis: c_s = 2 pi, what a rad/s-Hz slip in the paper's (unpublished) closure would give
    (the orbit taken at "omega_i in Hz" instead of f_r). It lies between the inner-table and the
    outer-table c_s ranges.
``experiment``
    Calibrated on the paper's measured Table 5 shifts from 100 K (200 and 300 K, inner and outer
    defect, the 100 K offset of each series removed): least squares through the origin, with a
    95 % t-interval from the scatter of the four shifts.

A bearing whose ring and housing expand alike (steel in steel) has g = 0 and no spin under
every law. The laws describe the spin caused by the clearance that temperature opens; the fit at
T_0 (delta_0 = 3 um in the paper) is taken as one that does not creep (the exact hypocycloid with
the whole clearance, delta_0'/d_0', differs by delta_0/delta_0'(T): 1.2 % at 600 K).

>>> round(outer_spin_rpm("rolling", 2400.0, 600.0), 2)
-12.41
>>> outer_spin_rpm("tables", 1797.0, 600.0, bearing="6205-2RS")
0.0
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from thermobearing.errors import InputError
from thermobearing.renames import renamed_attr, renamed_kwargs
from thermobearing.model.params import Bearing, Material, Pedestal, RunParams, preset, with_overrides
from thermobearing.model.thermal import fit_clearance_for

__all__ = ["SpinLaw", "MATERIALS", "DEFAULT_LAW", "LAW_NAMES", "spin_laws", "get_law", "clearance_growth_m",
           "fit_clearance_for_bearing", "FitClearance",
           "outer_spin_rpm", "temperature_for_spin_K", "spin_for_bearing", "SpinEstimate", "spin_rpm_for",
           "table_bins", "count_bins", "fit_exact_bins", "leave_out_checks", "experiment_fit"]

RPM = 2 * math.pi / 60  # rad/s per rpm

#: Law names, in the order they are listed to users. ``rolling`` is the default: it is the one
#: the rigid-ring physics predicts (for a turning load); the others are fitted to the paper.
LAW_NAMES = ("rolling", "tables", "tables-2pi", "experiment")
DEFAULT_LAW = "rolling"

#: Named materials for ring and housing: linear expansion, K^-1 (with the elastic constants of
#: params.Material). Si3N4 and steel are the paper's Table 2; bearing steel and housing steel
#: are taken with the same coefficient, so steel in steel grows no clearance.
MATERIALS: dict[str, Material] = {
    "Si3N4": Material(name="Si3N4", youngs_modulus_Pa=3.3e11, poisson_ratio=0.26, density_kg_m3=3100.0,
                      expansion_per_K=2.8e-6),
    "steel": Material(name="steel", youngs_modulus_Pa=2.16e11, poisson_ratio=0.3, density_kg_m3=7850.0,
                      expansion_per_K=1.25e-5),
    "cast-iron": Material(name="cast-iron", youngs_modulus_Pa=1.1e11, poisson_ratio=0.26, density_kg_m3=7200.0,
                          expansion_per_K=1.05e-5),
    "aluminium": Material(name="aluminium", youngs_modulus_Pa=7.0e10, poisson_ratio=0.33, density_kg_m3=2700.0,
                          expansion_per_K=2.3e-5),
}

#: The paper's Tables 3 and 4 defect frequencies (Hz, docs/model.rst §12) and Table 5's experiment.
TABLE_TEMPERATURES_K = (100.0, 200.0, 300.0, 400.0, 500.0, 600.0)
TABLE_DEFECT_HZ = {"inner": (197.40, 198.65, 199.90, 201.15, 203.65, 204.90),
                   "outer": (122.44, 122.44, 123.69, 123.69, 124.94, 126.19)}
EXPERIMENT_TEMPERATURES_K = (100.0, 200.0, 300.0)
EXPERIMENT_HZ = {"inner": (197.80, 199.00, 200.40), "outer": (122.80, 123.20, 124.00)}
#: The paper's FFT: 2001 samples at 2500 Hz (docs/model.rst §8).
TABLE_BIN_HZ = 2500.0 / 2001


@dataclass(frozen=True)
class SpinLaw:
    """One named spin law: omega_o = -c_s omega_i g(T) / d_0 (module docstring).

    ``interval`` is the c_s range the evidence allows (the fitted interval of ``tables``, the 95 %
    confidence interval of ``experiment``), or None for a law with an exact coefficient.
    """

    name: str
    coefficient: float
    interval: tuple[float, float] | None
    kind: str  # "physics", "fit" or "hypothesis"
    summary: str
    provenance: str

    def describe(self) -> str:
        ci = "" if self.interval is None else f", range {self.interval[0]:.3g}-{self.interval[1]:.3g}"
        return f"{self.name} (c_s = {self.coefficient:.4g}{ci}; {self.kind}): {self.summary}"


def _paper() -> RunParams:
    return preset("paper2021")


def _growth_ratio(p: RunParams, temperature_K) -> np.ndarray:
    """g(T) / d_0 for the parameters of a run."""
    # delta_0 through the same arithmetic at T_0 (not the parameter itself), so that the growth is exactly 0
    # there: (d_0 + delta_0) - d_0 differs from delta_0 in its last bits, which read as a -1e-13 rpm spin
    g = (fit_clearance_for(p, np.asarray(temperature_K, dtype=float))
         - fit_clearance_for(p, np.asarray(p.pedestal.reference_temperature_K, dtype=float)))
    return g / p.bearing.outer_diameter_m


def _creep_ratio(p: RunParams, temperature_K) -> np.ndarray:
    """The laws' g(T) / d_0, zero below T_0: a fit tighter than the reference one (an interference fit
    below the temperature at which it closes) does not creep, and no law turns the ring forwards."""
    return np.maximum(_growth_ratio(p, temperature_K), 0.0)


def _fixed_ring_Hz(p: RunParams, defect: str) -> float:
    """Eq 14 defect rate of a fixed outer ring with the simulator's race diameters (§10)."""
    b = p.bearing
    d_i, d_o = b.inner_race_diameter_m, b.outer_race_diameter_m
    f_r = p.operating.speed_rpm / 60.0
    return b.n_balls * f_r * (d_o if defect == "inner" else d_i) / (d_i + d_o)


def table_bins() -> list[tuple[str, float, int]]:
    """The paper's twelve Tables 3-4 defect frequencies as (defect, T, FFT bin k)."""
    return [(d, t, int(round(f / TABLE_BIN_HZ))) for d in ("inner", "outer")
            for t, f in zip(TABLE_TEMPERATURES_K, TABLE_DEFECT_HZ[d])]


def _predicted_bins(c_s, cases, p: RunParams | None = None) -> np.ndarray:
    """FFT bin of eq 14's defect rate under spin coefficient(s) c_s, one column per case."""
    p = p or _paper()
    c = np.atleast_1d(np.asarray(c_s, dtype=float))[:, None]
    f0 = np.array([_fixed_ring_Hz(p, d) for d, _, _ in cases])
    g = np.array([float(_creep_ratio(p, t)) for _, t, _ in cases])
    return np.rint(f0 * (1.0 + c * g) / TABLE_BIN_HZ).astype(int)


def count_bins(c_s: float, cases=None) -> tuple[int, int]:
    """(exact, within one bin) of the paper's bins (default: all twelve) under coefficient c_s."""
    cases = table_bins() if cases is None else cases
    off = _predicted_bins(c_s, cases)[0] - np.array([k for _, _, k in cases])
    return int(np.sum(off == 0)), int(np.sum(np.abs(off) <= 1))


def fit_exact_bins(cases=None, c_max: float = 20.0, step: float = 1e-4) -> tuple[float, tuple[float, float], int]:
    """c_s putting the most of ``cases`` in their exact bin: (midpoint, interval, count).

    The count is piecewise constant in c_s; the widest interval of the largest count is taken
    (found on a grid of ``step``, so the interval ends are good to ``step``).
    """
    cases = table_bins() if cases is None else cases
    grid = np.arange(0.0, c_max + step / 2, step)
    n = np.sum(_predicted_bins(grid, cases) == np.array([k for _, _, k in cases]), axis=1)
    best = int(n.max())
    on = np.concatenate([[False], n == best, [False]])
    starts, ends = np.flatnonzero(~on[:-1] & on[1:]), np.flatnonzero(on[:-1] & ~on[1:])
    i = int(np.argmax(ends - starts))
    lo, hi = grid[starts[i]], grid[ends[i] - 1]
    return float(round((lo + hi) / 2, 4)), (float(lo), float(hi)), best


def leave_out_checks() -> list[dict]:
    """The tables' law fitted on part of Tables 3-4 and scored on the rest (exact, within 1 bin).

    Each entry: ``fit_on``, ``c_s``, ``interval``, ``fit_exact`` (of the fitted bins),
    ``predicted`` (which bins), ``exact``, ``within_1``, ``n``; and the same score for 2 pi.
    """
    allb = table_bins()
    splits = {
        "Table 3 (inner)": ([c for c in allb if c[0] == "inner"], [c for c in allb if c[0] == "outer"],
                            "Table 4 (outer)"),
        "Table 4 (outer)": ([c for c in allb if c[0] == "outer"], [c for c in allb if c[0] == "inner"],
                            "Table 3 (inner)"),
        "100-300 K (both tables)": ([c for c in allb if c[1] <= 300], [c for c in allb if c[1] > 300],
                                    "400-600 K (both tables)"),
    }
    out = []
    for name, (fit, test, test_name) in splits.items():
        c, interval, n_fit = fit_exact_bins(fit)
        ex, w1 = count_bins(c, test)
        ex2, w12 = count_bins(2 * math.pi, test)
        out.append(dict(fit_on=name, c_s=c, interval=interval, fit_exact=n_fit, n_fit=len(fit),
                        predicted=test_name, exact=ex, within_1=w1, n=len(test),
                        exact_2pi=ex2, within_1_2pi=w12))
    return out


def experiment_fit() -> dict:
    """c_s from Table 5's measured shifts from 100 K (200, 300 K; inner and outer), least squares.

    The shift of series d at T is modelled as F_d c_s g(T)/d_0, F_d the fixed-ring defect rate.
    Returns ``c_s``, ``ci95`` (t-interval, 3 degrees of freedom), ``inner`` and ``outer`` (the
    per-series least-squares values) and the residual standard deviation ``sd_Hz``.
    """
    from scipy import stats

    p = _paper()
    xs, ys, per = [], [], {}
    for d in ("inner", "outer"):
        f0 = _fixed_ring_Hz(p, d)
        hz = EXPERIMENT_HZ[d]
        x = np.array([f0 * float(_creep_ratio(p, t)) for t in EXPERIMENT_TEMPERATURES_K[1:]])
        y = np.array(hz[1:]) - hz[0]
        per[d] = float(x @ y / (x @ x))
        xs.append(x)
        ys.append(y)
    x, y = np.concatenate(xs), np.concatenate(ys)
    c = float(x @ y / (x @ x))
    dof = x.size - 1
    sd = float(np.sqrt(np.sum((y - c * x) ** 2) / dof))
    se = sd / float(np.sqrt(x @ x))
    h = float(stats.t.ppf(0.975, dof)) * se
    return dict(c_s=c, ci95=(c - h, c + h), se=se, sd_Hz=sd, inner=per["inner"], outer=per["outer"], dof=dof)


@cache
def spin_laws() -> dict[str, SpinLaw]:
    """The registry of named laws, name -> :class:`SpinLaw` (constants computed from the paper's data)."""
    c_tab, iv_tab, n_tab = fit_exact_bins()
    ex_tab, w1_tab = count_bins(c_tab)
    ex_2pi, w1_2pi = count_bins(2 * math.pi)
    exp = experiment_fit()
    return {
        "rolling": SpinLaw(
            "rolling", 1.0, None, "physics",
            "rigid ring rolling without slip in its bore, load turning with the shaft (c_s = orbit/shaft "
            "speed: 1 turning, 0 standing)",
            "kinematics of a ring rolling in a bore (docs/model.rst §10); the dynamic model reproduces it "
            "with a turning load"),
        "tables": SpinLaw(
            "tables", c_tab, iv_tab, "fit",
            f"fitted to the paper's simulated Tables 3-4 ({ex_tab} of 12 bins exact, {w1_tab} within 1)",
            f"midpoint of the c_s interval {iv_tab[0]:.3f}-{iv_tab[1]:.3f} that puts {n_tab} of the 12 bins "
            "of Tables 3-4 exact; fitted on the tables it reproduces"),
        "tables-2pi": SpinLaw(
            "tables-2pi", 2 * math.pi, None, "hypothesis",
            f"2 pi x rolling, a rad/s-Hz slip in the paper's closure ({ex_2pi} of 12 bins exact, "
            f"{w1_2pi} within 1)",
            "hypothesis: an orbit at 'omega_i in Hz' instead of f_r; the paper gives no closure"),
        "experiment": SpinLaw(
            "experiment", exp["c_s"], exp["ci95"], "fit",
            f"fitted to the paper's measured Table 5 shifts (inner alone {exp['inner']:.2f}, outer alone "
            f"{exp['outer']:.2f})",
            "least squares through the 200 and 300 K shifts from 100 K of both measured series; 95 % "
            "t-interval from their scatter (3 degrees of freedom)"),
    }


def get_law(name: str) -> SpinLaw:
    """A law by name; one-line :class:`InputError` for an unknown one."""
    key = str(name).strip().lower() if isinstance(name, str) else name
    laws = spin_laws()
    if key not in laws:
        raise InputError(f"spin law {name!r} is not allowed: one of " + ", ".join(LAW_NAMES))
    return laws[key]


def _material(m) -> Material:
    if isinstance(m, Material):
        return m
    if isinstance(m, str) and m in MATERIALS:
        return MATERIALS[m]
    raise InputError(f"material {m!r} is not allowed: one of " + ", ".join(MATERIALS) + " or a params.Material")


def _params_for(bearing: Bearing, ring: Material, housing: Material, pedestal: Pedestal | None,
                formula: str, speed_rpm: float) -> RunParams:
    """A RunParams carrying the bearing, its materials and a housing for eqs 1-3."""
    base = _paper()
    if pedestal is None:
        # The housing OD of a catalogue bearing is not known: the paper's proportion D_1/d_0 = 120/47.
        ratio = base.pedestal.outer_diameter_m / base.bearing.outer_diameter_m
        pedestal = base.pedestal if bearing == base.bearing else dataclasses.replace(
            base.pedestal, outer_diameter_m=ratio * bearing.outer_diameter_m)
    as_b = dict(dataclasses.asdict(ring), name=ring.name)
    as_h = dict(dataclasses.asdict(housing), name=housing.name)
    from thermobearing.model.params import BearingMaterial, PedestalMaterial

    # The stability check of the simulator (docs/model.rst §8) has nothing to say about a spin law.
    numerics = dataclasses.replace(base.numerics, friction_regularization="adaptive", time_step_s=1e-9,
                                   record_rate_Hz=1e6, output_rate_Hz=1e6, duration_s=1e-5, settle_time_s=0.0)
    p = dataclasses.replace(base, bearing=bearing, pedestal=pedestal, numerics=numerics,
                            bearing_material=BearingMaterial(**as_b), pedestal_material=PedestalMaterial(**as_h))
    return with_overrides(p, clearance_formula=formula, speed_rpm=float(speed_rpm))


def clearance_growth_m(temperature_K, *, bearing: Bearing | str = "paper2021", ring_material=None,
                       housing_material=None, pedestal: Pedestal | None = None, formula: str | None = None):
    """Growth g(T) = delta_0'(T) - delta_0 of the diametral ring-housing fit (eqs 1-3), metres.

    Materials and the eq 2 form default to the catalogue's for a catalogue bearing
    (:func:`~thermobearing.model.catalogue.bearing_materials`; "linear" otherwise); ``pedestal``
    to the paper's housing (its OD scaled by d_0/47 mm for another bearing).
    """
    b, ring, housing, known = _resolve(bearing, ring_material, housing_material)
    p = _params_for(b, ring, housing, pedestal, _formula(formula, known), 1.0)
    return _growth_ratio(p, temperature_K) * p.bearing.outer_diameter_m


def fit_clearance_for_bearing(bearing: Bearing | str, temperature_K: float, *, ring_material=None,
                              housing_material=None) -> "FitClearance":
    """The diametral ring-housing fit clearance delta_0'(T) itself (eqs 1-3) and what it was computed
    with: the materials, housing and eq 2 form of the spin laws (:func:`clearance_growth_m` is
    this minus its value at T_0). For paper2021 it equals
    :func:`thermobearing.model.thermal.fit_clearance_for` of preset ``paper2021``."""
    b, ring, housing, known = _resolve(bearing, ring_material, housing_material)
    p = _params_for(b, ring, housing, None, _formula(None, known), 1.0)
    return FitClearance(fit_clearance_m=float(fit_clearance_for(p, float(temperature_K))),
                        temperature_K=float(temperature_K), formula=p.model.clearance_formula,
                        ring_material=ring.name, housing_material=housing.name,
                        reference_temperature_K=p.pedestal.reference_temperature_K,
                        reference_fit_clearance_m=p.pedestal.fit_clearance_m,
                        housing_outer_diameter_m=p.pedestal.outer_diameter_m,
                        papers_housing=b == _paper().bearing)


@dataclass(frozen=True)
class FitClearance:
    """delta_0'(T) of :func:`fit_clearance_for_bearing` and its constants (SI)."""

    fit_clearance_m: float
    temperature_K: float
    formula: str  # eq 2 form, model.clearance_formula
    ring_material: str
    housing_material: str
    reference_temperature_K: float
    reference_fit_clearance_m: float  # delta_0 at T_0, pedestal.fit_clearance_m
    housing_outer_diameter_m: float
    papers_housing: bool  # False: the paper's fit and housing proportion, assumed for another bearing

    def describe(self) -> str:
        """What the number is, in words (for the CLI)."""
        housing = ("the paper's housing" if self.papers_housing else
                   f"housing assumed: the paper's fit, OD {self.housing_outer_diameter_m * 1e3:.4g} mm in its "
                   "proportion")
        return (f"computed from eq 2 ({self.formula} form) for {self.ring_material} rings in a {self.housing_material} "
                f"housing at {self.temperature_K:g} K, delta_0 = {self.reference_fit_clearance_m * 1e6:g} um at "
                f"T_0 = {self.reference_temperature_K:g} K ({housing}; docs/model.rst §2)")


def _formula(formula, known):
    if formula is not None:
        return formula
    return known.clearance_formula if known is not None else "linear"


def _resolve(bearing, ring_material, housing_material):
    from thermobearing.model.catalogue import bearing_materials, get_bearing

    b = get_bearing(bearing)
    known = bearing_materials(b)
    ring = ring_material if ring_material is not None else (known.ring if known else None)
    housing = housing_material if housing_material is not None else (known.housing if known else None)
    if ring is None or housing is None:
        missing = "ring" if ring is None else "housing"
        raise InputError(f"bearing {b.name!r}: its {missing} material is not known, so no spin law applies (a spin "
                         "needs the clearance growth of the actual materials): give the outer-ring speed instead, "
                         "or use a catalogue bearing")
    return b, _material(ring), _material(housing), known


@renamed_kwargs(shaft_rpm="speed_rpm", law="spin_law")
def outer_spin_rpm(spin_law: str, speed_rpm: float, temperature_K, *, bearing: Bearing | str = "paper2021",
                   ring_material=None, housing_material=None, pedestal: Pedestal | None = None,
                   formula: str | None = None, orbit_ratio: float = 1.0):
    """Outer-ring spin (rpm, negative = backward) of a named law for a bearing at temperature T.

    Parameters
    ----------
    spin_law : str
        One of :data:`LAW_NAMES` (``law``: its deprecated spelling).
    speed_rpm : float
        Inner-ring (shaft) speed, rpm (``shaft_rpm``: its deprecated spelling).
    temperature_K : float or array
        Operating temperature(s); the fit is delta_0 at the reference temperature T_0 = 100 K.
    bearing : Bearing or str
        A catalogue name or Bearing; its ring and housing materials come from the catalogue
        unless given.
    ring_material, housing_material : str or Material, optional
        Names in :data:`MATERIALS` or Materials; a bearing without known materials is refused.
    pedestal : Pedestal, optional
        Housing geometry and fit (default: the paper's).
    formula : {"paper", "linear"}, optional
        Eq 2 form; default: the catalogue's (``paper`` for paper2021, ``linear`` otherwise).
    orbit_ratio : float
        ``rolling`` only: orbit speed of the load over the shaft speed (1 turning, 0 standing).
    """
    lw = get_law(spin_law)
    b, ring, housing, known = _resolve(bearing, ring_material, housing_material)
    p = _params_for(b, ring, housing, pedestal, _formula(formula, known), speed_rpm)
    c = orbit_ratio if lw.name == "rolling" else lw.coefficient
    out = -c * float(speed_rpm) * _creep_ratio(p, temperature_K) + 0.0  # no -0.0 rpm below T_0
    if ring.expansion_per_K == housing.expansion_per_K and p.model.clearance_formula == "linear":
        # Only the fit delta_0 itself scales (delta_0 lambda dT: 2e-8 m for 3 um at 500 K, 1e-3 rpm);
        # no clearance opens between materials that expand alike.
        out = np.zeros_like(out)
    return float(out) if np.ndim(out) == 0 else out


@renamed_kwargs(shaft_rpm="speed_rpm", law="spin_law")
def temperature_for_spin_K(spin_law: str, speed_rpm: float, outer_rpm: float, *, bearing: Bearing | str = "paper2021",
                           ring_material=None, housing_material=None, pedestal: Pedestal | None = None,
                           formula: str | None = None, orbit_ratio: float = 1.0, t_max_K: float = 3000.0) -> float:
    """Inverse of :func:`outer_spin_rpm`: the temperature at which the law gives ``outer_rpm``.

    Defined only where the law's spin changes with temperature (c_s > 0 and ring and housing
    expanding differently) and ``outer_rpm`` lies between the spins at T_0 and ``t_max_K``;
    otherwise a one-line :class:`InputError`. ``law``: the deprecated spelling of ``spin_law``.
    """
    from scipy.optimize import brentq

    law = spin_law
    b, ring, housing, known = _resolve(bearing, ring_material, housing_material)
    p = _params_for(b, ring, housing, pedestal, _formula(formula, known), speed_rpm)
    t0 = p.pedestal.reference_temperature_K
    lw = get_law(law)
    c = orbit_ratio if lw.name == "rolling" else lw.coefficient

    def f(t):
        return -c * float(speed_rpm) * float(_creep_ratio(p, t)) - outer_rpm

    lo, hi = f(t0), f(t_max_K)
    if c == 0 or ring.expansion_per_K == housing.expansion_per_K or lo * hi > 0:
        raise InputError(f"outer_rpm = {outer_rpm!r} is not allowed: the {lw.name} law gives {lo + outer_rpm:.3g} rpm "
                         f"at {t0:g} K and {hi + outer_rpm:.3g} rpm at {t_max_K:g} K for {b.name} "
                         f"({ring.name} in {housing.name}); no temperature in between gives this spin")
    return float(brentq(f, t0, t_max_K, xtol=1e-9))


@dataclass(frozen=True)
class SpinEstimate:
    """An outer-ring spin and the account of where it came from (for CLI and JSON output)."""

    outer_rpm: float
    name: str  # the spin law's name (``spin_law.name`` in the JSON, as calibrate and thermometry write it)
    coefficient: float
    ring_material: str
    housing_material: str
    reason: str

    law = property(lambda self: renamed_attr(self, "law", "name"))  # deprecated spelling

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


@renamed_kwargs(shaft_rpm="speed_rpm", law="spin_law")
def spin_for_bearing(bearing: Bearing | str, speed_rpm: float, temperature_K: float, spin_law: str | None = None,
                     *, ring_material=None, housing_material=None) -> SpinEstimate:
    """:func:`outer_spin_rpm` with the reason it is what it is, in words; default law :data:`DEFAULT_LAW`
    (``law``: the deprecated spelling of ``spin_law``)."""
    law = spin_law
    b, ring, housing, known = _resolve(bearing, ring_material, housing_material)
    lw = get_law(law or DEFAULT_LAW)
    rpm = outer_spin_rpm(lw.name, speed_rpm, temperature_K, bearing=b, ring_material=ring, housing_material=housing)
    why = "default law, the rigid-ring prediction" if law is None else "law asked for"
    src = "" if known is None or (ring_material is not None and housing_material is not None) else \
        f" ({known.source})"
    if ring.expansion_per_K == housing.expansion_per_K:
        reason = (f"{ring.name} rings in a {housing.name} housing{src} expand alike: no fit clearance opens, so "
                  f"no spin under any law ({lw.name}, {why})")
    else:
        reason = f"{ring.name} rings in a {housing.name} housing{src}; {why} {lw.describe()}"
    return SpinEstimate(outer_rpm=float(rpm), name=lw.name, coefficient=float(lw.coefficient), ring_material=ring.name,
                        housing_material=housing.name, reason=reason)


@renamed_kwargs(law="spin_law")
def spin_rpm_for(p: RunParams, temperature_K=None, spin_law: str | None = None, coefficient: float | None = None):
    """Spin (rpm) of a run's prescribed closure: ``model.spin_law`` (or ``spin_law``; ``law``: its
    deprecated spelling) with the run's own bearing, materials, housing and eq 2 form;
    ``model.spin_coefficient`` (or ``coefficient``), when set, replaces the law's c_s."""
    T = p.operating.temperature_K if temperature_K is None else temperature_K
    name = spin_law or p.model.spin_law
    c = coefficient if coefficient is not None else p.model.spin_coefficient
    if c is None:
        c = get_law(name).coefficient
    return -c * p.operating.speed_rpm * _creep_ratio(p, T) + 0.0


def _check_registry() -> None:
    from thermobearing.model.params import Model

    assert tuple(Model.__dataclass_fields__["spin_law"].metadata["choices"]) == LAW_NAMES


_check_registry()
