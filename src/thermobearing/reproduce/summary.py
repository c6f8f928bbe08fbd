"""The first screen of ``report.md``: what the model predicts, what is imposed, what matches.

Every number is computed from ``tables.json`` (this very run) or from the parameters and the
paper's data (:mod:`thermobearing.model.spin`); nothing is typed in.
"""
from __future__ import annotations

import math

from thermobearing.reproduce.paper import PAPER, TEMPERATURES_K


def fmt(v, nd=2):
    return "–" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{nd}f}"


def _run(tables, label):
    return next((r for r in tables["runs"] if r.get("label", r["spin_mode"]) == label), None)


def count_words(c) -> str:
    """Counts [exact, within 1 bin, n] in words: ``"0 exact, 1 within 1 bin, of 6"`` (not a fraction)."""
    return f"{c[0]} exact, {c[1]} within 1 bin, of {c[2]}"


def yes_no(ok, none: str = "not assessed") -> str:
    """A check's outcome in the report's prose: ``yes``, ``no`` or ``none`` (not assessed)."""
    return none if ok is None else ("yes" if ok else "no")


def _both(acc, label, key):
    """Counts of both defects together: [exact, within 1, n]."""
    a, b = acc[f"{label}.inner.counts"][1].get(key), acc[f"{label}.outer.counts"][1].get(key)
    if a is None or b is None:
        return None
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def _spin_listing(run):
    """'T K: mean ± sd' of the spin, inner / outer defect."""
    e_i, e_o = run["inner"], run["outer"]
    parts = []
    for k, t in enumerate(e_i["temperature_K"]):
        si = (e_i.get("omega_o_rpm_sd") or [None] * (k + 1))[k]
        so = (e_o.get("omega_o_rpm_sd") or [None] * (k + 1))[k]
        parts.append(f"{t:g} K: {fmt(e_i['omega_o_rpm'][k])} ± {fmt(si)} / {fmt(e_o['omega_o_rpm'][k])} ± {fmt(so)}")
    return "; ".join(parts)


def _unbalance_text(tables) -> str:
    """The unbalance law of the runs (``tables["unbalance"]``, docs/model.rst §5), as the start of a sentence."""
    u = tables.get("unbalance")
    if u is None:
        return "With the paper's load"
    if u["mode"] == "constant":
        return (f"With the paper's load and a constant unbalance (e_u0 = {u['offset_m'] * 1e6:g} µm, "
                f"m_i e_u0 ω_i² = {u['force_N']:.1f} N = {u['force_over_load']:.3f} × the static load; the default "
                "10 µm is a balanced rotor, ISO 1940 G2.5, docs/model.rst §5) the load "
                + ("does not turn and" if u["force_over_load"] < 1 else "turns with the shaft and"))
    return (f"With the paper's load and the `{u['mode']}` unbalance law (a force that grows with the fit clearance, to "
            "0.5-0.85 of the static load at 400-600 K, where the ring rattles in the bore; its creep shrinks as the "
            "friction regularisation v_εp is refined, docs/model.rst §10 and deviation 6)")


def summary(tables, acc) -> list[str]:
    """Markdown lines of the summary section."""
    from thermobearing.model.spin import count_bins, outer_spin_rpm

    laws = tables["spin_laws"]["laws"]
    n_ph = len(tables["runs"][0].get("phases_deg", [0.0]))
    md = ["## Summary: what is predicted, what is imposed, what matches", ""]
    dyn = _run(tables, "dynamic")
    if dyn is not None:
        c_env, c_raw = _both(acc, "dynamic", "envelope"), _both(acc, "dynamic", "raw")
        t_hi = max(dyn["inner"]["temperature_K"])
        rpm = tables.get("speed_rpm", 2400.0)
        roll = outer_spin_rpm("rolling", rpm, t_hi)
        k = dyn["inner"]["temperature_K"].index(t_hi)
        share = 100 * (dyn["inner"]["omega_o_rpm"][k] + dyn["outer"]["omega_o_rpm"][k]) / 2 / roll
        md += [f"* **Prediction (dynamic mode, eq 22: the model by itself).** Mean outer-ring spin, rpm, inner / outer "
               f"defect, ± the spread over {n_ph} unbalance phases: {_spin_listing(dyn)}. "
               f"For comparison, a ring rolling in its bore with a shaft-synchronous load spins at {roll:.2f} rpm at "
               f"{t_hi:g} K (the `rolling` law); the paper's tables imply about "
               f"{outer_spin_rpm('tables', rpm, t_hi):.0f} rpm. {_unbalance_text(tables)} the mean spin at "
               f"{t_hi:g} K is {share:+.1f} % of the rolling value (mean of both defects), and the defect "
               f"frequencies stay near the fixed-ring values; of the paper's bins, the envelope estimate gives "
               f"{count_words(c_env)}, the paper's raw-FFT peak {count_words(c_raw)}.", ""]
    tab = laws.get("tables")
    if tab is not None:
        ex, w1 = count_bins(tab["coefficient"])
        md += [f"* **Imposed (prescribed mode).** The spin is not computed but imposed by a law "
               f"ω_o = −c_s ω_i (δ_0′(T) − δ_0)/d_0 (docs/model.rst §10). The `tables` law's c_s = "
               f"{tab['coefficient']:.4g} is *fitted to the very Tables 3–4 it is compared with* "
               f"({tab['provenance']}). So the frequency match holds by construction: the law alone, without "
               f"any simulation, puts {ex} of 12 bins exact and {w1} within one. What the simulation adds is only "
               "whether the estimator reads that kinematic line back from the signal.", ""]
    rows = ["| run set | c_s | law alone (kinematic) | envelope estimate | envelope, all phases | raw-FFT peak (the "
            "paper's method) | raw, all phases | rise inner / outer (%) | largest mean pedestal force (× static) |",
            "|---|---|---|---|---|---|---|---|---|"]
    md += rows
    for run in tables["runs"]:
        label = run.get("label", run["spin_mode"])
        c = run.get("spin_coefficient")
        kin = "–" if c is None else "{}/12, {}/12".format(*count_bins(c))
        cells = []
        for key in ("envelope", "envelope_all_phases", "raw", "raw_all_phases"):
            v = _both(acc, label, key)
            cells.append("–" if v is None else f"{v[0]}/{v[2]}, {v[1]}/{v[2]}")
        rise = f"{acc[f'{label}.inner.rise_percent'][1]:.2f} / {acc[f'{label}.outer.rise_percent'][1]:.2f}"
        force = max(acc[f"{label}.{d}.pedestal_force"][1] for d in ("inner", "outer"))
        md.append(f"| `{label}` | {fmt(c, 3)} | {kin} | " + " | ".join(cells) + f" | {rise} | {fmt(force)} |")
    pf = PAPER["inner"]["defect_frequency_Hz"], PAPER["outer"]["defect_frequency_Hz"]
    md += ["", "Counts are exact / within one bin (2500/2001 Hz) of the paper's Tables 3–4, both defects, at the "
           f"paper's unbalance phase 0 and over all {n_ph} phases. Paper's rise: "
           f"{100 * (pf[0][-1] / pf[0][0] - 1):.2f} % inner, {100 * (pf[1][-1] / pf[1][0] - 1):.2f} % outer "
           "(kinematically the two must be equal; the difference is bin quantisation).", ""]
    md += _what_does_not_match(tables, acc)
    return md


def _trend_sentence(same) -> str:
    if same is None:
        return "Too few temperatures to compare the rising steps with the paper's."
    return ("The rising steps equal the paper's for both series." if same else
            "The rising steps differ from the paper's in at least one of the two series.")


def _what_does_not_match(tables, acc) -> list[str]:
    md = []
    pres = _run(tables, "prescribed/tables") or next((r for r in tables["runs"] if r["spin_mode"] == "prescribed"),
                                                     None)
    if pres is not None:
        label = pres.get("label", "prescribed")
        for defect in ("inner", "outer"):
            trend = acc[f"{label}.{defect}.amplitude_trend"][1]
            e = pres[defect]
            a1, ad = e["amp_1x_mm_s"], e["amp_defect_at_Hz"]
            p1 = [PAPER[defect]["amp_1x_mm_s"][TEMPERATURES_K.index(t)] for t in e["temperature_K"]]
            pd = [PAPER[defect]["amp_defect_mm_s"][TEMPERATURES_K.index(t)] for t in e["temperature_K"]]
            ours, paper = trend["ours"], trend["paper"]
            md.append(
                f"* **Amplitudes, {defect} defect (`{label}`).** 1×: ours "
                + ", ".join(fmt(v, 3) for v in a1) + " mm/s against the paper's " + ", ".join(f"{v:.2f}" for v in p1)
                + f" ({ours['amp_1x_mm_s']['increasing_steps']} of {ours['amp_1x_mm_s']['steps']} steps up; paper "
                f"{paper['amp_1x_mm_s']['increasing_steps']}); defect line at the estimated frequency: "
                + ", ".join(fmt(v, 3) for v in ad) + " mm/s against " + ", ".join(f"{v:.2f}" for v in pd)
                + f" ({ours['amp_defect_mm_s']['increasing_steps']} of {ours['amp_defect_mm_s']['steps']} steps up, "
                f"Spearman ρ = {fmt(ours['amp_defect_mm_s']['spearman'])}; paper "
                f"{paper['amp_defect_mm_s']['increasing_steps']}, ρ = {fmt(paper['amp_defect_mm_s']['spearman'])}). "
                "The paper's FFT scaling, damping and impact mass are not given, so the scale is not a target; "
                "the trend is. " + _trend_sentence(acc[f"{label}.{defect}.amplitude_trend"][0]))
        n1 = [acc[f"{label}.{d}.largest_is_1x"][1] for d in ("inner", "outer")]
        md.append(f"* **Largest line.** In the paper's spectra the 1× line is the largest; in ours (`{label}`) it is "
                  f"the largest at {n1[0][0]} of {n1[0][1]} temperatures (inner defect) and {n1[1][0]} of {n1[1][1]} "
                  "(outer defect).")
        md.append("")
    n_whirl = sum(1 for run in tables["runs"] for d in ("inner", "outer")
                  if acc[f"{run.get('label', run['spin_mode'])}.{d}.pedestal_force"][0] is False)
    md += [f"* **Energy.** The prescribed spin is left out of the pedestal slip (`model.prescribed_spin_slip = "
           f"\"rolling\"`, docs/model.rst §10), so it injects no energy; run sets with a mean pedestal force above "
           f"5 × the static load at some temperature: {n_whirl}. The earlier literal form (`\"sliding\"`) drove a "
           "whirl at 500–600 K and is kept only as an option.", ""]
    return md


def spin_law_section(tables) -> list[str]:
    """The laws, their constants' provenance, the leave-out checks and the experiment fit."""
    import math as _m

    sl = tables["spin_laws"]
    md = ["## The spin laws and the evidence for them", "",
          "| law | c_s | kind | where the constant comes from |", "|---|---|---|---|"]
    for name, law in sl["laws"].items():
        iv = law.get("interval")
        rng = "" if iv is None else f" ({iv[0]:.3f}–{iv[1]:.3f})"
        md.append(f"| `{name}` | {law['coefficient']:.4g}{rng} | {law['kind']} | {law['provenance']} |")
    md += ["", "**Leave-out checks of the tables' law** (fit c_s on part of the twelve bins, predict the rest; "
           "2π, which is fitted on nothing, scored on the same bins):", "",
           "| fitted on | c_s (interval) | exact on the fitted bins | predicted | exact / within 1 | 2π: exact / "
           "within 1 |", "|---|---|---|---|---|---|"]
    for d in sl["leave_out"]:
        md.append(f"| {d['fit_on']} | {d['c_s']:.3f} ({d['interval'][0]:.3f}–{d['interval'][1]:.3f}) | "
                  f"{d['fit_exact']}/{d['n_fit']} | {d['predicted']} | {d['exact']}/{d['n']}, {d['within_1']}/{d['n']} "
                  f"| {d['exact_2pi']}/{d['n']}, {d['within_1_2pi']}/{d['n']} |")
    wins = sum(d["exact_2pi"] >= d["exact"] for d in sl["leave_out"])
    ex = sl["experiment_fit"]
    tab = sl["laws"]["tables"]
    md += ["", f"On {wins} of {len(sl['leave_out'])} splits the parameter-free 2π predicts the left-out bins at least "
           f"as well as the value fitted on the other part; the fitted interval of all twelve bins "
           f"({tab['interval'][0]:.3f}–{tab['interval'][1]:.3f}) "
           + ("contains" if tab['interval'][0] <= 2 * _m.pi <= tab['interval'][1] else "does not contain")
           + f" 2π = {2 * _m.pi:.4f}. That is what a rad/s–Hz slip in the paper's "
           "closure (an orbit at 'ω_i in Hz' instead of f_r, so 2π × the rolling value) would give; it remains a "
           "hypothesis, since the paper publishes no closure.", "",
           f"**Experiment (Table 5).** Least squares through the measured 200 and 300 K shifts from 100 K: c_s = "
           f"{ex['c_s']:.2f}, 95 % interval {ex['ci95'][0]:.2f}–{ex['ci95'][1]:.2f} ({ex['dof']} degrees of freedom, "
           f"residual {ex['sd_Hz']:.2f} Hz); inner series alone {ex['inner']:.2f}, outer alone {ex['outer']:.2f}. "
           "Rigid rolling (c_s = 1) lies "
           + ("outside" if ex["ci95"][0] > 1 else "inside")
           + " the interval: taken at face value (constant shaft speed) the measured shifts are several times what "
           "rigid rings rolling in the bore can do; either the real ring creeps faster than the rigid model "
           "allows or the shift has another cause (speed drift between tests). The paper cannot settle it.", ""]
    return md
