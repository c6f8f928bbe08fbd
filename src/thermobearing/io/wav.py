"""WAV (RIFF) reader: the header is checked before one sample is read.

scipy.io.wavfile returns 24-bit PCM left-justified in int32 (256 times the sample counts) and reads
data chunks that run past the end of the file, or headers whose block size contradicts the sample
format, without a word. This reader walks the RIFF chunks itself and refuses every inconsistency:
8-bit (unsigned, offset 128), 16-, 24- and 32-bit integer PCM come back in counts, 32- and 64-bit
IEEE float in full scale; only the chosen channel is read (through a memory map).
"""
from __future__ import annotations

import os
import struct
from pathlib import Path

import numpy as np

from thermobearing.errors import InputError

_PCM, _FLOAT, _EXTENSIBLE = 1, 3, 0xFFFE


def _chunks(fh, size: int, e: str):
    """(id, data offset, declared size) of each RIFF sub-chunk; bounded by the file size."""
    pos = 12
    while pos + 8 <= size:
        fh.seek(pos)
        cid, n = struct.unpack(e + "4sI", fh.read(8))
        yield cid, pos + 8, n
        pos += 8 + n + (n & 1)  # chunks are padded to an even length


def read_wav(path: Path, channel, column_index, max_samples: int) -> dict:
    """Samples of one channel of the WAV file ``path`` (see the module docstring).

    ``column_index(channel, names, path)`` picks the channel; ``max_samples`` bounds the frames.
    """
    size = os.path.getsize(path)
    with open(path, "rb") as fh:
        head = fh.read(12)
        if len(head) < 12 or head[:4] not in (b"RIFF", b"RIFX") or head[8:12] != b"WAVE":
            raise InputError(f"{path}: not a WAV file (no RIFF/WAVE header)")
        e = "<" if head[:4] == b"RIFF" else ">"
        fmt = data = None
        for cid, off, n in _chunks(fh, size, e):
            if cid == b"fmt " and fmt is None:
                if n < 16 or off + n > size:
                    raise InputError(f"{path}: WAV 'fmt ' chunk of {n} bytes is malformed (at least 16, inside the file)")
                fh.seek(off)
                raw = fh.read(min(n, 40))
                tag, ch, fs, byte_rate, align, bits = struct.unpack(e + "HHIIHH", raw[:16])
                if tag == _EXTENSIBLE and len(raw) >= 26:
                    tag = struct.unpack(e + "H", raw[24:26])[0]  # first two bytes of the sub-format GUID
                fmt = (tag, ch, fs, byte_rate, align, bits)
            elif cid == b"data" and data is None:
                data = (off, n)
        if fmt is None:
            raise InputError(f"{path}: WAV file without a 'fmt ' chunk: a malformed or truncated header")
        if data is None:
            raise InputError(f"{path}: WAV file without a 'data' chunk: no samples (truncated file?)")
    tag, ch, fs, byte_rate, align, bits = fmt
    if ch == 0:
        raise InputError(f"{path}: WAV header declares 0 channels: at least 1 is needed")
    allowed = {_PCM: (8, 16, 24, 32), _FLOAT: (32, 64)}
    if tag not in allowed:
        raise InputError(f"{path}: WAV sample format {tag} is not allowed: integer PCM (1) or IEEE float (3)")
    if bits not in allowed[tag]:
        kind = "integer PCM" if tag == _PCM else "float"
        raise InputError(f"{path}: {bits}-bit {kind} WAV is not allowed: " + ", ".join(map(str, allowed[tag])) + " bits")
    width = bits // 8
    if align != ch * width:
        raise InputError(f"{path}: WAV header is inconsistent: block align {align} bytes, but {ch} channel(s) of "
                         f"{bits} bits need {ch * width}")
    if byte_rate != fs * align:
        raise InputError(f"{path}: WAV header is inconsistent: byte rate {byte_rate}, but {fs} Hz x {align} bytes "
                         f"per frame is {fs * align}")
    off, n = data
    if off + n > size:
        raise InputError(f"{path}: WAV data chunk declares {n} bytes but only {size - off} follow in the file "
                         "(truncated file?)")
    if n % align:
        raise InputError(f"{path}: WAV data chunk of {n} bytes is not a whole number of {align}-byte frames "
                         "(truncated file?)")
    frames = n // align
    if frames > max_samples:
        raise InputError(f"{path}: WAV holds {frames} samples per channel: at most {max_samples} are allowed")
    idx = column_index(channel, [f"ch{i + 1}" for i in range(ch)], path)
    if frames == 0:
        x = np.zeros(0)
    else:
        raw = np.memmap(path, dtype=np.uint8, mode="r", offset=off, shape=(frames, ch, width))[:, idx, :]
        if tag == _FLOAT:
            x = np.ascontiguousarray(raw).view(e + ("f4" if bits == 32 else "f8"))[:, 0]
        elif bits == 8:
            x = raw[:, 0].astype(np.int16) - 128
        elif bits == 24:
            b = raw.astype(np.int32)
            if e == ">":
                b = b[:, ::-1]
            v = b[:, 0] | (b[:, 1] << 8) | (b[:, 2] << 16)
            x = (v ^ 0x800000) - 0x800000  # sign-extend the 24-bit two's complement
        else:
            x = np.ascontiguousarray(raw).view(e + f"i{width}")[:, 0]
        x = np.array(x)  # off the memory map
        del raw
    wav_dtype = "float32" if (tag == _FLOAT and bits == 32) else "float64" if tag == _FLOAT else \
        "uint8" if bits == 8 else f"int{bits}"
    return dict(samples=x, fs=float(fs), unit="FS" if tag == _FLOAT else "counts", channel=f"ch{idx + 1}", rpm=None,
                meta=dict(format="wav", wav_dtype=wav_dtype, bits=bits, n_channels=ch, fs_source="WAV header"))
