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


def plot_frequencies(f, n_harmonics: int = 5, path=None, overwrite: bool = False):
    """The characteristic frequencies of a :class:`~thermobearing.model.kinematics.DefectFrequencies`
    and their first ``n_harmonics`` harmonics as lines on a frequency axis, one row per family,
    where a squared envelope spectrum shows them; also written to ``path`` if given. Returns the
    matplotlib Figure."""
    from matplotlib.figure import Figure

    if path is not None:
        check_figure(path, overwrite)
    fig = Figure(figsize=(9, 3.2), layout="constrained")
    ax = fig.add_subplot()
    rows = [("shaft", abs(f.shaft_Hz)), ("FTF (cage)", abs(f.ftf_Hz)), ("BPFO", f.bpfo_Hz),
            ("BPFI", f.bpfi_Hz), ("BSF", f.bsf_Hz), ("BDF = 2 BSF", f.bdf_Hz)]
    for row, (name, f0) in enumerate(rows):
        k = np.arange(1, n_harmonics + 1)
        ax.vlines(k * f0, row - 0.35, row + 0.35, color=f"C{row}", lw=1.5)
        ax.text(f0, row - 0.4, f" {f0:.3f} Hz", fontsize=7, va="bottom")
    ax.set_yticks(range(len(rows)), [n for n, _ in rows], fontsize=8)
    ax.set_ylim(len(rows) - 0.5, -0.7)
    ax.set_xlim(0, None)
    ax.set_xlabel("frequency (Hz)")
    ax.set_title(f"defect frequencies, shaft {60 * f.shaft_Hz:.1f} rpm, outer ring {60 * f.outer_Hz:.2f} rpm "
                 f"(1x-{n_harmonics}x)", fontsize=9)
    if path is not None:
        save_figure(fig, path, overwrite)
    return fig
