"""docs/generate.py uses a reproduction's tables only when this code made them (their ``made_with``)."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pandas as pd
import pytest

from thermobearing._version import source_hash
from thermobearing.model.params import preset, with_overrides
from thermobearing.reproduce.run import PAPER, TEMPERATURES_K, build_tables, made_with, stale_reason

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture()
def gen(tmp_path, monkeypatch):
    spec = importlib.util.spec_from_file_location("docs_generate", ROOT / "docs" / "generate.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    monkeypatch.setattr(mod, "OUT", tmp_path / "_generated")  # never the checkout's docs/_generated
    monkeypatch.setattr(mod, "REPRODUCTION", tmp_path / "reproduction")
    simulated = []

    def simulate_here(jobs, use_cache):  # stands for the runs generate.py makes without tables
        simulated.append(True)
        return [dict(defect=d, temperature_K=float(T), spin_mode=s, envelope_defect_frequency_Hz=f,
                     kinematic_defect_Hz=f, mean_omega_o_rpm=0.0, bin_Hz=2500 / 2001)
                for d in ("inner", "outer") for s in ("prescribed", "dynamic")
                for T, f in zip(TEMPERATURES_K, PAPER[d]["defect_frequency_Hz"])], "simulated here"

    monkeypatch.setattr(mod, "_simulate_all", simulate_here)
    mod.simulated = simulated
    return mod


def _tables(stamp: dict) -> dict:
    """tables.json content through the real build_tables, from a features table whose dynamic spin
    at 500 / 600 K is -1.61 / -4.34 rpm (the stale file that contradicted docs/model.rst)."""
    rows = []
    for mode, law in (("prescribed", "tables"), ("dynamic", None)):
        for d in ("inner", "outer"):
            for T, f in zip(TEMPERATURES_K, PAPER[d]["defect_frequency_Hz"]):
                spin = {500.0: -1.61, 600.0: -4.34}.get(T, 0.0) if mode == "dynamic" else -20.0
                rows.append(dict(status="ok", error="", defect=d, spin_mode=mode, spin_law=law, temperature_K=T,
                                 unbalance_phase_deg=0.0, envelope_defect_frequency_Hz=f, defect_frequency_Hz=f,
                                 kinematic_defect_Hz=f, mean_omega_o_rpm=spin,
                                 **{f"freq_{k}x_Hz": 40.0 * k for k in (1, 2, 3, 4)}))
    return build_tables(pd.DataFrame(rows), [("prescribed", "tables"), ("dynamic", None)], (0.0,),
                        made_with=stamp)


def _write(folder: Path, tables: dict) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    tables["figures"] = ["omega_o_vs_T.png"]
    (folder / "tables.json").write_text(json.dumps(tables))
    for name in ("omega_o_vs_T.png", "fig7_inner_spectrum_older-law.png"):  # the second from an earlier run
        (folder / name).write_bytes(b"\x89PNG fake")


def test_a_matching_reproduction_is_used(gen):
    _write(gen.REPRODUCTION, _tables(made_with(preset("paper2021"), phases=(0.0,))))
    data, why = gen.read_reproduction(gen.REPRODUCTION)
    assert why is None and data["made_with"]["source_hash"] == source_hash()
    text = gen.generate_deviations(1, True, data).read_text()
    assert not gen.simulated and "-1.61" in text and "-4.34" in text and source_hash() in text
    figures = gen.generate_figures(data, gen.REPRODUCTION).read_text()
    assert "omega_o_vs_T.png" in figures and "older-law" not in figures  # only the figures it wrote


@pytest.mark.parametrize("edit, reason", [
    (lambda m: m.update(source_hash="0123456789abcdef"), "made by other code"),
    (lambda m: m.clear(), "does not record the code"),
    (lambda m: m.update(duration_s=0.5), "--duration-s 0.5"),
    (lambda m: m.update(base_params_id="0" * 16), "other base parameters"),
    (lambda m: m.update(phases_deg=[120.0]), "not the paper's 0"),
])
def test_a_stale_reproduction_is_never_used(gen, capsys, edit, reason):
    tables = _tables(made_with(preset("paper2021"), phases=(0.0,)))
    edit(tables["made_with"])
    if not tables["made_with"]:
        del tables["made_with"]
    _write(gen.REPRODUCTION, tables)
    data, why = gen.read_reproduction(gen.REPRODUCTION)
    assert data is None and reason in why
    assert gen.main(["--jobs", "1"]) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "reproduction/tables.json not used" in err and reason in err
    assert "thermobearing reproduce --overwrite" in err
    text = (gen.OUT / "deviations.rst").read_text()
    assert gen.simulated and "-1.61" not in text and "-4.34" not in text and "simulated here" in text
    figures = (gen.OUT / "figures.rst").read_text()
    assert "omega_o_vs_T.png" not in figures and "is not used here" in figures


def test_no_reproduction_is_simulated_without_a_notice(gen, capsys):
    assert gen.read_reproduction(gen.REPRODUCTION) == (None, None)
    assert gen.main(["--jobs", "1"]) == 0
    assert capsys.readouterr().err == "" and gen.simulated
    assert "No reproduction has been run" in (gen.OUT / "figures.rst").read_text()


def test_stale_reason_names_what_differs():
    stamp = made_with(preset("paper2021"))
    assert stale_reason({"made_with": stamp}) is None
    assert stamp["duration_s"] == preset("paper2021").numerics.duration_s
    assert "other base parameters" in stale_reason({"made_with": stamp}, base=with_overrides(preset("paper2021"),
                                                                                            load_N=50))
    assert "does not record" in stale_reason({"runs": []})
