"""TOML in and out for :class:`~thermobearing.model.params.RunParams`.

``thermobearing config --preset paper2021 > run.toml`` writes :func:`to_toml` with a comment per
key (description, allowed range); ``thermobearing simulate --config run.toml`` reads it back with
:func:`load_toml`. A file may hold only the keys it changes, plus ``preset = "paper2021"``.
"""
from __future__ import annotations

import dataclasses
import tomllib

from thermobearing.errors import InputError
from thermobearing.model.params import SECTIONS, RunParams, check_run_params, from_dict, preset
from thermobearing.model.validated import _range_text


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        # TOML basic string: escape backslash, quote and the control characters (tab may stay)
        return '"' + "".join(c if c == "\t" or (c >= " " and c not in '"\\\x7f') else
                             "\\" + c if c in '"\\' else f"\\u{ord(c):04X}" for c in v) + '"'
    if isinstance(v, int):
        return str(v)
    if isinstance(v, (tuple, list)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(float(v))


def to_toml(p: RunParams, comments: bool = True, preset_name: str | None = "paper2021") -> str:
    """Complete TOML text of ``p``; with ``comments``, each key is preceded by its description and range.

    Unset optional values are written as comments (TOML has no null).
    """
    check_run_params(p)
    lines = []
    if comments:
        lines += ["# thermobearing run configuration (SI units; the unit is in every key's name).",
                  "# Sections and keys: docs/model.rst §1 and 7. Remove a key to keep its default.", ""]
    if preset_name:
        lines += [f'preset = "{preset_name}"', ""]
    for name, cls in SECTIONS.items():
        if comments and cls.__doc__:
            lines.append("# " + cls.__doc__.strip().splitlines()[0])
        lines.append(f"[{name}]")
        obj = getattr(p, name)
        for f in dataclasses.fields(cls):
            value = getattr(obj, f.name)
            if comments:
                lines.append(f"# {f.metadata['doc']}; {_range_text(f.metadata)}")
            if value is None:
                lines.append(f"# {f.name} =")
            else:
                lines.append(f"{f.name} = {_toml_value(value)}")
        lines.append("")
    return "\n".join(lines)


def check_strings(data, source: str, where: str = "") -> None:
    """Refuse control characters (NUL ...) in any string of parsed TOML ``data``: they cannot be
    stored in a NetCDF attribute, so a run would fail only when its result is written."""
    if isinstance(data, dict):
        for k, v in data.items():
            check_strings(k, source, where)
            check_strings(v, source, f"{where}.{k}" if where else str(k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            check_strings(v, source, f"{where}[{i}]")
    elif isinstance(data, str):
        bad = next((c for c in data if (ord(c) < 32 and c not in "\t") or ord(c) == 127), None)
        if bad is not None:
            raise InputError(f"{source}: {where or 'a key'} holds the control character U+{ord(bad):04X}, which is "
                             "not allowed in a string")


def config_source(metadata: dict) -> str:
    """How a message names the run configuration stored in a simulation file (its ``config_toml``
    attribute), from ``Signal.metadata``: "run.nc: attribute config_toml"."""
    return f"{metadata.get('file') or 'the simulation file'}: attribute config_toml"


def loads_toml(text: str, source: str = "<string>") -> RunParams:
    """Parse TOML text into validated parameters (starting from its ``preset``, default paper2021)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{source}: not valid TOML ({exc})") from None
    check_strings(data, source)
    name = data.pop("preset", "paper2021")
    if not isinstance(name, str):
        raise InputError(f"{source}: preset = {name!r} is not allowed: a preset name such as \"paper2021\"")
    try:
        return from_dict(data, base=preset(name))
    except InputError as exc:
        if source == "<string>":
            raise
        raise type(exc)(f"{source}: {exc}") from None  # which file holds the bad value


def read_text(path, what: str = "config file") -> str:
    """The UTF-8 text of a user's file, or a one-line :class:`InputError` naming ``what`` it is.

    Only a regular file of at most :data:`thermobearing.io.inputs.MAX_TEXT_BYTES` is read; a FIFO,
    a device (``/dev/zero``) or a folder is refused before it is read, so nothing blocks or fills
    memory.
    """
    from thermobearing.io.inputs import read_text_limited

    return read_text_limited(path, what)


def load_toml(path) -> RunParams:
    """Read a run configuration file written by :func:`to_toml` (or any subset of it)."""
    return loads_toml(read_text(path, "config file"), source=str(path))
