"""Long records in bounded memory: the analysis chain of :func:`thermobearing.diagnosis.verdict.diagnose`
(pre-processing, DRS, cepstral pre-whitening, fast kurtogram, squared envelope spectra) run block by
block, with the kurtosis maps and the spectra averaged over the blocks (docs/howto/limits.rst).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.fft as _fft
from scipy import signal as _sig

from thermobearing.analysis.envelope import (cepstral_prewhitening, discrete_random_separation, signal_band,
                                             squared_envelope_spectrum)
from thermobearing.analysis.kurtogram import fast_kurtogram, select_band


#: Longest block analysed at once, samples (2^22: 87 s at 48 kHz, 350 s at 12 kHz). A longer
#: record is cut into equal blocks of this length (the last one ending at the record's end, so
#: every sample is used), each block goes through the whole chain (DRS, CPW, kurtogram, SES) and
#: the kurtosis maps and the SES are averaged over the blocks: an averaged estimator in memory
#: bounded by the block (about 100 bytes per sample of one block, plus the record itself), whatever
#: the record length. A record no longer than this (or than the resolution asked needs) is one
#: block, analysed exactly as before.
BLOCK_SAMPLES = 2 ** 22


def block_spectra(x, fs, s, n_block, top, fmax, shaft_Hz):
    """Kurtogram and SES (method -> (band, f, S)) of ``x``, averaged over blocks of ``n_block`` samples."""
    n_blocks = math.ceil(x.size / n_block)
    # Both follow the record, not one sampling rate (Settings.signal_band_dB, drs_revolutions): the
    # whole-band SES stops where the record's empty top band begins (one edge for every block,
    # from the first), and the DRS window spans a number of shaft revolutions.
    edge = signal_band(x[:n_block], fs, depth_dB=s.signal_band_dB)
    drs_window = 2 ** max(4, round(math.log2(s.drs_revolutions * fs / shaft_Hz)))
    prep = (edge, drs_window)
    # The kurtogram's band, too, lies within the occupied band: a band reaching into the empty one
    # demodulates whitened noise with the signal.
    starts = np.linspace(0, x.size - n_block, n_blocks).round().astype(int) if n_blocks > 1 else [0]
    # One scale for every block (thresholds are ratios; unit peak keeps fourth powers finite); a
    # single block finds its own, as it always did.
    mean = float(x.mean())
    scale = max(float(x.max()) - mean, mean - float(x.min())) if n_blocks > 1 else None  # no full-size temporaries
    kgs, sums = [], {}
    for i0 in starts:
        kg, runs = one_block(x[i0:i0 + n_block], fs, s, top, fmax, scale, prep)
        kgs.append(kg)
        for name, (sig, band) in runs.items():
            if name == "kurtogram":
                continue  # its band is the averaged kurtogram's, known after the last block
            f, S = squared_envelope_spectrum(sig, fs, band)
            sums[name] = (band, f, sums[name][2] + S if name in sums else S)
        if n_blocks > 1:
            del runs, sig  # the next block is computed before these names would be rebound
    if len(kgs) == 1:
        kg = kgs[0]
        f, S = squared_envelope_spectrum(runs["kurtogram"][0], fs, kg.band_Hz)
        return kg, {"raw": sums["raw"], "cpw": sums["cpw"], "kurtogram": (kg.band_Hz, f, S)}
    kmap = np.mean([k.kurtosis for k in kgs], axis=0)
    fc, bw, lv, kbest = select_band(kmap, kgs[0].n_bands, kgs[0].levels, fs,
                                    min_bandwidth_Hz=s.min_band_factor * top,
                                    min_frequency_Hz=s.kurtogram_min_factor * fmax,
                                    max_frequency_Hz=min(s.kurtogram_max_fraction * fs / 2, edge))
    kg = dataclasses.replace(kgs[0], kurtosis=kmap, centre_Hz=fc, bandwidth_Hz=bw, level=lv, kurtosis_max=kbest)
    total = None
    for i0 in starts:  # the kurtogram band is now known: its SES, block by block (recomputed, not stored)
        _, runs = one_block(x[i0:i0 + n_block], fs, s, top, fmax, scale, prep, kurtogram=False)
        f, S = squared_envelope_spectrum(runs["kurtogram"][0], fs, kg.band_Hz)
        total = S if total is None else total + S
        del runs
    out = {name: (band, f, S / n_blocks) for name, (band, f, S) in sums.items() if name in ("raw", "cpw")}
    out["kurtogram"] = (kg.band_Hz, f, total / n_blocks)
    return kg, {k: out[k] for k in ("raw", "cpw", "kurtogram")}


def one_block(x, fs, s, top, fmax, scale, prep, kurtogram=True):
    """Pre-processing, DRS/CPW and kurtogram of one block: (Kurtogram or None, method -> (signal, band))."""
    # Trim to the longest 5-smooth length (a few samples at most): FFTs of a length with a large
    # prime factor (CWRU: 121991 = 43 x 2837) are several times slower.
    n_fast = x.size
    while _fft.next_fast_len(n_fast, real=True) != n_fast:
        n_fast -= 1
    # The least-squares line, not only the mean, is removed (Settings.detrend): a sensor's offset
    # and slow drift carry no bearing information.
    x = _sig.detrend(x[:n_fast], type="linear") if s.detrend else x[:n_fast] - x[:n_fast].mean()
    # Every threshold is a ratio: work at unit peak so that 1e-160 g is as good as 1 g (fourth
    # powers of the kurtogram underflow otherwise). The SES kept in the result are those of the
    # signal at unit peak (the pre-whitened ones carry no unit anyway).
    scale = float(np.max(np.abs(x))) if scale is None else scale
    x = x / scale if scale > 0 else x
    # Every step below is circular (FFT): the jump from the last sample back to the first would be
    # an impulse, which pre-whitening magnifies into the most impulsive band of the kurtogram.
    # A short Tukey taper brings both ends smoothly to zero.
    x = x * _sig.windows.tukey(x.size, 2 * s.edge_taper)
    edge, drs_window = prep
    y3 = cepstral_prewhitening(discrete_random_separation(x, fs, window=drs_window)[0] if s.drs else x)
    # The demodulation band must lie above the envelope frequencies searched (fmax): a band reaching
    # down into them holds the shaft-rate harmonics and the fault lines themselves as base-band
    # content, whose squared envelope is their beat, not a modulation of a resonance.
    if not kurtogram:  # second pass of a long record: only the pre-whitened block is needed
        return None, {"kurtogram": (y3, None)}
    kg = fast_kurtogram(y3, fs, min_bandwidth_Hz=s.min_band_factor * top,
                        min_frequency_Hz=s.kurtogram_min_factor * fmax,
                        max_frequency_Hz=min(s.kurtogram_max_fraction * fs / 2, edge))
    runs = {"raw": (x, (0.0, edge)), "cpw": (cepstral_prewhitening(x) if s.drs else y3, (0.0, edge)),
            "kurtogram": (y3, None if kg is None else kg.band_Hz)}
    return kg, runs
