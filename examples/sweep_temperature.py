"""A small temperature sweep from Python into a resumable store.

Usage (from the repository root)::

    python examples/sweep_temperature.py STORE [--duration-s 0.3] [--workers 0]

Two temperatures x one defect, short runs; prints the features table. Running it again on the
same STORE skips the points already there. The command-line equivalent is
``thermobearing sweep examples/sweep_small.toml --out STORE``.
"""
from __future__ import annotations

import argparse

from thermobearing.sweep.run import loads_spec, run_spec

SPEC = """
[base]
preset = "paper2021"
duration_s = {duration}
settle_time_s = 0.05
spin_mode = "prescribed"

[grid]
temperature_K = [100, 600]
defect = ["inner"]
"""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("store", help="store folder (created, or reused to resume)")
    ap.add_argument("--duration-s", type=float, default=0.3, help="simulated time per point, s")
    ap.add_argument("--workers", type=int, default=0, help="worker processes (0: this process)")
    args = ap.parse_args(argv)

    spec = loads_spec(SPEC.format(duration=args.duration_s))
    result = run_spec(spec, args.store, workers=args.workers, progress=False)
    print(result.summary())
    cols = ["temperature_K", "defect", "status", "mean_omega_o_rpm", "kinematic_defect_Hz"]
    print(result.features[cols].to_string(index=False))
    return result


if __name__ == "__main__":
    main()
