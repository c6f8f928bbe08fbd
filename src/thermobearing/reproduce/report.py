"""``report.md`` of the reproduction: the summary first, then the paper's Tables 3-5 beside ours."""
from __future__ import annotations

import math

from thermobearing.io.outputs import atomic_path
from thermobearing.reproduce.paper import PAPER, TEMPERATURES_K, acceptance
from thermobearing.reproduce.summary import fmt as _fmt
from thermobearing.reproduce.summary import count_words, spin_law_section, summary, yes_no


def _pm(v, sd, nd=3):
    return _fmt(v, nd) if sd is None else f"{_fmt(v, nd)} ± {_fmt(sd, nd)}"


def _table(run, defect, bin_hz, shaft_hz):
    e = run[defect]
    p = PAPER[defect]
    keys = ["amp_1x_mm_s", "amp_2x_mm_s"] + (["amp_3x_mm_s", "amp_4x_mm_s"] if defect == "outer" else [])
    head = ("| T (K) | f paper (Hz) | f ours, envelope (Hz) | Δ bins | amp at f ours (mm/s) | raw peak f (Hz) | "
            "Δ bins | raw peak amp (mm/s) | paper defect amp (mm/s) | ω_o (rpm) | "
            + " | ".join(f"{k.split('_')[1]} paper / ours (mm/s)" for k in keys) + " | mean Q_p (N) |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    sd = {k: e.get(k + "_sd") or [None] * len(e["temperature_K"]) for k in
          keys + ["omega_o_rpm", "amp_defect_at_Hz", "amp_defect_mm_s"]}
    for i, t in enumerate(e["temperature_K"]):
        j = TEMPERATURES_K.index(t)
        fp, fo, fr = p["defect_frequency_Hz"][j], e["defect_frequency_Hz"][i], e["defect_frequency_raw_Hz"][i]
        nb = "–" if fo is None else f"{round((fo - fp) / bin_hz):+d}"
        nbr = "–" if fr is None else f"{round((fr - fp) / bin_hz):+d}"
        # The paper's search band (-2 %...+6 %) holds a shaft harmonic (3 f_r near BPFO, 5 f_r near
        # BPFI at 2400 rpm): in its bin the raw peak cannot tell the defect's line from the shaft's; say so.
        k_r = None if fr is None else round(fr / shaft_hz)
        on_shaft = fr is not None and abs(fr - k_r * shaft_hz) < 0.5 * bin_hz
        amps = " | ".join(f"{p[k][j]:.2f} / {_pm(e[k][i], sd[k][i])}" for k in keys)
        lines.append(f"| {t:g} | {fp:.2f} | {_fmt(fo)} | {nb} | {_pm(e['amp_defect_at_Hz'][i], sd['amp_defect_at_Hz'][i])} "
                     f"| {_fmt(fr)}{f' ({k_r}×f_r)' if on_shaft else ''} | {nbr} | {_pm(e['amp_defect_mm_s'][i], sd['amp_defect_mm_s'][i])} | "
                     f"{p['amp_defect_mm_s'][j]:.2f} | {_pm(e['omega_o_rpm'][i], sd['omega_o_rpm'][i], 2)} | {amps} | "
                     f"{_fmt((e.get('mean_pedestal_force_N') or [None] * (i + 1))[i], 0)} |")
    return "\n".join(lines)


def _study(study, variants):
    """Table of the amplitude study, with the range of ours/paper of each variant.

    No single scale factor is quoted: the ratios of one variant span orders of magnitude, so a
    mean ratio would describe none of them.
    """
    if study is None or not len(study):
        return "Not run (`--no-amplitude-study`)."
    lines = ["| variant | defect | 1× 100 K | 1× 600 K | defect 100 K | defect 600 K | paper 1× 100 / 600 K | "
             "paper defect 100 / 600 K | ours / paper, range |", "|---|---|---|---|---|---|---|---|---|"]
    cols = sorted({k for over in variants.values() for k in over} & set(study.columns))
    for name, over in variants.items():
        for defect in ("inner", "outer"):
            sel = study[study["defect"] == defect]
            for c in cols:
                sel = sel[sel[c] == over[c]] if c in over else sel[sel[c].isna()]
            row = {float(r["temperature_K"]): r for _, r in sel.iterrows()}
            if 100.0 not in row or 600.0 not in row:
                continue
            p1, pd = PAPER[defect]["amp_1x_mm_s"], PAPER[defect]["amp_defect_mm_s"]
            key = "amp_at_envelope_defect_mm_s" if "amp_at_envelope_defect_mm_s" in study.columns else "amp_defect_mm_s"
            ours = [row[100.0]["amp_1x_mm_s"], row[600.0]["amp_1x_mm_s"], row[100.0][key], row[600.0][key]]
            ratios = [o / q for o, q in zip(ours, [p1[0], p1[-1], pd[0], pd[-1]])
                      if o is not None and not (isinstance(o, float) and math.isnan(o))]
            rng = f"{min(ratios):.2g}–{max(ratios):.2g}" if ratios else "–"
            lines.append(f"| {name} | {defect} | " + " | ".join(_fmt(o, 3) for o in ours) +
                         f" | {p1[0]:.2f} / {p1[-1]:.2f} | {pd[0]:.2f} / {pd[-1]:.2f} | {rng} |")
    return "\n".join(lines)


def _run_section(run, acc, bin_hz, shaft_hz):
    label = run.get("label", run["spin_mode"])
    law = run.get("spin_law")
    head = (f"## Run set `{label}`: " + ("the dynamic model (eq 22), nothing imposed" if law is None else
            f"spin imposed by the `{law}` law, c_s = {run['spin_coefficient']:.4g}"))
    md = [head, ""]
    for defect, tab in (("inner", 3), ("outer", 4)):
        e = run[defect]
        t0, t1 = e["temperature_K"][0], e["temperature_K"][-1]
        rise_ok, rise = acc[f"{label}.{defect}.rise_percent"]
        counts = acc[f"{label}.{defect}.counts"][1]
        pf = PAPER[defect]["defect_frequency_Hz"]
        paper_rise = 100 * (pf[TEMPERATURES_K.index(t1)] / pf[TEMPERATURES_K.index(t0)] - 1)
        band = "" if rise_ok is None else f"; within docs/model.rst §12's band: {yes_no(rise_ok)}"
        md += [f"### Table {tab}: {defect}-race defect ({'ż_i' if defect == 'inner' else 'ż_o'})", "",
               _table(run, defect, bin_hz, shaft_hz), "",
               f"{t0:g} → {t1:g} K rise of the envelope estimate: **{rise:.2f} %** (paper: {paper_rise:.2f} %{band}). "
               f"Envelope estimate: {count_words(counts['envelope'])} bins; raw-FFT peak (the paper's method): "
               f"{count_words(counts['raw'])}. Non-decreasing in T: "
               f"{yes_no(acc[f'{label}.{defect}.non_decreasing'][0])}. "
               f"1×–4× peaks at bins 32/64/96/128 at every T: {yes_no(acc[f'{label}.{defect}.lines_at_32k'][0])}. "
               f"Amplitude trend as the paper's (steps up of 1× and of the defect line): "
               f"{yes_no(acc[f'{label}.{defect}.amplitude_trend'][0], 'not assessed (under three temperatures)')}.",
               ""]
    ex = PAPER["experiment"]
    md += ["### Table 5: simulation vs experiment (Hz)", "",
           "| T (K) | inner paper sim | inner exp | inner ours | outer paper sim | outer exp | outer ours |",
           "|---|---|---|---|---|---|---|"]
    for i, t in enumerate(ex["temperature_K"]):
        if t not in run["inner"]["temperature_K"]:
            continue
        k = run["inner"]["temperature_K"].index(t)
        md.append(f"| {t:g} | {ex['inner_sim_Hz'][i]:.2f} | {ex['inner_exp_Hz'][i]:.2f} | "
                  f"{_fmt(run['inner']['defect_frequency_Hz'][k])} | {ex['outer_sim_Hz'][i]:.2f} | "
                  f"{ex['outer_exp_Hz'][i]:.2f} | {_fmt(run['outer']['defect_frequency_Hz'][k])} |")
    md.append("")
    return md


def write_report(tables, study, variants, out, wall_s, figures):
    """Write ``out/report.md``; every number in it comes from ``tables`` (this very run)."""
    bin_hz = tables["bin_Hz"]
    acc = acceptance(tables)
    n_ph = len(tables["runs"][0].get("phases_deg", [0.0]))
    md = ["# Reproduction of Shock and Vibration 2021, 6650798: defect frequencies vs temperature", ""]
    md += summary(tables, acc)
    md += ["## How the numbers are made", "",
           f"Generated by `thermobearing reproduce` in {wall_s:.1f} s. Each case (defect × temperature × run set) "
           f"is run at {n_ph} unbalance phases φ_e0 = " + ", ".join(f"{p:g}°" for p in tables['runs'][0].get(
               "phases_deg", [0.0])) + "; the tables show the paper's phase 0, ± the standard deviation over the "
           f"phases. Bin width 2500/2001 = {bin_hz:.4f} Hz (2001 samples at 2500 Hz, rectangular window, "
           "docs/model.rst §8). *f ours, envelope* is the envelope estimator of docs/model.rst §8 (band 2–12 kHz of "
           "the 50 kHz record, searched ±3 bins around the kinematic value of the run's mean spin, first three "
           "harmonics summed) and *amp at f ours* the raw velocity amplitude in that same bin, so frequency and "
           "amplitude belong to one line. *raw peak* is the paper's method: the largest bin of the raw velocity "
           "spectrum in −2 %…+6 % of the fixed-ring value, with its own amplitude; that band holds a shaft harmonic "
           "(3 f_r near BPFO, 5 f_r near BPFI at 2400 rpm), and a raw peak in the bin of one is marked (k×f_r): "
           "there the raw spectrum cannot tell the defect's line from the shaft's. Amplitudes are 2|X|/N of the "
           "ring velocity in mm/s at the bin nearest k·f_r. Line-by-line spectra: the dB figures below, with "
           "cursors at the kinematic lines.", ""]
    md += spin_law_section(tables)
    for run in tables["runs"]:
        md += _run_section(run, acc, bin_hz, tables.get("speed_rpm", 2400.0) / 60.0)
    md += ["## Other points", "",
           "* The paper's own figures are inconsistent in places (docs/model.rst §11): the Discussion swaps the inner "
           "and outer deviations (the tables give 3.80 % inner, 3.06 % outer), Table 4's 3× and 400 K defect "
           "amplitudes are not monotonic, and Table 5 prints 122.43 for the 122.44 Hz bin.", "",
           "* Convergence: where the outer ring moves irregularly (under the `ei` unbalance law it rattles in the "
           "clearance from about 400 K; in the dynamic mode a balanced rotor's ring rolls to and fro along the bore) "
           "single amplitudes and single-window spins are statistics, not converged numbers; the spreads over the "
           "unbalance phases above say how far one window is to be trusted (docs/model.rst §8, §10).", "",
           "## Beyond the paper: which parameters change the amplitude scale", "",
           "Prescribed spin (default law), 1× and defect-line amplitudes (mm/s) at 100 and 600 K for each documented "
           "parameter changed alone from the defaults; the last column is the range of ours / paper over the four "
           "numbers of the row:", "", _study(study, variants), "",
           "No parameter was tuned to match a number: each row is one documented option at its stated value.", "",
           "## Figures", ""]
    md += [f"![{f}]({f})" for f in figures]
    path = out / "report.md"
    with atomic_path(path, overwrite=True) as tmp:
        tmp.write_text("\n".join(md) + "\n", encoding="utf-8")
    return path
