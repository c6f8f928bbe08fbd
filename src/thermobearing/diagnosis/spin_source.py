"""Which outer-ring spin law a diagnosis uses for a recording (docs/model.rst §10).

A simulation file carries its own materials and, in prescribed mode, its own law and constant: a
diagnosis of it uses them, as the simulation did. Any other recording uses the named law (default
``rolling``) on the bearing's catalogue materials. One function for the API and the CLI, so that
``diagnose(read_signal(f))`` and ``thermobearing diagnose f`` agree.
"""
from __future__ import annotations

import dataclasses
import math

from thermobearing.errors import InputError
from thermobearing.renames import renamed_kwargs


@renamed_kwargs(law="spin_law")
def recording_spin_law(metadata: dict, bearing, speed_rpm: float, temperature_K: float | None,
                       spin_law: str | None = None):
    """The spin law for :func:`~thermobearing.diagnosis.verdict.diagnose` and its account.

    Parameters
    ----------
    metadata : dict
        ``Signal.metadata`` of the recording.
    bearing : Bearing
        The bearing diagnosed.
    speed_rpm : float
        Shaft speed, rpm.
    temperature_K : float or None
        Operating temperature; None: no law (returns ``(spin_law, None)``).
    spin_law : str, optional
        A name of :data:`thermobearing.model.spin.LAW_NAMES`; default the simulation's own
        prescribed law, else :data:`~thermobearing.model.spin.DEFAULT_LAW` (``law``: its
        deprecated spelling).

    Returns
    -------
    (str or callable or None, dict or None)
        What ``diagnose(spin_law=...)`` takes, and the law's account (name, constant, materials,
        reason) for the output.
    """
    from thermobearing.model.spin import DEFAULT_LAW, LAW_NAMES, get_law, spin_for_bearing, spin_rpm_for

    law = spin_law
    if law is not None:
        law = law.strip().lower()
        if law not in LAW_NAMES:
            raise InputError(f"spin law {law!r} is not allowed: one of " + ", ".join(LAW_NAMES))
    if temperature_K is None:
        return law, None
    config = metadata.get("attrs", {}).get("config_toml") if metadata.get("format") == "netcdf" else None
    if isinstance(config, str):
        from thermobearing.model.config import config_source, loads_toml
        from thermobearing.model.params import with_overrides

        p = dataclasses.replace(loads_toml(config, config_source(metadata)), bearing=bearing)
        try:
            mean_rpm = float(metadata.get("attrs", {}).get("mean_omega_o_rpm"))
        except (TypeError, ValueError):  # absent, or not a number
            mean_rpm = math.nan
        if p.model.spin_mode != "prescribed" and law is None and math.isfinite(mean_rpm):
            # The model's own spin (eq 22) is what the run did: no law describes it better than the
            # run's own mean (a law here would invent a spin the file contradicts).
            file_rpm = float(p.operating.speed_rpm)

            def as_simulated(speed_rpm, T):
                return mean_rpm * float(speed_rpm) / file_rpm

            why = (f"the simulation's own spin: {p.model.spin_mode} mode, its mean over the run "
                   f"(mean_omega_o_rpm = {mean_rpm:+.3g} rpm, docs/model.rst §10), not a law")
            return as_simulated, {"outer_rpm": as_simulated(speed_rpm, temperature_K), "name": "as simulated",
                                  "coefficient": None, "ring_material": p.bearing_material.name,
                                  "housing_material": p.pedestal_material.name, "reason": why}
        own = p.model.spin_mode == "prescribed" and law in (None, p.model.spin_law)
        name = p.model.spin_law if own else (law or DEFAULT_LAW)
        c = p.model.spin_coefficient if own and p.model.spin_coefficient is not None else get_law(name).coefficient

        def from_run(speed_rpm, T):
            return float(spin_rpm_for(with_overrides(p, speed_rpm=speed_rpm), T, name, c))

        why = ("the simulation's own prescribed law" if own else
               ("the law asked for" if law else "default law")) + \
            f", with its materials ({p.bearing_material.name} in {p.pedestal_material.name}): {get_law(name).describe()}"
        return from_run, {"outer_rpm": from_run(speed_rpm, temperature_K), "name": name, "coefficient": c,
                          "ring_material": p.bearing_material.name, "housing_material": p.pedestal_material.name,
                          "reason": why}
    est = spin_for_bearing(bearing, speed_rpm, temperature_K, law)
    return est.name, est.as_dict()

