"""Diagnose a CWRU recording (or any recording ``io.read_signal`` reads: MFPT, WAV, CSV, NetCDF).

Usage (from the repository root)::

    python examples/diagnose_cwru.py [FILE] [--bearing 6205-2RS] [--rpm RPM]

Default FILE: ``../shared/data/cwru/105.mat`` (drive end, 0.007 in inner-race fault, 12 kHz),
whose verdict is ``inner``. The command-line equivalent is
``thermobearing diagnose ../shared/data/cwru/105.mat --bearing 6205-2RS --json``.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from thermobearing.model.catalogue import get_bearing
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.io.readers import read_signal

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ROOT / ".." / "shared" / "data" / "cwru" / "105.mat"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", nargs="?", default=str(DEFAULT))
    ap.add_argument("--bearing", default="6205-2RS", help="catalogue name or TOML file")
    ap.add_argument("--rpm", type=float, help="shaft speed, rpm (default: from the file)")
    args = ap.parse_args(argv)

    sig = read_signal(args.file, rpm=args.rpm)       # samples, fs_Hz, rpm, unit, channel
    d = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing(args.bearing), rpm=sig.rpm)
    print(f"file: {Path(args.file).name}, channel {sig.channel}, {sig.fs_Hz:g} Hz, {sig.rpm:g} rpm, "
          f"{sig.duration_s:.1f} s")
    print(f"verdict: {d.verdict}")
    print(f"reason: {d.reason}")
    print("scores: " + ", ".join(f"{k} {v:.1f}" for k, v in d.scores.items()))
    return d


if __name__ == "__main__":
    main()
