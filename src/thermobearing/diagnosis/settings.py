"""Thresholds of the automatic diagnosis: one documented set, :data:`DEFAULTS`, for every record.

See :mod:`thermobearing.diagnosis.verdict` for the procedure they control (docs/diagnosis.rst §2-3).
"""
from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass

import numpy as np

from thermobearing.errors import InputError, did_you_mean

CLASSES = ("healthy", "inner", "outer", "ball")
FAULTS = ("outer", "inner", "ball")
METHODS = ("raw", "cpw", "kurtogram")


@dataclass(frozen=True)
class Settings:
    """The one set of documented thresholds used for every record (docs/diagnosis.rst §3).

    Attributes
    ----------
    n_harmonics : int
        Harmonics searched per family (docs/diagnosis.rst: at least 3).
    min_harmonics : int
        Significant harmonics a family needs for a verdict; one alone gives ``not diagnosable``.
    threshold_dB : float
        A peak is significant when the SES stands this far over the running-median floor,
        20 log10(S_peak / floor) (the SES holds amplitudes of the squared envelope).
    slip : float
        Random slip allowed between the kinematic and the actual defect frequency (+-2 %).
    speed_uncertainty : float
        Relative uncertainty of the shaft speed used (measured or, where no shaft series is found,
        given).
    measure_speed : bool
        Measure the shaft speed on the record's raw spectrum (the 1x series near the speed given,
        :mod:`thermobearing.diagnosis.speed`) and use it; the speed given where no series is found.
    speed_search : float
        Relative half-width of the range around the speed given in which the 1x series is searched
        (induction motors run 1-5 % under their synchronous speed, a nameplate value).
    speed_harmonics : int
        Shaft harmonics the series is made of (the product of their powers is maximised).
    speed_min_lines : int
        Significant harmonics (of ``speed_harmonics``) a measured speed needs.
    speed_replace_sigma : float
        The measured speed replaces the one given only where they also differ by more than this many
        of the measurement's standard errors: a weak series in a short record is no contradiction (a 1 s healthy simulation at 2400 rpm, 40 dB sensor noise,
        measured 2429.8 +- 9.0 rpm on harmonics 1, 3 and 4, a 3.3 sigma offset).
    speed_recheck : bool
        A ``healthy`` at a speed the record could not check (no shaft series) is searched again with
        ``speed_uncertainty`` = ``speed_search``; a family found there gives ``not diagnosable``,
        that family the suspect, where its comb's ratio is within ``speed_search`` of 1 (a speed
        error explains it) and it is not the located varying-compliance comb. ``healthy`` means
        that no family has evidence at any speed the record could be turning at.
    speed_replace : float
        The measured speed replaces the one given when they differ by more than this fraction; within
        it the speed given is kept. A short record's measurement can be biased by a power-line
        harmonic less than a bin from a shaft harmonic (0.1-0.3 % on 2.5 s segments of CWRU 130,
        against 0.02 % on the 10 s record), and a speed 1 % off weakens three CWRU fan-end faults to
        ``not diagnosable``.
    temperature_uncertainty_K : float
        Half-width of the temperature range over which the outer-ring spin spread is taken, K.
    local_tolerance : float
        Relative half-width of the window for a harmonic once the ratio is carried (smearing of the
        line by speed fluctuation), at least ``min_bins`` bins.
    min_bins : int
        Smallest search half-window, in SES bins.
    floor_width_Hz_per_shaft : float
        Running-median window, as a fraction of the shaft frequency (at least 31 bins).
    shaft_exclusion : float
        A peak within this relative distance (and ``min_bins``) of a shaft harmonic is explained by
        the shaft and does not count for a fault family.
    sideband_weight : float
        Weight of a significant sideband relative to a harmonic in the family score.
    ambiguity_ratio : float
        ``not diagnosable`` when the second family's score reaches this fraction of the best one.
    min_score : float
        Smallest decoy-corrected family score (dB-sum units) for a fault verdict.
    require_fundamental : bool
        A comb counts for a fault only when an SES peak stands ``threshold_dB`` over the floor where
        the comb's measured ratio puts its fundamental (within the ``local_tolerance`` window; a line
        on a shaft harmonic included, though it does not add to the score). In the
        SES of a race fault the fundamental is the strongest member of the comb: the squared-envelope
        pulse of one impact decays, so its Fourier coefficients c_k fall with k, and the load-zone
        modulation q(t) >= 0 has Fourier coefficients no larger in modulus than its mean q_0, so
        no shaft-rate sideband exceeds the line it flanks. Harmonics 2, 4, 5 without 1 are lines of another source
        (another bearing's fault comb and its sidebands) that happen to fall in the windows.
    kurtogram_max_fraction : float
        Kurtogram bands reaching above this fraction of fs/2 are not chosen (anti-alias roll-off,
        where pre-whitening lifts the noise), nor bands reaching above the edge of the record's
        occupied band (``signal_band_dB``): an empty top band, whitened, is noise as loud as the signal.
    kurtogram_min_factor : float
        Kurtogram bands reaching below this times the highest SES frequency searched (``fmax``, about
        (n_harmonics + 1.5) x the highest fault fundamental) are not chosen: below it lie the
        shaft-rate harmonics and the fault lines themselves, whose squared envelope is a beat of
        discrete components, not a demodulated resonance (docs/diagnosis.rst §2 step 3).
    min_band_factor : float
        Kurtogram bands narrower than this times the highest fault fundamental are not chosen. A
        band of width B demodulates envelope content up to B only, so the kurtogram SES holds
        about this many harmonics of the highest family (lower families more).
    signal_band_dB : float
        The whole-band SES of the raw and CPW methods is taken over the band the record occupies,
        0 to the edge of its empty top band (:func:`thermobearing.analysis.envelope.signal_band`:
        the widest band ending at fs/2 whose smoothed Welch spectrum stays everywhere more than
        this many dB under its peak), not 0 to fs/2. A record sampled faster than its content
        needs ends in a band of noise floor only, which pre-whitening lifts to the level of the
        signal: CWRU 222 (a ball fault) resampled from 12 to 48 kHz, with a sensor noise floor
        40 dB down, had a whole-band CPW SES three quarters noise band, and its ball pattern fell
        from 11.8 to 3.3 (docs/diagnosis.rst §5, "Sampling rate"). The peak, not a quantile, is the
        reference, so adding an empty band does not move the edge. The kurtogram's band is kept
        under the edge too (``kurtogram_max_fraction``). ``0`` takes the whole band to fs/2
        (Smith & Randall's methods as published). 40 dB (a power density ratio of 1e-4): at
        12 kHz it leaves out CWRU's anti-alias roll-off (the top 6-10 % of the drive-end records'
        band, under 2.5 % of the fan-end ones'), nothing of MFPT or IMS.
    drs_revolutions : float
        Length of the DRS window (and its delay), in shaft revolutions, rounded to the nearest power
        of two samples: 10 revolutions resolve a tenth of the shaft rate, whatever the sampling rate
        (4096 samples for CWRU's 1720-1797 rpm at 12 kHz, 16384 at 48 kHz). A window fixed in
        samples is four times shorter in time at 48 kHz: a four times coarser separation, and at
        48 kHz the kurtogram of CWRU 222 chose another band (3500-4000 Hz instead of 2000-4000 Hz)
        and lost the ball pattern there.
    drs : bool
        Method 3 starts with discrete/random separation (DRS, docs/diagnosis.rst §2 step 2) before
        the pre-whitening; ``False`` skips it (pre-whitening alone removes the discrete lines; DRS
        assumes a constant speed over its window).
    corroborate_raw : bool
        A fault found in the raw SES alone (method 1, discrete components still in) counts only if
        the same family qualifies (``min_harmonics``, ``min_score``) in the CPW or the DRS +
        kurtogram SES, where the discrete components are removed; otherwise ``not diagnosable``.
    corroborate_verdict : bool
        With ``corroborate_raw``, the CPW or DRS + kurtogram SES must give the raw SES's family as
        its own verdict, not merely let it qualify beside a rival as strong (an ambiguous verdict
        there). A comb of beats of discrete components qualifies as several families at once
        (varying compliance at BPFO harmonics and its shaft intermodulation lie on the inner and
        ball patterns too); a bearing signal, which survives the removal, gives one.
    edge_taper : float
        Fraction of the record, at each end, tapered to zero (Tukey) before the circular (FFT)
        processing, so that the wrap-around from the last sample to the first is not an impulse.
    detrend : bool
        Each record (each block of a long one) loses its least-squares line before the chain, not
        only its mean (``False``): a sensor's offset and slow drift carry no bearing information,
        and a ramp left in is, after the circular wrap, a step that pre-whitening turns into an
        impulse. With the mean only, a drift of 0.3 x RMS over the record turned CWRU fan-end 300
        (an outer fault, a marginal record) from ``outer`` to ``not diagnosable``; with the line
        removed every score is the same, to rounding, under any offset and linear drift
        (docs/diagnosis.rst §5, "What carries no bearing information").
    resolution_factor : float
        The SES resolution fs/N must be at most the smallest sideband spacing divided by this.
    ball_pattern : bool
        Score the ball family, in the CPW and DRS + kurtogram SES, with the slip-integrated
        ball-pattern detector (:func:`ball_pattern_evidence`) as well as with the peak comb of
        :func:`family_evidence`; the stronger decoy-corrected score is kept. A ball defect strikes
        both races once per ball revolution (lines at the harmonics of BSF, the even ones strongest)
        and orbits with the cage through the load zone (lines at FTF and its harmonics, sidebands at
        +-FTF); its lines are smeared by random slip far more than a race fault's (Randall & Antoni
        2011, section 2.2), so single-bin peaks miss them while the energy in a slip-wide window does not.
    ball_harmonics : int
        BSF harmonics searched by the ball-pattern detector (k x BSF, k = 1..ball_harmonics).
    ball_smear : float
        Relative half-width of the energy window around each expected ball line (k x BSF, m x FTF):
        the random-slip smearing of the line, at least ``min_bins`` bins.
    ball_cage_orders : int
        Harmonics of FTF searched (cage-rate modulation of the load zone).
    ball_line_dB : float
        A window counts when its mean SES power stands this far over the mean power of the floor,
        10 log10(mean S^2 / mean floor^2). A window of pure noise reads about 1.6 dB (exponential
        power over a Rayleigh median), its 1 % tail about 7 dB for a 5-bin window.
    ball_explain : float
        A ball line within this relative distance (or its window) of a shaft harmonic, of a BPFI
        harmonic or its +-shaft sidebands, or of a BPFO harmonic is explained by them and not used
        (on the 6205, 3 x BSF ~ 7 x shaft, 5 x BSF ~ 2 x BPFI + shaft, 6 x BSF ~ 14 x shaft).
    ball_min_cage : int
        Cage lines (m x FTF or +-FTF sidebands of 2k x BSF) over ``ball_line_dB`` the pattern needs,
        besides ``min_harmonics`` BSF lines: the cage modulation is what tells a ball from a comb.
        Two, not one: the windows of a comb's +-FTF sidebands (two per harmonic) are searched for
        any peak over the threshold, and one such peak comes by chance in a few per cent of combs
        (10 dB over the running median is exceeded by 1e-3 of Rayleigh bins; the 8-10 windows
        hold several bins each), two seldom. Measured (docs/diagnosis.rst §5): with 1, a healthy
        500 K simulation (40 dB sensor noise, seed 1) read ``ball`` on a comb of Z f_c + f_i lines
        with one sideband, and the specificity campaign's one wrong fault (169's drive-end
        channel searched for the 6203) was such a comb; with 2 neither, and no ball verdict of the
        real or simulated ball faults changes.
    ball_comb_cage : bool
        The ball family's peak comb (:func:`family_evidence` at 2 x BSF) qualifies for a verdict only
        with ``ball_min_cage`` significant +-FTF sidebands, as the ball pattern does: a damaged ball
        orbits with the cage through the load zone, so its impacts are modulated at FTF. A sideband
        more prominent than the harmonic it flanks is not that modulation (the load zone's
        q(t) >= 0 has no Fourier coefficient larger than its mean) and does not count
        (``levels.cage_sidebands``). A comb near
        2 x BSF without them is another source's: on the paper's bearing 2 x BSF lies within 2 % of
        4 x shaft and BPFI within 1 % of 5 x shaft, and a healthy simulation's comb of shaft-rate
        and intermodulation lines reads as both (docs/diagnosis.rst §5).
    ball_min_score : float
        Smallest decoy-corrected ball-pattern score (sum of ``ball_line_dB`` excesses) for a ball
        verdict. Calibrated on synthetic signals only (tests/test_diagnosis.py): white and coloured
        noise and the synthetic inner and outer trains stay below it, a slipping, cage-modulated
        ball train at SNR 0.2-1 lies above it.
    p_line_floor : float
        Smallest p-value one line may contribute to a family's combined p-value (Fisher's method,
        :mod:`thermobearing.diagnosis.significance`): one huge line cannot make a family alone.
    false_alarm : float
        Per-record false-alarm probability on noise for calling a family significant: a family is
        significant when its combined p-value is under ``false_alarm`` divided by the number of
        families and methods tested (Bonferroni). ``healthy`` needs no significant family.
    name_significant : bool
        Name a race or ball family whose comb is the only significant one although its pattern
        falls short of ``min_score`` (a weak but clean fault), provided no comb of another source
        (:func:`foreign_combs`) is in the same SES; otherwise, or with ``False``, it is the suspect
        of a ``not diagnosable``. On CWRU's channels searched for the undamaged bearing the other
        bearing's comb gives weak, significant combs of the searched families: those are the
        cases the proviso keeps from being named. A significant cage comb with no rival is always
        named ``ball`` (the cage modulation is what a smeared ball fault leaves).
    impulsive_kurtosis : float
        Excess kurtosis from which the kurtogram's band counts as impulsive (with significance over
        Gaussian noise at ``false_alarm``, levels.impulsive_band). A record with an impulsive band
        but no family and no periodic source in its SES is ``not diagnosable`` (level
        ``impulsive``), not ``healthy``. 3 is the conventional mark of impulsive vibration (raw
        kurtosis 6 of a real signal against 3 for Gaussian noise).
    cage_harmonics : int
        Harmonics of the cage frequency (FTF) searched as the cage comb of the ball family: a
        damaged ball passes through the load zone once per cage revolution, so its impacts are
        modulated at FTF even when the 2 x BSF lines are smeared away by slip.
    cage_false_alarm : float
        Per-record false-alarm probability of the cage comb; stricter than ``false_alarm``,
        because sub-synchronous lines near FTF also come from belts, couplings and an outer-race
        defect's ball-to-ball differences (BPFO = Z x FTF for a fixed outer ring).
    ball_foreign : bool
        Lines of a comb that belongs to no searched family (:func:`foreign_combs`: another bearing's
        fault, a gear, an electrical family), and their shaft-rate sidebands, are explained and not
        used by the ball-pattern detector, like the searched bearing's own BPFI and BPFO.
    shaft_resolved : bool
        A family whose kinematic fundamental lies on a shaft harmonic at the record's resolution
        (within ``shaft_exclusion`` and ``min_bins`` bins) is judged on the harmonics the record
        resolves from the shaft lines: harmonics that also lie on a shaft harmonic are skipped and
        replaced by the next ones (at most ``shaft_extra_harmonics`` more, within the SES), and each
        window is searched with the shaft lines left out (the bins within that distance and the
        monotone skirt beside them: ``evidence.shaft_line_bins``). Its fundamental then counts only
        as the shaft-coincident one of ``require_fundamental`` (one more significant harmonic
        needed). A family whose fundamental is off the shaft harmonics, and every family in the
        raw SES (whose shaft lines carry sidebands and beats), is searched as before.
        Off by default: on a healthy simulation of the paper's bearing (100 K, 1.2 s) whose SES
        holds a comb 1.4 % over the shaft rate, it removes the rival that keeps the record
        ``not diagnosable`` (docs/diagnosis.rst §5). With ``carriers`` and ``shaft_resolved`` both on, 15 of 27 healthy simulations
        (100-500 K, 10-40 dB and noise-free, settling dropped; ``rolling`` spin law) are named a
        fault (3 without; with the simulation's own law 9 and 3), and
        the simulated inner fault at 500 K, 20 dB, seed 1 reads ``outer``.
    shaft_extra_harmonics : int
        Harmonics searched beyond ``n_harmonics`` to replace those that lie on shaft harmonics
        (``shaft_resolved``).
    carriers : bool
        A family's comb whose every significant harmonic lies on another family's measured pattern
        (that family's harmonics and their modulation sidebands, up to ``pattern_sidebands``
        orders), while the other's harmonics do not lie on its own, is the other family's and gives
        neither a score nor a rival (:func:`thermobearing.diagnosis.patterns.explained_by`). On the
        6203 BPFI - f_i lies within 1 % of 2 x BSF: an inner-race fault's shaft sidebands form a
        2 x BSF comb, but its carriers are the BPFI harmonics, which no ball pattern explains.
        The explaining family must qualify for a verdict and have the higher decoy-corrected
        score; the explained comb is left out of the method's verdict (not of the significance).
        Off by default: on a healthy simulation of the paper's bearing (100 K, 1.2 s) whose SES
        holds a comb 1.4 % over the shaft rate, read as all three families, it names ``inner``
        (docs/diagnosis.rst §5). With ``carriers`` and ``shaft_resolved`` both on, 15 of 27 healthy simulations
        (100-500 K, 10-40 dB and noise-free, settling dropped; ``rolling`` spin law) are named a
        fault (3 without; with the simulation's own law 9 and 3), and
        the simulated inner fault at 500 K, 20 dB, seed 1 reads ``outer``.
    ball_carriers : bool
        ``carriers`` for the ball family alone (:func:`thermobearing.diagnosis.patterns.carried_combs`):
        a ball comb every significant harmonic of which lies on a stronger, verdict-grade race comb's
        measured pattern (with harmonics of its own off the ball's, and its fundamental a
        significant line) gives neither a score nor a rival in that SES. On by default: a race
        fault's modulation sidebands can fall near the 2 x BSF harmonics (on the 6203 BPFI - f_i
        within 1 %), and a damaged ball's comb carries no race harmonics. A fixed ring's outer
        pattern is its harmonics alone (no sidebands), so only a ball comb on the BPFO
        harmonics themselves is the outer comb's. Fan-end 272 (an inner-race fault) reads ``inner`` with it, ``not diagnosable``
        (suspect ball) without; the healthy simulations, the simulated ball faults and the other
        real records read the same (docs/diagnosis.rst §5).
    explained_verdict : bool
        A verdict carried by a peak comb every significant harmonic of which lies on another
        family's measured pattern in the CPW or kurtogram SES (that family a verdict-grade comb
        there and the stronger of the two, with
        harmonics off the verdict's pattern: :func:`thermobearing.diagnosis.patterns.explained_by`)
        is not evidence of its family apart from the other: the record is ``not diagnosable``
        with the family as suspect. It only withdraws a verdict, never names one (``carriers``
        names the explaining family and stays off). On the 6203 BPFI - f_i lies within 1 % of
        2 x BSF: an inner-race fault's lower shaft sidebands form a 2 x BSF comb (docs/diagnosis.rst §5).
    intermodulation : bool
        An inner-race comb made of the outer comb's lines modulated by the shaft gives neither a
        score nor a rival (:func:`thermobearing.diagnosis.patterns.intermodulation_of`): both combs
        located, their measured fundamentals not adding up to Z (f_i - f_o) = BPFI + BPFO (the
        relation an inner-race defect and the outer comb of one bearing keep whatever the cage
        slips), and every significant inner harmonic on b x F_o + a x f_i, abs(a) <=
        ``pattern_sidebands``. A healthy bearing's varying-compliance comb at the BPFO harmonics,
        modulated by the shaft (a rotating load), lands on the inner pattern; its inner comb is
        then measured where those products are, 2-3 % off the kinematic BPFI (docs/diagnosis.rst §5).
        That SES then names neither race (``not diagnosable``): the comb and its products are one
        source, the varying-compliance comb or an outer-race defect's under a load turning with
        the shaft, which nothing in the SES yet tells apart. Off by default: where BPFO lies near a
        multiple of the shaft rate (the paper's bearing, the 6203-2RS) the products cover the
        neighbourhood of every shaft harmonic, BPFI's harmonics included; it turns CWRU fan-end
        race records from 14/0/3 (right / wrong / not diagnosable) into 5/2/10 (docs/diagnosis.rst §5).
    varying_compliance : bool
        The varying-compliance (VC) comb of a healthy bearing is the balls passing the load zone,
        which is fixed to the ground: it lies at Z f_c (ground-frame cage rate), at BPFO only for a
        fixed outer ring. Under a load turning with the shaft it makes lines b Z f_c + a f_i, and
        since BPFI = Z (f_i - f_c) every inner-race line m BPFI + j f_i is such a product. Where the
        outer ring turns enough that BPFO lies outside the VC comb's search window (from
        1 - ``slip`` - ``speed_uncertainty`` to 1 + ``speed_uncertainty`` times Z f_c, the cage
        slipping backwards only, widened by the narrow window: :func:`thermobearing.diagnosis.patterns.vc_window`),
        the VC comb is searched in each SES; an inner comb whose fundamental and ``min_harmonics``
        significant harmonics lie on its products (abs(a) <= ``pattern_sidebands``) and whose
        fundamental does not add up with the measured VC fundamental to Z f_i (an inner-race
        defect shares the cage speed, so it would) gives neither a score nor a rival
        (:func:`thermobearing.diagnosis.patterns.vc_explains`), and the ball-pattern detector
        also reads its windows without the VC lines (at the kinematic Z f_c and where the comb was
        measured; each line smeared by the cage's slip over +-``ball_smear``, and explained within
        ``ball_explain`` of that smear), the lower score kept. On by default: with a fixed ring
        (every real record here) it does nothing; on the 27 healthy simulations of
        docs/diagnosis.rst §5 diagnosed with the simulation's own spin law it takes the records
        called a fault from 17 to 3 (the 100 K ones, where the ring hardly turns), and no
        simulated fault is lost (one ball fault at 0 dB goes from ``not diagnosable`` to ``ball``).
    require_impulsive : bool
        A fault verdict needs an impulsive band (``levels.impulsive_band``: the kurtogram's band,
        excess kurtosis at least ``impulsive_kurtosis`` and significant over Gaussian noise). A
        localized defect is a train of impacts, each of which rings the structure's resonances: its
        signal is impulsive, and its envelope carries the family. A healthy bearing's deterministic
        lines (the varying-compliance vibration at the BPFO harmonics, shaft harmonics and their
        intermodulation, which on any bearing fall on the inner family: BPFI + BPFO = Z (f_i - f_o), and a
        rotating load sees the balls pass at BPFI) form combs in the SES too, but carry no impacts.
        Without an impulsive band a family's comb is ``not diagnosable`` (its family the suspect),
        with the reason, never a fault verdict (docs/diagnosis.rst §5). Off by default: real faults
        named right have excess kurtosis under 3 in the kurtogram's band too (CWRU 105: 2.7, MFPT
        outer 0.9, CWRU fan end 1.1-1.7), 8 of them would become ``not diagnosable``.
    pattern_sidebands : int
        Sideband orders of a family's pattern in ``carriers``: the load zone is not a sinusoid, so
        an inner fault's shaft modulation (a ball fault's cage modulation) has harmonics.
    """

    n_harmonics: int = 5
    min_harmonics: int = 2
    threshold_dB: float = 10.0
    slip: float = 0.02
    speed_uncertainty: float = 0.01
    measure_speed: bool = True
    speed_search: float = 0.05
    speed_harmonics: int = 4
    speed_min_lines: int = 3
    speed_replace: float = 0.005
    speed_replace_sigma: float = 5.0
    speed_recheck: bool = True
    temperature_uncertainty_K: float = 20.0
    local_tolerance: float = 0.005
    min_bins: int = 2
    floor_width_Hz_per_shaft: float = 0.5
    shaft_exclusion: float = 0.001
    sideband_weight: float = 0.5
    ambiguity_ratio: float = 0.6
    min_score: float = 10.0
    require_fundamental: bool = True
    kurtogram_max_fraction: float = 0.9
    kurtogram_min_factor: float = 1.0
    min_band_factor: float = 3.0
    resolution_factor: float = 4.0
    signal_band_dB: float = 40.0
    drs_revolutions: float = 10.0
    drs: bool = True
    corroborate_raw: bool = True
    corroborate_verdict: bool = True
    edge_taper: float = 0.01
    detrend: bool = True
    ball_pattern: bool = True
    ball_harmonics: int = 6
    ball_smear: float = 0.005
    ball_cage_orders: int = 3
    ball_line_dB: float = 3.0
    ball_explain: float = 0.01
    ball_min_cage: int = 2
    ball_min_score: float = 10.0
    ball_comb_cage: bool = True
    ball_foreign: bool = True
    p_line_floor: float = 1e-4
    false_alarm: float = 1e-3
    name_significant: bool = True
    impulsive_kurtosis: float = 3.0
    cage_harmonics: int = 3
    cage_false_alarm: float = 1e-5
    shaft_resolved: bool = False
    shaft_extra_harmonics: int = 5
    carriers: bool = False
    ball_carriers: bool = True
    explained_verdict: bool = True
    intermodulation: bool = False
    varying_compliance: bool = True
    require_impulsive: bool = False
    pattern_sidebands: int = 2

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if f.type == "bool":
                if not isinstance(v, (bool, np.bool_)):
                    raise InputError(f"diagnosis setting {f.name} = {v!r} is not allowed: true or false")
                object.__setattr__(self, f.name, bool(v))  # plain Python types: the JSON output holds them
                continue
            lo, hi, lo_open = _RANGES[f.name]
            kind_ok = isinstance(v, numbers.Integral if f.type == "int" else numbers.Real) and not isinstance(v, bool)
            try:  # range first: math.isfinite overflows on a huge int
                ok = kind_ok and (v > lo if lo_open else v >= lo) and v <= hi and math.isfinite(v)
            except (OverflowError, TypeError, ValueError):
                ok = False
            if not ok:
                kind = "an integer" if f.type == "int" else "a number"
                text = repr(v) if len(repr(v)) <= 40 else repr(v)[:37] + "..."
                raise InputError(f"diagnosis setting {f.name} = {text} is not allowed: {kind} in "
                                 f"{'(' if lo_open else '['}{lo:g}, {hi:g}]")
            object.__setattr__(self, f.name, int(v) if f.type == "int" else float(v))
        if self.speed_min_lines > self.speed_harmonics:
            raise InputError(f"diagnosis settings speed_min_lines = {self.speed_min_lines} and speed_harmonics = "
                             f"{self.speed_harmonics} are not allowed: speed_min_lines must be <= speed_harmonics")
        if self.min_harmonics > self.n_harmonics:
            raise InputError(f"diagnosis settings min_harmonics = {self.min_harmonics} and n_harmonics = "
                             f"{self.n_harmonics} are not allowed: min_harmonics must be <= n_harmonics")

    @classmethod
    def from_strings(cls, items, base: "Settings | None" = None) -> "Settings":
        """Settings from ``KEY=VALUE`` strings (``thermobearing diagnose --set``), over ``base``."""
        base = DEFAULTS if base is None else base
        types = {f.name: f.type for f in dataclasses.fields(cls)}
        changes, seen = {}, {}
        for item in items:
            key, sep, text = str(item).partition("=")
            key, text = key.strip(), text.strip()
            if not sep or key not in types:
                hint = did_you_mean(key, types) if sep else ""
                raise InputError(f"diagnosis setting {str(item)!r} is not allowed{hint}: KEY=VALUE with KEY one of "
                                 + ", ".join(types))
            t = types[key]
            try:
                if t == "bool":
                    low = text.lower()
                    if low not in ("true", "false", "1", "0", "yes", "no"):
                        raise ValueError
                    changes[key] = low in ("true", "1", "yes")
                else:
                    changes[key] = int(text) if t == "int" else float(text)
            except ValueError:
                kind = {"bool": "true or false", "int": "an integer"}.get(t, "a number")
                raise InputError(f"diagnosis setting {key} = {text!r} is not allowed: {kind}") from None
            if key in seen and seen[key] != changes[key]:  # the last would silently win
                raise InputError(f"diagnosis setting {key} is given twice ({seen[key]!r} and {changes[key]!r}): "
                                 "give it once")
            seen[key] = changes[key]
        return dataclasses.replace(base, **changes)


#: Allowed ranges (low, high, low excluded) of the numeric settings. The relative windows stay
#: within 10 % (a slip or speed error beyond that is not a bearing line any more), the floor window
#: within 0.05-5 shaft rates (the median needs bins; wider and the floor is the whole spectrum).
_RANGES = {
    "n_harmonics": (1, 50, False), "min_harmonics": (1, 50, False), "threshold_dB": (0, 100, False),
    "slip": (0, 0.1, False), "speed_uncertainty": (0, 0.1, False), "speed_search": (0, 0.2, True),
    "speed_harmonics": (1, 20, False), "speed_min_lines": (1, 20, False), "speed_replace": (0, 0.2, False), "speed_replace_sigma": (0, 1e3, False),
    "temperature_uncertainty_K": (0, 1000, False), "local_tolerance": (0, 0.05, True),
    "min_bins": (1, 1000, False), "floor_width_Hz_per_shaft": (0.05, 5, False),
    "shaft_exclusion": (0, 0.05, False), "sideband_weight": (0, 10, False),
    "ambiguity_ratio": (0, 1, True), "min_score": (0, 1e4, False),
    "kurtogram_max_fraction": (0, 1, True), "kurtogram_min_factor": (0, 100, False),
    "min_band_factor": (0, 100, False), "resolution_factor": (0, 1e3, True),
    "edge_taper": (0, 0.5, False), "ball_harmonics": (1, 50, False), "ball_smear": (0, 0.05, True),
    "ball_cage_orders": (0, 50, False), "ball_line_dB": (0, 100, False), "ball_explain": (0, 0.05, False),
    "ball_min_cage": (0, 100, False), "ball_min_score": (0, 1e4, False),
    "p_line_floor": (0, 1, True), "false_alarm": (0, 1, True), "cage_harmonics": (1, 50, False), "impulsive_kurtosis": (0, 1e6, False),
    "cage_false_alarm": (0, 1, True), "pattern_sidebands": (0, 50, False),
    "shaft_extra_harmonics": (0, 50, False), "signal_band_dB": (0, 1000, False),
    "drs_revolutions": (0, 1e4, True),
}


DEFAULTS = Settings()
