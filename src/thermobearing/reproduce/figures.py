"""Figures of the reproduction: Figures 6-9 equivalents (dB spectra with kinematic cursors),
waterfalls, spin, clearance and defect frequency against temperature. Every figure names its
spin law."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from thermobearing.analysis.spectra import amplitude_spectrum, response_variable  # noqa: E402
from thermobearing.io.outputs import atomic_path  # noqa: E402
from thermobearing.model.params import with_overrides  # noqa: E402
from thermobearing.model.thermal import fit_clearance_for  # noqa: E402

FIG_DPI = 100
#: Run sets that get the per-temperature figures (time traces, spectra, waterfall); the others
#: appear in the summary figures.
DETAILED = ("dynamic", "prescribed/tables")
#: dB reference of the velocity spectra: 1 um/s.
DB_REF_MM_S = 1e-3


def _save(fig, path):
    # The caller has checked the folder for an earlier reproduction; replace atomically.
    with atomic_path(path, overwrite=True) as tmp:
        fig.savefig(tmp, dpi=FIG_DPI, format="png")
    plt.close(fig)
    return path


def _label(run):
    return run.get("label", run["spin_mode"])


def _law_text(run):
    law = run.get("spin_law")
    return "dynamic spin (eq 22, nothing imposed)" if law is None else \
        f"spin imposed: {law} law, c_s = {run['spin_coefficient']:.3g}"


def _file_tag(run):
    return _label(run).replace("/", "-")


def _runs(res, run, defect):
    from thermobearing.reproduce.run import point

    temps = run[defect]["temperature_K"]
    dur = _duration(res)
    return [(t, res.dataset(point(run["spin_mode"], run.get("spin_law"), defect, t, run.get("phases_deg", [0.0])[0],
                                  dur))) for t in temps]


def _duration(res):
    cols = res.features.columns
    if "duration_s" in cols:
        return float(res.features["duration_s"].iloc[0])
    return None


def _db(a):
    return 20 * np.log10(np.maximum(a, 1e-12) / DB_REF_MM_S)


def _cursors(ax, f_defect, fr=40.0, label=True):
    for k in (1, 2, 3, 4):
        ax.axvline(k * fr, color="0.55", lw=0.7, ls=":", label="k·f_r" if (label and k == 1) else None)
    for h in (1, 2):
        ax.axvline(h * f_defect, color="C3", lw=0.9, ls="--",
                   label="kinematic defect line and 2×" if (label and h == 1) else None)


def write_figures(res, tables, out, base):
    """Write every reproduction figure into ``out``; returns the paths."""
    files = []
    for run in tables["runs"]:
        if _label(run) not in DETAILED:
            continue
        tag = _file_tag(run)
        for defect, fig_t, fig_s in (("inner", 6, 7), ("outer", 8, 9)):
            runs = _runs(res, run, defect)
            var = response_variable(defect)
            fig, axes = plt.subplots(len(runs), 1, figsize=(8, 1.6 * len(runs) + 0.8), sharex=True,
                                     constrained_layout=True)
            axes = np.atleast_1d(axes)
            for ax, (t, ds) in zip(axes, runs):
                tt = ds["time"].values
                keep = tt >= tt[-1] - 0.2
                ax.plot(tt[keep], ds[var].values[keep] * 1e3, lw=0.6)
                ax.set_ylabel(f"{t:g} K\nmm/s")
            axes[0].set_title(f"Fig. {fig_t} equivalent: {var}, {defect} defect, last 0.2 s\n{_law_text(run)}")
            axes[-1].set_xlabel("time (s)")
            files.append(_save(fig, out / f"fig{fig_t}_{defect}_time_{tag}.png"))
            fig, axes = plt.subplots(len(runs), 1, figsize=(8, 1.7 * len(runs) + 1.0), sharex=True,
                                     constrained_layout=True)
            axes = np.atleast_1d(axes)
            entry = run[defect]
            for i, (ax, (t, ds)) in enumerate(zip(axes, runs)):
                n = min(2001, ds.sizes["time"])
                f, a = amplitude_spectrum(ds[var].values * 1e3, 2500.0, n=n)
                db = _db(a[1:])  # the mean is removed: the 0 Hz bin is empty
                ax.plot(f[1:], db, lw=0.7)
                ax.set_ylim(np.percentile(db, 0.5) - 5, db.max() + 8)
                _cursors(ax, entry["kinematic_defect_frequency_Hz"][i], label=i == 0)
                fo = entry["defect_frequency_Hz"][i]
                if fo is not None:
                    ax.plot([fo], [_db(np.array([entry["amp_defect_at_Hz"][i]]))[0]], "kv", ms=5,
                            label="envelope estimate" if i == 0 else None)
                ax.set_xlim(0, 450)
                ax.set_ylabel(f"{t:g} K\ndB re 1 µm/s")
            axes[0].legend(loc="upper right", fontsize=7, ncol=3)
            axes[0].set_title(f"Fig. {fig_s} equivalent: amplitude spectrum of {var} ({defect} defect)\n{_law_text(run)}")
            axes[-1].set_xlabel("frequency (Hz)")
            files.append(_save(fig, out / f"fig{fig_s}_{defect}_spectrum_{tag}.png"))
        files.append(_waterfall(res, run, out))
    files.append(_spin(tables, out, base))
    files.append(_clearance(out, base))
    files.append(_defect_frequency(tables, out))
    return files


def _waterfall(res, run, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.5), constrained_layout=True)
    step = 30.0  # dB between temperatures
    for ax, defect in zip(axes, ("inner", "outer")):
        runs = _runs(res, run, defect)
        var = response_variable(defect)
        kin = run[defect]["kinematic_defect_frequency_Hz"]
        lo, hi = np.inf, -np.inf
        for i, (t, ds) in enumerate(runs):
            f, a = amplitude_spectrum(ds[var].values * 1e3, 2500.0, n=min(2001, ds.sizes["time"]))
            db = _db(a[1:]) + i * step
            lo, hi = min(lo, np.percentile(db, 0.5)), max(hi, db.max())
            ax.plot(f[1:], db, lw=0.6, color=plt.cm.coolwarm(i / max(1, len(runs) - 1)))
            ax.text(445, np.median(db) + 10, f"{t:g} K", ha="right", va="bottom", fontsize=8)
            k = int(round(kin[i] / (f[1] - f[0])))
            ax.plot([kin[i]] * 2, [db[k - 1] - 12, db[k - 1] + 12], "k-", lw=1.4,
                    label="kinematic defect line" if i == 0 else None)
        ax.set_ylim(lo - 5, hi + 10)
        for k in (1, 2, 3, 4):
            ax.axvline(40.0 * k, color="0.6", lw=0.6, ls=":", label="k·f_r" if k == 1 else None)
        ax.set_xlim(0, 450)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"dB re 1 µm/s, +{step:g} dB per temperature")
        ax.set_title(f"{defect} defect")
        ax.legend(loc="upper left", fontsize=8)
    fig.suptitle(f"Waterfall of the ring-velocity spectra; {_law_text(run)}")
    return _save(fig, out / f"waterfall_{_file_tag(run)}.png")


def _spin(tables, out, base):
    from thermobearing.model.spin import LAW_NAMES, outer_spin_rpm

    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    t = np.linspace(100, 600, 51)
    rpm = base.operating.speed_rpm
    for law, ls in zip(LAW_NAMES, ("-", "--", "-.", ":")):
        ax.plot(t, outer_spin_rpm(law, rpm, t), "k", ls=ls, lw=1, label=f"{law} law")
    lo, hi = tables["spin_laws"]["laws"]["experiment"]["interval"]
    roll = outer_spin_rpm("rolling", rpm, t)
    ax.fill_between(t, lo * roll, hi * roll, color="0.85", label="experiment law, 95 % interval of c_s")
    for run in tables["runs"]:
        if run["spin_mode"] != "dynamic":
            continue
        for defect, mk in (("inner", "o"), ("outer", "s")):
            e = run[defect]
            sd = [0.0 if v is None else v for v in (e.get("omega_o_rpm_sd") or [None] * len(e["temperature_K"]))]
            ax.errorbar(e["temperature_K"], e["omega_o_rpm"], yerr=sd, fmt=mk, capsize=3,
                        label=f"dynamic model, {defect} defect (± sd over phases)")
    ax.set_xlabel("temperature (K)")
    ax.set_ylabel("mean outer-ring spin $\\omega_o$ (rpm)")
    ax.set_title("Outer-ring spin: the named laws (imposed in prescribed mode) and the dynamic model", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, out / "omega_o_vs_T.png")


def _clearance(out, base):
    t = np.linspace(100, 600, 51)
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    for formula in ("paper", "linear"):
        p = with_overrides(base, clearance_formula=formula)
        ax.plot(t, fit_clearance_for(p, t) * 1e6, label=f"eq 2, {formula}")
    ax.set_xlabel("temperature (K)")
    ax.set_ylabel("diametral fit clearance $\\delta_0'$ (µm)")
    ax.set_title("Fit clearance of the Si3N4 ring in the steel pedestal (no spin law involved)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend()
    return _save(fig, out / "fit_clearance_vs_T.png")


def _defect_frequency(tables, out):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    paper = tables["paper"]
    markers = ("o", "s", "D", "^", "v", "P")
    for ax, defect in zip(axes, ("inner", "outer")):
        for run, mk in zip(tables["runs"], markers):
            e = run[defect]
            ax.plot(e["temperature_K"], e["defect_frequency_Hz"], mk + "-", ms=4, lw=0.8, alpha=0.8,
                    label=f"ours: {_label(run)}")
        # the paper's series last and on top, hollow, so that no series of ours hides it
        ax.plot(paper[defect]["temperature_K"], paper[defect]["defect_frequency_Hz"], "k^-", mfc="none", ms=9,
                lw=1.6, zorder=10, label=f"paper (Table {3 if defect == 'inner' else 4})")
        key = "inner_exp_Hz" if defect == "inner" else "outer_exp_Hz"
        ax.plot(paper["experiment"]["temperature_K"], paper["experiment"][key], "kx", ms=8, zorder=11,
                label="paper experiment (Table 5)")
        ax.set_title(f"{defect}-race defect frequency (envelope estimate); spin law per series", fontsize=10)
        ax.set_xlabel("temperature (K)")
        ax.set_ylabel("Hz")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return _save(fig, out / "defect_frequency_vs_T.png")
