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


_KERNEL = """
from numba import njit
import dep
from thermobearing.model._numba_cache import depends_on

@njit(cache=True)
def kernel(x):
    return dep.rhs(x)

if {tie}:
    depends_on(kernel, dep)
print(kernel(1.0), kernel.stats.cache_hits.get(kernel.signatures[0], 0) if kernel.signatures else 0)
"""


def test_a_cached_kernel_returns_the_edited_dependency_and_reuses_an_unchanged_one(tmp_path):
    """The cache's content, not only its stamp: a kernel compiled from another module (as the batch
    kernels compile dynamics.py) and tied to it by depends_on returns the new result after that
    module is edited, and the cached one (a cache hit, same value) when nothing changed; untied,
    numba's own cache returns the stale result."""
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"),
           "PYTHONPATH": os.pathsep.join([str(tmp_path), *filter(None, [os.environ.get("PYTHONPATH")])])}
    dep = tmp_path / "dep.py"

    def run(script):
        out = subprocess.run([sys.executable, str(tmp_path / script)], env=env, capture_output=True, text=True,
                             timeout=300)
        assert out.returncode == 0, out.stderr
        value, hits = out.stdout.split()
        return float(value), int(hits)

    for name, tie in (("tied.py", True), ("untied.py", False)):
        (tmp_path / name).write_text(_KERNEL.format(tie=tie))
    dep.write_text("from numba import njit\n\n@njit\ndef rhs(x):\n    return x + 1.0\n")
    assert run("tied.py") == (2.0, 0) and run("untied.py") == (2.0, 0)
    assert run("tied.py") == (2.0, 1)  # same sources: the cached code, the same value
    st = dep.stat()
    dep.write_text("from numba import njit\n\n@njit\ndef rhs(x):\n    return x + 10.0\n")
    os.utime(dep, (st.st_atime + 2, st.st_mtime + 2))
    assert run("tied.py") == (11.0, 0)  # the edited right-hand side, recompiled
    assert run("untied.py")[0] == 2.0  # numba alone: stale


def test_the_dynamics_kernels_are_stamped_with_the_modules_they_compile_in():
    """dynamics.py compiles the defect kernels of impacts.py and the constants of slots.py into its
    integrator, and batch.py all three: each cached kernel's stamp carries those files' stamps, so an
    edit of any of them recompiles it instead of running the old code."""
    from thermobearing.model import batch, dynamics, impacts, slots

    def stamps(*mods):
        return [(os.stat(m.__file__).st_mtime, os.stat(m.__file__).st_size) for m in mods]

    for kernel, mods in ((dynamics.integrate, (impacts, slots)), (dynamics.rhs, (impacts, slots)),
                         (impacts.detect_impacts, (slots,)), (batch.integrate_batch, (dynamics, impacts, slots))):
        stamp = kernel._cache._cache_file._source_stamp
        assert list(stamp[1:]) == stamps(*mods), kernel
