"""Reproduction of the paper's temperature study: Tables 3-5 and Figures 6-9 (docs/model.rst §10-12).

Runs the case set (inner and outer defect, 100-600 K, 2400 rpm, 100 N) for each spin mode
through the sweep machinery (:func:`thermobearing.sweep.run.run_sweep`, so it runs in parallel and
resumes), then writes ``tables.json`` (stable schema), ``report.md`` and the figures.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from thermobearing._version import __version__, source_hash
from thermobearing.errors import InputError, OutputExistsError
from thermobearing.io.outputs import atomic_path, check_folder
from thermobearing.reproduce.paper import BIN_HZ, PAPER, TEMPERATURES_K, acceptance  # noqa: F401  (re-exported)
from thermobearing.model.params import RunParams, preset, with_overrides

SPIN_MODES = ("prescribed", "dynamic")
#: Spin laws of the prescribed mode that the reproduction runs (model.spin, docs/model.rst §10).
PRESCRIBED_LAWS = ("tables", "tables-2pi", "experiment", "rolling")
#: Unbalance phases phi_e0 of each case (deg): the spread of spins and amplitudes over them is
#: reported beside the paper's phase 0 (the ``_sd`` keys of tables.json).
PHASES_DEG = (0.0, 120.0, 240.0)

#: Variants of the amplitude study (issue 3: which documented parameters reach the paper's scale).
AMPLITUDE_STUDY = {
    "defaults": {},
    "impact_mass=paper": {"impact_mass": "paper"},
    "unbalance_mode=clearance": {"unbalance_mode": "clearance"},
    "internal_clearance=20um": {"internal_clearance_m": 20e-6},
    "contact_damping=1e-6 s": {"contact_damping_s": 1e-6},
    "unbalance_offset=50um": {"unbalance_offset_m": 50e-6},
}

#: tables.json keys read from the sweep's features, per defect: key -> feature column.
_KEYS = {"defect_frequency_Hz": "envelope_defect_frequency_Hz",
         "amp_defect_at_Hz": "amp_at_envelope_defect_mm_s",
         "defect_frequency_single_peak_Hz": "envelope_single_peak_Hz",
         "defect_frequency_raw_Hz": "defect_frequency_Hz",
         "amp_defect_mm_s": "amp_defect_mm_s",
         "kinematic_defect_frequency_Hz": "kinematic_defect_Hz",
         "amp_1x_mm_s": "amp_1x_mm_s", "amp_2x_mm_s": "amp_2x_mm_s",
         "amp_3x_mm_s": "amp_3x_mm_s", "amp_4x_mm_s": "amp_4x_mm_s",
         "omega_o_rpm": "mean_omega_o_rpm",
         "mean_pedestal_force_N": "mean_pedestal_force_N",
         "dominant_frequency_Hz": "dominant_frequency_Hz",
         "peak_velocity_mm_s": "peak_velocity_mm_s"}
#: Keys whose spread over the unbalance phases is reported (``<key>_sd``).
_SPREAD = ("omega_o_rpm", "amp_1x_mm_s", "amp_2x_mm_s", "amp_3x_mm_s", "amp_4x_mm_s", "amp_defect_at_Hz",
           "amp_defect_mm_s", "mean_pedestal_force_N")
#: Frequency estimates kept per phase, for the exact / within-1-bin counts over all phases.
_BY_PHASE = ("defect_frequency_Hz", "defect_frequency_raw_Hz", "omega_o_rpm")


def run_configs(spin_modes=SPIN_MODES, laws=PRESCRIBED_LAWS) -> list[tuple[str, str | None]]:
    """(spin mode, law) of every run set: one per prescribed law, one dynamic (law None)."""
    out = []
    for mode in spin_modes:
        out += [("prescribed", law) for law in laws] if mode == "prescribed" else [(mode, None)]
    return out


def run_label(mode: str, law: str | None) -> str:
    """``dynamic`` or ``prescribed/<law>``: the key of a run set in the acceptance checks."""
    return mode if law is None else f"{mode}/{law}"


def point(mode, law, defect, temperature_K, phase_deg=0.0, duration_s=None) -> dict:
    """The sweep overrides of one case (50 kHz record kept for the envelope estimator)."""
    pt = {"spin_mode": mode, "defect": defect, "temperature_K": float(temperature_K), "keep_record": True,
          "unbalance_phase_deg": float(phase_deg)}
    if law is not None:
        pt["spin_law"] = law
    if duration_s is not None:
        pt["duration_s"] = float(duration_s)
    return pt


def case_points(configs, temperatures=TEMPERATURES_K, duration_s=None, phases=PHASES_DEG) -> list[dict]:
    """Override dicts of the case set: run set x defect x temperature x unbalance phase."""
    return [point(mode, law, defect, t, ph, duration_s) for mode, law in configs for defect in ("inner", "outer")
            for t in temperatures for ph in phases]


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


def _num(v):
    return None if (v is None or (isinstance(v, float) and math.isnan(v))) else float(v)


def _select(df, mode, law, defect):
    sel = df[(df["defect"] == defect) & (df["spin_mode"] == mode)]
    if law is not None:
        sel = sel[sel["spin_law"] == law]
    elif "spin_law" in sel.columns:
        sel = sel[sel["spin_law"].isna()]
    return sel


def _entry(df, mode, law, defect, phases):
    """One defect's columns of one run set: phase-0 values, spreads over phases, per-phase estimates."""
    import numpy as np

    sel = _select(df, mode, law, defect)
    temps = sorted(float(t) for t in sel["temperature_K"].unique())
    by = {ph: sel[np.isclose(sel["unbalance_phase_deg"].astype(float), ph)].set_index("temperature_K")
          for ph in phases}
    entry = {"temperature_K": temps}
    for key, col in _KEYS.items():
        if col not in sel.columns or (key in ("amp_3x_mm_s", "amp_4x_mm_s") and defect == "inner"):
            continue
        per = [[_num(by[ph].loc[t, col]) if t in by[ph].index else None for t in temps] for ph in phases]
        entry[key] = per[0]
        if key in _SPREAD:
            entry[key + "_sd"] = [None if any(v is None for v in vals) or len(vals) < 2 else
                                  float(np.std(vals, ddof=1)) for vals in zip(*per)]
        if key in _BY_PHASE:
            entry.setdefault("by_phase", {})[key] = per
    entry["line_bins"] = {f"{k}x": [round(float(by[phases[0]].loc[t, f"freq_{k}x_Hz"]) / BIN_HZ) for t in temps]
                          for k in (1, 2, 3, 4)}
    return entry


def build_tables(df, configs, phases=PHASES_DEG, load_N: float = 100.0, speed_rpm: float = 2400.0,
                 unbalance: dict | None = None, made_with: dict | None = None) -> dict:
    """``tables.json`` content from the sweep's features table.

    One run set per (spin mode, law); per defect, the paper's phase-0 values (``defect_frequency_Hz``
    the envelope estimate, ``amp_defect_at_Hz`` the raw amplitude at that frequency,
    ``defect_frequency_raw_Hz`` / ``amp_defect_mm_s`` the raw-spectrum peak of the paper's method),
    ``<key>_sd`` over ``phases`` and ``by_phase`` estimates for the counts. ``unbalance``: the runs'
    unbalance law (:func:`unbalance_summary`), stored as ``tables["unbalance"]`` when given;
    ``made_with`` (:func:`made_with`) as ``tables["made_with"]``.
    """
    from thermobearing.model.spin import get_law

    failed = df[df["status"] != "ok"]
    if len(failed):
        first = failed.iloc[0]
        raise InputError(f"{len(failed)} reproduction run(s) failed, first: {first['defect']} defect at "
                         f"{first['temperature_K']:g} K: {first['error']}")
    if "features_error" in df.columns:  # a run that finished but whose spectrum could not be read
        unread = df[df["features_error"].notna() & (df["features_error"].astype(str) != "")]
        if len(unread):
            first = unread.iloc[0]
            raise InputError(f"{len(unread)} reproduction run(s) have no features, first: {first['defect']} defect "
                             f"at {first['temperature_K']:g} K: {first['features_error']}")
    runs = []
    for mode, law in configs:
        run = {"spin_mode": mode, "spin_law": law, "label": run_label(mode, law),
               "spin_coefficient": None if law is None else get_law(law).coefficient,
               "phases_deg": list(phases)}
        for defect in ("inner", "outer"):
            run[defect] = _entry(df, mode, law, defect, phases)
        runs.append(run)
    out = {"runs": runs, "paper": PAPER, "bin_Hz": BIN_HZ, "load_N": float(load_N),
           "speed_rpm": float(speed_rpm), "spin_laws": _laws_json()}
    if unbalance is not None:
        out["unbalance"] = unbalance
    if made_with is not None:
        out["made_with"] = made_with
    return out


def made_with(base: RunParams, duration_s=None, temperatures=TEMPERATURES_K, phases=PHASES_DEG) -> dict:
    """What a reproduction's numbers were made with: the package version, the hash of its sources
    (:func:`thermobearing._version.source_hash`), the base parameters (their sweep id,
    :func:`thermobearing.sweep.store.point_id`), run length, temperatures and unbalance phases.
    ``tables.json`` carries it as ``made_with``; :func:`stale_reason` compares it with this code."""
    from thermobearing.sweep.store import point_id

    return {"thermobearing_version": __version__, "source_hash": source_hash(), "base_params_id": point_id(base),
            "duration_s": float(base.numerics.duration_s if duration_s is None else duration_s),
            "temperatures_K": [float(t) for t in temperatures], "phases_deg": [float(p) for p in phases]}


def stale_reason(tables: dict, base: RunParams | None = None) -> str | None:
    """Why ``tables`` (the content of a ``tables.json``) are not this code's reproduction of
    ``base`` (default: preset ``paper2021``) at its default run length; None when they are.

    Compares ``tables["made_with"]`` with :func:`made_with` now: the source hash, the base
    parameters and the run length must match. A file without the record (written before it
    existed) is stale: nothing says which code made it.
    """
    from thermobearing.sweep.store import point_id

    base = base or preset("paper2021")
    m = tables.get("made_with") if isinstance(tables, dict) else None
    if not isinstance(m, dict):
        return "it does not record the code that made it (written by an earlier thermobearing)"
    now = source_hash()
    if m.get("source_hash") != now:
        return (f"it was made by other code (thermobearing {m.get('thermobearing_version')}, source hash "
                f"{m.get('source_hash')}; this code: {__version__}, {now})")
    if m.get("base_params_id") != point_id(base):
        return f"it was made with other base parameters (id {m.get('base_params_id')}; expected {point_id(base)})"
    if m.get("duration_s") != float(base.numerics.duration_s):
        return f"it was made with --duration-s {m.get('duration_s')!r} (the default is {base.numerics.duration_s:g})"
    return None


def unbalance_summary(p: RunParams) -> dict:
    """The unbalance law of the runs (docs/model.rst §5): mode, e_u0 and, for the constant law, the
    force m_i e_u0 ω_i² and its ratio to the static load (the other laws grow with the clearance)."""
    from thermobearing.model.simulate import derive

    m, dv = p.model, derive(p)
    force = dv.m_i * m.unbalance_offset_m * dv.omega_i ** 2 if m.unbalance_mode == "constant" else None
    return {"mode": m.unbalance_mode, "offset_m": m.unbalance_offset_m, "force_N": force,
            "force_over_load": None if force is None or p.static_load_N == 0 else force / p.static_load_N}


def _laws_json() -> dict:
    """The laws' constants and evidence, as computed from the paper's data (model.spin)."""
    import dataclasses

    from thermobearing.model.spin import experiment_fit, leave_out_checks, spin_laws

    return {"laws": {k: dataclasses.asdict(v) for k, v in spin_laws().items()},
            "leave_out": leave_out_checks(), "experiment_fit": experiment_fit()}


@dataclass(frozen=True)
class Reproduction:
    """What :func:`reproduce` produced: the tables, the output folder and the sweep result."""

    tables: dict = field(repr=False)  # tables.json: thousands of numbers (read r.tables or the file)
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


def check_cases(temperatures, duration_s, phases, workers, base=None) -> None:
    """Refuse, before any run, a case set the reproduction cannot tabulate (the command line names
    its options, this the keywords of :func:`reproduce`): the paper's temperatures only, each once;
    runs long enough for the spectrum of docs/model.rst §8 (after the settling time); phases in
    [-360, 360] deg; ``workers`` None or a count >= 0."""
    temps = tuple(temperatures) if isinstance(temperatures, (list, tuple)) else None
    if not temps or any(t not in TEMPERATURES_K for t in temps) or len(set(temps)) != len(temps):
        raise InputError(f"temperatures = {temperatures!r} is not allowed: some of the paper's cases "
                         f"{', '.join(f'{t:g}' for t in TEMPERATURES_K)} K, each at most once")
    if duration_s is not None:
        # every run would fail validation after the start (180 failed runs): say it once, before
        p = with_overrides(base or preset(), duration_s=duration_s)
        settle = p.numerics.settle_time_s
        if duration_s <= settle + 0.2:  # a shorter record has no spectrum line in the defect band
            raise InputError(f"duration_s = {duration_s!r} is not allowed: must be longer than {settle + 0.2:g} s "
                             f"(the {settle:g} s settling time plus more than 0.2 s analysed; the paper's analysis "
                             "uses 1.0)")
    ok = isinstance(phases, (list, tuple)) and len(phases) > 0 and len(set(phases)) == len(phases)
    if not ok or not all(isinstance(ph, (int, float)) and not isinstance(ph, bool) and -360.0 <= ph <= 360.0
                         for ph in phases):
        raise InputError(f"phases = {phases!r} is not allowed: one or more different unbalance phases, each "
                         "between -360 and 360 deg")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 0):
        raise InputError(f"workers = {workers!r} is not allowed: 0 (in this process) or more worker processes")


def reproduce(out_dir="reproduction", spin_modes=SPIN_MODES, workers=None, progress=None,
              temperatures=TEMPERATURES_K, duration_s=None, amplitude_study=True, figures=True,
              base: RunParams | None = None, overwrite: bool = False, laws=PRESCRIBED_LAWS,
              phases=PHASES_DEG) -> Reproduction:
    """Run the paper's case set and write ``tables.json``, ``report.md`` and figures into ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Output folder; its ``store-*/`` subfolders are the resumable sweep stores. Finished runs
        there are reused only when this code made them (their ``source_hash``); the others are
        run again, so that ``tables.json``'s ``made_with`` is true of every number in it.
    spin_modes : sequence of {"prescribed", "dynamic"}
    laws : sequence of str
        Spin laws of the prescribed mode (model.spin), one run set each.
    phases : sequence of float
        Unbalance phases (deg) of every case; the spreads of tables.json are over them.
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
    from thermobearing.model.spin import LAW_NAMES

    # A single name is a run set of one (a string is a sequence of letters: 'p' is no spin mode).
    spin_modes = (spin_modes,) if isinstance(spin_modes, str) else tuple(spin_modes)
    laws = (laws,) if isinstance(laws, str) else tuple(laws)
    for m in spin_modes:
        if m not in SPIN_MODES:
            raise InputError(f"spin mode {m!r} is not allowed: prescribed, dynamic or both")
    if not spin_modes or len(set(spin_modes)) != len(spin_modes):
        raise InputError(f"spin_modes = {spin_modes!r} is not allowed: prescribed, dynamic or both, each at most once")
    check_cases(temperatures, duration_s, phases, workers, base)
    for law in laws:
        if law not in LAW_NAMES:
            raise InputError(f"spin law {law!r} is not allowed: one of " + ", ".join(LAW_NAMES))
    if not laws or len(set(laws)) != len(laws):  # a repeated law made two run sets of one label (TypeError)
        raise InputError(f"spin laws {list(laws)} are not allowed: one or more different laws, each at most once")
    out = check_folder(out_dir, "--out")
    _check_outputs(out, overwrite)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"output folder {str(out)!r} cannot be created: {' '.join(str(exc.strerror or exc).split())}") from None
    base = base or preset("paper2021")
    configs = run_configs(spin_modes, laws)
    tag = "-".join(run_label(m, law).replace("/", "_") for m, law in configs) + \
        ("" if duration_s is None else f"-{duration_s:g}s") + \
        ("" if tuple(temperatures) == TEMPERATURES_K else "-" + "_".join(f"{t:g}" for t in temperatures)) + \
        ("" if tuple(phases) == PHASES_DEG else "-ph" + "_".join(f"{p:g}" for p in phases))
    n_phases = 2 if amplitude_study else 1
    res = run_sweep(case_points(configs, temperatures, duration_s, phases), base, out / f"store-{tag}",
                    workers=workers, progress=progress, rerun_other_source=True,
                    label=f"reproduce 1/{n_phases}: Tables 3-5 runs")
    tables = build_tables(res.features, configs, tuple(float(p) for p in phases), base.operating.load_N,
                          base.operating.speed_rpm, unbalance_summary(base),
                          made_with(base, duration_s, temperatures, phases))
    study = None
    if amplitude_study:
        sres = run_sweep(study_points(duration_s), base, out / f"store-amplitude{'' if duration_s is None else f'-{duration_s:g}s'}",
                         workers=workers, progress=progress, keep_datasets=False, rerun_other_source=True,
                         label="reproduce 2/2: amplitude study")
        study = sres.features
    files = [out / "tables.json"]
    # ``figures``: the PNGs of this run, so that none left by an earlier one passes for its own;
    # written again once they exist (a failure in between leaves the tables, listing none).
    tables["figures"] = []
    with atomic_path(out / "tables.json", overwrite=True) as tmp:
        tmp.write_text(json.dumps(tables, indent=1))
    if figures:
        from thermobearing.reproduce.figures import write_figures

        files += write_figures(res, tables, out, base)
        tables["figures"] = [f.name for f in files if f.suffix == ".png"]
        with atomic_path(out / "tables.json", overwrite=True) as tmp:
            tmp.write_text(json.dumps(tables, indent=1))
    from thermobearing.reproduce.report import write_report

    wall = time.perf_counter() - t0
    files.append(write_report(tables, study, AMPLITUDE_STUDY, out, wall, [f.name for f in files if f.suffix == ".png"]))
    return Reproduction(tables=tables, out_dir=out, files=files, wall_s=wall)
