"""Convergence of spins and line amplitudes under a dt and v_eps_p refinement (docs/model.rst §8).

Usage: ``python benchmarks/bench_convergence.py [--temperatures-K 100 500] [--levels 3]``. For each
temperature and case (prescribed ``tables`` law, inner defect; dynamic, inner defect) it halves
numerics.time_step_s and pedestal.friction_velocity_m_s together ``levels - 1`` times from the
reference scheme (1 us, fixed friction regularisation) (``--vary dt``: the step alone) and prints the mean outer-ring spin, the 1x, 2x and defect-line amplitudes of z_i and the
envelope defect frequency, with the change from the previous level in percent. Prints figures;
it asserts nothing (the unit tests do not time or refine).
"""
from __future__ import annotations

import argparse
import time

from thermobearing.analysis.spectra import features
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import simulate

KEYS = ("mean_omega_o_rpm", "amp_1x_mm_s", "amp_2x_mm_s", "amp_at_envelope_defect_mm_s",
        "envelope_defect_frequency_Hz")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--temperatures-K", type=float, nargs="+", default=[100.0, 500.0])
    ap.add_argument("--levels", type=int, default=3)
    ap.add_argument("--vary", choices=("both", "dt"), default="both",
                    help="halve dt and v_eps_p together (docs/model.rst §8's check) or dt alone")
    ap.add_argument("--modes", nargs="+", default=["prescribed", "dynamic"])
    args = ap.parse_args(argv)
    for T in args.temperatures_K:
        for mode in args.modes:
            prev = None
            for level in range(args.levels):
                dt, vep = 1e-6 / 2 ** level, 5e-3 / 2 ** (level if args.vary == "both" else 0)
                p = with_overrides(preset(), defect="inner", temperature_K=T, spin_mode=mode, keep_record=True,
                                   time_step_s=dt, friction_velocity_m_s=vep, friction_regularization="fixed",
                                   record_rate_Hz=50000.0)
                t0 = time.perf_counter()
                f = features(simulate(p, progress=False))
                wall = time.perf_counter() - t0
                cells = []
                for k in KEYS:
                    v = f[k]
                    d = "" if prev is None or prev[k] == 0 else f" ({100 * (v / prev[k] - 1):+.1f} %)"
                    cells.append(f"{k} {v:.4g}{d}")
                print(f"{T:g} K {mode:10} dt {dt:.3g} s v_eps_p {vep:.3g} m/s: " + "; ".join(cells)
                      + f"  [{wall:.1f} s]", flush=True)
                prev = f


if __name__ == "__main__":
    main()
