"""The documentation's examples (examples/*.py, included in docs/ with literalinclude) run and print
what the docs say. Short durations keep the whole file well under 20 s. Tests that read
recorded data skip without them, and fail with THERMOBEARING_REQUIRE_DATA=1 (tests/datafiles.py)."""
from __future__ import annotations

import re
import runpy
from pathlib import Path

import pytest
from datafiles import DATA

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
CWRU_105 = DATA / "cwru" / "105.mat"


def _main(name):
    """The ``main(argv)`` of an example script, loaded without running it."""
    return runpy.run_path(str(EXAMPLES / name), run_name="example")["main"]


def _value(pattern, text):
    m = re.search(pattern, text)
    assert m, f"{pattern!r} not in output:\n{text}"
    return float(m.group(1))


def test_own_bearing(capsys):
    f = _main("own_bearing.py")(["--duration-s", "0.3"])
    out = capsys.readouterr().out
    assert "bearing: my 6204 hybrid, 8 balls, outer defect, T = 400 K, 3000 rpm" in out
    # prescribed spin law at 400 K: backward, and the kinematic f_O above the fixed-ring BPFO
    spin = _value(r"mean outer-ring spin = ([-+\d.]+) rpm", out)
    assert spin < -20
    assert f["kinematic_defect_Hz"] > f["fixed_ring_defect_Hz"]
    assert _value(r"fit clearance delta_0' = ([\d.]+) um", out) > 100


def test_frequencies_cwru(capsys):
    fixed, spinning = _main("frequencies_cwru.py")(["--speed-rpm", "1797", "--outer-rpm", "-20"])
    out = capsys.readouterr().out
    shaft = 1797 / 60
    # CWRU's published multiples of the shaft speed
    assert fixed.bpfi_Hz / shaft == pytest.approx(5.4152, abs=2e-4)
    assert fixed.bpfo_Hz / shaft == pytest.approx(3.5848, abs=2e-4)
    assert fixed.ftf_Hz / shaft == pytest.approx(0.39828, abs=2e-4)
    assert spinning.bpfi_Hz > fixed.bpfi_Hz  # a backward spin raises the defect frequencies
    assert re.search(r"BPFI\s+162\.18", out)
    head, first = out.splitlines()[1:3]  # every column named, with its unit
    assert head.split() == ["line", "fixed", "[Hz]", "x", "shaft", "spinning", "[Hz]", "x", "shaft"]
    assert first.split()[0] == "FTF" and len(first.split()) == 5


@pytest.mark.data
def test_diagnose_cwru(capsys):
    d = _main("diagnose_cwru.py")([str(CWRU_105)])
    out = capsys.readouterr().out
    assert "verdict: inner" in out
    assert d.verdict == "inner"


@pytest.mark.data
def test_diagnose_cwru_default_path(monkeypatch, capsys):
    """Without FILE the example reads the public record the docs name, from where datasets finds it."""
    from thermobearing import datasets

    monkeypatch.setenv(datasets.ENV_DATA, str(DATA))
    d = _main("diagnose_cwru.py")([])
    assert "file: 105.mat" in capsys.readouterr().out and d.verdict == "inner"


def test_sweep_temperature(tmp_path, capsys):
    main = _main("sweep_temperature.py")
    store = tmp_path / "t.sweep"
    r1 = main([str(store), "--duration-s", "0.2"])
    assert r1.done == 2 and r1.failed == 0
    r2 = main([str(store), "--duration-s", "0.2"])  # resumes: nothing left to run
    assert r2.done == 0 and r2.skipped == 2
    out = capsys.readouterr().out
    assert "2 points: 2 done" in out
    spin = r1.features.set_index("temperature_K")["mean_omega_o_rpm"]
    assert abs(spin[100]) < 0.5 and spin[600] < -70  # prescribed law: 0 and -78.8 rpm


def test_example_files_are_documented():
    """Every example script and file is shown in the docs (so none rots unseen)."""
    docs = "\n".join(p.read_text(encoding="utf-8") for p in (ROOT / "docs").rglob("*.rst"))
    for p in EXAMPLES.iterdir():
        if p.suffix in (".py", ".toml"):
            assert f"examples/{p.name}" in docs, f"{p.name} is not included in the docs"


def test_sweep_small_spec_parses():
    from thermobearing.sweep.run import load_spec

    spec = load_spec(EXAMPLES / "sweep_small.toml")
    assert len(spec.points) == 6


def test_dataset_small(tmp_path, capsys):
    labels = _main("dataset_small.py")([str(tmp_path / "ds")])
    out = capsys.readouterr().out
    assert "8 records: 8 done, 0 failed" in out
    assert "record 6: 1875 samples at 12500 Hz, m/s^2, 2400 rpm, label ball" in out
    assert list(labels["fault_type"][::2]) == ["none", "inner", "outer", "ball"]
