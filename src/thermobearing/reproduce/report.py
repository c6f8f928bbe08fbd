"""``report.md`` of the reproduction: the paper's Tables 3-5 beside ours, with an honest account."""
from __future__ import annotations

import math

from thermobearing.io.outputs import atomic_path
from thermobearing.reproduce.paper import PAPER, TEMPERATURES_K, acceptance


def _fmt(v, nd=2):
    return "–" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{nd}f}"


def _table(run, defect, bin_hz):
    e = run[defect]
    p = PAPER[defect]
    keys = ["amp_1x_mm_s", "amp_2x_mm_s"] + (["amp_3x_mm_s", "amp_4x_mm_s"] if defect == "outer" else [])
    head = "| T (K) | f paper (Hz) | f ours (Hz) | Δ bins | Δ % | single peak (Hz) | raw peak (Hz) | ω_o (rpm) | " + \
        " | ".join(f"{k.split('_')[1]} paper / ours (mm/s)" for k in keys) + " | defect amp paper / ours (mm/s) |"
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for i, t in enumerate(e["temperature_K"]):
        j = TEMPERATURES_K.index(t)
        fp, fo = p["defect_frequency_Hz"][j], e["defect_frequency_Hz"][i]
        amps = " | ".join(f"{p[k][j]:.2f} / {_fmt(e[k][i], 3)}" for k in keys)
        lines.append(f"| {t:g} | {fp:.2f} | {_fmt(fo)} | {round((fo - fp) / bin_hz):+d} | {100 * (fo / fp - 1):+.2f} | "
                     f"{_fmt(e['defect_frequency_single_peak_Hz'][i])} | {_fmt(e['defect_frequency_raw_Hz'][i])} | "
                     f"{_fmt(e['omega_o_rpm'][i])} | {amps} | "
                     f"{p['amp_defect_mm_s'][j]:.2f} / {_fmt(e['amp_defect_mm_s'][i], 3)} |")
    return "\n".join(lines)


def _study(study, variants):
    """Table of the amplitude study and the variant closest to the paper's scale (geometric mean
    of ours/paper over 1x and the defect line at 100 and 600 K, both defects)."""
    if study is None or not len(study):
        return "Not run (`--no-amplitude-study`)."
    lines = ["| variant | defect | 1× 100 K | 1× 600 K | defect 100 K | defect 600 K | paper 1× 100 / 600 K | "
             "paper defect 100 / 600 K |", "|---|---|---|---|---|---|---|---|"]
    cols = sorted({k for over in variants.values() for k in over} & set(study.columns))
    factors = {}
    for name, over in variants.items():
        logs = []
        for defect in ("inner", "outer"):
            sel = study[study["defect"] == defect]
            for c in cols:
                sel = sel[sel[c] == over[c]] if c in over else sel[sel[c].isna()]
            row = {float(r["temperature_K"]): r for _, r in sel.iterrows()}
            if 100.0 not in row or 600.0 not in row:
                continue
            p1, pd = PAPER[defect]["amp_1x_mm_s"], PAPER[defect]["amp_defect_mm_s"]
            ours = [row[100.0]["amp_1x_mm_s"], row[600.0]["amp_1x_mm_s"], row[100.0]["amp_defect_mm_s"],
                    row[600.0]["amp_defect_mm_s"]]
            logs += [math.log10(o / q) for o, q in zip(ours, [p1[0], p1[-1], pd[0], pd[-1]]) if o and o > 0]
            lines.append(f"| {name} | {defect} | " + " | ".join(_fmt(o, 3) for o in ours) +
                         f" | {p1[0]:.2f} / {p1[-1]:.2f} | {pd[0]:.2f} / {pd[-1]:.2f} |")
        if logs:
            factors[name] = 10 ** (sum(logs) / len(logs))
    if factors:
        best = min(factors, key=lambda k: abs(math.log10(factors[k])))
        lines += ["", "Geometric-mean ratio ours / paper over these eight numbers: " +
                  ", ".join(f"{k}: {v:.2g}" for k, v in factors.items()) +
                  f". Closest to the paper's scale: **{best}** ({factors[best]:.2g} × the paper)."]
    return "\n".join(lines)


#: A whirl is reported where the largest line of the spectrum lies above 150 Hz and the ring speed
#: exceeds 100 mm/s: tens of times the few mm/s of regular running at 100 K.
WHIRL_MIN_HZ, WHIRL_MIN_SPEED_MM_S = 150.0, 100.0
#: Outer-ring spin the paper's tables imply at 600 K (docs/model.rst §10), rpm.
TABLE_SPIN_600K_RPM = -81.0


def _rolling_bound_rpm(temperature_K):
    """-n_i delta_0'/d_0': a rigid ring rolling without slip in the bore (docs/model.rst §10), rpm."""
    from thermobearing.model.params import preset
    from thermobearing.model.thermal import bearing_scale_for, fit_clearance_for

    p = preset()
    d0 = p.bearing.outer_diameter_m * bearing_scale_for(p, temperature_K)
    return -p.operating.speed_rpm * float(fit_clearance_for(p, temperature_K)) / d0


def _dynamic_section(dyn):
    temps = dyn["inner"]["temperature_K"]
    wo = {d: dyn[d]["omega_o_rpm"] for d in ("inner", "outer")}
    listing = ", ".join(f"{t:g} K: {_fmt(a)} / {_fmt(b)}" for t, a, b in zip(temps, wo["inner"], wo["outer"]))
    t_hi = max(temps)
    most = min(min(wo["inner"]), min(wo["outer"]))
    bound = _rolling_bound_rpm(t_hi)
    text = (f"* **Dynamic spin (eq 22).** Mean ω_o from this run (rpm), inner / outer defect: {listing}. "
            f"The most backward is {most:.2f} rpm; a rigid ring rolling without slip in the bore spins at most "
            f"{bound:.1f} rpm at {t_hi:g} K (docs/model.rst §10), and the tables imply about {TABLE_SPIN_600K_RPM:.0f} rpm "
            "at 600 K. ")
    if most > 0.5 * TABLE_SPIN_600K_RPM:
        text += ("So in this run eqs 22–25 with rigid rings do not give the paper's shift, and the dynamic-mode "
                 "defect frequencies stay near the fixed-ring values; the prescribed closure (c_s = 6.35, one law "
                 "for both defects) is what reproduces Tables 3–5.")
    else:
        text += "In this run the dynamic mode reaches the spin the tables imply."
    return [text, ""]


def _whirl_section(pres):
    lines = []
    for defect in ("inner", "outer"):
        e = pres[defect]
        hits = [t for t, fd, v in zip(e["temperature_K"], e["dominant_frequency_Hz"], e["peak_velocity_mm_s"])
                if fd is not None and v is not None and fd > WHIRL_MIN_HZ and v > WHIRL_MIN_SPEED_MM_S]
        listing = ", ".join(f"{t:g} K: {_fmt(fd, 1)} Hz, {_fmt(v, 0)} mm/s" for t, fd, v in
                            zip(e["temperature_K"], e["dominant_frequency_Hz"], e["peak_velocity_mm_s"]))
        verdict = (f"a whirl (largest line above {WHIRL_MIN_HZ:g} Hz with ring speeds over "
                   f"{WHIRL_MIN_SPEED_MM_S:g} mm/s) at {', '.join(f'{t:g}' for t in hits)} K" if hits else
                   "no whirl at any temperature")
        lines.append(f"* **Prescribed mode, {defect} defect: {verdict}.** Largest spectral line and peak ring "
                     f"speed per temperature: {listing}.")
    lines += ["  With docs/model.rst's v_t (eq 25) the imposed backward spin slides on the bore; the prescribed closure "
              "has no torque balance, so this friction is an unlimited energy source that can drive the rotor "
              "around the bore once the clearance is large. The defect frequencies follow ω_m and are unaffected, "
              "but amplitudes and the 1×–4× lines are then dominated by the whirl. "
              "`--set model.prescribed_spin_slip=\"rolling\"` (in `thermobearing simulate` and sweeps) takes the "
              "spin as rolling, left out of v_t: the whirl goes, the outer ring rattles instead and the defect line "
              "is harder to read at high temperature. The default is docs/model.rst's literal form.", ""]
    return lines


def write_report(tables, study, variants, out, wall_s, figures):
    """Write ``out/report.md``; every number in it comes from ``tables`` (this very run)."""
    bin_hz = tables["bin_Hz"]
    acc = acceptance(tables)
    md = ["# Reproduction of Shock and Vibration 2021, 6650798: defect frequencies vs temperature", "",
          f"Generated by `thermobearing reproduce` in {wall_s:.1f} s. Bin width 2500/2001 = {bin_hz:.4f} Hz "
          "(2001 samples at 2500 Hz, rectangular window, docs/model.rst §8). Our defect frequency is the envelope "
          "estimator of docs/model.rst §8 (band 2–12 kHz of the 50 kHz record, searched ±3 bins around the kinematic value "
          "of the run's mean spin) with the first three harmonics summed, as the diagnosis reads ≥ 3 harmonics; "
          "§8's single largest bin and the raw-spectrum peak in the defect band are given beside it, so the effect "
          "of that choice is visible. Amplitudes are 2|X|/N of the ring velocity in mm/s at the bin nearest k·f_r.", ""]
    for run in tables["runs"]:
        mode = run["spin_mode"]
        md += [f"## Spin mode `{mode}`", ""]
        for defect, tab in (("inner", 3), ("outer", 4)):
            t0, t1 = run[defect]["temperature_K"][0], run[defect]["temperature_K"][-1]
            rise_ok, rise = acc[f"{mode}.{defect}.rise_percent"]
            bins = acc[f"{mode}.{defect}.bins_off"][1]
            pf = PAPER[defect]["defect_frequency_Hz"]
            paper_rise = 100 * (pf[TEMPERATURES_K.index(t1)] / pf[TEMPERATURES_K.index(t0)] - 1)
            band = "" if rise_ok is None else f"; within docs/model.rst §12's band: {rise_ok}"
            md += [f"### Table {tab}: {defect}-race defect ({'ż_i' if defect == 'inner' else 'ż_o'})", "",
                   _table(run, defect, bin_hz), "",
                   f"{t0:g} → {t1:g} K rise: **{rise:.2f} %** (paper: {paper_rise:.2f} %{band}). "
                   f"Bins off the paper: {bins} ({sum(b == 0 for b in bins)} of {len(bins)} exact). "
                   f"Non-decreasing in T: {acc[f'{mode}.{defect}.non_decreasing'][0]}. "
                   f"1×–4× peaks at bins 32/64/96/128 at every T: {acc[f'{mode}.{defect}.lines_at_32k'][0]} "
                   f"(peak bins {run[defect]['line_bins']}). "
                   f"{t1:g} K amplitudes at 1× and at the defect above the {t0:g} K ones: "
                   f"{acc[f'{mode}.{defect}.amplitudes_rise'][0]}.", ""]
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
    dyn = next((r for r in tables["runs"] if r["spin_mode"] == "dynamic"), None)
    md += ["## What does not match, and why", ""]
    if dyn is not None:
        md += _dynamic_section(dyn)
    pres = next((r for r in tables["runs"] if r["spin_mode"] == "prescribed"), None)
    if pres is not None:
        a, temps = pres["inner"]["amp_1x_mm_s"], pres["inner"]["temperature_K"]
        pa = {t: v for t, v in zip(TEMPERATURES_K, PAPER["inner"]["amp_1x_mm_s"])}
        md += [f"* **Amplitude scale.** Our 1× amplitude of ż_i is {_fmt(a[0], 3)} mm/s at {temps[0]:g} K and "
               f"{_fmt(a[-1], 3)} mm/s at {temps[-1]:g} K against the paper's {pa[temps[0]]:.2f} and "
               f"{pa[temps[-1]]:.2f}. The paper's FFT scaling, damping and impact mass are not given (docs/model.rst "
               "§11-12), so absolute amplitudes are not a target; the trend with temperature is.", ""]
        md += _whirl_section(pres)
    md += ["* The paper's own figures are inconsistent in places (docs/model.rst §11): the Discussion swaps the inner and "
           "outer deviations (the tables give 3.80 % inner, 3.06 % outer), Table 4's 3× and 400 K defect amplitudes "
           "are not monotonic, and Table 5 prints 122.43 for the 122.44 Hz bin.", "",
           "* The raw-spectrum defect peak is unreliable where broadband rattling of the outer ring in the clearance "
           "dominates the velocity spectrum (docs/model.rst §8); compare its column with the envelope one.", "",
           "## Beyond the paper: which parameters reach the paper's amplitude scale", "",
           "Prescribed spin, 1× and defect-line amplitudes (mm/s) at 100 and 600 K for each documented parameter "
           "changed alone from the defaults:", "", _study(study, variants), "",
           "No parameter was tuned to match a number: each row is one documented option at its stated value.", "",
           "## Figures", ""]
    md += [f"![{f}]({f})" for f in figures]
    path = out / "report.md"
    with atomic_path(path, overwrite=True) as tmp:
        tmp.write_text("\n".join(md) + "\n", encoding="utf-8")
    return path
