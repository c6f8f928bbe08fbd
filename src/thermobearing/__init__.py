"""thermobearing: full-ceramic ball bearings with temperature-related fit clearance.

Simulation of the fault dynamic model of Shock and Vibration 2021, 6650798 (see ``docs/model.rst``)
and diagnosis of measured vibration signals. Everything a notebook needs is importable from here::

    from thermobearing import (simulate, preset, with_overrides, read_signal, get_bearing,
                               bearing_frequencies, diagnose, datasets)

    ds = simulate(with_overrides(preset("paper2021"), temperature_K=600))
    fig = ds.bearing.plot()                      # matplotlib Figure
    d = diagnose(read_signal(datasets.path("cwru/130.mat")))
    d.verdict, d.plot()
    d.save("130.diagnosis.nc"); Diagnosis.load("130.diagnosis.nc") == d   # True

The paper's reproduction is ``from thermobearing.reproduce import reproduce`` (``thermobearing.reproduce``
is its subpackage, so it cannot also be a name here). Every result type has ``.plot()`` (a matplotlib Figure) and a file round trip (``save`` / ``load``):
:class:`Diagnosis` (NetCDF), :class:`CreepResult`, :class:`Thermometry`, :class:`LawFit`,
:class:`DefectFrequencies` (JSON); a simulation is an ``xarray.Dataset`` (``ds.bearing.plot()``,
``ds.bearing.to_netcdf(path)``).

The names are loaded on first use, so ``import thermobearing`` (and the CLI) stays fast.
"""
from __future__ import annotations

import importlib

from thermobearing._version import __version__

# public name -> module that defines it
_API = {
    "simulate": "thermobearing.model.simulate",
    "params_from_dataset": "thermobearing.model.simulate",
    "RunParams": "thermobearing.model.params",
    "preset": "thermobearing.model.params",
    "with_overrides": "thermobearing.model.params",
    "from_dict": "thermobearing.model.params",
    "Bearing": "thermobearing.model.params",
    "Defect": "thermobearing.model.params",
    "Operating": "thermobearing.model.params",
    "load_toml": "thermobearing.model.config",
    "to_toml": "thermobearing.model.config",
    "get_bearing": "thermobearing.model.catalogue",
    "bearing_names": "thermobearing.model.catalogue",
    "bearing_frequencies": "thermobearing.model.kinematics",
    "defect_frequencies": "thermobearing.model.kinematics",
    "DefectFrequencies": "thermobearing.model.kinematics",
    "fit_clearance_for": "thermobearing.model.thermal",
    "features": "thermobearing.analysis.spectra",
    "amplitude_spectrum": "thermobearing.analysis.spectra",
    "squared_envelope_spectrum": "thermobearing.analysis.envelope",
    "fast_kurtogram": "thermobearing.analysis.kurtogram",
    "outer_spin_rpm": "thermobearing.model.spin",
    "spin_for_bearing": "thermobearing.model.spin",
    "spin_laws": "thermobearing.model.spin",
    "read_signal": "thermobearing.io.readers",
    "Signal": "thermobearing.io.readers",
    "diagnose": "thermobearing.diagnosis.verdict",
    "Diagnosis": "thermobearing.diagnosis.verdict",
    "Settings": "thermobearing.diagnosis.settings",
    "estimate_creep": "thermobearing.diagnosis.creep",
    "creep_from_file": "thermobearing.diagnosis.creep",
    "CreepResult": "thermobearing.diagnosis.creep",
    "temperature_from_creep": "thermobearing.diagnosis.thermometry",
    "thermometry_from_file": "thermobearing.diagnosis.thermometry",
    "Thermometry": "thermobearing.diagnosis.thermometry",
    "law_constant": "thermobearing.diagnosis.spinlaw",
    "LawConstant": "thermobearing.diagnosis.spinlaw",
    "LawFit": "thermobearing.diagnosis.spinlaw",
    "calibrate_parameters": "thermobearing.calibrate.parameters",
    "run_sweep": "thermobearing.sweep.run",
    "run_spec": "thermobearing.sweep.run",
    "load_spec": "thermobearing.sweep.run",
    "open_sweep": "thermobearing.sweep.run",
    "InputError": "thermobearing.errors",
    "OutputExistsError": "thermobearing.errors",
    "DivergenceError": "thermobearing.errors",
    "ThermobearingError": "thermobearing.errors",
}

#: subpackages reachable as attributes (``thermobearing.datasets.fetch()``) without an import
_SUBPACKAGES = ("datasets",)

__all__ = ["__version__", *_API, *_SUBPACKAGES]


def __getattr__(name: str):
    if name in _SUBPACKAGES:
        return importlib.import_module(f"{__name__}.{name}")
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'thermobearing' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
