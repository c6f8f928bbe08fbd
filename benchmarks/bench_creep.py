"""Creep and thermometry campaigns of docs/howto/creep.rst and thermometry.rst (the issue's targets).

1. Creep: 10 s records (``thermobearing simulate`` defaults, prescribed spin with the tables' law
   (model.spin), inner and outer defect, pedestal acceleration with white sensor noise at
   ``--snr-dB``) at 100-600 K and ``--seeds`` noise seeds: both estimates against the simulated
   mean spin, their agreement, interval coverage.
2. Thermometry: per seed, a law calibrated (``fit_creep``) on the records at 100, 300 and 500 K,
   then the temperature of the 200, 400 and 600 K records with 90 % intervals; the same with
   records simulated with c_s = 1 (the rolling value, a six-fold smaller shift).
3. Real recordings: the verdict on every CWRU drive-end, MFPT and IMS record of shared/data.

Noise: each record is simulated once without noise, and seed s adds the noise that
``simulate`` adds with ``sensor.noise_seed = s`` (same formula, same generator; checked for one
case below), which saves nine simulations in ten.

Run: ``python benchmarks/bench_creep.py [--seeds 10] [--snr-dB 0] [--cache DIR] [--figure PNG]``
"""
from __future__ import annotations

import argparse
import functools
import hashlib
import json
import time
from pathlib import Path

import numpy as np

import thermobearing

from thermobearing.diagnosis.creep import estimate_creep
from thermobearing.diagnosis.spinlaw import fit_creep
from thermobearing.diagnosis.thermometry import temperature_from_creep
from thermobearing.errors import InputError
from thermobearing.model.catalogue import get_bearing
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import simulate
from thermobearing.model.spin import spin_laws

#: The laws' constants (docs/model.rst §10).
C = {k: v.coefficient for k, v in spin_laws().items()}

TEMPS = (100.0, 200.0, 300.0, 400.0, 500.0, 600.0)
CAL_T, TEST_T = (100.0, 300.0, 500.0), (200.0, 400.0, 600.0)
DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"


def record(cache: Path, defect, T, law, duration_s, slip_mode, unbalance_mode, unbalance_m):
    """(clean acceleration of the whole record, analysed mask, fs, mean spin rpm), cached as .npz.

    ``unbalance_mode``, ``unbalance_m``: model.unbalance_mode and model.unbalance_offset_m (the default,
    "constant" with 1e-5 m, is a balanced rotor; "ei" makes the ring rattle at 400-600 K, docs/model.rst
    §10, "The rattle")."""
    p = with_overrides(preset(), defect=defect, temperature_K=T, spin_mode="prescribed", spin_law=law,
                       prescribed_spin_slip=slip_mode,
                       duration_s=duration_s + 0.2, settle_time_s=0.2,
                       unbalance_mode=unbalance_mode, unbalance_offset_m=unbalance_m)
    # keyed by the whole configuration and the package version: a changed default (time step, rotor)
    # must not reuse an old record
    key = hashlib.sha256((repr(p.to_dict()) + thermobearing.__version__).encode()).hexdigest()[:12]
    f = cache / f"{defect}_{T:g}K_{law}_{slip_mode}_{unbalance_mode}{unbalance_m:g}m_{duration_s:g}s_{key}.npz"
    if f.is_file():
        z = np.load(f)
        return z["a"], z["keep"], float(z["fs"]), float(z["spin"])
    ds = simulate(p, progress=False)
    keep = ds["time"].values > 0.2
    a = ds["pedestal_acceleration"].values
    fs = 1.0 / float(ds["time"].values[1] - ds["time"].values[0])
    spin = float(ds.attrs["mean_omega_o_rpm"])
    np.savez(f, a=a, keep=keep, fs=fs, spin=spin)
    return a, keep, fs, spin


def best(r):
    """The estimate a reading uses: the combined one where it exists, else the fault-line ratio."""
    return r.combined if r.combined.available else r.ratio


def cal_point(T, r, e):
    """A calibration point as ``thermobearing calibrate`` makes it (calibrate.spec.record_creep): the
    estimate's systematic bound kept apart from its std (fit_creep weights it as a uniform law,
    variance bound^2 / 3, and carries it as a bound on c_s)."""
    return (f"{T:g}", T, r.speed_rpm, e.outer_rpm, e.std_rpm, e.bound_rpm)


def noisy(a_full_clean, snr_dB, seed):
    """simulate()'s sensor noise: sigma = rms / 10^(snr/20), default_rng(seed).normal."""
    rng = np.random.default_rng(seed)
    sigma = np.sqrt(np.mean((a_full_clean - a_full_clean.mean()) ** 2)) / 10 ** (snr_dB / 20)
    return a_full_clean + rng.normal(0.0, sigma, a_full_clean.size)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--snr-dB", type=float, default=0.0)
    ap.add_argument("--duration-s", type=float, default=10.0)
    ap.add_argument("--cache", default="bench_creep_cache")
    ap.add_argument("--prescribed-spin-slip", default=preset().model.prescribed_spin_slip, choices=("rolling", "sliding"),
                    help="model.prescribed_spin_slip of the records (default: the model's)")
    ap.add_argument("--unbalance-mode", default=preset().model.unbalance_mode, choices=("constant", "ei", "clearance"),
                    help="model.unbalance_mode of the records (default: the model's, a balanced rotor; ei makes the "
                         "ring rattle at 400-600 K, docs/model.rst §10)")
    ap.add_argument("--unbalance-offset-m", type=float, default=preset().model.unbalance_offset_m,
                    help="model.unbalance_offset_m e_u0 (default: the model's, 1e-5 m, ISO 1940 G2.5 at 2400 rpm)")
    ap.add_argument("--rolling-defects", nargs="+", default=["outer", "inner"], choices=("outer", "inner"),
                    help="defects simulated with c_s = 1 (the rolling value)")
    ap.add_argument("--figure", help="estimated vs true temperature figure (PNG)")
    ap.add_argument("--creep-figure", help="creep estimate minus simulated spin, per temperature (PNG)")
    ap.add_argument("--json", help="write all numbers here")
    a = ap.parse_args()
    cache = Path(a.cache)
    cache.mkdir(exist_ok=True)
    b = get_bearing("paper2021")
    p0 = preset()
    out = {"snr_dB": a.snr_dB, "duration_s": a.duration_s, "seeds": a.seeds, "prescribed_spin_slip": a.prescribed_spin_slip,
           "unbalance_mode": a.unbalance_mode, "unbalance_offset_m": a.unbalance_offset_m}
    rotor = f"model.unbalance_mode = {a.unbalance_mode!r}, e_u0 = {a.unbalance_offset_m:g} m"
    print(f"records: prescribed spin, model.prescribed_spin_slip = {a.prescribed_spin_slip!r}, {rotor}")
    t0 = time.perf_counter()
    # The noise of the whole record (settling included) is what simulate adds; the analysed part
    # is after the settling time. Reproduce it on the full record.
    recs = {}
    cases = [("tables", "outer"), ("tables", "inner")] + [("rolling", d) for d in a.rolling_defects]
    for c_s, d in cases:
            for T in TEMPS:
                recs[(c_s, d, T)] = record(cache, d, T, c_s, a.duration_s, a.prescribed_spin_slip,
                                          a.unbalance_mode, a.unbalance_offset_m)
    print(f"simulations ready ({time.perf_counter() - t0:.0f} s)")
    # The noise model is simulate()'s own: one short case, simulated with noise, must match bit for bit.
    pc = with_overrides(preset(), defect="outer", temperature_K=300.0, spin_mode="prescribed", duration_s=0.3,
                        settle_time_s=0.1)
    clean = simulate(pc, progress=False)["pedestal_acceleration"].values
    with_noise = simulate(with_overrides(pc, snr_dB=a.snr_dB, noise_seed=3), progress=False)
    assert np.array_equal(noisy(clean, a.snr_dB, 3), with_noise["pedestal_acceleration"].values), "noise model differs"

    @functools.lru_cache(maxsize=None)
    def est(c_s, d, T, seed):
        clean, keep, fs, spin = recs[(c_s, d, T)]
        x = noisy(clean, a.snr_dB, seed)[keep]
        try:
            return estimate_creep(x, fs, bearing=b, speed_rpm=2400.0, defect=d, slip=0.0), spin
        except InputError as exc:  # no fault line: the record is refused (exit 2 on the command line)
            return str(exc), spin

    def cal_points(c_s, d, temps, seed):
        """The calibration points of one seed's records at ``temps`` (refused records left out)."""
        pts = []
        for T in temps:
            r, _ = est(c_s, d, T, seed)
            if not isinstance(r, str):
                pts.append(cal_point(T, r, best(r)))
        return pts

    rows = []
    for c_s, d in cases:
            for T in TEMPS:
                for s in range(1, a.seeds + 1):
                    r, spin = est(c_s, d, T, s)
                    if isinstance(r, str):
                        rows.append(dict(c_s=c_s, defect=d, T=T, seed=s, truth=spin, verdict="refused", error=r))
                        continue
                    row = dict(c_s=c_s, defect=d, T=T, seed=s, truth=spin, verdict=r.verdict, agree=r.agree)
                    for name, e in (("ratio", r.ratio), ("sidebands", r.sidebands), ("combined", r.combined)):
                        if e.available:
                            row[name] = e.outer_rpm
                            row[name + "_std"] = e.std_rpm
                            row[name + "_width"] = e.high_rpm - e.low_rpm
                            row[name + "_low"], row[name + "_high"] = e.low_rpm, e.high_rpm
                            row[name + "_crb"] = e.crb_rpm
                            row[name + "_in"] = bool(e.low_rpm <= spin <= e.high_rpm)
                            row[name + "_correlation"] = e.correlation
                    rows.append(row)
    out["creep"] = rows
    print(f"creep estimates done ({time.perf_counter() - t0:.0f} s)")
    corr = [r[k] for r in rows for k in ("ratio_correlation", "sidebands_correlation", "combined_correlation") if k in r]
    print(f"line-error correlation unknown (worst case taken) in {sum(c != 'measured' for c in corr)} of {len(corr)} "
          "estimates")
    print("\n1. creep, tables' law (c_s = %.5g), %g s records, snr %g dB, %d seeds" % (C["tables"], a.duration_s,
                                                                                   a.snr_dB, a.seeds))
    print("defect  T(K)  truth(rpm)  ratio: max|err|  90%-cover  sidebands: found  max|err|  cover  agree  CRB/std(ratio)"
          "  mean 90%-width ratio, sidebands (rpm)")
    for c_s, d in cases:
            if c_s == "rolling" and d == a.rolling_defects[0]:
                print("   ... the same with the rolling law (c_s = 1):")
            for T in TEMPS:
                allr = [r for r in rows if r["c_s"] == c_s and r["defect"] == d and r["T"] == T]
                rr = [r for r in allr if r["verdict"] != "refused"]
                if not rr:
                    print(f"{d:6s} {T:5.0f}  {allr[0]['truth']:9.3f}   refused in {len(allr)}/{len(allr)}: no fault line found")
                    continue
                er = [abs(r["ratio"] - r["truth"]) for r in rr]
                cov = sum(r["ratio_in"] for r in rr)
                sb = [r for r in rr if "sidebands" in r]
                es = [abs(r["sidebands"] - r["truth"]) for r in sb]
                ag = sum(bool(r["agree"]) for r in sb)
                ratio_crb = np.mean([r["ratio_crb"] / r["ratio_std"] for r in rr])
                print(f"{d:6s} {T:5.0f}  {rr[0]['truth']:9.3f}   {max(er):10.3f}  {cov:3d}/{len(rr)}"
                      f"{'' if len(rr) == len(allr) else f' ({len(allr) - len(rr)} refused)'}     "
                      f"{len(sb):3d}/{len(rr)}  " + (f"{max(es):8.3f}  {sum(r['sidebands_in'] for r in sb):3d}  "
                                                     f"{ag:3d}" if sb else "       -    -    -")
                      + f"   {ratio_crb:.2f}   {np.mean([r['ratio_width'] for r in rr]):.3f}"
                      + (f", {np.mean([r['sidebands_width'] for r in sb]):.3f}" if sb else ""))

    # 2. thermometry
    print("\n2. thermometry: law fitted per seed on 100/300/500 K records, temperature of 200/400/600 K")
    therm = []
    for c_s, d in cases:
            for s in range(1, a.seeds + 1):
                pts = cal_points(c_s, d, CAL_T, s)
                if len({pt[1] for pt in pts if pt[1] != 100.0}) < 1 or len(pts) < 2:
                    continue
                fit = fit_creep(pts, p0, confidence_level=0.9, name=f"cal-seed{s}", loo=False)
                for T in TEST_T:
                    r, spin = est(c_s, d, T, s)
                    if isinstance(r, str):
                        therm.append(dict(c_s=c_s, defect=d, seed=s, T=T, refused=True))
                        continue
                    e = best(r)
                    th = temperature_from_creep(e.outer_rpm, e.std_rpm, e.bound_rpm, r.speed_rpm, r.speed_rpm_std,
                                                fit.spin_law, p0, confidence_level=0.9, seed=s)
                    therm.append(dict(c_s=c_s, defect=d, seed=s, T=T, est=th.temperature_K, low=th.low_K,
                                      high=th.high_K, c_fit=fit.spin_law.coefficient, c_std=fit.spin_law.std,
                                      inside=bool(th.low_K <= T <= th.high_K)))
    out["thermometry"] = therm
    print("law    defect  T(K)  max|T_est - T|  mean 90%-width  covered  c_s fitted (mean +- sd over seeds)")
    for c_s, d in cases:
            for T in TEST_T:
                tt = [t for t in therm if t["c_s"] == c_s and t["defect"] == d and t["T"] == T and not t.get("refused")]
                if not tt:
                    print(f"{c_s:7s} {d:6s} {T:5.0f}  no estimate (calibration or test record refused)")
                    continue
                err = max(abs(t["est"] - T) for t in tt)
                w = np.mean([t["high"] - t["low"] for t in tt])
                cf = [t["c_fit"] for t in tt]
                print(f"{c_s:7s} {d:6s} {T:5.0f}  {err:12.2f}  {w:12.2f}  {sum(t['inside'] for t in tt):3d}/{len(tt)}"
                      f"   {np.mean(cf):.4f} +- {np.std(cf):.4f}")
    # 3a recovery: the law simulated with a known constant is recovered within its interval
    rec = []
    for c_s, d in cases:
            for s in range(1, a.seeds + 1):
                pts = cal_points(c_s, d, TEMPS, s)
                if len(pts) < 2:
                    continue
                fit = fit_creep(pts, p0, confidence_level=0.9, loo=False)
                rec.append(dict(c_s=c_s, defect=d, seed=s, c=fit.spin_law.coefficient, low=fit.low, high=fit.high,
                                inside=bool(fit.low <= C[c_s] <= fit.high)))
    out["recovery"] = rec
    print("\n3a. law recovery from all six temperatures (90 % interval holds the simulated c_s):")
    for c_s, d in cases:
            rr = [r for r in rec if r["c_s"] == c_s and r["defect"] == d]
            if not rr:
                continue
            print(f"  {c_s} (c_s = {C[c_s]:.5g}), {d}: fitted {np.mean([r['c'] for r in rr]):.4f} (seed spread "
                  f"{np.std([r['c'] for r in rr]):.2g}), inside {sum(r['inside'] for r in rr)}/{len(rr)}")

    # 4. real recordings
    print("\n4. real recordings (fixed outer rings, room temperature): creep verdicts")
    real = []
    if DATA.is_dir():
        from thermobearing.diagnosis.creep import creep_from_file

        files = [(DATA / "cwru" / f["file"], None) for f in json.loads((DATA / "cwru" / "manifest.json").read_text())["files"]]
        files += [(DATA / "mfpt" / f["file"], None) for f in json.loads((DATA / "mfpt" / "manifest.json").read_text())["files"]]
        files += [(DATA / "ims" / f["file"], 2000.0) for f in json.loads((DATA / "ims" / "manifest.json").read_text())["files"]]
        for f, rpm in files:
            try:
                res, *_ = creep_from_file(f, channel="ch1" if rpm else None, speed_rpm=rpm,
                                          speed_rpm_std=20.0 if rpm else 0.0)
                e = res.combined
                real.append(dict(file=f.name, verdict=res.verdict, outer_rpm=e.outer_rpm, low=e.low_rpm, high=e.high_rpm))
                print(f"  {f.parent.name}/{f.name}: {res.verdict}  {e.outer_rpm:+.2f} rpm [{e.low_rpm:+.2f}, "
                      f"{e.high_rpm:+.2f}] ({res.defect} series; sidebands: {res.sidebands.verdict})")
            except InputError as exc:
                real.append(dict(file=f.name, verdict="refused", error=str(exc)))
                print(f"  {f.parent.name}/{f.name}: refused (exit 2): {exc}")
        bad = [r for r in real if r["verdict"] == "creeping"]
        print(f"  {len(bad)} of {len(real)} records say 'creeping' (target: none)")
    out["real"] = real
    print(f"\ntotal wall {time.perf_counter() - t0:.0f} s")
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1, default=float))
    if a.creep_figure:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(8, 3.6), layout="constrained")
        axs = fig.subplots(1, 2, sharey=True)
        for ax, d in zip(axs, ("outer", "inner")):
            for name, off, mk in (("ratio", -8, "o"), ("sidebands", 8, "s")):
                rr = [r for r in rows if r["c_s"] == "tables" and r["defect"] == d and name in r]
                if not rr:
                    continue
                xs = np.array([r["T"] + off + 0.8 * (r["seed"] - a.seeds / 2) for r in rr])
                ys = np.array([r[name] - r["truth"] for r in rr])
                yerr = [[r[name] - r[name + "_low"] for r in rr], [r[name + "_high"] - r[name] for r in rr]]
                ax.errorbar(xs, ys, yerr=yerr, fmt=mk, ms=3, lw=0.6,
                            label=f"{'fault-line ratio' if name == 'ratio' else 'load-zone sidebands'}")
            ax.axhline(0, color="k", lw=0.6)
            for y in (-1, 1):
                ax.axhline(y, color="r", lw=0.6, ls=":")
            ax.set_title(f"{d}-race defect, tables' law", fontsize=9)
            ax.set_xlabel("temperature (K)")
            ax.legend(fontsize=7)
        axs[0].set_ylabel("estimate - simulated spin (rpm), 90 % interval")
        fig.suptitle(f"creep on simulated {a.duration_s:g} s records, {a.seeds} noise seeds, {a.snr_dB:g} dB SNR (red: +-1 rpm)",
                     fontsize=9)
        fig.savefig(a.creep_figure, dpi=120)
    if a.figure:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(8, 3.6), layout="constrained")
        axs = fig.subplots(1, 2, sharey=True)
        for ax, c_s, title in zip(axs, ("tables", "rolling"), (f"tables' law (c_s = {C['tables']:.4g})",
                                                               "rolling law (c_s = 1)")):
            for d, mk in (("outer", "o"), ("inner", "s")):
                tt = [t for t in therm if t["c_s"] == c_s and t["defect"] == d and not t.get("refused")]
                if not tt:
                    continue
                off = -6 if d == "outer" else 6
                xs = np.array([t["T"] + off + 0.6 * (t["seed"] - a.seeds / 2) for t in tt])
                ys = np.array([t["est"] for t in tt])
                ax.errorbar(xs, ys, yerr=[ys - [t["low"] for t in tt], [t["high"] for t in tt] - ys], fmt=mk,
                            ms=3, lw=0.6, label=f"{d} defect")
            ax.plot([150, 650], [150, 650], "k-", lw=0.6)
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("true temperature (K)")
        axs[0].set_ylabel("estimated temperature, 90 % interval (K)")
        axs[0].legend(fontsize=7)
        fig.suptitle(f"thermometry on simulated {a.duration_s:g} s records ({a.seeds} noise seeds, law fitted at 100/300/500 K)",
                     fontsize=9)
        fig.savefig(a.figure, dpi=120)


if __name__ == "__main__":
    main()
