"""The public API: ``from thermobearing import ...`` gives callables, lazily, and the calls a
notebook makes take names and arrays, not only package objects."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import thermobearing
from thermobearing import Bearing, Signal, bearing_frequencies, diagnose, get_bearing
from thermobearing.errors import InputError


def test_every_public_name_resolves_to_what_it_says():
    for name in thermobearing.__all__:
        assert getattr(thermobearing, name) is not None, name
    for name in ("simulate", "preset", "with_overrides", "read_signal", "get_bearing",
                 "bearing_frequencies", "diagnose"):
        assert callable(getattr(thermobearing, name)) and not isinstance(getattr(thermobearing, name), type(sys)), name
    assert thermobearing.datasets.records()[0] == "cwru/105.mat"
    with pytest.raises(AttributeError, match="no attribute 'nosuch'"):
        thermobearing.nosuch  # noqa: B018


def test_import_is_lazy():
    """`import thermobearing` (and so the CLI's start) loads neither numba nor xarray."""
    code = "import sys, thermobearing; print(sorted(m for m in ('numba', 'xarray', 'scipy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={"PYTHONPATH": ":".join(sys.path)}).stdout.strip()
    assert out == "[]"


def _outer_train():
    """Slipping impacts at the BPFO of a 6205-2RS ringing a 3.5 kHz resonance: an outer-race fault."""
    from test_diagnosis import impulse_train

    return impulse_train(bearing_frequencies("6205-2RS", 1797).bpfo_Hz)


def test_diagnose_takes_a_name_and_an_array_or_a_signal():
    x = _outer_train()
    by_name = diagnose(x, 12000.0, bearing="6205-2RS", speed_rpm=1797)
    by_object = diagnose(x, fs_Hz=12000.0, bearing=get_bearing("6205-2RS"), speed_rpm=1797.0)
    assert by_name.verdict == by_object.verdict == "outer"
    assert by_name.scores == by_object.scores
    sig = Signal(samples=x, fs_Hz=12000.0, unit="g", channel="X130_DE_time", speed_rpm=1797.0,
                 metadata={"format": "cwru-mat"})
    assert diagnose(sig).scores == by_name.scores  # the CWRU drive-end channel names its bearing
    assert diagnose(sig, bearing="6205-2RS").verdict == "outer"


@pytest.mark.parametrize("kw, match", [
    (dict(), "fs_Hz is required"),
    (dict(fs_Hz=12000.0), "bearing is required"),
    (dict(fs_Hz=12000.0, bearing="6205-2RS"), "rpm is required"),
    (dict(fs_Hz=12000.0, bearing=42, speed_rpm=1797), "bearing = 42 is not allowed"),
    (dict(fs_Hz=12000.0, bearing="nosuch", speed_rpm=1797), "unknown bearing"),
])
def test_diagnose_says_what_is_missing(kw, match):
    with pytest.raises(InputError, match=match):
        diagnose(np.zeros(24000), **kw)


def test_bearing_frequencies_take_rpm_like_diagnose():
    b = get_bearing("6205-2RS")
    assert isinstance(b, Bearing)
    f = bearing_frequencies(b, speed_rpm=1797, outer_rpm=-20)
    assert f.shaft_Hz == pytest.approx(1797 / 60) and f.outer_Hz == pytest.approx(-20 / 60)
    # a backward outer ring raises every defect frequency by 1 - f_o / f_i
    fixed = bearing_frequencies("6205-2RS", 1797)
    assert f.bpfo_Hz / fixed.bpfo_Hz == pytest.approx(1 + 20 / 1797, rel=1e-12)
    assert f.bdf_Hz == pytest.approx(2 * f.bsf_Hz) and fixed.bpfi_Hz / fixed.shaft_Hz == pytest.approx(5.4152, abs=1e-4)
