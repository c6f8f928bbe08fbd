"""Labelled datasets of simulated records for testing and training diagnostic methods.

A dataset spec is a sweep spec (:mod:`thermobearing.sweep.spec`: ``[base]`` plus ``[grid]`` or
``[random]``); every point becomes one record. :func:`build_dataset` runs it on the sweep
machinery (local process pool, in-process, or Dask; resumable: a killed build continues where it
stopped, with no record lost or written twice) and lays the folder out as::

    DIR/points/<id>.nc   one record per point: ``pedestal_acceleration`` (m/s^2), ``tachometer``
                         (V, one pulse per revolution) and ``shaft_speed`` (rad/s) on ``time`` (s)
                         after ``numerics.settle_time_s`` (the start-up transient is left out),
                         the labels and every parameter (``config_toml``) in the attributes; read
                         it with :func:`thermobearing.io.readers.read_signal` or xarray
    DIR/labels.csv       one row per record, in spec order: ``file`` (relative path), the labels
                         of :func:`labels`, ``fs_Hz``, ``n_samples``, ``status``, ``error``
    DIR/labels.parquet   the same table, when pyarrow is installed
    DIR/sweep.json, DIR/index.jsonl, DIR/features.csv   the sweep store's own files

A record is counted only once its file is in place and its line is in the index
(:mod:`thermobearing.sweep.store`), so the label tables never name a missing file.
"""
from __future__ import annotations

import math
import time
from pathlib import Path

import pandas as pd

from thermobearing.errors import InputError
from thermobearing.io.outputs import atomic_path
from thermobearing.model.params import RunParams, ball_spot_size_deg
from thermobearing.sweep.run import SweepResult, load_spec, run_spec
from thermobearing.sweep.spec import SweepSpec
from thermobearing.sweep.store import Store

#: The channels each record keeps.
CHANNELS = ("pedestal_acceleration", "tachometer", "shaft_speed")
LABELS_CSV = "labels.csv"
LABELS_PARQUET = "labels.parquet"
#: Label columns, in table order.
LABEL_KEYS = ("fault_type", "fault_size_deg", "fault_size_mm", "fault_position", "temperature_K", "speed_rpm",
              "load_N", "snr_dB")


def labels(p: RunParams) -> dict:
    """The labels of one record.

    ``fault_type``: ``defect.location`` (``none``, ``inner``, ``outer``, ``ball`` or a ``+`` mix;
    a distributed defect adds ``+waviness`` or ``+roughness`` with its race, e.g.
    ``outer_waviness``). ``fault_size_deg``: the race defect's angular width, or the ball spot's
    on the ball (for a mix: the race size if a race is named); ``fault_size_mm``: its chord
    (race: d_race sin(theta_s / 2); ball: d_b sin(theta_b / 2)), 0 without a localized defect.
    ``fault_position``: the defect azimuth in degrees (inner: at t = 0; outer: on the outer ring)
    or ``ball N``; ``+``-joined for several. ``speed_rpm``: the constant speed, or the profile's
    highest; ``snr_dB``: the added noise, NaN for none.
    """
    d, b = p.defect, p.bearing
    parts = d.parts
    kind = d.location
    if d.distributed != "none":
        extra = f"{d.distributed_race}_{d.distributed}"
        kind = extra if kind == "none" else f"{kind}+{extra}"
    pos = []
    size_deg = size_mm = 0.0
    for part in parts:
        if part in ("inner", "outer"):
            pos += [f"{a:g}" for a in (getattr(d, f"{part}_position_deg"), *getattr(d, f"{part}_extra_positions_deg"))]
            if not size_deg:
                race = b.inner_race_diameter_m if part == "inner" else b.outer_race_diameter_m
                size_deg, size_mm = d.size_deg, race * math.sin(math.radians(d.size_deg) / 2) * 1e3
        else:
            pos += [f"ball {n}" for n in d.ball_numbers()]
    if parts == ("ball",):
        size_deg = ball_spot_size_deg(p)
        size_mm = b.ball_diameter_m * math.sin(math.radians(size_deg) / 2) * 1e3
    snr = p.sensor.snr_dB
    return {"fault_type": kind, "fault_size_deg": float(size_deg), "fault_size_mm": float(size_mm),
            "fault_position": "+".join(pos), "temperature_K": float(p.operating.temperature_K),
            "speed_rpm": float(p.operating.max_speed_rpm), "load_N": float(p.static_load_N),
            "snr_dB": math.nan if snr is None else float(snr)}


def run_record(pid: str, params: RunParams, path: str | None) -> dict:
    """Simulate one record and write its channels and labels; never raises (the sweep task).

    Returns the sweep record: ``status``, ``error``, ``wall_s`` and, as ``features``, the labels
    with ``fs_Hz`` and ``n_samples`` (so that the store's tables carry them).
    """
    from thermobearing.io.outputs import write_netcdf
    from thermobearing.model.simulate import simulate

    t0 = time.perf_counter()
    try:
        lab = labels(params)
        ds = simulate(params, progress=False)
        # The settling transient (numerics.settle_time_s) is not part of a record.
        rec = ds[list(CHANNELS)].isel(time=ds["time"].values > params.numerics.settle_time_s)
        rec.attrs = dict(ds.attrs)
        rec.attrs.update({f"label.{k}": v for k, v in lab.items()})
        rec.attrs["title"] = "thermobearing dataset record"
        if path is not None:
            write_netcdf(rec, path, overwrite=True)
        lab.update(fs_Hz=float(params.numerics.output_rate_Hz), n_samples=int(rec.sizes["time"]))
        return {"id": pid, "status": "ok", "error": None, "wall_s": time.perf_counter() - t0, "features": lab}
    except Exception as exc:  # a record's failure is data, not a crash of the build
        msg = " ".join(str(exc).split()) or repr(exc)
        return {"id": pid, "status": "failed", "error": f"{type(exc).__name__}: {msg}",
                "wall_s": time.perf_counter() - t0, "features": {}}


def label_table(root) -> pd.DataFrame:
    """The label table of a dataset folder, from its store (one row per record, in spec order)."""
    st = Store(root)
    manifest = st.manifest()
    records = st.read_index()
    rows = []
    for p in manifest["points"]:
        pid = p["id"]
        r = records.get(pid, {"status": "pending", "error": None, "features": {}})
        feats = r.get("features") or {}
        row = {"file": f"points/{pid}.nc" if r["status"] == "ok" else "", "id": pid}
        row.update({k: feats.get(k) for k in (*LABEL_KEYS, "fs_Hz", "n_samples")})
        row.update(status=r["status"], error=r.get("error"))
        rows.append(row)
    return pd.DataFrame(rows)


def write_label_tables(root) -> list[Path]:
    """Write ``labels.csv`` (and ``labels.parquet`` with pyarrow) atomically; returns the paths."""
    root = Path(root)
    df = label_table(root)
    out = []
    with atomic_path(root / LABELS_CSV, overwrite=True) as tmp:
        df.to_csv(tmp, index=False)
    out.append(root / LABELS_CSV)
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return out
    with atomic_path(root / LABELS_PARQUET, overwrite=True) as tmp:
        df.to_parquet(tmp, index=False)
    out.append(root / LABELS_PARQUET)
    return out


def build_dataset(spec: SweepSpec | str | Path, out, **kw) -> SweepResult:
    """Build (or resume) the dataset of ``spec`` in the folder ``out``.

    Parameters
    ----------
    spec : SweepSpec, or the path of a spec file
    out : str or Path
        The dataset folder (created; the same folder resumes a killed build).
    **kw
        As :func:`thermobearing.sweep.run.run_sweep`: ``workers``, ``client`` (Dask),
        ``progress``, ``retry_failed``.

    Returns
    -------
    SweepResult
    """
    if not isinstance(spec, SweepSpec):
        spec = load_spec(spec)
    if "keep_datasets" in kw or "task" in kw:
        raise InputError("build_dataset always writes one record file per point")
    result = run_spec(spec, out, task=run_record, **kw)
    write_label_tables(out)
    return result


def open_record(root, i: int):
    """Record ``i`` (spec order) of a dataset folder as an :class:`xarray.Dataset`."""
    import xarray as xr

    df = pd.read_csv(Path(root) / LABELS_CSV)
    if not 0 <= i < len(df):
        raise InputError(f"record {i} is not allowed: the dataset has {len(df)} records (0 to {len(df) - 1})")
    name = df.loc[i, "file"]
    if not isinstance(name, str) or not name:
        raise InputError(f"record {i} has no file (status {df.loc[i, 'status']})")
    with xr.open_dataset(Path(root) / name, engine="h5netcdf") as ds:
        return ds.load()
