"""The outer ring's rattle in its fit clearance at 400-600 K: what drives it (docs/model.rst §10, "The rattle").

Usage: ``python benchmarks/bench_rattle.py [--duration-s 0.6]``. The ``"ei"`` unbalance law unless
said (it makes the ring rattle; the model's default is the balanced rotor, ``BALANCED`` below),
prescribed spin (``tables`` law, ``model.prescribed_spin_slip = "rolling"``), inner defect unless
said, the analysed window after 0.2 s. It prints, per case:

* ``F_u/W``: the unbalance force on the rotor at the bore, m_i e_F omega_i^2 / W (the ``"ei"`` law
  with e_F = c_r + the static sag; the ``"constant"`` law with e_u0), and ``f_pend``: the rotor's
  gravity-pendulum frequency in the bore, sqrt(g / c_r) / 2 pi, c_r = delta_0' / 2;
* ``contact``: fraction of steps with the ring on the bore; ``Qp``: mean and largest pedestal force;
* ``swing``: 5-95 % range of the ring-centre azimuth phi_o (deg; -90 is the bottom), ``e_o/c_r``:
  the smallest distance of the ring centre from the bore centre over c_r (1: on the bore);
* ``v_i``: RMS speed of the rotor (mm/s).

Then the power balance of the rattle (no defect; :mod:`thermobearing.model.energy`): the mean power
of the unbalance force, of the pedestal friction, of the Hertz contact damping and of the
tangential damping at the fit (``pedestal.tangential_damping_N_s_m``), and the change of the
mechanical energy (kinetic, gravity, pedestal spring, Hertz springs) against the work of every
force: the residual is what the integrator adds or loses. Prints figures; asserts nothing.
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np

from thermobearing.model import dynamics as dyn
from thermobearing.model.energy import power_balance as power_balance_of
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import derive, integrate_record

REF = dict(time_step_s=1e-6, friction_regularization="fixed")
BALANCED = dict(unbalance_mode="constant", unbalance_offset_m=1e-5)  # ISO 1940 G2.5 at 2400 rpm: the default
EI = dict(unbalance_mode="ei", unbalance_offset_m=0.0)  # the law that grows with the clearance


def _params(T, duration_s, **kw):
    over = dict(defect="inner", temperature_K=T, spin_mode="prescribed", duration_s=duration_s, settle_time_s=0.2,
                **EI)
    over.update(kw)
    return with_overrides(preset(), **over)


def unbalance_ratio(p, dv):
    """F_u / W at the bore: the force the unbalance law gives with the rotor resting on the bore."""
    m = p.model
    cr = dv.fit_clearance_m / 2
    e = {"ei": cr + dv.sag_m, "clearance": (dv.fit_clearance_m + p.bearing.internal_clearance_m * dv.scale) / 2,
         "constant": 0.0}[m.unbalance_mode] + m.unbalance_offset_m
    return dv.m_i * e * dv.omega_i**2 / (dv.m_i * m.gravity_m_s2)


def case(T, duration_s, **kw):
    p = _params(T, duration_s, **kw)
    dv = derive(p)
    t0 = time.perf_counter()
    rec, _, _, _ = integrate_record(p, dv, progress=False)
    wall = time.perf_counter() - t0
    t = (np.arange(rec.shape[0]) + 1) / p.numerics.record_rate_Hz
    r = rec[t > 0.2]
    cr = dv.fit_clearance_m / 2
    eo = np.hypot(r[:, dyn.R_YO], r[:, dyn.R_ZO])
    phi = np.degrees(np.arctan2(r[:, dyn.R_ZO], r[:, dyn.R_YO]))
    vi = np.hypot(r[:, dyn.R_VYI], r[:, dyn.R_VZI])
    return dict(fu=unbalance_ratio(p, dv), fpend=math.sqrt(p.model.gravity_m_s2 / cr) / (2 * math.pi),
                contact=r[:, dyn.R_CONTACT].mean(), qp=r[:, dyn.R_QP].mean(), qpmax=r[:, dyn.R_QP].max(),
                swing=(np.percentile(phi, 5), np.percentile(phi, 95)), eo=eo.min() / cr,
                vi=np.sqrt(np.mean(vi**2)) * 1e3, wall=wall)


def power_balance(T, duration_s, **kw):
    """Mean powers (mW) of unbalance, pedestal friction, Hertz damping and the tangential damping at
    the fit; energy residual (mJ) and total |work| (mJ), by :func:`thermobearing.model.energy.power_balance`."""
    p = _params(T, duration_s, defect="none", record_rate_Hz=200000.0 if kw.get("time_step_s", 5e-6) <= 1e-6
                else 50000.0, **kw)
    rec, _, _, _ = integrate_record(p, progress=False)
    b = power_balance_of(p, rec, t_from_s=0.2)
    mw = [b.mean_power_W(k) * 1e3 for k in ("unbalance", "pedestal_friction", "hertz_damping", "tangential_damping")]
    return mw + [b.residual_J * 1e3, sum(abs(w) for w in b.work_J.values()) * 1e3]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration-s", type=float, default=0.6, help="run length including 0.2 s settling")
    args = ap.parse_args(argv)
    dur = args.duration_s
    cases = [(f"{T:.0f} K", T, {}) for T in (100.0, 200.0, 300.0, 400.0, 500.0, 600.0)]
    cases += [
        ("500 K, reference 1 us", 500.0, REF),
        ("500 K, 0.5 us", 500.0, dict(REF, time_step_s=5e-7)),
        ("500 K, 0.25 us, v_eps/2", 500.0, dict(REF, time_step_s=2.5e-7, friction_velocity_m_s=2.5e-3)),
        ("500 K, dynamic spin", 500.0, dict(spin_mode="dynamic")),
        ("500 K, no defect", 500.0, dict(defect="none")),
        ("500 K, c_p = 1000 N s/m", 500.0, dict(contact_damping_N_s_m=1000.0)),
        ("500 K, c_p = 5000 N s/m", 500.0, dict(contact_damping_N_s_m=5000.0)),
        ("500 K, no unbalance", 500.0, dict(unbalance_mode="constant", unbalance_offset_m=0.0)),
        ("500 K, e_u0 = 25 um", 500.0, dict(unbalance_mode="constant", unbalance_offset_m=2.5e-5)),
        ("500 K, e_u0 = 50 um", 500.0, dict(unbalance_mode="constant", unbalance_offset_m=5e-5)),
        ("500 K, balanced (10 um)", 500.0, BALANCED),
        ("600 K, balanced (10 um), 1 us", 600.0, dict(BALANCED, **REF)),
        ("600 K, balanced, outer", 600.0, dict(BALANCED, defect="outer")),
        ("500 K, 1500 rpm", 500.0, dict(speed_rpm=1500.0)),
        ("600 K, 1500 rpm", 600.0, dict(speed_rpm=1500.0)),
        ("600 K, 1800 rpm", 600.0, dict(speed_rpm=1800.0)),
        ("600 K, load 1000 N", 600.0, dict(load_N=1000.0)),
    ]
    print(f"{'case':32s} {'F_u/W':>6s} {'f_pend':>7s} {'contact':>8s} {'Qp mean':>8s} {'Qp max':>8s} "
          f"{'swing (deg)':>15s} {'e_o/c_r':>8s} {'v_i':>7s} {'wall':>6s}")
    for name, T, kw in cases:
        r = case(T, dur, **kw)
        print(f"{name:32s} {r['fu']:6.3f} {r['fpend']:6.1f}Hz {r['contact']:8.3f} {r['qp']:7.1f}N "
              f"{r['qpmax']:7.0f}N {r['swing'][0]:7.1f}..{r['swing'][1]:6.1f} {r['eo']:8.3f} "
              f"{r['vi']:6.2f} {r['wall']:5.1f}s", flush=True)
    print("\npower balance, no defect (mW; residual = change of mechanical energy - work, mJ, of total |work|)")
    for name, T, kw in [("300 K", 300.0, {}), ("500 K", 500.0, {}), ("500 K, reference 1 us", 500.0, REF),
                        ("600 K, reference 1 us", 600.0, REF),
                        ("600 K, dynamic, c_t = 320 N s/m", 600.0,
                         dict(BALANCED, spin_mode="dynamic", tangential_damping_N_s_m=320.0))]:
        pu, pf, pd, pt, res, tot = power_balance(T, dur, **kw)
        print(f"{name:32s} unbalance {pu:+8.1f}  pedestal friction {pf:+8.1f}  Hertz damping {pd:+8.1f}  "
              f"tangential damping {pt:+8.1f}  residual {res:+.4f} mJ of {tot:.1f} mJ", flush=True)


if __name__ == "__main__":
    main()
