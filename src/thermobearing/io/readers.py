"""Readers for recorded and simulated vibration signals; they all return one :class:`Signal`.

Formats (docs/diagnosis.rst §4 for the data conventions), chosen by extension and, when that is
unknown, by the file's first bytes:

* CWRU ``.mat``: variables ``X<rec>_DE_time``, ``_FE_time``, ``_BA_time`` and ``X<rec>RPM``,
  found by pattern (174.mat holds ``X173_*``); unit g; default channel DE; sampling rate from the
  record number in the variable names (:data:`CWRU_48K_RECORDS` at 48 kHz, others 12 kHz). A file
  name that says another rate (``48k``/``12k``, a record number of the other rate) is an error
  naming both, unless ``fs_Hz`` is given.
* MFPT ``.mat``: struct ``bearing`` with ``gs`` (g), ``sr`` (Hz), ``rate`` (shaft Hz), ``load``.
* Any other ``.mat`` with one numeric vector (or several, chosen with ``channel``); two
  sampling-rate variables that disagree (``fs`` and ``Fs``) are an error.
* WAV (:mod:`thermobearing.io.wav`): 8-, 16-, 24- and 32-bit integer PCM in ``counts``, float WAV
  in ``FS`` (full scale); ``sensitivity`` (units per count or per full scale) turns them into
  physical units. Never normalised silently; malformed headers and short data chunks are refused.
* CSV/TXT: numeric columns, optional header, optional JSON sidecar ``<file>.json`` (or
  ``<stem>.json``) with ``fs_Hz``, ``unit``, ``speed_rpm`` (``rpm``: its deprecated spelling), ``channel``, ``bearing`` (a catalogue name or
  a TOML file in the sidecar's folder). A time column and a sidecar rate that disagree are an
  error. IMS ASCII snapshots are recognised by content and layout only (tab separated, 4 or 8
  columns of three-decimal values, 20,480 rows, no sidecar): 20 kHz, 2000 rpm, channels ch1..ch8.
* NetCDF simulations of this package (:mod:`thermobearing.io.netcdf`): variable
  ``pedestal_acceleration`` on a ``time`` coordinate with time units, rpm from the attribute
  ``operating.speed_rpm``. Any other NetCDF file: the variable named by ``channel``, by default
  the file's only 1-D variable on ``time`` (several: an error naming them).

Only regular files are read, and no file may declare more than :data:`MAX_SAMPLES` samples per
channel (checked before loading); see docs/howto/limits.rst for every limit.

Every failure raises :class:`~thermobearing.errors.InputError` with a one-line message.
"""
from __future__ import annotations

import json
import math
import os
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from thermobearing.errors import InputError
from thermobearing.renames import notice, rename_keys, renamed_kwargs
from thermobearing.io.mat import CWRU_48K_RECORDS, MAX_ELEMENTS, _read_mat  # noqa: F401  (CWRU_48K_RECORDS: public here)

__all__ = ["Signal", "read_signal", "CWRU_48K_RECORDS", "MIN_SAMPLES", "FS_MAX_HZ", "MAX_SAMPLES"]

MIN_SAMPLES = 256          #: default shortest accepted signal
FS_MIN_HZ = 1.0            #: lowest accepted sampling rate
FS_MAX_HZ = 1e8            #: highest accepted sampling rate (100 MHz)
#: Most samples per channel a file may declare (checked before anything is loaded): 10^8 is 35 min
#: at 48 kHz, 0.8 GB as float64.
MAX_SAMPLES = MAX_ELEMENTS
MAX_TEXT_DATA_BYTES = 2**30   #: largest CSV/TXT recording, bytes (long records belong in WAV or NetCDF)
SIDECAR_MAX_BYTES = 2**20     #: largest JSON sidecar, bytes

IMS_FS_HZ, IMS_RPM, IMS_ROWS = 20000.0, 2000.0, 20480

_IMS_NAME = re.compile(r"\d{4}\.\d{2}\.\d{2}\.\d{2}\.\d{2}\.\d{2}")
_TIME_COLS = ("time", "t", "time_s", "time [s]", "t_s", "seconds")


def _line(text: Any) -> str:
    """``text`` as one line."""
    return " ".join(str(text).split())


@dataclass(frozen=True, eq=False)
class Signal:
    """One channel of a vibration recording, in physical units where known.

    Attributes
    ----------
    samples : numpy.ndarray
        1-D, float64, finite, read-only.
    fs_Hz : float
        Sampling rate, Hz.
    unit : str
        Unit of the samples (``g``, ``m/s^2``, ``counts``, ``FS`` ...).
    channel : str
        Channel or variable name.
    speed_rpm : float or None
        Shaft (inner-ring) speed in rpm when the file states it (``rpm``: its deprecated spelling).
    metadata : dict
        Format-specific information (``format``, record number, load, where fs came from ...).
    source : str
        The file read ("" for signals built in memory).
    """

    samples: np.ndarray
    fs_Hz: float
    unit: str = "unknown"
    channel: str = "0"
    speed_rpm: float | None = None
    metadata: dict = field(default_factory=dict)
    source: str = ""

    def __post_init__(self):
        where = f"{self.source}: " if self.source else ""
        x = _check_samples(self.samples, where, self.channel)
        object.__setattr__(self, "samples", x)
        object.__setattr__(self, "fs_Hz", _check_fs(self.fs_Hz, where))
        if self.speed_rpm is not None:
            object.__setattr__(self, "speed_rpm", _check_rpm(self.speed_rpm, where))
        object.__setattr__(self, "channel", str(self.channel))
        object.__setattr__(self, "unit", str(self.unit))
        object.__setattr__(self, "source", str(self.source))
        object.__setattr__(self, "metadata", dict(self.metadata))

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return int(self.samples.size)

    @property
    def duration_s(self) -> float:
        """Record length n_samples / fs_Hz, s."""
        return self.samples.size / self.fs_Hz

    @property
    def shaft_Hz(self) -> float | None:
        """Shaft rate speed_rpm / 60, Hz, or None."""
        return None if self.speed_rpm is None else self.speed_rpm / 60.0

    @property
    def rpm(self) -> float | None:
        """Deprecated spelling of :attr:`speed_rpm`."""
        notice("Signal.rpm", "Signal.speed_rpm")
        return self.speed_rpm

    @property
    def time_s(self) -> np.ndarray:
        """Sample times, s, starting at 0."""
        return np.arange(self.samples.size) / self.fs_Hz

    def __repr__(self) -> str:
        return (f"Signal(n_samples={self.n_samples}, fs_Hz={self.fs_Hz:g}, unit={self.unit!r}, "
                f"channel={self.channel!r}, speed_rpm={self.speed_rpm!r}, source={self.source!r})")


# Signal(..., rpm=...): the deprecated spelling of speed_rpm, still accepted (thermobearing.renames).
Signal.__init__ = renamed_kwargs(rpm="speed_rpm")(Signal.__init__)


def _check_samples(x, where: str, channel, min_samples: int = 1) -> np.ndarray:
    arr = np.asarray(x)
    if arr.dtype.kind not in "biuf":
        raise InputError(f"{where}channel {channel!s} has dtype {arr.dtype} which is not allowed: a real numeric array")
    arr = np.squeeze(arr) if arr.ndim > 1 else arr
    if arr.ndim != 1:
        raise InputError(f"{where}channel {channel!s} has shape {np.shape(x)} which is not allowed: a 1-D vector")
    if arr.size < max(1, min_samples):
        what = "is empty" if arr.size == 0 else f"has {arr.size} samples, too short"
        raise InputError(f"{where}channel {channel!s} {what}: at least {max(1, min_samples)} samples are needed")
    out = np.array(arr, dtype=np.float64, order="C", copy=True)
    bad = ~np.isfinite(out)
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(f"{where}channel {channel!s} holds {int(bad.sum())} NaN/inf samples (first at index {i}, "
                         f"value {out[i]}): only finite samples are allowed")
    out.flags.writeable = False
    return out


def _check_number(v, what: str, lo: float, hi: float, where: str = "", lo_open: bool = False) -> float:
    """``v`` as a float in [lo, hi] (or (lo, hi]), else a one-line InputError."""
    try:
        x = float(v) if not isinstance(v, bool) else math.nan
    except (TypeError, ValueError):
        x = math.nan
    if not (math.isfinite(x) and (x > lo if lo_open else x >= lo) and x <= hi):
        raise InputError(f"{where}{what} = {v!r} is not allowed: must be {'>' if lo_open else '>='} {lo:g} and <= {hi:g}")
    return x


def _check_fs(fs, where: str = "") -> float:
    return _check_number(fs, "sampling rate fs_Hz", FS_MIN_HZ, FS_MAX_HZ, where)


#: Largest shaft speed a recording may state or be given, rpm.
SPEED_MAX_RPM = 1e6


def _check_rpm(rpm, where: str = "") -> float:
    return _check_number(rpm, "speed_rpm", 0.0, SPEED_MAX_RPM, where, lo_open=True)


# ---------------------------------------------------------------------------------------------- WAV
def _read_wav(path: Path, channel) -> dict:
    from thermobearing.io.wav import read_wav
    return read_wav(path, channel, _column_index, MAX_SAMPLES)


# ----------------------------------------------------------------------------------------- CSV/TXT
def _column_index(channel, names: list[str], path: Path) -> int:
    """0-based column for ``channel``: an int or digit string (0-based), ``chN`` (1-based) or a name."""
    if channel is None:
        return 0
    c = str(channel).strip()
    low = [n.lower() for n in names]
    if c.lower() in low:
        return low.index(c.lower())
    if re.fullmatch(r"\d+", c) and int(c) < len(names):
        return int(c)
    g = re.fullmatch(r"ch(\d+)", c.lower())
    if g and 1 <= int(g.group(1)) <= len(names):
        return int(g.group(1)) - 1
    raise InputError(f"{path}: channel {c!r} not found: allowed are 0..{len(names) - 1} (0-based index) or "
                     + ", ".join(names))


def _sidecar(path: Path) -> tuple[dict, Path | None]:
    from thermobearing.io.inputs import read_text_limited
    for cand in (path.with_name(path.name + ".json"), path.with_suffix(".json")):
        if cand != path and os.path.lexists(cand):
            text = read_text_limited(cand, "sidecar", SIDECAR_MAX_BYTES)
            try:
                d = json.loads(text)
            except json.JSONDecodeError as exc:
                raise InputError(f"{cand}: sidecar is not valid JSON: {_line(exc)}") from None
            if not isinstance(d, dict):
                raise InputError(f"{cand}: sidecar must hold one JSON object with fs_Hz, unit, speed_rpm, channel")
            d = rename_keys(d, {"rpm": "speed_rpm"}, f"sidecar {cand}")
            _check_sidecar_keys(d, cand)
            if isinstance(d.get("bearing"), str):
                d["bearing"] = _sidecar_bearing(d["bearing"], cand)
            return d, cand
    return {}, None


SIDECAR_KEYS = ("fs_Hz", "unit", "speed_rpm", "channel", "bearing", "temperature_K")


def _check_sidecar_keys(d: dict, side: Path) -> None:
    """Other keys are the user's metadata and are kept; one that is nearly a key read here (fs_hz,
    bearng, units) is a typo that would be ignored silently, and a key read here must have a
    usable type (a bearing given as a list named no bearing)."""
    import difflib

    for k in d:
        if k in SIDECAR_KEYS or not isinstance(k, str):
            continue
        if any(k.startswith(c + "_") for c in SIDECAR_KEYS):
            continue  # a key of its own built on one read here (speed_rpm_std), not a typo of it
        close = [c for c in SIDECAR_KEYS if c.lower() == k.lower()] or difflib.get_close_matches(
            k, SIDECAR_KEYS, n=1, cutoff=0.8)
        if close:
            raise InputError(f"{side}: sidecar key {k!r} is not allowed; did you mean {close[0]!r}? (keys read: "
                             + ", ".join(SIDECAR_KEYS) + "; others are kept as metadata)")
    kinds = {"unit": (str,), "channel": (str, int), "bearing": (str, int, float)}
    for k, types in kinds.items():
        if k in d and (not isinstance(d[k], types) or isinstance(d[k], bool)):
            raise InputError(f"{side}: {k} = {d[k]!r} is not allowed: "
                             + {"unit": "a text such as \"g\"", "channel": "a column name or number",
                                "bearing": "a catalogue name or a TOML file beside the sidecar"}[k])


def _sidecar_bearing(name: str, side: Path) -> str:
    """A bearing file a sidecar names: relative to the sidecar, inside its folder (a catalogue name is
    returned as it is). A sidecar travels with a recording from elsewhere; it must not make this
    program open ``/etc/passwd`` or ``../../secret.toml`` (nor say whether they exist)."""
    if not (name.lower().endswith(".toml") or "/" in name or "\\" in name or name.startswith(".")):
        return name
    from thermobearing.io.inputs import path_problem
    folder = side.parent.resolve()
    if Path(name).is_absolute() or path_problem(name):
        raise InputError(f"{side}: bearing {name[:80]!r} is not allowed: a sidecar may only name a bearing file in "
                         "its own folder (a relative path); pass other files with --bearing")
    target = (folder / name).resolve()
    if not target.is_relative_to(folder):
        raise InputError(f"{side}: bearing {name[:80]!r} is not allowed: it leaves the sidecar's folder; a sidecar "
                         "may only name a bearing file in its own folder; pass other files with --bearing")
    return str(target)


_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|nan|inf|-inf", re.I)
_IMS_VALUE = re.compile(r"-?\d+\.\d{3}")


def _read_text(path: Path, channel) -> dict:
    import pandas as pd
    size = path.stat().st_size
    if size > MAX_TEXT_DATA_BYTES:
        raise InputError(f"{path}: text file of {size} bytes: at most {MAX_TEXT_DATA_BYTES} are allowed "
                         "(convert long records to WAV or NetCDF)")
    with open(path, "r", encoding="utf-8", errors="replace") as fh:
        # a bounded look at the first rows: a file without line breaks must not be read whole here
        raw = [fh.readline(65536) for _ in range(50)]
    lines = [ln.split("#", 1)[0] for ln in raw if ln.strip() and not ln.lstrip().startswith("#")]
    lines = [ln for ln in lines if ln.strip()]
    if not lines:
        raise InputError(f"{path}: no data rows (empty or only comments)")
    first = lines[0]  # a trailing comment ("1.0,2.0  # start") is not part of the row
    # A semicolon beside commas is the European layout (1,5;2,5): ";" separates, "," is the decimal
    # mark; read as comma-separated it gave "column '12573;0' is not numeric".
    # the separator from the first rows, not the first alone: a one-value first row made a file of
    # "a,b" rows whitespace-separated, refused as "column 'ch1' is not numeric (row 2: 'a,b')"
    probe = "".join(lines[:5])
    european = "\t" not in probe and ";" in probe and any(";" in ln and "," in ln for ln in lines[:5])
    sep = "\t" if "\t" in probe else ";" if european else "," if "," in probe else ";" if ";" in probe else r"\s+"
    decimal = "," if european else "."
    tokens = [t.strip().replace(",", ".") if european else t.strip() for t in re.split(sep, first.strip())]
    header = not all(_NUMBER.fullmatch(t) for t in tokens)
    df = pd.read_csv(path, sep=sep, decimal=decimal, header=0 if header else None, comment="#",
                     engine="c" if sep != r"\s+" else "python",
                     skipinitialspace=True)
    df = df.dropna(axis=1, how="all")  # trailing separators
    if df.shape[0] == 0 or df.shape[1] == 0:
        raise InputError(f"{path}: no data rows")
    names = [str(c).strip() for c in df.columns] if header else [f"ch{i + 1}" for i in range(df.shape[1])]
    for i, c in enumerate(df.columns):
        if not pd.api.types.is_numeric_dtype(df[c]):
            bad = df[c][pd.to_numeric(df[c], errors="coerce").isna()]
            row = int(bad.index[0]) if len(bad) else 0
            raise InputError(f"{path}: column {names[i]!r} is not numeric (row {row + 1 + header}: "
                             f"{str(bad.iloc[0])[:30]!r}): only numbers are allowed")
    counts = df.notna().sum(axis=1).to_numpy()
    if counts.min() < df.shape[1]:
        row = int(np.argmax(counts < df.shape[1]))
        end = " (truncated file?)" if row == df.shape[0] - 1 else ""
        # pandas reads a literal "nan" as a missing value: say both, as a NaN sample is said elsewhere
        raise InputError(f"{path}: row {row + 1 + header} has {counts[row]} of {df.shape[1]} values{end} (a cell is "
                         "empty or NaN): every row needs a finite number in every column")
    side, side_path = _sidecar(path)
    # IMS by content and layout only (tab-separated, 4 or 8 columns of 3-decimal volts, 20,480 rows),
    # and never where a sidecar describes the file: a name proves nothing.
    ims_layout = (not header and not side and sep == "\t" and df.shape[1] in (4, 8)
                  and all(_IMS_VALUE.fullmatch(t.strip()) for ln in lines for t in ln.strip().split("\t")))
    ims = ims_layout and df.shape[0] == IMS_ROWS and float(np.nanmax(np.abs(df.to_numpy(float)))) < 50
    time_col = next((i for i, n in enumerate(names) if n.lower() in _TIME_COLS), None) if header else None
    data_names = [n for i, n in enumerate(names) if i != time_col]
    if not data_names:
        raise InputError(f"{path}: only a time column ({names[time_col]!r}): a data column is needed")
    ch = side.get("channel") if channel is None else channel
    idx = _column_index(ch, data_names, path)
    col = [i for i in range(len(names)) if i != time_col][idx]
    fs, fs_source, rpm, unit, meta = None, None, None, "unknown", dict(format="text", columns=names)
    if time_col is not None:
        t = df.iloc[:, time_col].to_numpy(float)
        dt = np.diff(t)
        if dt.size and np.all(np.isfinite(dt)) and np.all(dt > 0) and np.ptp(dt) <= 1e-3 * np.median(dt):
            fs, fs_source = 1.0 / float(np.median(dt)), f"column {names[time_col]!r}"
        elif dt.size:
            # Said when no other rate is given: "no sampling rate in the file" hid the column that is there.
            meta["fs_problem"] = _time_problem(names[time_col], dt) + "; or give fs_Hz (--fs-Hz) if the samples are evenly spaced"
    if ims_layout and _IMS_NAME.search(path.name) and df.shape[0] != IMS_ROWS:
        raise InputError(f"{path}: looks like an IMS snapshot but has {df.shape[0]} rows, expected {IMS_ROWS} "
                         "(truncated file?)")
    if ims:
        fs, fs_source, rpm = IMS_FS_HZ, "IMS README (20 kHz)", IMS_RPM
        meta.update(format="ims-ascii", dataset="IMS", load_lbs=6000, bearing=(idx // 2 + 1) if df.shape[1] == 8 else idx + 1)
    if side:
        meta["sidecar"] = str(side_path)
        # The reader's own keys (format, columns, fs_source, sidecar) are not the sidecar's to replace.
        meta.update({k: v for k, v in side.items()
                     if k not in ("fs_Hz", "unit", "speed_rpm", "channel") and k not in meta and k != "fs_source"})
        if "fs_Hz" in side:
            if fs is not None and not _same_rate(fs, side["fs_Hz"]):
                meta["fs_conflict"] = (f"sampling rates disagree: {fs:.6g} Hz from {fs_source}, "
                                       f"{side['fs_Hz']!r} Hz in sidecar {side_path.name}")
            fs, fs_source = side["fs_Hz"], "sidecar"
        rpm = side.get("speed_rpm", rpm)
        unit = str(side.get("unit", unit))
    meta["fs_source"] = fs_source
    return dict(samples=df.iloc[:, col].to_numpy(), fs=fs, unit=unit, channel=data_names[idx], rpm=rpm, meta=meta)


def _time_problem(name: str, dt: np.ndarray) -> str:
    """Why the steps ``dt`` of time column ``name`` give no sampling rate, in words."""
    if not np.all(np.isfinite(dt)):
        return f"time column {name!r} holds NaN/inf values"
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0))
        return (f"time column {name!r} does not increase (step {i + 1}: {dt[i]:.6g}), so it gives no sampling rate; "
                "the times must increase by a constant step")
    return (f"time column {name!r} is not uniformly sampled (steps from {dt.min():.6g} to {dt.max():.6g}, more "
            "than 0.1 % apart), so it gives no sampling rate; resample the record to a constant step")


def _same_rate(a, b, rel: float = 1e-3) -> bool:
    """Two sampling rates agree (within the time column's own tolerance); a non-number never does."""
    try:
        a, b = float(a), float(b)
    except (TypeError, ValueError):
        return False
    return math.isfinite(a) and math.isfinite(b) and abs(a - b) <= rel * max(abs(a), abs(b))


# ------------------------------------------------------------------------------------------- NetCDF
def _read_netcdf(path: Path, channel) -> dict:
    from thermobearing.io.netcdf import read_netcdf
    return read_netcdf(path, channel, MAX_SAMPLES)


# ------------------------------------------------------------------------------------------ dispatch
_READERS = {".mat": _read_mat, ".wav": _read_wav, ".csv": _read_text, ".txt": _read_text, ".tsv": _read_text,
            ".dat": _read_text, ".nc": _read_netcdf, ".nc4": _read_netcdf, ".netcdf": _read_netcdf,
            ".h5": _read_netcdf, ".cdf": _read_netcdf}


def _sniff(path: Path):
    with open(path, "rb") as fh:
        head = fh.read(512)
    if head.startswith(b"RIFF"):
        return _read_wav
    if head.startswith(b"MATLAB"):
        return _read_mat
    if head.startswith(b"\x89HDF") or head.startswith(b"CDF"):
        return _read_netcdf
    if b"\x00" not in head:
        return _read_text
    raise InputError(f"{path}: unknown file format: allowed are .mat (CWRU, MFPT, generic), .wav, .csv/.txt, .nc")


@renamed_kwargs(rpm="speed_rpm")
def read_signal(path, channel=None, fs_Hz=None, sensitivity=None, *, speed_rpm=None, unit=None,
                min_samples: int = MIN_SAMPLES) -> Signal:
    """Read one channel of a vibration file (see the module docstring for the formats).

    Parameters
    ----------
    path : str or Path
        The file.
    channel : str or int, optional
        CWRU: ``DE`` (default), ``FE``, ``BA`` or a variable name; MFPT: ``gs``; generic .mat and
        NetCDF: a variable name (NetCDF default ``pedestal_acceleration``, else the file's only variable
        on ``time``); WAV/CSV/IMS: a 0-based
        column index, ``ch1``..``chN`` (1-based) or a header name (default: the first column).
    fs_Hz : float, optional
        Sampling rate, Hz; overrides the file's (needed for CSV without sidecar or time column).
    sensitivity : float, optional
        Scale factor, physical units per count (integer WAV) or per full scale (float WAV), or per
        raw unit for other formats; the samples are multiplied by it.
    speed_rpm : float, optional
        Shaft speed, rpm; overrides the file's (``rpm``: its deprecated spelling).
    unit : str, optional
        Unit of the result; with ``sensitivity`` it defaults to ``g``.
    min_samples : int
        Shortest accepted signal.

    Returns
    -------
    Signal

    Raises
    ------
    InputError
        Missing, empty, unreadable, corrupt or truncated file; missing variable or channel; wrong
        dtype; NaN/inf; no or an absurd sampling rate; too few samples. One-line message.
    """
    from thermobearing.io.inputs import path_problem
    why = path_problem(path)
    if why:
        raise InputError(f"{str(path)[:120]!r}: is not allowed as a file name: the name {why}")
    p = Path(path)
    try:
        st = p.stat()
    except FileNotFoundError:
        raise InputError(f"{p}: file does not exist") from None
    except OSError as exc:
        raise InputError(f"{p}: cannot read: {_line(exc.strerror or exc)}") from None
    if not stat.S_ISREG(st.st_mode):  # a FIFO would block the reader for ever, a device never end
        raise InputError(f"{p}: is not a regular file")
    size = st.st_size
    if size == 0:
        raise InputError(f"{p}: file is empty (0 bytes)")
    try:
        reader = _READERS.get(p.suffix.lower()) or _sniff(p)
        r = reader(p, channel)
    except InputError:
        raise
    except MemoryError:
        raise InputError(f"{p}: too large to load into memory") from None
    except Exception as exc:  # noqa: BLE001 - any parser failure becomes a one-line user error
        kind = {"_read_mat": ".mat", "_read_wav": "WAV", "_read_text": "text", "_read_netcdf": "NetCDF"}
        what = kind.get(getattr(locals().get("reader"), "__name__", ""), "")
        raise InputError(f"{p}: unreadable, corrupt or truncated {what} file ({type(exc).__name__}: "
                         f"{_line(exc)[:200]})") from None
    where = f"{p}: "
    x = _check_samples(r["samples"], where, r["channel"], min_samples)
    meta = dict(r["meta"])
    fs = r["fs"]
    conflict = meta.pop("fs_conflict", None)
    if conflict and fs_Hz is None:  # never resolved silently; an explicit rate settles it
        raise InputError(f"{p}: {conflict}: correct the file or give the rate with fs_Hz (--fs-Hz)")
    if fs_Hz is not None:
        meta["fs_source"], meta["fs_in_file_Hz"], fs = "override", fs, fs_Hz
    problem = meta.pop("fs_problem", None)  # a reader's own account of why the file gives no rate
    if fs is None and problem:
        raise InputError(f"{p}: {problem}")
    if fs is None:
        # only text recordings read a sidecar: suggesting one for a .mat or WAV file sent users in circles
        side = f" or a JSON sidecar {p.name}.json with fs_Hz" if meta.get("format") == "text" else ""
        raise InputError(f"{p}: no sampling rate in the file: give fs_Hz (--fs-Hz){side}")
    fs = _check_fs(fs, where)
    out_unit = r["unit"] if unit is None else str(unit)
    if sensitivity is not None:
        s = float(sensitivity) if isinstance(sensitivity, (int, float)) and not isinstance(sensitivity, bool) else math.nan
        if not math.isfinite(s) or s == 0:
            raise InputError(f"sensitivity = {sensitivity!r} is not allowed: a finite non-zero number "
                             f"(units per count or per full scale)")
        x = x * s
        x.flags.writeable = False
        meta.update(sensitivity=s, raw_unit=r["unit"])
        out_unit = "g" if unit is None else str(unit)
    if x.max() == x.min():  # not np.ptp: max - min of +-1e308 overflows, with a warning before the error
        raise InputError(f"{p}: channel {r['channel']} is constant (all samples = {x[0]:g}): a dead or empty channel")
    the_rpm = r["rpm"] if speed_rpm is None else speed_rpm
    if speed_rpm is not None:
        meta["speed_rpm_source"] = "override"
    return Signal(samples=x, fs_Hz=fs, unit=out_unit, channel=r["channel"],
                  speed_rpm=None if the_rpm is None else _check_rpm(the_rpm, where), metadata=meta, source=str(p))
