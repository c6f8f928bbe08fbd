"""Diagnose a CWRU recording (or any recording ``io.read_signal`` reads: MFPT, WAV, CSV, NetCDF).

Usage (from the repository root)::

    python examples/diagnose_cwru.py [FILE] [--bearing 6205-2RS] [--speed-rpm RPM]

Default FILE: the public CWRU record ``cwru/105.mat`` (drive end, 0.007 in inner-race fault,
12 kHz), fetched into the user cache on first use (``thermobearing.datasets.path``), whose
verdict is ``inner``. The command-line equivalent is
``thermobearing diagnose "$(thermobearing data path cwru/105.mat)" --bearing 6205-2RS --json``.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from thermobearing import datasets, diagnose, read_signal
from thermobearing.errors import ThermobearingError

DEFAULT = "cwru/105.mat"  # a record of thermobearing.datasets


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", nargs="?", help=f"a recording (default: the public record {DEFAULT})")
    ap.add_argument("--bearing", default="6205-2RS", help="catalogue name or TOML file")
    ap.add_argument("--speed-rpm", type=float, help="shaft speed, rpm (default: from the file)")
    args = ap.parse_args(argv)

    path = args.file or datasets.path(DEFAULT)       # downloaded and SHA-256 checked once
    sig = read_signal(path, speed_rpm=args.speed_rpm)            # samples, fs_Hz, rpm, unit, channel
    d = diagnose(sig, bearing=args.bearing)          # speed from the Signal, bearing by name
    print(f"file: {Path(path).name}, channel {sig.channel}, {sig.fs_Hz:g} Hz, {sig.speed_rpm:g} rpm, "
          f"{sig.duration_s:.1f} s")
    print(f"verdict: {d.verdict}")
    print(f"reason: {d.reason}")
    print("scores: " + ", ".join(f"{k} {v:.1f}" for k, v in d.scores.items()))
    return d


if __name__ == "__main__":
    try:
        main()
    except ThermobearingError as exc:  # a download that fails, a file it cannot read: one line, as the CLI
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
