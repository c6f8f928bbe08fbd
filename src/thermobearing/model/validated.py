"""The validated, frozen dataclass machinery of :mod:`thermobearing.model.params`.

A field is declared with :func:`_f` (default, one-line description, allowed range or choices, unit
in its name); :class:`_Validated` checks every field on construction and names the offending value
and what is allowed in one line (:class:`ParameterError`)."""
from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import field

from thermobearing.errors import InputError

INCH = 25.4e-3


class ParameterError(InputError):
    """A parameter value outside its allowed range; the message is one line for the user."""


def _f(default, doc, lo=None, hi=None, *, lo_open=False, hi_open=False, choices=None, optional=False,
       max_len=None):
    """A dataclass field with its documentation and allowed range in the metadata.

    A tuple default makes a list field (TOML array): each element is checked against the range,
    and there may be at most ``max_len`` elements.
    """
    kind = "bool" if isinstance(default, bool) else ("str" if isinstance(default, str) and choices is None else
                                                     "list" if isinstance(default, tuple) else "")
    return field(default=default, metadata=dict(doc=doc, lo=lo, hi=hi, lo_open=lo_open,
                                                hi_open=hi_open, choices=choices,
                                                optional=optional, kind=kind, max_len=max_len))


def _range_text(md) -> str:
    if md.get("kind") == "str":
        return "any text"
    if md.get("kind") == "bool":
        return "true or false"
    if md.get("kind") == "list":
        bounds = dict(md, kind="")
        return f"a list of at most {md['max_len']} numbers, each {_range_text(bounds)}"
    if md["choices"] is not None:
        return "one of " + ", ".join(repr(c) for c in md["choices"])
    parts = []
    if md["lo"] is not None:
        parts.append(("> " if md["lo_open"] else ">= ") + f"{md['lo']:g}")
    if md["hi"] is not None:
        parts.append(("< " if md["hi_open"] else "<= ") + f"{md['hi']:g}")
    text = " and ".join(parts) if parts else "any finite number"
    return text + (" (or unset)" if md["optional"] else "")


def allowed_range(cls, name: str) -> str:
    """Human-readable allowed range of field ``name`` of parameter group ``cls``."""
    return _range_text(cls.__dataclass_fields__[name].metadata)


def _plain_number(value):
    """A numpy integer or float (``np.int64(9)`` from ``np.arange``) as the Python int or float it
    equals, so that it is validated like one and stored, written and compared as one; others unchanged."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool) and type(value) not in (int, float):
        return int(value) if isinstance(value, numbers.Integral) else float(value)
    return value


def _check_list(value, where: str, md) -> tuple[float, ...]:
    """A list field's value as a tuple of floats, each inside the field's range."""
    if not isinstance(value, (list, tuple)) or len(value) > md["max_len"]:
        raise ParameterError(f"{where} = {value!r} is not allowed: {_range_text(md)}")
    out = []
    for v in map(_plain_number, value):
        bad = isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
        lo, hi = md["lo"], md["hi"]
        if not bad:
            bad = (lo is not None and (v <= lo if md["lo_open"] else v < lo)) or \
                  (hi is not None and (v >= hi if md["hi_open"] else v > hi))
        if bad:
            raise ParameterError(f"{where} = {list(value)!r} is not allowed: {_range_text(md)} ({v!r} is not)")
        out.append(float(v))
    return tuple(out)


class _Validated:
    """Mixin: checks every field against the range in its metadata after construction."""

    section: str = ""

    def __post_init__(self):
        for f in dataclasses.fields(self):
            md = f.metadata
            if not md:
                continue
            value = getattr(self, f.name)
            where = f"{self.section}.{f.name}"
            if value is None:
                if md["optional"]:
                    continue
                raise ParameterError(f"{where} must be set ({_range_text(md)})")
            if md["choices"] is not None:
                if value not in md["choices"]:
                    raise ParameterError(f"{where} = {value!r} is not allowed: {_range_text(md)}")
                continue
            if isinstance(f.default, str):
                if not isinstance(value, str) or not value.strip():
                    raise ParameterError(f"{where} = {value!r} is not allowed: a non-empty string")
                continue
            if isinstance(f.default, bool):
                if not isinstance(value, bool):
                    raise ParameterError(f"{where} = {value!r} is not allowed: true or false")
                continue
            if isinstance(f.default, tuple):
                object.__setattr__(self, f.name, _check_list(value, where, md))
                continue
            value = _plain_number(value)
            object.__setattr__(self, f.name, value)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ParameterError(f"{where} = {value!r} is not allowed: a number, {_range_text(md)}")
            if isinstance(f.default, int) and not isinstance(f.default, bool) and not isinstance(value, int):
                if float(value).is_integer():
                    object.__setattr__(self, f.name, int(value))
                else:
                    raise ParameterError(f"{where} = {value!r} is not allowed: an integer, {_range_text(md)}")
            if not isinstance(value, int) and not math.isfinite(value):  # ints are finite (and may be huge)
                raise ParameterError(f"{where} = {value!r} is not allowed: {_range_text(md)}")
            lo, hi = md["lo"], md["hi"]
            bad = (lo is not None and (value <= lo if md["lo_open"] else value < lo)) or \
                  (hi is not None and (value >= hi if md["hi_open"] else value > hi))
            if bad:
                raise ParameterError(f"{where} = {value!r} is not allowed: {_range_text(md)}")
        self._check()

    def _check(self):
        """Constraints between fields of one group."""
