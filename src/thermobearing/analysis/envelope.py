"""Spectra and pre-processing for bearing diagnostics, scipy.signal style (arrays in, plain arrays out).

docs/diagnosis.rst §2, after Randall & Antoni, "Rolling element bearing diagnostics -- a tutorial",
MSSP 25 (2011) 485-520:

* :func:`squared_envelope_spectrum` -- SES of the band-passed analytic signal (step 4);
* :func:`cepstral_prewhitening` -- CPW (step 2; Sawalhi & Randall, Borghesani et al. MSSP 2013);
* :func:`discrete_random_separation` -- DRS (step 2; Antoni & Randall, MSSP 18 (2004) 89-101);
* :func:`signal_band` -- the band the record's spectrum occupies over an empty top band (§5).

The amplitude spectrum is :func:`thermobearing.analysis.spectra.amplitude_spectrum`.
All functions take ``fs_Hz`` in Hz and work along ``axis``; units are kept (no normalisation).
"""
from __future__ import annotations

import numpy as np
import scipy.fft as _fft
from scipy import ndimage as _ndi
from scipy import signal as _sig

from thermobearing.analysis.checks import check_band, check_fs, check_int, check_signal
from thermobearing.errors import InputError


def _check(x, fs_Hz, axis=-1, min_samples=16):
    check_fs(fs_Hz)
    return check_signal(x, axis=axis, min_samples=min_samples)


def analytic_band(x, fs_Hz=1.0, band_Hz=None, *, axis=-1):
    """Analytic signal of ``x`` band-passed to ``band_Hz`` = (low, high) Hz (ideal FFT filter).

    ``band_Hz=None`` keeps everything but DC, i.e. the plain analytic signal.
    """
    x = np.moveaxis(_check(x, fs_Hz, axis), axis, -1)
    n = x.shape[-1]
    lo, hi = (0.0, fs_Hz / 2) if band_Hz is None else check_band(band_Hz, fs_Hz)
    # One-sided spectrum of the real signal (half the memory of a complex FFT), its kept positive
    # bins doubled into a complex spectrum that is transformed back in place: about 40 bytes per
    # sample at the peak instead of 65.
    X = _fft.rfft(x, axis=-1)
    f = _fft.rfftfreq(n, 1.0 / fs_Hz)
    keep = (f > lo) & (f <= hi) & (f > 0)
    if n % 2 == 0:
        keep[-1] = False  # the Nyquist bin is not a positive frequency of the full FFT
    Z = np.zeros(x.shape[:-1] + (n,), dtype=complex)
    idx = np.flatnonzero(keep)
    Z[..., idx] = 2.0 * X[..., idx]
    del X
    return np.moveaxis(_fft.ifft(Z, axis=-1, overwrite_x=True), -1, axis)


def squared_envelope_spectrum(x, fs_Hz=1.0, band_Hz=None, *, axis=-1, nfft=None):
    """Squared envelope spectrum (SES) of ``x`` demodulated in ``band_Hz`` (docs/diagnosis.rst §2 step 4).

    The band-passed analytic signal a(t) (ideal FFT band-pass and Hilbert transform) gives the
    squared envelope abs(a(t))^2; its mean is removed and its one-sided amplitude spectrum returned
    (Randall & Antoni 2011, section 3.2: the squared envelope, not the envelope).

    Parameters
    ----------
    x : array_like
        Signal in physical units (e.g. g).
    fs_Hz : float
        Sampling rate, Hz.
    band_Hz : (float, float), optional
        Demodulation band (low, high), Hz; default the whole band.
    axis : int
        Time axis.
    nfft : int, optional
        FFT length of the spectrum (zero padding); default the signal length.

    Returns
    -------
    f : ndarray
        Frequencies, Hz.
    S : ndarray
        SES amplitude, (unit of x)^2: a squared envelope with a component b cos(2 pi f t) reads b at f.

    Examples
    --------
    >>> fs_Hz = 8000.0; t = np.arange(8000) / fs_Hz
    >>> x = (1 + 0.5 * np.cos(2 * np.pi * 40 * t)) * np.sin(2 * np.pi * 2000 * t)
    >>> f, S = squared_envelope_spectrum(x, fs_Hz, band_Hz=(1500, 2500))
    >>> int(f[np.argmax(S)])
    40
    """
    a = analytic_band(x, fs_Hz, band_Hz, axis=axis)
    e = np.multiply(a.real, a.real)
    e += np.square(a.imag)
    del a
    e -= e.mean(axis=axis, keepdims=True)
    n = e.shape[axis]
    nfft = n if nfft is None else check_int(nfft, "nfft", 2)
    S = np.abs(_fft.rfft(e, n=nfft, axis=axis)) * (2.0 / n)
    return _fft.rfftfreq(nfft, 1.0 / fs_Hz), S


def cepstral_prewhitening(x, *, axis=-1):
    """Cepstral pre-whitening (docs/diagnosis.rst §2 step 2; Randall & Antoni 2011 section 3.3).

    Sets the magnitude of the spectrum to one (the real cepstrum to zero) except at zero quefrency,
    which is kept: y = IFFT(X / abs(X) * exp(mean log abs(X))). The phase is kept, so impulses stay
    impulses; discrete components and the transfer path are flattened. Units: those of ``x``
    (the kept zero-quefrency term is the geometric-mean spectral magnitude).

    Parameters
    ----------
    x : array_like
        Signal.
    axis : int
        Time axis.

    Returns
    -------
    ndarray
        The whitened signal, same shape and unit as ``x``.
    """
    x = _check(x, 1.0, axis)
    X = _fft.rfft(x - x.mean(axis=axis, keepdims=True), axis=axis)
    mag = np.abs(X)
    tiny = np.finfo(float).tiny
    logm = np.log(np.maximum(mag, tiny))
    g = np.exp(np.mean(logm, axis=axis, keepdims=True))
    with np.errstate(invalid="ignore", divide="ignore"):
        Y = np.where(mag > tiny, X / np.maximum(mag, tiny), 0.0) * g
    # The mean was removed: its bin holds rounding residue only, whose phase (sign) is noise; set
    # to one, it would add a DC term of random sign. It stays zero.
    np.moveaxis(Y, axis, -1)[..., 0] = 0.0
    return _fft.irfft(Y, n=x.shape[axis], axis=axis)


#: Welch segments transformed at once by :func:`_welch_cross` (bounds its memory to about
#: 2 x 16 x block x nfft / 2 bytes whatever the record length).
WELCH_BLOCK = 64
#: ... and at most this many spectral bins at once (about 130 MB), whatever the window: a DRS
#: window of some shaft revolutions is long for a slow shaft at a high sampling rate.
WELCH_BINS = 2 ** 22


def _welch_cross(xd, xn, fs_Hz, nperseg, noverlap, nfft, block=WELCH_BLOCK):
    """Welch cross- and auto-spectrum of ``xd`` -> ``xn`` (Hann, no detrending), accumulated block by block.

    The same estimate as ``scipy.signal.csd(xd, xn)`` and ``welch(xd)`` (mean over the same
    segments), without their matrices of every segment's spectrum (16 bytes x nfft/2 per segment:
    about 200 bytes per sample of the record with the DRS defaults). Only the ratio of the two is
    used, so the common density scaling is left out.
    """
    step = nperseg - noverlap
    n_seg = (xd.size - noverlap) // step
    block = max(1, min(block, WELCH_BINS // (nfft // 2 + 1)))
    w = _sig.get_window("hann", nperseg)
    sdx = np.zeros(nfft // 2 + 1, dtype=complex)
    sdd = np.zeros(nfft // 2 + 1)
    segs_d = np.lib.stride_tricks.sliding_window_view(xd, nperseg)[::step][:n_seg]
    segs_n = np.lib.stride_tricks.sliding_window_view(xn, nperseg)[::step][:n_seg]
    for i in range(0, n_seg, block):
        Xd = _fft.rfft(segs_d[i:i + block] * w, n=nfft, axis=-1)
        Xn = _fft.rfft(segs_n[i:i + block] * w, n=nfft, axis=-1)
        sdx += np.einsum("ij,ij->j", Xd.conj(), Xn)
        sdd += np.einsum("ij,ij->j", Xd.conj(), Xd).real
    return _fft.rfftfreq(nfft, 1.0 / fs_Hz), sdx / n_seg, sdd / n_seg


def discrete_random_separation(x, fs_Hz=1.0, *, window=4096, delay=None, overlap=0.5, pad=8):
    """Discrete/random separation (DRS) of a 1-D signal (after Antoni & Randall, MSSP 18 (2004) 89-101).

    The transfer function H(f) = S_xd,x(f) / S_xd,xd(f) from the signal delayed by ``delay``
    samples, x_d, to the signal itself is estimated by Welch averaging (``window`` samples, Hann,
    ``overlap``). Discrete components stay coherent over the delay; random ones (bearing signals,
    which slip 1-2 %) do not, so once the pure delay is taken out, H0 = H exp(-j 2 pi f delay) is a
    smooth gain close to one at discrete frequencies and close to zero elsewhere. The discrete part
    is H0 applied to x (on the record's own FFT grid), the random part the rest.

    The delayed and undelayed Welch segments must not share samples, or the random part would be
    coherent with itself: the delay is at least one window (docs/diagnosis.rst quotes a 500-sample delay with a
    16384-sample window for the original form; that form's filter must then be truncated).

    Parameters
    ----------
    x : array_like, shape (N,)
        Signal.
    fs_Hz : float
        Sampling rate, Hz (only the frequency axis depends on it).
    window : int
        Welch segment length, samples (resolution fs_Hz / window); reduced (to a power of two) for
        records shorter than 8 windows.
    delay : int, optional
        Delay, samples; default and minimum ``window``.
    overlap : float
        Welch overlap fraction.
    pad : int
        Zero padding of each segment (FFT length ``pad * window``), so that the phase of a tone
        between bins is resolved after the delay is taken out.

    Returns
    -------
    random : ndarray
        Random (residual) part, unit of ``x``.
    discrete : ndarray
        Discrete part, unit of ``x``.
    """
    x = _check(x, fs_Hz, -1, min_samples=64)
    if x.ndim != 1:
        raise InputError(f"signal shape {x.shape} is not allowed: DRS needs one channel (1-D)")
    n = x.size
    window = int(min(window, 2 ** int(np.log2(max(n // 8, 16)))))
    delay = window if delay is None else max(int(delay), window)
    xm = x - x.mean()
    xd, xn = xm[:-delay], xm[delay:]  # x_d(n) = x(n - delay), aligned without wrap-around
    nover = int(window * overlap)
    nfft = pad * window  # fine grid: the phase of H between bins is interpolated, not guessed
    f, Sdx, Sdd = _welch_cross(xd, xn, fs_Hz, window, nover, nfft)
    with np.errstate(invalid="ignore", divide="ignore"):
        H = np.where(Sdd > 0, Sdx / Sdd, 0.0)
    H0 = H * np.exp(-2j * np.pi * f * delay / fs_Hz)
    ff = _fft.rfftfreq(n, 1.0 / fs_Hz)
    H0i = np.interp(ff, f, H0.real) + 1j * np.interp(ff, f, H0.imag)
    discrete = _fft.irfft(_fft.rfft(xm) * H0i, n=n)
    return xm - discrete, discrete


def signal_band(x, fs_Hz=1.0, *, depth_dB=40.0, n_bins=1024, smooth_bins=9):
    """Upper edge, Hz, of the band the record's spectrum occupies: where its empty top band begins.

    A record sampled faster than its content needs (an oversampling recorder, a sensor or a
    resampling filter that stops short of fs/2) ends in a band that holds the noise floor only.
    Whitening (cepstral pre-whitening) lifts that band to the level of the signal band, so a
    whole-band squared envelope spectrum of the whitened signal is then mostly noise
    (docs/diagnosis.rst §5, "Sampling rate"). This finds the band from the record itself: the
    Welch power spectral density (Hann, ``n_bins`` bins over 0-fs/2, so the edge is located to a
    few bins of fs / (2 n_bins), the Hann window's leakage) is smoothed by a running median over
    ``smooth_bins`` bins (an isolated line, an interference tone in the empty band, does not count
    as content), and the empty top band is the widest band ending at fs/2 in which every smoothed
    level stands more than ``depth_dB`` under the spectrum's highest smoothed level. The edge is
    the bottom of that band; fs/2 when the top bin itself is within ``depth_dB`` of the peak
    (content up to Nyquist). The peak, unlike a quantile, does not move when an empty band is
    added, so the same content sampled at 12 or 48 kHz gives the same edge (to a few bins).

    Parameters
    ----------
    x : array_like, shape (N,)
        Signal.
    fs_Hz : float
        Sampling rate, Hz.
    depth_dB : float
        How far under the spectral peak a band must lie, everywhere, to count as empty (a power
        density ratio; 40 dB: 1e-4). ``0`` or less: no band is empty, fs/2 is returned.
    n_bins : int
        Welch bins over 0-fs/2 (segments of 2 ``n_bins`` samples, fewer for a short record).
    smooth_bins : int
        Width of the running median, bins.

    Returns
    -------
    float
        The upper edge of the occupied band, Hz (at most fs/2).

    Examples
    --------
    >>> fs_Hz = 48000.0; t = np.arange(48000) / fs_Hz
    >>> rng = np.random.default_rng(0)
    >>> x = np.fft.irfft(np.fft.rfft(rng.standard_normal(t.size)) * (np.fft.rfftfreq(t.size, 1 / fs_Hz) < 6000))
    >>> x = x + 1e-3 * x.std() * rng.standard_normal(t.size)
    >>> 5900 < signal_band(x, fs_Hz) < 6200
    True
    """
    x = _check(x, fs_Hz, -1, min_samples=16)
    if x.ndim != 1:
        raise InputError(f"signal shape {x.shape} is not allowed: signal_band needs one channel (1-D)")
    if not depth_dB > 0:
        return fs_Hz / 2
    nper = int(min(2 * int(n_bins), 2 ** int(np.log2(max(x.size // 8, 16)))))
    x = x - x.mean()
    peak = float(np.max(np.abs(x)))
    # The depth is a ratio: at unit peak, a record in 1e-160 g has the edge it has in g (its
    # power spectral density would underflow).
    f, P = _sig.welch(x / peak if peak > 0 else x, fs_Hz, window="hann", nperseg=nper)
    level = 10.0 * np.log10(np.maximum(P, np.finfo(float).tiny))
    level = _ndi.median_filter(level, size=max(1, int(smooth_bins)), mode="nearest")
    loud = np.flatnonzero(level > level.max() - float(depth_dB))
    return float(min(f[loud[-1] + 1], fs_Hz / 2)) if loud[-1] + 1 < f.size else fs_Hz / 2
