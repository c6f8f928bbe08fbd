"""Ball-fault evidence beyond the diagnosis's three SES, on the CWRU fan-end ball records.

Usage: ``python benchmarks/bench_ball_evidence.py [--data DIR] [--records 282 284 ...] [--noise N]``

The measurement behind docs/diagnosis.rst §5, "Ball faults": whether an established method finds
significant ball-fault evidence where the diagnosis's raw, CPW and DRS + kurtogram SES find none.
Each record (the fan-end channel, the 6203-2RS at the file's speed) goes through the diagnosis's own
pre-processing (``diagnosis.blocks.one_block``: unit peak, edge taper, DRS, cepstral
pre-whitening), then three spectra are searched for the ball family with the diagnosis's own
detector and p-values (``evidence.family_evidence``, ``significance.line_p_value`` and
``combined_p_value``; window ``slip`` + ``speed_uncertainty``):

* **SES** of the CPW and the DRS + kurtogram method, as ``diagnose`` computes them;
* **EES**, the enhanced envelope spectrum: the Welch-type cyclic modulation spectrum (the STFT
  estimator that Antoni's fast spectral correlation computes quickly; Antoni, Xin & Hamzaoui,
  MSSP 92 (2017) 248-277), normalised into the cyclic spectral coherence and averaged over the
  spectral frequencies 0.8-5.4 kHz (``scipy.signal.ShortTimeFFT``, Hann of 64 samples, hop 8).
  Its bins are averages over correlated bands, not Rayleigh amplitudes, so its p-values from the
  SES noise model are not calibrated; its prominences are compared with white noise instead;
* **band search** (the IESFOgram idea, Mauricio, Smith, Randall, Antoni & Gryllias, MSSP 144
  (2020) 106891: choose the band that maximises the target family's cyclic content): the SES of
  every band of the 1/3-binary kurtogram tree at least 3 x 2 x BSF wide (so that three harmonics
  of 2 x BSF are demodulated), from 150 Hz to the signal band's edge, including the bands below
  the kurtogram's; the smallest p over the bands and its Bonferroni correction (x the number of
  bands), for the 2 x BSF comb (3 harmonics, +-FTF sidebands), the BSF comb (5 harmonics), the
  cage comb (``cage_harmonics`` harmonics) and a 10-harmonic cage comb (the load-zone gating of a
  short duty cycle has many harmonics).

``--window W`` repeats the band search with a first-harmonic window of relative half-width W (a
ball slipping more than the races); ``--coherence-at HZ ...`` prints, per STFT band, the cyclic
spectral coherence at those cyclic frequencies over its local median (where a cyclic line lives in
spectral frequency).

Each figure is given for ``--noise`` white-noise records (10 s at 12 kHz, the 6203-2RS at
1797 rpm) too: what noise alone gives through the same chain. The diagnosis's levels are printed
at the end (a family: ``false_alarm`` / 6 per test; the cage comb: ``cage_false_alarm`` / 2).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import os
from pathlib import Path

import numpy as np
from scipy import signal as _sig

from thermobearing.analysis.envelope import signal_band, squared_envelope_spectrum
from thermobearing.analysis.kurtogram import kurtogram_levels
from thermobearing.diagnosis.blocks import one_block
from thermobearing.diagnosis.evidence import family_evidence, running_floor
from thermobearing.diagnosis.levels import cage_alpha, family_alpha
from thermobearing.diagnosis.settings import DEFAULTS
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.io.readers import read_signal
from thermobearing.model.catalogue import get_bearing
from thermobearing.model.kinematics import bearing_frequencies

DATA = Path(os.environ.get("THERMOBEARING_DATA") or Path(__file__).resolve().parents[1].parent / "shared" / "data")
BALL_RECORDS = ("282", "284", "290", "292", "286", "288")
EES_BAND_HZ = (800.0, 5400.0)


def prewhitened(x, fs, rpm, s=DEFAULTS):
    """The DRS + CPW signal of the diagnosis (one block), and the signal band's edge, Hz."""
    b = get_bearing("6203-2RS")
    q = bearing_frequencies(b, rpm, 0.0)
    top = max(q.bpfo_Hz, q.bpfi_Hz, q.bdf_Hz)
    fmax = (s.n_harmonics + 1.5) * top * (1 + s.slip + s.speed_uncertainty) + rpm / 60
    edge = signal_band(x, fs, depth_dB=s.signal_band_dB)
    drs_window = 2 ** max(4, round(math.log2(s.drs_revolutions * fs / (rpm / 60))))
    _, runs = one_block(np.asarray(x, dtype=float), fs, s, top, fmax, None, (edge, drs_window))
    return runs["kurtogram"][0], edge


def enhanced_envelope_spectrum(y, fs, band_Hz=EES_BAND_HZ, nperseg=64, hop=8):
    """(cyclic frequencies Hz, EES): the cyclic spectral coherence magnitude of the Welch-type
    cyclic modulation spectrum, averaged over the spectral frequencies in ``band_Hz``."""
    stft = _sig.ShortTimeFFT(_sig.windows.hann(nperseg, sym=False), hop, fs)
    P = np.abs(stft.stft(y, p0=0, p1=(y.size - nperseg) // hop + 1)) ** 2   # (frequency, frame)
    f = stft.f
    keep = (f >= band_Hz[0]) & (f <= band_Hz[1])
    P = P[keep]
    mean = P.mean(axis=1, keepdims=True)
    C = np.fft.rfft(P - mean, axis=1) / P.shape[1]
    alpha = np.fft.rfftfreq(P.shape[1], hop / fs)
    return alpha, (np.abs(C) / mean).mean(axis=0)


def families(q, s=DEFAULTS):
    """name -> (fundamental Hz, sideband Hz, harmonics searched)."""
    return {"2xBSF": (q.bdf_Hz, abs(q.ftf_Hz), s.n_harmonics), "BSF": (q.bsf_Hz, abs(q.ftf_Hz), s.n_harmonics),
            "FTF": (abs(q.ftf_Hz), 0.0, s.cage_harmonics)}


def search(f, S, fam, fr, tol, s=DEFAULTS, floor=None):
    """The diagnosis's comb search for one family in one spectrum: FamilyEvidence."""
    f0, sb, nh = fam
    floor = running_floor(S, max(31, s.floor_width_Hz_per_shaft * fr / (f[1] - f[0]))) if floor is None else floor
    st = dataclasses.replace(s, n_harmonics=nh, min_harmonics=min(s.min_harmonics, nh))
    return family_evidence(f, S, floor, fault="ball", fundamental_Hz=f0, sideband_Hz=sb, shaft_Hz=fr, tolerance=tol,
                           settings=st)


def lines_summary(ev, null_dB=None):
    """(1x prominence dB, best harmonic order, its dB, best sideband dB, significant harmonics, p,
    empirical p of the best harmonic).

    ``null_dB``: prominences of the spectrum's own bins, the empirical noise law of a spectrum whose
    bins are not Rayleigh (the EES): the best harmonic's p is then the chance that the largest of
    its window's bins reaches its prominence when each bin exceeds it as often as the record's
    bins do, 1 - (1 - fraction)^W (NaN without ``null_dB``)."""
    h = [ln for ln in ev.lines if ln.kind == "harmonic"]
    sb = [ln.prominence_dB for ln in ev.lines if ln.kind != "harmonic"]
    best = max(h, key=lambda ln: ln.prominence_dB)
    p_emp = math.nan
    if null_dB is not None:
        frac = max(float(np.mean(null_dB >= best.prominence_dB)), 1.0 / null_dB.size)
        p_emp = float(-math.expm1(max(best.window_bins, 1) * math.log1p(-min(frac, 1 - 1e-12))))
    return (h[0].prominence_dB, best.order, best.prominence_dB, max(sb) if sb else math.nan, ev.n_significant,
            ev.p_value, p_emp)


def band_search(y, fs, edge, q, fr, tol, s=DEFAULTS):
    """Smallest p over the tree's bands of each family: name -> (p, band, n significant, 1x dB, measured
    ratio), and the number of bands."""
    fams = {"2xBSF": (q.bdf_Hz, abs(q.ftf_Hz), 3), "BSF": (q.bsf_Hz, abs(q.ftf_Hz), 5),
            "FTF": (abs(q.ftf_Hz), 0.0, s.cage_harmonics), "FTF x10": (abs(q.ftf_Hz), 0.0, 10)}
    best, n = {}, 0
    for _, nb in kurtogram_levels(6):
        bw = fs / 2 / nb
        if bw < 3 * q.bdf_Hz:
            continue
        for i in range(nb):
            lo, hi = i * bw, (i + 1) * bw
            if lo < 150.0 or hi > edge:
                continue
            n += 1
            f, S = squared_envelope_spectrum(y, fs, (lo, hi))
            keep = f <= bw
            f, S = f[keep], S[keep]
            floor = running_floor(S, max(31, s.floor_width_Hz_per_shaft * fr / (f[1] - f[0])))
            for name, fam in fams.items():
                if (fam[2] + 1.5) * fam[0] * (1 + tol) + fam[1] > f[-1]:
                    continue
                ev = search(f, S, fam, fr, tol, s, floor)
                if name not in best or ev.p_value < best[name][0]:
                    best[name] = (ev.p_value, (lo, hi), ev.n_significant, ev.fundamental_dB, ev.ratio)
    return best, n


def measure(x, fs, rpm, s=DEFAULTS, window=None):
    """Every figure of the table for one record: dict. ``window``: relative half-width of the band
    search's first-harmonic window (default ``slip`` + ``speed_uncertainty``, as the diagnosis)."""
    fr = rpm / 60
    q = bearing_frequencies(get_bearing("6203-2RS"), rpm, 0.0)
    tol = s.slip + s.speed_uncertainty
    y, edge = prewhitened(x, fs, rpm, s)
    alpha, E = enhanced_envelope_spectrum(y, fs)
    keep = (alpha <= 1000.0)
    alpha, E = alpha[keep], E[keep]
    floor = running_floor(E, max(31, s.floor_width_Hz_per_shaft * fr / (alpha[1] - alpha[0])))
    null_dB = 20 * np.log10(E[alpha > 5.0] / floor[alpha > 5.0])  # above the taper's leakage near 0 Hz
    out = {"EES": {k: lines_summary(search(alpha, E, fam, fr, tol, s, floor), null_dB)
                   for k, fam in families(q, s).items()}}
    out["tree"], out["n_bands"] = band_search(y, fs, edge, q, fr, tol if window is None else window, s)
    return out


def coherence_by_band(x, fs, rpm, alphas_Hz, s=DEFAULTS, nperseg=64, hop=8):
    """Per STFT band: the cyclic spectral coherence at each of ``alphas_Hz`` (the largest within
    +-3 bins) over its median within +-20 Hz, dB; (band centres Hz, array (alphas, bands))."""
    y, _ = prewhitened(x, fs, rpm, s)
    stft = _sig.ShortTimeFFT(_sig.windows.hann(nperseg, sym=False), hop, fs)
    P = np.abs(stft.stft(y, p0=0, p1=(y.size - nperseg) // hop + 1)) ** 2
    keep = (stft.f > 0) & (stft.f < fs / 2)
    P = P[keep]
    mean = P.mean(axis=1, keepdims=True)
    coh = np.abs(np.fft.rfft(P - mean, axis=1)) / P.shape[1] / mean
    d_alpha = fs / hop / P.shape[1]
    rows = []
    for a in alphas_Hz:
        i0 = int(round(a / d_alpha))
        i = i0 - 3 + int(np.argmax(coh.mean(axis=0)[i0 - 3:i0 + 4]))
        w = int(round(20.0 / d_alpha))
        rows.append(20 * np.log10(coh[:, i] / np.median(coh[:, max(i - w, 1):i + w], axis=1)))
    return stft.f[keep], np.array(rows)


def ses_of_diagnosis(sig, s=DEFAULTS):
    """The CPW and kurtogram SES of ``diagnose``: verdict, level and method -> (band, family summaries)."""
    d = diagnose(sig, settings=s)
    fr = sig.speed_rpm / 60
    q = bearing_frequencies(get_bearing("6203-2RS"), sig.speed_rpm, 0.0)
    tol = s.slip + s.speed_uncertainty
    res = {}
    for name in ("cpw", "kurtogram"):
        m = d.methods[name]
        res[name] = (m.band_Hz, {k: lines_summary(search(m.f_Hz, m.ses, fam, fr, tol, s, m.floor))
                                 for k, fam in families(q, s).items()})
    return d.verdict, d.level, res


def fmt_lines(summary):
    return "; ".join(f"{k} 1x {v[0]:.1f}, best {v[1]}x {v[2]:.1f}" + (f", sb {v[3]:.1f}" if v[3] == v[3] else "")
                     + f" dB, n={v[4]}, p={v[5]:.2g}" + (f", empirical p {v[6]:.2g}" if v[6] == v[6] else "")
                     for k, v in summary.items())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=DATA)
    ap.add_argument("--records", nargs="*", default=list(BALL_RECORDS))
    ap.add_argument("--noise", type=int, default=30, help="white-noise records for the reference (0: none)")
    ap.add_argument("--window", type=float, default=None,
                    help="relative half-width of the band search's first window (default slip + speed_uncertainty)")
    ap.add_argument("--coherence-at", type=float, nargs="*", default=[], metavar="HZ",
                    help="also print, per STFT band, the cyclic spectral coherence at these cyclic frequencies")
    args = ap.parse_args(argv)
    s = DEFAULTS
    for rec in args.records:
        sig = read_signal(args.data / "cwru_fan_end" / f"{rec}.mat", channel="FE")
        verdict, level, ses = ses_of_diagnosis(sig, s)
        m = measure(sig.samples, sig.fs_Hz, sig.speed_rpm, s, args.window)
        print(f"== {rec} ({sig.speed_rpm:g} rpm): diagnosis {verdict} ({level})")
        for name, (band, summ) in ses.items():
            print(f"  SES {name} {band[0]:.0f}-{band[1]:.0f} Hz: {fmt_lines(summ)}")
        print(f"  EES {EES_BAND_HZ[0]:.0f}-{EES_BAND_HZ[1]:.0f} Hz: {fmt_lines(m['EES'])}")
        n = m["n_bands"]
        print(f"  band search ({n} bands): " + "; ".join(
            f"{k} p={v[0]:.2g} (x{n}: {min(1.0, v[0] * n):.2g}) in {v[1][0]:.0f}-{v[1][1]:.0f} Hz, n={v[2]}, "
            f"1x {v[3]:.1f} dB, ratio {v[4]:.3f}" for k, v in m["tree"].items()))
        if args.coherence_at:
            bands, rows = coherence_by_band(sig.samples, sig.fs_Hz, sig.speed_rpm, args.coherence_at, s)
            for a, row in zip(args.coherence_at, rows):
                print(f"  coherence at {a:g} Hz over its local median, dB, per band: "
                      + " ".join(f"{b:.0f}:{v:.0f}" for b, v in zip(bands, row)))
    if args.noise:
        rows = [measure(np.random.default_rng(seed).standard_normal(120000), 12000.0, 1797.0, s, args.window)
                for seed in range(args.noise)]
        print(f"== white noise, {args.noise} records (10 s, 12 kHz, 6203-2RS at 1797 rpm)")
        for k in rows[0]["EES"]:
            sbs = [r["EES"][k][3] for r in rows if r["EES"][k][3] == r["EES"][k][3]]
            print(f"  EES {k}: largest 1x {max(r['EES'][k][0] for r in rows):.1f} dB, largest harmonic "
                  f"{max(r['EES'][k][2] for r in rows):.1f} dB" + (f", largest sideband {max(sbs):.1f} dB" if sbs else "")
                  + f", smallest empirical p {min(r['EES'][k][6] for r in rows):.2g}")
        for k in rows[0]["tree"]:
            ps = sorted(r["tree"][k][0] for r in rows)
            print(f"  band search {k}: smallest p {ps[0]:.2g}, second {ps[1]:.2g} "
                  f"(x{rows[0]['n_bands']}: {min(1.0, ps[0] * rows[0]['n_bands']):.2g})")
    print(f"levels: a family {family_alpha(s):.3g} per test (false_alarm / 6), the cage comb {cage_alpha(s):.3g} "
          "(cage_false_alarm / 2)")


if __name__ == "__main__":
    main()
