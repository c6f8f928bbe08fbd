"""The compiled decimation to the output rate (docs/model.rst §8) and the batch kernels' cache tie."""
import math
import os

import numpy as np
import pytest
from scipy import signal

from thermobearing.model import batch, dynamics
from thermobearing.model.decimation import decimate


@pytest.mark.parametrize("n,factor", [(50000, 20), (1003, 20), (57, 20), (4000, 4), (30, 3), (2, 2)])
def test_decimate_equals_resample_poly_to_rounding(n, factor):
    x = np.cumsum(np.random.default_rng(n).normal(size=(n, 5)), axis=0) + 3.0  # a drifting record
    ref = signal.resample_poly(x, 1, factor, axis=0, window=("kaiser", 8.0), padtype="line")
    out = decimate(x, factor)
    assert out.shape == ref.shape
    assert np.max(np.abs(out - ref)) <= 1e-13 * np.max(np.abs(ref))


def test_decimate_passes_the_band_and_stops_aliases():
    fs, factor = 50000.0, 20  # output 2500 Hz, Nyquist 1250 Hz
    t = np.arange(50000) / fs
    inband = decimate(np.sin(2 * math.pi * 200.0 * t)[:, None], factor)[:, 0]
    alias = decimate(np.sin(2 * math.pi * 2300.0 * t)[:, None], factor)[:, 0]  # would fold to 200 Hz
    mid = slice(100, -100)
    assert np.sqrt(2 * np.mean(inband[mid] ** 2)) == pytest.approx(1.0, abs=1e-3)
    assert np.sqrt(2 * np.mean(alias[mid] ** 2)) < 1e-4


def test_batch_kernel_cache_goes_stale_with_the_dynamics():
    st = os.stat(dynamics.__file__)
    for kernel in (batch.integrate_batch, batch.integrate_lanes):
        assert (st.st_mtime, st.st_size) in kernel._cache._cache_file._source_stamp
