"""NetCDF reader (this package's simulations), with a bounded cost on any file.

A corrupt HDF5 file can make the HDF5 library loop for ever inside a C call (an attribute holding
object references whose heap is damaged), where no Python timeout reaches. Where the system can
fork, the whole read is therefore tried first in a child process that is killed after
:data:`NETCDF_TIMEOUT_S` (plus 1 s per 50 MB); only a file the child read to the end (or refused
cleanly) is then read here.
"""
from __future__ import annotations

import os
import select
import signal
import time
import warnings
from pathlib import Path

import numpy as np

from thermobearing.errors import InputError

#: Seconds a NetCDF file may take to read, plus 1 s per 50 MB of file.
NETCDF_TIMEOUT_S = 20.0

#: Time units of the ``time`` coordinate, in seconds; anything else is refused.
TIME_UNITS_S = {"s": 1.0, "sec": 1.0, "secs": 1.0, "second": 1.0, "seconds": 1.0,
                "ms": 1e-3, "msec": 1e-3, "millisecond": 1e-3, "milliseconds": 1e-3,
                "us": 1e-6, "\u00b5s": 1e-6, "\u03bcs": 1e-6, "microsecond": 1e-6, "microseconds": 1e-6,
                "ns": 1e-9, "nanosecond": 1e-9, "nanoseconds": 1e-9,
                "min": 60.0, "minute": 60.0, "minutes": 60.0, "h": 3600.0, "hr": 3600.0, "hour": 3600.0,
                "hours": 3600.0}


def _line(text) -> str:
    return " ".join(str(text).split())


def time_scale_s(units, path) -> float:
    """Seconds per unit of a time coordinate's ``units`` (``"ms"``, ``"seconds since 2000-01-01"`` ...)."""
    if units is None:
        raise InputError(f"{path}: the 'time' coordinate has no units attribute: add one (s, ms, us ...)")
    u = str(units).strip()
    word = u.split(" since ")[0].strip().lower() if " since " in u.lower() else u.lower()
    if word not in TIME_UNITS_S:
        raise InputError(f"{path}: time units {u[:40]!r} are not allowed: one of s, ms, us, ns, min, h "
                         "(optionally 'UNIT since DATE')")
    return TIME_UNITS_S[word]


def _read(path: Path, channel, max_samples: int) -> dict:
    import xarray as xr
    with open(path, "rb") as fh:
        magic = fh.read(4)
    engine = "scipy" if magic.startswith(b"CDF") else "h5netcdf"
    if engine == "h5netcdf":
        # Read every object's attributes with h5py first: h5netcdf fails on a corrupt attribute inside
        # its constructor, and its __del__ then prints an AttributeError traceback on stderr.
        import h5py
        try:
            with h5py.File(path, "r") as f:
                dict(f.attrs)
                f.visititems(lambda _name, obj: dict(obj.attrs) and None)
        except Exception as exc:  # noqa: BLE001 - any HDF5 failure is a corrupt file
            raise InputError(f"{path}: unreadable, corrupt or truncated NetCDF file ({type(exc).__name__}: "
                             f"{_line(exc)[:200]})") from None
    with warnings.catch_warnings():  # h5netcdf/xarray warnings would go to stderr beside the answer
        warnings.simplefilter("ignore")
        ds = xr.open_dataset(path, engine=engine, decode_times=False, decode_timedelta=False)
    with ds:
        name = "pedestal_acceleration" if channel is None else str(channel)
        source = None
        on_time = [str(v) for v in ds.data_vars if ds[v].dims == ("time",)]
        if channel is None and name not in ds.data_vars and len(on_time) == 1:
            # Not a simulation of this package: its one time series is the recording, as the one
            # vector of a generic .mat file or the first column of a CSV file is.
            name, source = on_time[0], "the file's only variable on 'time'"
        if name not in ds.data_vars:
            raise InputError(f"{path}: no variable {name!r}: available are " + ", ".join(map(str, ds.data_vars)))
        da = ds[name]
        if da.dims != ("time",) or "time" not in ds.coords:
            raise InputError(f"{path}: variable {name!r} has dims {da.dims}: a 1-D variable on a 'time' coordinate is needed")
        if da.size > max_samples:  # declared size, before anything is decompressed
            raise InputError(f"{path}: variable {name!r} holds {da.size} samples: at most {max_samples} are allowed")
        scale = time_scale_s(ds["time"].attrs.get("units"), path)
        try:
            t = np.asarray(ds["time"].values, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"{path}: the 'time' coordinate is not numeric") from None
        dt = np.diff(t) * scale
        if dt.size == 0 or not np.all(np.isfinite(dt)) or np.any(dt <= 0) or np.ptp(dt) > 1e-6 * np.median(dt) + 1e-15:
            raise InputError(f"{path}: the 'time' coordinate is not uniformly increasing: a uniform sampling is needed")
        attrs = {k: (v.item() if isinstance(v, np.generic) else v.tolist() if isinstance(v, np.ndarray) else v)
                 for k, v in ds.attrs.items()}
        get = lambda key: attrs.get(key, attrs.get(f"param.{key}"))  # noqa: E731 - simulate() prefixes "param."
        rpm = get("operating.speed_rpm")
        if rpm is None and isinstance(attrs.get("shaft_Hz"), (int, float)):
            rpm = 60.0 * attrs["shaft_Hz"]
        meta = dict(format="netcdf", file=str(path), fs_source="time coordinate",
                    temperature_K=get("operating.temperature_K"),
                    mean_omega_o_rpm=attrs.get("mean_omega_o_rpm"), attrs=attrs)
        fs = 1.0 / float(np.median(dt))
        fs = float(round(fs)) if abs(fs - round(fs)) < 1e-9 * fs else fs
        if source is not None:
            meta["channel_source"] = source
        return dict(samples=da.values, fs=fs, unit=str(da.attrs.get("units", "unknown")),
                    channel=name, rpm=rpm, meta=meta)


def _trial_in_child(path: Path, channel, max_samples: int) -> None:
    """Read ``path`` in a forked child under a time limit; refuse the file if the child hangs or dies."""
    import h5py  # noqa: F401 - imported here, before the fork, so that the child does not import them again
    import xarray  # noqa: F401
    limit = NETCDF_TIMEOUT_S + os.path.getsize(path) / 50e6
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # child: no output, no cleanup handlers of the parent (pytest, atexit)
        code = 0
        try:
            os.close(r)
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.dup2(devnull, 2)
            try:
                _read(path, channel, max_samples)
            except InputError:
                code = 3
            except BaseException:  # noqa: BLE001 - the parent reports it, reading again
                code = 4
            os.write(w, b"done")
        finally:
            os._exit(code)
    os.close(w)
    try:
        deadline = time.monotonic() + limit
        done = False
        while not done:
            left = deadline - time.monotonic()
            if left <= 0:
                break
            ready, _, _ = select.select([r], [], [], min(left, 1.0))
            done = bool(ready) and os.read(r, 16) == b"done"
            if ready and not done:  # the child closed the pipe without a word: it died
                break
        if not done:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    finally:
        os.close(r)
    _, status = os.waitpid(pid, 0)
    if not done:
        if os.WIFSIGNALED(status) and os.WTERMSIG(status) != signal.SIGKILL:
            raise InputError(f"{path}: corrupt NetCDF file: reading it crashed the HDF5 library "
                             f"(signal {os.WTERMSIG(status)})")
        raise InputError(f"{path}: corrupt NetCDF file: reading it did not finish within {limit:.0f} s "
                         "(the HDF5 library loops on it)")


def read_netcdf(path: Path, channel, max_samples: int) -> dict:
    """One variable (default ``pedestal_acceleration``) of a NetCDF file, on a uniform ``time`` coordinate."""
    if hasattr(os, "fork"):
        _trial_in_child(path, channel, max_samples)
    return _read(path, channel, max_samples)
