"""Temperature from the outer ring's creep (docs/howto/thermometry.rst).

creep speed n_o -> clearance growth g = -n_o d_0 / (c_s n_i) through a spin law
(:mod:`thermobearing.diagnosis.spinlaw`) -> temperature T with delta_0'(T) - delta_0 = g, from the
thermal fit model of the bearing's and housing's materials (docs/model.rst §2, eqs 1-3).

The interval is a Monte-Carlo propagation of the creep estimate (normal), the shaft speed and the
law's constant (Student t with its degrees of freedom), so it holds the law's own uncertainty; the
creep estimate's systematic bound (kinematic slip, neighbouring lines: a bias, not noise) is added
to each side as in the creep interval: the low end is taken with the creep shifted by + bound, the
high end with it shifted by - bound (the temperature grows with backward creep). The law's own
bound (``LawConstant.bound``: a calibration's systematic part) is added the same way, the low end
with c_s + bound, the high end with c_s - bound. A forward or zero creep gives no growth: the
temperature is then at or below the reference T_0 at which delta_0 holds, and the estimate says so.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np

from thermobearing.diagnosis.spinlaw import LawConstant, run_clearance_growth_m
from thermobearing.errors import InputError
from thermobearing.io.results import SavedAsJson
from thermobearing.renames import renamed_attr, renamed_kwargs
from thermobearing.model.params import Bearing, RunParams

#: Temperature range searched (K), relative to T_0 at the top end.
T_MAX_K = 3000.0


@dataclass(frozen=True)
class ThermalFit:
    """The ring-housing fit of one bearing: growth g(T) = delta_0'(T) - delta_0 (m) and its constants."""

    growth: Callable
    outer_diameter_m: float
    reference_temperature_K: float
    fit_clearance_m: float
    materials: str
    source: str
    expand_alike: bool = False  # ring and housing with the same expansion: no creep under any law


def thermal_fit_of_run(p: RunParams, source: str) -> ThermalFit:
    """The fit model of a run's parameters (materials, pedestal, eq 2 form)."""
    return ThermalFit(growth=lambda T: run_clearance_growth_m(p, T), outer_diameter_m=p.bearing.outer_diameter_m,
                      reference_temperature_K=p.pedestal.reference_temperature_K,
                      fit_clearance_m=p.pedestal.fit_clearance_m,
                      materials=f"{p.bearing_material.name} in {p.pedestal_material.name}", source=source,
                      expand_alike=p.bearing_material.expansion_per_K == p.pedestal_material.expansion_per_K)


def thermal_fit_of_bearing(bearing: Bearing) -> ThermalFit:
    """The fit model of a catalogue bearing with its catalogue materials and the paper's housing
    (:func:`thermobearing.model.spin.clearance_growth_m`); one-line refusal for unknown materials."""
    from thermobearing.model.catalogue import bearing_materials
    from thermobearing.model.params import preset
    from thermobearing.model.spin import MATERIALS, clearance_growth_m

    clearance_growth_m(300.0, bearing=bearing)  # refuses a bearing whose materials are unknown
    known = bearing_materials(bearing)
    ped = preset().pedestal
    return ThermalFit(growth=lambda T: clearance_growth_m(np.asarray(T, dtype=float), bearing=bearing),
                      outer_diameter_m=bearing.outer_diameter_m, reference_temperature_K=ped.reference_temperature_K,
                      fit_clearance_m=ped.fit_clearance_m, materials=f"{known.ring} in {known.housing}",
                      source=f"catalogue: {known.source}",
                      expand_alike=MATERIALS[known.ring].expansion_per_K == MATERIALS[known.housing].expansion_per_K)


def check_fit(fit: ThermalFit, what: str) -> None:
    """One-line refusal when the materials open no clearance with temperature."""
    # The linear form scales even a steel-in-steel fit with T (delta_0 lambda dT, nm): that is not a
    # clearance that lets the ring creep (model.spin gives such a bearing no spin under any law).
    g = float(np.max(np.abs(fit.growth(np.array([fit.reference_temperature_K + 500.0])))))
    if fit.expand_alike or g < 1e-12:
        raise InputError(f"{what}: {fit.materials} (ring and housing expand alike) grows no fit clearance with "
                         "temperature: no creep law, no thermometry")


@dataclass(frozen=True, eq=False)
class Thermometry(SavedAsJson):
    """Result of :func:`temperature_from_creep` (docs/howto/thermometry.rst).

    Attributes
    ----------
    temperature_K, low_K, high_K : float
        The temperature read through the law's constant, and its ``confidence_level`` interval, K.
    confidence_level : float
        Two-sided level of the interval.
    growth_um, growth_low_um, growth_high_um : float
        The fit-clearance growth delta_0'(T) - delta_0 the creep implies, and its interval, um.
    spin_law : dict
        The law used (``name``, ``coefficient`` c_s, ``std``, ``source``, ``dof``, ``bound``).
    reference_temperature_K : float
        T_0, at which the fit clearance is delta_0 and no law creeps.
    below_reference : bool
        No backward creep: the temperature is at or below T_0 (``temperature_K`` is then T_0).
    outer_rpm : float
        The creep estimate read, rpm (negative: backward).
    materials : str
        Ring and housing materials of the thermal fit model.
    note : str
        What the number rests on, in words.

    :meth:`plot` draws the reading and its interval; :meth:`save` / :meth:`load` a JSON file.
    """

    temperature_K: float
    low_K: float
    high_K: float
    confidence_level: float
    growth_um: float
    growth_low_um: float
    growth_high_um: float
    spin_law: dict
    reference_temperature_K: float
    below_reference: bool
    outer_rpm: float
    materials: str
    note: str

    level = property(lambda self: renamed_attr(self, "level", "confidence_level"))  # deprecated spelling
    law = property(lambda self: renamed_attr(self, "law", "spin_law"))  # deprecated spelling

    def to_dict(self) -> dict:
        return asdict(self)

    def plot(self, path=None, *, overwrite=False):
        """The temperature and the clearance growth with their intervals, as a matplotlib Figure;
        ``path`` also writes it (an existing file only with ``overwrite=True``)."""
        from thermobearing.diagnosis.plots import plot_thermometry
        return plot_thermometry(self, path, overwrite=overwrite)


def temperature_of_growth(fit: ThermalFit, g_m):
    """Inverse of the growth curve on a dense grid (monotonic when the housing expands more)."""
    T0 = fit.reference_temperature_K
    Ts = np.linspace(T0, T_MAX_K, 6000)
    gs = np.asarray(fit.growth(Ts), dtype=float)
    if gs[-1] < 0:  # a housing that expands less than the ring: the fit tightens with T
        gs, g_m = -gs, -np.asarray(g_m)
    return np.interp(g_m, gs, Ts, left=T0, right=np.nan)


@renamed_kwargs(shaft_rpm="speed_rpm", shaft_std_rpm="speed_rpm_std", level="confidence_level", law="spin_law")
def temperature_from_creep(outer_rpm, std_rpm, bound_rpm, speed_rpm, speed_rpm_std, spin_law: LawConstant | str,
                           fit: ThermalFit | RunParams, confidence_level=0.9, n_draws=20000, seed=0) -> Thermometry:
    """Temperature and its ``confidence_level`` interval from one creep estimate through a spin law
    (docs/howto/thermometry.rst, "The chain"; the module says how the interval is propagated).

    Parameters
    ----------
    outer_rpm, std_rpm, bound_rpm : float
        The creep estimate (negative: backward), its standard error and its systematic bound, rpm:
        ``outer_rpm``, ``std_rpm`` and ``bound_rpm`` of an :class:`~thermobearing.diagnosis.creep_result.Estimate`
        of :func:`~thermobearing.diagnosis.creep.estimate_creep`.
    speed_rpm, speed_rpm_std : float
        Shaft speed and its standard uncertainty, rpm (``CreepResult.speed_rpm`` / ``speed_rpm_std``).
    spin_law : LawConstant or str
        The law's constant: a name of docs/model.rst §10 (``tables``, ``rolling`` ...), a law file
        written by ``thermobearing calibrate --spin-law-out``, or a
        :func:`~thermobearing.diagnosis.spinlaw.law_constant`.
    fit : RunParams or ThermalFit
        Materials, housing and fit: a simulation's parameters (``params_from_dataset(ds)``) or
        :func:`thermal_fit_of_bearing` of a catalogue bearing.
    confidence_level : float
        Two-sided level of the interval, between 0 and 1.
    n_draws, seed : int
        Monte-Carlo draws and their seed.

    ``shaft_rpm``, ``shaft_std_rpm``, ``level``, ``law``: the deprecated spellings of ``speed_rpm``,
    ``speed_rpm_std``, ``confidence_level``, ``spin_law``.
    """
    from thermobearing.analysis.checks import check_int, check_number
    from thermobearing.diagnosis.spinlaw import law_constant

    outer_rpm = check_number(outer_rpm, "outer_rpm", allowed="a finite creep speed, rpm (negative: backward)")
    std_rpm = check_number(std_rpm, "std_rpm", lo=0, allowed="a standard uncertainty >= 0 rpm")
    bound_rpm = check_number(bound_rpm, "bound_rpm", lo=0, allowed="a systematic bound >= 0 rpm")
    speed_rpm = check_number(speed_rpm, "speed_rpm", lo=0, lo_open=True,
                             allowed="the shaft speed must be a finite number > 0")
    speed_rpm_std = check_number(speed_rpm_std, "speed_rpm_std", lo=0, allowed="a standard uncertainty >= 0 rpm")
    level = check_number(confidence_level, "confidence_level", lo=0, hi=1, lo_open=True, hi_open=True,
                         allowed="a confidence level between 0 and 1")
    n_draws = check_int(n_draws, "n_draws", 100)
    law = spin_law if isinstance(spin_law, LawConstant) else law_constant(spin_law)
    if isinstance(fit, RunParams):
        fit = thermal_fit_of_run(fit, "run parameters")
    elif not isinstance(fit, ThermalFit):
        raise InputError(f"fit = {fit!r} is not allowed: a RunParams (its materials, housing and fit, e.g. "
                         "params_from_dataset(ds)) or a ThermalFit (thermal_fit_of_bearing(bearing))")
    check_fit(fit, "this bearing")
    if law.coefficient <= 0:
        raise InputError(f"law {law.name!r} has c_s = {law.coefficient:g}: no creep, no thermometry")
    rng = np.random.default_rng(seed)
    d0 = fit.outer_diameter_m
    no = outer_rpm + std_rpm * rng.standard_normal(n_draws)
    ni = speed_rpm + speed_rpm_std * rng.standard_normal(n_draws)
    c = law.draws(n_draws, rng)
    q = [(1 - level) / 2, (1 + level) / 2]
    ends = []
    # The law's own bound (a calibration's systematic part) moves c_s the same way: a larger c_s
    # reads the same creep as a smaller growth, so the low end takes c_s + bound.
    for shift, c_shift, qi in ((bound_rpm, law.bound, q[0]), (-bound_rpm, -law.bound, q[1])):
        cc = np.maximum(c + c_shift, 1e-6 * law.coefficient)
        g = np.maximum(-(no + shift) * d0 / (cc * ni), 0.0)
        T = temperature_of_growth(fit, g)
        if qi == q[1] and np.mean(np.isnan(T)) > (1 - level) / 2:
            raise InputError(f"a creep of {outer_rpm:.3g} rpm needs a clearance growth beyond that of {T_MAX_K:g} K "
                             f"with law {law.name!r}: outside the thermal model")
        ends.append((float(np.quantile(np.where(np.isnan(T), T_MAX_K, T), qi)), float(np.quantile(g, qi)) * 1e6))
    g0 = max(-outer_rpm * d0 / (law.coefficient * speed_rpm), 0.0)
    t0 = float(temperature_of_growth(fit, g0))
    (lo, glo), (hi, ghi) = ends
    T0 = fit.reference_temperature_K
    below = outer_rpm >= 0 or g0 == 0.0
    note = (f"no backward creep: the temperature is at or below the reference {T0:g} K, where the fit clearance is "
            f"{fit.fit_clearance_m * 1e6:g} um" if below else
            f"through law {law.name!r} (c_s = {law.coefficient:.4g} +- {law.std:.2g}"
            + (f", +-{law.bound:.2g} bound" if law.bound else "") + f": {law.source})")
    return Thermometry(temperature_K=t0, low_K=lo, high_K=hi, confidence_level=level, growth_um=g0 * 1e6,
                       growth_low_um=glo, growth_high_um=ghi, spin_law=asdict(law), reference_temperature_K=T0,
                       below_reference=bool(below), outer_rpm=float(outer_rpm), materials=fit.materials, note=note)


def thermal_fit_for(bearing: Bearing, sig=None, config=None, bearing_given: bool = False) -> ThermalFit:
    """The thermal fit model (materials, housing, fit) of a record, as ``thermobearing thermometry``
    takes it: ``config`` (a run configuration TOML) with the record's bearing; else a simulation's own
    configuration (unless another bearing was given); else the catalogue bearing's materials with the
    paper's housing. A bearing whose materials are not known is a one-line :class:`InputError`."""
    import dataclasses

    from thermobearing.model.config import config_source, load_toml, loads_toml

    if config is not None:
        p = load_toml(config)
        return thermal_fit_of_run(dataclasses.replace(p, bearing=bearing), f"--config {config}")
    cfg = sig.metadata.get("attrs", {}).get("config_toml") if sig is not None else None
    if isinstance(cfg, str) and not bearing_given:
        return thermal_fit_of_run(loads_toml(cfg, config_source(sig.metadata)), "the simulation's configuration")
    return thermal_fit_of_bearing(bearing)


def thermometry_from_file(path, spin_law, *, config=None, bearing=None, confidence_level=0.9, **creep):
    """The bearing temperature of a recording, as ``thermobearing thermometry FILE --spin-law LAW``:
    the creep of :func:`~thermobearing.diagnosis.creep.creep_from_file` (its keywords: ``speed_rpm``,
    ``slip``, ``defect``, ``band_Hz``, ``channel``, ``fs_Hz`` ...; the combined estimate where both exist
    and agree, else the fault-line one), through ``spin_law`` (a name or law file, see
    :func:`temperature_from_creep`) and the thermal fit model of :func:`thermal_fit_for` (``config``:
    a run configuration TOML giving the materials, housing and fit).

    Returns
    -------
    (Thermometry, CreepResult, ThermalFit)
    """
    from thermobearing.diagnosis.creep import creep_from_file
    from thermobearing.diagnosis.spinlaw import law_constant

    law = spin_law if isinstance(spin_law, LawConstant) else law_constant(spin_law)
    res, sig, b, _ = creep_from_file(path, bearing=bearing, confidence_level=confidence_level, **creep)
    fit = thermal_fit_for(b, sig, config, bearing_given=bearing is not None)
    check_fit(fit, f"bearing {b.name!r}")
    est = res.combined if res.combined.available else res.ratio
    if not est.available:
        raise InputError("no creep estimate: " + est.reason)
    th = temperature_from_creep(est.outer_rpm, est.std_rpm, est.bound_rpm, res.speed_rpm, res.speed_rpm_std, law, fit,
                                confidence_level=confidence_level)
    return th, res, fit
