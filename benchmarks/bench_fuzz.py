"""Run the fuzz tests with more examples and print the cases per target, under time limits.

Usage: ``python benchmarks/bench_fuzz.py [--scale 10] [--case-limit-s 60] [-k EXPR]``. ``--scale``
multiplies every hypothesis ``max_examples`` of the fuzz test files (and the fixed cases of the
determinism and output-safety tests). Every case runs under ``--case-limit-s``: one over it is
interrupted and counted as a hang (tests/fuzzstats.py); one stuck in C code past twice the limit
ends its test file's process, which is then reported and the benchmark goes on with the next file.
Each test file runs in its own process (also under ``--file-limit-s``), so the benchmark always
finishes. Prints, per target: cases tried, accepted (valid input, finite result), rejected cleanly
(one-line error, exit 2), failures, hangs and the slowest case; then the wall time and the
largest peak memory (resident set) of the test processes.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FILES = ["tests/test_fuzz_params.py", "tests/test_fuzz_readers.py", "tests/test_fuzz_hostile.py",
         "tests/test_determinism.py", "tests/test_output_safety.py"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scale", type=float, default=10.0, help="examples multiplier (default 10)")
    ap.add_argument("--case-limit-s", type=float, default=60.0, help="time limit of one case, s (default 60)")
    ap.add_argument("--file-limit-s", type=float, default=3600.0, help="time limit of one test file, s (default 3600)")
    ap.add_argument("-k", default=None, help="pytest -k expression")
    args = ap.parse_args()
    sys.path.insert(0, str(ROOT / "tests"))
    import fuzzstats

    stats: dict[str, Counter] = {}
    slowest: dict[str, float] = {}
    notes, peak_kb, rcs = [], 0, []
    t0 = time.perf_counter()
    for f in FILES:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "stats.json"
            env = dict(os.environ, THERMOBEARING_FUZZ_SCALE=str(args.scale), THERMOBEARING_FUZZ_STATS=str(out),
                       THERMOBEARING_FUZZ_CASE_LIMIT_S=str(args.case_limit_s))
            argv = [sys.executable, "-m", "pytest", str(ROOT / f), "-q", "-p", "no:cacheprovider", "--no-header",
                    "-rN"]
            if args.k:
                argv += ["-k", args.k]
            t1 = time.perf_counter()
            try:
                proc = subprocess.run(argv, env=env, cwd=ROOT, timeout=args.file_limit_s, capture_output=True, text=True)
                rc = proc.returncode
                tail = proc.stdout.strip().splitlines()[-1:] if proc.stdout.strip() else []
            except subprocess.TimeoutExpired:
                rc, tail = "timeout", []
                notes.append(f"{f}: over the {args.file_limit_s:g} s file limit, stopped")
            peak_kb = max(peak_kb, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
            if rc == fuzzstats.HARD_HANG_EXIT:
                notes.append(f"{f}: a case stuck in C code ended the file's run (its later cases did not run)")
            rcs.append(rc)
            print(f"{f}: exit {rc}, {time.perf_counter() - t1:.0f} s {' '.join(tail)}", flush=True)
            if out.is_file():
                data = json.loads(out.read_text())
                for t, c in data["stats"].items():
                    stats.setdefault(t, Counter()).update(c)
                for t, s in data["slowest_s"].items():
                    slowest[t] = max(slowest.get(t, 0.0), s)
    wall = time.perf_counter() - t0
    print(f"\nfuzz cases per target (scale {args.scale:g}, case limit {args.case_limit_s:g} s, {wall:.0f} s wall, "
          f"largest peak memory of a test process {peak_kb / 1024:.0f} MiB):")
    print(fuzzstats.table(stats, slowest))
    for n in notes:
        print("note:", n)
    failed = any(rc != 0 for rc in rcs) or any(c.get("failure", 0) or c.get("hang", 0) for c in stats.values())
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
