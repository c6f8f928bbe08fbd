"""The on-disk store of a parameter sweep: a folder of NetCDF files with an index.

Layout of a store ``STORE/``::

    sweep.json        manifest: kind (grid, random, points), axes, base configuration and the
                      ordered list of points (id and overrides); written once, atomically
    points/<id>.nc    one simulated run per point, named by the hash of its parameters
                      (:func:`point_id`), written atomically by the worker that ran it
    index.jsonl       one JSON line per finished point (status, error, wall time, features, and
                      ``source_hash``: the package code that ran it), appended by the
                      coordinating process after the point's file is in place
    features.csv      the per-point table (override keys, status, error, features), rewritten
                      atomically from the manifest and the index
    .lock             held (``fcntl.flock``) while a sweep runs, so that two sweeps cannot share
                      one store

A crash at any moment leaves a consistent store: a point counts as finished only once its line is
in the index; a half-written NetCDF file is a hidden ``.*.part.nc`` temporary that the next run
deletes; a torn last index line is ignored and dropped when the next run rewrites the index.
"""
from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from thermobearing.errors import InputError, ThermobearingError, require
from thermobearing.io.outputs import atomic_path
from thermobearing.model.params import FIELD_INDEX, SECTIONS, RunParams

FORMAT = "thermobearing-sweep/1"
MANIFEST = "sweep.json"
INDEX = "index.jsonl"
FEATURES = "features.csv"
POINTS = "points"


# --------------------------------------------------------------------------------------- hashing
def _float_fields() -> set[str]:
    out = set()
    for sec, cls in SECTIONS.items():
        for f in dataclasses.fields(cls):
            if str(f.type).startswith("float"):
                out.add(f"{sec}.{f.name}")
    return out


_FLOAT_FIELDS = _float_fields()


def _canonical_value(key: str, value: Any) -> Any:
    """JSON-stable form: float fields as floats (300 and 300.0 hash alike), others unchanged."""
    if isinstance(value, (np.generic,)):
        value = value.item()
    if key in _FLOAT_FIELDS and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return repr(value)


def canonical_overrides(overrides: dict[str, Any]) -> dict[str, Any]:
    """Overrides with dotted keys (``temperature_K`` -> ``operating.temperature_K``), sorted."""
    out = {}
    for key, value in overrides.items():
        sec, name = FIELD_INDEX.get(key, ("?", key))
        dotted = f"{sec}.{name}"
        out[dotted] = _canonical_value(dotted, value)
    return dict(sorted(out.items()))


def _digest(obj) -> str:
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def point_id(params: RunParams | None, base: RunParams | None = None,
             overrides: dict[str, Any] | None = None) -> str:
    """Stable 16-hex-digit name of a point: the hash of its complete, resolved parameters.

    Parameters
    ----------
    params : RunParams or None
        The point's validated parameters. Two override sets that give the same parameters get
        the same id (and are run once).
    base, overrides : RunParams, dict, optional
        For a point whose overrides are invalid (``params`` is None): the id is then the hash
        of the base parameters and the canonical overrides.

    Returns
    -------
    str
    """
    if params is not None:
        return _digest(_changed(params))
    return _digest({"invalid": True, "base": _changed(base) if base is not None else {},
                    "overrides": canonical_overrides(overrides or {})})


def _changed(params: RunParams) -> dict[str, Any]:
    """The canonical values that differ from the package defaults (unset ones as None).

    Hashing only these keeps the ids of a store valid when a later version adds a parameter
    with a default; changing a default (different physics) changes the ids.
    """
    ref = {k: _canonical_value(k, v) for k, v in RunParams().flat().items()}
    cur = {k: _canonical_value(k, v) for k, v in params.flat().items()}
    out = {k: v for k, v in cur.items() if ref.get(k, _MISSING) != v}
    out.update({k: None for k in ref if k not in cur})
    return out


_MISSING = object()


# -------------------------------------------------------------------------------------- the store
def _jsonable(v):
    if isinstance(v, np.generic):
        return v.item()
    return v


class Store:
    """A sweep store folder (see the module documentation for its layout).

    Parameters
    ----------
    root : str or Path
        The store folder; created (with ``points/``) by :meth:`create_or_check`.
    """

    def __init__(self, root):
        self.root = Path(root).absolute()
        self.points_dir = self.root / POINTS
        self._lock_fd = None

    # manifest ------------------------------------------------------------------------------
    def exists(self) -> bool:
        """True when the folder holds a sweep manifest."""
        return (self.root / MANIFEST).is_file()

    def manifest(self) -> dict:
        """The manifest as a dict; :class:`InputError` if the folder is not a sweep store."""
        path = self.root / MANIFEST
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputError(f"{str(self.root)!r} is not a sweep store (no {MANIFEST})") from None
        except (OSError, ValueError) as exc:
            raise InputError(f"{str(path)!r} cannot be read ({exc.__class__.__name__})") from None
        if data.get("format") != FORMAT:
            raise InputError(f"{str(path)!r} is not a {FORMAT} manifest (format {data.get('format')!r})")
        return data

    def create_or_check(self, manifest: dict) -> None:
        """Write ``manifest`` into a new store, or check that an existing store holds the same points.

        A store is bound to one set of points: a spec change that alters the points (an axis
        value, the base configuration) raises :class:`InputError` rather than mixing two sweeps.
        """
        if self.root.exists() and not self.root.is_dir():
            raise InputError(f"--out {str(self.root)!r} is a file: give a folder for the sweep store")
        if self.exists():
            old = self.manifest()
            old_ids = [p["id"] for p in old["points"]]
            new_ids = [p["id"] for p in manifest["points"]]
            if old_ids != new_ids:
                missing = len(set(new_ids) - set(old_ids))
                extra = len(set(old_ids) - set(new_ids))
                raise InputError(
                    f"store {str(self.root)!r} holds another sweep: {missing} of these {len(new_ids)} points "
                    f"are not in it and {extra} of its {len(old_ids)} are not in this spec (a changed axis or "
                    f"base parameter); write to a new --out folder")
            return
        if self.root.exists() and any(p for p in self.root.iterdir() if p.name != ".lock"):
            raise InputError(f"--out {str(self.root)!r} exists and is not a sweep store: give a new or empty folder")
        self.points_dir.mkdir(parents=True, exist_ok=True)
        with atomic_path(self.root / MANIFEST, overwrite=True) as tmp:
            tmp.write_text(json.dumps(manifest, indent=1, default=_jsonable, allow_nan=True), encoding="utf-8")

    # lock ----------------------------------------------------------------------------------
    def lock(self) -> None:
        """Take the store's lock; :class:`InputError` if another sweep holds it."""
        if self.root.exists() and not self.root.is_dir():
            raise InputError(f"--out {str(self.root)!r} is a file: give a folder for the sweep store")
        try:
            self.root.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"cannot create the sweep store {str(self.root)!r} ({exc.strerror or exc})") from None
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not POSIX
            return
        self.check_links()
        try:
            fd = os.open(self.root / ".lock", os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0), 0o644)
        except OSError as exc:
            raise InputError(f"cannot open the lock of the sweep store {str(self.root)!r} "
                             f"({exc.strerror or exc})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise InputError(f"store {str(self.root)!r} is in use by another running sweep") from None
        self._lock_fd = fd

    def check_links(self) -> None:
        """Refuse a store whose own entries (lock, index, manifest, features, points folder) are
        symbolic links: the store never creates one, so a link there was planted to redirect its
        writes."""
        for name in (".lock", INDEX, MANIFEST, FEATURES, POINTS):
            if (self.root / name).is_symlink():
                raise InputError(f"store {str(self.root)!r}: {name!r} is a symbolic link, which this store never "
                                 "creates: remove it (the store does not follow links)")

    def unlock(self) -> None:
        """Release the lock taken by :meth:`lock`."""
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None

    # points --------------------------------------------------------------------------------
    def point_path(self, pid: str) -> Path:
        """Path of the NetCDF file of point ``pid``."""
        return self.points_dir / f"{pid}.nc"

    def clean_partial(self) -> int:
        """Delete temporaries left by a killed run (``points/.*.part.nc``); returns how many."""
        n = 0
        for d in (self.points_dir, self.root):
            if d.is_dir():
                for f in d.glob(".*.part*"):
                    with contextlib.suppress(OSError):
                        f.unlink()
                        n += 1
        return n

    def drop_unlisted(self, records: dict[str, dict]) -> int:
        """Delete point files the index does not list as finished (``ok``): written by a worker
        whose coordinator died before indexing them. They are run again; returns how many."""
        n = 0
        if self.points_dir.is_dir() and not self.points_dir.is_symlink():
            for f in self.points_dir.glob("*.nc"):
                rec = records.get(f.stem)
                if rec is None or rec.get("status") != "ok":
                    with contextlib.suppress(OSError):
                        f.unlink()
                        n += 1
        return n

    # index ---------------------------------------------------------------------------------
    def read_index(self) -> dict[str, dict]:
        """Finished points, id -> record; unreadable (torn) lines are ignored, the last record wins."""
        out: dict[str, dict] = {}
        path = self.root / INDEX
        if not path.is_file():
            return out
        with open(path, encoding="utf-8") as fh:
            for line in fh:
                try:
                    rec = json.loads(line)
                except ValueError:
                    continue
                if isinstance(rec, dict) and "id" in rec and rec.get("status") in ("ok", "failed"):
                    out[rec["id"]] = rec
        return out

    def rewrite_index(self, records: dict[str, dict]) -> None:
        """Rewrite the index atomically from ``records`` (drops torn lines and duplicates)."""
        with atomic_path(self.root / INDEX, overwrite=True) as tmp:
            with open(tmp, "w", encoding="utf-8") as fh:
                for rec in records.values():
                    fh.write(json.dumps(rec, default=_jsonable, allow_nan=True) + "\n")

    def append_index(self, rec: dict) -> None:
        """Append one record to the index and flush it to disk."""
        line = json.dumps(rec, default=_jsonable, allow_nan=True) + "\n"
        try:
            fd = os.open(self.root / INDEX, os.O_WRONLY | os.O_APPEND | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0),
                         0o666)
            with os.fdopen(fd, "a", encoding="utf-8") as fh:
                fh.write(line)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise ThermobearingError(f"cannot write the sweep index {str(self.root / INDEX)!r} "
                                     f"({exc.strerror or exc}); the store is intact, re-run to resume") from None

    # features ------------------------------------------------------------------------------
    def features_table(self, manifest: dict | None = None, records: dict | None = None) -> pd.DataFrame:
        """One row per point of the manifest, in order: ``point``, ``point_id``, the override keys,
        ``status`` (ok, failed or pending), ``error``, ``wall_s`` and every feature."""
        manifest = manifest or self.manifest()
        records = self.read_index() if records is None else records
        rows = []
        for i, p in enumerate(manifest["points"]):
            rec = records.get(p["id"], {})
            row = {"point": i, "point_id": p["id"], **p["overrides"],
                   "status": rec.get("status", "pending"), "error": rec.get("error") or "",
                   "wall_s": rec.get("wall_s", math.nan)}
            row.update(rec.get("features") or {})
            rows.append(row)
        return pd.DataFrame(rows)

    def write_features(self, manifest: dict | None = None, records: dict | None = None) -> Path:
        """Write ``features.csv`` atomically; returns its path."""
        df = self.features_table(manifest, records)
        path = self.root / FEATURES
        with atomic_path(path, overwrite=True) as tmp:
            df.to_csv(tmp, index=False)
        return path


# ------------------------------------------------------------------------------------- reading
def read_features(store) -> pd.DataFrame:
    """The per-point table of a sweep store (from its manifest and index, not the CSV).

    Parameters
    ----------
    store : str or Path

    Returns
    -------
    pandas.DataFrame
        One row per point; see :meth:`Store.features_table`.
    """
    return Store(store).features_table()


def open_point(store, point) -> xr.Dataset:
    """Load the dataset of one point of a sweep store.

    Parameters
    ----------
    store : str or Path
    point : int, str or dict
        The point's position in the sweep, its id, or its overrides (as given to the sweep, or
        any subset of them that singles it out).

    Returns
    -------
    xarray.Dataset
        The run, loaded into memory (the file is closed).
    """
    st = Store(store)
    man = st.manifest()
    pts = man["points"]
    if isinstance(point, dict):
        want = canonical_overrides(point)
        have = [canonical_overrides(p["overrides"]) for p in pts]
        match = [p for p, h in zip(pts, have) if h == want]
        if not match:  # the overrides given may be a subset that picks one point
            match = [p for p, h in zip(pts, have) if all(k in h and h[k] == v for k, v in want.items())]
        ids = list(dict.fromkeys(p["id"] for p in match))
        if not ids:
            raise InputError(f"no point of {str(st.root)!r} has the overrides {point}")
        if len(ids) > 1:
            raise InputError(f"{len(ids)} points of {str(st.root)!r} have the overrides {point}: give more keys")
        pid = ids[0]
    elif isinstance(point, (int, np.integer)):
        if not -len(pts) <= point < len(pts):
            raise InputError(f"point {point} is not allowed: the sweep has {len(pts)} points")
        pid = pts[point]["id"]
    else:
        pid = str(point)
    path = st.point_path(pid)
    if not path.is_file():
        rec = st.read_index().get(pid)
        if rec and rec["status"] == "failed":
            why = f"it failed: {rec['error']}"
        elif rec:
            why = "it was run with keep_datasets=False"
        else:
            why = "it has not been run"
        raise InputError(f"point {pid} of {str(st.root)!r} has no dataset ({why})")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def open_sweep(store, lazy: bool = False) -> xr.Dataset:
    """Combine the points of a sweep store into one labelled dataset.

    A grid sweep has one dimension per axis (``ds.sel(temperature_K=300, defect="inner")``); a
    Latin-hypercube or point-list sweep has a ``point`` dimension with the override keys as
    coordinates. Points that failed or have not run are NaN. Every numeric feature of
    ``features.csv`` is a variable over the same dimensions, with ``status`` and ``error``.

    Parameters
    ----------
    store : str or Path
    lazy : bool
        Open the point files as Dask arrays instead of loading them (for stores larger than
        memory).

    Returns
    -------
    xarray.Dataset
        Attributes common to all points are kept; per-point attributes (the swept parameters)
        are dropped in favour of the coordinates.
    """
    st = Store(store)
    man = st.manifest()
    records = st.read_index()
    table = st.features_table(man, records)
    n = len(table)
    parts = []
    for i, p in enumerate(man["points"]):
        rec = records.get(p["id"])
        path = st.point_path(p["id"])
        if rec is None or rec["status"] != "ok" or not path.is_file():
            continue
        if lazy:
            require("dask", "dask", "open_sweep(lazy=True) (Dask arrays)")
            d = xr.open_dataset(path, engine="h5netcdf", chunks={})
        else:
            with xr.open_dataset(path, engine="h5netcdf") as d0:
                d = d0.load()
        parts.append(d.expand_dims(point=[i]))
    if parts:
        ds = xr.concat(parts, dim="point", join="outer", combine_attrs="drop_conflicts",
                       data_vars="all", coords="different", compat="equals")
        ds = ds.reindex(point=np.arange(n))
    else:
        ds = xr.Dataset(coords={"point": np.arange(n)})
    ds = ds.assign_coords(point_id=("point", table["point_id"].to_numpy()))
    skip = {"point", "point_id"}
    keys = list(dict.fromkeys(k for p in man["points"] for k in p["overrides"]))
    for k in keys:
        ds = ds.assign_coords({k: ("point", table[k].to_numpy())})
    for col in table.columns:
        if col in skip or col in keys:
            continue
        vals = table[col].to_numpy()
        if col not in ("status", "error") and vals.dtype == object:
            with contextlib.suppress(TypeError, ValueError):
                vals = vals.astype(float)
        ds[col] = ("point", vals)
    if man["kind"] == "grid":
        axes = list(man["axes"])
        ds = ds.drop_vars("point").set_index(point=axes).unstack("point")
        ds = ds.reindex({ax: man["axes"][ax] for ax in axes})
        ds = ds.transpose(*axes, ...)
    ds.attrs["sweep_kind"] = man["kind"]
    ds.attrs["sweep_store"] = str(st.root)
    return ds
