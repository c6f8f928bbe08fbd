"""The paper's published numbers (docs/model.rst §12) and issue 3's acceptance checks against them."""
from __future__ import annotations

import numpy as np

from thermobearing.analysis.spectra import PAPER_FS_HZ, PAPER_N_FFT

TEMPERATURES_K = (100.0, 200.0, 300.0, 400.0, 500.0, 600.0)
BIN_HZ = PAPER_FS_HZ / PAPER_N_FFT

#: 100 -> 600 K rise of the defect frequency required of the prescribed mode (docs/model.rst §12,
#: issue 3): (centre, half width) in percent.
RISE_BAND_PERCENT = {"inner": (3.8, 0.7), "outer": (3.1, 1.0)}

#: The paper's Tables 3, 4 and 5 (docs/model.rst §12), mm/s and Hz.
PAPER = {
    "inner": {"temperature_K": list(TEMPERATURES_K),
              "amp_1x_mm_s": [1.70, 1.75, 1.86, 1.99, 2.14, 2.35],
              "amp_2x_mm_s": [0.30, 0.42, 0.50, 0.58, 0.68, 0.80],
              "defect_frequency_Hz": [197.40, 198.65, 199.90, 201.15, 203.65, 204.90],
              "amp_defect_mm_s": [0.72, 1.08, 1.21, 1.24, 1.39, 1.87]},
    "outer": {"temperature_K": list(TEMPERATURES_K),
              "amp_1x_mm_s": [1.89, 2.02, 2.19, 2.40, 2.61, 2.83],
              "amp_2x_mm_s": [1.04, 1.14, 1.22, 1.35, 1.48, 1.58],
              "amp_3x_mm_s": [0.34, 0.62, 0.42, 0.62, 0.81, 0.92],
              "amp_4x_mm_s": [0.18, 0.21, 0.25, 0.34, 0.39, 0.42],
              "defect_frequency_Hz": [122.44, 122.44, 123.69, 123.69, 124.94, 126.19],
              "amp_defect_mm_s": [1.49, 1.95, 2.11, 1.67, 2.36, 2.89]},
    "experiment": {"temperature_K": [100.0, 200.0, 300.0],
                   "inner_sim_Hz": [197.40, 198.65, 199.90], "inner_exp_Hz": [197.80, 199.00, 200.40],
                   "outer_sim_Hz": [122.43, 122.43, 123.69], "outer_exp_Hz": [122.80, 123.20, 124.00]},
}


def _bins_off(freqs, defect, temps, paper, bin_hz):
    ref = np.array([paper[defect]["defect_frequency_Hz"][TEMPERATURES_K.index(t)] for t in temps])
    f = np.array([np.nan if v is None else v for v in freqs], dtype=float)
    off = np.round((f - ref) / bin_hz)
    return [None if np.isnan(b) else int(b) for b in off]


def _count(offs) -> list[int]:
    """[exact, within 1 bin, n] of a list of bin offsets (None: no estimate, counted as a miss)."""
    return [sum(b == 0 for b in offs if b is not None), sum(abs(b) <= 1 for b in offs if b is not None), len(offs)]


def trend(values) -> dict:
    """Trend of a series with temperature: increasing steps of the series and Spearman's rho."""
    from scipy import stats

    v = np.array([np.nan if x is None else x for x in values], dtype=float)
    ok = ~np.isnan(v)
    steps = np.diff(v[ok])
    rho = float(stats.spearmanr(np.arange(ok.sum()), v[ok]).statistic) if ok.sum() > 2 else float("nan")
    return {"increasing_steps": int(np.sum(steps > 0)), "steps": int(steps.size), "spearman": rho}


def acceptance(tables: dict) -> dict:
    """The checks of docs/model.rst §12 on ``tables``; returns name -> (passed, detail).

    Names are ``<run label>.<defect>.<check>``: ``bins_off`` (envelope estimate, paper's phase 0),
    ``bins_off_raw`` (the paper's raw-FFT peak), ``counts`` ({estimator: [exact, within 1, n]},
    also over every unbalance phase), ``non_decreasing``, ``rise_percent`` (band of §12, prescribed
    runs), ``lines_at_32k``, ``amplitudes_rise`` (600 K above 100 K), ``amplitude_trend`` (steps up
    and Spearman's rho of 1x and of the defect line against the paper's) and ``pedestal_force``
    (largest mean pedestal force over the temperatures, in static loads; passed if under 5).
    """
    out = {}
    paper = tables["paper"]
    bin_hz = tables["bin_Hz"]
    for run in tables["runs"]:
        mode = run.get("label", run["spin_mode"])
        for defect in ("inner", "outer"):
            e = run[defect]
            T = e["temperature_K"]
            off = _bins_off(e["defect_frequency_Hz"], defect, T, paper, bin_hz)
            off_raw = _bins_off(e["defect_frequency_raw_Hz"], defect, T, paper, bin_hz)
            counts = {"envelope": _count(off), "raw": _count(off_raw)}
            byp = e.get("by_phase", {})
            for key, name in (("defect_frequency_Hz", "envelope"), ("defect_frequency_raw_Hz", "raw")):
                if key in byp:
                    counts[f"{name}_all_phases"] = _count([b for per in byp[key]
                                                          for b in _bins_off(per, defect, T, paper, bin_hz)])
            f = np.array(e["defect_frequency_Hz"], dtype=float)
            rise = 100 * (f[-1] / f[0] - 1) if len(f) > 1 else float("nan")
            centre, half = RISE_BAND_PERCENT[defect]
            full_range = run["spin_mode"] == "prescribed" and len(T) > 1 and T[0] == 100.0 and T[-1] == 600.0
            rise_ok = bool(abs(rise - centre) <= half) if full_range else None
            out[f"{mode}.{defect}.bins_off"] = (all(b is not None and abs(b) <= 1 for b in off), off)
            out[f"{mode}.{defect}.bins_off_raw"] = (all(b is not None and abs(b) <= 1 for b in off_raw), off_raw)
            out[f"{mode}.{defect}.counts"] = (None, counts)
            out[f"{mode}.{defect}.non_decreasing"] = (bool(np.all(np.diff(f) >= -1e-9)), None)
            out[f"{mode}.{defect}.rise_percent"] = (rise_ok, round(float(rise), 3))
            lines_ok = all(b == 32 * k for k in (1, 2, 3, 4) for b in e["line_bins"][f"{k}x"])
            out[f"{mode}.{defect}.lines_at_32k"] = (lines_ok, e["line_bins"])
            a1, ad = e["amp_1x_mm_s"], e["amp_defect_at_Hz"]
            out[f"{mode}.{defect}.amplitudes_rise"] = (bool(a1[-1] > a1[0] and ad[-1] > ad[0]),
                                                      [a1[0], a1[-1], ad[0], ad[-1]])
            idx = [TEMPERATURES_K.index(t) for t in T]
            want = {k: trend([paper[defect][k][i] for i in idx]) for k in ("amp_1x_mm_s", "amp_defect_mm_s")}
            got = {"amp_1x_mm_s": trend(a1), "amp_defect_mm_s": trend(ad)}
            same = all(got[k]["increasing_steps"] == want[k]["increasing_steps"] for k in got)
            out[f"{mode}.{defect}.amplitude_trend"] = (same if len(T) > 2 else None, {"ours": got, "paper": want})
            dom = [v for v in e.get("dominant_frequency_Hz", []) if v is not None]
            # in the paper's spectra the 1x line is the largest at every temperature
            n1 = sum(abs(v - tables.get("speed_rpm", 2400.0) / 60.0) < 0.6 * bin_hz for v in dom)
            out[f"{mode}.{defect}.largest_is_1x"] = (n1 == len(dom) if dom else None, [n1, len(dom)])
            fp = [v for v in e.get("mean_pedestal_force_N", []) if v is not None]
            load = float(tables.get("load_N", 100.0))
            worst = max(fp) / load if fp else float("nan")
            out[f"{mode}.{defect}.pedestal_force"] = (bool(worst < 5.0) if fp else None, round(worst, 3))
    return out
