"""Sweep specs in TOML: a base configuration plus a full grid or seeded Latin-hypercube samples.

See :mod:`thermobearing.sweep.run` for the format and for running a spec.
"""
from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass
from typing import Any

import numpy as np

from thermobearing.model.config import check_strings, read_text
from thermobearing.errors import InputError, did_you_mean
from thermobearing.model.params import FIELD_INDEX, PRESETS, RunParams, preset, with_overrides

#: Most points a sweep spec may describe (counted before any point is built): validating a point
#: takes about 0.3 ms, running one at least a fraction of a second, so more is a typing mistake.
MAX_POINTS = 100_000


@dataclass(frozen=True)
class SweepSpec:
    """A parsed sweep spec.

    Attributes
    ----------
    base : RunParams
        The validated base configuration.
    kind : str
        ``"grid"`` or ``"random"``.
    axes : dict
        Axis key -> values (grid), or -> ``{"range": [lo, hi], "scale": ...}`` /
        ``{"values": [...]}`` (random).
    points : list of dict
        The overrides of every point, in run order.
    """

    base: RunParams
    kind: str
    axes: dict[str, Any]
    points: list[dict[str, Any]]


def _check_key(key: str, where: str, seen: dict[str, str]) -> None:
    if key not in FIELD_INDEX:
        raise InputError(f"{where}: unknown parameter {key!r}{did_you_mean(key, FIELD_INDEX)} "
                         "(`thermobearing config` lists every key)")
    target = FIELD_INDEX[key]
    if target in seen.values():
        other = next(k for k, v in seen.items() if v == target)
        raise InputError(f"{where}: {key!r} and {other!r} are the same parameter; give it once")
    seen[key] = target


def _scalar(v) -> bool:
    return isinstance(v, (str, int, float, bool))


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _dup_key(v):
    """Equal values compare equal (300 and 300.0 are one grid value)."""
    return ("number", float(v)) if _number(v) else (type(v).__name__, v)


def grid_points(axes: dict[str, list]) -> list[dict[str, Any]]:
    """Full product of ``axes`` (key -> list of values); the last axis varies fastest."""
    keys = list(axes)
    return [dict(zip(keys, combo)) for combo in itertools.product(*(axes[k] for k in keys))]


def _int_field(key: str) -> bool:
    import dataclasses

    from thermobearing.model.params import SECTIONS

    sec, name = FIELD_INDEX[key]
    f = next(f for f in dataclasses.fields(SECTIONS[sec]) if f.name == name)
    return str(f.type) == "int"


def lhs_points(axes: dict[str, dict], samples: int, seed: int) -> list[dict[str, Any]]:
    """Seeded Latin-hypercube samples (``scipy.stats.qmc.LatinHypercube``) of ``axes``.

    Parameters
    ----------
    axes : dict
        Key -> ``{"range": [lo, hi]}`` (optionally ``"scale": "log"``) for a continuous axis, or
        ``{"values": [...]}`` for a categorical one (each of its strata maps to one value).
    samples, seed : int

    Returns
    -------
    list of dict
        Continuous values rounded to 12 significant digits (integer fields to integers).
    """
    from scipy.stats import qmc

    keys = list(axes)
    try:
        sampler = qmc.LatinHypercube(d=len(keys), rng=np.random.default_rng(seed))
    except TypeError:  # scipy < 1.15
        sampler = qmc.LatinHypercube(d=len(keys), seed=np.random.default_rng(seed))
    u = sampler.random(samples)
    points = []
    for row in u:
        pt = {}
        for key, x in zip(keys, row):
            ax = axes[key]
            if "values" in ax:
                vals = ax["values"]
                pt[key] = vals[min(int(x * len(vals)), len(vals) - 1)]
                continue
            lo, hi = ax["range"]
            if _int_field(key):
                pt[key] = int(min(math.floor(lo + x * (hi - lo + 1)), hi))
            elif ax.get("scale") == "log":
                pt[key] = float(f"{lo * (hi / lo) ** x:.12g}")
            else:
                pt[key] = float(f"{lo + x * (hi - lo):.12g}")
        points.append(pt)
    return points


def _categorical(key: str, v: list, where: str) -> dict:
    if not all(_scalar(x) for x in v):
        raise InputError(f"{where}.{key} = {v} is not allowed: choices must be numbers, strings or booleans")
    if len(set(map(_dup_key, v))) != len(v):
        raise InputError(f"{where}.{key} = {v} is not allowed: a choice is repeated")
    return {"values": list(v)}


def _random_axis(key: str, v, where: str) -> dict:
    if isinstance(v, dict):
        unknown = set(v) - {"range", "scale", "values"}
        if unknown or ("range" in v) == ("values" in v):
            raise InputError(f"{where}.{key} = {v} is not allowed: give {{range = [low, high]}} (optionally "
                             f"scale = \"log\") or {{values = [...]}}")
        if "values" in v:
            vals = v["values"]
            if not isinstance(vals, list) or not vals:
                raise InputError(f"{where}.{key}: values = {vals!r} is not allowed: a non-empty list of choices")
            return _categorical(key, vals, where)
        rng, scale = v["range"], v.get("scale", "linear")
        if scale not in ("linear", "log"):
            raise InputError(f"{where}.{key}: scale = {scale!r} is not allowed: \"linear\" or \"log\"")
    elif isinstance(v, list) and len(v) == 2 and all(_number(x) for x in v):
        rng, scale = v, "linear"
    elif isinstance(v, list):
        if not v:
            raise InputError(f"{where}.{key} is empty: give a [low, high] range or a list of choices")
        return _categorical(key, v, where)
    else:
        raise InputError(f"{where}.{key} = {v!r} is not allowed: give a [low, high] range or a list of choices")
    if not (isinstance(rng, list) and len(rng) == 2 and all(_number(x) and math.isfinite(x) for x in rng)):
        raise InputError(f"{where}.{key}: range = {rng!r} is not allowed: two finite numbers [low, high]")
    lo, hi = rng
    if not lo < hi:
        raise InputError(f"{where}.{key}: range = {rng} is not allowed: low must be < high")
    if scale == "log" and lo <= 0:
        raise InputError(f"{where}.{key}: range = {rng} is not allowed with scale = \"log\": low must be > 0")
    if _int_field(key) and not (float(lo).is_integer() and float(hi).is_integer()):
        raise InputError(f"{where}.{key}: range = {rng} is not allowed: {key} is an integer, give whole bounds")
    return {"range": [lo, hi], "scale": scale}


def _flatten(tbl: dict):
    """(key, value) pairs; TOML dotted keys (``numerics.time_step_s = ...``) come as section tables."""
    from thermobearing.model.params import SECTIONS

    for k, v in tbl.items():
        if k in SECTIONS and isinstance(v, dict):
            for k2, v2 in v.items():
                yield f"{k}.{k2}", v2
        else:
            yield k, v


def loads_spec(text: str, source: str = "<string>") -> SweepSpec:
    """Parse and validate a sweep spec (see the module documentation).

    Every structural problem (unknown table or key, empty or malformed axis, invalid base) raises
    :class:`~thermobearing.errors.InputError` with a one-line message. The values of the points
    themselves are checked when the sweep runs: an invalid point is recorded as failed.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{source}: not valid TOML ({exc})") from None
    check_strings(data, source)
    unknown = set(data) - {"base", "grid", "random"}
    if unknown:
        raise InputError(f"{source}: unknown table [{sorted(unknown)[0]}]: allowed are [base], [grid], [random]")
    if ("grid" in data) == ("random" in data):
        raise InputError(f"{source}: give exactly one of [grid] (full product) or [random] (Latin hypercube)")
    base_tbl = data.get("base", {})
    if not isinstance(base_tbl, dict):
        raise InputError(f"{source}: [base] must be a table")
    base_tbl = dict(base_tbl)
    name = base_tbl.pop("preset", "paper2021")
    if name not in PRESETS:
        raise InputError(f"{source}: [base] preset = {name!r} is not allowed: one of " + ", ".join(PRESETS))
    seen: dict[str, str] = {}
    flat = {}
    for k, v in _flatten(base_tbl):
        _check_key(k, f"{source}: [base]", seen)
        flat[k] = v
    try:
        base = with_overrides(preset(name), flat)
    except InputError as exc:
        raise InputError(f"{source}: [base] {exc}") from None
    kind = "grid" if "grid" in data else "random"
    if not isinstance(data[kind], dict):
        raise InputError(f"{source}: {kind} = {str(data[kind])[:40]} is not allowed: [{kind}] must be a table of axes, "
                         f"e.g. [{kind}] then temperature_K = [100, 300]")
    tbl = dict(data[kind])
    where = f"{source}: [{kind}]"
    axes: dict[str, Any] = {}
    ax_seen: dict[str, str] = {}
    if kind == "grid":
        for k, v in _flatten(tbl):
            _check_key(k, where, ax_seen)
            if not isinstance(v, list):
                raise InputError(f"{where} {k} = {v!r} is not allowed: give a list of values")
            if not v:
                raise InputError(f"{where} {k} is empty: give at least one value")
            if not all(_scalar(x) for x in v):
                raise InputError(f"{where} {k} = {v} is not allowed: values must be numbers, strings or booleans")
            if len(set(map(_dup_key, v))) != len(v):
                raise InputError(f"{where} {k} = {v} is not allowed: a value is repeated")
            axes[k] = list(v)
        if not axes:
            raise InputError(f"{where} has no axes: give at least one, e.g. temperature_K = [100, 300]")
        count = math.prod(len(v) for v in axes.values())
        if count > MAX_POINTS:
            raise InputError(f"{where} describes {count:.4g} points (" + " x ".join(str(len(v)) for v in axes.values())
                             + f"): at most {MAX_POINTS} are allowed; split the sweep or use [random]")
        points = grid_points(axes)
    else:
        samples, seed = tbl.pop("samples", None), tbl.pop("seed", None)
        if not (isinstance(samples, int) and not isinstance(samples, bool) and 1 <= samples <= MAX_POINTS):
            raise InputError(f"{where} samples = {samples!r} is not allowed: a whole number from 1 to {MAX_POINTS}")
        if not (isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0):
            raise InputError(f"{where} seed = {seed!r} is not allowed: a whole number >= 0 (the sampling is seeded)")
        for k, v in _flatten(tbl):
            _check_key(k, where, ax_seen)
            axes[k] = _random_axis(k, v, where)
        if not axes:
            raise InputError(f"{where} has no axes: give at least one, e.g. temperature_K = [100, 600]")
        points = lhs_points(axes, samples, seed)
    return SweepSpec(base=base, kind=kind, axes=axes, points=points)


def load_spec(path) -> SweepSpec:
    """Read a sweep spec file; see :func:`loads_spec`."""
    return loads_spec(read_text(path, "sweep spec"), source=str(path))
