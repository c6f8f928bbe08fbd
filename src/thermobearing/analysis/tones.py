"""Sub-bin frequency estimation of harmonic series, with its Cramér-Rao bound.

The estimator (docs/howto/creep.rst) is the periodogram maximum-likelihood estimator of a
harmonic series: the fundamental is first located on a zero-padded (8x) spectrum by the whitened
harmonic sum sum_k abs(X(k f))^2 / N_k (N_k the local noise level), then every significant harmonic
is refined on the exact discrete-time Fourier transform (a zoomed spectrum, evaluated at any
frequency rather than on bins), and the per-harmonic values f_k / k are combined with weights
k^2 eta_k (eta_k the harmonic's SNR). Why this and not bin interpolation: interpolating three FFT
bins (parabolic, Jacobsen) is biased by up to a few hundredths of a bin for a Hann window and
by more for lines that share a bin with noise or a neighbour; the DTFT maximum is unbiased at
any offset, and its variance is known in closed form, which gives an honest interval. With a
10 s record the bin is 0.1 Hz, and 1 rpm of outer-ring creep moves a 120 Hz fault line by
0.05 Hz: half a bin.

Variance. For one sinusoid of amplitude A in white noise of variance sigma^2, N samples, the
Cramér-Rao bound of the angular frequency per sample is var >= 12 / (eta N (N^2 - 1)) with
eta = A^2 / (2 sigma^2) (Rife & Boorstyn 1974; Kay, Fundamentals of statistical signal
processing I, 1993, example 3.14). Harmonics k add Fisher information k^2 eta_k. A window w
raises the variance of the periodogram maximum by c_w = N^3/12 sum w_n^2 n'^2 / (sum w_n n'^2)^2
(n' = n - centre); c_w = 1 without a window, about 1.9 for Hann. The interval uses c_w x CRB,
inflated by the scatter of the per-harmonic values when they disagree more than that allows
(Birge ratio), because real fault lines are not pure sinusoids.

Two effects the bound for one tone in white noise leaves out, and which the standard error
includes (docs/howto/creep.rst, "Honest intervals"):

* **Correlated harmonics.** The noise of a squared envelope spectrum is cyclostationary: the
  products of the impacts with the sensor noise put noise at f and f + f_def that is correlated,
  so the errors of the harmonics of one series are correlated (0.5-0.97 on the simulated records)
  and averaging them gains less than independent lines would. :meth:`Spectrum.error_correlation`
  measures the correlation of the quantity that moves each line's maximum (the imaginary part of
  the time-weighted transform in the phase of the line) off the lines, at the same offsets from
  every harmonic, and :func:`combine` uses the full covariance, also in the Birge ratio
  (r' C^-1 r, :func:`gls_chi2`). When too few offsets are free of lines the correlation is
  unknown (None): the caller takes the worst case for what it computes
  (:func:`worst_case_covariance`) and the fit says so (``HarmonicFit.correlation``).
  :func:`cross_correlation` measures it between the lines of two spectra of one record.
* **Neighbouring lines.** A second line Delta bins away moves a line's maximum by at most
  (r abs(W'(Delta)) + r^2 abs(W(Delta) W'(Delta))) / abs(W''(0)) bins (r the amplitude ratio, W the window's
  transform normalised to W(0) = 1, first order in the shift): the load-zone comb of a creeping outer
  ring puts lines of nearly the carrier's amplitude 2-5 bins away. :meth:`Spectrum.neighbour_bias`
  sums this bound over the significant local maxima within +- ``NEIGHBOUR_BINS``; it is a bias
  (the same in every noise realisation), so it enters the interval as a bound, not a variance.
"""
from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass

import numpy as np
import scipy.fft as _fft
from scipy import optimize, stats
from scipy.signal import get_window

from thermobearing.errors import InputError

#: Zero padding of the coarse search spectrum.
PAD = 8
#: Half-width of the band (in bins) over which the local noise level around a line is taken.
NOISE_HALF_BINS = 60
#: Bins either side of a line left out of its noise estimate.
GUARD_BINS = 4
#: Neighbouring lines within this many bins enter a line's interference bound.
NEIGHBOUR_BINS = 12
#: Neighbours closer than this (bins) are not resolved from the line's main lobe (Hann: 2 bins).
RESOLVED_BINS = 1.5
#: Candidate fundamentals (highest maxima of the harmonic sum) examined for the series.
CANDIDATES = 3
#: Offsets (bins) from every harmonic at which the noise correlation between harmonics is measured.
CORRELATION_BINS = (8, 60)
#: Fewest line-free offsets from which a correlation is estimated; with fewer it is unknown.
MIN_CLEAN_OFFSETS = 8
#: Eigenvalue floor (relative to the largest) of a measured correlation matrix when it is inverted
#: for the Birge statistic: its smallest eigenvalues are the least well measured.
EIGEN_FLOOR = 1e-3


def dtft(x, fs, freqs_Hz):
    """Exact discrete-time Fourier transform sum_n x_n exp(-2 pi i f n / fs) at any frequencies."""
    x = np.asarray(x, dtype=float)
    n = np.arange(x.size)
    out = np.empty(len(np.atleast_1d(freqs_Hz)), dtype=complex)
    for i, f in enumerate(np.atleast_1d(freqs_Hz)):
        out[i] = np.dot(x, np.exp(-2j * np.pi * f / fs * n))
    return out


def window_factor(w) -> float:
    """c_w: variance of the windowed periodogram maximum relative to the unwindowed one."""
    w = np.asarray(w, dtype=float)
    n = w.size
    t = np.arange(n) - (n - 1) / 2
    return float(n**3 / 12.0 * np.sum(w * w * t * t) / np.sum(w * t * t) ** 2)


def tone_crb_Hz(eta, n_samples, fs) -> float:
    """Cramér-Rao bound (standard deviation, Hz) of one tone's frequency: sqrt(12/(eta N (N^2-1))) fs/2pi."""
    eta = max(float(eta), 1e-300)
    return math.sqrt(12.0 / (eta * n_samples * (n_samples**2 - 1.0))) * fs / (2 * math.pi)


@dataclass(frozen=True)
class Line:
    """One refined spectral line."""

    order: int  # harmonic number k (or a sideband's carrier order)
    frequency_Hz: float
    amplitude: float  # peak amplitude, unit of the signal
    snr_dB: float  # 10 log10 eta, eta = A^2 / (2 sigma^2) per sample (what the bound uses)
    std_Hz: float  # sqrt(c_w) x CRB of this line
    significant: bool
    bias_Hz: float = 0.0  # bound on the shift of the maximum by significant neighbouring lines


@dataclass(frozen=True)
class HarmonicFit:
    """A harmonic series' fundamental, its standard error and the Cramér-Rao bound."""

    frequency_Hz: float
    std_Hz: float  # standard error used for intervals (window, correlation and Birge ratio included)
    crb_Hz: float  # Cramér-Rao bound of the record length and SNR (no window, no inflation)
    birge_ratio: float
    lines: tuple[Line, ...]
    bias_Hz: float = 0.0  # bound on the neighbouring lines' shift of the combined value (added to each side)
    std_independent_Hz: float = 0.0  # what the standard error would be with independent harmonics
    mean_correlation: float = 0.0  # mean correlation of the harmonics' errors (off-diagonal)
    correlation: str = "measured"  # how the standard error holds that correlation (CORRELATION_*)
    # a_k of the value on the used (significant) lines' frequencies, f = sum a_k f_k: what an
    # estimate built on this one needs to carry its covariance through
    coefficients: tuple[float, ...] = ()

    @property
    def orders(self) -> tuple[int, ...]:
        return tuple(ln.order for ln in self.lines if ln.significant)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["orders"] = list(self.orders)
        return d


class Spectrum:
    """A windowed record, its zero-padded power spectrum and exact DTFT, for line estimation."""

    def __init__(self, x, fs, window="hann"):
        x = np.asarray(x, dtype=float)
        if x.ndim != 1 or x.size < 64:
            raise InputError(f"signal of {x.size} samples is too short: at least 64 are needed")
        if not np.all(np.isfinite(x)):
            raise InputError("signal contains NaN or inf samples: only finite values are allowed")
        self.fs = float(fs)
        self.n = x.size
        self.w = get_window(window, x.size, fftbins=False)
        self.xw = (x - x.mean()) * self.w
        self.c_w = window_factor(self.w)
        self.sw, self.sw2 = float(self.w.sum()), float(np.sum(self.w**2))
        self.df = self.fs / self.n
        nfft = _fft.next_fast_len(PAD * self.n, real=True)
        self.P = np.abs(_fft.rfft(self.xw, n=nfft)) ** 2
        self.f = _fft.rfftfreq(nfft, 1.0 / self.fs)
        self.fine = self.f[1]
        self.P_bins = np.abs(_fft.rfft(self.xw)) ** 2  # unpadded: independent bins for the noise level

    @property
    def duration_s(self) -> float:
        return self.n / self.fs

    @functools.cached_property
    def _complex(self):
        """Zero-padded transforms of the windowed record and of the record weighted by time."""
        t = (np.arange(self.n) - (self.n - 1) / 2) / self.fs
        nfft = 2 * (self.f.size - 1)
        return _fft.rfft(self.xw, n=nfft), _fft.rfft(self.xw * t, n=nfft)

    def _window_transform(self, nu_bins):
        """(W, W') of the window at ``nu_bins`` (bins), normalised to W(0) = 1; W real for a symmetric window."""
        c = np.arange(self.n) - (self.n - 1) / 2
        ph = 2 * np.pi * nu_bins * c / self.n
        W = float(np.dot(self.w, np.cos(ph))) / self.sw
        dW = -2 * np.pi / self.n * float(np.dot(self.w * c, np.sin(ph))) / self.sw
        return W, dW

    @functools.cached_property
    def _curvature(self) -> float:
        """abs(W''(0)) in 1/bin^2."""
        c = np.arange(self.n) - (self.n - 1) / 2
        return (2 * np.pi / self.n) ** 2 * float(np.dot(self.w, c * c)) / self.sw

    def neighbour_bias(self, f_Hz, threshold) -> float:
        """Bound (Hz) on the shift of the maximum at ``f_Hz`` by the lines around it (see the module).

        A neighbour is a local maximum of the padded spectrum between ``RESOLVED_BINS`` and
        ``NEIGHBOUR_BINS`` bins away whose power exceeds ``threshold`` x the local noise.
        """
        N0 = self.noise(f_Hz)
        P0 = self.exact_power(f_Hz) - N0
        if P0 <= 0:
            return 0.0
        i0 = int(round(f_Hz / self.fine))
        h = int(round(NEIGHBOUR_BINS * self.df / self.fine))
        lo, hi = max(1, i0 - h), min(self.P.size - 1, i0 + h)
        seg = self.P[lo - 1:hi + 2]
        peak = (seg[1:-1] > seg[:-2]) & (seg[1:-1] >= seg[2:])
        bound = 0.0
        for j in np.flatnonzero(peak) + lo:
            nu = (self.f[j] - f_Hz) / self.df
            if abs(nu) < RESOLVED_BINS or self.P[j] <= threshold * N0:
                continue
            r = math.sqrt(max(self.P[j] - N0, 0.0) / P0)
            W, dW = self._window_transform(nu)
            bound += (r * abs(dW) + r * r * abs(W * dW)) / self._curvature
        return bound * self.df

    def error_samples(self, lines, offsets_Hz=None):
        """(U, ok): Im(exp(-i phi) Y(f + offset)) of every line at ``offsets_Hz`` (default
        ``CORRELATION_BINS`` either side) and the offsets where no line's spectrum stands out.

        ``ok`` is False where any line's spectrum exceeds its noise by the 1e-2 false-alarm
        threshold of the offsets (another line there, not noise).
        """
        X, Y = self._complex
        off = correlation_offsets_Hz(self.df) if offsets_Hz is None else np.asarray(offsets_Hz, float)
        thr = peak_threshold(off.size, 1e-2)
        U, ok = [], np.ones(off.size, bool)
        for ln in lines:
            f = ln.frequency_Hz
            phase = np.angle(dtft(self.xw, self.fs, [f])[0])
            idx = np.clip(np.round((f + off) / self.fine).astype(int), 0, X.size - 1)
            ok &= np.abs(X[idx]) ** 2 < thr * self.noise(f)
            U.append(np.imag(np.exp(-1j * phase) * Y[idx]))
        return np.array(U).reshape(len(lines), off.size), ok

    def error_correlation(self, lines) -> np.ndarray | None:
        """Correlation matrix of the frequency errors of ``lines`` (see the module), or None.

        The error of a line's maximum is proportional to Im(exp(-i phi) Y(f)), phi the line's phase
        and Y the transform of the record weighted by time. Sampled at the same offsets from every
        line, away from every line (:meth:`error_samples`), it gives the correlation that the noise
        carries from one line to the others. None when fewer than ``MIN_CLEAN_OFFSETS`` offsets are
        free of lines: the correlation is then unknown, and the caller takes the worst case for what
        it computes (:func:`worst_case_covariance`), not the identity (optimistic for a mean of
        positively correlated lines and for a difference of anti-correlated ones).
        """
        k = len(lines)
        if k < 2:
            return np.ones((k, k))
        U, ok = self.error_samples(lines)
        return correlation_of(U[:, ok])

    def power(self, freqs_Hz):
        """abs(X(f))^2 interpolated on the padded grid (for coarse searches)."""
        return np.interp(freqs_Hz, self.f, self.P, left=0.0, right=0.0)

    def exact_power(self, f_Hz) -> float:
        return float(np.abs(dtft(self.xw, self.fs, [f_Hz])[0]) ** 2)

    def noise(self, f_Hz) -> float:
        """Mean noise abs(X)^2 per bin around ``f_Hz``: median of independent bins / ln 2 (exponential law)."""
        k0 = int(round(f_Hz / self.df))
        lo, hi = max(1, k0 - NOISE_HALF_BINS), min(self.P_bins.size - 1, k0 + NOISE_HALF_BINS + 1)
        idx = np.arange(lo, hi)
        idx = idx[np.abs(idx - k0) > GUARD_BINS]
        if idx.size < 8:
            idx = np.arange(max(1, lo), hi)
        return max(float(np.median(self.P_bins[idx])) / math.log(2.0), 1e-300)

    def refine(self, f0_Hz, half_width_Hz=None):
        """Frequency of the DTFT maximum within f0 +- half_width (default half a bin)."""
        hw = self.df * 0.5 if half_width_Hz is None else half_width_Hz
        grid = np.linspace(f0_Hz - hw, f0_Hz + hw, 9)
        k = int(np.argmax(self.power(grid)))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        res = optimize.minimize_scalar(lambda f: -self.exact_power(f), bounds=(lo, hi), method="bounded",
                                       options={"xatol": self.df * 1e-4})
        return float(res.x)

    def line(self, order, f0_Hz, half_width_Hz=None, threshold=None, peak_contrast=None) -> Line:
        """Refine one line near ``f0_Hz``; its SNR eta, standard deviation and significance.

        Significant: power over ``threshold`` x the local noise and, with ``peak_contrast``, over
        ``peak_contrast`` x the power one bin either side (a Hann-windowed line: 4x there).
        """
        f = self.refine(f0_Hz, half_width_Hz)
        P = self.exact_power(f)
        N0 = self.noise(f)
        # abs(X)^2 of a line = (A sum w / 2)^2 plus noise; eta = A^2 / (2 sigma^2), sigma^2 = N0 / sum w^2.
        sig = max(P - N0, 0.0)
        A = 2.0 * math.sqrt(sig) / self.sw
        eta = 2.0 * sig * self.sw2 / (self.sw**2 * N0)
        std = math.sqrt(self.c_w) * tone_crb_Hz(eta, self.n, self.fs)
        ok = True if threshold is None else P / N0 > threshold
        if ok and peak_contrast is not None:
            # A line is a local maximum: a carrier's skirt, falling away from it, is not.
            side = max(self.exact_power(f - self.df), self.exact_power(f + self.df))
            ok = P > peak_contrast * side
        bias = self.neighbour_bias(f, threshold if threshold is not None else peak_threshold(
            2 * NEIGHBOUR_BINS, 1e-3)) if ok else 0.0
        return Line(order=int(order), frequency_Hz=f, amplitude=A, snr_dB=10 * math.log10(max(eta, 1e-30)),
                    std_Hz=std, significant=bool(ok), bias_Hz=bias)


def peak_threshold(n_cells: float, false_alarm: float) -> float:
    """abs(X)^2 / noise that noise alone exceeds with probability ``false_alarm`` in ``n_cells`` bins."""
    return -math.log(1.0 - (1.0 - false_alarm) ** (1.0 / max(n_cells, 1.0)))


def harmonic_fit(spec: Spectrum, lo_Hz, hi_Hz, n_harmonics=5, false_alarm=1e-3, min_lines=2, avoid_Hz=None,
                 guard_bins=3.0) -> HarmonicFit | None:
    """Fundamental of the strongest harmonic series with fundamental in [lo_Hz, hi_Hz].

    ``avoid_Hz``: fundamentals within ``guard_bins`` bins of a whole multiple of it are not
    candidates (the shaft comb, whose harmonics would pose as a fault series).

    Coarse: maximise the whitened harmonic sum over a grid of a tenth of the finest line width.
    Fine: each harmonic refined on the DTFT within +- half a bin of k f_coarse; a harmonic counts
    when its power exceeds the noise by the ``false_alarm`` threshold of its search window. Returns
    ``None`` when fewer than ``min_lines`` harmonics are significant (no series found).
    """
    top = spec.fs / 2 - spec.df
    ks = [k for k in range(1, n_harmonics + 1) if k * hi_Hz < top]
    if not ks:
        return None
    step = spec.df / (4 * max(ks))
    grid = np.arange(lo_Hz, hi_Hz + step, step)
    if avoid_Hz:
        near = np.abs(grid - np.round(grid / avoid_Hz) * avoid_Hz) < guard_bins * spec.df
        grid = grid[~near]
        if grid.size == 0:
            return None
    noise = {k: spec.noise(k * 0.5 * (lo_Hz + hi_Hz)) for k in ks}
    score = sum(spec.power(k * grid) / noise[k] for k in ks)
    # Candidates: the highest local maxima of the score, at least a bin apart. The series is the
    # candidate with the most significant harmonics (then the highest score): one strong line
    # with a weak second harmonic is not taken for a series whose every harmonic stands out.
    peaks = np.flatnonzero((score[1:-1] >= score[:-2]) & (score[1:-1] >= score[2:])) + 1 if score.size > 2 else \
        np.array([int(np.argmax(score))])
    cands = []
    for i in peaks[np.argsort(score[peaks])[::-1]]:
        if all(abs(grid[i] - grid[j]) > spec.df for j in cands):
            cands.append(i)
        if len(cands) == CANDIDATES:
            break
    best = None
    for i in cands:
        fc = float(grid[i])
        lines = []
        for k in ks:
            # The search window of harmonic k holds k (hi - lo) / df + 1 bins.
            thr = peak_threshold(k * (hi_Hz - lo_Hz) / spec.df + 1, false_alarm)
            lines.append(spec.line(k, k * fc, threshold=thr))
        good = [ln for ln in lines if ln.significant]
        key = (len(good), float(score[i]))
        if len(good) >= min_lines and (best is None or key > best[0]):
            best = (key, good, lines)
    if best is None:
        return None
    return combine(best[1], best[2], spec)


def correlation_offsets_Hz(df_Hz) -> np.ndarray:
    """Offsets (Hz) at which error correlations are sampled: ``CORRELATION_BINS`` bins either side."""
    a, b = CORRELATION_BINS
    return np.concatenate([np.arange(-b, -a + 1), np.arange(a, b + 1)]) * df_Hz


def correlation_of(U) -> np.ndarray | None:
    """Correlation of the rows of ``U`` (lines x clean offsets); None with fewer than
    ``MIN_CLEAN_OFFSETS`` columns (unknown)."""
    if U.shape[1] < MIN_CLEAN_OFFSETS:
        return None
    return np.atleast_2d(np.corrcoef(U))


def cross_correlation(spec_a: Spectrum, lines_a, spec_b: Spectrum, lines_b) -> np.ndarray | None:
    """Correlation (len(lines_a) x len(lines_b)) of the frequency errors of lines of two spectra of
    the same record (e.g. the squared envelope and the raw spectrum), sampled at the same offsets
    in Hz as :meth:`Spectrum.error_correlation`; None when it cannot be measured (fewer than
    ``MIN_CLEAN_OFFSETS`` offsets free of lines in both)."""
    off = correlation_offsets_Hz(max(spec_a.df, spec_b.df))
    Ua, oka = spec_a.error_samples(lines_a, off)
    Ub, okb = spec_b.error_samples(lines_b, off)
    ok = oka & okb
    R = correlation_of(np.vstack([Ua, Ub])[:, ok])
    return None if R is None else R[:len(lines_a), len(lines_a):]


def worst_case_covariance(sd, signs=None) -> np.ndarray:
    """The covariance that maximises the variance of sum a_i x_i given only the standard deviations
    ``sd`` of the x_i and the signs of the a_i: rho_ij = sign(a_i) sign(a_j) (Cauchy-Schwarz,
    abs(cov_ij) <= sd_i sd_j), giving var = (sum abs(a_i) sd_i)^2. ``signs`` default all +1 (a
    weighted mean: full positive correlation); a difference f_up - f_dn takes -1 for f_dn
    (full anti-correlation)."""
    sd = np.asarray(sd, float)
    s = sd if signs is None else sd * np.sign(np.asarray(signs, float))
    return np.outer(s, s)


def gls_chi2(vals, C) -> float:
    """min_f (v - f 1)' C^-1 (v - f 1): the chi-square of values with covariance ``C`` about their
    common mean (n - 1 degrees of freedom). The inverse is taken on the correlation matrix with its
    eigenvalues floored at ``EIGEN_FLOOR`` x the largest (a measured correlation near 1 is
    near-singular, and its smallest eigenvalues are the least well measured)."""
    v = np.asarray(vals, float)
    v = v - v.mean()  # the statistic does not change with a common shift; this keeps its precision
    d = np.sqrt(np.diag(C))
    R = C / np.outer(d, d)
    lam, V = np.linalg.eigh(0.5 * (R + R.T))
    lam = np.maximum(lam, EIGEN_FLOOR * max(float(lam.max()), 1e-300))
    Ri = (V / lam) @ V.T
    z, one = v / d, 1.0 / d
    a, bb, c = float(z @ Ri @ z), float(one @ Ri @ z), float(one @ Ri @ one)
    return max(a - bb * bb / c, 0.0)


#: How a standard error holds the correlation of the lines' errors (``HarmonicFit.correlation``).
CORRELATION_MEASURED = "measured"
CORRELATION_WORST = "unknown (too few line-free offsets): worst case taken"


def combine(good, lines, spec: Spectrum, covariance=None, correlation=CORRELATION_MEASURED) -> HarmonicFit:
    """Weighted mean of f_k / k with weights k^2 / std_k^2; honest standard error and bias bound.

    The standard error is sqrt(w' C w) with C = rho_kl std_k std_l, rho the correlation of the
    harmonics' errors (:meth:`Spectrum.error_correlation`; ``covariance`` (Hz^2, of the values
    f_k / k) replaces C when given, ``correlation`` then says how it was obtained), never below the
    independent form. When the correlation cannot be measured it is taken as 1 between every pair
    (the worst case for a mean with positive weights, :func:`worst_case_covariance`) and
    ``correlation`` says so. The standard error is inflated by the Birge ratio
    sqrt(chi2 / (n - 1)) when the harmonics scatter more than C allows: chi2 = r' C^-1 r about
    their common mean (:func:`gls_chi2`) with a measured C; with the worst-case C (rank one, which
    allows no scatter at all) the diagonal chi2 sum r_k^2 / std_k^2. The bias bound is the weighted
    mean of the harmonics' neighbour bounds bias_k / k, taken as fully correlated (the worst case).
    """
    vals = np.array([ln.frequency_Hz / ln.order for ln in good])
    sd = np.array([ln.std_Hz / ln.order for ln in good])
    b = np.array([ln.bias_Hz / ln.order for ln in good])
    w = 1.0 / sd**2
    w = w / np.sum(w)
    f = float(np.sum(w * vals))
    se_ind = float(1.0 / math.sqrt(np.sum(1.0 / sd**2)))
    if covariance is None:
        rho = spec.error_correlation(good)
        if rho is None:
            C, correlation = worst_case_covariance(sd), CORRELATION_WORST
        else:
            C = rho * np.outer(sd, sd)
    else:
        C = np.asarray(covariance, float)
    se = float(math.sqrt(max(w @ C @ w, se_ind**2)))
    rho = C / np.sqrt(np.outer(np.diag(C), np.diag(C)))
    birge = 1.0
    mean_rho = 0.0
    if len(good) > 1:
        chi2 = (gls_chi2(vals, C) if correlation == CORRELATION_MEASURED else
                float(np.sum((vals - f) ** 2 / sd**2)))
        birge = max(1.0, math.sqrt(chi2 / (len(good) - 1)))
        mean_rho = float((np.sum(rho) - np.trace(rho)) / (len(good) * (len(good) - 1)))
    crb = float(1.0 / math.sqrt(np.sum((1.0 / (sd / math.sqrt(spec.c_w))) ** 2)))
    return HarmonicFit(frequency_Hz=f, std_Hz=se * birge, crb_Hz=crb, birge_ratio=birge, lines=tuple(lines),
                       bias_Hz=float(np.sum(w * b)), std_independent_Hz=se_ind * birge, mean_correlation=mean_rho,
                       correlation=correlation,
                       coefficients=tuple(float(c) for c in w / np.array([ln.order for ln in good], float)))


def student_quantile(level: float, dof: int | None = None) -> float:
    """Two-sided quantile for a ``level`` interval (normal, or Student t with ``dof``)."""
    q = 0.5 + level / 2
    return float(stats.norm.ppf(q) if not dof else stats.t.ppf(q, dof))
