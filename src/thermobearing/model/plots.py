"""Figures of simulation results (matplotlib, Agg backend; files only, no screen needed)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from thermobearing.io.outputs import atomic_path, figure_format  # noqa: E402


def plot_run(ds, path, overwrite: bool = False):
    """Four stacked panels over time: z-velocity of both rings (mm/s), omega_o (rpm), pedestal acceleration.

    The settling interval is shaded. Written atomically to ``path`` (PNG).
    """
    t = ds["time"].values
    settle = float(ds.attrs.get("param.numerics.settle_time_s", 0.0))
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True, constrained_layout=True)
    panels = [
        (ds["vz_inner"].values * 1e3, "inner ring $\\dot z_i$ (mm/s)"),
        (ds["vz_outer"].values * 1e3, "outer ring $\\dot z_o$ (mm/s)"),
        (ds["omega_o"].values * 60 / (2 * np.pi), "outer-ring spin $\\omega_o$ (rpm)"),
        (ds["pedestal_acceleration"].values, "pedestal acceleration (m/s$^2$)"),
    ]
    for ax, (y, label) in zip(axes, panels):
        ax.plot(t, y, lw=0.6)
        ax.set_ylabel(label)
        ax.axvspan(t[0], settle, color="0.9", zorder=0)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    title = (f"{ds.attrs.get('param.defect.location', '?')} defect, "
             f"T = {ds.attrs.get('param.operating.temperature_K', float('nan')):g} K, "
             f"{ds.attrs.get('param.operating.speed_rpm', float('nan')):g} rpm, "
             f"spin mode {ds.attrs.get('param.model.spin_mode', '?')}, "
             f"mean $\\omega_o$ = {ds.attrs.get('mean_omega_o_rpm', float('nan')):.2f} rpm")
    axes[0].set_title(title, fontsize=10)
    with atomic_path(path, overwrite) as tmp:
        fig.savefig(tmp, dpi=110, format=figure_format(path))
    plt.close(fig)
    return path
