"""Verdicts do not depend on what carries no bearing information (benchmarks/bench_invariance.py):
the unit, the sign, a sensor's offset and slow drift, the file format; and a record whose impulsive
band holds a comb of one of the bearing's own families is not ``healthy`` (docs/diagnosis.rst §5)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from datafiles import need
from test_diagnosis import B6205, FS, RPM, freqs, impulse_train
from thermobearing.cli import main
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.errors import InputError
from thermobearing.io.readers import read_signal


def _summary(d):
    return d.verdict, d.level, d.suspect, d.method, d.kurtogram.band_Hz


@pytest.mark.parametrize("transform", [
    pytest.param(lambda x: 9.81 * x, id="g-to-m/s2"),
    pytest.param(lambda x: 1e-3 * x, id="x1e-3"),
    pytest.param(lambda x: -x, id="sign"),
    pytest.param(lambda x: x + 3.0 * x.std(), id="offset"),
    pytest.param(lambda x: x + 5.0 * x.std() * np.linspace(-1.0, 1.0, x.size), id="drift"),
    pytest.param(lambda x: x + x.std() * (2.0 + np.linspace(0.0, 4.0, x.size)), id="offset-and-drift"),
])
def test_unit_sign_offset_and_drift_change_no_score(transform):
    """The least-squares line is removed before the chain (diagnosis.blocks), so a sensor's offset and
    linear drift leave every score as it is, to rounding; the mean alone left a ramp whose wrap-around
    step the pre-whitening turned into an impulse (CWRU fan-end 300, an outer fault, read ``not
    diagnosable``, suspect ball, with a drift of 0.3 x RMS over the record)."""
    x = impulse_train(freqs().bpfo_Hz, snr=0.5, seed=3)
    d0 = diagnose(x, FS, bearing=B6205, speed_rpm=RPM)
    d1 = diagnose(transform(x), FS, bearing=B6205, speed_rpm=RPM)
    assert d0.verdict == "outer", d0.reason
    assert _summary(d1) == _summary(d0)
    for k, v in d0.scores.items():
        assert d1.scores[k] == pytest.approx(v, abs=1e-6), (k, d1.scores, d0.scores)


@pytest.mark.data
def test_an_impulsive_band_with_a_weak_comb_of_the_bearing_is_not_healthy():
    """The last 5 s of CWRU 222 (a ball fault, Y2): an impulsive kurtogram band (excess kurtosis 15.7)
    and, in the CPW SES, a 2 x BSF comb of two harmonics (15 and 12 dB, p = 3e-5), one harmonic short of
    significance. The comb explained the impacts, so the record was not ``impulsive``, and it was called
    ``healthy``: impacts at a rate of the bearing's own fault are no evidence of health."""
    sig = read_signal(need("cwru/222.mat"))
    x = sig.samples[-int(5 * sig.fs_Hz):]
    d = diagnose(x, sig.fs_Hz, bearing="6205-2RS", speed_rpm=sig.speed_rpm)
    assert d.verdict == "not diagnosable" and d.level == "impulsive", d.reason
    assert "ball comb in the cpw SES" in d.reason and "not evidence of health" in d.reason, d.reason


def test_another_sources_comb_comes_before_the_bearings_own_as_the_source_of_impacts():
    """The rule leaves alone what another source explains: a comb of another bearing or a gear
    (``foreign``) in either SES is the impacts' source, before a weak comb of this bearing's own,
    which may be made of its lines (so CWRU's healthy fan-end bearing, hearing the drive-end fault,
    stays ``healthy``: tests/test_diagnosis_real.py)."""
    import dataclasses

    from thermobearing.diagnosis.levels import impact_source
    from thermobearing.diagnosis.settings import DEFAULTS

    d = diagnose(impulse_train(freqs().bpfo_Hz, snr=0.5, seed=3), FS, bearing=B6205, speed_rpm=RPM)
    own = {k: dataclasses.replace(m, foreign=()) for k, m in d.methods.items()}
    kind, _method, fault, _ = impact_source(own, DEFAULTS)
    assert (kind, fault) == ("comb", "outer")
    other = {k: dataclasses.replace(m, foreign=(123.0,)) if k == "kurtogram" else m for k, m in own.items()}
    assert impact_source(other, DEFAULTS)[:2] == ("foreign", "kurtogram")


def _netcdf(path, x, fs, **more):
    import xarray as xr
    t = np.arange(x.size) / fs
    data = {"acceleration": ("time", x, {"units": "g"}), **{k: ("time", v) for k, v in more.items()}}
    xr.Dataset(data, coords={"time": ("time", t, {"units": "s"})}).to_netcdf(path, engine="h5netcdf")
    return path


def test_a_netcdf_recording_with_one_time_series_is_read_without_channel(tmp_path, capsys):
    """A NetCDF file not written by this package: its one variable on ``time`` is the recording (as
    the one vector of a generic .mat file); the command line reads it as a blind user gives it, with
    the same verdict as the samples themselves. Before, it was refused: no 'pedestal_acceleration'."""
    x = impulse_train(freqs().bpfo_Hz, snr=0.5, seed=3)
    path = _netcdf(tmp_path / "rec.nc", x, FS)
    sig = read_signal(path)
    assert sig.channel == "acceleration" and sig.unit == "g" and sig.fs_Hz == FS
    assert "only variable" in sig.metadata["channel_source"]
    np.testing.assert_array_equal(sig.samples, x)
    assert main(["diagnose", str(path), "--bearing", "6205-2RS", "--speed-rpm", str(RPM), "--fs-Hz", str(FS),
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["verdict"] == diagnose(x, FS, bearing=B6205, speed_rpm=RPM).verdict == "outer"
    two = _netcdf(tmp_path / "two.nc", x, FS, velocity=np.cumsum(x) / FS)
    with pytest.raises(InputError, match="no variable 'pedestal_acceleration': available are acceleration, velocity"):
        read_signal(two)
    assert read_signal(two, channel="velocity").channel == "velocity"

