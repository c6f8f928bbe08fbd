"""Determinism: the same configuration and seed give bit-identical arrays across runs, processes and
sweep worker counts; the noise seed alone decides the noise."""
from __future__ import annotations

import re
import concurrent.futures as cf
import multiprocessing as mp

import numpy as np
import pytest

import fuzzstats
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import simulate

TINY = {"duration_s": 0.02, "settle_time_s": 0.0, "output_rate_Hz": 2500.0, "record_rate_Hz": 50000.0}
POINTS = [{"temperature_K": 300.0, "defect": "inner"}, {"temperature_K": 450.0, "defect": "outer"},
          {"temperature_K": 600.0, "defect": "inner", "snr_dB": 10.0, "noise_seed": 3},
          {"temperature_K": 200.0, "defect": "none", "spin_mode": "prescribed"}]


def tiny(**kw):
    return with_overrides(preset(), {**TINY, **kw})


def assert_identical(a, b):
    assert sorted(a.data_vars) == sorted(b.data_vars)
    for k in list(a.data_vars) + list(a.coords):
        x, y = a[k].values, b[k].values
        assert x.dtype == y.dtype and x.shape == y.shape, k
        assert x.tobytes() == y.tobytes(), f"{k} differs"  # bit-identical, NaN-safe
    for k, v in a.attrs.items():
        if re.match(r"^(first|last)_impact_\w+_s$", k) and v == v:
            # A crossing time interpolated inside a step is compiled in another context in the
            # batched kernel (sweeps) and may differ in its last bit; the state never does.
            assert b.attrs[k] == pytest.approx(v, rel=1e-12, abs=1e-15), k
            continue
        assert b.attrs[k] == v or (v != v and b.attrs[k] != b.attrs[k]), k


def test_same_config_twice_bit_identical():
    for pt in POINTS:
        p = tiny(**pt)
        with fuzzstats.case("determinism.repeat"):
            assert_identical(simulate(p, progress=False), simulate(p, progress=False))


def _run(pt):
    return {k: v.values.tobytes() for k, v in simulate(tiny(**pt), progress=False).data_vars.items()}


def test_same_across_processes():
    """1 and 2 worker processes give the bytes of the in-process run."""
    here = [_run(pt) for pt in POINTS]
    ctx = mp.get_context("spawn")
    for workers in (1, 2):
        with cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as ex:
            there = list(ex.map(_run, POINTS))
        for a, b in zip(here, there):
            with fuzzstats.case(f"determinism.processes={workers}"):
                assert a == b


def test_sweep_workers_1_and_2_identical(tmp_path):
    import thermobearing.sweep.run as sweep
    base = tiny(duration_s=0.1)  # the features need a few spectral bins per band (0.02 s: ValueError, point failed)
    r1 = sweep.run_sweep(POINTS, base, tmp_path / "w1", workers=1, progress=False)
    r2 = sweep.run_sweep(POINTS, base, tmp_path / "w2", workers=2, progress=False)
    assert r1.done == r2.done == len(POINTS) and r1.failed == r2.failed == 0
    for i in range(len(POINTS)):
        with fuzzstats.case("determinism.sweep workers 1 vs 2"):
            a, b = r1.dataset(i), r2.dataset(i)
            assert_identical(a.load(), b.load())
            assert_identical(a, simulate(with_overrides(base, POINTS[i]), progress=False))
    f1 = r1.features.drop(columns=[c for c in r1.features.columns if "wall" in c])
    f2 = r2.features.drop(columns=[c for c in r2.features.columns if "wall" in c])
    assert f1.equals(f2)


def test_noise_seed():
    a = simulate(tiny(snr_dB=20.0, noise_seed=7), progress=False)
    b = simulate(tiny(snr_dB=20.0, noise_seed=7), progress=False)
    c = simulate(tiny(snr_dB=20.0, noise_seed=8), progress=False)
    clean = simulate(tiny(), progress=False)
    assert_identical(a, b)
    x, y = a["pedestal_acceleration"].values, c["pedestal_acceleration"].values
    assert np.all(np.isfinite(x)) and not np.array_equal(x, y)
    assert not np.array_equal(x, clean["pedestal_acceleration"].values)
    for k in a.data_vars:  # the noise touches the sensor signal only
        if k != "pedestal_acceleration":
            assert a[k].values.tobytes() == c[k].values.tobytes() == clean[k].values.tobytes(), k
