"""Reproduction of the paper's temperature study: Tables 3-5 and Figures 6-9 (docs/model.rst §10-12).

Runs the case set (inner and outer defect, 100-600 K, 2400 rpm, 100 N) for each spin mode
through the sweep machinery (:func:`thermobearing.sweep.run.run_sweep`, so it runs in parallel and
resumes), then writes ``tables.json`` (stable schema), ``report.md`` and the figures.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from thermobearing.errors import InputError, OutputExistsError
from thermobearing.io.outputs import atomic_path, check_folder
from thermobearing.reproduce.paper import BIN_HZ, PAPER, TEMPERATURES_K, acceptance  # noqa: F401  (re-exported)
from thermobearing.model.params import RunParams, preset

SPIN_MODES = ("prescribed", "dynamic")

#: Variants of the amplitude study (issue 3: which documented parameters reach the paper's scale).
AMPLITUDE_STUDY = {
    "defaults": {},
    "impact_mass=paper": {"impact_mass": "paper"},
    "unbalance_mode=clearance": {"unbalance_mode": "clearance"},
    "internal_clearance=20um": {"internal_clearance_m": 20e-6},
    "contact_damping=1e-6 s": {"contact_damping_s": 1e-6},
    "unbalance_offset=50um": {"unbalance_offset_m": 50e-6},
}


def case_points(spin_modes=SPIN_MODES, temperatures=TEMPERATURES_K, duration_s=None) -> list[dict]:
    """Override dicts of the case set: defect x temperature x spin mode (50 kHz record kept)."""
    pts = []
    for mode in spin_modes:
        for defect in ("inner", "outer"):
            for t in temperatures:
                pt = {"spin_mode": mode, "defect": defect, "temperature_K": float(t), "keep_record": True}
                if duration_s is not None:
                    pt["duration_s"] = float(duration_s)
                pts.append(pt)
    return pts


def study_points(duration_s=None) -> list[dict]:
    """Amplitude-study points: each variant, both defects, 100 and 600 K, prescribed spin."""
    pts = []
    for name, over in AMPLITUDE_STUDY.items():
        for defect in ("inner", "outer"):
            for t in (100.0, 600.0):
                pt = {"spin_mode": "prescribed", "defect": defect, "temperature_K": t, **over}
                if duration_s is not None:
                    pt["duration_s"] = float(duration_s)
                pts.append(pt)
    return pts


def _column(df, defect, mode, key):
    sub = df[(df["defect"] == defect) & (df["spin_mode"] == mode)].sort_values("temperature_K")
    return [None if (v is None or (isinstance(v, float) and math.isnan(v))) else float(v) for v in sub[key]]


def build_tables(df, spin_modes) -> dict:
    """``tables.json`` content from the sweep's features table (schema of issue 3)."""
    failed = df[df["status"] != "ok"]
    if len(failed):
        first = failed.iloc[0]
        raise InputError(f"{len(failed)} reproduction run(s) failed, first: {first['defect']} defect at "
                         f"{first['temperature_K']:g} K: {first['error']}")
    runs = []
    for mode in spin_modes:
        run = {"spin_mode": mode}
        for defect in ("inner", "outer"):
            keys = ["amp_1x_mm_s", "amp_2x_mm_s"] + (["amp_3x_mm_s", "amp_4x_mm_s"] if defect == "outer" else [])
            entry = {"temperature_K": _column(df, defect, mode, "temperature_K"),
                     "defect_frequency_Hz": _column(df, defect, mode, "envelope_defect_frequency_Hz"),
                     "defect_frequency_single_peak_Hz": _column(df, defect, mode, "envelope_single_peak_Hz"),
                     "defect_frequency_raw_Hz": _column(df, defect, mode, "defect_frequency_Hz"),
                     "kinematic_defect_frequency_Hz": _column(df, defect, mode, "kinematic_defect_Hz")}
            for k in keys:
                entry[k] = _column(df, defect, mode, k)
            entry["amp_defect_mm_s"] = _column(df, defect, mode, "amp_defect_mm_s")
            entry["omega_o_rpm"] = _column(df, defect, mode, "mean_omega_o_rpm")
            entry["dominant_frequency_Hz"] = _column(df, defect, mode, "dominant_frequency_Hz")
            entry["peak_velocity_mm_s"] = _column(df, defect, mode, "peak_velocity_mm_s")
            entry["line_bins"] = {f"{k}x": [round(f / BIN_HZ) for f in _column(df, defect, mode, f"freq_{k}x_Hz")]
                                  for k in (1, 2, 3, 4)}
            run[defect] = entry
        runs.append(run)
    return {"runs": runs, "paper": PAPER, "bin_Hz": BIN_HZ}


@dataclass
class Reproduction:
    """What :func:`reproduce` produced: the tables, the output folder and the sweep result."""

    tables: dict
    out_dir: Path
    files: list
    wall_s: float


#: Names of the files a reproduction writes into its folder (tables, report, figures).
OUTPUT_PATTERNS = ("tables.json", "report.md", "fig*_*.png", "waterfall_*.png", "omega_o_vs_T.png",
                   "fit_clearance_vs_T.png", "defect_frequency_vs_T.png")


def _check_outputs(out: Path, overwrite: bool) -> None:
    """Before any run: refuse a folder that holds files this reproduction would replace (unless
    ``overwrite``), and, even with it, such a name that is not a regular file (a FIFO, a folder)."""
    if not out.is_dir():
        return
    for pattern in OUTPUT_PATTERNS:
        for p in sorted(out.glob(pattern)):
            if p.is_symlink() or not p.is_file():
                if not p.is_symlink():
                    raise InputError(f"--out {str(out)!r} holds {p.name!r}, which is not a regular file: remove it "
                                     "or choose another --out")
            if not overwrite:
                raise InputError(f"--out {str(out)!r} already holds {p.name!r} from an earlier reproduction: choose "
                                 "another --out or pass --overwrite (finished runs in its store are reused)")


def reproduce(out_dir="reproduction", spin_modes=SPIN_MODES, workers=None, progress=None,
              temperatures=TEMPERATURES_K, duration_s=None, amplitude_study=True, figures=True,
              base: RunParams | None = None, overwrite: bool = False) -> Reproduction:
    """Run the paper's case set and write ``tables.json``, ``report.md`` and figures into ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Output folder; its ``store/`` subfolder is the resumable sweep store.
    spin_modes : sequence of {"prescribed", "dynamic"}
    workers : int, optional
        Worker processes (default: all cores).
    temperatures, duration_s : optional
        A smaller case set for quick checks (default: docs/model.rst's 100-600 K, 1 s runs).
    amplitude_study : bool
        Also run :data:`AMPLITUDE_STUDY` (prescribed spin, 100 and 600 K) for the report.
    overwrite : bool
        Replace the tables, report and figures of an earlier reproduction in ``out_dir``.
    """
    import time

    from thermobearing.sweep.run import run_sweep

    t0 = time.perf_counter()
    for m in spin_modes:
        if m not in SPIN_MODES:
            raise InputError(f"spin mode {m!r} is not allowed: prescribed, dynamic or both")
    out = check_folder(out_dir, "--out")
    _check_outputs(out, overwrite)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"output folder {str(out)!r} cannot be created: {' '.join(str(exc.strerror or exc).split())}") from None
    base = base or preset("paper2021")
    tag = "-".join(spin_modes) + ("" if duration_s is None else f"-{duration_s:g}s") + \
        ("" if tuple(temperatures) == TEMPERATURES_K else "-" + "_".join(f"{t:g}" for t in temperatures))
    n_phases = 2 if amplitude_study else 1
    res = run_sweep(case_points(spin_modes, temperatures, duration_s), base, out / f"store-{tag}",
                    workers=workers, progress=progress, label=f"reproduce 1/{n_phases}: Tables 3-5 runs")
    tables = build_tables(res.features, spin_modes)
    study = None
    if amplitude_study:
        sres = run_sweep(study_points(duration_s), base, out / f"store-amplitude{'' if duration_s is None else f'-{duration_s:g}s'}",
                         workers=workers, progress=progress, keep_datasets=False,
                         label="reproduce 2/2: amplitude study")
        study = sres.features
    files = [out / "tables.json"]
    with atomic_path(out / "tables.json", overwrite=True) as tmp:
        tmp.write_text(json.dumps(tables, indent=1))
    if figures:
        from thermobearing.reproduce.figures import write_figures

        files += write_figures(res, tables, out, base)
    from thermobearing.reproduce.report import write_report

    wall = time.perf_counter() - t0
    files.append(write_report(tables, study, AMPLITUDE_STUDY, out, wall, [f.name for f in files if f.suffix == ".png"]))
    return Reproduction(tables=tables, out_dir=out, files=files, wall_s=wall)
