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
