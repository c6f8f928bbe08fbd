"""Generate the reST pages that must never be typed in by hand.

Run by ``docs/build.sh`` before Sphinx; writes into ``docs/_generated/``:

``cli.rst``
    Every command and option of ``thermobearing``, walked from
    :func:`thermobearing.cli.build_parser` (argparse), with choices, defaults and help.
``config_keys.rst``
    Every configuration key of :data:`thermobearing.model.params.SECTIONS`: key, flat alias, unit (from
    the name suffix), default, allowed range (:func:`thermobearing.model.params.allowed_range`) and the
    field's ``doc`` metadata.
``api_modules.rst``
    One ``automodule`` per module of the package (found with :mod:`pkgutil`).
``deviations.rst``
    Measured defect frequencies and mean outer-ring spin from real simulations, against the
    paper's Tables 3 and 4 (docs/model.rst §12). If ``reproduction/tables.json`` (written by
    ``thermobearing reproduce``) exists, can be read and was made by this very code with the
    paper's parameters (its ``made_with`` record: source hash, base parameters, run length,
    :func:`thermobearing.reproduce.run.stale_reason`), its numbers are used; otherwise a small set
    of simulations is run here (cached in ``_generated/runs.json``, keyed by the same source hash,
    so an unchanged tree does not simulate again). A file made by other code is never used: a
    line on stderr says so and how to bring it up to date.
``figures.rst``
    The PNG figures of that same reproduction, under the same condition.

Usage: ``python docs/generate.py [--no-cache] [--jobs N]``.
"""
from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = HERE / "_generated"

sys.path.insert(0, str(ROOT / "src"))
from thermobearing.reproduce.run import PAPER  # noqa: E402  (the paper's Tables 3-5, docs/model.rst §12)

PAPER_TEMPERATURES_K = tuple(int(t) for t in PAPER["inner"]["temperature_K"])
PAPER_TABLE3_INNER_HZ = tuple(PAPER["inner"]["defect_frequency_Hz"])
PAPER_TABLE4_OUTER_HZ = tuple(PAPER["outer"]["defect_frequency_Hz"])
#: Dynamic-mode runs (the model itself, eq 22): temperatures, K.
DYNAMIC_TEMPERATURES_K = (100, 400, 600)


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------

def _rst_escape(text: str) -> str:
    """Escape characters that reST would read as markup inside table cells and paragraphs."""
    text = " ".join(str(text).split())
    for ch in ("\\", "*", "`", "|", "_"):
        text = text.replace(ch, "\\" + ch)
    return text


def _help_text(text: str) -> str:
    """Help text to reST: `code` spans become literals, everything else is escaped."""
    parts = str(text).split("`")
    if len(parts) % 2 == 0:  # unbalanced backticks: escape everything
        return _rst_escape(text)
    def plain(p: str) -> str:  # keep the spaces that separate a literal from its neighbours
        return (" " if p[:1].isspace() else "") + _rst_escape(p) + (" " if p[-1:].isspace() and p.strip() else "")

    return "".join(_literal(" ".join(p.split())) if i % 2 else plain(p) for i, p in enumerate(parts))


def _literal(text) -> str:
    text = str(text)
    return f"``{text}``" if text else ""


def _write(name: str, text: str) -> Path:
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / name
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")
    return path


def _list_table(header: list[str], rows: list[list[str]], widths: list[int] | None = None) -> list[str]:
    lines = [".. list-table::", "   :header-rows: 1"]
    if widths:
        lines.append("   :widths: " + " ".join(str(w) for w in widths))
    lines.append("")
    for row in [header] + rows:
        first = True
        for cell in row:
            lines.append(("   * - " if first else "     - ") + (cell if cell != "" else "\\-"))
            first = False
    lines.append("")
    return lines


# --------------------------------------------------------------------------------------------
# command-line reference
# --------------------------------------------------------------------------------------------

def _subparsers(parser):
    import argparse as ap

    for action in parser._actions:
        if isinstance(action, ap._SubParsersAction):
            helps = {a.dest: a.help for a in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, sub, helps.get(name, "")


def _option_signature(action) -> str:
    import argparse as ap

    if not action.option_strings:
        return action.metavar or action.dest.upper()
    if action.nargs == 0 or isinstance(action, (ap._StoreTrueAction, ap._StoreFalseAction,
                                                ap._VersionAction, ap._HelpAction)):
        return ", ".join(action.option_strings)
    if action.metavar:
        mv = action.metavar
    elif action.choices:
        mv = "{" + ",".join(str(c) for c in action.choices) + "}"
    else:
        mv = action.dest.upper()
    return ", ".join(f"{o} {mv}" for o in action.option_strings)


def _action_details(action, exclusive: dict[int, list[str]]) -> list[str]:
    import argparse as ap

    out = []
    if action.help and action.help is not ap.SUPPRESS:
        h = action.help % {"default": action.default, "prog": ""} if "%(" in action.help else action.help
        out.append(_help_text(h[0].upper() + h[1:]) + ("" if h.endswith(".") else "."))
    if action.choices and not isinstance(action, ap._SubParsersAction):
        out.append("Choices: " + ", ".join(_literal(c) for c in action.choices) + ".")
    if action.required and action.option_strings:
        out.append("**Required.**")
    if isinstance(action, ap._AppendAction):
        out.append("Repeatable.")
    if (action.option_strings and action.default not in (None, False, [], ap.SUPPRESS)
            and not isinstance(action, ap._VersionAction)):
        out.append(f"Default: {_literal(action.default)}.")
    if id(action) in exclusive:
        out.append("Mutually exclusive with " + ", ".join(f":option:`{o}`" for o in exclusive[id(action)]) + ".")
    return out


def generate_cli() -> Path:
    from thermobearing.cli import build_parser

    parser = build_parser()
    parser.prog = "thermobearing"
    lines = [".. This file is generated by docs/generate.py from thermobearing.cli.build_parser(). Do not edit.", ""]
    lines += [".. program:: thermobearing", ""]
    lines += ["Usage::", "", "   " + parser.format_usage().strip().replace("usage: ", ""), ""]
    lines += [_help_text(parser.description or ""), ""]
    for action in parser._actions:
        if action.option_strings:
            lines += [f".. option:: {_option_signature(action)}", ""]
            lines += ["   " + d for d in _action_details(action, {})] + [""]
    lines += ["Commands:", ""]
    for name, sub, help_ in _subparsers(parser):
        lines.append(f"* :ref:`thermobearing {name} <cli-{name}>` -- {_rst_escape(help_)}")
    lines.append("")
    for name, sub, help_ in _subparsers(parser):
        sub.prog = f"thermobearing {name}"
        title = f"thermobearing {name}"
        lines += [f".. _cli-{name}:", "", title, "-" * len(title), ""]
        lines += [_help_text(sub.description or help_), ""]
        usage = sub.format_usage().strip().replace("usage: ", "")
        lines += ["Usage:", "", ".. code-block:: text", ""]
        lines += ["   " + u for u in usage.splitlines()] + [""]
        lines += [f".. program:: thermobearing {name}", ""]
        exclusive: dict[int, list[str]] = {}
        for group in sub._mutually_exclusive_groups:
            for a in group._group_actions:
                exclusive[id(a)] = [o.option_strings[0] for o in group._group_actions if o is not a]
        positionals = [a for a in sub._actions if not a.option_strings]
        # Deprecated spellings (thermobearing.renames.add_alias) are hidden from --help: listed once below.
        optionals = [a for a in sub._actions if a.option_strings and a.dest != "help" and a.help is not argparse.SUPPRESS]
        if positionals:
            lines += ["Arguments:", ""]
            for a in positionals:
                lines += [f".. option:: {_option_signature(a)}", ""]
                lines += ["   " + d for d in _action_details(a, exclusive)] + [""]
        if optionals:
            lines += ["Options:", ""]
            for a in optionals:
                lines += [f".. option:: {_option_signature(a)}", ""]
                lines += ["   " + d for d in _action_details(a, exclusive)] + [""]
        renamed = sub.get_default("_renamed_flags")
        if renamed:
            lines += ["Deprecated spellings, still accepted with a one-line notice (both spellings at once: exit 2): "
                      + "; ".join(f"``{old}`` for :option:`{new}`" for old, new in renamed) + ".", ""]
        for action_name, nested, nested_help in _subparsers(sub):  # e.g. thermobearing data fetch
            nested.prog = f"thermobearing {name} {action_name}"
            head = f"thermobearing {name} {action_name}"
            lines += [f".. _cli-{name}-{action_name}:", "", head, "~" * len(head), ""]
            lines += [_help_text(nested.description or nested_help), ""]
            lines += ["Usage:", "", ".. code-block:: text", ""]
            lines += ["   " + u for u in nested.format_usage().strip().replace("usage: ", "").splitlines()] + [""]
            lines += [f".. program:: {head}", ""]
            for a in (a for a in nested._actions if a.dest != "help"):
                lines += [f".. option:: {_option_signature(a)}", ""]
                lines += ["   " + d for d in _action_details(a, {})] + [""]
            lines += [f".. program:: thermobearing {name}", ""]
        if sub.epilog:
            lines += ["Examples:", "", ".. code-block:: bash", ""]
            lines += ["   " + e.strip() for e in sub.epilog.splitlines()[1:] if e.strip()] + [""]
    return _write("cli.rst", "\n".join(lines) + "\n")


# --------------------------------------------------------------------------------------------
# configuration-key reference
# --------------------------------------------------------------------------------------------

#: name suffix -> unit, longest first when matched
UNIT_SUFFIXES = {
    "_kg_m3": "kg/m³", "_kg_m2": "kg·m²", "_N_s_m": "N·s/m", "_N_m": "N/m", "_m_s2": "m/s²",
    "_m_s": "m/s", "_per_K": "1/K", "_Pa": "Pa", "_K": "K", "_rpm": "rpm", "_Hz": "Hz",
    "_deg": "deg", "_dB": "dB", "_kg": "kg", "_N": "N", "_m": "m", "_s": "s",
}


def unit_of(name: str, default) -> str:
    """Unit of a configuration key from its name suffix; ``1`` for dimensionless numbers."""
    for suffix in sorted(UNIT_SUFFIXES, key=len, reverse=True):
        if name.endswith(suffix):
            return UNIT_SUFFIXES[suffix]
    if isinstance(default, bool) or isinstance(default, str):
        return ""
    if name.startswith("n_") or name.endswith("_seed"):
        return "count"
    return "1"


def _default_text(f) -> str:
    v = f.default
    if v is None:
        return "unset"
    if isinstance(v, bool):
        return _literal("true" if v else "false")
    if isinstance(v, str):
        return _literal(f'"{v}"')
    if isinstance(v, float):
        return _literal(f"{v:.6g}")
    if isinstance(v, tuple):
        return _literal("[" + ", ".join(f"{x:g}" for x in v) + "]")
    return _literal(v)


def generate_config_keys() -> Path:
    from thermobearing.model import params as params
    lines = [".. This file is generated by docs/generate.py from thermobearing.model.params.SECTIONS. Do not edit.", ""]
    for sec, cls in params.SECTIONS.items():
        title = f"[{sec}]"
        doc = (cls.__doc__ or "").strip().splitlines()[0] if cls.__doc__ else ""
        lines += [f".. _config-{sec}:", "", title, "-" * len(title), ""]
        lines += [_rst_escape(doc) + f" Python class: :class:`thermobearing.model.params.{cls.__name__}`.", ""]
        rows = []
        for f in dataclasses.fields(cls):
            md = f.metadata
            flat = f.name if params.FIELD_INDEX.get(f.name) == (sec, f.name) else ""
            if sec == "defect" and f.name == "location":
                flat = "defect"
            rows.append([_literal(f"{sec}.{f.name}"), _literal(flat), unit_of(f.name, f.default) or "\\-",
                         _default_text(f), _rst_escape(params.allowed_range(cls, f.name)),
                         _rst_escape(md.get("doc", ""))])
        lines += _list_table(["key", "flat alias", "unit", "default", "allowed range", "description"],
                             rows, [22, 16, 8, 12, 18, 40])
    return _write("config_keys.rst", "\n".join(lines) + "\n")


# --------------------------------------------------------------------------------------------
# deviations from the paper, from real runs
# --------------------------------------------------------------------------------------------

def _source_hash() -> str:
    """The package's source hash (as ``tables.json`` records it) and this script's case set."""
    from thermobearing._version import source_hash

    h = hashlib.sha256(source_hash().encode())
    h.update(repr((PAPER_TEMPERATURES_K, DYNAMIC_TEMPERATURES_K)).encode())
    return h.hexdigest()[:16]


def _one_run(case: tuple[str, float, str]) -> dict:
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate
    from thermobearing.analysis.spectra import features
    from thermobearing.model.thermal import fit_clearance_for

    defect, T, spin = case
    p = with_overrides(preset("paper2021"), defect=defect, temperature_K=T, spin_mode=spin, keep_record=True)
    t0 = time.perf_counter()
    ds = simulate(p, progress=False)
    feats = features(ds)
    clearance = float(fit_clearance_for(p, T))
    return dict(defect=defect, temperature_K=T, spin_mode=spin, wall_s=time.perf_counter() - t0,
                defect_frequency_Hz=feats["defect_frequency_Hz"],
                envelope_defect_frequency_Hz=feats.get("envelope_defect_frequency_Hz", math.nan),
                kinematic_defect_Hz=feats["kinematic_defect_Hz"], bin_Hz=feats["bin_Hz"],
                mean_omega_o_rpm=feats["mean_omega_o_rpm"],
                fit_clearance_um=clearance * 1e6, duration_s=p.numerics.duration_s)


def _cases() -> list[tuple[str, float, str]]:
    cases = [(d, float(T), "prescribed") for d in ("inner", "outer") for T in PAPER_TEMPERATURES_K]
    cases += [("inner", float(T), "dynamic") for T in DYNAMIC_TEMPERATURES_K]
    return cases


#: Where ``thermobearing reproduce`` writes by default (its ``--out``).
REPRODUCTION = ROOT / "reproduction"


def read_reproduction(folder: Path = REPRODUCTION) -> tuple[dict | None, str | None]:
    """``folder/tables.json`` if it is this code's reproduction of the paper's case, else None,
    and why not (None when there is no file at all).

    Refused: an unreadable file, one made by other code or other parameters
    (:func:`thermobearing.reproduce.run.stale_reason`), or one whose first unbalance phase is not
    the paper's 0.
    """
    from thermobearing.reproduce.run import stale_reason

    path = folder / "tables.json"
    if not path.exists():
        return None, None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        return None, f"it cannot be read ({' '.join(str(exc).split())})"
    if not isinstance(data, dict):
        return None, "it is not a tables.json of thermobearing reproduce"
    why = stale_reason(data)
    if why is None and (data["made_with"].get("phases_deg") or [None])[0] != 0.0:
        why = f"its first unbalance phase is {data['made_with'].get('phases_deg')} deg, not the paper's 0"
    return (None, why) if why else (data, None)


def stale_notice(folder: Path, why: str) -> str:
    """The one line this script prints when it does not use a reproduction."""
    return (f"docs/generate.py: {_rel(folder / 'tables.json')} not used: {why}; the deviation tables are "
            f"simulated here instead and its figures left out (to use it: thermobearing reproduce --overwrite"
            f"{'' if folder == REPRODUCTION else ' --out ' + _rel(folder)})")


def _rel(path: Path) -> str:
    try:
        return path.relative_to(ROOT).as_posix()
    except ValueError:
        return str(path)


def _from_reproduction(data: dict | None) -> list[dict] | None:
    """Run records from a reproduction's tables (:func:`read_reproduction`; schema of
    :func:`thermobearing.reproduce.run.build_tables`).

    Returns None without tables, or when they lack the prescribed-spin runs of both defects at
    every paper temperature; the caller then simulates.
    """
    if data is None:
        return None
    try:
        bin_Hz = float(data.get("bin_Hz", 2500 / 2001))
        recs = []
        for run in data["runs"]:
            if run["spin_mode"] == "prescribed" and run.get("spin_law", "tables") != "tables":
                continue  # the deviation tables show the default law
            for defect in ("inner", "outer"):
                e = run[defect]
                for i, T in enumerate(e["temperature_K"]):
                    recs.append(dict(defect=defect, temperature_K=float(T), spin_mode=run["spin_mode"],
                                     envelope_defect_frequency_Hz=e["defect_frequency_Hz"][i],
                                     defect_frequency_Hz=e.get("defect_frequency_raw_Hz", [math.nan] * (i + 1))[i],
                                     kinematic_defect_Hz=e["kinematic_defect_frequency_Hz"][i],
                                     mean_omega_o_rpm=e["omega_o_rpm"][i], bin_Hz=bin_Hz))
    except (ValueError, KeyError, TypeError, IndexError):
        return None
    have = {(r["defect"], r["temperature_K"], r["spin_mode"]) for r in recs
            if r["envelope_defect_frequency_Hz"] is not None}
    if not all((d, T, s) in have for d, T, s in _cases() if s == "prescribed"):
        return None
    return recs


def _rolling_rpm(T: float) -> float:
    """The rolling law of docs/model.rst §10 (load turning with the shaft), rpm."""
    from thermobearing.model.spin import outer_spin_rpm

    return outer_spin_rpm("rolling", 2400.0, T)


def _simulate_all(jobs: int, use_cache: bool) -> tuple[list[dict], str]:
    cache = OUT / "runs.json"
    key = _source_hash()
    if use_cache and cache.is_file():
        try:
            data = json.loads(cache.read_text(encoding="utf-8"))
            if data.get("source_hash") == key:
                return data["runs"], f"cached runs of this source tree (hash {key})"
        except (OSError, ValueError, KeyError):
            pass
    cases = _cases()
    t0 = time.perf_counter()
    if jobs > 1:
        with ProcessPoolExecutor(max_workers=jobs) as ex:
            runs = list(ex.map(_one_run, cases))
    else:
        runs = [_one_run(c) for c in cases]
    wall = time.perf_counter() - t0
    OUT.mkdir(parents=True, exist_ok=True)
    cache.write_text(json.dumps({"source_hash": key, "wall_s": wall, "runs": runs}, indent=1), encoding="utf-8")
    return runs, f"{len(runs)} simulations run by docs/generate.py ({wall:.0f} s wall, {jobs} processes)"


def _fmt(v, spec=".2f") -> str:
    try:
        v = float(v)
    except (TypeError, ValueError):
        return "\\-"
    return "\\-" if not math.isfinite(v) else format(v, spec)


def generate_deviations(jobs: int, use_cache: bool, reproduction: dict | None = None) -> Path:
    """``deviations.rst`` from ``reproduction`` (:func:`read_reproduction`: this code's tables)
    where it holds the cases, else from simulations run here."""
    from thermobearing import __version__

    runs = _from_reproduction(reproduction)
    if runs is not None:
        origin = ("``reproduction/tables.json``, written by ``thermobearing reproduce`` with this code (source "
                  f"hash ``{reproduction['made_with']['source_hash']}``)")
    else:
        runs, origin = _simulate_all(jobs, use_cache)
    by = {(r["defect"], float(r["temperature_K"]), r["spin_mode"]): r for r in runs}
    lines = [".. This file is generated by docs/generate.py from real simulations. Do not edit.", ""]
    lines += [f"Source of the numbers: {origin}; thermobearing {__version__}, preset ``paper2021``, "
              "default duration and analysis (2001 samples at 2500 Hz, bin 1.2494 Hz). "
              "Defect frequency: the envelope-spectrum estimator of docs/model.rst §8; "
              "Δ bins = (measured − paper) / bin.", ""]
    from thermobearing.model.spin import get_law

    lines += [".. _deviations-prescribed:", "", "**Prescribed spin** (``model.spin_mode = \"prescribed\"``, "
              f"the ``tables`` law, c_s = {get_law('tables').coefficient:.4g} fitted to these bins, one law for both "
              "defects):", ""]
    rows = []
    worst = 0
    counts = {"inner": 0, "outer": 0}
    for i, T in enumerate(PAPER_TEMPERATURES_K):
        row = [f"{T}"]
        for defect, paper in (("inner", PAPER_TABLE3_INNER_HZ[i]), ("outer", PAPER_TABLE4_OUTER_HZ[i])):
            r = by.get((defect, float(T), "prescribed"))
            if r is None:
                row += ["\\-", "\\-", f"{paper:.2f}", "\\-", "\\-"]
                continue
            f = float(r["envelope_defect_frequency_Hz"])
            df = float(r.get("bin_Hz", 2500 / 2001))
            nb = round((f - paper) / df)
            worst = max(worst, abs(nb))
            counts[defect] += nb == 0
            row += [_fmt(r["kinematic_defect_Hz"]), _fmt(f), f"{paper:.2f}", f"{nb:+d}",
                    _fmt(r["mean_omega_o_rpm"], "+.1f")]
        rows.append(row)
    lines += _list_table(["T (K)", "inner: kinematic (Hz)", "inner: measured (Hz)", "Table 3 (Hz)", "Δ bins",
                          "ω_o (rpm)", "outer: kinematic (Hz)", "outer: measured (Hz)", "Table 4 (Hz)",
                          "Δ bins", "ω_o (rpm)"], rows)
    n = len(PAPER_TEMPERATURES_K)
    lines += [f"Summary: {counts['inner']}/{n} inner and {counts['outer']}/{n} outer bins hit exactly; "
              f"largest miss {worst} bin(s) (target: ±1 bin, docs/model.rst §12).", ""]
    for defect, paper in (("inner", PAPER_TABLE3_INNER_HZ), ("outer", PAPER_TABLE4_OUTER_HZ)):
        lo, hi = by.get((defect, 100.0, "prescribed")), by.get((defect, 600.0, "prescribed"))
        if lo and hi:
            rise = 100 * (float(hi["envelope_defect_frequency_Hz"]) / float(lo["envelope_defect_frequency_Hz"]) - 1)
            lines.append(f"* {defect} defect: rise 100 → 600 K = {rise:.2f} % "
                         f"(paper {100 * (paper[-1] / paper[0] - 1):.2f} %).")
    lines.append("")
    lines += [".. _deviations-dynamic:", "", "**Dynamic spin** (``model.spin_mode = \"dynamic\"``, eq 22, "
              "the model itself), inner defect:", ""]
    rows = []
    for T in PAPER_TEMPERATURES_K:
        r = by.get(("inner", float(T), "dynamic"))
        i = PAPER_TEMPERATURES_K.index(T)
        pres = by.get(("inner", float(T), "prescribed"))
        if r is None:
            continue
        rows.append([f"{T}", _fmt(r["mean_omega_o_rpm"], "+.2f"),
                     _fmt(pres["mean_omega_o_rpm"], "+.1f") if pres else "\\-",
                     _fmt(_rolling_rpm(float(T)), "+.1f"),
                     _fmt(r["envelope_defect_frequency_Hz"]), f"{PAPER_TABLE3_INNER_HZ[i]:.2f}",
                     f"{round((float(r['envelope_defect_frequency_Hz']) - PAPER_TABLE3_INNER_HZ[i]) / float(r.get('bin_Hz', 2500 / 2001))):+d}"])
    lines += _list_table(["T (K)", "mean ω_o, dynamic (rpm)", "ω_o, prescribed law (rpm)",
                          "rolling law, turning load (rpm)", "inner: measured (Hz)", "Table 3 (Hz)",
                          "Δ bins"], rows)
    return _write("deviations.rst", "\n".join(lines) + "\n")


# --------------------------------------------------------------------------------------------
# API reference: one automodule per module, so a new module cannot be left out
# --------------------------------------------------------------------------------------------

SUBPACKAGES = (
    ("Public API (``from thermobearing import ...``)", ("thermobearing",)),
    ("model: parameters, physics, simulation", ("thermobearing.model",)),
    ("analysis: signal processing", ("thermobearing.analysis",)),
    ("diagnosis", ("thermobearing.diagnosis",)),
    ("io: readers and safe outputs", ("thermobearing.io",)),
    ("datasets: the public recordings", ("thermobearing.datasets",)),
    ("sweep", ("thermobearing.sweep",)),
    ("reproduce: the paper's results", ("thermobearing.reproduce",)),
    ("Infrastructure", ("thermobearing.errors", "thermobearing.renames", "thermobearing.cli")),
)


def generate_api() -> Path:
    import pkgutil

    import thermobearing

    found = sorted(m.name for m in pkgutil.walk_packages(thermobearing.__path__, "thermobearing.")
                   if not m.name.endswith("__main__") and not m.name.rsplit(".", 1)[1].startswith("_"))
    lines = [".. This file is generated by docs/generate.py from the package's module list. Do not edit.", ""]
    placed: set[str] = set()
    for title, prefixes in SUBPACKAGES:
        ms = [m for m in ["thermobearing", *found] if m in prefixes or
              (m != "thermobearing" and any(m.startswith(p + ".") for p in prefixes if p != "thermobearing"))]
        ms = [m for m in ms if m not in placed]
        placed.update(ms)
        if not ms:
            continue
        lines += [title, "-" * len(title), ""]
        for name in ms:
            lines += [f"``{name}``", "~" * (len(name) + 4), "", f".. automodule:: {name}", ""]
    others = sorted(set(found) - placed)
    if others:
        lines += ["Other modules", "-" * 13, ""]
        for name in others:
            lines += [f"``{name}``", "~" * (len(name) + 4), "", f".. automodule:: {name}", ""]
    return _write("api_modules.rst", "\n".join(lines) + "\n")


# --------------------------------------------------------------------------------------------
# figures of the reproduction report, where one has been generated
# --------------------------------------------------------------------------------------------

def generate_figures(reproduction: dict | None = None, folder: Path = REPRODUCTION, stale: str | None = None) -> Path:
    """``figures.rst``: the PNG figures of ``folder`` (``thermobearing reproduce``), copied into
    ``_generated/figures/``, where ``reproduction`` (:func:`read_reproduction`) says they are this
    code's; otherwise a line saying why they are not shown (``stale``) and how to get them."""
    import shutil

    src = folder
    # only the figures this reproduction wrote (its ``figures`` list), not those of an earlier one
    own = set(reproduction.get("figures") or []) if reproduction is not None else set()
    pngs = sorted(p for p in src.glob("*.png") if p.name in own)
    dest = OUT / "figures"
    lines = [".. This file is generated by docs/generate.py from reproduction/*.png. Do not edit.", ""]
    if not pngs:
        if stale:
            lines += [f"The reproduction in this checkout is not used here ({_rst_escape(stale)}), so its figures "
                      "are not shown: run ``thermobearing reproduce --overwrite`` and build the documentation again.",
                      ""]
        else:
            lines += ["No reproduction has been run in this checkout, so its figures are not shown here: "
                      "run ``thermobearing reproduce`` and build the documentation again.", ""]
        return _write("figures.rst", "\n".join(lines) + "\n")
    dest.mkdir(parents=True, exist_ok=True)
    for png in pngs:
        if not (dest / png.name).is_file() or (dest / png.name).read_bytes() != png.read_bytes():
            shutil.copyfile(png, dest / png.name)
    for png in pngs:
        caption = png.stem.replace("_", " ")
        lines += [f".. figure:: /_generated/figures/{png.name}", "   :width: 100%", "",
                  f"   ``{png.name}``: {_rst_escape(caption)}", ""]
    return _write("figures.rst", "\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-cache", action="store_true", help="simulate even if cached runs match the sources")
    ap.add_argument("--jobs", type=int, default=min(4, os.cpu_count() or 1), help="simulation processes")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    reproduction, stale = read_reproduction(REPRODUCTION)
    if stale:
        print(stale_notice(REPRODUCTION, stale), file=sys.stderr)
    for path in (generate_cli(), generate_config_keys(), generate_api(),
                 generate_figures(reproduction, REPRODUCTION, stale),
                 generate_deviations(args.jobs, not args.no_cache, reproduction)):
        print(f"generated {_rel(path)}")
    print(f"docs/generate.py: {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
