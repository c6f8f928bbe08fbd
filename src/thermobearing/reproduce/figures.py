"""Figures of the reproduction: Figures 6-9 equivalents, waterfall, spin, clearance, defect frequency."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from thermobearing.model.kinematics import spin_law_rpm  # noqa: E402
from thermobearing.io.outputs import atomic_path  # noqa: E402
from thermobearing.model.params import with_overrides  # noqa: E402
from thermobearing.analysis.spectra import amplitude_spectrum, response_variable  # noqa: E402
from thermobearing.model.thermal import fit_clearance_for  # noqa: E402

FIG_DPI = 100


def _save(fig, path):
    # The caller has checked the folder for an earlier reproduction; replace atomically.
    with atomic_path(path, overwrite=True) as tmp:
        fig.savefig(tmp, dpi=FIG_DPI, format="png")
    plt.close(fig)
    return path


def _runs(res, tables, mode, defect):
    temps = tables_entry(tables, mode)[defect]["temperature_K"]
    return [(t, res.dataset({"spin_mode": mode, "defect": defect, "temperature_K": t, "keep_record": True,
                             **_duration(res)})) for t in temps]


def _duration(res):
    cols = res.features.columns
    if "duration_s" in cols:
        return {"duration_s": float(res.features["duration_s"].iloc[0])}
    return {}


def tables_entry(tables, mode):
    return next(r for r in tables["runs"] if r["spin_mode"] == mode)


def write_figures(res, tables, out, base):
    """Write every reproduction figure into ``out``; returns the paths."""
    files = []
    modes = [r["spin_mode"] for r in tables["runs"]]
    for mode in modes:
        for defect, fig_t, fig_s in (("inner", 6, 7), ("outer", 8, 9)):
            runs = _runs(res, tables, mode, defect)
            var = response_variable(defect)
            fig, axes = plt.subplots(len(runs), 1, figsize=(8, 1.6 * len(runs) + 0.6), sharex=True,
                                     constrained_layout=True)
            axes = np.atleast_1d(axes)
            for ax, (t, ds) in zip(axes, runs):
                tt = ds["time"].values
                keep = tt >= tt[-1] - 0.2
                ax.plot(tt[keep], ds[var].values[keep] * 1e3, lw=0.6)
                ax.set_ylabel(f"{t:g} K\nmm/s")
            axes[0].set_title(f"Fig. {fig_t} equivalent: {var} ({defect} defect, {mode} spin), last 0.2 s")
            axes[-1].set_xlabel("time (s)")
            files.append(_save(fig, out / f"fig{fig_t}_{defect}_time_{mode}.png"))
            fig, axes = plt.subplots(len(runs), 1, figsize=(8, 1.6 * len(runs) + 0.6), sharex=True,
                                     constrained_layout=True)
            axes = np.atleast_1d(axes)
            entry = tables_entry(tables, mode)[defect]
            for i, (ax, (t, ds)) in enumerate(zip(axes, runs)):
                n = min(2001, ds.sizes["time"])
                f, a = amplitude_spectrum(ds[var].values * 1e3, 2500.0, n=n)
                ax.plot(f, a, lw=0.7)
                ax.axvline(entry["kinematic_defect_frequency_Hz"][i], color="C3", ls="--", lw=0.8)
                ax.set_xlim(0, 400)
                ax.set_ylabel(f"{t:g} K\nmm/s")
            axes[0].set_title(f"Fig. {fig_s} equivalent: spectrum of {var} ({mode} spin); dashed: kinematic f_"
                              f"{'I' if defect == 'inner' else 'O'}")
            axes[-1].set_xlabel("frequency (Hz)")
            files.append(_save(fig, out / f"fig{fig_s}_{defect}_spectrum_{mode}.png"))
        files.append(_waterfall(res, tables, mode, out, base))
    files.append(_spin(tables, out, base))
    files.append(_clearance(out, base))
    files.append(_defect_frequency(tables, out))
    return files


def _waterfall(res, tables, mode, out, base):
    fig, axes = plt.subplots(1, 2, figsize=(11, 5), constrained_layout=True)
    for ax, defect in zip(axes, ("inner", "outer")):
        runs = _runs(res, tables, mode, defect)
        var = response_variable(defect)
        spectra = []
        for t, ds in runs:
            f, a = amplitude_spectrum(ds[var].values * 1e3, 2500.0, n=min(2001, ds.sizes["time"]))
            spectra.append(a)
        step = max(np.percentile(np.concatenate(spectra), 99.5), 1e-9)
        for i, ((t, _), a) in enumerate(zip(runs, spectra)):
            ax.plot(f, a + i * step, lw=0.7, color=plt.cm.coolwarm(i / max(1, len(runs) - 1)))
            ax.text(395, i * step, f"{t:g} K", ha="right", va="bottom", fontsize=8)
        kin = np.array(tables_entry(tables, mode)[defect]["kinematic_defect_frequency_Hz"])
        ax.plot(kin, np.arange(len(runs)) * step, "k--", lw=1, label="kinematic defect frequency")
        for k in (1, 2, 3, 4):
            ax.axvline(40.0 * k, color="0.6", lw=0.6, ls=":")
        ax.set_xlim(0, 400)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("amplitude (mm/s), offset per temperature")
        ax.set_title(f"{defect} defect ({mode} spin)")
        ax.legend(loc="upper left", fontsize=8)
    return _save(fig, out / f"waterfall_{mode}.png")


def _spin(tables, out, base):
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    t = np.linspace(100, 600, 51)
    ax.plot(t, spin_law_rpm(base, t), "k-", lw=1, label="prescribed law (docs/model.rst §10)")
    for run in tables["runs"]:
        for defect, mk in (("inner", "o"), ("outer", "s")):
            e = run[defect]
            ax.plot(e["temperature_K"], e["omega_o_rpm"], mk, label=f"{run['spin_mode']}, {defect} defect")
    ax.set_xlabel("temperature (K)")
    ax.set_ylabel("mean outer-ring spin $\\omega_o$ (rpm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, out / "omega_o_vs_T.png")


def _clearance(out, base):
    t = np.linspace(100, 600, 51)
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    for formula in ("paper", "linear"):
        p = with_overrides(base, clearance_formula=formula)
        ax.plot(t, fit_clearance_for(p, t) * 1e6, label=f"eq 2, {formula}")
    ax.set_xlabel("temperature (K)")
    ax.set_ylabel("diametral fit clearance $\\delta_0'$ (µm)")
    ax.grid(alpha=0.3)
    ax.legend()
    return _save(fig, out / "fit_clearance_vs_T.png")


def _defect_frequency(tables, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    paper = tables["paper"]
    for ax, defect in zip(axes, ("inner", "outer")):
        ax.plot(paper[defect]["temperature_K"], paper[defect]["defect_frequency_Hz"], "k^-", label="paper (Table "
                f"{3 if defect == 'inner' else 4})")
        for run in tables["runs"]:
            e = run[defect]
            ax.plot(e["temperature_K"], e["defect_frequency_Hz"], "o-", label=f"ours, {run['spin_mode']} spin")
        key = "inner_exp_Hz" if defect == "inner" else "outer_exp_Hz"
        ax.plot(paper["experiment"]["temperature_K"], paper["experiment"][key], "kx", label="paper experiment")
        ax.set_title(f"{defect}-race defect frequency")
        ax.set_xlabel("temperature (K)")
        ax.set_ylabel("Hz")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return _save(fig, out / "defect_frequency_vs_T.png")

