"""Old spellings of renamed arguments, options and keys: still accepted, with a notice naming the new one.

The package keeps one spelling per concept (``speed_rpm`` for the shaft speed, ``confidence_level``
for an interval's confidence, ``spin_law`` for an outer-ring spin law, ``--set`` for a parameter or
setting override). Scripts and files
written for an older spelling keep working: each use of an old spelling warns with
:class:`RenamedWarning` (a :class:`DeprecationWarning`; the command line prints it as one line on
stderr), and giving both spellings at once is an :class:`~thermobearing.errors.InputError` naming
both values.

>>> rename_keys({"speed_rpm": 1800.0}, SPEED_KEYS)
{'speed_rpm': 1800.0}
"""
from __future__ import annotations

import argparse
import warnings

from thermobearing.errors import InputError

#: Old keyword / JSON key -> new, for the shaft speed and its uncertainty (docs/getting_started.rst).
SPEED_KEYS = {"rpm": "speed_rpm", "rpm_std": "speed_rpm_std"}
#: Old table name -> new in a law file (``calibrate --spin-law-out``; docs/howto/thermometry.rst).
LAW_FILE_KEYS = {"law": "spin_law"}


class RenamedWarning(DeprecationWarning):
    """An old spelling was used; the message names the new one."""


def notice(old: str, new: str, where: str = "", stacklevel: int = 3) -> None:
    """Warn that ``old`` is deprecated in favour of ``new`` (``where``: e.g. the file it was read from)."""
    at = f" ({where})" if where else ""
    warnings.warn(f"{old} is deprecated{at}: use {new}", RenamedWarning, stacklevel=stacklevel)


def both_given(new: str, new_value: str, old: str, old_value: str, where: str = "") -> InputError:
    """The one-line refusal of a new spelling and its deprecated one given together (values as shown)."""
    at = f" in {where}" if where else ""
    return InputError(f"{new} {new_value} and {old} {old_value} are both given{at}: they are the same quantity; "
                      f"give only {new} ({old} is its deprecated spelling)")


def rename_keys(mapping: dict, renames: dict, where: str = "") -> dict:
    """A copy of ``mapping`` with each old key of ``renames`` (old -> new) under its new name, with a
    notice; an :class:`InputError` when a mapping holds both spellings."""
    out = dict(mapping)
    for old, new in renames.items():
        if old in out:
            value = out.pop(old)
            if new in out:
                raise both_given(new, f"= {out[new]!r}", old, f"= {value!r}", where)
            notice(f"key {old!r}", f"{new!r}", where, stacklevel=4)
            out[new] = value
    return out


# --- command line ------------------------------------------------------------------------------

def add_alias(ap: argparse.ArgumentParser, old_flag: str, new_flag: str, **kwargs) -> None:
    """Accept ``old_flag`` as a deprecated spelling of ``new_flag``, hidden from --help; resolve it
    with :func:`resolve_aliases` after parsing (same ``type``/``action`` as the new option)."""
    ap.add_argument(old_flag, dest=_alias_dest(old_flag), help=argparse.SUPPRESS, **kwargs)
    aliases = ap.get_default("_renamed_flags") or ()
    ap.set_defaults(_renamed_flags=tuple(aliases) + ((old_flag, new_flag),))


def _alias_dest(flag: str) -> str:
    return "_old_" + flag.lstrip("-").replace("-", "_")


def _dest(ap_flag: str) -> str:
    return ap_flag.lstrip("-").replace("-", "_")


def resolve_aliases(args, dests: dict | None = None) -> None:
    """Fold each deprecated option given into its new one (a notice on stderr through the command
    line's warning display), or refuse both at once naming both values. ``dests``: new flag -> its
    ``dest`` where that is not the flag's own name (``--fs-Hz`` -> ``fs_Hz``)."""
    for old_flag, new_flag in getattr(args, "_renamed_flags", ()):
        old_dest = _alias_dest(old_flag)
        new_dest = (dests or {}).get(new_flag, _dest(new_flag))
        old_value = getattr(args, old_dest, None)
        if old_value is None or old_value == []:
            continue
        new_value = getattr(args, new_dest, None)
        if isinstance(old_value, list):  # append options (--setting): the old ones after the new ones
            if new_value:
                raise both_given(new_flag, repr(' '.join(new_value)), old_flag, repr(' '.join(old_value)))
            notice(old_flag, new_flag, stacklevel=2)
            setattr(args, new_dest, list(old_value))
            continue
        if new_value is not None:
            raise both_given(new_flag, repr(new_value), old_flag, repr(old_value))
        notice(old_flag, new_flag, stacklevel=2)
        setattr(args, new_dest, old_value)


def renamed_attr(obj, old: str, new: str):
    """``obj.<new>``, read through its deprecated name ``old`` (with a notice): for a property
    ``old = property(lambda self: renamed_attr(self, "old", "new"))``."""
    notice(f"{type(obj).__name__}.{old}", f"{type(obj).__name__}.{new}", stacklevel=4)
    return getattr(obj, new)


def renamed_kwargs(**renames):
    """Decorator: accept each old keyword of ``renames`` (``old="new"``) for the parameter ``new``,
    with a notice; the old and the new one both given (by keyword or position) is an
    :class:`InputError` naming both values. The signature shown (``inspect``, the docs) is the new one.

    >>> @renamed_kwargs(rpm="speed_rpm")
    ... def shaft_Hz(speed_rpm):
    ...     return speed_rpm / 60
    >>> shaft_Hz(speed_rpm=1800.0)
    30.0
    """
    import functools
    import inspect

    def wrap(f):
        params = list(inspect.signature(f).parameters)
        position = {new: params.index(new) for new in renames.values()}
        shown = f.__qualname__.removesuffix(".__init__")  # Signal(rpm=), not Signal.__init__(rpm=)

        @functools.wraps(f)
        def inner(*args, **kwargs):
            for old, new in renames.items():
                if old in kwargs:
                    value = kwargs.pop(old)
                    if new in kwargs or position[new] < len(args):
                        given = kwargs[new] if new in kwargs else args[position[new]]
                        raise both_given(new, f"= {given!r}", old, f"= {value!r}")
                    notice(f"{shown}({old}=)", f"{new}=", stacklevel=3)
                    kwargs[new] = value
            return f(*args, **kwargs)

        return inner

    return wrap
