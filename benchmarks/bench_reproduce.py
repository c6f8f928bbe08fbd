"""Wall time of the whole reproduction (both defects, six temperatures, each spin mode).

Runs ``thermobearing reproduce --no-amplitude-study`` in a subprocess twice: cold (the numba cache
of the package removed first, so every worker compiles) and warm (cache in place). Each run goes
to a fresh folder, so no result is reused. Prints both wall times and the time per simulation.

Run: ``python benchmarks/bench_reproduce.py [--workers N]``
"""
import argparse
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import thermobearing

N_RUNS = 2 * 6 * 2  # defects x temperatures x spin modes


def clear_numba_cache():
    pkg = pathlib.Path(thermobearing.__file__).parent
    removed = 0
    for f in pkg.rglob("__pycache__/*.nb[ic]"):
        f.unlink()
        removed += 1
    return removed


def run(workers):
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "thermobearing", "reproduce", "--out", os.path.join(tmp, "rep"), "--quiet",
               "--no-amplitude-study"] + (["--workers", str(workers)] if workers else [])
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True)
        return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=None)
    a = ap.parse_args()
    n = clear_numba_cache()
    cold = run(a.workers)
    warm = run(a.workers)
    print(f"reproduction ({N_RUNS} runs of 1 s, figures and report included), workers = {a.workers or os.cpu_count()}:")
    print(f"  cold (numba cache cleared, {n} files): {cold:.1f} s wall")
    print(f"  warm cache: {warm:.1f} s wall, {warm / N_RUNS:.2f} s per run; target < 30 s")


if __name__ == "__main__":
    main()
