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


def acceptance(tables: dict) -> dict:
    """Evaluate issue 3's acceptance criteria on ``tables``; returns name -> (passed, detail)."""
    out = {}
    paper = tables["paper"]
    for run in tables["runs"]:
        mode = run["spin_mode"]
        for defect in ("inner", "outer"):
            e = run[defect]
            f = np.array(e["defect_frequency_Hz"], dtype=float)
            T = e["temperature_K"]
            ref = np.array([paper[defect]["defect_frequency_Hz"][TEMPERATURES_K.index(t)] for t in T])
            bins = np.round((f - ref) / tables["bin_Hz"]).astype(int)
            rise = 100 * (f[-1] / f[0] - 1) if len(f) > 1 else float("nan")
            centre, half = RISE_BAND_PERCENT[defect]
            # The band is the prescribed closure's target; the dynamic mode is not expected to meet it.
            full_range = mode == "prescribed" and len(T) > 1 and T[0] == 100.0 and T[-1] == 600.0
            rise_ok = bool(abs(rise - centre) <= half) if full_range else None
            out[f"{mode}.{defect}.bins_off"] = (bool(np.all(np.abs(bins) <= 1)), bins.tolist())
            out[f"{mode}.{defect}.non_decreasing"] = (bool(np.all(np.diff(f) >= -1e-9)), None)
            out[f"{mode}.{defect}.rise_percent"] = (rise_ok, round(float(rise), 3))
            lines_ok = all(b == 32 * k for k in (1, 2, 3, 4) for b in e["line_bins"][f"{k}x"])
            out[f"{mode}.{defect}.lines_at_32k"] = (lines_ok, e["line_bins"])
            a1, ad = e["amp_1x_mm_s"], e["amp_defect_mm_s"]
            out[f"{mode}.{defect}.amplitudes_rise"] = (bool(a1[-1] > a1[0] and ad[-1] > ad[0]),
                                                      [a1[0], a1[-1], ad[0], ad[-1]])
    return out
