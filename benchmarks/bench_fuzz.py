"""Run the fuzz tests with more examples and print the cases per target.

Usage: ``python benchmarks/bench_fuzz.py [--scale 10] [-k EXPR]``. ``--scale`` multiplies every
hypothesis ``max_examples`` of tests/test_fuzz_params.py, tests/test_fuzz_readers.py (and the
fixed cases of the determinism and output-safety tests). Prints, per target: cases tried,
accepted (valid input, finite result), rejected cleanly (one-line error, exit 2) and failures.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FILES = ["tests/test_fuzz_params.py", "tests/test_fuzz_readers.py", "tests/test_determinism.py",
         "tests/test_output_safety.py"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scale", type=float, default=10.0, help="examples multiplier (default 10)")
    ap.add_argument("-k", default=None, help="pytest -k expression")
    args = ap.parse_args()
    os.environ["THERMOBEARING_FUZZ_SCALE"] = str(args.scale)  # read by tests/fuzzstats.py at import
    sys.path.insert(0, str(ROOT / "tests"))
    import pytest

    import fuzzstats

    argv = [str(ROOT / f) for f in FILES] + ["-q", "-p", "no:cacheprovider", "--no-header", "-rN"]
    if args.k:
        argv += ["-k", args.k]
    t0 = time.perf_counter()
    rc = pytest.main(argv)
    wall = time.perf_counter() - t0
    print(f"\nfuzz cases per target (scale {args.scale:g}, {wall:.0f} s wall, pytest exit {int(rc)}):")
    print(fuzzstats.table())
    return int(rc)


if __name__ == "__main__":
    sys.exit(main())
