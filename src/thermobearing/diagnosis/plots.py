"""Figure of a :class:`~thermobearing.diagnosis.verdict.Diagnosis` (matplotlib, Agg backend).

Top: the squared envelope spectrum of the method that carried the verdict (the ``cpw`` one when
there is none), with its running-median floor, cursors at the kinematic fault frequencies and their
harmonics, and markers on the significant lines found. Bottom: the fast kurtogram (excess
kurtosis) with the chosen band (red), the bands the selection excludes (hatched) and, when it
was excluded, the map's own maximum (dashed), and why (docs/diagnosis.rst §2, steps 3-5).
"""
from __future__ import annotations

import textwrap

import numpy as np

from thermobearing.io.outputs import check_figure, save_figure

COLOURS = {"outer": "tab:blue", "inner": "tab:red", "ball": "tab:green"}


def plot_diagnosis(d, path=None, *, overwrite: bool = False):
    """The diagnosis figure; also written to ``path`` (PNG, PDF, SVG by suffix) if given.

    Parameters
    ----------
    d : Diagnosis
        Result of :func:`thermobearing.diagnosis.verdict.diagnose`.
    path : str or Path, optional
        Output file, written atomically.
    overwrite : bool
        Replace an existing ``path``; otherwise an existing file raises
        :class:`~thermobearing.errors.OutputExistsError`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    if path is not None:
        check_figure(path, overwrite)
    m = d.methods[d.method or "cpw"]
    fig = Figure(figsize=(11, 8))
    ax1, ax2 = fig.subplots(2, 1, gridspec_kw={"height_ratios": [1.2, 1]})
    ax1.plot(m.f_Hz, m.ses, lw=0.6, color="k", label=f"SES ({m.method}, band "
             f"{m.band_Hz[0]:.0f}-{m.band_Hz[1]:.0f} Hz)")
    ax1.plot(m.f_Hz, m.floor, lw=0.8, color="0.6", label="running-median floor")
    fq = d.frequencies
    for fault, key in (("outer", "bpfo"), ("inner", "bpfi"), ("ball", "bdf")):
        f0 = fq[f"{key}_Hz"]
        for h in range(1, d.settings.n_harmonics + 1):
            ax1.axvline(h * f0, color=COLOURS[fault], lw=0.8, ls="--", alpha=0.6,
                        label=f"{fault}: {key.upper()} = {f0:.2f} Hz and harmonics" if h == 1 else None)
        ev = m.evidence[fault]
        found = [ln for ln in ev.lines if ln.significant]
        if found:
            fi = np.array([ln.found_Hz for ln in found])
            ax1.plot(fi, np.interp(fi, m.f_Hz, m.ses), "o", mfc="none", color=COLOURS[fault], ms=7)
    # The cage comb (ball evidence through the load-zone modulation, docs/diagnosis.rst §5).
    ftf = abs(fq["ftf_Hz"])
    for h in range(1, d.settings.cage_harmonics + 1):
        ax1.axvline(h * ftf, color="tab:purple", lw=0.8, ls=":", alpha=0.7,
                    label=f"cage: FTF = {ftf:.2f} Hz and harmonics" if h == 1 else None)
    if m.cage is not None:
        fi = np.array([ln.found_Hz for ln in m.cage.lines if ln.significant])
        if fi.size:
            ax1.plot(fi, np.interp(fi, m.f_Hz, m.ses), "s", mfc="none", color="tab:purple", ms=7)
    ax1.set_xlim(0, m.f_Hz[-1])
    ax1.set_yscale("log")
    pos = m.ses[1:][m.ses[1:] > 0]
    if pos.size:
        ax1.set_ylim(np.percentile(pos, 0.5) / 2, pos.max() * 3)
    ax1.set_xlabel("frequency (Hz)")
    ax1.set_ylabel("squared-envelope amplitude\n(signal at unit peak)")
    strengths = ", ".join(f"{k} {v['strength']:.1f}{'*' if v['significant'] else ''}"
                          for k, v in d.significance.items())
    ax1.set_title(f"verdict: {d.verdict} (level {d.level}{', suspect ' + d.suspect if d.suspect else ''})  |  "
                  + "scores " + ", ".join(f"{k} {v:.0f}" for k, v in d.scores.items())
                  + f"  |  strength -log10 p ({'*' if strengths else ''}significant) {strengths}", fontsize=9)
    ax1.legend(fontsize=7, loc="upper right")
    kg = d.kurtogram
    nb_max = kg.kurtosis.shape[1]
    img = np.full(kg.kurtosis.shape, np.nan)
    for r, nb in enumerate(kg.n_bands):
        img[r] = kg.kurtosis[r, (np.arange(nb_max) * nb) // nb_max]
    im = ax2.imshow(img, aspect="auto", origin="upper", cmap="viridis",
                    extent=(0, kg.fs_Hz / 2, len(kg.levels) - 0.5, -0.5), interpolation="nearest")
    ax2.set_yticks(range(len(kg.levels)), [f"{lv:.1f}" for lv in kg.levels], fontsize=7)
    row = int(np.argmin(np.abs(kg.levels - kg.level)))
    lo, hi = kg.band_Hz
    # The bands the selection may not choose (docs/diagnosis.rst §2 step 3) are greyed out, so a
    # brighter cell outside the red box is seen to be excluded, and the box is explained.
    f_lo, f_hi, _ = kg.limits_Hz
    shade = dict(color="w", alpha=0.35, lw=0, hatch="//")
    if f_lo > 0:
        ax2.axvspan(0, f_lo, **shade, label=f"not chosen: below {f_lo:.0f} Hz")
    if f_hi < kg.fs_Hz / 2:
        ax2.axvspan(f_hi, kg.fs_Hz / 2, **{**shade, "hatch": "\\\\"}, label=f"not chosen: above {f_hi:.0f} Hz")
    ax2.add_patch(Rectangle((lo, row - 0.5), hi - lo, 1.0, fill=False, ec="r", lw=2,
                                               label="chosen band"))
    gc, gb, gl, gk = kg.global_max
    if np.isfinite(gk) and (abs(gc - kg.centre_Hz) > 1e-9 or abs(gb - kg.bandwidth_Hz) > 1e-9):
        grow = int(np.argmin(np.abs(kg.levels - gl)))
        ax2.add_patch(Rectangle((gc - gb / 2, grow - 0.5), gb, 1.0, fill=False, ec="w",
                                                   lw=1.5, ls="--", label=f"map maximum (K = {gk:.3g}), excluded"))
    ax2.legend(fontsize=7, loc="lower right")
    ax2.set_xlabel("frequency (Hz)")
    ax2.set_ylabel("level")
    ax2.set_title("\n".join(textwrap.wrap(f"fast kurtogram (excess kurtosis); band {lo:.0f}-{hi:.0f} Hz, level "
                                           f"{kg.level:.1f}: {kg.why}", 115)), fontsize=8)
    fig.colorbar(im, ax=ax2, label="excess kurtosis" if kg.excess else "kurtosis")
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path, overwrite)
    return fig


def plot_law_fit(fit, p, path=None, overwrite=False):
    """The spin-law figure of ``thermobearing calibrate``: the fitted law against temperature (the
    clearance growth of ``p``'s materials), the points and their leave-one-out predictions; also
    written to ``path`` if given. Returns the matplotlib Figure."""
    from matplotlib.figure import Figure

    from thermobearing.diagnosis.spinlaw import run_clearance_growth_m as growth_m

    if path is not None:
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
    if path is not None:
        save_figure(fig, path, overwrite, dpi=120)
    return fig


def plot_creep(res, path=None, *, overwrite: bool = False):
    """The creep estimates of a :class:`~thermobearing.diagnosis.creep_result.CreepResult`: each one's
    value, its interval (the statistical part darker, the systematic bound added to each side
    lighter), zero and the +-``tolerance_rpm`` band that means ``not creeping``; also written to
    ``path`` if given. Returns the matplotlib Figure."""
    from matplotlib.figure import Figure

    if path is not None:
        check_figure(path, overwrite)
    fig = Figure(figsize=(7.5, 3.4), layout="constrained")
    ax = fig.add_subplot()
    ests = [("fault-line ratio", res.ratio), ("load-zone sidebands", res.sidebands), ("combined", res.combined)]
    ax.axvspan(-res.tolerance_rpm, res.tolerance_rpm, color="0.9", label=f"not creeping: +-{res.tolerance_rpm:g} rpm")
    ax.axvline(0.0, color="k", lw=0.8)
    for row, (name, e) in enumerate(ests):
        if not e.available or e.outer_rpm is None:
            reason = textwrap.shorten(f"{e.verdict} ({e.reason})", 90)
            ax.text(0.02, row, reason, va="center", fontsize=7, color="0.4", transform=ax.get_yaxis_transform())
            continue
        b = e.bound_rpm or 0.0
        ax.plot([e.low_rpm, e.high_rpm], [row, row], color="C0", lw=5, alpha=0.35 if b else 0.8,
                label="interval (with the systematic bound)" if row == 0 else None)
        if b:
            ax.plot([e.low_rpm + b, e.high_rpm - b], [row, row], color="C0", lw=5,
                    label="statistical part" if row == 0 else None)
        ax.plot([e.outer_rpm], [row], "o", color="k")
        ax.annotate(f"{e.outer_rpm:.3f} rpm: {e.verdict}", (e.outer_rpm, row), xytext=(0, 8),
                    textcoords="offset points", ha="center", fontsize=7)
    ax.set_yticks(range(len(ests)), [n for n, _ in ests], fontsize=8)
    ax.set_ylim(len(ests) - 0.4, -0.6)
    ax.set_xlabel("outer-ring speed (rpm, negative: backward)")
    ax.set_title(f"outer-ring creep: {res.verdict} ({100 * res.confidence_level:g} % intervals; {res.defect}-race "
                 f"series at {res.fault_Hz:.4f} Hz; shaft {res.speed_rpm:.2f} rpm)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    if path is not None:
        save_figure(fig, path, overwrite)
    return fig


def plot_thermometry(t, path=None, *, overwrite: bool = False):
    """A :class:`~thermobearing.diagnosis.thermometry.Thermometry`: the temperature and the fit-clearance
    growth with their intervals, and the reference temperature T_0 below which no law creeps; also
    written to ``path`` if given. Returns the matplotlib Figure."""
    from matplotlib.figure import Figure

    if path is not None:
        check_figure(path, overwrite)
    fig = Figure(figsize=(7.5, 3.2), layout="constrained")
    a1, a2 = fig.subplots(1, 2)
    a1.axvline(t.reference_temperature_K, color="0.5", ls="--", lw=0.8,
               label=f"T_0 = {t.reference_temperature_K:g} K (no creep below)")
    a1.plot([t.low_K, t.high_K], [0, 0], color="C3", lw=6, alpha=0.6, label=f"{100 * t.confidence_level:g} % interval")
    a1.plot([t.temperature_K], [0], "o", color="k")
    a1.set_xlabel("bearing temperature (K)")
    a1.set_yticks([])
    a1.set_title(f"T = {t.temperature_K:.1f} K [{t.low_K:.1f}, {t.high_K:.1f}]", fontsize=9)
    a1.legend(fontsize=7, loc="upper left")
    a2.plot([t.growth_low_um, t.growth_high_um], [0, 0], color="C0", lw=6, alpha=0.6)
    a2.plot([t.growth_um], [0], "o", color="k")
    a2.set_xlabel("fit-clearance growth (um)")
    a2.set_yticks([])
    a2.set_title(f"from a creep of {t.outer_rpm:.3f} rpm, law {t.spin_law.get('name')!r}", fontsize=9)
    fig.suptitle("\n".join(textwrap.wrap(f"{t.materials}: {t.note}", 110)), fontsize=7)
    if path is not None:
        save_figure(fig, path, overwrite)
    return fig
