"""MATLAB .mat readers: CWRU (``X###_DE_time`` ...), MFPT (struct ``bearing``) and generic vectors.

The MAT v5 element structure is walked before :func:`scipy.io.loadmat` sees a file, because
loadmat crashes the interpreter on some corrupt files. Used by :func:`thermobearing.io.readers.read_signal`.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from thermobearing.errors import InputError

#: CWRU records sampled at 48 kHz: the normal baselines 97-100 and the 48 kHz drive-end fault
#: set (CWRU Bearing Data Center listing). 173 is the variable prefix inside 174.mat.
CWRU_48K_RECORDS = frozenset([*range(97, 101), *range(109, 113), *range(122, 126), *range(135, 139),
                              *range(148, 152), *range(161, 165), 173, *range(174, 178), *range(189, 193),
                              *range(201, 205), *range(213, 218), *range(226, 230), *range(238, 242),
                              *range(250, 254), *range(262, 266)])
#: CWRU's 12 kHz fan-end fault records (IR 270-281, ball 282-293, outer 294-318): the faulted bearing
#: is the fan-end one, whose own accelerometer is the FE channel. CWRU numbers every record once, so
#: the record number in the variable names says which bearing is faulted, whatever the file is called.
CWRU_FAN_END_RECORDS = frozenset(range(270, 319))

#: Most elements one array in a .mat file may declare (the readers' limit on samples per channel).
MAX_ELEMENTS = 100_000_000
#: Most bytes a .mat file may hold once decompressed (every variable is loaded).
MAX_MAT_BYTES = 2 * 1024**3

_CWRU_VAR = re.compile(r"^X(\d+)_(DE|FE|BA)_time$", re.IGNORECASE)
_CWRU_RPM = re.compile(r"^X(\d+)RPM$", re.IGNORECASE)


def _scalar(v) -> float | None:
    if v is None:  # a missing field: None, not NaN (which read as "fs_Hz = nan is not allowed")
        return None
    try:
        a = np.asarray(v, dtype=float).ravel()
    except (TypeError, ValueError):
        return None
    return float(a[0]) if a.size == 1 else None


def _record_number(stem: str) -> int | None:
    m = re.search(r"(\d+)$", stem)
    return int(m.group(1)) if m else None


def _read_cwru(m: dict, path: Path, channel) -> dict:
    found = {}  # (record, 'DE') -> variable name
    for k in m:
        g = _CWRU_VAR.match(k)
        if g:
            found[(int(g.group(1)), g.group(2).upper())] = k
    records = sorted({r for r, _ in found})
    stem_rec = _record_number(path.stem)
    # The faulted bearing's own channel first. The contents say which bearing that is (a record of
    # the fan-end fault set); a renamed file ("302.mat") must not open on the other bearing's channel.
    # CWRU download names say it too ("12k_Fan_End_IR007_0_278"), for a file with no known record.
    named_fan_end = bool(re.search(r"fan[_\s-]?end", path.stem, re.IGNORECASE))
    default_rec = records[0] if len(records) == 1 else stem_rec if stem_rec in records else None
    content_fan_end = default_rec in CWRU_FAN_END_RECORDS
    # The name speaks only where the contents name no single record: "12k_Fan_End_130.mat" holding
    # drive-end fault record 130 opened on FE and called the drive-end fault healthy.
    named_only = named_fan_end and default_rec is None
    fan_end_file = content_fan_end or named_only
    ch = ("FE" if fan_end_file else "DE") if channel is None else str(channel)
    if ch in m and _CWRU_VAR.match(ch):
        var = ch
        rec = int(_CWRU_VAR.match(ch).group(1))
    else:
        want = ch.upper().removesuffix("_TIME")
        if want not in ("DE", "FE", "BA"):
            raise InputError(f"{path}: channel {ch!r} is not allowed for a CWRU file: DE, FE, BA or one of "
                             + ", ".join(sorted(found.values())))
        if len(records) == 1:
            rec = records[0]
        elif stem_rec in records:
            rec = stem_rec
        else:
            raise InputError(f"{path}: holds records {records}: choose one with channel = a variable name, one of "
                             + ", ".join(sorted(found.values())))
        if (rec, want) not in found:
            raise InputError(f"{path}: no {want} channel for record {rec}: available are "
                             + ", ".join(sorted(v for (r, _), v in found.items() if r == rec)))
        var = found[(rec, want)]
    rpm = None
    rpm_vars = {int(_CWRU_RPM.match(k).group(1)): k for k in m if _CWRU_RPM.match(k)}
    rpm_var = rpm_vars.get(rec) or rpm_vars.get(stem_rec) or (next(iter(rpm_vars.values())) if len(rpm_vars) == 1 else None)
    if rpm_var is not None:
        rpm = _scalar(m[rpm_var])
    # The rate comes from the contents (the record number in the variable names); a file name that
    # says otherwise ("48k_...", a stem that is a record of the other rate) is an error naming both.
    fs = 48000.0 if rec in CWRU_48K_RECORDS else 12000.0
    name = path.name.lower()
    said = 48000.0 if "48k" in name else 12000.0 if "12k" in name else None
    why = f"'{'48k' if said == 48000 else '12k'}' in its name"
    if said is None and stem_rec is not None and stem_rec != rec:
        said, why = (48000.0 if stem_rec in CWRU_48K_RECORDS else 12000.0), f"record {stem_rec} in its name"
    conflict = None
    if said is not None and said != fs:
        conflict = (f"file name and contents disagree on the sampling rate: {why} means {said / 1000:g} kHz, "
                    f"its variable {var} (record {rec}) {fs / 1000:g} kHz")
    if channel is not None:
        channel_source = "chosen (channel)"
    elif content_fan_end:
        channel_source = f"the faulted bearing's: CWRU fan-end fault record {rec}"
    elif named_only:
        channel_source = "the faulted bearing's: 'fan end' in the file name"
    else:
        channel_source = "the drive-end bearing's, the default outside CWRU's fan-end fault records" + (
            f" (record {default_rec} is none, whatever 'fan end' in the file name says)" if named_fan_end else "")
    others = sorted(v for (r, _), v in found.items() if r == rec and v != var)
    return dict(samples=m[var], fs=fs, unit="g", channel=var, rpm=rpm,
                meta=dict(format="cwru-mat", record=rec, variable=var, rpm_variable=rpm_var, fan_end_file=fan_end_file,
                          channel_source=channel_source, other_channels=others,
                          fs_conflict=conflict, fs_source=f"CWRU record {rec} in the variable names (48 kHz set or 12 kHz)"))


def _read_mfpt(m: dict, path: Path, channel) -> dict:
    b = m["bearing"]
    names = getattr(b, "_fieldnames", None) or []
    if "gs" not in names:
        raise InputError(f"{path}: MFPT struct 'bearing' has no field 'gs' (fields: {', '.join(names) or 'none'})")
    if channel not in (None, "gs", "bearing.gs"):
        raise InputError(f"{path}: channel {channel!r} is not allowed for an MFPT file: only gs")
    sr = _scalar(getattr(b, "sr", None))
    rate = _scalar(getattr(b, "rate", None))
    load = getattr(b, "load", None)
    load_v = _scalar(load) if not isinstance(load, str) else (float(load) if re.fullmatch(r"\s*[-+\d.eE]+\s*", load) else load)
    meta = dict(format="mfpt-mat", shaft_Hz=rate, load_lbs=load_v, fs_source="bearing.sr")
    if sr is None:
        meta["fs_problem"] = ("MFPT struct 'bearing' has no numeric field 'sr' (the sampling rate): give fs_Hz "
                              "(--fs-Hz)")
    return dict(samples=b.gs, fs=sr, unit="g", channel="gs", rpm=None if rate is None else rate * 60.0, meta=meta)


def _read_generic_mat(m: dict, path: Path, channel) -> dict:
    vecs = {k: v for k, v in m.items() if not k.startswith("__") and isinstance(v, np.ndarray)
            and v.dtype.kind in "biuf" and v.size > 1 and sum(s > 1 for s in v.shape) == 1}
    rates = {k: _scalar(m[k]) for k in m
             if k.lower() in ("fs", "fs_hz", "sr", "sampling_rate", "samplerate", "sample_rate", "fsamp")}
    conflict = None
    if len({v for v in rates.values()}) > 1:
        conflict = "sampling-rate variables disagree: " + ", ".join(f"{k} = {v!r}" for k, v in sorted(rates.items()))
    fs = next(iter(rates.values())) if rates else None
    if channel is not None:
        if str(channel) not in m:
            raise InputError(f"{path}: no variable {str(channel)!r}: vectors in the file are "
                             + (", ".join(sorted(vecs)) or "none"))
        name = str(channel)
    elif len(vecs) == 1:
        name = next(iter(vecs))
    elif not vecs:
        raise InputError(f"{path}: no numeric vector found in the .mat file (variables: "
                         + (", ".join(k for k in m if not k.startswith("__")) or "none") + ")")
    else:
        raise InputError(f"{path}: several vectors ({', '.join(sorted(vecs))}): choose one with channel (--channel)")
    return dict(samples=m[name], fs=fs, unit="unknown", channel=name, rpm=None,
                meta=dict(format="mat", variable=name, fs_conflict=conflict,
                          fs_source="file variable" if fs else None))


#: MAT v5 numeric data types (miINT8 .. miUINT64) and numeric array classes (mxDOUBLE .. mxUINT64)
_MI_NUMERIC = frozenset({1, 2, 3, 4, 5, 6, 7, 9, 12, 13})
_MX_NUMERIC = frozenset(range(6, 16))


def _mat5_elements(buf: bytes, pos: int, end: int, e: str):
    """(mdtype, data start, data end, next position) of the MAT v5 data elements in buf[pos:end]."""
    import struct
    while pos < end:
        if pos + 8 > end:
            raise InputError("a data element tag is cut off")
        tag, nbytes = struct.unpack(e + "II", buf[pos:pos + 8])
        if tag >> 16:  # small data element: size in the upper half, data in the next 4 bytes
            yield tag & 0xFFFF, pos + 4, pos + 4 + (tag >> 16), pos + 8
            pos += 8
            continue
        stop = pos + 8 + nbytes
        if stop > end:
            raise InputError(f"element of type {tag} declares {nbytes} bytes beyond its end")
        yield tag, pos + 8, stop, stop + ((-nbytes) % 8 if tag != 15 else 0)
        pos = stop + ((-nbytes) % 8 if tag != 15 else 0)


def _check_mat5_matrix(buf: bytes, start: int, end: int, e: str, depth: int = 0) -> None:
    """Check the sub-elements of one miMATRIX; scipy.io.loadmat crashes the interpreter (segfault) on some
    inconsistent ones, e.g. a complex flag without an imaginary part. Arrays declaring more than
    :data:`MAX_ELEMENTS` elements are refused before scipy allocates them."""
    import struct
    if depth > 32:
        raise InputError("nesting too deep")
    subs = list(_mat5_elements(buf, start, end, e))
    if len(subs) < 3 or subs[0][0] != 6 or subs[0][2] - subs[0][1] < 4:
        raise InputError("array without flags, dimensions and name")
    flags = struct.unpack(e + "I", buf[subs[0][1]:subs[0][1] + 4])[0]
    mclass, is_complex = flags & 0xFF, bool(flags & 0x800)
    dt, a, b, _ = subs[1]
    if dt == 5 and (b - a) % 4 == 0:  # miINT32 dimensions
        n = 1
        for d in struct.unpack(e + f"{(b - a) // 4}i", buf[a:b]):
            n *= max(d, 0)
        if n > MAX_ELEMENTS:
            raise InputError(f"an array declares {n} elements: at most {MAX_ELEMENTS} are allowed")
    if mclass in _MX_NUMERIC:
        parts = subs[3:]
        if len(parts) != 1 + is_complex or any(t not in _MI_NUMERIC for t, *_ in parts):
            raise InputError(f"numeric array with {len(parts)} data parts (complex: {is_complex})")
    elif mclass in (1, 2):  # cell, struct: each member is an miMATRIX
        for t, a, b, _ in subs[3:]:
            if t == 14:
                _check_mat5_matrix(buf, a, b, e, depth + 1)


def _inflate(data: bytes, e: str, budget: int) -> bytes:
    """Decompress one miCOMPRESSED element, refusing before it grows past ``budget`` bytes: the inner
    element's tag declares its size, so a zlib bomb is refused after 8 decompressed bytes."""
    import struct
    import zlib
    d = zlib.decompressobj()
    try:
        head = d.decompress(data, 8)
        if len(head) < 8:
            raise InputError("compressed element too short")
        _tag, nbytes = struct.unpack(e + "II", head)
        if nbytes + 8 > budget:
            raise InputError(f"a compressed array declares {nbytes} bytes: at most {budget} are allowed in one file")
        return head + d.decompress(d.unconsumed_tail, nbytes)
    except zlib.error as exc:
        raise InputError(f"compressed element: {exc}") from None


def _check_mat5(path: Path) -> None:
    """Walk the structure of an uncompressed or compressed MAT v5 file before handing it to scipy."""
    size = path.stat().st_size
    if size > MAX_MAT_BYTES:
        raise InputError(f"file of {size} bytes: at most {MAX_MAT_BYTES} are allowed")
    buf = path.read_bytes()
    if len(buf) < 128 or buf[126:128] not in (b"IM", b"MI"):
        raise InputError("no MAT v5 header")
    e = "<" if buf[126:128] == b"IM" else ">"
    budget = MAX_MAT_BYTES
    for t, a, b, _ in _mat5_elements(buf, 128, len(buf), e):
        if t == 15:
            inner = _inflate(buf[a:b], e, budget)
            budget -= len(inner)
            for t2, a2, b2, _ in _mat5_elements(inner, 0, len(inner), e):
                if t2 == 14:
                    _check_mat5_matrix(inner, a2, b2, e)
        elif t == 14:
            _check_mat5_matrix(buf, a, b, e)


def _read_mat(path: Path, channel) -> dict:
    import scipy.io
    with open(path, "rb") as fh:
        head = fh.read(128)
    if b"MATLAB 7.3" in head:
        m = load_mat73(path)
    else:
        if head[126:128] in (b"IM", b"MI"):  # MAT v5 (scipy decides the same way)
            try:
                _check_mat5(path)
            except InputError as exc:
                raise InputError(f"{path}: corrupt or truncated .mat file ({exc})") from None
        m = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
    if any(_CWRU_VAR.match(k) for k in m):
        return _read_cwru(m, path, channel)
    if "bearing" in m and hasattr(m["bearing"], "_fieldnames"):
        return _read_mfpt(m, path, channel)
    return _read_generic_mat(m, path, channel)




class _Struct:
    """A MATLAB struct read from a v7.3 file, shaped like scipy's ``struct_as_record=False`` objects."""

    def __init__(self, fields: dict):
        self._fieldnames = list(fields)
        self.__dict__.update(fields)


def _mat73_value(obj):
    """A v7.3 (HDF5) dataset or group as loadmat(squeeze_me=True) would give it; None if unsupported."""
    import h5py

    if isinstance(obj, h5py.Group):
        return _Struct({k: _mat73_value(v) for k, v in obj.items() if not k.startswith("#")})
    cls = obj.attrs.get("MATLAB_class", b"")
    cls = cls.decode() if isinstance(cls, bytes) else str(cls)
    if obj.dtype.kind not in "biuf" or obj.attrs.get("MATLAB_empty", 0):
        return None  # cell arrays (object references), sparse matrices, empties: not signals
    # MATLAB writes column-major: HDF5 shows the dimensions reversed.
    a = np.asarray(obj[()]).T
    if cls == "char":
        return "".join(map(chr, a.ravel(order="F").astype(np.uint32)))
    a = np.squeeze(a)
    return a[()] if a.ndim == 0 else a


def load_mat73(path: Path) -> dict:
    """Variables of a MATLAB v7.3 .mat file (HDF5, read with h5py), like ``scipy.io.loadmat(path,
    squeeze_me=True, struct_as_record=False)`` gives them for a v5 file: numeric arrays squeezed,
    structs as objects with ``_fieldnames``, char arrays as ``str``. Cell arrays and sparse
    matrices are left out (None): they hold no signal this package reads."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            return {k: _mat73_value(v) for k, v in f.items() if not k.startswith("#")}
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise InputError(f"{path}: corrupt or truncated MATLAB v7.3 (HDF5) .mat file "
                         f"({' '.join(str(exc).split())[:200]})") from None
