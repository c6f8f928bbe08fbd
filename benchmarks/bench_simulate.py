"""Simulator speed: simulated seconds per wall second, and the ratio against scipy's solve_ivp.

Paper case (inner defect, 300 K, 1 s, dynamic spin) at the default 1 us step after JIT warm-up,
against ``scipy.integrate.solve_ivp`` (RK45, the same right-hand side run as plain Python: the
numba functions' ``py_func`` originals, max_step 2 us as docs/model.rst §8 allows) on a short
interval. Also the faster scheme (adaptive friction regularisation at 4 us) and its accuracy.

Run: ``python benchmarks/bench_simulate.py [--duration-s 1.0] [--ref-interval-s 0.002]``
"""
import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

from thermobearing.model import dynamics as dyn
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import constants, derive, initial_state, simulate


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration-s", type=float, default=1.0)
    ap.add_argument("--ref-interval-s", type=float, default=0.002)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    p = with_overrides(preset(), defect="inner", temperature_K=300.0, duration_s=a.duration_s)
    simulate(with_overrides(p, duration_s=0.01, settle_time_s=0.0))  # JIT warm-up (or cache load)
    walls = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        simulate(p)
        walls.append(time.perf_counter() - t0)
    wall = min(walls)
    rate = a.duration_s / wall
    print(f"compiled RK4, dt = {p.numerics.time_step_s:g} s: {a.duration_s:g} s simulated in {wall:.3f} s wall "
          f"(best of {a.repeat}) -> {rate:.2f} simulated s per wall s; {wall / (a.duration_s / p.numerics.time_step_s) * 1e9:.0f} ns per step")

    # Faster at equal accuracy: the adaptive friction regularisation lifts the friction step limit,
    # so the step can grow to 4 us; accuracy is compared with the 1 us run where the motion is regular.
    from thermobearing.analysis.spectra import features

    fast_p = with_overrides(p, time_step_s=4e-6, friction_regularization="adaptive")
    simulate(with_overrides(fast_p, duration_s=0.01, settle_time_s=0.0))
    fast_walls = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        simulate(fast_p)
        fast_walls.append(time.perf_counter() - t0)
    fast_rate = a.duration_s / min(fast_walls)
    print(f"adaptive friction, dt = 4 us: {fast_rate:.2f} simulated s per wall s ({fast_rate / rate:.1f}x the 1 us run)")
    cold = with_overrides(p, temperature_K=100.0, keep_record=True)
    f_ref = features(simulate(cold))
    f_fast = features(simulate(with_overrides(cold, time_step_s=4e-6, friction_regularization="adaptive")))
    for k in ("envelope_defect_frequency_Hz", "mean_omega_o_rpm", "amp_1x_mm_s", "amp_2x_mm_s", "amp_defect_mm_s"):
        print(f"  100 K accuracy, {k}: 1 us {f_ref[k]:.4f}, 4 us adaptive {f_fast[k]:.4f}")

    dv = derive(p)
    c = constants(p, dv)
    x0 = initial_state(p, dv)
    nb = p.bearing.n_balls
    off = 2 * np.pi * np.arange(nb) / nb
    cos_j, sin_j = np.cos(off), np.sin(off)
    q = np.empty(nb)
    # The reference runs the same right-hand side as plain Python: every compiled function of the
    # dynamics module is swapped for its Python original while solve_ivp runs.
    compiled = {name: obj for name, obj in vars(dyn).items() if hasattr(obj, "py_func")}
    for name, obj in compiled.items():
        setattr(dyn, name, obj.py_func)
    f = dyn.rhs

    def fun(t, x):
        dx = np.empty_like(x)
        f(t, x, c, cos_j, sin_j, -1e9, -1e9, dx, q)
        return dx

    t0 = time.perf_counter()
    sol = solve_ivp(fun, (0.0, a.ref_interval_s), x0, method="RK45", max_step=2e-6, rtol=1e-8, atol=1e-12)
    ref_wall = time.perf_counter() - t0
    for name, obj in compiled.items():
        setattr(dyn, name, obj)
    ref_rate = a.ref_interval_s / ref_wall
    print(f"solve_ivp RK45 (numpy RHS, max_step 2 us): {a.ref_interval_s:g} s in {ref_wall:.2f} s wall "
          f"({sol.nfev} RHS calls) -> {ref_rate:.5f} simulated s per wall s")
    print(f"speed-up of the compiled integrator over solve_ivp: {rate / ref_rate:.0f}x")


if __name__ == "__main__":
    main()
