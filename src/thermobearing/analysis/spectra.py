"""Spectra of simulated ring velocities, as analysed in the paper (docs/model.rst §8).

scipy.signal-style functions (arrays in, ``fs_Hz=``, plain results out) and :func:`features`, the
per-run summary that reproductions and sweeps tabulate.
"""
from __future__ import annotations

import numpy as np
from scipy import signal, stats

from thermobearing.analysis.checks import check_fs, check_int, check_signal, check_window, short_repr
from thermobearing.errors import InputError  # a ValueError too, and one line for the command line

#: The paper's analysis: 2001 samples at 2500 Hz, rectangular window (docs/model.rst §8).
PAPER_FS_HZ = 2500.0
PAPER_N_FFT = 2001
#: Envelope estimator band (docs/model.rst §8, step 1), Hz.
ENVELOPE_BAND_HZ = (2000.0, 12000.0)
#: Harmonics summed by the reproduction's envelope estimator (the diagnosis also asks for >= 3).
ENVELOPE_HARMONICS = 3
#: Raw-spectrum defect band relative to the fixed-ring defect frequency: a backward spin raises
#: it (up to +4 % at 600 K in the paper), a forward spin lowers it slightly.
DEFECT_BAND_REL = (-0.02, 0.06)


def amplitude_spectrum(x, fs_Hz=1.0, *, n=None, window="boxcar", nfft=None, axis=-1):
    """One-sided amplitude spectrum of the last ``n`` samples, mean removed, in the unit of ``x``.

    A sinusoid of amplitude a on a bin reads a: the window's coherent gain is divided out. The
    default rectangular window with ``n = 2001`` is the paper's analysis (docs/model.rst §8); a
    Hann window (``window="hann"``) suits measured signals, whose lines fall between bins.

    Parameters
    ----------
    x : array_like
        Signal, any physical unit.
    fs_Hz : float
        Sampling rate, Hz.
    n : int, optional
        Number of samples analysed, the last ones; default all.
    window : str or tuple
        Any :func:`scipy.signal.get_window` window; default ``"boxcar"`` (rectangular).
    nfft : int, optional
        FFT length (zero padding); default ``n``.
    axis : int
        Time axis.

    Returns
    -------
    f : ndarray
        Frequencies, Hz.
    A : ndarray
        Amplitudes, unit of ``x``.

    Examples
    --------
    >>> t = np.arange(1000) / 1000.0
    >>> f, A = amplitude_spectrum(3.0 * np.sin(2 * np.pi * 50 * t), 1000.0, window="hann")
    >>> round(float(A[50]), 3)
    3.0
    """
    fs_Hz = check_fs(fs_Hz)
    x = np.moveaxis(check_signal(x, axis=axis, min_samples=2), axis, -1)
    if n is None:
        n = x.shape[-1]
    n = check_int(n, "n", 2, x.shape[-1], allowed=f"an integer between 2 and the {x.shape[-1]} samples available")
    seg = x[..., -n:]
    seg = seg - seg.mean(axis=-1, keepdims=True)
    w = check_window(window, n)
    nfft = n if nfft is None else check_int(nfft, "nfft", 2)
    amp = np.abs(np.fft.rfft(seg * w, n=nfft, axis=-1)) * (2.0 / w.sum())
    amp[..., 0] /= 2  # the mean is counted once, not twice (zero here: it was removed)
    return np.fft.rfftfreq(nfft, 1.0 / fs_Hz), np.moveaxis(amp, -1, axis)


def peak_in_band(freqs, amps, lo_Hz, hi_Hz):
    """Frequency and amplitude of the largest bin in [lo_Hz, hi_Hz]."""
    sel = np.flatnonzero((freqs >= lo_Hz) & (freqs <= hi_Hz))
    if sel.size == 0:
        df = freqs[1] - freqs[0] if freqs.size > 1 else float("nan")
        raise InputError(f"band [{lo_Hz:g}, {hi_Hz:g}] Hz holds no spectral bin: the record is too short "
                         f"for this resolution (bin {df:.3g} Hz); simulate longer")
    k = sel[np.argmax(amps[sel])]
    return float(freqs[k]), float(amps[k])


def peak_near(freqs, amps, f0_Hz, bins=1):
    """Largest bin within +-``bins`` of the bin nearest ``f0_Hz``: (frequency, amplitude)."""
    df = freqs[1] - freqs[0]
    k0 = int(round(f0_Hz / df))
    lo, hi = max(k0 - bins, 0), min(k0 + bins, freqs.size - 1)
    k = lo + int(np.argmax(amps[lo:hi + 1]))
    return float(freqs[k]), float(amps[k])


def envelope_spectrum(x, fs_Hz, band_Hz=ENVELOPE_BAND_HZ, fs_out_Hz=PAPER_FS_HZ, n=PAPER_N_FFT):
    """Hilbert-envelope spectrum of the band-passed signal (docs/model.rst §8 estimator, steps 1-3).

    Band-pass (4th-order Butterworth, zero phase), Hilbert envelope, polyphase decimation to
    ``fs_out_Hz`` (which must divide ``fs_Hz``), amplitude spectrum of the last ``n`` samples.
    """
    lo, hi = band_Hz
    if not 0 < lo < hi < fs_Hz / 2:
        raise InputError(f"band_Hz = {band_Hz} is not allowed: need 0 < low < high < fs_Hz/2 = {fs_Hz / 2:g}")
    factor = fs_Hz / fs_out_Hz
    if abs(factor - round(factor)) > 1e-9:
        raise InputError(f"fs_out_Hz = {fs_out_Hz:g} is not allowed: must divide fs_Hz = {fs_Hz:g}")
    sos = signal.butter(4, [lo, hi], btype="bandpass", fs=fs_Hz, output="sos")
    env = np.abs(signal.hilbert(signal.sosfiltfilt(sos, np.asarray(x, dtype=float))))
    env = signal.resample_poly(env, 1, int(round(factor)), window=("kaiser", 8.0), padtype="line")
    return amplitude_spectrum(env, fs_out_Hz, n=min(n, env.size))


def envelope_defect_frequency(x, fs_Hz, expected_Hz, band_Hz=ENVELOPE_BAND_HZ, fs_out_Hz=PAPER_FS_HZ,
                              n=PAPER_N_FFT, search_bins=3, harmonics=1):
    """Defect frequency from the envelope spectrum, searched within +-``search_bins`` of ``expected_Hz``.

    ``harmonics=1`` is docs/model.rst §8's estimator: the largest bin. With ``harmonics=H`` the
    candidate bin b maximises A(b) + A(2b) + ... + A(Hb): a defect makes a harmonic series while
    rattling noise does not, so the sum is robust where one line is buried (docs/diagnosis.rst §2,
    step 5 reads harmonics too). Returns (frequency in Hz, amplitude of the fundamental bin).
    """
    f, a = envelope_spectrum(x, fs_Hz, band_Hz, fs_out_Hz, n)
    if harmonics < 1:
        raise InputError(f"harmonics = {harmonics} is not allowed: at least 1")
    df = f[1] - f[0]
    b0 = int(round(expected_Hz / df))
    cand = np.arange(max(b0 - search_bins, 1), min(b0 + search_bins, (a.size - 1) // harmonics) + 1)
    score = sum(a[k * cand] for k in range(1, harmonics + 1))
    b = int(cand[np.argmax(score)])
    return float(f[b]), float(a[b])


def response_variable(defect: str) -> str:
    """The velocity the paper analyses: z_i for an inner defect (Table 3), z_o for an outer one (Table 4)."""
    return "vz_outer" if defect == "outer" else "vz_inner"


def features(ds, n=None) -> dict:
    """Per-run summary: defect frequency, line amplitudes (mm/s), spin, RMS and kurtosis.

    The raw spectrum is that of docs/model.rst §8 on the last ``n`` output samples (default
    ``numerics.n_fft``, fewer if fewer lie after ``numerics.settle_time_s``) of the paper's
    response variable; ``n_analysed`` says how many. The defect line is read in the band
    :data:`DEFECT_BAND_REL` around the fixed-ring value; where the 50 kHz record is kept
    (``numerics.keep_record``) the envelope estimator is reported too, searched around the
    kinematic value of the run's mean omega_o: ``envelope_defect_frequency_Hz`` sums
    :data:`ENVELOPE_HARMONICS` harmonics, ``envelope_single_peak_Hz`` is section 8's single peak.
    Amplitudes at 1x-4x are read at the bin nearest k f_r; ``freq_kx_Hz`` is where the largest bin within +-1 bin of it lies (a line check).
    ``dominant_frequency_Hz`` is the largest line of the whole spectrum and ``peak_velocity_mm_s``
    the largest speed in the window: together they reveal a whirl of the rings in the clearance,
    as does ``mean_pedestal_force_N`` (the static load without one). ``amp_at_envelope_defect_mm_s``
    is the raw amplitude at the envelope estimate's bin.
    RMS and kurtosis (raw, normal = 3) are of the pedestal acceleration.
    """
    if not (hasattr(ds, "attrs") and hasattr(ds, "data_vars") and "time" in getattr(ds, "coords", ())
            and "pedestal_acceleration" in ds.data_vars):
        raise InputError(f"ds = {short_repr(ds)} is not allowed: the dataset of a simulation (simulate(), or "
                         "xarray.load_dataset of a file it wrote)")
    a = ds.attrs
    defect = a.get("param.defect.location", "none")
    fs_Hz = 1.0 / float(ds["time"].values[1] - ds["time"].values[0])
    n = int(a.get("param.numerics.n_fft", PAPER_N_FFT)) if n is None else n
    var = response_variable(defect)
    x = ds[var].values * 1e3  # mm/s
    # Only samples after the settling time are analysed (docs/model.rst §8-9); one output interval
    # of slack keeps the paper's 2001 samples of a 1 s run with 0.2 s settling (0.8004 s).
    settle = float(a.get("param.numerics.settle_time_s", 0.0))
    n_after = int(np.count_nonzero(ds["time"].values > settle - 1.0 / fs_Hz))
    if n_after < 16:
        raise InputError(f"only {n_after} output samples lie after the {settle:g} s settling time: "
                         "simulate longer (numerics.duration_s)")
    n = min(n, n_after)
    f, amp = amplitude_spectrum(x, fs_Hz, n=n)
    fr = float(a["shaft_Hz"])
    out = {"response": var, "n_analysed": n, "bin_Hz": float(f[1] - f[0]),
           "mean_omega_o_rpm": float(a["mean_omega_o_rpm"])}
    for k in (1, 2, 3, 4):
        out[f"freq_{k}x_Hz"] = peak_near(f, amp, k * fr, bins=1)[0]
        out[f"amp_{k}x_mm_s"] = peak_near(f, amp, k * fr, bins=0)[1]
    nb = int(a["param.bearing.n_balls"])
    gamma = float(a["param.bearing.ball_diameter_m"]) / float(a["param.bearing.pitch_diameter_m"])
    # Only a single race defect has the paper's defect line; a ball spot or several defects at once
    # (defect.location "ball", "inner+outer", ...) report NaN here (diagnose() reads those).
    if defect in ("inner", "outer"):
        kin = a["f_outer_defect_Hz"] if defect == "outer" else a["f_inner_defect_Hz"]
        fixed = nb * fr * ((1 - gamma) if defect == "outer" else (1 + gamma)) / 2
        lo, hi = fixed * (1 + DEFECT_BAND_REL[0]), fixed * (1 + DEFECT_BAND_REL[1])
        fd, ad = peak_in_band(f, amp, lo, hi)
        out.update(defect_frequency_Hz=fd, amp_defect_mm_s=ad, kinematic_defect_Hz=float(kin),
                   fixed_ring_defect_Hz=float(fixed))
        rec = f"{var}_record"
        if rec in ds:
            fs_rec = 1.0 / float(ds["time_record"].values[1] - ds["time_record"].values[0])
            fe, ae = envelope_defect_frequency(ds[rec].values, fs_rec, float(kin), fs_out_Hz=fs_Hz, n=n,
                                               harmonics=ENVELOPE_HARMONICS)
            f1, _ = envelope_defect_frequency(ds[rec].values, fs_rec, float(kin), fs_out_Hz=fs_Hz, n=n)
            out.update(envelope_defect_frequency_Hz=fe, envelope_defect_amp_mm_s=ae * 1e3,
                       envelope_single_peak_Hz=f1,
                       # the raw line at the envelope's frequency: amplitude and frequency of one line
                       amp_at_envelope_defect_mm_s=float(amp[int(round(fe / (f[1] - f[0])))]))
    else:
        out.update(defect_frequency_Hz=float("nan"), amp_defect_mm_s=float("nan"),
                   kinematic_defect_Hz=float("nan"), fixed_ring_defect_Hz=float("nan"))
    out["dominant_frequency_Hz"], out["dominant_amp_mm_s"] = peak_in_band(f, amp, f[1], f[-1])
    out["peak_velocity_mm_s"] = float(np.max(np.abs(x[-n:])))
    if "pedestal_force" in ds:
        out["mean_pedestal_force_N"] = float(np.mean(ds["pedestal_force"].values[-n:]))
    acc = ds["pedestal_acceleration"].values[-n:]
    out["rms_acceleration_m_s2"] = float(np.sqrt(np.mean((acc - acc.mean()) ** 2)))
    out["kurtosis_acceleration"] = float(stats.kurtosis(acc, fisher=False))
    return out
