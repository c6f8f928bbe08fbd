"""Statistical strength of SES evidence, and MATLAB-style fault bands and band metrics.

docs/diagnosis.rst §5. The noise model is the one every SES floor obeys away from its lines: a
squared envelope of a broadband random signal is a sum of many products, so each SES bin is close to
a complex Gaussian variable and its amplitude Rayleigh distributed. With the running-median floor m
(the Rayleigh median, sigma sqrt(2 ln 2)), the chance that one noise bin stands a times over its floor
is P(S > a m) = 2^(-a^2); the largest of W bins searched exceeds it with probability
p = 1 - (1 - 2^(-a^2))^W (:func:`line_p_value`). A family's harmonics are combined by Fisher's
method (:func:`combined_p_value`), each line's p clipped at ``p_line_floor`` so that one huge line
(a discrete component that survived) cannot make a family alone: with the default floor 1e-4 a
single line in five harmonics reaches p ~ 3e-3 at best, over the default false-alarm level.

The fault bands (:func:`fault_bands`) are those of MATLAB's ``bearingFaultBands``: a band around
every harmonic of each family (and its modulation sidebands), as wide as the search window; their
metrics (:func:`band_metrics`) those of ``faultBandMetrics``: peak amplitude and frequency in each
band, band power, and the family's total band power, in dB over the noise floor in the same bands.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.stats import chi2


def line_p_value(prominence_dB: float, window_bins: int) -> float:
    """Probability that Rayleigh noise puts its largest of ``window_bins`` bins ``prominence_dB`` over the median.

    >>> round(line_p_value(10.0, 1), 5)  # 10 dB: a = 3.162, 2**-10
    0.00098
    """
    if not math.isfinite(prominence_dB):
        return 1.0 if prominence_dB < 0 else 0.0
    a2 = 10.0 ** (prominence_dB / 10.0)
    q = 2.0 ** (-a2)
    if q >= 1.0:
        return 1.0
    return float(-math.expm1(max(int(window_bins), 1) * math.log1p(-q)))


def combined_p_value(p_values, p_floor: float = 1e-4) -> float:
    """Fisher's combination of independent p-values, each clipped at ``p_floor``; 1 for none.

    >>> round(combined_p_value([0.5, 0.5, 0.5]), 3)
    0.78
    """
    p = np.clip(np.asarray(list(p_values), dtype=float), p_floor, 1.0)
    if p.size == 0:
        return 1.0
    return float(chi2.sf(-2.0 * np.sum(np.log(p)), 2 * p.size))


def strength(p_value: float) -> float:
    """-log10 of a p-value, the figure reported as a family's strength (0: none; 3: p = 0.001)."""
    return float(-math.log10(max(p_value, 1e-300)))


def fault_bands(frequencies: dict, *, n_harmonics: int, tolerance: float, sidebands: dict,
                min_width_Hz: float = 0.0) -> dict:
    """Frequency bands of each fault family (as MATLAB ``bearingFaultBands``), Hz.

    Parameters
    ----------
    frequencies : dict
        family -> fundamental, Hz (``outer``: BPFO, ``inner``: BPFI, ``ball``: 2 x BSF, ``cage``: FTF).
    n_harmonics : int
        Harmonics per family.
    tolerance : float
        Relative half-width of each band (the first-harmonic search window of the diagnosis).
    sidebands : dict
        family -> modulation frequency, Hz (0: none): bands at h f0 +- that, of the same width.
    min_width_Hz : float
        Smallest full width, Hz (the SES resolution times the search's minimum window).

    Returns
    -------
    dict
        family -> list of {"order", "kind", "centre_Hz", "low_Hz", "high_Hz"}.
    """
    out = {}
    for fam, f0 in frequencies.items():
        bands = []
        sb = float(sidebands.get(fam, 0.0))
        for h in range(1, n_harmonics + 1):
            half = max(tolerance * h * f0, min_width_Hz / 2)
            kinds = [("harmonic", 0.0)] + ([("lower sideband", -sb), ("upper sideband", sb)] if sb > 0 else [])
            for kind, off in kinds:
                c = h * f0 + off
                if c - half <= 0:
                    continue
                bands.append({"order": h, "kind": kind, "centre_Hz": float(c), "low_Hz": float(c - half),
                              "high_Hz": float(c + half)})
        out[fam] = bands
    return out


def band_metrics(f, S, floor, bands: dict) -> dict:
    """Peak amplitude, peak frequency and power of an SES in each fault band (as ``faultBandMetrics``).

    Power is the sum of S^2 over the band's bins; dB figures are over the running-median floor in
    the same bins (peak: 20 log10(S / floor) at the peak; power: 10 log10(sum S^2 / sum floor^2)),
    so they can be trended between records whatever the unit or the gain.

    Returns
    -------
    dict
        family -> {"bands": [... each band with peak_amplitude, peak_Hz, peak_dB, band_power,
        band_power_dB], "total_band_power", "total_band_power_dB"}; bands beyond the SES are left out.
    """
    f = np.asarray(f)
    df = f[1] - f[0]
    out = {}
    for fam, blist in bands.items():
        rows, tot, tot_floor = [], 0.0, 0.0
        for b in blist:
            lo, hi = int(math.ceil(b["low_Hz"] / df)), int(math.floor(b["high_Hz"] / df))
            lo, hi = max(lo, 1), min(hi, S.size - 1)
            if hi < lo:
                continue
            seg, fl = S[lo:hi + 1], floor[lo:hi + 1]
            i = int(np.argmax(seg))
            power, fpow = float(np.sum(seg ** 2)), float(np.sum(fl ** 2))
            tot, tot_floor = tot + power, tot_floor + fpow
            rows.append({**b, "peak_amplitude": float(seg[i]), "peak_Hz": float(f[lo + i]),
                         "peak_dB": float(20 * math.log10(seg[i] / fl[i])) if seg[i] > 0 else None,
                         "band_power": power,
                         "band_power_dB": float(10 * math.log10(power / fpow)) if power > 0 else None})
        out[fam] = {"bands": rows, "total_band_power": tot,
                    "total_band_power_dB": float(10 * math.log10(tot / tot_floor)) if tot > 0 and tot_floor > 0
                    else None}
    return out
