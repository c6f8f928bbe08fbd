"""Fuzzed recordings: ``read_signal`` and the ``diagnose`` / ``frequencies`` commands.

Corrupted (truncated, bit-flipped, overwritten) copies of the real CWRU and MFPT .mat files and
of the IMS text file, random bytes under every extension, empty files, WAV files with odd headers,
CSV with text, NaN, ragged rows and absurd sidecars, NetCDF files missing or mangling variables.
Every case either reads to a sane :class:`~thermobearing.io.readers.Signal` or raises ``InputError`` with a
one-line message; the command line exits 0 or 2 with a one-line ``error:``, never a traceback.
The real data are found by tests/datafiles.py and copied (mutated) only into temporary folders.
"""
from __future__ import annotations

import contextlib
import io
import json
import math
import struct
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import scipy.io.wavfile
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuzzstats
from thermobearing.cli import main
from thermobearing.errors import InputError
from thermobearing.io.readers import FS_MAX_HZ, FS_MIN_HZ, Signal, read_signal

from datafiles import DATA, need
FUZZ = settings(deadline=None, suppress_health_check=list(HealthCheck), database=None)
#: an exception in a destructor (printed as a traceback on stderr by a real run) fails the test
pytestmark = pytest.mark.filterwarnings("error::pytest.PytestUnraisableExceptionWarning")
EXTS = [".mat", ".wav", ".csv", ".txt", ".nc", ".tsv", ".dat", ".h5", ".bin", ""]

_BYTES: dict[str, bytes] = {}


def real_bytes(rel: str) -> bytes:
    if rel not in _BYTES:
        _BYTES[rel] = need(DATA / rel).read_bytes()
    return _BYTES[rel]


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz_readers")


_COUNTER = iter(range(10**9))


def fresh(work: Path, name: str) -> Path:
    """A new empty folder holding a file path ``name`` (so sidecars of earlier cases never leak)."""
    d = work / f"c{next(_COUNTER)}"
    d.mkdir()
    return d / name


# ------------------------------------------------------------------------------------- checks
def one_line(msg: str) -> bool:
    return bool(msg.strip()) and "\n" not in msg and "\r" not in msg


def check_read(path, target, **kw):
    """read_signal: a sane Signal or a one-line InputError; anything else fails (and is counted)."""
    with fuzzstats.case(target) as c:
        try:
            sig = read_signal(path, **kw)
        except InputError as exc:
            assert one_line(str(exc)), f"multi-line message: {str(exc)!r}"
            c.reject()
            return None
        assert isinstance(sig, Signal)
        assert sig.samples.ndim == 1 and sig.samples.dtype == np.float64 and sig.samples.size >= 1
        assert np.all(np.isfinite(sig.samples))
        assert FS_MIN_HZ <= sig.fs_Hz <= FS_MAX_HZ
        assert sig.speed_rpm is None or (math.isfinite(sig.speed_rpm) and sig.speed_rpm > 0)
        return sig


def run_cli(argv):
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def check_cli(argv, target):
    with fuzzstats.case(target) as c:
        rc, out, err = run_cli(argv)
        assert rc in (0, 2), (rc, err)
        if rc == 2:
            assert err.startswith("error: ") and one_line(err.strip()), repr(err)
            c.reject()
        else:
            assert out.strip()
        return rc


# ------------------------------------------------------------------------------------ mutations
@st.composite
def corrupted(draw, data: bytes):
    """``data`` truncated, bit-flipped, overwritten or zeroed (mostly near the header)."""
    n = len(data)
    pos = st.one_of(st.integers(0, min(n, 4096)), st.integers(0, n))
    kind = draw(st.sampled_from(["truncate", "flip", "overwrite", "zero", "truncate+flip"]))
    b = bytearray(data)
    if kind.startswith("truncate"):
        b = b[: draw(pos)]
    if "flip" in kind or kind == "flip":
        for _ in range(draw(st.integers(1, 16))):
            if b:
                i = draw(st.integers(0, len(b) - 1)) if draw(st.booleans()) else draw(st.integers(0, min(len(b), 512) - 1))
                b[i] ^= 1 << draw(st.integers(0, 7))
    if kind == "overwrite" and b:
        i = draw(pos) % len(b)
        junk = draw(st.binary(min_size=1, max_size=64))
        b[i:i + len(junk)] = junk
    if kind == "zero" and b:
        i = draw(pos) % len(b)
        b[i:i + draw(st.integers(1, 4096))] = b"\x00" * len(b[i:i + 4096])
    return bytes(b)


REAL = {"cwru": ("cwru/105.mat", "105.mat"), "cwru48": ("cwru/118.mat", "118.mat"),
        "mfpt": ("mfpt/InnerRaceFault_vload_1.mat", "InnerRaceFault_vload_1.mat"),
        "ims": ("ims/1st_test_2003.10.22.12.06.24.txt", "1st_test_2003.10.22.12.06.24.txt")}


@pytest.mark.data
@pytest.mark.parametrize("which", ["cwru", "mfpt"])
@settings(FUZZ, max_examples=fuzzstats.examples(25))
@given(data=st.data())
def test_fuzz_real_mat_corrupted(work, which, data):
    rel, name = REAL[which]
    blob = data.draw(corrupted(real_bytes(rel)))
    path = fresh(work, name)
    path.write_bytes(blob)
    check_read(path, f"read_signal corrupted {which} .mat")


@pytest.mark.data
@settings(FUZZ, max_examples=fuzzstats.examples(15))
@given(data=st.data())
def test_fuzz_real_ims_corrupted(work, data):
    rel, name = REAL["ims"]
    raw = real_bytes(rel)
    blob = data.draw(corrupted(raw[:200_000] if data.draw(st.booleans()) else raw))
    path = fresh(work, name)
    path.write_bytes(blob)
    check_read(path, "read_signal corrupted IMS .txt", channel=data.draw(st.sampled_from([None, "ch1", "3", "ch9"])))


@settings(FUZZ, max_examples=fuzzstats.examples(60))
@given(blob=st.one_of(st.binary(max_size=600), st.text(max_size=300).map(lambda t: t.encode("utf-8", "replace")),
                      st.sampled_from([b"MATLAB 5.0 MAT-file", b"MATLAB 7.3 MAT-file", b"RIFF\x00\x00\x00\x00WAVE",
                                       b"\x89HDF\r\n\x1a\n", b"CDF\x01", b"CDF\x02\x00\x00", b"\xef\xbb\xbf1,2\n3,4\n"])),
       ext=st.sampled_from(EXTS))
def test_fuzz_random_bytes_every_extension(work, blob, ext):
    path = fresh(work, "rand" + ext)
    path.write_bytes(blob)
    check_read(path, "read_signal random bytes", fs_Hz=1000.0)


@pytest.mark.parametrize("ext", EXTS)
def test_empty_files(work, ext):
    path = fresh(work, "empty" + ext)
    path.write_bytes(b"")
    assert check_read(path, "read_signal empty") is None
    assert check_cli(["diagnose", str(path), "--speed-rpm", "1800", "--fs-Hz", "12000"], "cli.diagnose") == 2


def test_missing_file_and_folder(work):
    assert check_read(work / "nope.mat", "read_signal missing") is None
    assert check_read(work, "read_signal missing") is None


# ------------------------------------------------------------------------------------------ WAV
@st.composite
def raw_wavs(draw):
    """A RIFF/WAVE file with arbitrary fmt fields and data (odd dtypes, channels, zero rate)."""
    tag = draw(st.sampled_from([1, 3, 0xFFFE, 2, 0, 6]))
    ch = draw(st.sampled_from([0, 1, 2, 3, 7, 65535]))
    rate = draw(st.sampled_from([0, 1, 8000, 12000, 48000, 2**31 - 1, 2**32 - 1]))
    bits = draw(st.sampled_from([0, 8, 12, 16, 24, 32, 64, 7]))
    align = draw(st.one_of(st.just(max(1, ch * bits // 8)), st.integers(0, 64)))
    data = draw(st.binary(max_size=4000))
    fmt = struct.pack("<HHIIHH", tag, ch, rate, rate * align & 0xFFFFFFFF, align & 0xFFFF, bits)
    if tag == 0xFFFE:
        fmt += struct.pack("<HHHI", 22, bits, 0, 0) + b"\x01\x00\x00\x00\x00\x00\x10\x00\x80\x00\x00\xaa\x00\x38\x9b\x71"
    declared = draw(st.one_of(st.just(len(data)), st.integers(0, 2**32 - 1)))
    body = b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt + b"data" + struct.pack("<I", declared) + data
    return b"RIFF" + struct.pack("<I", len(body)) + body


@settings(FUZZ, max_examples=fuzzstats.examples(60))
@given(blob=raw_wavs(), channel=st.sampled_from([None, "ch2", "1", "x"]))
def test_fuzz_wav_headers(work, blob, channel):
    path = fresh(work, "odd.wav")
    path.write_bytes(blob)
    check_read(path, "read_signal WAV header", channel=channel)


@settings(FUZZ, max_examples=fuzzstats.examples(40))
@given(dtype=st.sampled_from(["uint8", "int16", "int32", "int64", "float32", "float64"]),
       channels=st.integers(1, 3), frames=st.integers(0, 600),
       rate=st.sampled_from([1, 100, 12000, 48000, 10**8, 10**8 + 1, 2**31 - 1]),
       content=st.sampled_from(["noise", "zeros", "nan", "inf", "huge"]))
def test_fuzz_wav_written(work, dtype, channels, frames, rate, content):
    rng = np.random.default_rng(frames)
    x = rng.normal(size=(frames, channels)) * 100
    if content == "zeros":
        x[:] = 0
    elif content in ("nan", "inf") and frames:
        x[frames // 2, 0] = np.nan if content == "nan" else np.inf
    elif content == "huge":
        x *= 1e30
    if np.dtype(dtype).kind in "iu":
        info = np.iinfo(dtype)
        x = np.clip(np.nan_to_num(x), info.min, info.max)
    path = fresh(work, "w.wav")
    try:
        with np.errstate(all="ignore"):
            scipy.io.wavfile.write(path, rate, x.astype(dtype).squeeze(axis=1) if channels == 1 else x.astype(dtype))
    except (struct.error, ValueError):  # byte rate over 32 bits: scipy cannot write it
        return
    check_read(path, "read_signal WAV written", channel=None if channels == 1 else f"ch{channels}")


# ----------------------------------------------------------------------------------------- text
TOKENS = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), st.integers(-10**6, 10**6).map(str),
                   st.sampled_from(["nan", "NaN", "inf", "-inf", "", " ", "abc", "1,5", "1e999", "0x10", '"3"', "#x"]),
                   st.text(alphabet="0123456789.-eE+ ,;\t", max_size=6))


@st.composite
def text_files(draw):
    sep = draw(st.sampled_from([",", "\t", ";", " ", "  "]))
    ncol = draw(st.integers(1, 5))
    nrow = draw(st.integers(0, 40))
    rows = []
    for _ in range(nrow):
        if draw(st.integers(0, 4)):
            row = [repr(float(v)) for v in draw(st.lists(st.floats(-1e3, 1e3), min_size=ncol, max_size=ncol))]
        else:
            row = draw(st.lists(TOKENS, min_size=0, max_size=ncol + 2))  # text, NaN, ragged
        rows.append(sep.join(row))
    if draw(st.booleans()):
        hdr = draw(st.sampled_from([["time", "a"], ["t", "x", "y"], ["ch1"], ["a", "a"], ["time"], ["", "x"]]))
        rows.insert(0, sep.join(hdr))
    if draw(st.integers(0, 4)) == 0:
        rows.insert(draw(st.integers(0, len(rows))), "# comment")
    return "\n".join(rows) + draw(st.sampled_from(["\n", "", "\n\n", sep]))


SIDECAR = st.one_of(
    st.none(),
    st.fixed_dictionaries({}, optional={
        "fs_Hz": st.one_of(st.sampled_from([0, -1, 1e300, 1e-300, "abc", None, [1], True, 12000, 0.5, 1e8, 1e8 + 1]),
                           st.floats(allow_nan=True, allow_infinity=True)),
        "speed_rpm": st.sampled_from([0, -5, 1800, "x", None, 1e7, float("nan")]),
        "unit": st.sampled_from(["g", 3, None]),
        "channel": st.sampled_from([0, "ch2", "zz", None, 99, -1])}).map(json.dumps),
    st.sampled_from(["[1, 2]", "not json", "", "{", "NaN", "\x00"]))


@settings(FUZZ, max_examples=fuzzstats.examples(80))
@given(text=text_files(), sidecar=SIDECAR, ext=st.sampled_from([".csv", ".txt", ".tsv", ".dat"]),
       fs=st.sampled_from([None, 1000.0, 0.0, -1.0, math.nan, math.inf, 1e9]))
def test_fuzz_text(work, text, sidecar, ext, fs):
    path = fresh(work, "sig" + ext)
    path.write_text(text, encoding="utf-8")
    if sidecar is not None:
        path.with_name(path.name + ".json").write_text(sidecar, encoding="utf-8")
    check_read(path, "read_signal CSV/TXT", fs_Hz=fs, min_samples=1)


# --------------------------------------------------------------------------------------- NetCDF
def _dataset(n=512, fs=12000.0):
    import xarray as xr
    t = np.arange(n) / fs
    rng = np.random.default_rng(n)
    ds = xr.Dataset({"pedestal_acceleration": ("time", rng.normal(size=n), {"units": "m/s^2"})},
                    coords={"time": ("time", t, {"units": "s"})})
    ds.attrs["param.operating.speed_rpm"] = 2400.0
    return ds


NC_MUTATIONS = ["none", "drop_var", "drop_time", "nan", "inf", "string_var", "two_d", "nonuniform", "decreasing",
                "one_sample", "empty", "rpm_string", "rpm_negative", "rpm_nan", "time_ms", "time_text_units",
                "int_var", "constant", "time_huge_rate"]


@settings(FUZZ, max_examples=fuzzstats.examples(50))
@given(mutation=st.sampled_from(NC_MUTATIONS), engine=st.sampled_from(["h5netcdf", "scipy"]),
       channel=st.sampled_from([None, None, "pedestal_acceleration", "time", "missing"]))
def test_fuzz_netcdf(work, mutation, engine, channel):
    import xarray as xr
    ds = _dataset()
    if mutation == "drop_var":
        ds = ds.drop_vars("pedestal_acceleration").assign(other=("time", np.ones(ds.sizes["time"])))
    elif mutation == "drop_time":
        ds = ds.drop_vars("time")
    elif mutation in ("nan", "inf"):
        ds["pedestal_acceleration"][10] = np.nan if mutation == "nan" else np.inf
    elif mutation == "string_var":
        ds["pedestal_acceleration"] = ("time", np.array(["a"] * ds.sizes["time"]))
    elif mutation == "two_d":
        ds = xr.Dataset({"pedestal_acceleration": (("time", "ch"), np.ones((ds.sizes["time"], 2)))},
                        coords={"time": ds["time"]})
    elif mutation == "nonuniform":
        ds = ds.assign_coords(time=np.sort(np.random.default_rng(1).random(ds.sizes["time"])))
    elif mutation == "decreasing":
        ds = ds.assign_coords(time=ds["time"].values[::-1])
    elif mutation == "one_sample":
        ds = ds.isel(time=slice(0, 1))
    elif mutation == "empty":
        ds = ds.isel(time=slice(0, 0))
    elif mutation.startswith("rpm_"):
        ds.attrs["param.operating.speed_rpm"] = {"rpm_string": "fast", "rpm_negative": -5.0, "rpm_nan": np.nan}[mutation]
    elif mutation == "time_ms":
        ds["time"].attrs["units"] = "ms"
    elif mutation == "time_text_units":
        ds["time"].attrs["units"] = "fortnights"
    elif mutation == "int_var":
        ds["pedestal_acceleration"] = ("time", np.arange(ds.sizes["time"], dtype="int32"))
    elif mutation == "constant":
        ds["pedestal_acceleration"] = ("time", np.ones(ds.sizes["time"]))
    elif mutation == "time_huge_rate":
        ds = ds.assign_coords(time=np.arange(ds.sizes["time"]) * 1e-12)
    path = fresh(work, "sim.nc")
    try:
        ds.to_netcdf(path, engine=engine)
    except Exception:  # noqa: BLE001 - a dataset this engine cannot store is not a reader case
        return
    check_read(path, "read_signal NetCDF", channel=channel, min_samples=1)


@settings(FUZZ, max_examples=fuzzstats.examples(30))
@given(data=st.data())
def test_fuzz_netcdf_corrupted(work, data):
    base = work / "valid.nc"
    if not base.exists():
        _dataset(2048).to_netcdf(base, engine="h5netcdf")
    blob = data.draw(corrupted(base.read_bytes()))
    path = fresh(work, "sim.nc")
    path.write_bytes(blob)
    check_read(path, "read_signal corrupted NetCDF")


# --------------------------------------------------------------------------------- command line
def _small_cwru(path: Path, n=8192):
    x = np.random.default_rng(0).normal(size=(n, 1))
    scipy.io.savemat(path, {"X105_DE_time": x, "X105_FE_time": x * 0.5, "X105RPM": np.array([[1797]])})


@settings(FUZZ, max_examples=fuzzstats.examples(25))
@given(data=st.data())
def test_fuzz_cli_diagnose_corrupted_mat(work, data):
    good = work / "small105.mat"
    if not good.exists():
        _small_cwru(good)
    blob = data.draw(corrupted(good.read_bytes()))
    path = fresh(work, "105.mat")
    path.write_bytes(blob)
    extra = data.draw(st.sampled_from([[], ["--json"], ["--channel", "FE"], ["--channel", "BA"], ["--fs-Hz", "0"],
                                       ["--speed-rpm", "-1"], ["--fs-Hz", "nan"], ["--bearing", "nosuch"],
                                       ["--resolution-Hz", "0"], ["--resolution-Hz", "nan"], ["--outer-rpm", "inf"],
                                       ["--temperature-K", "nan"], ["--sensitivity", "0"]]))
    check_cli(["diagnose", str(path), "--bearing", "6205-2RS", *extra], "cli.diagnose")


@pytest.mark.data
@pytest.mark.parametrize("rel", ["cwru/105.mat", "mfpt/InnerRaceFault_vload_1.mat"])
def test_cli_diagnose_truncated_real(work, rel):
    raw = real_bytes(rel)
    for cut in (10, 127, 128, 200, 1000, len(raw) // 2, len(raw) - 1):
        path = fresh(work, Path(rel).name)
        path.write_bytes(raw[:cut])
        assert check_cli(["diagnose", str(path)], "cli.diagnose") in (0, 2)


NUM_TEXT = st.one_of(st.sampled_from(["600", "1", "2", "5", "300", "1797"]), st.sampled_from(["0", "-1", "nan", "inf", "-inf", "1e400", "1800", "abc", "", " ", "3.5", "1e-300",
                                      "10", "0x10", "100000000"]), st.floats().map(repr), st.integers(-5, 50).map(str))

BEARING_TOML = st.one_of(
    st.sampled_from(["[bearing]\nn_balls = 9\nball_diameter_m = 0.0079\npitch_diameter_m = 0.039\n",
                     "[bearing]\nn_balls = -3\n", "[bearing]\nball_diameter_m = nan\n", "not toml [", "",
                     "[bearing]\npitch_diameter_m = 0.001\nball_diameter_m = 0.002\n", "n_balls = 'x'\n",
                     "[other]\nx = 1\n", "[bearing]\nn_balls = 1e999\n", "[bearing]\nfoo = 1\n"]),
    st.text(max_size=80))


@settings(FUZZ, max_examples=fuzzstats.examples(60))
@given(rpm=st.one_of(st.floats(1, 1e5).map(repr), NUM_TEXT), opts=st.lists(st.tuples(st.sampled_from(["--temperature-K", "--outer-rpm", "--harmonics",
                                                              "--sidebands", "--spin-law"]), NUM_TEXT),
                                   max_size=2, unique_by=lambda t: t[0]),
       bearing=st.one_of(st.sampled_from(["paper2021", "6205-2RS", "6205", "MFPT", "ims", "nosuch", "", " "]),
                         BEARING_TOML.map(lambda t: ("file", t))),
       as_json=st.booleans())
def test_fuzz_cli_frequencies(work, rpm, opts, bearing, as_json):
    if isinstance(bearing, tuple):
        path = fresh(work, "b.toml")
        path.write_text(bearing[1], encoding="utf-8")
        bearing = str(path)
    argv = ["frequencies", "--bearing", bearing, f"--speed-rpm={rpm}"]
    for k, v in opts:
        argv.append(f"{k}={v}")
    if as_json:
        argv.append("--json")
    rc = check_cli(argv, "cli.frequencies")
    if rc == 0 and as_json:
        _, out, _ = run_cli(argv)
        obj = json.loads(out)  # strict JSON: no NaN
        json.dumps(obj, allow_nan=False)
