"""Which outer-ring spin law a diagnosis uses for a recording (docs/model.rst §10).

A simulation file carries its own materials and, in prescribed mode, its own law and constant: a
diagnosis of it uses them, as the simulation did. A fixed-ring or dynamic-mode simulation followed
no law: at its own temperature its diagnosis uses the outer-ring speed it ran with (0, or the mean
spin of eq 22 stored in the file). Any other recording uses the named law (default
``rolling``) on the bearing's catalogue materials. One function for the API and the CLI, so that
``diagnose(read_signal(f))`` and ``thermobearing diagnose f`` agree.
"""
from __future__ import annotations

import dataclasses

from thermobearing.errors import InputError


def recording_spin_law(metadata: dict, bearing, speed_rpm: float, temperature_K: float | None, law: str | None = None):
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
        Operating temperature; None: no law (returns ``(law, None)``).
    law : str, optional
        A name of :data:`thermobearing.model.spin.LAW_NAMES`; default the simulation's own
        prescribed law, else :data:`~thermobearing.model.spin.DEFAULT_LAW`.

    Returns
    -------
    (str or callable or None, dict or None)
        What ``diagnose(spin_law=...)`` takes, and the law's account (name, constant, materials,
        reason) for the output.
    """
    from thermobearing.model.spin import DEFAULT_LAW, LAW_NAMES, get_law, spin_for_bearing, spin_rpm_for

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
        own_spin = _run_spin(p, metadata, temperature_K) if law is None else None
        if own_spin is not None:
            return own_spin
        own = p.model.spin_mode == "prescribed" and law in (None, p.model.spin_law)
        name = p.model.spin_law if own else (law or DEFAULT_LAW)
        c = p.model.spin_coefficient if own and p.model.spin_coefficient is not None else get_law(name).coefficient

        def from_run(speed_rpm, T):
            return float(spin_rpm_for(with_overrides(p, speed_rpm=speed_rpm), T, name, c))

        why = ("the simulation's own prescribed law" if own else
               ("the law asked for" if law else "default law")) + \
            f", with its materials ({p.bearing_material.name} in {p.pedestal_material.name}): {get_law(name).describe()}"
        return from_run, {"outer_rpm": from_run(speed_rpm, temperature_K), "law": name, "coefficient": c,
                          "ring_material": p.bearing_material.name, "housing_material": p.pedestal_material.name,
                          "reason": why}
    est = spin_for_bearing(bearing, speed_rpm, temperature_K, law)
    return est.law, est.as_dict()


def _run_spin(p, metadata: dict, temperature_K: float):
    """A fixed-ring or dynamic-mode simulation at its own temperature: the outer-ring speed it ran
    with (0, or its mean spin from eq 22), not a law it did not follow; None otherwise. (A fixed
    ring at 600 K was searched at the rolling law's -12.4 rpm, and the output said it turned.)"""
    import math

    mode = p.model.spin_mode
    if mode not in ("fixed", "dynamic") or not math.isclose(temperature_K, p.operating.temperature_K, rel_tol=1e-9):
        return None
    if mode == "fixed":
        rpm, why = 0.0, "the simulation's own outer ring: held fixed (spin_mode = 'fixed')"
    else:
        mean = metadata.get("mean_omega_o_rpm")
        if mean is None or not math.isfinite(float(mean)):
            return None
        rpm = float(mean)
        why = ("the simulation's own outer ring: its mean spin over the run from the paper's dynamic "
               "equations (spin_mode = 'dynamic', eq 22), measured, not a law")

    def from_run(speed_rpm, T):
        return rpm

    return from_run, {"outer_rpm": rpm, "law": f"none (spin_mode {mode})", "coefficient": None,
                      "ring_material": p.bearing_material.name, "housing_material": p.pedestal_material.name,
                      "reason": why}
