"""Simulator speed and accuracy: the default scheme against the 1 us reference, in one run.

1. Speed, per core (CPU time of one process, JIT warm, schemes interleaved, best of ``--repeat``):
   the paper case (inner defect, 300 K, 1 s, dynamic spin) with the default scheme (RK4 at 6.67 us,
   adaptive friction regularisation), with 5 us (the former default, docs/model.rst §8) and with the reference scheme (RK4 at 1 us, fixed regularisation), end to end
   (``simulate``) and the integrator alone; and the reference against scipy's ``solve_ivp`` on a
   short interval (the same right-hand side run as plain Python).
2. Accuracy (``--accuracy``, default on): every temperature 100-600 K, both defects, both spin
   modes, 1 s runs; each point as an ensemble over unbalance phases 0-3 degrees, run by both
   schemes and compared feature by feature (:mod:`thermobearing.model.convergence`). Where the
   default disagrees with the 1 us reference, a 0.5 us reference ensemble says which of the two
   is off (the 1 us reference is not converged everywhere).

3. Cost per step of every defect model (ball, several defects, distributed defects, speed
   profiles) against the single race defect, integrator CPU time (target: at most 1.2 x).
4. Many runs (``--points``, default 16 points of 0.2 s, 100-600 K, inner and outer defect, default
   scheme): one by one in this process, one by one on a warm process pool of ``--workers`` (the
   one-run integrator), and batched (:func:`thermobearing.model.batch.simulate_many` on that many
   numba threads) at several batch sizes: the per-point cost and the ratios, datasets built each
   time (post-processing included).

The script uses only the public model API, so the same file measures another checkout:
``PYTHONPATH=/path/to/other/src python benchmarks/bench_simulate.py`` (before/after in one run).

Run: ``python benchmarks/bench_simulate.py [--duration-s 1.0] [--no-accuracy] [--only-defects] [--no-many]
[--only-accuracy]``
"""
import argparse
import os
import time

import numpy as np
from scipy.integrate import solve_ivp

from thermobearing.model import dynamics as dyn
from thermobearing.model.convergence import compare_ensembles, ensemble_features, reference_features
from thermobearing.model.params import REFERENCE_NUMERICS, preset, with_overrides
from thermobearing.model.simulate import constants, derive, initial_state, integrate_record, simulate


def _best(fn, repeat):
    fn()
    walls = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        walls.append(time.perf_counter() - t0)
    return min(walls)


def speed(a):
    """Per core: CPU time of this process (robust to other processes on a shared machine), the
    schemes interleaved in every repeat so that a change of load hits them alike; best of repeats."""
    p = with_overrides(preset(), defect="inner", temperature_K=300.0, duration_s=a.duration_s)
    ref = with_overrides(p, REFERENCE_NUMERICS)
    alt = with_overrides(p, time_step_s=5e-6)  # the former default (docs/model.rst §8)
    cases = (("default", p), ("5 us adaptive", alt), ("1 us reference", ref))
    best = {name: [np.inf, np.inf] for name, _ in cases}
    for _, q in cases:
        simulate(q)  # JIT warm-up (or cache load)
    for _ in range(a.repeat):
        for name, q in cases:
            for i, fn in enumerate((lambda: simulate(q), lambda: integrate_record(q))):
                t0 = time.process_time()
                fn()
                best[name][i] = min(best[name][i], time.process_time() - t0)
    rows = []
    for name, q in cases:
        n = q.numerics
        w_sim, w_int = best[name]
        steps = a.duration_s / n.time_step_s
        rows.append((name, n.time_step_s, n.friction_regularization, w_sim, w_int, steps))
        print(f"{name:16s}: dt = {n.time_step_s * 1e6:.3g} us, {n.friction_regularization} friction: simulate "
              f"{w_sim:.3f} s ({a.duration_s / w_sim:.2f} sim s per CPU s), integrator {w_int:.3f} s "
              f"({w_int / steps * 1e9:.0f} ns per step), post-processing {(w_sim - w_int) * 1e3:.1f} ms")
    for r in rows[:2]:
        print(f"{r[0]} vs 1 us reference, per core: {rows[2][3] / r[3]:.2f}x end to end, "
              f"{rows[2][4] / r[4]:.2f}x the integrator alone")
    return ref, rows[2][4]


def vs_solve_ivp(ref, ref_int_wall, a):
    dv = derive(ref)
    c = constants(ref, dv)
    x0 = initial_state(ref, dv)
    nb = ref.bearing.n_balls
    off = 2 * np.pi * np.arange(nb) / nb
    cos_j, sin_j = np.cos(off), np.sin(off)
    q = np.empty(nb)
    events = dyn.new_events(c)
    # The same right-hand side as plain Python: every compiled function of the dynamics module is
    # swapped for its Python original while solve_ivp runs.
    compiled = {name: obj for name, obj in vars(dyn).items() if hasattr(obj, "py_func")}
    for name, obj in compiled.items():
        setattr(dyn, name, obj.py_func)
    f = dyn.rhs

    def fun(t, x):
        dx = np.empty_like(x)
        f(t, x, c, cos_j, sin_j, events, dx, q)
        return dx

    t0 = time.perf_counter()
    sol = solve_ivp(fun, (0.0, a.ref_interval_s), x0, method="RK45", max_step=2e-6, rtol=1e-8, atol=1e-12)
    wall = time.perf_counter() - t0
    for name, obj in compiled.items():
        setattr(dyn, name, obj)
    rate = a.ref_interval_s / wall
    print(f"solve_ivp RK45 (Python RHS, max_step 2 us): {a.ref_interval_s:g} s in {wall:.2f} s ({sol.nfev} RHS "
          f"calls) -> {rate:.5f} sim s per wall s; the compiled 1 us integrator is "
          f"{a.duration_s / ref_int_wall / rate:.0f}x faster")


def accuracy(a):
    print(f"\naccuracy: default vs 1 us reference, ensembles over unbalance phases {a.phases} deg, "
          f"{a.duration_s:g} s runs")
    base = with_overrides(preset(), duration_s=a.duration_s)
    n_bad = n_all = 0
    t0 = time.perf_counter()
    for mode in ("prescribed", "dynamic"):
        for defect in ("inner", "outer"):
            for temp in (100.0, 200.0, 300.0, 400.0, 500.0, 600.0):
                p = with_overrides(base, spin_mode=mode, defect=defect, temperature_K=temp)
                ref = reference_features(p, a.phases)
                cmp = compare_ensembles(ref, ensemble_features(p, None, a.phases))
                bad = [k for k, v in cmp.items() if not v["agree"]]
                n_all += 1
                line = f"  {mode:10s} {defect:5s} {temp:4.0f} K: "
                if not bad:
                    print(line + "all 8 features agree")
                    continue
                n_bad += 1
                half = ensemble_features(p, {"numerics.time_step_s": 5e-7, "numerics.friction_regularization": "fixed"},
                                         a.phases)
                cmp_half = compare_ensembles(half, ensemble_features(p, None, a.phases))
                cmp_ref = compare_ensembles(half, ref)
                for k in bad:
                    v = cmp[k]
                    print(line + f"{k}: 1 us {v['reference']:.4g} (spread {v['spread_ref']:.3g}), default "
                          f"{v['other']:.4g}, allowed +-{v['allowed']:.3g}; 0.5 us {cmp_half[k]['reference']:.4g}: "
                          f"default {'agrees' if cmp_half[k]['agree'] else 'differs'}, 1 us "
                          f"{'agrees' if cmp_ref[k]['agree'] else 'differs'}")
    print(f"{n_all - n_bad} of {n_all} cases agree in all 8 features ({time.perf_counter() - t0:.0f} s)")


#: Defect models timed against the single inner-race defect (the paper's case).
DEFECT_CASES = {
    "inner (single race defect)": {"defect": "inner"},
    "none": {"defect": "none"},
    "outer": {"defect": "outer"},
    "ball": {"defect": "ball"},
    "inner + outer + ball": {"defect": "inner+outer+ball"},
    "two inner + two outer": {"defect": "inner+outer", "inner_extra_positions_deg": [180.0],
                              "outer_extra_positions_deg": [90.0]},
    "outer waviness (order 10)": {"defect": "none", "distributed": "waviness"},
    "inner defect + outer roughness": {"defect": "inner", "distributed": "roughness"},
    "inner defect, ramp 1200-2400 rpm": {"defect": "inner", "speed_profile": "ramp", "speed_rpm": 1200.0},
    "ball, 1 % cage slip": {"defect": "ball", "cage_slip_rms": 0.01},
}


def defect_costs(repeat: int, duration_s: float = 0.25) -> None:
    """ns per RK4 step of each defect model (integrator only, CPU time, best of ``repeat``)."""
    from thermobearing.model.simulate import integrate_record

    rows = []
    for name, kw in DEFECT_CASES.items():
        p = with_overrides(preset(), temperature_K=300.0, duration_s=duration_s, settle_time_s=0.05, **kw)
        integrate_record(with_overrides(p, duration_s=0.01, settle_time_s=0.0))  # JIT warm-up (or cache load)
        dv = derive(p)
        best = np.inf
        for _ in range(repeat):
            t0 = time.process_time()
            integrate_record(p, dv)
            best = min(best, time.process_time() - t0)
        rows.append((name, best / (duration_s / p.numerics.time_step_s) * 1e9))
    ref = rows[0][1]
    print(f"cost per step by defect model (300 K, {duration_s:g} s, CPU time, best of {repeat}):")
    for name, ns in rows:
        print(f"  {name:34s} {ns:7.0f} ns/step  {ns / ref:5.2f} x the single race defect")


def _pool_init():
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate as sim
    sim(with_overrides(preset(), duration_s=0.01, settle_time_s=0.0), progress=False)  # JIT cache load


def _one(p):
    from thermobearing.model.simulate import simulate as sim
    sim(p, progress=False)
    return 0


def many(a):
    """Throughput of many runs: one by one (in process, process pool) and batched, per-point cost."""
    import concurrent.futures as cf
    import multiprocessing as mp

    import numba

    from thermobearing.model.batch import simulate_many

    base = with_overrides(preset(), duration_s=a.many_duration_s, settle_time_s=a.many_duration_s / 2)
    temps = np.linspace(100.0, 600.0, max(1, a.points // 2))
    pts = [with_overrides(base, temperature_K=float(t), defect=d) for t in temps for d in ("inner", "outer")]
    n = len(pts)
    sim_s = n * a.many_duration_s
    print(f"\nmany runs: {n} points of {a.many_duration_s:g} s (default scheme, 100-600 K, inner and outer), "
          f"load average {os.getloadavg()[0]:.2f}")
    _pool_init()
    simulate_many(pts[:2], batch_size=2)  # JIT warm-up (or cache load)
    serial = _best(lambda: [simulate(p, progress=False) for p in pts], max(1, a.repeat - 1))
    print(f"  one by one, this process      : {serial / n * 1e3:7.1f} ms per point "
          f"({sim_s / serial:.2f} sim s per wall s)")
    with cf.ProcessPoolExecutor(a.workers, mp_context=mp.get_context("spawn"), initializer=_pool_init) as ex:
        list(ex.map(_one, pts[:a.workers]))  # every worker started and warm
        pool = _best(lambda: list(ex.map(_one, pts)), max(1, a.repeat - 1))
    print(f"  one by one, pool of {a.workers} workers: {pool / n * 1e3:7.1f} ms per point "
          f"({sim_s / pool:.2f} sim s per wall s, {serial / pool:.2f}x one process)")
    threads = min(a.workers, numba.config.NUMBA_NUM_THREADS)
    old = numba.get_num_threads()
    numba.set_num_threads(threads)
    best_b = None
    try:
        for b in a.batch_sizes:
            w = _best(lambda: simulate_many(pts, batch_size=b, on_result=lambda i, r: None), max(1, a.repeat - 1))
            best_b = w if best_b is None else min(best_b, w)
            print(f"  batched, {threads} threads, batch {b:>3}: {w / n * 1e3:7.1f} ms per point "
                  f"({sim_s / w:.2f} sim s per wall s, {pool / w:.2f}x the pool)")
    finally:
        numba.set_num_threads(old)
    print(f"batched vs one by one on a pool of {a.workers} (best batch size): {pool / best_b:.2f}x the throughput; "
          f"vs one by one in one process: {serial / best_b:.2f}x")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration-s", type=float, default=1.0)
    ap.add_argument("--ref-interval-s", type=float, default=0.002)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--phases", type=float, nargs="+", default=[0.0, 1.0, 2.0, 3.0])
    ap.add_argument("--no-accuracy", dest="accuracy", action="store_false")
    ap.add_argument("--only-defects", action="store_true", help="only the per-defect cost table")
    ap.add_argument("--no-many", dest="many", action="store_false", help="skip the many-runs section")
    ap.add_argument("--only-accuracy", action="store_true", help="only the accuracy section")
    ap.add_argument("--points", type=int, default=16)
    ap.add_argument("--many-duration-s", type=float, default=0.2)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--batch-sizes", type=int, nargs="+", default=[1, 2, 4, 8, 16])
    a = ap.parse_args()
    print(f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at the start")
    if a.only_accuracy:
        accuracy(a)
        print(f"load average at the end: {os.getloadavg()[0]:.2f}")
        return
    defect_costs(a.repeat)
    if a.only_defects:
        return
    ref, ref_int = speed(a)
    vs_solve_ivp(ref, ref_int, a)
    if a.many:
        many(a)
    if a.accuracy:
        accuracy(a)
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
