"""Figures of ``thermobearing calibrate``: the spin-law fit with its leave-one-out predictions; the
parameter search's convergence and its fit to the targets."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from thermobearing.io.outputs import atomic_path, check_figure, figure_format


def plot_law_fit(fit, p, path, overwrite=False):
    from thermobearing.diagnosis.spinlaw import run_clearance_growth_m as growth_m

    check_figure(path, overwrite)
    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.add_subplot()
    d0 = p.bearing.outer_diameter_m
    Ts = np.linspace(min(x.temperature_K for x in fit.loo) if fit.loo else 100, 600, 200)
    if fit.quantity == "frequency_Hz":
        for s, a in fit.offsets.items():
            rel = lambda T: 100 * (a * (1 + fit.spin_law.coefficient * growth_m(p, T) / d0) / a - 1)  # noqa: E731
            ax.plot(Ts, rel(Ts), label=f"{s}: fit c_s = {fit.spin_law.coefficient:.3g}")
            pts = [x for x in fit.loo if x.label == s]
            ax.errorbar([x.temperature_K for x in pts], [100 * (x.measured / a - 1) for x in pts], fmt="o",
                        label=f"{s}: measured")
            ax.errorbar([x.temperature_K + 5 for x in pts], [100 * (x.predicted / a - 1) for x in pts],
                        yerr=[[100 * (x.predicted - x.low) / a for x in pts], [100 * (x.high - x.predicted) / a for x in pts]],
                        fmt="s", mfc="none", label=f"{s}: leave-one-out prediction")
        ax.set_ylabel("defect frequency shift from zero creep (%)")
    else:
        ax.plot(Ts, [-fit.spin_law.coefficient * 0 for _ in Ts], lw=0)
        ax.errorbar([x.temperature_K for x in fit.loo], [x.measured for x in fit.loo], fmt="o", label="measured creep")
        ax.errorbar([x.temperature_K + 5 for x in fit.loo], [x.predicted for x in fit.loo],
                    yerr=[[x.predicted - x.low for x in fit.loo], [x.high - x.predicted for x in fit.loo]], fmt="s",
                    mfc="none", label="leave-one-out prediction")
        ax.set_ylabel("outer-ring speed (rpm)")
    ax.set_xlabel("temperature (K)")
    ax.set_title(f"spin law {fit.spin_law.name}: c_s = {fit.spin_law.coefficient:.3g} [{fit.low:.3g}, {fit.high:.3g}] "
                 f"({100 * fit.confidence_level:g} %)", fontsize=9)
    ax.legend(fontsize=7)
    with atomic_path(path, overwrite) as tmp:
        fig.savefig(tmp, format=figure_format(path), dpi=120)
    return fig


def plot_parameter_fit(res, path, overwrite=False):
    check_figure(path, overwrite)
    fig = Figure(figsize=(9, 3.8), layout="constrained")
    a1, a2 = fig.subplots(1, 2)
    obj = np.array([e.objective for e in res.evaluations])
    a1.semilogy(obj, ".", color="0.6", label="each candidate")
    a1.semilogy(np.minimum.accumulate(obj), "-", label="best so far")
    a1.set_xlabel("candidate (one simulation per target case)")
    a1.set_ylabel("mean squared ln(sim / target)")
    a1.legend(fontsize=7)
    a1.set_title("convergence", fontsize=9)
    keys = [k for k, v in res.best_ratios.items() if v is not None]
    r = np.array([res.best_ratios[k] for k in keys])
    a2.semilogy(r, "o")
    a2.axhline(1.0, color="k", lw=0.8)
    a2.set_xticks(range(len(keys)), [k.replace("_mm_s", "").replace("amp_", "") for k in keys], rotation=90, fontsize=5)
    a2.set_ylabel("simulated / paper amplitude")
    a2.set_title(f"best fit: typical factor {res.best_rms_factor:.3g}", fontsize=9)
    with atomic_path(path, overwrite) as tmp:
        fig.savefig(tmp, format=figure_format(path), dpi=120)
    return fig
