"""Labelled datasets (thermobearing dataset): layout, labels, reading back, resumption after SIGKILL."""
from __future__ import annotations

import math
import sys

import numpy as np
import pandas as pd
import pytest

from thermobearing.cli import main
from thermobearing.io.readers import read_signal
from thermobearing.model.params import preset, with_overrides
from thermobearing.sweep.dataset import build_dataset, labels, open_record
from thermobearing.sweep.store import Store

from procs import sigkill_after_indexed

SPEC = """
[base]
duration_s = 0.12
settle_time_s = 0.02
output_rate_Hz = 12500.0
spin_mode = "prescribed"
snr_dB = 20.0
[grid]
defect = ["none", "inner", "outer", "ball"]
temperature_K = [100.0, 600.0]
"""


def _write(tmp_path, text=SPEC):
    path = tmp_path / "spec.toml"
    path.write_text(text)
    return path


def test_dataset_layout_labels_and_read_back(tmp_path):
    out = tmp_path / "ds"
    res = build_dataset(_write(tmp_path), out, workers=0, progress=False)
    assert res.done == 8
    df = pd.read_csv(out / "labels.csv")
    assert len(df) == 8 and (df["status"] == "ok").all()
    assert list(df["fault_type"]) == ["none", "none", "inner", "inner", "outer", "outer", "ball", "ball"]
    assert list(df["temperature_K"]) == [100.0, 600.0] * 4
    assert (df["snr_dB"] == 20.0).all() and (df["speed_rpm"] == 2400.0).all() and (df["load_N"] == 100.0).all()
    row = df.iloc[6]
    assert row["fault_position"] == "ball 1"
    # the ball spot has the chord of the 2 deg race defect on the inner race
    assert row["fault_size_mm"] == pytest.approx(25.5322e-3 * math.sin(math.radians(1.0)) * 1e3, rel=1e-3)
    assert df.iloc[2]["fault_size_deg"] == 2.0 and df.iloc[0]["fault_size_mm"] == 0.0
    # every record: 0.1 s after settling at 12.5 kHz, the labels in its attributes, readable by the
    # package's own reader
    for i in range(8):
        assert (out / df.loc[i, "file"]).is_file()
    rec = open_record(out, 4)
    assert set(rec.data_vars) == {"pedestal_acceleration", "tachometer", "shaft_speed"}
    assert rec.sizes["time"] == df.loc[4, "n_samples"] == 1250
    assert rec.attrs["label.fault_type"] == "outer" and rec.attrs["label.temperature_K"] == df.loc[4, "temperature_K"] == 100.0
    sig = read_signal(out / df.loc[4, "file"])
    assert sig.fs_Hz == 12500.0 and sig.speed_rpm == 2400.0
    np.testing.assert_array_equal(sig.samples, rec["pedestal_acceleration"].values)
    # the same command again writes nothing new
    again = build_dataset(_write(tmp_path), out, workers=0, progress=False)
    assert again.done == 0 and again.skipped == 8


def test_labels_of_a_mix_and_a_distributed_defect():
    p = with_overrides(preset(), defect="inner+ball", inner_extra_positions_deg=[180.0], ball_number=3,
                       distributed="waviness", distributed_race="outer", snr_dB=None)
    lab = labels(p)
    assert lab["fault_type"] == "inner+ball+outer_waviness"
    assert lab["fault_position"] == "0+180+ball 3"
    assert lab["fault_size_deg"] == 2.0 and math.isnan(lab["snr_dB"])


def test_dataset_sigkill_then_resume_loses_and_duplicates_nothing(tmp_path):
    spec = _write(tmp_path, SPEC.replace("[100.0, 600.0]", "[100.0, 300.0, 600.0]"))
    out = tmp_path / "ds"
    cmd = [sys.executable, "-m", "thermobearing", "dataset", str(spec), "--out", str(out), "--workers", "1",
           "--quiet"]
    sigkill_after_indexed(cmd, out / "index.jsonl", lines=3, timeout_s=90)
    before = Store(out).read_index()
    assert 3 <= len(before) < 12
    assert main(cmd[3:]) == 0
    df = pd.read_csv(out / "labels.csv")
    assert len(df) == 12 and (df["status"] == "ok").all() and df["id"].is_unique
    files = sorted(p.name for p in (out / "points").iterdir())
    assert files == sorted(f"{i}.nc" for i in df["id"])  # no temporaries, no strays, none missing
    after = Store(out).read_index()
    for pid, rec in before.items():  # finished before the kill: kept, not recomputed
        assert after[pid]["finished"] == rec["finished"]


def test_cli_bad_spec_exits_2_and_writes_nothing(tmp_path, capsys):
    spec = _write(tmp_path, SPEC.replace('defect = ["none", "inner", "outer", "ball"]', 'defect = ["inner"]')
                  .replace("[base]", "[base]\nspeed_profile = \"table\"\nspeed_table_s = [0.0, 0.1, 0.05]\n"
                                     "speed_table_rpm = [100.0, 200.0, 300.0]"))
    out = tmp_path / "ds"
    assert main(["dataset", str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "speed_table_s" in err
    assert not out.exists()
