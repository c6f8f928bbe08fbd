"""Which way does F_e point? The paper's literal phi_i against the code's rotating unbalance (docs/model.rst §5).

Usage: ``python benchmarks/bench_unbalance_direction.py [--temperatures-K 300 600]``.

The paper calls phi_i (eqs 4-5) "the eccentric angle in {O; Y, Z}", its words for phi_o, the
direction from O to the ring centre. The code takes phi_i = omega_i t + phi_e0 (an unbalance
turning with the shaft). This script prints, per temperature:

* the numbers of the literal reading from the code's parameters: m_i omega_i^2 (the rate of the
  central force m_i omega_i^2 r_i), c_r = delta_0'/2, the static sag s, the force at e_i = c_r + s,
  the rolling pendulum's W / (c_r + s), the sag s' under W plus that force, and the pendulum's
  small-swing frequency sqrt(g / L) / 2 pi for L = c_r + s and c_r + s' (and, for comparison, what
  it would be if m_i omega_i^2 were subtracted from W / (c_r + s));
* measured (no defect, dynamic spin, 1 s, the window from 0.3 s) with no unbalance, with the
  literal force and with the default rotating unbalance (e_u0 = 10 um): the pendulum's frequency
  from the zero crossings of the ring-centre angle psi, its amplitude A (median peak |psi|), the
  small-swing frequency f / (pi / 2K(sin^2(A/2))) (§10), the mean pedestal force and the 40 Hz
  (1x) amplitude of vy_inner over whole shaft turns.

The literal reading is not an option of the package: the script copies the package into a
temporary folder and turns the force of ``unbalance_mode = "ei"`` (e_F = e_i, with e_u0 = 0) along
r_i there, then runs in a subprocess on that copy. Prints figures; asserts nothing.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src"

#: The unbalance block of dynamics._rhs, and the same with the literal direction for mode "ei".
ROTATING = """    fe = c[C_MI] * e_f * wi * wi
    fyi += fe * cphe
    fzi += fe * sphe
"""
LITERAL = """    fe = c[C_MI] * e_f * wi * wi
    if mode == 0.0:  # the literal phi_i: the direction from O to the inner-ring centre
        r_lit = math.sqrt(yi * yi + zi * zi)
        cphe, sphe = (yi / r_lit, zi / r_lit) if r_lit > 0.0 else (0.0, 0.0)
    fyi += fe * cphe
    fzi += fe * sphe
"""

CASES = {"no unbalance": dict(unbalance_mode="constant", unbalance_offset_m=0.0),
         "literal phi_i": dict(unbalance_mode="ei", unbalance_offset_m=0.0),
         "rotating, e_u0 = 10 um (default)": dict()}


def analytic(T: float) -> dict:
    from thermobearing.model.contact import static_deflection
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import derive

    p = with_overrides(preset("paper2021"), temperature_K=T)
    d = derive(p)
    k, c_r, s, W, g = d.m_i * d.omega_i ** 2, d.radial_room_m, d.sag_m, p.static_load_N, p.model.gravity_m_s2
    s2 = s
    for _ in range(50):  # the sag under W + m_i omega_i^2 (c_r + s'), to a fixed point
        s2 = static_deflection(W + k * (c_r + s2), stiffness=d.hertz_K, n_balls=p.bearing.n_balls,
                               clearance_m=p.bearing.internal_clearance_m * d.scale)["deflection_m"]
    f = lambda L: math.sqrt(g / L) / (2 * math.pi)  # noqa: E731
    cancelled = max(0.0, W / (c_r + s) - k) / (d.m_i)
    return dict(m_i_kg=d.m_i, omega_i_rad_s=d.omega_i, rate_N_m=k, c_r_um=c_r * 1e6, sag_um=s * 1e6,
                force_N=k * (c_r + s), pendulum_N_m=W / (c_r + s), sag_loaded_um=s2 * 1e6,
                f_pend_Hz=f(c_r + s), f_pend_literal_Hz=f(c_r + s2),
                f_if_subtracted_Hz=math.sqrt(cancelled) / (2 * math.pi))


def measure(T: float) -> None:
    """Run in the patched copy: one JSON line per case."""
    import numpy as np
    from scipy.special import ellipk

    import thermobearing.model.dynamics as dyn
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate

    if LITERAL not in Path(dyn.__file__).read_text():
        raise SystemExit(f"not the patched copy: {dyn.__file__}")
    for name, over in CASES.items():
        p = with_overrides(preset("paper2021"), defect="none", temperature_K=T, spin_mode="dynamic", **over)
        ds = simulate(p, progress=False)
        t = ds["y_outer"][ds["y_outer"].dims[0]].values.astype(float)
        w = t >= 0.3
        t = t[w]
        yo, zo = ds["y_outer"].values[w].astype(float), ds["z_outer"].values[w].astype(float)
        psi = np.arctan2(yo, -zo)
        sign = np.signbit(psi)
        cross = np.nonzero(sign[1:] != sign[:-1])[0]
        A = float(np.median([np.max(np.abs(psi[a:b])) for a, b in zip(cross[:-1], cross[1:])]))
        f = (len(cross) - 1) / 2 / (t[cross[-1]] - t[cross[0]])
        turns = t <= t[0] + int((t[-1] - t[0]) * 40.0) / 40.0
        vy = ds["vy_inner"].values[w][turns].astype(float)
        one_x = 2 * abs(np.mean((vy - vy.mean()) * np.exp(-2j * np.pi * 40.0 * t[turns])))
        qp_t = ds["pedestal_force"][ds["pedestal_force"].dims[0]].values
        print(json.dumps(dict(case=name, f_Hz=f, A_deg=math.degrees(A),
                              small_swing_Hz=f / (math.pi / (2 * ellipk(math.sin(A / 2) ** 2))),
                              mean_Qp_N=float(np.mean(ds["pedestal_force"].values[qp_t >= 0.3])),
                              vy_inner_1x_mm_s=one_x * 1e3)), flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--temperatures-K", type=float, nargs="+", default=[300.0, 600.0])
    ap.add_argument("--_measure", type=float, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args._measure is not None:
        measure(args._measure)
        return
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "src"
        shutil.copytree(SRC, copy, ignore=shutil.ignore_patterns("__pycache__"))
        kernel = copy / "thermobearing" / "model" / "dynamics.py"
        text = kernel.read_text()
        if text.count(ROTATING) != 1:
            raise SystemExit("the unbalance block of model/dynamics.py changed: update ROTATING in this script")
        kernel.write_text(text.replace(ROTATING, LITERAL))
        for T in args.temperatures_K:
            a = analytic(T)
            print(f"\n{T:g} K: m_i omega_i^2 = {a['rate_N_m']:.3e} N/m (m_i = {a['m_i_kg']:.2f} kg, omega_i = "
                  f"{a['omega_i_rad_s']:.1f} rad/s); c_r = {a['c_r_um']:.1f} um, s = {a['sag_um']:.2f} um; literal "
                  f"force at e_i = c_r + s: {a['force_N']:.1f} N outward; W/(c_r + s) = {a['pendulum_N_m']:.3e} N/m")
            print(f"  sag under W + that force s' = {a['sag_loaded_um']:.2f} um: small-swing pendulum "
                  f"{a['f_pend_Hz']:.2f} Hz -> {a['f_pend_literal_Hz']:.2f} Hz (were m_i omega_i^2 subtracted from "
                  f"W/(c_r + s): {a['f_if_subtracted_Hz']:.1f} Hz)")
            env = dict(os.environ, PYTHONPATH=str(copy))
            out = subprocess.run([sys.executable, __file__, "--_measure", str(T)], env=env, check=True,
                                 capture_output=True, text=True).stdout
            for line in out.splitlines():
                r = json.loads(line)
                print(f"  {r['case']:>34}: pendulum {r['f_Hz']:.2f} Hz at A = {r['A_deg']:.1f} deg, small swing "
                      f"{r['small_swing_Hz']:.2f} Hz; mean Q_p {r['mean_Qp_N']:.1f} N; vy_inner at 40 Hz "
                      f"{r['vy_inner_1x_mm_s']:.3f} mm/s")


if __name__ == "__main__":
    main()
