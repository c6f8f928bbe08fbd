"""Hostile and large inputs: nothing hangs, memory is bounded before anything is loaded,
nothing is overwritten, files are read right or refused, and every refusal is one line, exit 2.

Two tests read the project's three adversarial regression inputs (a corrupted HDF5/NetCDF file that
once hung the reader, and 16- and 24-bit PCM WAVs of the same counts), which are kept outside the
repository and which ``thermobearing data fetch`` does not provide: from ``THERMOBEARING_RELIABILITY``
or ``shared/reliability`` beside the checkout. Without them those tests skip, saying so; with
THERMOBEARING_REQUIRE_DATA=1 (the CI, which has them) they fail. The WAV pair is also generated
here, byte for byte in the same format, so that case is tested everywhere.
"""
from __future__ import annotations

import contextlib
import io
import json
import os
import struct
import threading
import time
import zlib
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import scipy.io.wavfile

import fuzzstats
from thermobearing.cli import main
from thermobearing.errors import InputError
from thermobearing.io.readers import read_signal

ROOT = Path(__file__).resolve().parents[1]
# ../shared/reliability beside the checkout, or the folder THERMOBEARING_RELIABILITY names (.ci/run
# sets it beside the data it found, for a clone in a temporary folder)
RELIABILITY = Path(os.environ.get("THERMOBEARING_RELIABILITY") or ROOT / ".." / "shared" / "reliability")
TINY = ["--duration-s", "0.02", "--set", "settle_time_s=0", "--set", "record_rate_Hz=50000",
        "--output-rate-Hz", "2500", "--quiet"]
LONG = "a" * 300  # a path component over the 255-byte name limit


#: What the regression inputs are, for the skip (or, in the CI, failure) message.
RELIABILITY_FILES = ("the project's adversarial regression inputs (netcdf_attrs_hang.nc, a corrupted HDF5 file; "
                     "pcm16.wav and pcm24_same_counts.wav, 16- and 24-bit PCM WAVs of the same counts), kept "
                     "outside the repository and not provided by `thermobearing data fetch`")


def reliability_message(path: Path) -> str:
    return (f"regression input {path.name} missing (looked in {path.parent}): one of {RELIABILITY_FILES}; "
            "set THERMOBEARING_RELIABILITY=DIR to a folder holding them to run this test "
            "(THERMOBEARING_REQUIRE_DATA=1 requires them)")


def reliability_file(name: str) -> Path:
    path = RELIABILITY / name
    if not path.is_file():
        msg = reliability_message(path)
        if os.environ.get("THERMOBEARING_REQUIRE_DATA") == "1":
            pytest.fail(msg)
        pytest.skip(msg)
    return path


def run(argv):
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        rc = main([str(a) for a in argv])
    return rc, out.getvalue(), err.getvalue()


def refused(argv, target: str, *needles: str) -> str:
    """The command exits 2 with one ``error:`` line holding every needle."""
    with fuzzstats.case(target) as c:
        rc, out, err = run(argv)
        assert rc == 2, (argv, rc, out, err)
        assert err.startswith("error: ") and "\n" not in err.strip(), repr(err)
        for n in needles:
            assert n in err, (n, err)
        c.reject()
    return err


def read_refused(path, *needles, **kw) -> str:
    with fuzzstats.case("hostile.read_signal") as c:
        with pytest.raises(InputError) as exc:
            read_signal(path, **kw)
        msg = str(exc.value)
        assert msg and "\n" not in msg, msg
        for n in needles:
            assert n in msg, (n, msg)
        c.reject()
    return msg


@contextlib.contextmanager
def unblocker(fifo: Path, after_s: float = 5.0):
    """If the code under test blocks opening ``fifo`` for reading, open its write end after
    ``after_s`` so the test fails on time instead of hanging; yields a list, True if that happened."""
    fired = [False]
    done = threading.Event()

    def rescue():
        if not done.wait(after_s):
            fired[0] = True
            with contextlib.suppress(OSError):
                fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
                os.close(fd)
    t = threading.Thread(target=rescue, daemon=True)
    t.start()
    try:
        yield fired
    finally:
        done.set()
        t.join()


# ------------------------------------------------------------------------------------ 1. hangs
def test_netcdf_whose_attributes_loop_the_hdf5_library_is_refused_in_bounded_time(monkeypatch):
    import thermobearing.io.netcdf as nc
    path = reliability_file("netcdf_attrs_hang.nc")
    monkeypatch.setattr(nc, "NETCDF_TIMEOUT_S", 3.0)
    t0 = time.monotonic()
    read_refused(path, "did not finish")
    assert time.monotonic() - t0 < 30
    refused(["diagnose", path, "--speed-rpm", "1800"], "hostile.cli", "corrupt NetCDF")


def test_a_valid_netcdf_still_reads_through_the_bounded_reader(tmp_path):
    import xarray as xr
    n = 3000
    ds = xr.Dataset({"pedestal_acceleration": ("time", np.sin(np.arange(n) / 3.0), {"units": "m/s^2"})},
                    coords={"time": ("time", np.arange(n) * 0.5, {"units": "ms"})},
                    attrs={"operating.speed_rpm": 1200.0})
    ds.to_netcdf(tmp_path / "ok.nc", engine="h5netcdf")
    s = read_signal(tmp_path / "ok.nc")
    assert s.fs_Hz == 2000 and s.speed_rpm == 1200


@pytest.mark.parametrize("where", ["config", "bearing", "spec", "sidecar_bearing", "sidecar"])
def test_fifos_are_refused_without_blocking(tmp_path, where):
    fifo = tmp_path / ("x.toml" if where != "sidecar" else "rec.csv.json")
    os.mkfifo(fifo)
    rec = tmp_path / "rec.csv"
    np.savetxt(rec, np.random.default_rng(0).standard_normal(5000))
    if where == "sidecar_bearing":
        (tmp_path / "rec.csv.json").write_text(json.dumps({"fs_Hz": 12000, "speed_rpm": 1800, "bearing": "x.toml"}))
    argv = {"config": ["simulate", "--config", fifo, "--out", tmp_path / "o.nc", *TINY],
            "bearing": ["frequencies", "--bearing", fifo, "--speed-rpm", "1800"],
            "spec": ["sweep", fifo, "--out", tmp_path / "store"],
            "sidecar_bearing": ["diagnose", rec],
            "sidecar": ["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1800"]}[where]
    t0 = time.monotonic()
    with unblocker(fifo) as fired:
        refused(argv, "hostile.fifo", "not a regular file")
    assert not fired[0], "the command blocked on the FIFO"
    assert time.monotonic() - t0 < 5


# ----------------------------------------------------------------------------------- 2. memory
def test_devices_and_oversized_text_inputs_are_refused_before_reading(tmp_path, monkeypatch):
    import thermobearing.io.inputs as inputs
    zero = tmp_path / "zero.toml"
    zero.symlink_to("/dev/null")  # a device: /dev/zero would grow to the memory limit
    refused(["simulate", "--config", zero, "--out", tmp_path / "o.nc", *TINY], "hostile.toml", "not a regular file")
    refused(["frequencies", "--bearing", zero, "--speed-rpm", "1800"], "hostile.toml", "not a regular file")
    refused(["sweep", zero, "--out", tmp_path / "s"], "hostile.toml", "not a regular file")
    big = tmp_path / "big.toml"
    big.write_text("# padding\n" * 2000)
    monkeypatch.setattr(inputs, "MAX_TEXT_BYTES", 1000)
    refused(["simulate", "--config", big, "--out", tmp_path / "o.nc", *TINY], "hostile.toml", "at most 1000")


def _mat_header() -> bytes:
    return b"MATLAB 5.0 MAT-file, hostile".ljust(116, b" ") + b"\x00" * 8 + struct.pack("<H", 0x0100) + b"IM"


def test_zlib_bomb_mat_is_refused_on_its_declared_size(tmp_path):
    # An miCOMPRESSED element whose inner miMATRIX declares 1.6 GB (2e8 doubles): refused after
    # decompressing its 8-byte tag, before scipy allocates anything.
    inner = struct.pack("<II", 14, 1_600_000_064) + b"\x00" * 64
    blob = zlib.compress(inner)
    path = tmp_path / "bomb.mat"
    path.write_bytes(_mat_header() + struct.pack("<II", 15, len(blob)) + blob)
    read_refused(path, "declares 1600000064 bytes")


def test_arrays_declaring_more_samples_than_allowed_are_refused(tmp_path, monkeypatch):
    import thermobearing.io.mat as mat
    import thermobearing.io.readers as readers
    scipy.io.savemat(tmp_path / "v.mat", {"v": np.arange(5000.0), "fs": 1000.0}, do_compression=True)
    monkeypatch.setattr(mat, "MAX_ELEMENTS", 4000)
    read_refused(tmp_path / "v.mat", "5000 elements", "at most 4000")
    scipy.io.wavfile.write(tmp_path / "w.wav", 8000, np.zeros(5000, np.int16) + 3)
    monkeypatch.setattr(readers, "MAX_SAMPLES", 4000)
    read_refused(tmp_path / "w.wav", "5000 samples", "at most 4000")


def test_simulate_refuses_a_run_beyond_its_memory_limit_before_it_starts(tmp_path):
    refused(["simulate", "--duration-s", "1e4", "--out", tmp_path / "o.nc"], "hostile.memory", "GB of memory",
            "--duration-s")
    assert not (tmp_path / "o.nc").exists()


@pytest.mark.parametrize("spec, needle", [
    ("[grid]\n" + "\n".join(f"{k} = {list(range(40))}" for k in
                            ("temperature_K", "speed_rpm", "load_N", "noise_seed", "snr_dB", "duration_s",
                             "time_step_s", "output_rate_Hz")), "6.554e+12 points"),
    ("[random]\nsamples = 1000000000000\nseed = 1\ntemperature_K = [100, 600]", "from 1 to 100000"),
    ("[random]\nsamples = 1e8\nseed = 1\ntemperature_K = [100, 600]", "whole number"),
    ("grid = [1, 2]", "must be a table"),
    ('[base]\nbearing.name = "a\\u0000b"\n[grid]\ntemperature_K = [300]', "U+0000"),
])
def test_sweep_specs_are_counted_before_expansion(tmp_path, spec, needle):
    path = tmp_path / "spec.toml"
    path.write_text(spec)
    t0 = time.monotonic()
    refused(["sweep", path, "--out", tmp_path / "store"], "hostile.sweep_spec", needle)
    assert time.monotonic() - t0 < 10 and not (tmp_path / "store").exists()


def test_nul_in_a_config_string_is_refused_before_the_run(tmp_path):
    cfg = tmp_path / "run.toml"
    cfg.write_text('[bearing]\nname = "x\\u0000y"\n')
    refused(["simulate", "--config", cfg, "--out", tmp_path / "o.nc", *TINY], "hostile.toml", "U+0000")
    assert not (tmp_path / "o.nc").exists()


def test_drs_welch_estimate_equals_scipy_without_its_matrices():
    from scipy import signal as sig

    from thermobearing.analysis.envelope import _welch_cross
    rng = np.random.default_rng(3)
    x = rng.standard_normal(40000) + np.sin(np.arange(40000) * 0.21)
    xd, xn = x[:-1024], x[1024:]
    f, sdx, sdd = _welch_cross(xd, xn, 5000.0, 1024, 512, 8192, block=7)
    _, a = sig.csd(xd, xn, fs=5000.0, window="hann", nperseg=1024, noverlap=512, nfft=8192, detrend=False)
    _, b = sig.welch(xd, fs=5000.0, window="hann", nperseg=1024, noverlap=512, nfft=8192, detrend=False)
    np.testing.assert_allclose(sdx / sdd, a / b, rtol=1e-9, atol=1e-12)


def test_long_records_are_diagnosed_block_by_block_with_the_same_verdict(monkeypatch):
    """A record longer than BLOCK_SAMPLES is cut into blocks whose spectra are averaged: CWRU 105
    (inner race fault, 10 s at 12 kHz) cut into 4 blocks is still an inner fault, at the same ratio."""
    import thermobearing.diagnosis.blocks as blocks
    import thermobearing.diagnosis.verdict as verdict
    from thermobearing.model.catalogue import get_bearing
    import datafiles

    s = read_signal(datafiles.need("cwru/105.mat"))  # skips with the fetch instruction, or fails in CI
    b = get_bearing("6205-2RS")
    whole = verdict.diagnose(s.samples, s.fs_Hz, bearing=b, speed_rpm=s.speed_rpm)
    monkeypatch.setattr(blocks, "BLOCK_SAMPLES", 2 ** 15)
    cut = verdict.diagnose(s.samples, s.fs_Hz, bearing=b, speed_rpm=s.speed_rpm)
    assert whole.verdict == cut.verdict == "inner"
    assert cut.ratio == pytest.approx(whole.ratio, abs=5e-3)
    f = cut.methods["raw"].f_Hz
    assert f[1] - f[0] == pytest.approx(s.fs_Hz / 2 ** 15, rel=1e-3)  # one block's resolution


# ------------------------------------------------------------------------------- 3. overwrites
def test_reproduce_refuses_a_folder_holding_its_files_and_an_empty_name(tmp_path):
    out = tmp_path / "rep"
    out.mkdir()
    (out / "report.md").write_text("my notes")
    (out / "fig6_inner_time_prescribed.png").write_bytes(b"old")
    refused(["reproduce", "--out", out, "--quiet"], "hostile.overwrite", "report.md", "--overwrite")
    assert (out / "report.md").read_text() == "my notes" and sorted(p.name for p in out.iterdir()) == \
        ["fig6_inner_time_prescribed.png", "report.md"]
    refused(["reproduce", "--out", "", "--quiet"], "hostile.overwrite", "give a folder name")


def test_outputs_may_not_collide_or_name_a_folder(tmp_path):
    png = tmp_path / "r.png"
    png.write_bytes(b"precious")
    refused(["simulate", "--out", png, "--plot", png, "--overwrite", *TINY], "hostile.overwrite", "same file")
    assert png.read_bytes() == b"precious"
    cfg = tmp_path / "run.toml"
    cfg.write_text('preset = "paper2021"\n')
    refused(["simulate", "--config", cfg, "--out", cfg, "--overwrite", *TINY], "hostile.overwrite", "same file")
    assert cfg.read_text() == 'preset = "paper2021"\n'
    refused(["simulate", "--out", f"{tmp_path}/newdir/", *TINY], "hostile.overwrite", "ends in '/'")
    assert not (tmp_path / "newdir").exists()
    rec = tmp_path / "rec.png"  # a text recording with a figure's name: read by its contents
    np.savetxt(rec, np.random.default_rng(0).standard_normal(5000))
    before = rec.read_bytes()
    refused(["diagnose", rec, "--fs-Hz", "12000", "--speed-rpm", "1800", "--plot", rec, "--overwrite"],
            "hostile.overwrite", "same file")
    assert rec.read_bytes() == before


# ------------------------------------------------------------------------- 5. read it right
def _pcm_wav(counts: np.ndarray, rate: int, bits: int) -> bytes:
    """A mono PCM WAV of integer ``counts`` with ``bits`` = 16 or 24 bits per sample (44-byte header)."""
    c = np.asarray(counts, dtype="<i4")
    data = c.astype("<i2").tobytes() if bits == 16 else c.view(np.uint8).reshape(-1, 4)[:, :3].tobytes()
    return _wav(rate=rate, bits=bits, data=data)


def test_24_bit_pcm_reads_in_counts_like_16_bit():
    a = read_signal(reliability_file("pcm16.wav"), sensitivity=1.0)
    b = read_signal(reliability_file("pcm24_same_counts.wav"), sensitivity=1.0)
    np.testing.assert_array_equal(a.samples, b.samples)
    assert b.metadata["wav_dtype"] == "int24" and np.abs(b.samples).max() < 2 ** 15
    # the generated twin below is these very files: same counts, same bytes
    rate, counts = scipy.io.wavfile.read(reliability_file("pcm16.wav"))
    for bits, name in ((16, "pcm16.wav"), (24, "pcm24_same_counts.wav")):
        assert _pcm_wav(counts, rate, bits) == reliability_file(name).read_bytes(), name


def test_24_bit_pcm_reads_in_counts_like_16_bit_generated(tmp_path):
    """The regression pair regenerated (runs without the regression inputs): scipy returns 24-bit
    samples left-justified in int32, 256 times the counts; the reader must give the counts."""
    counts = np.random.default_rng(7).integers(-1200, 1200, 24000, endpoint=True)
    counts[:3] = [-(2 ** 15), 2 ** 15 - 1, 0]  # the 16-bit extremes and a zero survive the 24-bit path
    (tmp_path / "a.wav").write_bytes(_pcm_wav(counts, 12000, 16))
    (tmp_path / "b.wav").write_bytes(_pcm_wav(counts, 12000, 24))
    assert scipy.io.wavfile.read(tmp_path / "b.wav")[1][1] == (2 ** 15 - 1) * 256  # the trap is there
    a = read_signal(tmp_path / "a.wav", sensitivity=1.0)
    b = read_signal(tmp_path / "b.wav", sensitivity=1.0)
    np.testing.assert_array_equal(a.samples, counts)
    np.testing.assert_array_equal(b.samples, counts)
    assert b.metadata["wav_dtype"] == "int24" and a.fs_Hz == b.fs_Hz == 12000.0


def test_missing_regression_input_says_what_it_is_and_what_to_do(tmp_path):
    msg = reliability_message(tmp_path / "pcm16.wav")
    assert "THERMOBEARING_RELIABILITY=DIR" in msg and "corrupted HDF5" in msg and "24-bit PCM" in msg
    assert "issue" not in msg and "\n" not in msg and str(tmp_path) in msg


def _wav(fmt_tag=1, channels=1, rate=8000, bits=16, align=None, byte_rate=None, data=b"\x01\x00" * 600,
         declared=None, with_data=True) -> bytes:
    align = channels * bits // 8 if align is None else align
    byte_rate = rate * align if byte_rate is None else byte_rate
    fmt = struct.pack("<HHIIHH", fmt_tag, channels, rate, byte_rate, align, bits)
    body = b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt
    if with_data:
        body += b"data" + struct.pack("<I", len(data) if declared is None else declared) + data
    return b"RIFF" + struct.pack("<I", len(body)) + body


@pytest.mark.parametrize("kw, needle", [
    (dict(align=4), "block align"),
    (dict(byte_rate=1234), "byte rate"),
    (dict(declared=10**6), "only 1200 follow"),
    (dict(data=b"\x01\x00" * 600 + b"\x01"), "whole number"),
    (dict(channels=0, align=0), "0 channels"),
    (dict(with_data=False), "without a 'data' chunk"),
    (dict(bits=12), "12-bit"),
    (dict(fmt_tag=2), "sample format 2"),
])
def test_malformed_wav_headers_are_refused(tmp_path, kw, needle):
    path = tmp_path / "odd.wav"
    path.write_bytes(_wav(**kw))
    read_refused(path, needle)
    refused(["diagnose", path, "--speed-rpm", "1800"], "hostile.cli", needle)


def test_wav_24_bit_stereo_and_8_bit_values(tmp_path):
    counts = np.array([[-8388608, 8388607], [-1, 1], [256, -256]] * 200)
    raw = b"".join(int(v).to_bytes(3, "little", signed=True) for v in counts.ravel())
    path = tmp_path / "s24.wav"
    path.write_bytes(_wav(channels=2, bits=24, data=raw))
    np.testing.assert_array_equal(read_signal(path, channel="ch2", min_samples=1).samples, counts[:, 1])
    path8 = tmp_path / "u8.wav"
    path8.write_bytes(_wav(bits=8, data=bytes([0, 128, 255]) * 200))
    np.testing.assert_array_equal(read_signal(path8, min_samples=1).samples[:3], [-128, 0, 127])


def test_ims_detection_by_content_and_layout_never_by_name_or_over_a_sidecar(tmp_path):
    rng = np.random.default_rng(0)
    x = rng.standard_normal((20480, 4))
    plain = tmp_path / "plain.csv"  # headerless, 4 columns, 20480 rows, but comma-separated floats
    np.savetxt(plain, x, delimiter=",")
    read_refused(plain, "no sampling rate")
    named = tmp_path / "2004.02.12.10.32.39"
    np.savetxt(named, x, delimiter=",", fmt="%.6f")
    read_refused(named, "no sampling rate")
    ims_like = tmp_path / "snap.txt"
    np.savetxt(ims_like, np.round(x * 0.1, 3), delimiter="\t", fmt="%.3f")
    s = read_signal(ims_like)
    assert s.metadata["format"] == "ims-ascii" and s.fs_Hz == 20000
    (tmp_path / "snap.txt.json").write_text(json.dumps({"fs_Hz": 25600, "speed_rpm": 1500, "bearing": "6205-2RS"}))
    s = read_signal(ims_like)
    assert s.metadata["format"] == "text" and (s.fs_Hz, s.speed_rpm) == (25600, 1500)


@pytest.mark.parametrize("units, fs", [("min", 1 / 60.0), ("ms", 1000.0), ("seconds since 2000-01-01", 1.0),
                                       ("us", 1e6), ("h", 1 / 3600.0)])
def test_netcdf_time_units_are_parsed(tmp_path, units, fs):
    import xarray as xr
    n = 400
    ds = xr.Dataset({"pedestal_acceleration": ("time", np.sin(np.arange(n) / 3.0))},
                    coords={"time": ("time", np.arange(n) * 1.0, {"units": units})})
    ds.to_netcdf(tmp_path / "t.nc", engine="h5netcdf")
    if fs < 1:
        read_refused(tmp_path / "t.nc", "fs_Hz", min_samples=1)  # below the 1 Hz floor: refused, not 1 Hz
    else:
        assert read_signal(tmp_path / "t.nc", min_samples=1).fs_Hz == pytest.approx(fs)


def test_unknown_or_missing_netcdf_time_units_are_refused(tmp_path):
    import xarray as xr
    n = 400
    for units, needle in (("fortnights", "'fortnights' are not allowed"), (None, "no units")):
        attrs = {} if units is None else {"units": units}
        ds = xr.Dataset({"pedestal_acceleration": ("time", np.sin(np.arange(n) / 3.0))},
                        coords={"time": ("time", np.arange(n) * 1e-3, attrs)})
        path = tmp_path / f"t{units}.nc"
        ds.to_netcdf(path, engine="h5netcdf")
        read_refused(path, needle)


def test_conflicting_sampling_rates_are_errors_naming_both(tmp_path):
    t = np.arange(3000) / 8000.0
    p = tmp_path / "t.csv"
    np.savetxt(p, np.column_stack([t, np.sin(t * 900)]), delimiter=",", header="time,accel", comments="")
    (tmp_path / "t.csv.json").write_text(json.dumps({"fs_Hz": 10000}))
    read_refused(p, "8000 Hz from column 'time'", "10000")
    assert read_signal(p, fs_Hz=10000).fs_Hz == 10000  # an explicit rate settles it
    scipy.io.savemat(tmp_path / "g.mat", {"acc": np.sin(np.arange(3000) / 3.0), "fs": 5000.0, "Fs": 6000.0})
    read_refused(tmp_path / "g.mat", "Fs = 6000.0", "fs = 5000.0")


def test_cwru_rate_from_the_variables_and_a_name_that_disagrees_is_refused(tmp_path):
    """Issue 12: a 12 kHz CWRU record (variables X105) renamed rec_100.mat (100 is a 48 kHz record)."""
    x = np.random.default_rng(0).standard_normal((5000, 1))
    scipy.io.savemat(tmp_path / "rec_100.mat", {"X105_DE_time": x, "X105RPM": np.array([[1797]])})
    read_refused(tmp_path / "rec_100.mat", "record 100 in its name means 48 kHz", "X105_DE_time (record 105) 12 kHz")
    refused(["diagnose", tmp_path / "rec_100.mat"], "hostile.cli", "48 kHz", "12 kHz")
    assert read_signal(tmp_path / "rec_100.mat", fs_Hz=12000).fs_Hz == 12000
    scipy.io.savemat(tmp_path / "48k_Drive_End_105.mat", {"X105_DE_time": x})
    read_refused(tmp_path / "48k_Drive_End_105.mat", "'48k' in its name")
    scipy.io.savemat(tmp_path / "opaque.mat", {"X109_DE_time": x})
    assert read_signal(tmp_path / "opaque.mat").fs_Hz == 48000  # contents only: 109 is a 48 kHz record


def test_a_data_row_with_a_trailing_comment_is_data_not_a_header(tmp_path):
    p = tmp_path / "c.csv"
    rows = np.random.default_rng(1).standard_normal((500, 2))
    p.write_text("1.5,2.5  # start of the run\n" + "\n".join(f"{a},{b}" for a, b in rows) + "\n")
    s = read_signal(p, fs_Hz=1000)
    assert s.n_samples == 501 and s.samples[0] == 1.5 and s.channel == "ch1"


def test_sidecar_bearing_paths_are_confined_to_the_sidecar_folder(tmp_path):
    sub = tmp_path / "sub"
    sub.mkdir()
    np.savetxt(sub / "rec.csv", np.random.default_rng(0).standard_normal(5000))
    (tmp_path / "secret.toml").write_text("[bearing]\nn_balls = 7\n")
    messages = []
    for name in ("/etc/passwd", "/no/such/file.toml", "../secret.toml", "../nosuch.toml"):
        (sub / "rec.csv.json").write_text(json.dumps({"fs_Hz": 12000, "speed_rpm": 1797, "bearing": name}))
        messages.append(read_refused(sub / "rec.csv", "not allowed").replace(name, "NAME"))
    # the same answer whether the file exists or not: nothing is revealed
    assert messages[0] == messages[1] and messages[2] == messages[3]
    (sub / "rec.csv.json").write_text(json.dumps({"fs_Hz": 12000, "speed_rpm": 1797, "bearing": "../secret.toml"}))
    rc, _, _ = run(["diagnose", sub / "rec.csv", "--bearing", tmp_path / "secret.toml"])
    assert rc in (0, 2)  # the command line may name any file (the sidecar is not used for the bearing)


# -------------------------------------------------------------------------------- 6. one line
@pytest.mark.parametrize("argv", [
    ["simulate", "--out", f"/tmp/{LONG}.nc", *TINY],
    ["diagnose", f"/tmp/{LONG}.mat", "--speed-rpm", "1800"],
    ["reproduce", "--out", f"/tmp/{LONG}", "--quiet"],
    ["sweep", "spec.toml", "--out", f"/tmp/{LONG}"],
    ["simulate", "--config", f"/tmp/{LONG}.toml", *TINY],
    ["frequencies", "--bearing", f"/tmp/{LONG}.toml", "--speed-rpm", "1800"],
])
def test_names_over_the_length_limit_are_one_line_errors(argv):
    refused(argv, "hostile.long_name", "not allowed")


def test_diagnose_plot_with_an_over_long_name(tmp_path):
    x = np.random.default_rng(0).standard_normal((8192, 1))
    scipy.io.savemat(tmp_path / "105.mat", {"X105_DE_time": x, "X105RPM": np.array([[1797]])})
    refused(["diagnose", tmp_path / "105.mat", "--plot", tmp_path / f"{LONG}.png"], "hostile.long_name", "255")


def test_time_only_csv_and_cryptic_cases_are_clear_one_liners(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("time\n" + "\n".join(str(i / 1000) for i in range(500)))
    read_refused(p, "only a time column")


def test_numba_cache_falls_back_to_a_writable_folder(tmp_path):
    """Sources and home not writable: one notice and the cache elsewhere, not RuntimeError at import."""
    import shutil
    import subprocess
    import sys
    pkg = tmp_path / "pkg"
    shutil.copytree(ROOT / "src" / "thermobearing", pkg / "thermobearing",
                    ignore=shutil.ignore_patterns("__pycache__"))
    (pkg / "thermobearing" / "model" / "__pycache__").write_text("a file where the cache folder would go")
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME")}
    env.update(HOME="/dev/null", XDG_CACHE_HOME="", PYTHONDONTWRITEBYTECODE="1", PYTHONPATH=str(pkg),
               TMPDIR=str(tmp_path))
    proc = subprocess.run([sys.executable, "-c", "import thermobearing.model.dynamics; print('imported')"],
                          cwd="/proc", env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0 and proc.stdout.strip() == "imported", proc.stderr[-500:]
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("note:") and "cached in" in lines[0], proc.stderr
