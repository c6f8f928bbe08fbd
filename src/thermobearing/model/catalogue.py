"""A small catalogue of bearing geometries, and custom geometry from TOML.

Every entry is a validated :class:`~thermobearing.model.sections.Bearing`. Only the kinematic geometry
(number of rolling elements Z, ball diameter d, pitch diameter D, contact angle alpha) enters the
defect frequencies of docs/diagnosis.rst §1; those values are the published ones and are what the
tests check. The other fields (outside diameter, width, shoulder bore D_2, groove conformities,
internal clearance) are used only by the simulator; where a source does not give them, the entry
uses a plausible documented value (see ``_NOTES``) that passes ``Bearing`` validation.

Roller bearings (MFPT "NICE" bearing, Rexnord ZA-2115) are entered with their roller diameter as
``ball_diameter_m``: the kinematic formulas are the same.

>>> get_bearing("cwru-de").n_balls
9
>>> get_bearing("6205-2RS") == get_bearing("6205")
True
"""
from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path
from typing import NamedTuple

from thermobearing.model.config import read_text
from thermobearing.errors import InputError, did_you_mean
from thermobearing.model.params import INCH, Bearing, ParameterError

__all__ = ["BEARINGS", "ALIASES", "NOTES", "BEARING_MATERIALS", "BearingMaterials", "bearing_materials",
           "bearing_names", "get_bearing", "load_bearing_toml", "recording_bearing"]

MM = 1e-3

#: Catalogue entries, by canonical name.
BEARINGS: dict[str, Bearing] = {
    # docs/model.rst §1: the paper's bearing (the defaults of params.Bearing).
    "paper2021": Bearing(),
    # SKF 6204 deep-groove ball bearing: 20 x 47 x 14 mm, 8 balls of 5/16 in (7.938 mm) on a
    # 33.5 mm pitch circle; outer shoulder D_2 ~ 40.6 mm (SKF catalogue).
    "6204": Bearing(name="SKF 6204", n_balls=8, ball_diameter_m=7.938 * MM, pitch_diameter_m=33.5 * MM,
                    contact_angle_deg=0.0, outer_diameter_m=47.0 * MM, outer_ring_bore_m=40.6 * MM,
                    width_m=14.0 * MM, groove_conformity_inner=0.52, groove_conformity_outer=0.52,
                    internal_clearance_m=10e-6),
    # CWRU drive end, SKF 6205-2RS JEM: 9 balls, d 0.3126 in, D 1.537 in, OD 2.0472 in, B 0.5906 in
    # (CWRU / data/cwru/manifest.json). D_2 ~ 46.3 mm is the SKF value for a 6205.
    "6205-2RS": Bearing(name="SKF 6205-2RS JEM", n_balls=9, ball_diameter_m=0.3126 * INCH,
                        pitch_diameter_m=1.537 * INCH, contact_angle_deg=0.0,
                        outer_diameter_m=2.0472 * INCH, outer_ring_bore_m=46.3 * MM,
                        width_m=0.5906 * INCH, groove_conformity_inner=0.52, groove_conformity_outer=0.52,
                        internal_clearance_m=10e-6),
    # CWRU fan end, SKF 6203-2RS JEM: 8 balls (the only count that reproduces CWRU's multiples),
    # d 0.2656 in, D 1.122 in, OD 1.5748 in, B 0.4724 in. D_2 ~ 35.2 mm (SKF value for a 6203).
    "6203-2RS": Bearing(name="SKF 6203-2RS JEM", n_balls=8, ball_diameter_m=0.2656 * INCH,
                        pitch_diameter_m=1.122 * INCH, contact_angle_deg=0.0,
                        outer_diameter_m=1.5748 * INCH, outer_ring_bore_m=35.2 * MM,
                        width_m=0.4724 * INCH, groove_conformity_inner=0.52, groove_conformity_outer=0.52,
                        internal_clearance_m=8e-6),
    # MFPT test rig "NICE bearing": 8 rollers, d 0.235 in, D 1.245 in, alpha 0 (MFPT README).
    # OD, width and D_2 are not published: OD 42 mm, B 12 mm, D_2 = 37 mm are assumed.
    "MFPT": Bearing(name="MFPT NICE bearing", n_balls=8, ball_diameter_m=0.235 * INCH,
                    pitch_diameter_m=1.245 * INCH, contact_angle_deg=0.0, outer_diameter_m=42.0 * MM,
                    outer_ring_bore_m=37.0 * MM, width_m=12.0 * MM, groove_conformity_inner=0.52,
                    groove_conformity_outer=0.52, internal_clearance_m=10e-6),
    # IMS / Rexnord ZA-2115 double-row bearing, one row: 16 rollers, d 0.331 in, D 2.815 in,
    # alpha 15.17 deg (Qiu, Lee & Lin 2006). OD 90 mm, B 25 mm, D_2 80 mm, clearance 30 um assumed.
    "ZA-2115": Bearing(name="Rexnord ZA-2115", n_balls=16, ball_diameter_m=0.331 * INCH,
                       pitch_diameter_m=2.815 * INCH, contact_angle_deg=15.17, outer_diameter_m=90.0 * MM,
                       outer_ring_bore_m=80.0 * MM, width_m=25.0 * MM, groove_conformity_inner=0.52,
                       groove_conformity_outer=0.52, internal_clearance_m=30e-6),
}

#: Where each entry's values come from, and which are assumed.
NOTES: dict[str, str] = {
    "paper2021": "the paper's bearing, docs/model.rst §1 (params.Bearing defaults)",
    "6204": "SKF 6204 catalogue dimensions; conformity 0.52 and clearance 10 um assumed",
    "6205-2RS": "CWRU drive end; D_2 46.3 mm (SKF), conformity 0.52, clearance 10 um assumed",
    "6203-2RS": "CWRU fan end (8 balls); D_2 35.2 mm (SKF), conformity 0.52, clearance 8 um assumed",
    "MFPT": "MFPT NICE bearing; OD 42 mm, width 12 mm, D_2 37 mm, conformity 0.52, clearance 10 um assumed",
    "ZA-2115": "IMS Rexnord ZA-2115, one row; OD 90 mm, width 25 mm, D_2 80 mm, conformity 0.52, "
               "clearance 30 um assumed",
}

class BearingMaterials(NamedTuple):
    """Ring and housing materials of a catalogue bearing (names in :data:`thermobearing.model.spin.MATERIALS`)."""

    ring: str
    housing: str
    source: str
    #: eq 2 form: the paper's reconstruction for its own pedestal; elsewhere the exact homothetic
    #: expansion, because the paper form's second-order term opens a clearance even between
    #: equal materials (0.6 rpm of spurious spin for a 6205 at 600 K under the rolling law).
    clearance_formula: str = "linear"


#: Ring and housing materials, by canonical name. They decide the fit-clearance growth with
#: temperature and so the outer-ring spin laws (docs/model.rst §2, 10): a steel bearing in a steel
#: housing grows no clearance. The housings of the benchmark rigs are not published; steel is
#: assumed and said so.
BEARING_MATERIALS: dict[str, BearingMaterials] = {
    "paper2021": BearingMaterials("Si3N4", "steel", "full-ceramic bearing in a steel pedestal, the paper's Table 2",
                                  "paper"),
    "6204": BearingMaterials("steel", "steel", "SKF steel bearing; steel housing assumed"),
    "6205-2RS": BearingMaterials("steel", "steel", "SKF steel bearing; CWRU housing assumed steel"),
    "6203-2RS": BearingMaterials("steel", "steel", "SKF steel bearing; CWRU housing assumed steel"),
    "MFPT": BearingMaterials("steel", "steel", "steel bearing; MFPT housing assumed steel"),
    "ZA-2115": BearingMaterials("steel", "steel", "Rexnord steel bearing; IMS housing assumed steel"),
}


def bearing_materials(bearing: Bearing) -> BearingMaterials | None:
    """The ring and housing materials of a catalogue bearing, or None for any other geometry."""
    for name, b in BEARINGS.items():
        if b == bearing:
            return BEARING_MATERIALS[name]
    return None


#: Alternative names (compared after :func:`_key` normalisation) -> canonical name.
ALIASES: dict[str, str] = {
    "paper": "paper2021", "paper-2021": "paper2021", "default": "paper2021",
    "skf6204": "6204", "skf-6204": "6204",
    "6205": "6205-2RS", "6205-2rs-jem": "6205-2RS", "skf6205": "6205-2RS", "skf-6205": "6205-2RS",
    "skf-6205-2rs": "6205-2RS", "cwru-de": "6205-2RS", "cwru-drive-end": "6205-2RS", "cwru": "6205-2RS",
    "6203": "6203-2RS", "6203-2rs-jem": "6203-2RS", "skf6203": "6203-2RS", "skf-6203": "6203-2RS",
    "skf-6203-2rs": "6203-2RS", "cwru-fe": "6203-2RS", "cwru-fan-end": "6203-2RS",
    "nice": "MFPT", "mfpt-nice": "MFPT",
    "za2115": "ZA-2115", "rexnord-za-2115": "ZA-2115", "rexnord": "ZA-2115", "ims": "ZA-2115",
}


def _key(name: str) -> str:
    """Lower case, spaces and underscores as hyphens."""
    return "-".join(name.strip().lower().replace("_", " ").split())


_LOOKUP = {_key(k): k for k in BEARINGS} | {_key(k): v for k, v in ALIASES.items()}


def bearing_names() -> tuple[str, ...]:
    """Canonical catalogue names, in catalogue order."""
    return tuple(BEARINGS)


def _known_text() -> str:
    aliases = ", ".join(sorted(ALIASES))
    return "known bearings are " + ", ".join(BEARINGS) + f" (aliases: {aliases}) or a .toml file with a [bearing] table"


def load_bearing_toml(path: str | Path) -> Bearing:
    """Read a custom geometry from a TOML file.

    The file holds a ``[bearing]`` table whose keys are :class:`~thermobearing.model.sections.Bearing`
    field names (SI units, as the suffixes say: ``ball_diameter_m``, ``contact_angle_deg`` ...).
    An optional key ``base`` names a catalogue entry whose values fill the keys left out (default
    ``paper2021``). Other tables (a full run configuration) are ignored.

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    Bearing

    Raises
    ------
    InputError
        Missing or unreadable file, bad TOML, no ``[bearing]`` table, an unknown key, or a value
        that ``Bearing`` validation rejects; the message is one line.
    """
    p = Path(path)
    text = read_text(p, "bearing file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = " ".join(str(exc).split())
        raise InputError(f"bearing file {str(p)!r} is not valid TOML: {msg}") from None
    table = data.get("bearing")
    if not isinstance(table, dict):
        raise InputError(f"bearing file {str(p)!r} has no [bearing] table: add one with keys "
                         + ", ".join(f.name for f in dataclasses.fields(Bearing)))
    table = dict(table)
    base_name = table.pop("base", "paper2021")
    if not isinstance(base_name, str):
        raise InputError(f"bearing file {str(p)!r}: base = {base_name!r} is not allowed: a catalogue name")
    base = get_bearing(base_name, allow_file=False)
    allowed = {f.name for f in dataclasses.fields(Bearing)}
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise InputError(f"bearing file {str(p)!r}: unknown key {unknown[0]!r} in [bearing]"
                         f"{did_you_mean(unknown[0], allowed)}: allowed are base, "
                         + ", ".join(sorted(allowed)))
    if "name" not in table:
        table["name"] = p.stem if base_name == "paper2021" else f"{base.name} ({p.stem})"
    try:
        bearing = dataclasses.replace(base, **table)
    except ParameterError as exc:
        raise InputError(f"bearing file {str(p)!r}: {exc}") from None
    _check_claimed_name(bearing, base_name, p)
    return bearing


def _check_claimed_name(bearing: Bearing, base_name: str, path: Path) -> None:
    """A file's ``name`` that is a catalogue bearing's must come with that bearing's geometry.

    ``[bearing] name = "6205-2RS"`` alone is the paper's bearing (the keys left out come from
    ``base``, default paper2021) labelled 6205-2RS: every report would name the 6205-2RS while its
    frequencies are those of another geometry.
    """
    if not isinstance(bearing.name, str):
        return
    key = _key(bearing.name)
    claimed = _LOOKUP.get(key) or next((k for k, b in BEARINGS.items() if _key(b.name) == key), None)
    if claimed is None:
        return
    ref = BEARINGS[claimed]
    if dataclasses.replace(bearing, name=ref.name) != ref:
        differ = [f.name for f in dataclasses.fields(Bearing)
                  if f.name != "name" and getattr(bearing, f.name) != getattr(ref, f.name)]
        fix = ("give the modified bearing another name" if _LOOKUP.get(_key(base_name)) == claimed else
               f"add base = \"{claimed}\" to start from the {claimed}, or give the bearing another name")
        raise InputError(f"bearing file {str(path)!r}: name = {bearing.name!r} is the catalogue's {claimed}, but the "
                         f"geometry is not ({', '.join(differ[:3])}{' ...' if len(differ) > 3 else ''} differ; keys "
                         f"left out come from base = {base_name!r}): {fix}")


def get_bearing(name_or_path: str | Path | Bearing = "paper2021", *, allow_file: bool = True) -> Bearing:
    """A catalogue bearing by name or alias (case-insensitive), or a custom one from a TOML file.

    Parameters
    ----------
    name_or_path : str, Path or Bearing
        A catalogue name (``paper2021``, ``6204``, ``6205-2RS``, ``6203-2RS``, ``MFPT``,
        ``ZA-2115``), an alias (``6205``, ``cwru-de``, ``cwru-fe``, ``nice``, ``ims`` ...), a path to
        a ``.toml`` file (see :func:`load_bearing_toml`), or a ``Bearing``, returned unchanged.
    allow_file : bool
        Accept file paths (default); ``False`` for catalogue names only.

    Returns
    -------
    Bearing

    Raises
    ------
    InputError
        Unknown name (the message lists the known ones) or a bad TOML file.
    """
    if isinstance(name_or_path, Bearing):
        return name_or_path
    if isinstance(name_or_path, Path):
        if not allow_file:
            raise InputError(f"unknown bearing {str(name_or_path)!r}: {_known_text()}")
        return load_bearing_toml(name_or_path)
    if not isinstance(name_or_path, str) or not name_or_path.strip():
        raise InputError(f"bearing = {name_or_path!r} is not allowed: {_known_text()}")
    key = _key(name_or_path)
    if key in _LOOKUP:
        return BEARINGS[_LOOKUP[key]]
    try:
        is_file = Path(name_or_path).is_file()
    except (OSError, ValueError):  # a name too long for a path, a NUL byte
        is_file = False
    if allow_file and (name_or_path.lower().endswith(".toml") or is_file):
        return load_bearing_toml(name_or_path)
    shown = name_or_path if len(name_or_path) <= 60 else name_or_path[:57] + "..."
    hint = did_you_mean(name_or_path.strip(), [*BEARINGS, *ALIASES]) if len(name_or_path) <= 60 else ""
    raise InputError(f"unknown bearing {shown!r}{hint}: {_known_text()}")


def recording_bearing(metadata: dict, channel: str = "") -> tuple[Bearing, str] | None:
    """The bearing a recording names, from the metadata of :func:`thermobearing.io.readers.read_signal`.

    Benchmark files identify their bearing by their format: a CWRU drive-end channel (``_DE_time``)
    sits on the SKF 6205-2RS, a fan-end one (``_FE_time``) on the 6203-2RS, the base-plate channel
    (``_BA_time``) is taken for the drive end unless the file name says fan end; MFPT files hold the
    NICE bearing, IMS snapshots the Rexnord ZA-2115; this package's NetCDF simulations store their
    bearing in ``config_toml``; a CSV sidecar may name one (``"bearing": "6204"``).

    Parameters
    ----------
    metadata : dict
        ``Signal.metadata``.
    channel : str
        ``Signal.channel`` (a CWRU variable name such as ``X105_DE_time``).

    Returns
    -------
    (Bearing, str) or None
        The bearing and a short reason, or None when the recording names no bearing.
    """
    fmt = metadata.get("format")
    if fmt == "cwru-mat":
        pos = str(metadata.get("variable", channel)).upper()
        fan = "_FE_" in pos or ("_BA_" in pos and bool(metadata.get("fan_end_file")))
        if "_BA_" in pos:  # the base plate carries no bearing of its own: say which one is meant
            return ((BEARINGS["6203-2RS"], "CWRU base-plate channel, fan-end bearing (a fan-end fault record)") if fan
                    else (BEARINGS["6205-2RS"], "CWRU base-plate channel, drive-end bearing"))
        return ((BEARINGS["6203-2RS"], "CWRU fan-end channel") if fan
                else (BEARINGS["6205-2RS"], "CWRU drive-end channel"))
    if fmt == "mfpt-mat":
        return BEARINGS["MFPT"], "MFPT file"
    if fmt == "ims-ascii":
        return BEARINGS["ZA-2115"], "IMS snapshot"
    if fmt == "netcdf" and isinstance(metadata.get("attrs", {}).get("config_toml"), str):
        from thermobearing.model.config import config_source, loads_toml

        return (loads_toml(metadata["attrs"]["config_toml"], config_source(metadata)).bearing,
                "the simulation's configuration")
    named = metadata.get("bearing")
    if fmt == "text" and isinstance(named, (int, float)) and not isinstance(named, bool):
        # "bearing": 6205 in a sidecar means the catalogue's 6205
        named = str(named) if isinstance(named, int) else f"{named:g}"
    if fmt == "text" and isinstance(named, str):
        name, side = named, metadata.get("sidecar", "")
        if side and name.lower().endswith(".toml") and not Path(name).is_absolute():
            name = str(Path(side).parent / name)  # a bearing file named by the sidecar sits beside it
        return get_bearing(name), f"sidecar {side}".strip()
    return None


def _check_catalogue() -> None:
    """Import-time sanity: every alias points at an entry, every entry has a note."""
    for target in ALIASES.values():
        assert target in BEARINGS, target
    for name, b in BEARINGS.items():
        assert name in NOTES and name in BEARING_MATERIALS, name
        assert math.isfinite(b.pitch_diameter_m)


_check_catalogue()
