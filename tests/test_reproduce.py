"""Smoke test of the reproduction: schema of tables.json, report, and the frequency rise with T."""
import json
import re

import pytest

from thermobearing.cli import main
from thermobearing.reproduce.run import BIN_HZ, acceptance


def test_reproduce_smoke_schema_summary_and_rise(tmp_path, monkeypatch):
    import thermobearing.sweep.run as sweep_run

    labels, real = [], sweep_run.run_sweep
    monkeypatch.setattr(sweep_run, "run_sweep",
                        lambda *a, **kw: labels.append((kw["label"], kw["rerun_other_source"])) or real(*a, **kw))
    out = tmp_path / "rep"
    rc = main(["reproduce", "--out", str(out), "--spin-mode", "prescribed", "--spin-law", "tables",
               "--temperatures-K", "100", "600", "--phases-deg", "0", "180", "--no-amplitude-study", "--workers", "2",
               "--quiet"])
    assert rc == 0
    # the progress bar names its phase; runs stored by other code are not reused (made_with below)
    assert labels == [("reproduce 1/1: Tables 3-5 runs", True)]
    t = json.loads((out / "tables.json").read_text())
    assert set(t) == {"runs", "paper", "bin_Hz", "load_N", "speed_rpm", "spin_laws", "unbalance", "made_with",
                      "figures"}
    # what the numbers were made with: this code, the paper's parameters, the cases run
    from thermobearing._version import __version__, source_hash
    from thermobearing.reproduce.run import stale_reason

    m = t["made_with"]
    assert m["source_hash"] == source_hash() and m["thermobearing_version"] == __version__
    assert m["temperatures_K"] == [100.0, 600.0] and m["phases_deg"] == [0.0, 180.0] and m["duration_s"] == 1.0
    assert stale_reason(t) is None
    assert t["unbalance"]["mode"] == "constant" and t["unbalance"]["force_N"] == pytest.approx(6.44, rel=0.01)
    assert abs(t["bin_Hz"] - 2500 / 2001) < 1e-12 and abs(BIN_HZ - 1.2494) < 1e-4
    assert [r["label"] for r in t["runs"]] == ["prescribed/tables"]
    run = t["runs"][0]
    assert run["spin_law"] == "tables" and run["spin_coefficient"] == t["spin_laws"]["laws"]["tables"]["coefficient"]
    assert run["phases_deg"] == [0.0, 180.0]
    for defect, extra in (("inner", []), ("outer", ["amp_3x_mm_s", "amp_4x_mm_s"])):
        e = run[defect]
        for key in ["temperature_K", "defect_frequency_Hz", "amp_defect_at_Hz", "defect_frequency_raw_Hz",
                    "amp_1x_mm_s", "amp_2x_mm_s", "amp_defect_mm_s", "omega_o_rpm", "omega_o_rpm_sd",
                    "amp_1x_mm_s_sd", "amp_defect_at_Hz_sd", "mean_pedestal_force_N"] + extra:
            assert len(e[key]) == 2, key
        assert e["temperature_K"] == [100.0, 600.0]
        assert len(e["by_phase"]["defect_frequency_Hz"]) == 2
        # the spin is imposed: no spread over the unbalance phases
        assert e["omega_o_rpm_sd"] == [0.0, 0.0]
        # the kinematic line follows the law: backward spin, higher frequency at 600 K
        k = e["kinematic_defect_frequency_Hz"]
        assert k[1] / k[0] - 1 == pytest.approx(-e["omega_o_rpm"][1] / 2400, rel=1e-6)
        for f in e["defect_frequency_Hz"]:
            assert abs(f / BIN_HZ - round(f / BIN_HZ)) < 1e-6
        # no energy is injected: the mean pedestal force stays near the static load (docs/model.rst §10)
        assert max(e["mean_pedestal_force_N"]) < 5 * t["load_N"]
    assert set(t["paper"]) == {"inner", "outer", "experiment"}
    report = (out / "report.md").read_text()
    first = report[:report.index("## How the numbers are made")]
    # the first screen says what is predicted and what is imposed, and where the constant comes from
    assert "Summary" in first and "Imposed" in first and "by construction" in first and "fitted" in first
    assert "bound" not in report.lower() and "geometric" not in report.lower()
    assert "Table 3" in report and "Table 4" in report and "Leave-out" in report
    # prose says yes / no and counts in words, never a Python boolean or a count that reads as a fraction
    assert not re.search(r"\b(True|False|None)\b", report), re.search(r".{60}\b(True|False|None)\b.{20}", report)
    assert re.search(r"Envelope estimate: \d exact, \d within 1 bin, of 2 bins", report)
    assert "Non-decreasing in T: yes" in report or "Non-decreasing in T: no" in report
    acc = acceptance(t)
    # docs/model.rst §12: 100 -> 600 K inner rise 3.8 +- 0.7 %; the inner bins are exact
    assert acc["prescribed/tables.inner.rise_percent"][0] is True, acc["prescribed/tables.inner.rise_percent"]
    # §12: the envelope estimate within one bin of the paper's (0 is the goal); at 100 K, where the
    # motion is regular, exact for both defects. At 600 K the ring rattles and the estimate is a statistic.
    ok, off = acc["prescribed/tables.inner.bins_off"]
    assert ok and off[0] == 0, off
    assert acc["prescribed/tables.outer.bins_off"][1][0] == 0
    counts = acc["prescribed/tables.inner.counts"][1]
    assert counts["envelope"][1:] == [2, 2] and counts["envelope"][0] == 2 - sum(b != 0 for b in off)
    assert counts["envelope_all_phases"][2] == 4
    assert (out / "defect_frequency_vs_T.png").stat().st_size > 10_000
    assert (out / "fig7_inner_spectrum_prescribed-tables.png").is_file()
    # tables.json lists the figures of this run, and they are the folder's PNGs
    listed = json.loads((out / "tables.json").read_text())["figures"]
    assert "fig7_inner_spectrum_prescribed-tables.png" in listed
    assert sorted(listed) == sorted(p.name for p in out.glob("*.png"))


def test_reproduce_never_replaces_an_earlier_reproduction_without_overwrite(tmp_path, capsys):
    out = tmp_path / "rep"
    out.mkdir()
    (out / "tables.json").write_text("{\"mine\": true}")
    rc = main(["reproduce", "--out", str(out), "--spin-mode", "prescribed", "--temperatures-K", "100",
               "--duration-s", "0.45", "--no-amplitude-study", "--quiet"])
    assert rc == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "--overwrite" in err and err.count("\n") == 1
    assert (out / "tables.json").read_text() == "{\"mine\": true}"


def test_raw_peak_on_a_shaft_harmonic_is_marked():
    """The paper's raw-FFT search band (-2 %...+6 % of the fixed-ring value) holds 3 f_r near BPFO at
    2400 rpm: a raw peak in the bin of a shaft harmonic is marked, since there the raw spectrum
    cannot tell the defect's line from the shaft's; one a bin away is not."""
    from thermobearing.reproduce.report import _table

    bin_hz = 2500 / 2001
    n = 2
    e = {"temperature_K": [100.0, 600.0], "defect_frequency_Hz": [122.44, 126.19],
         "defect_frequency_raw_Hz": [119.94, 119.94 + bin_hz], "mean_pedestal_force_N": [100.0, 100.0]}
    for k in ("amp_defect_at_Hz", "amp_defect_mm_s", "omega_o_rpm", "amp_1x_mm_s", "amp_2x_mm_s", "amp_3x_mm_s",
              "amp_4x_mm_s"):
        e[k], e[k + "_sd"] = [0.01] * n, [0.0] * n
    rows = _table({"outer": e}, "outer", bin_hz, 40.0).splitlines()[2:]
    assert "119.94 (3×f_r)" in rows[0]
    assert "×f_r" not in rows[1]


def test_counts_and_outcomes_in_words():
    """The console summary and the report write counts as counts, not fractions, and outcomes as words."""
    from thermobearing.reproduce.summary import _trend_sentence, count_words, yes_no

    assert count_words([0, 1, 6]) == "0 exact, 1 within 1 bin, of 6"
    assert [yes_no(True), yes_no(False), yes_no(None)] == ["yes", "no", "not assessed"]
    assert _trend_sentence(False) == "The rising steps differ from the paper's in at least one of the two series."
