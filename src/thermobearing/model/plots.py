"""Figures of simulation results (matplotlib).

Figures are built as :class:`matplotlib.figure.Figure` objects, without pyplot: no backend is
chosen or changed (a notebook keeps its own), no screen is needed, and nothing accumulates in
pyplot's figure registry over a sweep.
"""
from __future__ import annotations

import numpy as np

from thermobearing.io.outputs import check_figure, save_figure


def plot_run(ds, path=None, overwrite: bool = False):
    """Four stacked panels over time: z-velocity of both rings (mm/s), omega_o (rpm), pedestal acceleration.

    The settling interval is shaded.

    Parameters
    ----------
    ds : xarray.Dataset
        A simulation (:func:`thermobearing.model.simulate.simulate`).
    path : str or Path, optional
        Also write the figure there (PNG, PDF, SVG ... by suffix), atomically.
    overwrite : bool
        Replace an existing ``path``; otherwise an existing file raises
        :class:`~thermobearing.errors.OutputExistsError`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    if path is not None:
        check_figure(path, overwrite)  # before the work, so that a refused name costs nothing
    t = ds["time"].values
    settle = float(ds.attrs.get("param.numerics.settle_time_s", 0.0))
    fig = Figure(figsize=(9, 9), layout="constrained")
    axes = fig.subplots(4, 1, sharex=True)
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
    if path is not None:
        save_figure(fig, path, overwrite)
    return fig
