"""``thermobearing frequencies``: defect frequencies for a fixed and a spinning outer ring.

Prints FTF, BPFO, BPFI, BSF and BDF = 2 x BSF, the ball defect frequency (docs/diagnosis.rst §1) for a fixed outer ring and, when a
spin is given or follows from a temperature, for a spinning one, with harmonics and the sidebands
that decide a diagnosis: BPFI harmonics +- f_shaft, BPFO harmonics +- ``|f_o|``, BDF harmonics +- FTF.

The outer-ring spin comes from ``--outer-rpm`` or from a named temperature spin law
(:mod:`thermobearing.model.spin`, docs/model.rst §10) with ``--spin-law``, which needs
``--temperature-K``; ``--temperature-K`` alone implies ``--spin-law rolling``. Every law takes the
clearance growth of the bearing's own ring and housing materials: a steel bearing in a steel
housing does not spin; a bearing whose materials are not known is refused. With a temperature it
also prints the fit clearance delta_0'(T) those laws are built from (eq 2, docs/model.rst §2).
"""
from __future__ import annotations

import json
import math

from thermobearing.model.catalogue import get_bearing
from thermobearing.errors import InputError
from thermobearing.renames import add_alias
from thermobearing.model.kinematics import DefectFrequencies, bearing_frequencies
from thermobearing.model.spin import (DEFAULT_LAW, LAW_NAMES, MATERIALS, fit_clearance_for_bearing, get_law,
                                      spin_for_bearing)

#: ``--spin-law`` names; ``paper2021`` is the earlier name of ``tables``.
SPIN_LAWS = LAW_NAMES
LAW_ALIASES = {"paper2021": "tables"}
MAX_HARMONICS = 50

#: family key -> (label, attribute of DefectFrequencies, sideband spacing description)
FAMILIES = {
    "bpfo": ("BPFO", "bpfo_Hz", "|f_o|"),
    "bpfi": ("BPFI", "bpfi_Hz", "f_shaft"),
    "bdf": ("BDF", "bdf_Hz", "FTF"),
}
QUANTITIES = (("FTF", "ftf_Hz"), ("BPFO", "bpfo_Hz"), ("BPFI", "bpfi_Hz"), ("BSF", "bsf_Hz"),
              ("BDF", "bdf_Hz"))


EXAMPLES = """examples:
  thermobearing frequencies --bearing 6205-2RS --speed-rpm 1797
  thermobearing frequencies --speed-rpm 2400 --temperature-K 600 --json      # the paper's bearing, spin law at 600 K
  thermobearing frequencies --bearing MFPT --speed-rpm 1500 --outer-rpm -30 --harmonics 5
"""


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "frequencies", help="defect frequencies (FTF, BPFO, BPFI, BSF, BDF = 2 x BSF) with outer-ring spin",
        description="Defect frequencies of a bearing for a fixed and a spinning outer ring, with harmonics "
                    "and the sidebands of docs/diagnosis.rst §1.")
    p.add_argument("--bearing", default="paper2021",
                   help="catalogue name (paper2021, 6204, 6205-2RS, 6203-2RS, MFPT, ZA-2115, aliases such as "
                        "cwru-de) or a TOML file with a [bearing] table (default: paper2021)")
    p.add_argument("--speed-rpm", dest="speed_rpm", metavar="RPM", help="shaft (inner-ring) speed, rpm, 0.001 to 1e5 (required)")
    add_alias(p, "--rpm", "--speed-rpm", metavar="RPM")
    p.add_argument("--temperature-K", dest="temperature_K", metavar="T",
                   help=f"operating temperature, K: the outer-ring spin from --spin-law (default {DEFAULT_LAW}); not with --outer-rpm")
    p.add_argument("--outer-rpm", dest="outer_rpm", metavar="RPM",
                   help="outer-ring speed, rpm, signed (negative: backward, against the shaft); default: fixed, "
                        "or the spin law with --temperature-K")
    p.add_argument("--spin-law", dest="spin_law", metavar="LAW",
                   help="outer-ring spin from a named temperature law (docs/model.rst §10): " + ", ".join(SPIN_LAWS)
                        + f" (default {DEFAULT_LAW}; needs --temperature-K)")
    p.add_argument("--housing-material", dest="housing_material", metavar="M",
                   help="housing material for the spin law, one of " + ", ".join(MATERIALS)
                        + " (default: the catalogue's)")
    p.add_argument("--harmonics", default="3", metavar="N", help=f"harmonics per family, 1..{MAX_HARMONICS} (default 3)")
    p.add_argument("--sidebands", default="1", metavar="M", help="sideband orders around each harmonic, 0..10 (default 1)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.set_defaults(func=run)


def _number(text, option: str, allowed: str, ok) -> float:
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise InputError(f"{option} {text!r} is not allowed: {allowed}") from None
    if not math.isfinite(v) or not ok(v):
        raise InputError(f"{option} {text!r} is not allowed: {allowed}")
    return v


def _integer(text, option: str, lo: int, hi: int) -> int:
    v = _number(text, option, f"an integer from {lo} to {hi}", lambda x: x.is_integer() and lo <= x <= hi)
    return int(v)


def spinning_outer_rpm(rpm: float, temperature_K: float | None, outer_rpm: float | None,
                       spin_law: str | None, bearing=None, housing_material: str | None = None
                       ) -> tuple[float | None, str | None, dict | None]:
    """Outer-ring speed, rpm, where it came from, and the spin law's account; Nones without a spin.

    Parameters
    ----------
    rpm : float
        Shaft speed, rpm.
    temperature_K : float or None
        Operating temperature, K.
    outer_rpm : float or None
        Given outer-ring speed, rpm.
    spin_law : str or None
        A name of :data:`thermobearing.model.spin.LAW_NAMES` (default ``rolling`` when only a
        temperature is given), evaluated for ``bearing``'s own materials
        (:func:`thermobearing.model.spin.spin_for_bearing`).
    bearing : Bearing, optional
        Default: paper2021.
    housing_material : str, optional
        Replaces the catalogue's housing material.
    """
    if outer_rpm is not None and spin_law is not None:
        raise InputError("--outer-rpm and --spin-law are not allowed together: give one of them")
    if outer_rpm is not None and temperature_K is not None:
        # as diagnose: the temperature would be printed but not used
        raise InputError("--outer-rpm and --temperature-K are not allowed together: the outer-ring spin comes from one "
                         "of them (the speed given, or the spin law at that temperature)")
    if housing_material is not None and temperature_K is None:
        raise InputError(f"--housing-material {housing_material!r} is not allowed without --temperature-K: it only "
                         "enters the spin law at a temperature")
    if outer_rpm is not None:
        return outer_rpm + 0.0, "--outer-rpm", None  # + 0.0: --outer-rpm -0 is no spin, not a signed zero
    if spin_law is None and temperature_K is None:
        return None, None, None
    law = None
    if spin_law is not None:
        law = LAW_ALIASES.get(spin_law.strip().lower(), spin_law.strip().lower())
        if law not in SPIN_LAWS:
            raise InputError(f"--spin-law {spin_law!r} is not allowed: one of " + ", ".join(SPIN_LAWS))
    if temperature_K is None:
        raise InputError(f"--spin-law {spin_law} needs --temperature-K: the spin follows from the temperature")
    if housing_material is not None and housing_material not in MATERIALS:
        raise InputError(f"--housing-material {housing_material!r} is not allowed: one of " + ", ".join(MATERIALS))
    est = spin_for_bearing(get_bearing("paper2021") if bearing is None else bearing, rpm, temperature_K, law,
                           housing_material=housing_material)
    return est.outer_rpm, f"spin law {est.name} at {temperature_K:g} K", est.as_dict()


def families(f: DefectFrequencies, harmonics: int, sidebands: int) -> dict[str, list[dict]]:
    """Harmonics k = 1..harmonics of BPFO, BPFI, BDF with their sidebands (docs/diagnosis.rst §1).

    Sideband spacing: ``|f_o|`` around BPFO (none for a fixed ring), f_shaft = ``|f_i|`` around BPFI, FTF
    around BDF. Each entry: ``order``, ``Hz``, ``spacing_Hz``, ``lower_Hz`` and ``upper_Hz`` (lists,
    sideband order 1..sidebands).
    """
    spacing = {"bpfo": abs(f.outer_Hz), "bpfi": abs(f.shaft_Hz), "bdf": abs(f.ftf_Hz)}
    out: dict[str, list[dict]] = {}
    for key, (_, attr, _) in FAMILIES.items():
        base, s = getattr(f, attr), spacing[key]
        m = sidebands if s > 0 else 0
        out[key] = [dict(order=k, Hz=k * base, spacing_Hz=s,
                         lower_Hz=[k * base - j * s for j in range(1, m + 1)],
                         upper_Hz=[k * base + j * s for j in range(1, m + 1)])
                    for k in range(1, harmonics + 1)]
    return out


def _case(bearing, rpm: float, outer_rpm: float, harmonics: int, sidebands: int, source: str) -> dict:
    f = bearing_frequencies(bearing, rpm, outer_rpm)
    shaft_Hz = rpm / 60.0
    d = {"outer_rpm": outer_rpm, "source": source, **f.as_dict(),
         "orders": {attr.removesuffix("_Hz"): getattr(f, attr) / shaft_Hz for _, attr in QUANTITIES},
         "families": families(f, harmonics, sidebands)}
    return d


def compute(bearing_name: str, speed_rpm: float, temperature_K=None, outer_rpm=None, spin_law=None,
            harmonics: int = 3, sidebands: int = 1, housing_material: str | None = None) -> dict:
    """The whole report as a plain dict (what ``--json`` prints).

    Frequencies in Hz, speeds in rpm, ``orders`` as multiples of the shaft rate; ``spin_law``
    is the law's account (name, c_s, materials, reason) or None when no law was used;
    ``fit_clearance_m`` the diametral fit clearance delta_0'(T) of eq 2 at ``temperature_K``
    (:func:`thermobearing.model.spin.fit_clearance_for_bearing`, the materials and housing of the
    spin laws), None without a temperature, and ``fit_clearance_source`` what it was computed from
    (or why it was not).
    """
    rpm = speed_rpm
    bearing = get_bearing(bearing_name)
    outer, source, law = spinning_outer_rpm(rpm, temperature_K, outer_rpm, spin_law, bearing, housing_material)
    if outer is not None and abs(rpm - outer) < 1e-9 * rpm:
        raise InputError(f"--outer-rpm {outer:.10g} is not allowed: equal to the shaft speed, the rings would not "
                         "roll against each other")
    shaft_Hz = rpm / 60.0
    # Only with a temperature: then the spin law has already required the bearing's materials.
    fit = None if temperature_K is None else fit_clearance_for_bearing(bearing, temperature_K,
                                                                       housing_material=housing_material)
    fixed = _case(bearing, rpm, 0.0, harmonics, sidebands, "fixed outer ring")
    spinning = None if outer is None else _case(bearing, rpm, outer, harmonics, sidebands, source)
    return {
        "bearing": {"name": bearing.name, "n_balls": bearing.n_balls, "ball_diameter_m": bearing.ball_diameter_m,
                    "pitch_diameter_m": bearing.pitch_diameter_m, "contact_angle_deg": bearing.contact_angle_deg},
        "speed_rpm": rpm, "shaft_Hz": shaft_Hz, "temperature_K": temperature_K,
        "harmonics": harmonics, "sidebands": sidebands,
        "fit_clearance_m": None if fit is None else fit.fit_clearance_m,
        "fit_clearance_source": fit.describe() if fit is not None else (
            "not computed: it needs --temperature-K (eq 2, docs/model.rst §2)"),
        "fixed": fixed, "spinning": spinning, "spin_law": law,
        "spin_factor": None if outer is None else abs(1.0 - outer / rpm),
        "other_spin_laws_rpm": _other_laws(bearing, rpm, temperature_K, law, housing_material),
    }


def _other_laws(bearing, rpm, temperature_K, law, housing_material):
    """law -> outer-ring spin, rpm, of the laws not used, at the same temperature (None without a law):
    the laws differ by up to 6x (docs/model.rst §10), and a prescribed-mode simulation uses its own
    ``model.spin_law`` (default ``tables``), not this command's default."""
    if law is None or temperature_K is None:
        return None
    return {name: spin_for_bearing(bearing, rpm, temperature_K, name, housing_material=housing_material).outer_rpm
            for name in SPIN_LAWS if name != law.get("name")}


def _signed(v: float, nd: int) -> str:
    """``v`` with its sign, except where it rounds to zero: ``0.000``, never ``-0.000`` or ``+0.000``."""
    text = f"{v:+.{nd}f}"
    return text[1:] if float(text) == 0 else text


def format_table(r: dict) -> str:
    """The readable report."""
    b = r["bearing"]
    lines = [f"bearing   {b['name']}: {b['n_balls']} balls, d = {b['ball_diameter_m'] * 1e3:.3f} mm, "
             f"D = {b['pitch_diameter_m'] * 1e3:.3f} mm, alpha = {b['contact_angle_deg']:g} deg",
             f"shaft     {r['speed_rpm']:g} rpm = {r['shaft_Hz']:.4f} Hz"
             + ("" if r["temperature_K"] is None else f"; temperature {r['temperature_K']:g} K")]
    if r["fit_clearance_m"] is None:
        lines.append(f"fit       clearance delta_0'(T) {r['fit_clearance_source']}")
    else:
        lines.append(f"fit       clearance delta_0'(T) = {r['fit_clearance_m'] * 1e6:.3f} um, "
                     f"{r['fit_clearance_source']}")
    s = r["spinning"]
    if s is None:
        lines.append("outer     fixed (no spin given: --outer-rpm, or --temperature-K with a --spin-law)")
    elif s["outer_rpm"] == 0:
        lines.append(f"outer     not spinning: 0 rpm ({s['source']}); defect frequencies as for a fixed ring")
    else:
        lines.append(f"outer     spinning at {_signed(s['outer_rpm'], 3)} rpm = {_signed(s['outer_Hz'], 4)} Hz "
                     f"({s['source']}); defect frequencies x {r['spin_factor']:.5f}")
        if r.get("spin_law"):
            lines.append(f"spin law  {r['spin_law']['reason']}")
        if r.get("other_spin_laws_rpm"):
            lines.append("other laws " + ", ".join(f"{k} {_signed(v, 2)} rpm ({get_law(k).kind})"
                                                  for k, v in r["other_spin_laws_rpm"].items())
                         + " (a prescribed-mode simulation uses its model.spin_law, default tables)")
    lines.append("")
    head = f"{'':8}{'fixed [Hz]':>14}{'x shaft':>10}"
    if s is not None:
        head += f"{'spinning [Hz]':>16}{'x shaft':>10}{'shift [Hz]':>12}"
    lines.append(head)
    for label, attr in QUANTITIES:
        fv = r["fixed"][attr]
        row = f"{label:8}{fv:14.4f}{fv / r['shaft_Hz']:10.5f}"
        if s is not None:
            sv = s[attr]
            row += f"{sv:16.4f}{sv / r['shaft_Hz']:10.5f}{_signed(sv - fv, 4):>12}"
        lines.append(row)
    for case in ("fixed", "spinning"):
        c = r[case]
        if c is None:
            continue
        lines += ["", f"harmonics and sidebands, {c['source']} [Hz]"]
        for key, (label, _, what) in FAMILIES.items():
            for h in c["families"][key]:
                side = "  ".join(f"{lo:.3f}/{hi:.3f}" for lo, hi in zip(h["lower_Hz"], h["upper_Hz"]))
                spacing = f"+- {what} = {h['spacing_Hz']:.3f}: {side}" if side else f"(no sidebands: {what} = 0)"
                lines.append(f"  {label:6} x{h['order']:<3}{h['Hz']:11.3f}   {spacing}")
    return "\n".join(lines)


def run(args) -> int:
    if args.speed_rpm is None:
        raise InputError("--speed-rpm is required: the shaft (inner-ring) speed, rpm, 0.001 to 1e5")
    rpm = _number(args.speed_rpm, "--speed-rpm", "a shaft speed in rpm, from 0.001 to 1e5", lambda v: 1e-3 <= v <= 1e5)
    temperature = None if args.temperature_K is None else _number(
        args.temperature_K, "--temperature-K", "a temperature in K, > 0 and <= 3000", lambda v: 0 < v <= 3000)
    spin = None if args.outer_rpm is None else _number(
        args.outer_rpm, "--outer-rpm", "a signed outer-ring speed in rpm, |spin| <= 1e5", lambda v: abs(v) <= 1e5)
    harmonics = _integer(args.harmonics, "--harmonics", 1, MAX_HARMONICS)
    sidebands = _integer(args.sidebands, "--sidebands", 0, 10)
    report = compute(args.bearing, rpm, temperature, spin, args.spin_law, harmonics, sidebands,
                     getattr(args, "housing_material", None))
    print(json.dumps(report) if args.json else format_table(report))
    return 0
