"""Sweep throughput and memory: one-by-one (process pool) vs batched, cost vs batch size, memory vs points.

Usage::

    python benchmarks/bench_sweep.py [--points 48] [--duration-s 0.2] [--workers 1 2]

The one-by-one sweeps (``batch=False``: every point a task of the process pool running the one-run
integrator) run at each ``--workers`` count; the batched sweep (``batch=True``: the points, which
all share a shape, advanced together by :mod:`thermobearing.model.batch` on that many threads in
one process) at the largest. Both write every point's dataset, as a user's sweep does.

Each configuration runs in a fresh Python process (so that numba loading and pool start-up are
counted, as a user sees them) on a new store in a temporary folder. Memory is measured two ways:
the peak of the summed resident set size of the sweep process and all its descendants (worker
processes), sampled every 20 ms from ``/proc`` (Linux; elsewhere ``resource.getrusage``), and the
peak of Python allocations in the coordinating process (``tracemalloc``). The same sweep at half
the points shows that neither grows with the number of points: each worker holds one run at a
time and the coordinator only the small per-point records.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path


def _rss_tree_kib(root: int) -> int:
    """Summed VmRSS (KiB) of ``root`` and all its descendants, from /proc."""
    parent, rss = {}, {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as fh:
                stat = fh.read()
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
            with open(f"/proc/{d}/status") as fh:
                for line in fh:
                    if line.startswith("VmRSS:"):
                        rss[int(d)] = int(line.split()[1])
                        break
            parent[int(d)] = ppid
        except (OSError, ValueError, IndexError):
            continue
    tree, frontier = {root}, [root]
    while frontier:
        p = frontier.pop()
        kids = [c for c, pp in parent.items() if pp == p and c not in tree]
        tree.update(kids)
        frontier.extend(kids)
    return sum(rss.get(p, 0) for p in tree)


class _Sampler(threading.Thread):
    def __init__(self):
        super().__init__(daemon=True)
        self.peak_kib, self.stop = 0, threading.Event()

    def run(self):
        while not self.stop.is_set():
            self.peak_kib = max(self.peak_kib, _rss_tree_kib(os.getpid()))
            self.stop.wait(0.02)


def child(workers: int, points: int, duration_s: float, batch: bool = False) -> dict:
    """One measured sweep (runs in its own process); returns the figures as a dict."""
    import resource
    import tracemalloc

    import numpy as np

    from thermobearing.model.params import preset, with_overrides
    from thermobearing.sweep.run import run_sweep

    base = with_overrides(preset("paper2021"), {"duration_s": duration_s, "settle_time_s": duration_s / 2})
    temps = np.linspace(100.0, 600.0, points // 2)
    pts = [{"temperature_K": float(t), "defect": d} for t in temps for d in ("inner", "outer")]
    linux = os.path.isdir("/proc/self")
    sampler = _Sampler() if linux else None
    if sampler:
        sampler.start()
    tracemalloc.start()
    with tempfile.TemporaryDirectory() as tmp:
        res = run_sweep(pts, base, Path(tmp) / "store", workers=workers, progress=False, batch=batch)
        size = sum(f.stat().st_size for f in (Path(tmp) / "store").rglob("*") if f.is_file())
    _, py_peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    if sampler:
        sampler.stop.set()
        sampler.join()
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return {"workers": workers, "batch": batch, "points": len(pts), "done": res.done, "failed": res.failed,
            "wall_s": res.wall_s, "points_per_s": res.points_per_s,
            "task_s_median": float(res.features["wall_s"].median()),
            "peak_rss_tree_MiB": (sampler.peak_kib / 1024) if sampler else (own + kids) / 1024,
            "parent_maxrss_MiB": own / 1024, "parent_python_peak_MiB": py_peak / 2**20,
            "store_MiB": size / 2**20}


def _burn(n: int) -> float:
    t = time.perf_counter()
    s = 0
    for i in range(n):
        s += i * i
    return time.perf_counter() - t


def available_speedup(workers: int, n: int = 5_000_000) -> float:
    """Speed-up of a pure-CPU loop on ``workers`` processes: what the machine offers right now."""
    import multiprocessing as mp

    one = _burn(n)
    with mp.get_context("spawn").Pool(workers) as pool:
        pool.map(_burn, [1000] * workers)  # start-up
        t = time.perf_counter()
        pool.map(_burn, [n] * workers)
        many = time.perf_counter() - t
    return workers * one / many


def measure(workers: int, points: int, duration_s: float, batch: bool = False) -> dict:
    out = subprocess.run([sys.executable, __file__, "--child", str(workers), str(points), str(duration_s),
                          "1" if batch else "0"],
                         check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def per_point_cost(duration_s: float, sizes, threads: int) -> None:
    """Integrator cost per point (simulate_many, datasets built, nothing written) vs batch size."""
    import numba
    import numpy as np

    from thermobearing.model.batch import simulate_many
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate

    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    base = with_overrides(preset("paper2021"), {"duration_s": duration_s, "settle_time_s": duration_s / 2})
    n = max(sizes) * 2
    pts = [with_overrides(base, temperature_K=float(t), defect=("inner", "outer")[i % 2])
           for i, t in enumerate(np.linspace(100.0, 600.0, n))]
    simulate_many(pts[:2], batch_size=2)  # JIT warm-up (or cache load)
    t = time.perf_counter()
    for p in pts:
        simulate(p, progress=False)
    serial = (time.perf_counter() - t) / n
    print(f"per-point cost ({n} points of {duration_s:g} s, {numba.get_num_threads()} threads): one run at a time "
          f"in one process {serial * 1e3:.1f} ms")
    for b in sizes:
        t = time.perf_counter()
        simulate_many(pts, batch_size=b, on_result=lambda i, r: None)
        cost = (time.perf_counter() - t) / n
        print(f"  batch size {b:>3}: {cost * 1e3:7.1f} ms per point ({serial / cost:.2f}x one at a time)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=48)
    ap.add_argument("--duration-s", type=float, default=0.2, help="simulated time per point")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--batch-sizes", type=int, nargs="+", default=[1, 2, 4, 8, 16])
    ap.add_argument("--child", nargs=4, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        w, n, d, b = args.child
        print(json.dumps(child(int(w), int(n), float(d), b == "1")))
        return 0
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"sweep benchmark: {args.points} points of {args.duration_s:g} s simulated, {os.cpu_count()} CPUs, "
          f"load average {load:.2f} before the start (other processes compete for the CPUs)")
    rows = [measure(w, args.points, args.duration_s) for w in args.workers]
    w = max(args.workers)
    batched = measure(w, args.points, args.duration_s, batch=True)
    half = measure(w, args.points // 2, args.duration_s, batch=True)
    head = (f"{'mode':>10} {'workers':>7} {'points':>6} {'wall s':>7} {'points/s':>9} {'task s':>7} "
            f"{'peak RSS MiB (all procs)':>25} {'parent py peak MiB':>19} {'store MiB':>9}")
    print(head)
    for r in rows + [batched, half]:
        print(f"{'batched' if r['batch'] else 'pool':>10} {r['workers']:>7} {r['points']:>6} {r['wall_s']:>7.2f} "
              f"{r['points_per_s']:>9.2f} {r['task_s_median']:>7.3f} {r['peak_rss_tree_MiB']:>25.1f} "
              f"{r['parent_python_peak_MiB']:>19.2f} {r['store_MiB']:>9.2f}")
    one = next((r for r in rows if r["workers"] == 1), None)
    pool = rows[-1]
    for r in rows:
        if one is not None and r is not one:
            print(f"pool speed-up at {r['workers']} workers over 1: {r['points_per_s'] / one['points_per_s']:.2f}x")
    print(f"batched on {w} threads vs the process pool of {pool['workers']} workers (one-run integrator): "
          f"{batched['points_per_s'] / pool['points_per_s']:.2f}x the throughput")
    print(f"available speed-up of a pure-CPU loop on {w} processes right now: {available_speedup(w):.2f}x "
          f"(less than {w} when other processes use the CPUs)")
    print(f"memory of the batched sweep at {half['points']} vs {batched['points']} points: peak RSS "
          f"{half['peak_rss_tree_MiB']:.1f} vs {batched['peak_rss_tree_MiB']:.1f} MiB "
          f"({100 * (batched['peak_rss_tree_MiB'] / half['peak_rss_tree_MiB'] - 1):+.1f} %), coordinator Python peak "
          f"{half['parent_python_peak_MiB']:.2f} vs {batched['parent_python_peak_MiB']:.2f} MiB")
    per_point_cost(args.duration_s, args.batch_sizes, w)
    print(f"load average at the end: {os.getloadavg()[0]:.2f}" if hasattr(os, "getloadavg") else "")
    return 0


if __name__ == "__main__":
    sys.exit(main())
