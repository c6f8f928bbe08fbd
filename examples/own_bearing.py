"""Simulate your own bearing from a TOML configuration file.

Usage (from the repository root)::

    python examples/own_bearing.py [CONFIG.toml] [--duration-s SECONDS]

Reads ``examples/own_bearing.toml`` by default, runs one simulation and prints the fit clearance,
the outer-ring spin, the kinematic and the measured defect frequency. ``--duration-s`` shortens
the run (the spectrum then uses every sample after the settling time).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from thermobearing.model.config import load_toml
from thermobearing.model.params import with_overrides
from thermobearing.model.simulate import simulate
from thermobearing.analysis.spectra import features

HERE = Path(__file__).resolve().parent


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", nargs="?", default=str(HERE / "own_bearing.toml"))
    ap.add_argument("--duration-s", type=float, help="simulated time, s (default: from the file)")
    args = ap.parse_args(argv)

    p = load_toml(args.config)                       # validated RunParams; bad keys fail here
    if args.duration_s is not None:                  # a short run for a quick look (or a test)
        p = with_overrides(p, duration_s=args.duration_s, settle_time_s=min(0.2, args.duration_s / 4))
    ds = simulate(p, progress=False)                 # xarray.Dataset, SI units
    f = features(ds)                                 # the numbers of the paper's tables

    print(f"bearing: {p.bearing.name}, {p.bearing.n_balls} balls, {p.defect.location} defect, "
          f"T = {p.operating.temperature_K:g} K, {p.operating.speed_rpm:g} rpm")
    print(f"fit clearance delta_0' = {ds.attrs['fit_clearance_m'] * 1e6:.2f} um")
    print(f"mean outer-ring spin = {f['mean_omega_o_rpm']:+.2f} rpm")
    print(f"kinematic defect frequency = {f['kinematic_defect_Hz']:.2f} Hz")
    print(f"measured defect frequency (raw spectrum) = {f['defect_frequency_Hz']:.2f} Hz, "
          f"bin {f['bin_Hz']:.3f} Hz")
    if "envelope_defect_frequency_Hz" in f:
        print(f"measured defect frequency (envelope) = {f['envelope_defect_frequency_Hz']:.2f} Hz")
    return f


if __name__ == "__main__":
    main()
