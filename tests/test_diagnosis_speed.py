"""The shaft speed measured on the record (diagnosis.speed; docs/diagnosis.rst §3, "Shaft speed")."""
from __future__ import annotations

import json

import numpy as np
import pytest

from datafiles import need
from thermobearing.cli import main
from thermobearing.diagnosis.settings import Settings
from thermobearing.diagnosis.speed import measure_shaft_speed
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.errors import InputError
from thermobearing.io.readers import read_signal

FS = 12000.0


def shaft_record(f_Hz, *, amplitudes=(1.0, 0.6, 0.4, 0.3), noise=1.0, duration_s=10.0, seed=0, mains=()):
    """Harmonics of the shaft rate in white noise, with optional power-line lines (Hz, amplitude)."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(duration_s * FS)) / FS
    x = noise * rng.standard_normal(t.size)
    for k, a in enumerate(amplitudes, start=1):
        x += a * np.sin(2 * np.pi * k * f_Hz * t + k)
    for f, a in mains:
        x += a * np.sin(2 * np.pi * f * t)
    return x


def test_the_measured_rate_is_the_series_within_its_standard_error():
    """Four harmonics of 29.25 Hz (1755 rpm) given as the nameplate 1800 rpm: the measurement is
    1755 rpm within 4 of its standard errors, which are under 0.1 rpm for 10 s at these SNRs."""
    m = measure_shaft_speed(shaft_record(29.25), FS, 1800.0)
    assert m is not None and m.orders == (1, 2, 3, 4)
    assert 0 < m.std_rpm < 0.1
    assert abs(m.speed_rpm - 1755.0) < 4 * m.std_rpm
    assert m.offset == pytest.approx((1800.0 - m.speed_rpm) / m.speed_rpm)


def test_a_series_outside_the_range_is_no_measurement():
    """Given 1900 rpm (+8 %), the +-5 % range ends at 1805 rpm: the true series lies outside, the
    harmonic product rises to the range's edge (its skirt) and nothing is measured, rather than
    the nearest line pattern inside the range."""
    assert measure_shaft_speed(shaft_record(29.25), FS, 1900.0) is None
    assert measure_shaft_speed(shaft_record(29.25), FS, 1900.0, search=0.1) is not None


def test_power_line_harmonics_never_give_a_wrong_speed():
    """A 4-pole motor at 1795 rpm beside 60 and 120 Hz mains lines ten and fifteen times stronger
    than its shaft lines. They pull the harmonic product's maximum towards a 30 Hz (1800 rpm)
    "shaft", on whose grid harmonics 1 and 3 are the skirts of the true lines; skirts are not
    lines (``PEAK_CONTRAST``), so the answer is 1795 rpm or no measurement (the speed given is then
    used, and said to be), never 1800 rpm. With mains lines as weak as the shaft's it is 1795."""
    strong = shaft_record(1795.0 / 60, amplitudes=(0.5, 0.3, 0.3, 0.2), mains=((60.0, 5.0), (120.0, 3.0)))
    weak = shaft_record(1795.0 / 60, amplitudes=(0.5, 0.3, 0.3, 0.2), mains=((60.0, 0.3), (120.0, 0.2)))
    for given in (1750.0, 1800.0, 1850.0):
        m = measure_shaft_speed(strong, FS, given)
        assert m is None or abs(m.speed_rpm - 1795.0) < 0.2, (given, m)
        m = measure_shaft_speed(weak, FS, given)
        assert m is not None and abs(m.speed_rpm - 1795.0) < 0.2, (given, m)


def test_noise_alone_gives_no_measurement():
    rng = np.random.default_rng(1)
    hits = [measure_shaft_speed(rng.standard_normal(int(10 * FS)), FS, 1800.0) for _ in range(20)]
    assert all(h is None for h in hits)


def test_speed_settings_are_validated():
    with pytest.raises(InputError, match="speed_min_lines = 5 and speed_harmonics = 4"):
        Settings(speed_min_lines=5)
    with pytest.raises(InputError, match=r"speed_search = 0.5 is not allowed"):
        Settings(speed_search=0.5)


def test_a_synthetic_record_without_a_shaft_series_uses_the_speed_given():
    x = shaft_record(29.95, amplitudes=(1.0,))  # one line: no series of 3 harmonics
    d = diagnose(x, FS, bearing="6205-2RS", speed_rpm=1797.0)
    assert d.speed_measurement is None and d.speed_rpm == 1797.0 == d.speed_rpm_given
    assert "no shaft series" in d.speed_note


@pytest.mark.data
def test_a_nameplate_speed_does_not_change_the_fault_named():
    """CWRU fan-end 310 (outer race, 0.014 in) turns at 1796 rpm (file). Given 2 % high, 1832 rpm,
    the lines placed from that speed named ``inner``; the record's shaft harmonics put the speed
    back at 1795.7 rpm and the verdict is ``outer``, as with the file's speed, and the output says
    that the speed given was 2 % off."""
    sig = read_signal(need("cwru_fan_end/310.mat"), channel="FE")
    x, fs, rpm = np.asarray(sig.samples), sig.fs_Hz, sig.speed_rpm
    off = diagnose(x, fs, bearing="6203-2RS", speed_rpm=1.02 * rpm, settings=Settings(measure_speed=False))
    assert off.verdict == "inner", off.reason  # the failure this measurement removes
    d = diagnose(x, fs, bearing="6203-2RS", speed_rpm=1.02 * rpm)
    assert d.verdict == "outer", d.reason
    assert abs(d.speed_rpm - rpm) < 1.0 and d.speed_rpm_given == pytest.approx(1.02 * rpm)
    assert d.speed_measured_used and "+2 % off" in d.speed_note
    # at the file's speed the measurement agrees within speed_replace: the file's speed is used
    same = diagnose(x, fs, bearing="6203-2RS", speed_rpm=rpm)
    assert same.speed_rpm == rpm and not same.speed_measured_used and same.speed_measurement is not None
    assert "within speed_replace" in same.speed_note


@pytest.mark.data
def test_the_cli_says_which_speed_it_used(capsys):
    path = need("cwru/107.mat")
    assert main(["diagnose", str(path), "--speed-rpm", "1800", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["verdict"] == "inner"
    assert out["speed_rpm_given"] == 1800.0 and out["speed_rpm_given_source"] == "--speed-rpm"
    assert out["speed_rpm_source"] == "measured on the record"
    assert abs(out["speed_measurement"]["speed_rpm"] - 1748.0) < 1.0
    assert main(["diagnose", str(path), "--speed-rpm", "1800", "--set", "measure_speed=false", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["speed_measurement"] is None and out["speed_rpm"] == 1800.0
    assert main(["diagnose", str(path), "--speed-rpm", "1800"]) == 0
    text = capsys.readouterr().out.splitlines()
    assert text[2].startswith("shaft speed 1748 +- 0.01 rpm measured") and "1800 rpm, is +3 % off" in text[2], text


@pytest.mark.data
def test_creep_does_not_read_a_wrong_tachometer_as_creep():
    """CWRU 130's outer ring is fixed in its housing; the shaft turns at 1795.7 rpm. A nominal
    1770 rpm given as a tachometer reading (1.4 % low) went straight into n_o = 60 (f_i - f_def / m)
    and read ``creeping`` at -32 rpm. The record's 1x line contradicts it (by more than
    speed_replace and speed_replace_sigma standard errors), so the line's speed is used and the verdict is that
    of the true speed; a reading whose stated uncertainty covers the difference is kept."""
    from thermobearing.diagnosis.creep import estimate_creep

    sig = read_signal(need("cwru/130.mat"))
    x, fs = np.asarray(sig.samples), sig.fs_Hz
    wrong = estimate_creep(x, fs, bearing="6205-2RS", speed_rpm=1770.0)
    right = estimate_creep(x, fs, bearing="6205-2RS", speed_rpm=1795.745)
    assert wrong.verdict == right.verdict != "creeping"
    assert abs(wrong.speed_rpm - 1795.7) < 0.2 and "is -1.4 % off it" in wrong.speed_rpm_source
    covered = estimate_creep(x, fs, bearing="6205-2RS", speed_rpm=1770.0, speed_rpm_std=20.0)
    assert covered.speed_rpm == 1770.0 and covered.speed_rpm_source == "tachometer"


@pytest.mark.data
def test_a_speed_the_record_cannot_check_is_not_a_reason_to_call_a_fault_healthy():
    """MFPT's 3 s inner-race record at load 4 has no measurable shaft series (2 of 4 harmonics).
    Given 1545 rpm (3 % over the 1500 its file states, and further over the 1484 it turns at), its
    BPFI comb lies outside the search windows and it read ``healthy``: a missed fault. No family at
    an unchecked speed is searched again with +- speed_search (5 %) on it; the comb is there, and the
    answer is ``not diagnosable``, suspect ``inner``, saying why. A healthy record stays healthy."""
    sig = read_signal(need("mfpt/InnerRaceFault_vload_4.mat"))
    x, fs = np.asarray(sig.samples), sig.fs_Hz
    off = diagnose(x, fs, bearing="MFPT", speed_rpm=1545.0, settings=Settings(speed_recheck=False))
    assert off.verdict == "healthy", off.reason  # the second search off: what it read before
    d = diagnose(x, fs, bearing="MFPT", speed_rpm=1545.0)
    assert d.speed_measurement is None
    assert (d.verdict, d.level, d.suspect) == ("not diagnosable", "suspect", "inner"), d.reason
    assert "could not check" in d.reason and d.speed_rpm == 1545.0
    ims = read_signal(need("ims/1st_test_2003.10.22.12.06.24.txt"), channel="ch1", speed_rpm=2000.0)
    h = diagnose(np.asarray(ims.samples), ims.fs_Hz, bearing="ZA-2115", speed_rpm=2000.0)
    assert h.speed_measurement is None and h.verdict == "healthy", h.reason


def test_a_two_pole_motors_mains_series_is_not_its_shaft():
    """A 2-pole motor at 3528 rpm (2 % slip) beside the power line's 60, 120, 180, 240 Hz: the mains
    lines are a full series at 3600 rpm within the range, twice as strong, and replaced the correct
    speed given by the synchronous one (2 % off). Harmonics within a bin of a power-line harmonic
    are not the shaft's: the shaft's series is measured, and 50 Hz mains likewise."""
    for f_line, slip in ((60.0, 0.02), (60.0, 0.01), (50.0, 0.02)):
        mains = tuple((k * f_line, a) for k, a in enumerate((2.0, 2.0, 1.0, 0.5), start=1))
        rpm = 60.0 * f_line * (1 - slip)
        m = measure_shaft_speed(shaft_record(rpm / 60, mains=mains), FS, rpm)
        assert m is not None and abs(m.speed_rpm - rpm) < 0.2, (f_line, slip, m)
        # mains lines alone are no measurement
        m = measure_shaft_speed(shaft_record(rpm / 60, amplitudes=(), mains=mains), FS, rpm)
        assert m is None, (f_line, slip, m)



def test_a_stronger_second_shaft_does_not_replace_a_speed_with_a_series_of_its_own():
    """A shaft at 1770 rpm (given right) and a second, stronger one 3 % faster (a belt of ratio
    1.03): the strongest series in the range is the second shaft's, 1823 rpm, and replaced the
    right speed. The speed given has a series of its own, so it is kept, and the other is named; a
    speed given 3 % off with no series of its own is still replaced."""
    x = shaft_record(29.5)
    t = np.arange(x.size) / FS
    for k, a in enumerate((2.0, 1.2, 0.8, 0.6), start=1):
        x = x + a * np.sin(2 * np.pi * k * 29.5 * 1.03 * t + 0.3 * k)
    m = measure_shaft_speed(x, FS, 1770.0, keep_within=0.005)
    assert m is not None and abs(m.speed_rpm - 1770.0) < 0.2 and abs(m.other_rpm - 1823.1) < 0.3, m
    assert abs(measure_shaft_speed(x, FS, 1770.0).speed_rpm - 1823.1) < 0.3  # what it took before
    d = diagnose(x, FS, bearing="6205-2RS", speed_rpm=1770.0)
    assert d.speed_rpm == 1770.0 and not d.speed_measured_used and "another shaft" in d.speed_note
    m = measure_shaft_speed(shaft_record(29.5), FS, 1823.0, keep_within=0.005)
    assert m is not None and abs(m.speed_rpm - 1770.0) < 0.2 and m.other_rpm is None


def test_a_weak_series_is_no_contradiction_of_the_speed_given():
    """The measured speed replaces the one given only where it is off by more than speed_replace and
    by more than speed_replace_sigma (5) of its own standard errors: 1 s of weak shaft lines
    measures the speed to a few rpm, and an offset of three of them is no evidence against the
    speed given (speed_replace set to 0 here, to test the second condition alone)."""
    x = shaft_record(29.25, amplitudes=(0.15, 0.12, 0.105, 0.09), duration_s=1.0, seed=0)
    m = measure_shaft_speed(x, FS, 1755.0)
    assert m is not None and m.std_rpm > 1.0, m  # a weak series: rpm-sized errors
    given = m.speed_rpm + 3 * m.std_rpm
    d = diagnose(x, FS, bearing="6205-2RS", speed_rpm=given, settings=Settings(speed_replace=0.0))
    assert not d.speed_measured_used and d.speed_rpm == given and "standard errors" in d.speed_note, d.speed_note
    d = diagnose(x, FS, bearing="6205-2RS", speed_rpm=given, settings=Settings(speed_replace=0.0, speed_replace_sigma=2.0))
    assert d.speed_measured_used and abs(d.speed_rpm - m.speed_rpm) < 0.5 * m.std_rpm, d.speed_note
