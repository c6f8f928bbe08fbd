"""Acceptance of the diagnosis on real recordings (issue 4; docs/diagnosis.rst §4).

The data are found by tests/datafiles.py (never copied into the repository); the labels and
Smith & Randall grades come from the manifests (the package's data registry). Without the data the
tests skip with how to fetch them; with THERMOBEARING_REQUIRE_DATA=1 they fail. One set of
defaults (``diagnosis.DEFAULTS``) for every file; the code never sees file names.
"""
from __future__ import annotations


import numpy as np
import pytest

from thermobearing.model.catalogue import get_bearing
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.io.readers import read_signal

from datafiles import DATA, manifest

pytestmark = pytest.mark.data

#: Records the method gets wrong today, with the reason (see the benchmark report). strict xfail:
#: a fix turns them into failures until this entry is removed. Not used by the code under test.
KNOWN_WRONG = {
    "197.mat": "'not diagnosable': no BPFO series in any SES. Raw SES: a 161.3 Hz comb (0.9949 x BPFI "
               "= 1.503 x BPFO, 5 harmonics 18-22 dB, sidebands at +-17.9 Hz and +-shaft) that CPW and "
               "DRS remove, i.e. discrete components: the raw spectrum holds tones at exact multiples of "
               "5.9729 Hz, strongest 3416.4 Hz (9 % of the 0.5-6 kHz energy) with sidebands at +-17.92 "
               "Hz; none of the 12 strongest on a multiple of BPFO. CPW and DRS+CPW SES (kurtogram band "
               "3-4 kHz, spectral kurtosis 1.3: no impulsive band) hold at most one BPFO line over 10 dB "
               "in any 0.5 or 1 kHz band from 0 to 5.5 kHz",
}


_manifest = manifest


def _cases():
    cwru = [pytest.param(DATA / "cwru" / f["file"], "6205-2RS", None, None, f["fault_location"],
                         id=f"cwru-{f['file']}",
                         marks=[pytest.mark.xfail(strict=True, reason=KNOWN_WRONG[f["file"]])]
                         if f["file"] in KNOWN_WRONG else [])
            for f in _manifest("cwru")["files"] if f["smith_randall_2015_grade"] in ("Y1", "Y2")]
    mfpt = [pytest.param(DATA / "mfpt" / f["file"], "MFPT", None, None, f["fault_location"],
                         id=f"mfpt-{f['file']}")
            for f in _manifest("mfpt")["files"] if f["fault_location"] in ("inner", "outer")]
    ims = [pytest.param(DATA / "ims" / f["file"], "ZA-2115", "ch1", 2000.0, "healthy", id="ims-healthy")
           for f in _manifest("ims")["files"] if f["fault_location"] == "normal"]
    assert len(cwru) >= 1 and len(mfpt) >= 2 and len(ims) >= 1, "manifests list fewer records than expected"
    return cwru + mfpt + ims


@pytest.mark.parametrize("path, bearing, channel, rpm, label", _cases())
def test_real_record_verdict(path, bearing, channel, rpm, label):
    assert path.is_file(), f"real data missing: {path}"
    sig = read_signal(path, channel=channel, speed_rpm=rpm)
    d = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing(bearing), speed_rpm=sig.speed_rpm)
    assert d.verdict == label, f"{path.name}: {d.verdict} ({d.reason}); scores {d.scores}"


def _cwru_fault_records():
    return [(DATA / "cwru" / f["file"], f["fault_location"]) for f in _manifest("cwru")["files"]]


@pytest.mark.parametrize("channel", ["FE", "BA"])
def test_other_channels_never_name_the_wrong_fault(channel):
    """Specificity: the fan-end and base-plate sensors see the drive-end fault weakly, through other
    paths. Searched with the drive-end bearing, the verdict may fall back to ``healthy`` or
    ``not diagnosable``, but a fault class other than the seeded one would be a false diagnosis."""
    records = _cwru_fault_records()
    assert len(records) >= 8, "the CWRU manifest lists fewer records than expected"
    wrong, right = [], 0
    for path, label in records:
        sig = read_signal(path, channel=channel)
        d = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing("6205-2RS"), speed_rpm=sig.speed_rpm)
        if d.verdict in ("inner", "outer", "ball") and d.verdict != label:
            wrong.append(f"{path.name}: {d.verdict} ({d.reason})")
        right += d.verdict == label
    assert not wrong, wrong
    assert right >= len(records) // 2, f"only {right} of {len(records)} {channel} records found the fault"


def test_halves_of_a_record_agree_or_abstain():
    """Each half of a record (5 s, independent data) gives the seeded fault or abstains, never
    another fault: the verdict does not hinge on one particular stretch of the recording."""
    wrong = []
    for path, label in _cwru_fault_records():
        sig = read_signal(path)
        half = sig.n_samples // 2
        for k in range(2):
            d = diagnose(sig.samples[k * half:(k + 1) * half], sig.fs_Hz, bearing=get_bearing("6205-2RS"),
                         speed_rpm=sig.speed_rpm)
            if d.verdict in ("inner", "outer", "ball") and d.verdict != label:
                wrong.append(f"{path.name} half {k}: {d.verdict}")
    assert not wrong, wrong


def test_the_healthy_fan_end_bearing_is_healthy():
    """In CWRU's drive-end fault records the fan-end bearing (SKF 6203-2RS) is the undamaged one.
    Its own channel, searched for its own frequencies, must read ``healthy`` although the signal
    carries the drive-end fault's comb and sidebands (lines of another source: ``require_fundamental``),
    or, where the drive-end fault's impacts reach it without a periodic pattern (the ball fault of
    222), ``not diagnosable`` at level ``impulsive``: never a fault family, never a suspect."""
    records = _cwru_fault_records()
    assert len(records) >= 8, "the CWRU manifest lists fewer records than expected"
    verdicts = {}
    for path, _label in records:
        sig = read_signal(path, channel="FE")
        d = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing("6203-2RS"), speed_rpm=sig.speed_rpm)
        verdicts[path.name] = d.level
    assert set(verdicts.values()) <= {"healthy", "impulsive"}, verdicts
    assert list(verdicts.values()).count("healthy") >= len(records) - 1, verdicts


def test_the_drive_end_fault_is_not_a_fan_end_fault():
    """The drive-end channel, searched for the undamaged fan-end bearing, carries the drive-end fault
    as a stranger's comb: it may abstain but must not name a fault of the 6203-2RS."""
    verdicts = {}
    for path, _label in _cwru_fault_records():
        sig = read_signal(path, channel="DE")
        verdicts[path.name] = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing("6203-2RS"), speed_rpm=sig.speed_rpm).verdict
    assert set(verdicts.values()) <= {"healthy", "not diagnosable"}, verdicts


def test_every_ims_channel_of_the_new_bearings_is_healthy():
    """The first IMS snapshot: four new bearings, two sensors each; every channel reads ``healthy``."""
    files = [f for f in _manifest("ims")["files"] if f["fault_location"] == "normal"]
    assert files, "the IMS manifest lists no healthy snapshot"
    path = DATA / "ims" / files[0]["file"]
    verdicts = {}
    for ch in range(1, 9):
        sig = read_signal(path, channel=f"ch{ch}", speed_rpm=2000.0)
        verdicts[ch] = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing("ZA-2115"), speed_rpm=sig.speed_rpm).verdict
    assert set(verdicts.values()) == {"healthy"}, verdicts


@pytest.mark.parametrize("record", ["105.mat", "130.mat", "235.mat", "222.mat", "fan_end/288.mat",
                                    "fan_end/290.mat"])
def test_verdict_does_not_depend_on_the_sampling_rate(record):
    """CWRU's 48 kHz sets and other rigs sample faster: the same record resampled to 48 kHz (with a
    sensor noise floor 40 dB down in the new band) gets the same verdict and level (fan-end ball
    records: named by the cage comb, 288, or impulsive with no pattern, 290), and the kurtogram the
    same band. 222 (ball, Y2) was 'not diagnosable' at 48 kHz for 5 of 6 noise seeds while the
    whole-band CPW SES took the empty band (three quarters of it) and the DRS window was 4096
    samples at any rate (the kurtogram's band of 105 and 222 moved: 222 from 2000-4000 Hz to
    3500-4000 Hz); docs/diagnosis.rst §5, "Sampling rate"."""
    from scipy.signal import resample_poly
    fan = record.startswith("fan_end/")
    name = record.split("/")[-1]
    sig = read_signal(DATA / ("cwru_fan_end" if fan else "cwru") / name, channel="FE" if fan else None)
    bearing = get_bearing("6203-2RS" if fan else "6205-2RS")
    d12 = diagnose(sig.samples, sig.fs_Hz, bearing=bearing, speed_rpm=sig.speed_rpm)
    if not fan:
        assert d12.verdict == {f["file"]: f["fault_location"] for f in _manifest("cwru")["files"]}[name]
    y = resample_poly(sig.samples, 4, 1)
    y = y + 0.01 * sig.samples.std() * np.random.default_rng(0).standard_normal(y.size)
    d = diagnose(y, 4 * sig.fs_Hz, bearing=bearing, speed_rpm=sig.speed_rpm)
    assert (d.verdict, d.level) == (d12.verdict, d12.level), d.reason
    assert d.kurtogram.band_Hz == d12.kurtogram.band_Hz


def test_kurtogram_ses_is_read_only_within_its_bandwidth():
    """A band of width B demodulates envelope content up to B; the SES above it is rounding noise,
    whose 'peaks' once decided verdicts (CWRU 235 BA: the ball score was 9.7 at 1 g and 11.9 at 2 g).
    Now an exact rescaling (a power of two) changes nothing, and the kurtogram SES ends at B."""
    sig = read_signal(DATA / "cwru" / "235.mat", channel="BA")
    b = get_bearing("6205-2RS")
    d1, d2 = (diagnose(sig.samples * a, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm) for a in (1.0, 2.0))
    assert d1.verdict == d2.verdict
    for m in ("raw", "cpw", "kurtogram"):
        assert d1.methods[m].contrast == d2.methods[m].contrast, m
    kg = d1.methods["kurtogram"]
    assert kg.f_Hz[-1] <= kg.band_Hz[1] - kg.band_Hz[0]


def _fan_end(fault):
    return [pytest.param(DATA / "cwru_fan_end" / f["file"], id=f["file"])
            for f in _manifest("cwru_fan_end")["files"] if f["fault_location"] == fault]


@pytest.mark.parametrize("path", _fan_end("ball"))
def test_fan_end_ball_faults_are_never_a_race_fault(path):
    """Fan-end ball faults (6203-2RS, FE channel): never named inner or outer, never healthy; where
    the cage modulation is significant (0.014 in: 286, 288) named ``ball``, elsewhere ``not
    diagnosable`` (impulsive, no periodic pattern) (docs/diagnosis.rst §5)."""
    sig = read_signal(path, channel="FE")
    d = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing("6203-2RS"), speed_rpm=sig.speed_rpm)
    assert d.verdict not in ("inner", "outer"), d.reason
    # Impacts are there in every record (kurtogram bands with excess kurtosis 12-175): never healthy.
    assert d.verdict != "healthy", d.reason
    if path.name in ("286.mat", "288.mat"):
        assert d.verdict == "ball" and d.significance["ball"]["via"] == "cage", d.reason


@pytest.mark.parametrize("path", _fan_end("inner"))
def test_fan_end_inner_faults_are_inner(path):
    """Fan-end inner-race faults (6203-2RS, FE channel) are ``inner``. On the 6203 BPFI - f_i lies
    within 1 % of 2 x BSF, so in 272 (0.021 in, 2 hp) the shaft sidebands of the BPFI harmonics form
    a 2 x BSF comb whose lines all lie on the inner-race pattern, while the BPFI carriers lie on no
    ball pattern: it is the inner fault's (``ball_carriers``, on by default; docs/diagnosis.rst §5),
    not a ball fault. The other five are ``inner`` with the rule as without it."""
    import dataclasses

    from thermobearing.diagnosis.settings import DEFAULTS

    sig = read_signal(path, channel="FE")
    d = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing("6203-2RS"), speed_rpm=sig.speed_rpm)
    assert d.verdict == "inner", d.reason
    if path.name == "272.mat":
        # without the rule the 2 x BSF comb is a rival as strong as the inner comb: the confusion
        # the rule removes (ball_comb_cage keeps it from being named: no cage sideband)
        off = dataclasses.replace(DEFAULTS, ball_carriers=False)
        d0 = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing("6203-2RS"), speed_rpm=sig.speed_rpm, settings=off)
        assert (d0.verdict, d0.suspect) == ("not diagnosable", "ball"), d0.reason
        # and the same at 48 kHz (resampled, a sensor floor 40 dB down in the new band)
        from scipy.signal import resample_poly
        y = resample_poly(sig.samples, 4, 1)
        y = y + 0.01 * sig.samples.std() * np.random.default_rng(0).standard_normal(y.size)
        d48 = diagnose(y, 4 * sig.fs_Hz, bearing=get_bearing("6203-2RS"), speed_rpm=sig.speed_rpm)
        assert (d48.verdict, d48.level) == (d.verdict, d.level), d48.reason


def test_an_inner_fault_whose_sidebands_form_a_ball_comb_is_never_called_ball():
    """Fan-end 272 (inner race, 0.021 in, 2 hp): BPFI - f_i is 2 x BSF within 1 % on the 6203, so its
    lower shaft sidebands form a 2 x BSF comb. With a noise floor 40 dB down it was called ``ball``
    in 5 of 6 noise seeds (one cage sideband 10.6 dB against 10). Every line of that comb lies on
    the inner comb's pattern, a verdict-grade comb in the CPW SES: by default the comb is no rival
    (``ball_carriers``) and the record reads ``inner``; without that rule the ball verdict is still
    withdrawn (``explained_verdict``, docs/diagnosis.rst §5): never ``ball``, never ``healthy``."""
    import dataclasses

    from thermobearing.diagnosis.settings import DEFAULTS

    sig = read_signal(DATA / "cwru_fan_end" / "272.mat", channel="FE")
    b = get_bearing("6203-2RS")
    off = dataclasses.replace(DEFAULTS, ball_carriers=False)
    for seed in (0, 1):
        y = sig.samples + 0.01 * sig.samples.std() * np.random.default_rng(seed).standard_normal(sig.samples.size)
        d = diagnose(y, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm)
        assert d.verdict == "inner", d.reason
        d = diagnose(y, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm, settings=off)
        assert d.verdict == "not diagnosable" and d.suspect in ("inner", "ball"), d.reason


def test_another_bearings_fault_comb_with_one_cage_sideband_is_not_a_ball_fault():
    """CWRU 169 (drive-end inner fault), DE channel, second half, searched for the healthy fan-end
    6203-2RS: the drive-end fault's shaft products at 234, 353, 474 Hz form a comb near the 6203's
    2 x BSF harmonics, with one cage sideband that counts. With ``ball_min_cage`` = 1 it read
    ``ball``, the specificity campaign's one wrong fault of 504; never a fault now
    (docs/diagnosis.rst §5)."""
    import dataclasses

    from thermobearing.diagnosis.settings import DEFAULTS

    sig = read_signal(DATA / "cwru" / "169.mat", channel="DE")
    half = sig.samples[sig.n_samples // 2:2 * (sig.n_samples // 2)]
    b = get_bearing("6203-2RS")
    d = diagnose(half, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm)
    assert d.verdict in ("healthy", "not diagnosable"), d.reason
    d1 = diagnose(half, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm,
                  settings=dataclasses.replace(DEFAULTS, ball_min_cage=1))
    assert d1.verdict == "ball"


def test_an_ambiguous_record_says_which_families_in_which_spectrum():
    """CWRU 118 (ball, graded N1) is ``not diagnosable``: its reason names the SES and the two
    families of similar strength with their scores (was "two families of similar strength, or a
    single harmonic only", which said neither)."""
    sig = read_signal(DATA / "cwru" / "118.mat")
    d = diagnose(sig.samples, sig.fs_Hz, bearing=get_bearing("6205-2RS"), speed_rpm=sig.speed_rpm)
    assert d.verdict == "not diagnosable" and d.level == "ambiguous"
    assert d.reason.startswith("ambiguous: raw SES: inner (") and "of similar strength" in d.reason, d.reason
    assert d.to_dict()["methods"]["raw"]["ambiguity"] in d.reason
