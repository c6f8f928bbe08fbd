"""The inputs of :func:`~thermobearing.diagnosis.verdict.diagnose`: a Signal or an array, the bearing,
the speed and the temperature, checked with one-line errors (docs/diagnosis.rst §3)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from thermobearing.analysis.checks import check_fs, check_number, check_signal
from thermobearing.errors import InputError
from thermobearing.model.catalogue import get_bearing, recording_bearing
from thermobearing.model.params import Bearing, Operating

_OPERATING_T = next(f for f in dataclasses.fields(Operating) if f.name == "temperature_K")
_TEMPERATURE_RANGE_K = (_OPERATING_T.metadata["lo"], _OPERATING_T.metadata["hi"])


def _inputs(x, fs_Hz, bearing, rpm, temperature_K, outer_rpm):
    """(samples, fs_Hz, Bearing, rpm, temperature_K) from a Signal or an array, a Bearing or a name."""
    if hasattr(x, "samples") and hasattr(x, "fs_Hz"):  # a Signal (io.readers); duck-typed: io stays a leaf
        sig = x
        fs_Hz = sig.fs_Hz if fs_Hz is None else fs_Hz
        rpm = sig.speed_rpm if rpm is None else rpm
        if bearing is None:
            named = recording_bearing(sig.metadata, sig.channel)
            if named is None:
                raise InputError(f"the recording {sig.channel!r} names no bearing: pass bearing=, a catalogue "
                                 "name such as '6205-2RS' or a Bearing")
            bearing = named[0]
        if rpm is None:
            raise InputError("the recording states no shaft speed: pass speed_rpm=")
        if temperature_K is None and outer_rpm is None:
            temperature_K = stated_temperature(sig)  # a simulation, a CSV sidecar: as the command line does
        x = sig.samples
    elif fs_Hz is None:
        raise InputError("fs_Hz is required with an array: diagnose(x, fs_Hz, bearing=..., speed_rpm=...), or pass a "
                         "Signal from read_signal()")
    if bearing is None:
        raise InputError("bearing is required: a catalogue name such as '6205-2RS', a TOML file or a Bearing")
    if isinstance(bearing, str):
        bearing = get_bearing(bearing)
    elif not isinstance(bearing, Bearing):
        raise InputError(f"bearing = {bearing!r} is not allowed: a catalogue name, a TOML file or a Bearing")
    if rpm is None:
        raise InputError("speed_rpm is required: the shaft speed, rpm")
    fs = check_fs(fs_Hz)
    rpm = check_number(rpm, "speed_rpm", lo=0, lo_open=True, allowed="the shaft speed must be a finite number > 0")
    return check_signal(x, ndim=1, min_samples=0), fs, bearing, rpm, check_temperature(temperature_K)


def stated_temperature(sig):
    """The temperature a recording states (a simulation, a CSV sidecar), K, or None; one that is no
    temperature (-5, "hot", inf) is a one-line :class:`InputError` naming the file, never skipped silently."""
    stated = sig.metadata.get("temperature_K")
    if stated is None:
        return None
    where = sig.metadata.get("sidecar") or sig.source or "the recording"
    return check_temperature(stated, f"{where}: temperature_K")


def check_temperature(temperature_K, name: str = "temperature_K"):
    """``temperature_K`` as a float in the model's range (``operating.temperature_K``: > 0 and <= 3000 K),
    None unchanged, else a one-line :class:`InputError` (inf K gave NaN spin and warnings)."""
    if temperature_K is None:
        return None
    lo, hi = _TEMPERATURE_RANGE_K
    ok = isinstance(temperature_K, (int, float, np.floating, np.integer)) and not isinstance(temperature_K, bool)
    t = float(temperature_K) if ok else math.nan
    if not (math.isfinite(t) and lo < t <= hi):
        raise InputError(f"{name} {temperature_K!r} is not allowed: a temperature in K, > {lo:g} and <= {hi:g} "
                         "(the model's operating.temperature_K range)")
    return t
