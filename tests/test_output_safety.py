"""Output safety: never overwrite without --overwrite, never leave a half-written file.

``simulate --out/--plot`` and ``diagnose --plot``: an existing file is left byte-identical unless
``--overwrite``; a crash (exception, disk full, Ctrl-C) while writing leaves the old file intact and
no temporary file behind.
"""
from __future__ import annotations

import contextlib
import errno
import io
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import xarray as xr

import fuzzstats
from datafiles import DATA
from thermobearing.cli import main

TINY = ["--duration-s", "0.02", "--set", "settle_time_s=0", "--set", "record_rate_Hz=50000",
        "--output-rate-Hz", "2500", "--quiet"]
OLD = b"precious old results\n" * 100


def run(argv):
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        rc = main(argv)
    return rc, err.getvalue()


def leftovers(folder: Path) -> list[Path]:
    return [p for p in folder.iterdir() if ".part" in p.name]


def one_line_error(err: str) -> bool:
    return err.startswith("error: ") and "\n" not in err.strip()


@pytest.fixture
def old(tmp_path):
    path = tmp_path / "existing.nc"
    path.write_bytes(OLD)
    return path


def test_simulate_refuses_existing_out(old, tmp_path):
    with fuzzstats.case("safety.no_overwrite") as c:
        rc, err = run(["simulate", "--out", str(old), *TINY])
        assert rc == 2 and one_line_error(err) and "--overwrite" in err, err
        assert old.read_bytes() == OLD and not leftovers(tmp_path)
        c.reject()


def test_simulate_refuses_existing_plot_before_running(old, tmp_path):
    png = tmp_path / "old.png"
    png.write_bytes(OLD)
    out = tmp_path / "new.nc"
    rc, err = run(["simulate", "--out", str(out), "--plot", str(png), *TINY])
    assert rc == 2 and one_line_error(err) and "old.png" in err
    assert png.read_bytes() == OLD and not out.exists() and not leftovers(tmp_path)


@pytest.mark.parametrize("where", ["no_such_folder/x.nc", "."])
def test_simulate_bad_out_path(tmp_path, where):
    rc, err = run(["simulate", "--out", str(tmp_path / where), *TINY])
    assert rc == 2 and one_line_error(err), err


def test_simulate_overwrite_replaces(old, tmp_path):
    png = tmp_path / "old.png"
    png.write_bytes(OLD)
    rc, err = run(["simulate", "--out", str(old), "--plot", str(png), "--overwrite", *TINY])
    assert rc == 0, err
    with xr.open_dataset(old, engine="h5netcdf") as ds:
        assert np.all(np.isfinite(ds["pedestal_acceleration"].values))
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not leftovers(tmp_path)


def _half_writer(exc):
    """A Dataset.to_netcdf that writes half a file to its path, then raises ``exc``."""
    def to_netcdf(self, path=None, *a, **kw):
        Path(path).write_bytes(b"\x89HDF\r\n\x1a\n" + b"\x00" * 1000)
        raise exc
    return to_netcdf


@pytest.mark.parametrize("exc, expect_rc", [(RuntimeError("crash in the writer"), None),
                                            (OSError(errno.ENOSPC, "No space left on device"), 2),
                                            (KeyboardInterrupt(), 130)])
def test_crash_while_writing_netcdf_keeps_old_file(monkeypatch, old, tmp_path, exc, expect_rc):
    monkeypatch.setattr(xr.Dataset, "to_netcdf", _half_writer(exc))
    with fuzzstats.case("safety.crash_netcdf") as c:
        if expect_rc is None:
            with pytest.raises(RuntimeError, match="crash in the writer"):
                main(["simulate", "--out", str(old), "--overwrite", *TINY])
        else:
            rc, err = run(["simulate", "--out", str(old), "--overwrite", *TINY])
            assert rc == expect_rc, err
            if rc == 2:
                assert one_line_error(err) and "existing.nc" in err, err
        assert old.read_bytes() == OLD, "old file damaged"
        assert not leftovers(tmp_path), leftovers(tmp_path)
        c.reject()


def test_crash_while_writing_new_netcdf_leaves_nothing(monkeypatch, tmp_path):
    monkeypatch.setattr(xr.Dataset, "to_netcdf", _half_writer(RuntimeError("boom")))
    out = tmp_path / "new.nc"
    with pytest.raises(RuntimeError):
        main(["simulate", "--out", str(out), *TINY])
    assert not out.exists() and not leftovers(tmp_path)


def test_crash_while_writing_plot_keeps_old_png(monkeypatch, tmp_path):
    import matplotlib.figure

    def savefig(self, fname, *a, **kw):
        Path(fname).write_bytes(b"\x89PNG half")
        raise RuntimeError("crash in savefig")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    png, out = tmp_path / "old.png", tmp_path / "run.nc"
    png.write_bytes(OLD)
    with pytest.raises(RuntimeError, match="savefig"):
        main(["simulate", "--out", str(out), "--plot", str(png), "--overwrite", *TINY])
    assert png.read_bytes() == OLD and not leftovers(tmp_path)


# ------------------------------------------------------------------------------ diagnose --plot
@pytest.fixture
def recording(tmp_path):
    rng = np.random.default_rng(0)
    n, fs = 24000, 12000.0
    t = np.arange(n) / fs
    x = rng.normal(size=n) * 0.1 + np.sin(2 * np.pi * 3000 * t) * (np.sin(2 * np.pi * 162 * t) > 0.99)
    path = tmp_path / "105.mat"
    scipy.io.savemat(path, {"X105_DE_time": x[:, None], "X105RPM": np.array([[1797]])})
    return path


def test_diagnose_plot_refuses_existing(recording, tmp_path):
    png = tmp_path / "d.png"
    png.write_bytes(OLD)
    rc, err = run(["diagnose", str(recording), "--bearing", "6205-2RS", "--plot", str(png)])
    assert rc == 2 and one_line_error(err) and "--overwrite" in err, err
    assert png.read_bytes() == OLD


def test_diagnose_plot_overwrite_and_crash(monkeypatch, recording, tmp_path):
    png = tmp_path / "d.png"
    png.write_bytes(OLD)
    rc, err = run(["diagnose", str(recording), "--bearing", "6205-2RS", "--plot", str(png), "--overwrite"])
    assert rc == 0, err
    new = png.read_bytes()
    assert new[:4] == b"\x89PNG" and new != OLD and not leftovers(tmp_path)

    import matplotlib.figure

    def savefig(self, fname, *a, **kw):
        Path(fname).write_bytes(b"\x89PNG half")
        raise RuntimeError("crash in savefig")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    with pytest.raises(RuntimeError, match="savefig"):
        main(["diagnose", str(recording), "--bearing", "6205-2RS", "--plot", str(png), "--overwrite"])
    assert png.read_bytes() == new and not leftovers(tmp_path)


def test_diagnose_plot_never_replaces_a_pipe_a_dangling_link_or_a_bad_format(recording, tmp_path):
    import os
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    dangling = tmp_path / "link.png"
    dangling.symlink_to(tmp_path / "nowhere.png")
    cases = [(["--plot", str(fifo), "--overwrite"], "not a regular file"),
             (["--plot", str(dangling)], "already exists"),
             (["--plot", str(tmp_path / "d.xyz")], "format 'xyz' is not allowed"),
             (["--plot", ""], "give a file name")]
    for extra, message in cases:
        rc, err = run(["diagnose", str(recording), "--bearing", "6205-2RS"] + extra)
        assert rc == 2 and one_line_error(err) and message in err, (extra, err)
    assert fifo.is_fifo() and dangling.is_symlink() and not (tmp_path / "d.xyz").exists()


def test_command_line_mistakes_are_one_line_errors(recording):
    for argv in (["diagnose", str(recording), "--fs-Hz", "abc"], ["diagnose"], ["diagnose", str(recording), "--nope"],
                 ["frequencies"], ["frequencies", "--speed-rpm", "5e-324"], [],
                 ["diagnose", str(recording), "--outer-rpm", "1796.9999"],
                 ["diagnose", str(recording), "--outer-rpm", "5", "--temperature-K", "300"]):
        rc, err = run(argv)
        assert rc == 2 and one_line_error(err), (argv, err)
    # a negative number in exponent form is a value, not an unknown option
    rc, err = run(["diagnose", str(recording), "--bearing", "6205-2RS", "--outer-rpm", "-1e1"])
    assert rc == 0, err


@pytest.mark.data
def test_diagnosis_does_not_depend_on_the_unit_scale():
    """Every threshold is a ratio: 1e-160 g (a WAV read with a tiny sensitivity) is diagnosed as 1 g."""
    from thermobearing.model.catalogue import get_bearing
    from thermobearing.diagnosis.verdict import diagnose
    from thermobearing.io.readers import read_signal
    sig = read_signal(DATA / "cwru" / "105.mat")
    b = get_bearing("6205-2RS")
    ref = diagnose(sig.samples, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm)
    for scale in (1e-160, 1e-300, 1e50):
        d = diagnose(sig.samples * scale, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm)
        assert (d.verdict, round(d.scores["inner"], 6)) == (ref.verdict, round(ref.scores["inner"], 6)), scale


@pytest.mark.data
def test_review_edge_cases_are_answers_or_one_line_errors(recording, tmp_path):
    """Edge cases from a black-box review: each is a result (exit 0) or one error line (exit 2)."""
    noise = tmp_path / "noise.csv"
    np.savetxt(noise, np.random.default_rng(1).standard_normal(2 ** 17))
    exact = tmp_path / "exact.toml"  # BPFO exactly 3 x shaft: 8 balls, d/D = 1/4
    exact.write_text("[bearing]\nn_balls = 8\nball_diameter_m = 0.01\npitch_diameter_m = 0.04\n"
                     "outer_diameter_m = 0.06\nouter_ring_bore_m = 0.05\n")
    short = tmp_path / "short.csv"
    np.savetxt(short, np.random.default_rng(0).standard_normal(2048))
    big = tmp_path / "big.csv"
    np.savetxt(big, np.random.default_rng(2).standard_normal(30000))
    (tmp_path / "big.csv.json").write_text('{"fs_Hz": 12000, "speed_rpm": 1797, "bearing": 1' + "0" * 400 + "}")
    mfpt = DATA / "mfpt" / "OuterRaceFault_vload_1.mat"
    cases = [(["diagnose", str(noise), "--fs-Hz", "20000", "--speed-rpm", "1800", "--bearing", str(exact)], 0),
             (["diagnose", str(short), "--fs-Hz", "20000", "--speed-rpm", "10", "--resolution-Hz", "50"], 2),
             (["diagnose", str(recording), "--bearing", "6205-2RS", "--plot", str(tmp_path / "x.pgf")], 2),
             (["diagnose", str(recording), "--bearing", "6205-2RS", "--set", "floor_width_Hz_per_shaft=3.6"], 0),
             (["diagnose", str(mfpt), "--temperature-K", "300"], 0),
             (["diagnose", str(big)], 2),
             (["simulate", "--out", str(tmp_path / "s.nc"), "--plot", ""] + TINY, 2)]
    for argv, expect in cases:
        rc, err = run(argv)
        assert rc == expect and (expect == 0 or one_line_error(err)), (argv[:3], rc, err)
    assert not (tmp_path / "x.pgf").exists() and not (tmp_path / "s.nc").exists()
