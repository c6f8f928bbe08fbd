"""Defect frequencies of the CWRU drive-end bearing, fixed and with a spinning outer ring.

Usage::

    python examples/frequencies_cwru.py [--speed-rpm 1797] [--outer-rpm -20]

The same numbers as ``thermobearing frequencies --bearing 6205-2RS --speed-rpm 1797``. CWRU publishes
the fixed-ring multiples of the shaft speed: BPFI 5.4152, BPFO 3.5848, FTF 0.39828, BSF 2.3355
(their BSF uses a slightly different convention; the others agree to 4 digits).
"""
from __future__ import annotations

import argparse

from thermobearing.model.catalogue import get_bearing
from thermobearing.model.kinematics import bearing_frequencies


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed-rpm", type=float, default=1797.0, help="shaft speed, rpm")
    ap.add_argument("--outer-rpm", type=float, default=-20.0, help="outer-ring speed, rpm (negative: backward)")
    args = ap.parse_args(argv)

    bearing = get_bearing("cwru-de")                 # alias of "6205-2RS"
    shaft_Hz = args.speed_rpm / 60
    fixed = bearing_frequencies(bearing, args.speed_rpm)
    spinning = bearing_frequencies(bearing, args.speed_rpm, args.outer_rpm)
    print(f"{bearing.name}: {bearing.n_balls} balls, shaft {shaft_Hz:.4f} Hz; outer ring fixed, and at "
          f"{args.outer_rpm:g} rpm")
    print(f"{'line':8s}{'fixed [Hz]':>12s}{'x shaft':>10s}{'spinning [Hz]':>15s}{'x shaft':>10s}")
    for label, key in (("FTF", "ftf_Hz"), ("BPFO", "bpfo_Hz"), ("BPFI", "bpfi_Hz"), ("BSF", "bsf_Hz"),
                       ("BDF", "bdf_Hz")):
        a, b = getattr(fixed, key), getattr(spinning, key)
        print(f"{label:8s}{a:12.4f}{a / shaft_Hz:10.5f}{b:15.4f}{b / shaft_Hz:10.5f}")
    return fixed, spinning


if __name__ == "__main__":
    main()
