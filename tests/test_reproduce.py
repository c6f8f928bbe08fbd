"""Smoke test of the reproduction: schema of tables.json, report, and the frequency rise with T."""
import json

from thermobearing.cli import main
from thermobearing.reproduce.run import BIN_HZ, acceptance


def test_reproduce_smoke_schema_and_rise(tmp_path, monkeypatch):
    import thermobearing.sweep.run as sweep_run

    labels, real = [], sweep_run.run_sweep
    monkeypatch.setattr(sweep_run, "run_sweep", lambda *a, **kw: labels.append(kw["label"]) or real(*a, **kw))
    out = tmp_path / "rep"
    rc = main(["reproduce", "--out", str(out), "--spin-mode", "prescribed", "--temperatures-K", "100", "600",
               "--no-amplitude-study", "--workers", "2", "--quiet"])
    assert rc == 0
    assert labels == ["reproduce 1/1: Tables 3-5 runs"]  # the progress bar names its phase
    t = json.loads((out / "tables.json").read_text())
    assert set(t) == {"runs", "paper", "bin_Hz"}
    assert abs(t["bin_Hz"] - 2500 / 2001) < 1e-12 and abs(BIN_HZ - 1.2494) < 1e-4
    assert [r["spin_mode"] for r in t["runs"]] == ["prescribed"]
    run = t["runs"][0]
    for defect, extra in (("inner", []), ("outer", ["amp_3x_mm_s", "amp_4x_mm_s"])):
        e = run[defect]
        for key in ["temperature_K", "defect_frequency_Hz", "amp_1x_mm_s", "amp_2x_mm_s", "amp_defect_mm_s",
                    "omega_o_rpm"] + extra:
            assert len(e[key]) == 2, key
        assert e["temperature_K"] == [100.0, 600.0]
        # The backward spin of the prescribed law raises the defect frequency with temperature.
        assert e["defect_frequency_Hz"][1] > e["defect_frequency_Hz"][0]
        # Bins of 2500/2001 Hz: the paper's analysis (docs/model.rst §8).
        for f in e["defect_frequency_Hz"]:
            assert abs(f / BIN_HZ - round(f / BIN_HZ)) < 1e-6
    assert set(t["paper"]) == {"inner", "outer", "experiment"}
    report = (out / "report.md").read_text()
    assert "Table 3" in report and "Table 4" in report and "What does not match" in report
    acc = acceptance(t)
    # docs/model.rst §12: 100 -> 600 K rise of 3.8 +- 0.7 % (inner) and 3.1 +- 1.0 % (outer).
    assert acc["prescribed.inner.rise_percent"][0] is True, acc["prescribed.inner.rise_percent"]
    assert acc["prescribed.outer.rise_percent"][0] is True, acc["prescribed.outer.rise_percent"]
    assert acc["prescribed.inner.bins_off"][1] == [0, 0] and acc["prescribed.outer.bins_off"][1] == [0, 0]
    assert (out / "defect_frequency_vs_T.png").stat().st_size > 10_000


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
