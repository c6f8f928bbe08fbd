"""Calibration specs (TOML) for ``thermobearing calibrate`` (docs/howto/calibrate.rst).

A spin-law calibration (``kind = "spin-law"``) lists points at known temperatures, either defect
frequencies or recordings::

    [calibrate]
    kind = "spin-law"
    name = "rig-A"                  # name of the law written
    config = "rig.toml"             # optional: materials, pedestal, fit clearance (default paper2021)
    [[point]]
    series = "inner"                # frequencies: one zero-creep frequency is fitted per series
    temperature_K = 100
    frequency_Hz = 197.80
    [[point]]
    record = "run_300K.nc"          # or a recording: its creep estimate (thermobearing creep)
    temperature_K = 300

An open-parameter calibration (``kind = "parameters"``) is a base configuration, the parameters
with their ranges and a target::

    [calibrate]
    kind = "parameters"
    target = "paper-tables-3-4"
    generations = 4
    popsize = 4
    seed = 1
    [base]
    preset = "paper2021"
    spin_mode = "dynamic"
    [parameters]
    "model.unbalance_offset_m" = {range = [1e-6, 1e-3], scale = "log"}

The name ``table5`` stands for the built-in spin-law example: the paper's Table 5 experiment.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from thermobearing.calibrate.parameters import (PAPER_TEMPERATURES_K, Parameter, Target, check_parameters,
                                                paper_tables_target)
from thermobearing.errors import InputError
from thermobearing.renames import SPEED_KEYS, rename_keys, renamed_kwargs
from thermobearing.model.config import read_text
from thermobearing.model.params import PRESETS, RunParams, preset, with_overrides

TARGETS = ("paper-tables-3-4",)


@dataclass(frozen=True)
class SpinLawSpec:
    name: str
    params: RunParams
    frequency_points: list
    record_points: list
    source: str


@dataclass(frozen=True)
class ParameterSpec:
    base: RunParams
    parameters: list
    target: Target
    generations: int
    popsize: int
    seed: int
    pattern_rounds: int


def _num(v, where, lo=None):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or (lo is not None and v <= lo):
        raise InputError(f"{where} = {v!r} is not allowed: a finite number" + (f" > {lo:g}" if lo is not None else ""))
    return float(v)


def _int(v, where, lo):
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise InputError(f"{where} = {v!r} is not allowed: a whole number >= {lo}")
    return v


_CALIBRATE_KEYS = ("kind", "name", "config")
_PARAMETERS_KEYS = ("kind", "target", "generations", "popsize", "pattern_rounds", "seed", "temperatures_K", "defects")
_FREQUENCY_KEYS = ("series", "temperature_K", "frequency_Hz", "std_Hz")
_RECORD_KEYS = ("record", "temperature_K", "bearing", "speed_rpm", "speed_rpm_std", "defect", "slip", "channel")


def _known_keys(table: dict, allowed, where: str) -> None:
    from thermobearing.errors import did_you_mean

    unknown = sorted(str(k) for k in set(table) - set(allowed))
    if unknown:
        raise InputError(f"{where}: unknown key {unknown[0]!r}{did_you_mean(unknown[0], allowed)}: allowed are "
                         + ", ".join(allowed))


def load(path_or_name) -> SpinLawSpec | ParameterSpec | str:
    """Parse a spec file; ``"table5"`` is returned as is (the built-in example)."""
    if str(path_or_name).strip().lower() == "table5":
        return "table5"
    text = read_text(path_or_name, "calibration spec")
    src = str(path_or_name)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{src}: not valid TOML ({' '.join(str(exc).split())})") from None
    cal = data.get("calibrate")
    if not isinstance(cal, dict):
        raise InputError(f"{src}: a [calibrate] table with kind = \"spin-law\" or \"parameters\" is needed")
    kind = cal.get("kind")
    if kind == "spin-law":
        return _spin_law(data, cal, Path(src))
    if kind == "parameters":
        return _parameters(data, cal, src)
    raise InputError(f"{src}: [calibrate] kind = {kind!r} is not allowed: \"spin-law\" or \"parameters\"")


def _spin_law(data, cal, path: Path) -> SpinLawSpec:
    from thermobearing.model.config import load_toml

    src = str(path)
    unknown = set(data) - {"calibrate", "point"}
    if unknown:
        raise InputError(f"{src}: unknown table [{sorted(unknown)[0]}]: allowed are [calibrate] and [[point]]")
    _known_keys(cal, _CALIBRATE_KEYS, f"{src}: [calibrate]")
    cfg = cal.get("config")
    params = load_toml(path.parent / cfg) if isinstance(cfg, str) else preset()
    pts = data.get("point")
    if not isinstance(pts, list) or not pts:
        raise InputError(f"{src}: no [[point]] entries: give points at two or more temperatures")
    freq, rec = [], []
    for i, p in enumerate(pts):
        where = f"{src}: point {i + 1}"
        if not isinstance(p, dict):
            raise InputError(f"{where} = {p!r} is not allowed: a [[point]] table")
        if "record" in p:  # rpm, rpm_std: the deprecated spellings, read with a notice
            p = rename_keys(p, SPEED_KEYS, where)
        # a misspelt key (std_hz, rpm_sd) would silently drop what it says
        _known_keys(p, _RECORD_KEYS if "record" in p else _FREQUENCY_KEYS, where)
        T = _num(p.get("temperature_K"), f"{where} temperature_K", 0.0)
        if "record" in p:
            r = Path(str(p["record"]))
            rec.append((str(r if r.is_absolute() else path.parent / r), T, p))
        elif "frequency_Hz" in p:
            f = _num(p["frequency_Hz"], f"{where} frequency_Hz", 0.0)
            s = _num(p.get("std_Hz", 0.0), f"{where} std_Hz")
            if s < 0:
                raise InputError(f"{where} std_Hz = {p['std_Hz']!r} is not allowed: a standard uncertainty >= 0 Hz")
            freq.append((str(p.get("series", "series")), T, f, s))
        else:
            raise InputError(f"{where}: give frequency_Hz (a defect frequency) or record (a recording)")
    if freq and rec:
        raise InputError(f"{src}: points mix frequencies and recordings: calibrate on one kind")
    return SpinLawSpec(name=str(cal.get("name", path.stem)), params=params, frequency_points=freq,
                       record_points=rec, source=src)


def _parameters(data, cal, src) -> ParameterSpec:
    from thermobearing.sweep.spec import _flatten

    unknown = set(data) - {"calibrate", "base", "parameters"}
    if unknown:
        raise InputError(f"{src}: unknown table [{sorted(unknown)[0]}]: allowed are [calibrate], [base], [parameters]")
    # generation = 10 (for generations) ran the default 2 generations
    _known_keys(cal, _PARAMETERS_KEYS, f"{src}: [calibrate]")
    base_tbl = dict(data.get("base", {}))
    name = base_tbl.pop("preset", "paper2021")
    if name not in PRESETS:
        raise InputError(f"{src}: [base] preset = {name!r} is not allowed: one of " + ", ".join(PRESETS))
    try:
        base = with_overrides(preset(name), dict(_flatten(base_tbl)))
    except InputError as exc:
        raise InputError(f"{src}: [base] {exc}") from None
    ptbl = data.get("parameters")
    if not isinstance(ptbl, dict) or not ptbl:
        raise InputError(f"{src}: a [parameters] table is needed: key = {{range = [low, high], scale = \"log\"}}")
    params = []
    for k, v in _flatten(ptbl):
        if not (isinstance(v, dict) and isinstance(v.get("range"), list) and len(v["range"]) == 2):
            raise InputError(f"{src}: [parameters] {k} = {v!r} is not allowed: {{range = [low, high], scale = ...}}")
        _known_keys(v, ("range", "scale"), f"{src}: [parameters] {k}")
        lo, hi = (_num(x, f"{src}: [parameters] {k} range") for x in v["range"])
        params.append(Parameter(k, lo, hi, str(v.get("scale", "log"))))
    params = check_parameters(params)
    target = cal.get("target", "paper-tables-3-4")
    if target not in TARGETS:
        raise InputError(f"{src}: [calibrate] target = {target!r} is not allowed: one of " + ", ".join(TARGETS))
    temps = cal.get("temperatures_K", list(PAPER_TEMPERATURES_K))
    if not (isinstance(temps, list) and temps and all(t in PAPER_TEMPERATURES_K for t in temps)):
        raise InputError(f"{src}: [calibrate] temperatures_K = {temps!r} is not allowed: a subset of "
                         + ", ".join(f"{t:g}" for t in PAPER_TEMPERATURES_K))
    defects = cal.get("defects", ["inner", "outer"])
    if not (isinstance(defects, list) and defects and set(defects) <= {"inner", "outer"}):
        raise InputError(f"{src}: [calibrate] defects = {defects!r} is not allowed: a subset of inner, outer")
    return ParameterSpec(base=base, parameters=params, target=paper_tables_target(tuple(defects), tuple(temps)),
                         generations=_int(cal.get("generations", 2), f"{src}: generations", 1),
                         pattern_rounds=_int(cal.get("pattern_rounds", 6), f"{src}: pattern_rounds", 0),
                         popsize=_int(cal.get("popsize", 4), f"{src}: popsize", 2),
                         seed=_int(cal.get("seed", 1), f"{src}: seed", 0))


@renamed_kwargs(level="confidence_level")
def run_spin_law(spec, confidence_level=0.9) -> Any:
    """Fit a spin-law spec (or the built-in ``table5``): a :class:`~thermobearing.diagnosis.spinlaw.LawFit`
    with a ``confidence_level`` interval (``level``: its deprecated spelling)."""
    from thermobearing.diagnosis.spinlaw import fit_creep, fit_frequencies, table5_fit

    level = confidence_level
    if spec == "table5":
        return table5_fit(confidence_level=level)
    if spec.frequency_points:
        return fit_frequencies(spec.frequency_points, spec.params, None, confidence_level=level, name=spec.name,
                               source=f"fitted on {len(spec.frequency_points)} defect frequencies of {spec.source}")
    pts = []
    for i, (path, T, p) in enumerate(spec.record_points):
        try:
            pts.append(record_creep(path, T, p))
        except InputError as exc:
            # creep_from_file speaks to the command line (pass --bearing); a spec's point has keys instead
            raise InputError(f"{spec.source}: point {i + 1} (record {path}): " + _point_message(str(exc))) from None
    return fit_creep(pts, spec.params, confidence_level=level, name=spec.name,
                     source=f"fitted on {len(pts)} recordings of {spec.source}")


#: What a recording's refusal asks of the command line, and what a [[point]] gives instead.
_POINT_WORDS = (("pass --bearing", "give the point a bearing key"),
                ("pass --speed-rpm", "give the point a speed_rpm key"),
                ("give fs_Hz (--fs-Hz) or a JSON sidecar", "give the recording a JSON sidecar"),
                ("pass --channel", "give the point a channel key"))


def _point_message(message: str) -> str:
    for cli, key in _POINT_WORDS:
        message = message.replace(cli, key)
    return message


def record_creep(path, T, p: dict):
    """(label, T, shaft speed_rpm, outer rpm, std rpm, bound rpm) of one recording, as ``thermobearing creep``
    measures it: the bound (kinematic slip, neighbouring lines) is kept apart from the std, so that
    the fit weights it as a uniform law but carries it as a bound (:func:`~thermobearing.diagnosis.spinlaw.fit_creep`)."""
    from thermobearing.diagnosis.creep import creep_from_file

    res, *_ = creep_from_file(path, bearing=p.get("bearing"), speed_rpm=p.get("speed_rpm"),
                              speed_rpm_std=float(p.get("speed_rpm_std", 0.0)), defect=p.get("defect", "auto"),
                              slip=p.get("slip"), channel=p.get("channel"))
    est = res.combined if res.combined.available else res.ratio
    return (Path(path).name, T, res.speed_rpm, est.outer_rpm, est.std_rpm, est.bound_rpm)
