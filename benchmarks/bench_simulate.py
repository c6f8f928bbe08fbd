"""Simulator speed: simulated seconds per wall second, and the ratio against scipy's solve_ivp.

Paper case (inner defect, 300 K, 1 s, dynamic spin) at the default 1 us step after JIT warm-up,
against ``scipy.integrate.solve_ivp`` (RK45, the same right-hand side run as plain Python: the
numba functions' ``py_func`` originals, max_step 2 us as docs/model.rst §8 allows) on a short
interval. Also the faster scheme (adaptive friction regularisation at 4 us) and its accuracy, and
the cost per step of every defect model against the single race defect, in the same run
(integrator CPU time, best of ``--repeat``; issue 14's target: at most 1.2 x the single race defect).

Run: ``python benchmarks/bench_simulate.py [--duration-s 1.0] [--ref-interval-s 0.002] [--only-defects]``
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
    ap.add_argument("--only-defects", action="store_true", help="only the per-defect cost table")
    a = ap.parse_args()
    defect_costs(a.repeat)
    if a.only_defects:
        return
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
    events = dyn.new_events(c)
    # The reference runs the same right-hand side as plain Python: every compiled function of the
    # dynamics module is swapped for its Python original while solve_ivp runs.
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
    ref_wall = time.perf_counter() - t0
    for name, obj in compiled.items():
        setattr(dyn, name, obj)
    ref_rate = a.ref_interval_s / ref_wall
    print(f"solve_ivp RK45 (numpy RHS, max_step 2 us): {a.ref_interval_s:g} s in {ref_wall:.2f} s wall "
          f"({sol.nfev} RHS calls) -> {ref_rate:.5f} simulated s per wall s")
    print(f"speed-up of the compiled integrator over solve_ivp: {rate / ref_rate:.0f}x")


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


if __name__ == "__main__":
    main()
