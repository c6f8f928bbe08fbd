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

