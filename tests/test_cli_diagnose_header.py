"""The first lines of ``thermobearing diagnose`` say what was assumed: where the shaft speed came from,
the sampling rate, and the outer ring's spin (fixed unless told otherwise; docs/howto/diagnose.rst)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from thermobearing.cli import main


@pytest.fixture(scope="module")
def noise_csv(tmp_path_factory):
    # White noise: the verdict does not matter here, only what the header says was assumed.
    path = tmp_path_factory.mktemp("hdr") / "rec.csv"
    x = np.random.default_rng(1).standard_normal(12_000)
    np.savetxt(path, x[:, None], header="accel", comments="")
    return path


BASE = ["--bearing", "6205-2RS", "--speed-rpm", "1797", "--fs-Hz", "12000"]


def test_text_names_speed_source_fs_and_fixed_outer_ring(noise_csv, capsys):
    assert main(["diagnose", str(noise_csv), *BASE]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "1797 rpm given (--speed-rpm), fs 12000 Hz" in lines[1]
    # noise has no shaft series: the speed given is used, and the header says so
    assert lines[2].startswith("shaft speed 1797 rpm, the speed given: the record has no shaft series")
    assert lines[3].startswith("outer ring fixed (assumed")


def test_text_names_a_given_outer_ring_speed(noise_csv, capsys):
    assert main(["diagnose", str(noise_csv), *BASE, "--outer-rpm", "-20"]) == 0
    assert capsys.readouterr().out.splitlines()[3] == "outer ring -20 rpm (--outer-rpm)"


def test_json_speed_source_spelled_as_creep(noise_csv, capsys):
    assert main(["diagnose", str(noise_csv), *BASE, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["speed_rpm_source"] == "--speed-rpm" and out["speed_rpm"] == 1797.0


def test_a_spin_law_without_a_temperature_is_refused(noise_csv, capsys):
    """`diagnose rec.csv --spin-law tables` (no temperature) searched a fixed outer ring and said nothing
    of the law given; `frequencies --spin-law tables` refuses it."""
    assert main(["diagnose", str(noise_csv), *BASE, "--spin-law", "tables"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--spin-law tables needs --temperature-K" in err
    assert main(["diagnose", str(noise_csv), *BASE, "--spin-law", "tables", "--temperature-K", "400"]) == 0
    assert capsys.readouterr().out.splitlines()[3].startswith("spin law tables: ")
