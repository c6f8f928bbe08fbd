"""Validated, frozen parameter sets and the ``paper2021`` preset.

Every default is the value of docs/model.rst §1 and 7; every field carries its unit in its
name and, in its metadata, a one-line description and the allowed range. Parameters are grouped
by concept (bearing geometry, materials, pedestal, operating condition, defect, model options,
numerics, sensor: the dataclasses of :mod:`thermobearing.model.sections`, re-exported here);
:class:`RunParams` bundles them and checks the constraints that span groups.

Overrides use flat keys (``temperature_K``, ``defect``) or dotted keys
(``bearing_material.density_kg_m3``); see :func:`with_overrides`.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from thermobearing.errors import did_you_mean
from thermobearing.model.limits import (MIN_STEPS_PER_WINDOW, ball_spot_size_deg,  # noqa: F401  (public here)
                                      outer_ring_mass_inertia, ring_step_limit_s, speed_step_limit)
from thermobearing.model.sections import (DEFECT_KINDS, GRAVITY_M_S2, SECTIONS, Bearing,  # noqa: F401  (public here)
                                          BearingMaterial, Defect, Material, Model, Numerics, Operating, Pedestal,
                                          PedestalMaterial, Sensor, defect_parts)
from thermobearing.model.validated import (INCH, ParameterError, _f, _range_text,  # noqa: F401  (public here)
                                         _Validated, allowed_range)


#: The reference scheme of docs/model.rst §8 (fixed-step RK4 at 1 us with the fixed friction
#: regularisation), against which the default scheme's accuracy is checked.
REFERENCE_NUMERICS = {"numerics.time_step_s": 1e-6, "numerics.friction_regularization": "fixed"}


@dataclass(frozen=True)
class RunParams:
    """Everything one simulation needs. Use :func:`preset` and :func:`with_overrides`."""

    bearing: Bearing = field(default_factory=Bearing)
    bearing_material: BearingMaterial = field(default_factory=BearingMaterial)
    pedestal: Pedestal = field(default_factory=Pedestal)
    pedestal_material: PedestalMaterial = field(default_factory=PedestalMaterial)
    operating: Operating = field(default_factory=Operating)
    defect: Defect = field(default_factory=Defect)
    model: Model = field(default_factory=Model)
    numerics: Numerics = field(default_factory=Numerics)
    sensor: Sensor = field(default_factory=Sensor)

    def __post_init__(self):
        for name, cls in SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise ParameterError(f"{name} must be a {cls.__name__}")
        n = self.numerics
        if n.settle_time_s >= n.duration_s:
            raise ParameterError(f"numerics.settle_time_s = {n.settle_time_s:g} is not allowed: must be < "
                                 f"duration_s = {n.duration_s:g}")
        steps_per_record = 1.0 / (n.time_step_s * n.record_rate_Hz)
        if abs(steps_per_record - round(steps_per_record)) > 1e-6 or round(steps_per_record) < 1:
            k = max(1, round(steps_per_record))
            raise ParameterError(f"numerics.record_rate_Hz = {n.record_rate_Hz:g} is not allowed: 1/time_step_s = "
                                 f"{1 / n.time_step_s:g} must be a whole multiple of it (the nearest step that is: "
                                 f"time_step_s = {1.0 / (k * n.record_rate_Hz)!r}, i.e. 1/{k * n.record_rate_Hz:g} s)")
        ratio = n.record_rate_Hz / n.output_rate_Hz
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise ParameterError(f"numerics.output_rate_Hz = {n.output_rate_Hz:g} is not allowed: must divide "
                                 f"record_rate_Hz = {n.record_rate_Hz:g}")
        n_rows = int(round(n.duration_s * n.record_rate_Hz))
        if n_rows < round(ratio):
            raise ParameterError(f"numerics.duration_s = {n.duration_s:g} is not allowed: shorter than one output "
                                 f"sample (1/output_rate_Hz = {1 / n.output_rate_Hz:g} s)")
        if self.sensor.resonance_Hz >= n.record_rate_Hz / 2:
            raise ParameterError(f"sensor.resonance_Hz = {self.sensor.resonance_Hz:g} is not allowed: must be below "
                                 f"half the record rate, {n.record_rate_Hz / 2:g} Hz")
        spacing_deg = 360.0 / self.bearing.n_balls
        if self.defect.size_deg >= spacing_deg:
            raise ParameterError(f"defect.size_deg = {self.defect.size_deg:g} is not allowed: must be < the ball "
                                 f"spacing 360/{self.bearing.n_balls} = {spacing_deg:g}")
        if self.defect.ball_numbers() and max(self.defect.ball_numbers()) > self.bearing.n_balls:
            raise ParameterError(f"defect.ball_number / ball_extra_numbers = {list(self.defect.ball_numbers())!r} is "
                                 f"not allowed: balls are numbered 1 to bearing.n_balls = {self.bearing.n_balls}")
        dt_win, what = speed_step_limit(self)
        if n.time_step_s > dt_win:
            op = self.operating
            at = (f"operating.speed_rpm = {op.speed_rpm:g}" if op.speed_profile == "constant" else
                  f"the {op.speed_profile} profile's highest speed, {op.max_speed_rpm:g} rpm")
            raise ParameterError(f"numerics.time_step_s = {n.time_step_s:g} is not allowed at {at}: a ball crosses "
                                 f"{what} in {dt_win * MIN_STEPS_PER_WINDOW / n.time_step_s:.3g} steps and at "
                                 f"least {MIN_STEPS_PER_WINDOW:g} are needed; the step must be <= {dt_win:.3g} s "
                                 "(or lower the speed, or widen the defect)")
        dt_max = ring_step_limit_s(self)
        if n.time_step_s > dt_max:
            hint = ("" if n.friction_regularization == "adaptive" else
                    "; numerics.friction_regularization = \"adaptive\" lifts the pedestal-friction part of it")
            raise ParameterError(f"numerics.time_step_s = {n.time_step_s:g} is not allowed: must be <= "
                                 f"{dt_max:.3g} s, the RK4 stability limit of docs/model.rst §8 for this case"
                                 + hint)

    @property
    def rotor_mass_kg(self) -> float:
        """m_i: ``operating.rotor_mass_kg``, or W/g with g = 9.81 m/s² (docs/model.rst §7)."""
        op = self.operating
        return op.rotor_mass_kg if op.rotor_mass_kg is not None else op.load_N / GRAVITY_M_S2

    @property
    def static_load_N(self) -> float:
        """The radial load the dynamics apply: the rotor weight m_i g (``model.gravity_m_s2``). It is
        ``operating.load_N`` unless ``operating.rotor_mass_kg`` or ``model.gravity_m_s2`` is changed."""
        return self.rotor_mass_kg * self.model.gravity_m_s2

    def to_dict(self) -> dict[str, dict[str, Any]]:
        """Nested plain dict, one entry per section (unset optional values omitted)."""
        return {name: {k: v for k, v in dataclasses.asdict(getattr(self, name)).items() if v is not None}
                for name in SECTIONS}

    def flat(self) -> dict[str, Any]:
        """Flat ``section.field -> value`` dict (unset values omitted), e.g. for NetCDF attributes."""
        return {f"{s}.{k}": v for s, d in self.to_dict().items() for k, v in d.items()}


def _field_index() -> dict[str, tuple[str, str]]:
    """Flat key -> (section, field). Unique field names get a flat alias; all get dotted keys."""
    seen: dict[str, list[tuple[str, str]]] = {}
    index: dict[str, tuple[str, str]] = {}
    for sec, cls in SECTIONS.items():
        for f in dataclasses.fields(cls):
            index[f"{sec}.{f.name}"] = (sec, f.name)
            seen.setdefault(f.name, []).append((sec, f.name))
    for name, places in seen.items():
        if len(places) == 1:
            index[name] = places[0]
    index["defect"] = ("defect", "location")
    return index


FIELD_INDEX = _field_index()


def check_run_params(p, name: str = "p") -> "RunParams":
    """``p`` if it is a :class:`RunParams`, else a one-line :class:`ParameterError` saying how to make one."""
    if not isinstance(p, RunParams):
        from thermobearing.analysis.checks import short_repr

        raise ParameterError(f"{name} = {short_repr(p)} is not allowed: a RunParams, e.g. preset('paper2021') or "
                             "with_overrides(preset('paper2021'), temperature_K=600)")
    return p


def with_overrides(p: RunParams, overrides: dict[str, Any] | None = None, **kw) -> RunParams:
    """A copy of ``p`` with fields replaced by flat or dotted keys, re-validated.

    >>> with_overrides(preset("paper2021"), temperature_K=600, defect="outer").defect.location
    'outer'
    """
    check_run_params(p)
    if overrides is not None and not isinstance(overrides, dict):
        raise ParameterError(f"overrides = {overrides!r} is not allowed: a dict of keys and values, e.g. "
                             "{'temperature_K': 600}")
    changes: dict[str, dict[str, Any]] = {}
    given: dict[tuple[str, str], tuple[str, Any]] = {}
    for key, value in [*(overrides or {}).items(), *kw.items()]:
        if key not in FIELD_INDEX:
            raise ParameterError(f"unknown parameter {key!r}{did_you_mean(key, FIELD_INDEX)} "
                                 "(`thermobearing config` lists every key)")
        sec, name = FIELD_INDEX[key]
        if (sec, name) in given and given[sec, name][1] != value:
            # temperature_K=300 and operating.temperature_K=400: one would silently win
            first, v0 = given[sec, name]
            raise ParameterError(f"{first} = {v0!r} and {key} = {value!r} set the same parameter {sec}.{name}: "
                                 "give it once")
        given[sec, name] = (key, value)
        changes.setdefault(sec, {})[name] = value
    new = {sec: dataclasses.replace(getattr(p, sec), **vals) for sec, vals in changes.items()}
    if "bearing" in new:
        new["bearing"] = _label_modified(new["bearing"])
    return dataclasses.replace(p, **new)


def _label_modified(b: "Bearing") -> "Bearing":
    """The paper's bearing with an edited geometry is labelled so: every report names the bearing, and
    "paper2021" on another geometry would name frequencies that are not the paper bearing's."""
    ref = Bearing()
    if b.name != ref.name:
        return b
    differ = [f.name for f in dataclasses.fields(Bearing) if f.name != "name" and getattr(b, f.name) != getattr(ref, f.name)]
    if not differ:
        return b
    return dataclasses.replace(b, name=f"{ref.name} (modified: {', '.join(differ)})")


def from_dict(d: dict[str, Any], base: RunParams | None = None) -> RunParams:
    """Build from a nested dict (as read from TOML); sections or keys left out keep ``base``."""
    if not isinstance(d, dict):
        from thermobearing.analysis.checks import short_repr

        raise ParameterError(f"d = {short_repr(d)} is not allowed: a dict of sections, e.g. "
                             "{'operating': {'temperature_K': 600}} (as read from a TOML file)")
    base = base or RunParams()
    check_run_params(base, "base")
    flat: dict[str, Any] = {}
    for sec, vals in d.items():
        if sec == "preset":
            continue
        if sec not in SECTIONS:
            shown = sec if isinstance(sec, str) and sec.isprintable() else repr(sec)  # keep the message one line
            raise ParameterError(f"unknown section [{shown}]{did_you_mean(sec, SECTIONS)}: allowed are "
                                 + ", ".join(SECTIONS))
        if not isinstance(vals, dict):
            raise ParameterError(f"[{sec}] must be a table of key = value pairs")
        for k, v in vals.items():
            flat[f"{sec}.{k}"] = v
    return with_overrides(base, flat)


PRESETS = ("paper2021",)


def preset(name: str = "paper2021") -> RunParams:
    """A named parameter set. ``paper2021``: every default of docs/model.rst §1 and 7."""
    if name not in PRESETS:
        raise ParameterError(f"unknown preset {name!r}: allowed are " + ", ".join(PRESETS))
    return RunParams()
