"""Result objects as JSON files: ``result.save(path)`` and ``Type.load(path)`` give back an equal object.

A file holds ``{"format": "thermobearing-result", "type": <class name>, "thermobearing_version": ...,
"data": <the fields>}``. Floats are written with :func:`repr` precision, so they read back
bit-identical; NaN and infinities as JSON's common extensions ``NaN`` / ``Infinity`` (Python's
``json``, pandas and NumPy read them). Files are written through :func:`~thermobearing.io.outputs.atomic_path`
(never over an existing file without ``overwrite=True``) and read with the size limit of a text input.
"""
from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from thermobearing.errors import InputError
from thermobearing.io.inputs import read_text_limited
from thermobearing.io.outputs import atomic_path

FORMAT = "thermobearing-result"
#: Largest result file read, bytes (a creep result with its lines is a few kB).
MAX_RESULT_BYTES = 16 * 1024 * 1024


def _plain(v):
    """JSON-able copy: dataclasses as dicts of their fields, tuples as lists, numpy scalars as numbers."""
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return {f.name: _plain(getattr(v, f.name)) for f in dataclasses.fields(v)}
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return v.tolist()
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):  # numpy scalar
        return v.item()
    return v


def same(a, b) -> bool:
    """Field-by-field equality in which NaN equals NaN (a result that holds a NaN equals its copy)."""
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        return type(a) is type(b) and all(same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return isinstance(b, (list, tuple)) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and a.dtype.kind == b.dtype.kind and bool(
            np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


class SavedAsJson:
    """Mixin of a frozen result dataclass: :meth:`save` and :meth:`load` (a JSON file), equality
    that counts NaN equal to NaN. A class whose fields hold other result types rebuilds them in
    :meth:`from_fields`."""

    def __eq__(self, other):
        return same(self, other) if type(other) is type(self) else NotImplemented

    def __hash__(self):  # consistent with __eq__: equal objects write the same JSON
        return hash(json.dumps(_plain(self), sort_keys=True))

    def save(self, path, *, overwrite: bool = False) -> Path:
        """Write this result to ``path`` as JSON; :meth:`load` reads it back as an equal object.

        An existing ``path`` is kept and :class:`~thermobearing.errors.OutputExistsError` raised
        unless ``overwrite=True``.
        """
        from thermobearing import __version__

        doc = {"format": FORMAT, "type": type(self).__name__, "thermobearing_version": __version__,
               "data": _plain(self)}
        text = json.dumps(doc, indent=1)
        with atomic_path(path, overwrite) as tmp:
            tmp.write_text(text + "\n")
        return Path(path)

    @classmethod
    def load(cls, path):
        """Read a file written by :meth:`save` of this type."""
        text = read_text_limited(path, "result file", MAX_RESULT_BYTES)
        try:
            doc = json.loads(text)
        except ValueError as exc:
            raise InputError(f"result file {str(path)!r} is not JSON: {exc}") from None
        if not isinstance(doc, dict) or doc.get("format") != FORMAT or not isinstance(doc.get("data"), dict):
            raise InputError(f"result file {str(path)!r} is not a thermobearing result (written by .save())")
        if doc.get("type") != cls.__name__:
            raise InputError(f"result file {str(path)!r} holds a {doc.get('type')}, not a {cls.__name__}: read it "
                             f"with {doc.get('type')}.load()")
        try:
            return cls.from_fields(doc["data"])
        except (TypeError, KeyError, ValueError) as exc:
            raise InputError(f"result file {str(path)!r} does not hold a valid {cls.__name__}: "
                             f"{' '.join(str(exc).split())}") from None

    @classmethod
    def from_fields(cls, data: dict):
        """The object from the fields :meth:`save` wrote (override to rebuild nested results)."""
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = set(data) - names
        if unknown:
            raise KeyError(f"unknown fields {sorted(unknown)}")
        return cls(**data)
