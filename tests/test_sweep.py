"""Parameter sweeps: spec parsing, the store, resumption after SIGKILL, failures, Dask = process pool."""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from thermobearing.sweep import run as sw
from thermobearing.cli import main
from thermobearing.errors import DivergenceError, InputError
from thermobearing.model.params import preset, with_overrides
from thermobearing.sweep.store import Store

from procs import sigkill_after_indexed

#: Short runs: 0.05 s simulated (125 output samples, 20 Hz bins) take about 0.1 s each.
BASE = {"duration_s": 0.05, "settle_time_s": 0.02}
SPEC = """
[base]
preset = "paper2021"
duration_s = 0.05
settle_time_s = 0.02
[grid]
temperature_K = [100, 300, 600]
defect = ["inner", "outer"]
"""


def base_params(**kw):
    return with_overrides(preset("paper2021"), {**BASE, **kw})


def write(tmp_path, text, name="spec.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def assert_complete(store, n):
    """Every point finished once, every ok point's file opens, no temporaries left."""
    st = Store(store)
    recs = st.read_index()
    man = st.manifest()
    assert len(man["points"]) == n
    assert {p["id"] for p in man["points"]} == set(recs)
    lines = (Path(store) / "index.jsonl").read_text().splitlines()
    assert len(lines) == len(recs)  # no duplicates, no torn lines
    for pid, rec in recs.items():
        if rec["status"] == "ok":
            with xr.open_dataset(st.point_path(pid), engine="h5netcdf") as ds:
                assert ds["vz_inner"].size > 0
    assert not list(Path(store).rglob(".*.part*"))


# ------------------------------------------------------------------------------------ spec
def test_grid_spec_is_the_full_product_in_order():
    spec = sw.loads_spec(SPEC)
    assert spec.kind == "grid" and len(spec.points) == 6
    assert spec.points[0] == {"temperature_K": 100, "defect": "inner"}
    assert spec.points[1] == {"temperature_K": 100, "defect": "outer"}
    assert spec.base.numerics.duration_s == 0.05


def test_random_spec_is_a_seeded_latin_hypercube():
    text = """
[base]
duration_s = 0.05
settle_time_s = 0.02
[random]
samples = 10
seed = 7
temperature_K = [100, 600]
load_N = {range = [50, 500], scale = "log"}
noise_seed = [0, 9]
defect = ["inner", "outer"]
spin_mode = {values = ["dynamic"]}
"""
    a, b = sw.loads_spec(text), sw.loads_spec(text)
    assert a.points == b.points and len(a.points) == 10
    t = np.array([p["temperature_K"] for p in a.points])
    assert t.min() >= 100 and t.max() <= 600
    # Latin hypercube: one sample in each of the 10 strata of every continuous axis
    assert sorted(((t - 100) / 500 * 10).astype(int)) == list(range(10))
    assert all(50 <= p["load_N"] <= 500 for p in a.points)
    assert all(isinstance(p["noise_seed"], int) and 0 <= p["noise_seed"] <= 9 for p in a.points)
    assert {p["defect"] for p in a.points} == {"inner", "outer"}
    c = sw.loads_spec(text.replace("seed = 7", "seed = 8"))
    assert c.points != a.points


@pytest.mark.parametrize("text, match", [
    ("[grid]\ntemprature_K = [1, 2]", "unknown parameter 'temprature_K'"),
    ("[grid]\ntemperature_K = []", "empty"),
    ("[grid]\ntemperature_K = 300", "give a list"),
    ("[grid]\ntemperature_K = [300, 300.0]", "repeated"),
    ("[grid]\ntemperature_K = [300]\n[random]\nsamples = 2\nseed = 1", "exactly one"),
    ("[base]\nduration_s = 0.1\n", "exactly one"),
    ("[grids]\ntemperature_K = [300]", "unknown table"),
    ("[grid]\ntemperature_K = [300]\noperating.temperature_K = [400]", "same parameter"),
    ("[base]\nduration_s = -1\n[grid]\ntemperature_K = [300]", r"\[base\] numerics.duration_s"),
    ("[base]\npreset = \"nope\"\n[grid]\ntemperature_K = [300]", "preset"),
    ("[random]\nsamples = 0\nseed = 1\ntemperature_K = [1, 2]", "samples"),
    ("[random]\nsamples = 3\ntemperature_K = [1, 2]", "seed"),
    ("[random]\nsamples = 3\nseed = 1\ntemperature_K = [600, 100]", "low must be < high"),
    ("[random]\nsamples = 3\nseed = 1\nload_N = {range = [0, 10], scale = \"log\"}", "low must be > 0"),
    ("[random]\nsamples = 3\nseed = 1\ntemperature_K = {range = [1, 2], step = 1}", "not allowed"),
    ("[random]\nsamples = 3\nseed = 1", "no axes"),
    ("[grid\n", "not valid TOML"),
])
def test_spec_errors_are_one_line_input_errors(text, match):
    with pytest.raises(InputError, match=match) as exc:
        sw.loads_spec(text)
    assert "\n" not in str(exc.value)


def test_point_id_is_stable_and_canonical():
    p300 = sw.point_id(base_params(temperature_K=300))
    assert sw.point_id(base_params(temperature_K=300.0)) == p300
    assert sw.point_id(with_overrides(preset(), {**BASE, "operating.temperature_K": 300})) == p300
    assert sw.point_id(base_params(temperature_K=301)) != p300
    assert len(p300) == 16 and int(p300, 16) >= 0


# ----------------------------------------------------------------------------- run in-process
def test_failing_points_are_recorded_and_the_rest_complete(tmp_path, monkeypatch):
    import thermobearing.model.simulate as simmod

    real = simmod.simulate

    def flaky(p, progress=None, **kw):
        if p.operating.temperature_K == 500:
            raise DivergenceError("integration diverged at t = 0.01 s (test)")
        return real(p, progress, **kw)

    monkeypatch.setattr(simmod, "simulate", flaky)
    points = [{"temperature_K": 300, "defect": "inner"},
              {"temperature_K": 500, "defect": "inner"},            # diverges
              {"temperature_K": 300, "time_step_s": 2e-5},         # violates the stability limit
              {"temperature_K": -3},                               # invalid value
              {"temperature_K": 600, "defect": "outer", "keep_record": True, "duration_s": 0.1}]
    store = tmp_path / "s"
    res = sw.run_sweep(points, base_params(), store, workers=0, progress=False)
    assert (res.done, res.failed, res.skipped) == (2, 3, 0)
    df = res.features
    assert list(df["status"]) == ["ok", "failed", "failed", "failed", "ok"]
    assert "DivergenceError" in df["error"][1]
    assert "stability limit" in df["error"][2] and "ParameterError" in df["error"][2]
    assert "temperature_K" in df["error"][3]
    for col in ("temperature_K", "defect", "time_step_s", "keep_record", "defect_frequency_Hz",
                "amp_1x_mm_s", "amp_defect_mm_s", "mean_omega_o_rpm", "rms_acceleration_m_s2",
                "kurtosis_acceleration", "point_id"):
        assert col in df.columns
    # The inner-defect line of a short run: a spectral bin inside the defect band around BPFI.
    f0, bin0 = df["defect_frequency_Hz"][0], df["bin_Hz"][0]
    assert abs(f0 / bin0 - round(f0 / bin0)) < 1e-9 and 0.98 * 197.9 - bin0 <= f0 <= 1.06 * 197.9 + bin0
    assert np.isfinite(df["envelope_defect_frequency_Hz"][4])
    csv = (store / "features.csv").read_text()
    assert csv.count("\n") == 6 and "DivergenceError" in csv
    ds = res.dataset({"temperature_K": 600, "defect": "outer", "keep_record": True, "duration_s": 0.1})
    assert "vz_outer_record" in ds and ds.attrs["param.defect.location"] == "outer"
    assert res.dataset(0).attrs["param.operating.temperature_K"] == 300
    assert res.dataset({"temperature_K": 600.0}).attrs["param.defect.location"] == "outer"  # a subset
    with pytest.raises(InputError, match="2 points"):
        res.dataset({"defect": "inner"})
    with pytest.raises(InputError, match="failed"):
        res.dataset(1)
    assert_complete(store, 5)
    # a second call skips everything, including the failures (deterministic), unless asked
    again = sw.run_sweep(points, base_params(), store, workers=0, progress=False)
    assert (again.done, again.failed, again.skipped) == (0, 0, 5)
    retry = sw.run_sweep(points, base_params(), store, workers=0, progress=False, retry_failed=True)
    assert (retry.done, retry.failed, retry.skipped) == (0, 3, 2)
    assert_complete(store, 5)


def test_unknown_key_and_changed_points_are_refused(tmp_path):
    with pytest.raises(InputError, match="unknown parameter 'tempK'"):
        sw.run_sweep([{"tempK": 3}], base_params(), tmp_path / "a", workers=0, progress=False)
    store = tmp_path / "b"
    sw.run_sweep([{"temperature_K": 300}], base_params(), store, workers=0, progress=False)
    with pytest.raises(InputError, match="holds another sweep"):
        sw.run_sweep([{"temperature_K": 400}], base_params(), store, workers=0, progress=False)
    with pytest.raises(InputError, match="holds another sweep"):  # a base change alters every point
        sw.run_sweep([{"temperature_K": 300}], base_params(load_N=50), store, workers=0, progress=False)
    (tmp_path / "f").write_text("x")
    with pytest.raises(InputError, match="is a file"):
        sw.run_sweep([{"temperature_K": 300}], base_params(), tmp_path / "f", workers=0, progress=False)
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "x.txt").write_text("x")
    with pytest.raises(InputError, match="not a sweep store"):
        sw.run_sweep([{"temperature_K": 300}], base_params(), tmp_path / "c", workers=0, progress=False)


def test_open_sweep_grid_and_random(tmp_path):
    spec = sw.loads_spec(SPEC.replace("[100, 300, 600]", "[300, 600]").replace(
        '["inner", "outer"]', '["inner", "outer", "none"]'))
    res = sw.run_spec(spec, tmp_path / "g", workers=0, progress=False)
    assert res.done == 6
    ds = sw.open_sweep(tmp_path / "g")
    assert dict(ds.sizes)["temperature_K"] == 2 and dict(ds.sizes)["defect"] == 3
    one = ds.sel(temperature_K=300, defect="inner")
    ref = sw.open_point(tmp_path / "g", {"temperature_K": 300, "defect": "inner"})
    np.testing.assert_array_equal(one["vz_inner"].values, ref["vz_inner"].values)
    assert one["amp_defect_mm_s"].item() == res.features["amp_defect_mm_s"][0]
    assert math.isnan(ds["defect_frequency_Hz"].sel(temperature_K=600, defect="none").item())
    assert ds["vz_inner"].attrs["units"] == "m/s"
    rspec = sw.loads_spec("[base]\nduration_s = 0.05\nsettle_time_s = 0.02\n"
                          "[random]\nsamples = 3\nseed = 2\ntemperature_K = [200, 400]\n")
    sw.run_spec(rspec, tmp_path / "r", workers=0, progress=False)
    rds = sw.open_sweep(tmp_path / "r")
    assert rds.sizes["point"] == 3
    np.testing.assert_array_equal(rds["temperature_K"].values, [p["temperature_K"] for p in rspec.points])


def test_a_damaged_store_is_repaired_on_resume(tmp_path):
    spec = sw.loads_spec(SPEC)
    store = tmp_path / "s"
    sw.run_spec(spec, store, workers=0, progress=False)
    st = Store(store)
    ids = [p["id"] for p in st.manifest()["points"]]
    lines = (store / "index.jsonl").read_text().splitlines(keepends=True)
    # as if killed: the last point's index line torn, another point's file half-written
    (store / "index.jsonl").write_text("".join(lines[:-2]) + lines[-2][:25])
    (st.points_dir / f".{ids[0]}.nc.abc.part.nc").write_bytes(b"\x89HDF garbage")
    # an ok point whose file was lost is run again: one whose index line survived (the index is in
    # completion order, which batches change, so it is read from the index, not the manifest)
    kept = [json.loads(line)["id"] for line in lines[:-2]]
    st.point_path(kept[0]).unlink()
    res = sw.run_spec(spec, store, workers=0, progress=False)
    assert (res.done, res.failed, res.skipped) == (3, 0, 3)
    assert_complete(store, 6)


# ----------------------------------------------------------------------- executors, kill/resume
def _arrays(store):
    st = Store(store)
    out = {}
    for p in st.manifest()["points"]:
        with xr.open_dataset(st.point_path(p["id"]), engine="h5netcdf") as ds:
            out[p["id"]] = {k: v.values.copy() for k, v in ds.variables.items()}
    return out


def test_dask_local_cluster_equals_process_pool(tmp_path):
    distributed = pytest.importorskip("distributed", reason="the Dask extra: pip install 'thermobearing[dask]'")

    spec = sw.loads_spec(SPEC.replace("[100, 300, 600]", "[100, 600]"))
    pool = sw.run_spec(spec, tmp_path / "pool", workers=2, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=50) as cluster, distributed.Client(cluster) as client:
        dask = sw.run_spec(spec, tmp_path / "dask", client=client, progress=False)
    a, b = _arrays(tmp_path / "pool"), _arrays(tmp_path / "dask")
    assert pool.done == dask.done == 4
    assert a.keys() == b.keys()
    for pid in a:
        for name in a[pid]:
            assert np.array_equal(a[pid][name], b[pid][name]), (pid, name)  # bit-identical
    assert pool.features.drop(columns=["wall_s"]).equals(dask.features.drop(columns=["wall_s"]))


def test_sigkill_half_way_then_resume(tmp_path):
    n = 10
    spec = write(tmp_path, SPEC.replace("duration_s = 0.05", "duration_s = 0.12").replace(
        "[100, 300, 600]", "[100, 200, 300, 450, 600]"))
    store = tmp_path / "store"
    cmd = [sys.executable, "-m", "thermobearing", "sweep", str(spec), "--out", str(store), "--workers", "1",
           "--quiet"]
    sigkill_after_indexed(cmd, store / "index.jsonl", lines=3, timeout_s=60)
    finished = Store(store).read_index()
    assert 3 <= len(finished) < n
    assert all(r["status"] == "ok" for r in finished.values())
    rc = main(cmd[3:-1])  # the same command again (minus --quiet)
    assert rc == 0
    assert_complete(store, n)
    df = sw.read_features(store)
    assert (df["status"] == "ok").all() and len(df) == n
    # everything finished before the kill was kept, not recomputed
    recs = Store(store).read_index()
    for pid, rec in finished.items():
        assert recs[pid]["finished"] == rec["finished"]


def test_cli_exit_codes_and_messages(tmp_path, capsys):
    bad = write(tmp_path, "[grid]\nfoo = [1]\n", "bad.toml")
    assert main(["sweep", str(bad), "--out", str(tmp_path / "x")]) == 2
    assert "unknown parameter 'foo'" in capsys.readouterr().err
    assert main(["sweep", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "x")]) == 2
    spec = write(tmp_path, "[base]\nduration_s = 0.05\nsettle_time_s = 0.02\n"
                           "[grid]\ntime_step_s = [5e-6, 2e-5]\n")
    assert main(["sweep", str(spec), "--out", str(tmp_path / "s"), "--workers", "0"]) == 1
    out = capsys.readouterr().out
    assert "2 points: 1 done, 1 failed, 0 skipped" in out and "points/s" in out and "stability limit" in out
    assert main(["sweep", str(spec), "--out", str(tmp_path / "s"), "--workers", "0", "--quiet"]) == 1
    assert capsys.readouterr().out == ""
    assert main(["sweep", str(spec), "--out", str(tmp_path / "s"), "--workers", "-1"]) == 2
    rec = [json.loads(x) for x in (tmp_path / "s" / "index.jsonl").read_text().splitlines()]
    assert sorted(r["status"] for r in rec) == ["failed", "ok"]


def test_a_run_too_short_for_its_features_is_kept(tmp_path):
    """50 samples give 50 Hz bins, none in the outer defect band: the run is kept, features noted."""
    res = sw.run_sweep([{"defect": "outer"}], with_overrides(preset(), {"duration_s": 0.02, "settle_time_s": 0.0}),
                       tmp_path / "s", workers=0, progress=False)
    assert res.done == 1 and res.features["status"][0] == "ok"
    assert "no spectral bin" in res.features["features_error"][0]
    assert res.dataset(0).sizes["time"] == 50


def test_dask_missing_is_a_one_line_message(tmp_path, monkeypatch, capsys):
    """Dask is an extra: without it, --dask-local says what to install (one line, exit 2)."""
    import sys

    spec = tmp_path / "s.toml"
    spec.write_text(SPEC)
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o.sweep"), "--dask-local", "1", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'thermobearing[dask]'" in err


def test_progress_bar_names_its_phase(tmp_path, capsys):
    sw.run_sweep([{"temperature_K": 300.0}], base_params(), tmp_path / "p", workers=0, progress=True,
                 label="phase 1/2: warm-up")
    assert "phase 1/2: warm-up" in capsys.readouterr().err


def test_records_carry_their_source_and_other_code_is_rerun_on_request(tmp_path):
    """Each record says which code made it (source_hash); rerun_other_source runs again the points of
    other code (here: records edited to another hash, and one with none), and only those."""
    from thermobearing._version import source_hash

    points = [{"temperature_K": 300}, {"temperature_K": 600}]
    store = tmp_path / "s"
    sw.run_sweep(points, base_params(), store, workers=0, progress=False)
    st = Store(store)
    recs = st.read_index()
    assert {r["source_hash"] for r in recs.values()} == {source_hash()}
    first, second = list(recs)
    recs[first]["source_hash"] = "0" * 16
    del recs[second]["source_hash"]  # a store written before records carried it
    st.rewrite_index(recs)
    again = sw.run_sweep(points, base_params(), store, workers=0, progress=False)
    assert (again.done, again.skipped) == (0, 2)  # resumes across code changes by default
    fresh = sw.run_sweep(points, base_params(), store, workers=0, progress=False, rerun_other_source=True)
    assert (fresh.done, fresh.skipped) == (2, 0)
    assert {r["source_hash"] for r in Store(store).read_index().values()} == {source_hash()}
    assert_complete(store, 2)
    done = sw.run_sweep(points, base_params(), store, workers=0, progress=False, rerun_other_source=True)
    assert (done.done, done.skipped) == (0, 2)
