"""Dataset assembly of a simulation: the integrated record in, a labelled :class:`xarray.Dataset` out.

:func:`assemble` decimates the record of :func:`thermobearing.model.simulate.integrate_record` to
the output rate (docs/model.rst §8), adds the pedestal accelerometer signal (the sensor model,
:func:`pedestal_acceleration`), the tachometer and shaft channels and the attributes that
re-create the run (:func:`params_from_dataset`); :class:`BearingRun` is the ``ds.bearing`` view of
such a dataset. :mod:`thermobearing.model.simulate` (the driver) re-exports these names.
"""
from __future__ import annotations

import functools
import math

import numpy as np
import xarray as xr
from scipy import signal

from thermobearing.analysis.checks import short_repr
from thermobearing.errors import InputError
from thermobearing._version import __version__
from thermobearing.model import dynamics as dyn
from thermobearing.model.config import _toml_value, to_toml
from thermobearing.model.decimation import decimate
from thermobearing.model.defects import impact_summary, shaft_motion_np
from thermobearing.model.kinematics import RPM, cage_speed, race_frequencies
from thermobearing.model.params import RunParams


def _decimate(x, factor, output):
    if factor == 1:
        return x
    if output == "sample":
        return x[factor - 1::factor]
    return decimate(x, factor)  # resample_poly's filter and "line" ends, only the kept samples computed


def pedestal_acceleration(force_N, fs_Hz, mass_kg, resonance_Hz, damping_ratio):
    """Vertical pedestal acceleration from the vertical contact force: a = s^2 F / (m (s^2 + 2 zeta w s + w^2)).

    A single-degree-of-freedom pedestal (the sensor model of issue 2), discretised with the
    bilinear transform, pre-warped at the resonance: the resonance is exact, and away from it the
    response is low by (w_n / w_warped)^2, 2.4 % for 3 kHz at the 50 kHz record rate. The filter
    starts in its steady state for the first force sample, so the static weight causes no start-up
    transient.
    """
    b, a, zi = _sensor_filter(float(fs_Hz), float(mass_kg), float(resonance_Hz), float(damping_ratio))
    out, _ = signal.lfilter(b, a, force_N, zi=zi * force_N[0])
    return out


@functools.lru_cache(maxsize=64)
def _sensor_filter(fs_Hz, mass_kg, resonance_Hz, damping_ratio):
    """(b, a, steady-state initial conditions per unit input) of :func:`pedestal_acceleration`
    (the same for every run of a sweep point's sensor: designed once)."""
    w = 2 * math.pi * resonance_Hz
    ww = 2 * fs_Hz * math.tan(w / (2 * fs_Hz)) if resonance_Hz < fs_Hz / 2 else w
    b, a = signal.bilinear([1.0 / mass_kg, 0.0, 0.0], [1.0, 2 * damping_ratio * ww, ww * ww], fs=fs_Hz)
    zi = signal.lfilter_zi(b, a)
    for arr in (b, a, zi):
        arr.setflags(write=False)
    return b, a, zi


def _var(data, dims, units, long_name):
    return xr.Variable(dims, data, attrs={"units": units, "long_name": long_name})


def assemble(p: RunParams, dv, record, balls, events) -> xr.Dataset:
    """The labelled dataset of one integrated run (see :func:`~thermobearing.model.simulate.simulate_unchecked`).

    ``dv`` is the run's :class:`~thermobearing.model.simulate.Derived`; ``record``, ``balls`` and
    ``events`` are what :func:`~thermobearing.model.simulate.integrate_record` returns: the record
    at the internal rate is decimated to ``numerics.output_rate_Hz`` (docs/model.rst §8), the
    pedestal accelerometer signal, tachometer and shaft channels are added, and every parameter,
    derived constant and the kinematic frequencies go in the attributes.
    """
    n = p.numerics
    fs_rec = n.record_rate_Hz
    t_rec = (np.arange(record.shape[0]) + 1) / fs_rec
    # Interval-mean accelerations: (v_k - v_{k-1}) / T_record is exact for each record interval.
    vel = record[:, [dyn.R_VYI, dyn.R_VZI, dyn.R_VYO, dyn.R_VZO]]
    acc = np.diff(np.vstack([np.zeros((1, 4)), vel]), axis=0) * fs_rec
    sens = p.sensor
    a_ped = pedestal_acceleration(record[:, dyn.R_FPZ], fs_rec, dv.pedestal_mass_kg, sens.resonance_Hz,
                                  sens.damping_ratio)
    factor = int(round(fs_rec / n.output_rate_Hz))
    time = t_rec[factor - 1::factor] if n.output == "sample" else t_rec[::factor]
    dec = _decimate(np.column_stack([record, acc, a_ped]), factor, n.output)[:time.size]
    # Contact force and contact fraction are non-negative interval means: a FIR would ring below
    # zero, so they are averaged over each output interval instead.
    n_blocks = record.shape[0] // factor
    for col in (dyn.R_QP, dyn.R_CONTACT):
        block = record[:n_blocks * factor, col].reshape(n_blocks, factor).mean(axis=1)
        dec[:min(n_blocks, time.size), col] = block[:time.size]
    a_out = dec[:, -1]
    rng = np.random.default_rng(sens.noise_seed)
    if sens.snr_dB is not None:
        sigma = np.sqrt(np.mean((a_out - a_out.mean()) ** 2)) / 10 ** (sens.snr_dB / 20)
        a_out = a_out + rng.normal(0.0, sigma, a_out.size)
    r = dyn
    na = dyn.N_RECORD
    v = {
        "y_inner": _var(dec[:, r.R_YI], "time", "m", "inner-ring horizontal displacement y_i"),
        "z_inner": _var(dec[:, r.R_ZI], "time", "m", "inner-ring vertical displacement z_i"),
        "vy_inner": _var(dec[:, r.R_VYI], "time", "m/s", "inner-ring horizontal velocity"),
        "vz_inner": _var(dec[:, r.R_VZI], "time", "m/s", "inner-ring vertical velocity"),
        "ay_inner": _var(dec[:, na], "time", "m/s^2", "inner-ring horizontal acceleration (record-interval mean)"),
        "az_inner": _var(dec[:, na + 1], "time", "m/s^2", "inner-ring vertical acceleration"),
        "y_outer": _var(dec[:, r.R_YO], "time", "m", "outer-ring horizontal displacement y_o"),
        "z_outer": _var(dec[:, r.R_ZO], "time", "m", "outer-ring vertical displacement z_o"),
        "vy_outer": _var(dec[:, r.R_VYO], "time", "m/s", "outer-ring horizontal velocity"),
        "vz_outer": _var(dec[:, r.R_VZO], "time", "m/s", "outer-ring vertical velocity"),
        "ay_outer": _var(dec[:, na + 2], "time", "m/s^2", "outer-ring horizontal acceleration"),
        "az_outer": _var(dec[:, na + 3], "time", "m/s^2", "outer-ring vertical acceleration"),
        "omega_o": _var(dec[:, r.R_WO], "time", "rad/s", "outer-ring spin speed omega_o"),
        "theta_o": _var(dec[:, r.R_THO], "time", "rad", "outer-ring spin angle theta_o"),
        "pedestal_force": _var(dec[:, r.R_QP], "time", "N",
                               "pedestal normal contact force Q_p (eq 24), mean over the output interval"),
        "pedestal_force_z": _var(dec[:, r.R_FPZ], "time", "N", "vertical force of the outer ring on the pedestal"),
        "pedestal_force_y": _var(dec[:, r.R_FPY], "time", "N", "horizontal force of the outer ring on the pedestal"),
        "pedestal_contact": _var(dec[:, r.R_CONTACT], "time", "1",
                                 "fraction of steps in pedestal contact over the output interval"),
        "pedestal_acceleration": _var(a_out, "time", "m/s^2", "pedestal vertical acceleration (sensor)"),
    }
    if n.store_ball_forces:
        bq = balls[factor - 1::factor] if n.output == "sample" else balls[::factor]
        v["ball_force"] = _var(bq[:time.size], ("time", "ball"), "N", "ball contact force Q_j at the sample instant")
    if n.keep_record:
        v["vz_inner_record"] = _var(record[:, r.R_VZI], "time_record", "m/s", "inner-ring vertical velocity, record rate")
        v["vz_outer_record"] = _var(record[:, r.R_VZO], "time_record", "m/s", "outer-ring vertical velocity, record rate")
        v["pedestal_acceleration_record"] = _var(a_ped, "time_record", "m/s^2",
                                                 "pedestal vertical acceleration, record rate, no noise")
    coords = {"time": _var(time, "time", "s", "time")}
    if n.keep_record:
        coords["time_record"] = _var(t_rec, "time_record", "s", "time at the internal record rate")
    if n.store_ball_forces:
        coords["ball"] = _var(np.arange(1, p.bearing.n_balls + 1), "ball", "1", "ball number j")
    th_s, w_s = shaft_motion_np(p, time)
    tach_on = np.mod(th_s, 2 * np.pi) < math.radians(sens.tachometer_pulse_deg)
    v["tachometer"] = _var(np.where(tach_on, sens.tachometer_high_V, 0.0), "time", "V",
                           "once-per-revolution tachometer (rising edge at shaft angle 0, 2 pi, ...)")
    v["shaft_angle"] = _var(th_s, "time", "rad", "shaft (inner-ring) angle, integrated speed profile")
    v["shaft_speed"] = _var(w_s, "time", "rad/s", "shaft (inner-ring) speed omega_i")
    ds = xr.Dataset(v, coords=coords)
    analysed = t_rec > n.settle_time_s
    mean_wo = float(np.mean(record[analysed, r.R_WO])) if analysed.any() else float(record[-1, r.R_WO])
    # Kinematic frequencies at the mean shaft speed after settling (the constant speed, or the
    # profile's mean: a profile's lines sweep, see the shaft_speed channel).
    t_an = t_rec[analysed] if analysed.any() else t_rec[-1:]
    mean_wi = float(np.mean(shaft_motion_np(p, t_an)[1]))
    f_in, f_out = race_frequencies(mean_wi, mean_wo, n_balls=p.bearing.n_balls, d_i=dv.d_i, d_o=dv.d_o)
    wm = cage_speed(mean_wi, mean_wo, dv.d_i, dv.d_o, dv.d_m)
    f_bsf = (mean_wi - wm) * dv.d_i / dv.d_b / (2 * np.pi)
    attrs = {f"param.{k}": (str(v).lower() if isinstance(v, bool) else _toml_value(v) if isinstance(v, tuple) else v)
             for k, v in p.flat().items()}
    attrs.update({
        "title": "thermobearing simulation", "thermobearing_version": __version__,
        "config_toml": to_toml(p, comments=False),
        "fit_clearance_m": dv.fit_clearance_m, "hertz_constant_N_m1_5": dv.hertz_K,
        "outer_ring_fit": ("interference: held line-to-line in the bore, no spin (model.interference_fit, "
                           "docs/model.rst §2)") if dv.ring_held else "clearance",
        "inner_mass_kg": dv.m_i, "outer_mass_kg": dv.m_o, "outer_inertia_kg_m2": dv.j_o,
        "impact_force_inner_N": dv.impact_inner_N, "impact_force_outer_N": dv.impact_outer_N,
        "impact_force_ball_inner_N": dv.impact_ball_inner_N, "impact_force_ball_outer_N": dv.impact_ball_outer_N,
        "mean_omega_o_rad_s": mean_wo, "mean_omega_o_rpm": mean_wo / RPM,
        "f_inner_defect_Hz": f_in, "f_outer_defect_Hz": f_out, "shaft_Hz": mean_wi / (2 * np.pi),
        "f_ball_spin_Hz": f_bsf, "f_ball_defect_Hz": 2 * f_bsf, "f_cage_Hz": wm / (2 * np.pi),
    })
    attrs.update(impact_summary(p, events))
    ds.attrs.update(attrs)
    return ds


def params_from_dataset(ds: xr.Dataset) -> RunParams:
    """Re-create the :class:`RunParams` of a simulation from its ``config_toml`` attribute."""
    from thermobearing.model.config import loads_toml

    if not isinstance(ds, xr.Dataset) or not isinstance(ds.attrs.get("config_toml"), str):
        raise InputError(f"ds = {short_repr(ds)} is not allowed: the dataset of a simulation, whose attribute config_toml "
                         "holds its parameters (simulate(), or xarray.load_dataset of a file it wrote)")
    return loads_toml(ds.attrs["config_toml"])


@xr.register_dataset_accessor("bearing")
class BearingRun:
    """``ds.bearing``: the result-object view of a simulation dataset (from :func:`simulate` or a file).

    ``ds.bearing.plot()`` (a matplotlib Figure; ``ds.bearing.plot("run.png")`` also writes it),
    ``ds.bearing.to_netcdf("run.nc")`` (atomic, no overwrite without ``overwrite=True``), ``ds.bearing.params()`` (the :class:`RunParams` that re-create it) and
    ``ds.bearing.features()`` (:func:`thermobearing.analysis.spectra.features`).
    """

    def __init__(self, ds: xr.Dataset):
        self._ds = ds

    def params(self) -> RunParams:
        """The :class:`RunParams` that re-create this run."""
        return params_from_dataset(self._ds)

    def features(self) -> dict:
        """Per-run summary (:func:`thermobearing.analysis.spectra.features`)."""
        from thermobearing.analysis.spectra import features

        return features(self._ds)

    def plot(self, path=None, overwrite: bool = False):
        """The run over time as a matplotlib Figure (:func:`thermobearing.model.plots.plot_run`);
        written to ``path`` too if given (an existing file only with ``overwrite=True``)."""
        from thermobearing.model.plots import plot_run

        return plot_run(self._ds, path, overwrite)

    def to_netcdf(self, path, overwrite: bool = False):
        """Write the dataset to ``path`` (NetCDF4, h5netcdf), atomically; returns the path."""
        from thermobearing.io.outputs import write_netcdf

        return write_netcdf(self._ds, path, overwrite)
