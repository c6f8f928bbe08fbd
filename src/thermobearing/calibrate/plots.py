"""Figures of ``thermobearing calibrate``: the spin-law fit with its leave-one-out predictions; the
parameter search's convergence and its fit to the targets."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from thermobearing.diagnosis.plots import plot_law_fit  # noqa: F401  (public here: the spin-law figure)
from thermobearing.io.outputs import atomic_path, check_figure, figure_format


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
