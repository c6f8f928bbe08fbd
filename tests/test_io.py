"""Signal readers against the real recordings (tests/datafiles.py finds them) and broken copies of them."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import scipy.io.wavfile

from thermobearing.errors import InputError
from thermobearing.io.readers import Signal, read_signal

from datafiles import DATA, manifest as _manifest


def _files(dataset):
    return [f for f in _manifest(dataset)["files"]]


def _one_line_error(**kw) -> str:
    with pytest.raises(InputError) as exc:
        read_signal(**kw)
    msg = str(exc.value)
    assert msg and "\n" not in msg, msg
    return msg


# --------------------------------------------------------------------------------- real data
@pytest.mark.data
@pytest.mark.parametrize("entry", _files("cwru"), ids=lambda e: e["file"])
def test_cwru_real(entry):
    s = read_signal(DATA / "cwru" / entry["file"])
    assert isinstance(s, Signal)
    assert s.n_samples == entry["n_samples"]
    assert s.fs_Hz == entry["sampling_rate_hz"] == 12000
    assert s.speed_rpm == entry["speed_rpm"]
    assert s.unit == "g" and s.channel.endswith("_DE_time")
    assert s.samples.dtype == np.float64 and s.samples.ndim == 1 and not s.samples.flags.writeable
    assert s.metadata["record"] == entry["cwru_record_number"]


@pytest.mark.data
def test_cwru_channels():
    path = DATA / "cwru" / "105.mat"
    raw = scipy.io.loadmat(path)
    for ch in ("DE", "fe", "BA", "X105_FE_time"):
        s = read_signal(path, channel=ch)
        key = ch if ch.startswith("X") else f"X105_{ch.upper()}_time"
        np.testing.assert_array_equal(s.samples, raw[key].ravel())


@pytest.mark.data
def test_cwru_variables_found_by_pattern_not_name(tmp_path):
    """174.mat holds X173_* variables; records 97-100 (and 174) are 48 kHz."""
    raw = scipy.io.loadmat(DATA / "cwru" / "105.mat")
    x = raw["X105_DE_time"][:5000]
    scipy.io.savemat(tmp_path / "174.mat", {"X173_DE_time": x, "X173_FE_time": x, "X173RPM": np.array([[1796]])})
    s = read_signal(tmp_path / "174.mat")
    assert s.channel == "X173_DE_time" and s.speed_rpm == 1796 and s.fs_Hz == 48000
    scipy.io.savemat(tmp_path / "97.mat", {"X097_DE_time": x, "X097RPM": np.array([[1796]])})
    assert read_signal(tmp_path / "97.mat").fs_Hz == 48000
    scipy.io.savemat(tmp_path / "48k_Drive_End_IR007_0_109.mat", {"X109_DE_time": x})
    assert read_signal(tmp_path / "48k_Drive_End_IR007_0_109.mat").fs_Hz == 48000
    scipy.io.savemat(tmp_path / "12k_Drive_End_IR007_0_105.mat", {"X105_DE_time": x})
    assert read_signal(tmp_path / "12k_Drive_End_IR007_0_105.mat").fs_Hz == 12000
    scipy.io.savemat(tmp_path / "renamed.mat", {"X105_DE_time": x})
    s = read_signal(tmp_path / "renamed.mat")
    assert s.fs_Hz == 12000 and s.speed_rpm is None
    msg = _one_line_error(path=tmp_path / "renamed.mat", channel="BA")
    assert "BA" in msg and "X105_DE_time" in msg


@pytest.mark.data
def test_cwru_two_records_prefers_file_number(tmp_path):
    raw = scipy.io.loadmat(DATA / "cwru" / "105.mat")
    x = raw["X105_DE_time"][:4000]
    scipy.io.savemat(tmp_path / "99.mat", {"X098_DE_time": x, "X099_DE_time": 2 * x, "X098RPM": 1797})
    s = read_signal(tmp_path / "99.mat")
    assert s.channel == "X099_DE_time" and s.fs_Hz == 48000
    assert read_signal(tmp_path / "99.mat", channel="X098_DE_time").channel == "X098_DE_time"


def test_sidecar_names_a_bearing_file_beside_it_and_cannot_fake_the_format(tmp_path, monkeypatch):
    from thermobearing.model.catalogue import recording_bearing
    sub = tmp_path / "sub"
    sub.mkdir()
    np.savetxt(sub / "rec.csv", np.sin(np.arange(4000) / 3.0))
    (sub / "rec.csv.json").write_text(json.dumps({"fs_Hz": 12000, "speed_rpm": 1797, "bearing": "mine.toml",
                                                   "format": "mfpt-mat"}))
    (sub / "mine.toml").write_text('[bearing]\nbase = "6204"\nn_balls = 7\n')
    monkeypatch.chdir(tmp_path)  # not the sidecar's folder
    s = read_signal(Path("sub") / "rec.csv")
    assert s.metadata["format"] == "text"
    bearing, why = recording_bearing(s.metadata)
    assert bearing.n_balls == 7 and "sidecar" in why


@pytest.mark.data
def test_fan_end_file_and_the_bearing_it_names(tmp_path):
    """A CWRU fan-end fault file ("12k_Fan_End_...") opens on its FE channel, on the 6203-2RS;
    drive-end channels name the 6205-2RS, MFPT, IMS and simulation files their own bearing."""
    from thermobearing.model.catalogue import BEARINGS, recording_bearing
    from thermobearing.model.config import to_toml
    from thermobearing.model.params import preset, with_overrides
    raw = scipy.io.loadmat(DATA / "cwru" / "105.mat")
    x = raw["X105_DE_time"][:4000]
    p = tmp_path / "12k_Fan_End_IR007_0_278.mat"
    scipy.io.savemat(p, {"X278_DE_time": x, "X278_FE_time": 2 * x, "X278_BA_time": 3 * x, "X278RPM": 1797})
    s = read_signal(p)
    assert s.channel == "X278_FE_time" and recording_bearing(s.metadata, s.channel)[0] == BEARINGS["6203-2RS"]
    s = read_signal(p, channel="BA")  # the file name says the faulted bearing is at the fan end
    assert recording_bearing(s.metadata, s.channel)[0] == BEARINGS["6203-2RS"]
    s = read_signal(p, channel="DE")
    assert recording_bearing(s.metadata, s.channel)[0] == BEARINGS["6205-2RS"]
    assert recording_bearing(read_signal(DATA / "mfpt" / "OuterRaceFault_vload_1.mat").metadata)[0] == BEARINGS["MFPT"]
    ims = read_signal(DATA / "ims" / "1st_test_2003.10.22.12.06.24.txt")
    assert recording_bearing(ims.metadata)[0] == BEARINGS["ZA-2115"]
    run = with_overrides(preset(), {"bearing.n_balls": 11})
    assert recording_bearing({"format": "netcdf", "attrs": {"config_toml": to_toml(run)}})[0] == run.bearing
    assert recording_bearing({"format": "wav"}) is None


def test_a_renamed_fan_end_record_opens_on_the_faulted_bearing(tmp_path, capsys):
    """The contents, not the name, say which bearing a CWRU record's fault is on: a fan-end fault
    record (270-318) saved as ``rec.mat`` opens on its FE channel and the 6203-2RS, a drive-end
    record on DE and the 6205-2RS; the CLI says why and which other channels the file holds."""
    from thermobearing.cli import main
    from thermobearing.model.catalogue import BEARINGS, recording_bearing
    x = np.random.default_rng(0).standard_normal((12000, 1))
    for rec, want, bearing in ((302, "X302_FE_time", "6203-2RS"), (105, "X105_DE_time", "6205-2RS")):
        p = tmp_path / f"rec{rec}" / "rec.mat"
        p.parent.mkdir()
        scipy.io.savemat(p, {f"X{rec}_DE_time": x, f"X{rec}_FE_time": x, f"X{rec}_BA_time": x, f"X{rec}RPM": 1797})
        s = read_signal(p)
        assert s.channel == want and recording_bearing(s.metadata, s.channel)[0] == BEARINGS[bearing]
        assert read_signal(p, channel="DE").channel == f"X{rec}_DE_time"
        assert main(["diagnose", str(p)]) == 0
        out = capsys.readouterr().out
        assert f"channel {want} (" in out and "also in the file" in out
    assert "fan-end fault record 302" in read_signal(tmp_path / "rec302" / "rec.mat").metadata["channel_source"]


@pytest.mark.data
@pytest.mark.parametrize("entry", _files("mfpt"), ids=lambda e: e["file"])
def test_mfpt_real(entry):
    s = read_signal(DATA / "mfpt" / entry["file"])
    assert s.n_samples == entry["n_samples"] == 146484
    assert s.fs_Hz == entry["sampling_rate_hz"]
    assert s.speed_rpm == entry["speed_rpm"] == 1500
    assert s.unit == "g" and s.metadata["format"] == "mfpt-mat"
    assert s.metadata["load_lbs"] == entry["load_lbs"]


@pytest.mark.data
def test_ims_real():
    entry = _files("ims")[0]
    path = DATA / "ims" / entry["file"]
    s = read_signal(path)
    assert s.n_samples == entry["n_samples"] and s.fs_Hz == entry["sampling_rate_hz"]
    assert s.speed_rpm == entry["speed_rpm"] and s.channel == "ch1"
    table = np.loadtxt(path)
    for ch, col in (("ch5", 4), (4, 4), ("7", 7), ("CH8", 7)):
        np.testing.assert_array_equal(read_signal(path, channel=ch).samples, table[:, col])
    assert "ch8" in _one_line_error(path=path, channel="ch9")


# ------------------------------------------------------------------------------ other formats
def test_wav_counts_and_sensitivity(tmp_path):
    x = (np.sin(np.arange(8000) / 7.0) * 12000).astype(np.int16)
    p = tmp_path / "a.wav"
    scipy.io.wavfile.write(p, 25600, x)
    s = read_signal(p)
    assert s.unit == "counts" and s.fs_Hz == 25600
    np.testing.assert_array_equal(s.samples, x.astype(float))   # never normalised
    g = read_signal(p, sensitivity=1e-3)
    assert g.unit == "g" and g.samples.max() == pytest.approx(x.max() * 1e-3)
    assert read_signal(p, sensitivity=0.01, unit="m/s^2").unit == "m/s^2"
    for bad in (0, float("nan"), "x"):
        assert "sensitivity" in _one_line_error(path=p, sensitivity=bad)


def test_wav_float_stereo(tmp_path):
    x = np.stack([np.sin(np.arange(4000) / 5.0), 0.5 * np.cos(np.arange(4000) / 3.0)], axis=1).astype(np.float32)
    p = tmp_path / "b.wav"
    scipy.io.wavfile.write(p, 48000, x)
    s = read_signal(p, channel="ch2")
    assert s.unit == "FS" and s.channel == "ch2"
    np.testing.assert_allclose(s.samples, x[:, 1])


def test_csv_with_sidecar(tmp_path):
    x = np.random.default_rng(0).standard_normal((3000, 2))
    p = tmp_path / "rec.csv"
    np.savetxt(p, x, delimiter=",", header="acc_x,acc_y", comments="")
    assert "sampling rate" in _one_line_error(path=p)
    (tmp_path / "rec.csv.json").write_text(json.dumps({"fs_Hz": 10000, "unit": "m/s^2", "speed_rpm": 1200, "channel": "acc_y",
                                                      "site": "pump 3"}))
    s = read_signal(p)
    assert (s.fs_Hz, s.unit, s.speed_rpm, s.channel) == (10000, "m/s^2", 1200, "acc_y")
    assert s.metadata["site"] == "pump 3"
    np.testing.assert_allclose(s.samples, x[:, 1])
    o = read_signal(p, channel="acc_x", fs_Hz=5000, speed_rpm=900)
    assert (o.fs_Hz, o.speed_rpm, o.channel) == (5000, 900, "acc_x")


def test_csv_time_column_and_plain_txt(tmp_path):
    t = np.arange(2000) / 8000.0
    p = tmp_path / "t.csv"
    np.savetxt(p, np.column_stack([t, np.sin(t * 900)]), delimiter=",", header="time,accel", comments="")
    s = read_signal(p)
    assert s.fs_Hz == pytest.approx(8000, rel=1e-6) and s.channel == "accel"
    q = tmp_path / "one.txt"
    np.savetxt(q, np.sin(np.arange(1000) / 3.0))
    assert read_signal(q, fs_Hz=1000).n_samples == 1000


def test_netcdf_simulation(tmp_path):
    import xarray as xr
    n = 5000
    ds = xr.Dataset({"pedestal_acceleration": ("time", np.sin(np.arange(n) / 4.0), {"units": "m/s^2"}),
                     "omega_o": ("time", np.linspace(-1, -2, n), {"units": "rad/s"})},
                    coords={"time": ("time", np.arange(n) / 2500.0, {"units": "s"})},
                    attrs={"operating.speed_rpm": 2400.0, "operating.temperature_K": 600.0})
    p = tmp_path / "run.nc"
    ds.to_netcdf(p, engine="h5netcdf")
    s = read_signal(p)
    assert s.fs_Hz == pytest.approx(2500) and s.speed_rpm == 2400 and s.unit == "m/s^2"
    assert s.channel == "pedestal_acceleration" and s.metadata["attrs"]["operating.temperature_K"] == 600
    assert read_signal(p, channel="omega_o").unit == "rad/s"
    assert "nope" in _one_line_error(path=p, channel="nope")
    # simulate() prefixes its parameters with "param."
    ds.attrs = {"param.operating.speed_rpm": 1800.0, "param.operating.temperature_K": 100.0, "mean_omega_o_rpm": -2.0}
    q = tmp_path / "sim.nc"
    ds.to_netcdf(q, engine="h5netcdf")
    s = read_signal(q)
    assert s.speed_rpm == 1800 and s.fs_Hz == 2500 and s.metadata["temperature_K"] == 100
    assert s.metadata["mean_omega_o_rpm"] == -2.0
    ds["time"] = ("time", np.r_[0.0, np.cumsum(np.full(n - 1, 4e-4)) ** 1.01], {"units": "s"})
    ds.to_netcdf(tmp_path / "nonuniform.nc", engine="h5netcdf")
    assert "uniform" in _one_line_error(path=tmp_path / "nonuniform.nc")


# ----------------------------------------------------------------------------------- failures
def test_missing_and_empty(tmp_path):
    assert "does not exist" in _one_line_error(path=tmp_path / "nope.mat")
    (tmp_path / "empty.mat").write_bytes(b"")
    assert "empty" in _one_line_error(path=tmp_path / "empty.mat")
    assert "regular file" in _one_line_error(path=tmp_path)


@pytest.mark.data
@pytest.mark.parametrize("name", ["cwru/105.mat", "mfpt/InnerRaceFault_vload_1.mat"])
@pytest.mark.parametrize("keep", [0.001, 0.3, 0.9])
def test_truncated_mat(tmp_path, name, keep):
    raw = (DATA / name).read_bytes()
    p = tmp_path / Path(name).name
    p.write_bytes(raw[: int(len(raw) * keep)])
    _one_line_error(path=p)


@pytest.mark.data
def test_corrupt_files(tmp_path):
    src = (DATA / "cwru" / "105.mat").read_bytes()
    bad = bytearray(src)
    bad[200:4000] = b"\xff" * 3800
    (tmp_path / "c.mat").write_bytes(bytes(bad))
    _one_line_error(path=tmp_path / "c.mat")
    (tmp_path / "junk.mat").write_bytes(b"this is not a mat file at all" * 20)
    _one_line_error(path=tmp_path / "junk.mat")
    (tmp_path / "junk.wav").write_bytes(b"RIFF\x00\x00" + b"\x01" * 50)
    _one_line_error(path=tmp_path / "junk.wav")
    (tmp_path / "junk.nc").write_bytes(b"\x89HDF\r\n\x1a\n" + b"\x00" * 100)
    _one_line_error(path=tmp_path / "junk.nc")
    (tmp_path / "bin.xyz").write_bytes(b"\x00\x01\x02" * 100)
    assert "unknown file format" in _one_line_error(path=tmp_path / "bin.xyz")


@pytest.mark.data
def test_truncated_ims_and_text(tmp_path):
    src = DATA / "ims" / "1st_test_2003.10.22.12.06.24.txt"
    text = src.read_text()
    p = tmp_path / "cut.txt"
    p.write_text(text[: len(text) // 2 + 7])   # cut mid-row: ragged last row
    assert "truncated" in _one_line_error(path=p, fs_Hz=20000)
    named = tmp_path / src.name
    named.write_text("".join(text.splitlines(keepends=True)[:20000]))   # cut at a row boundary
    assert "20480" in _one_line_error(path=named)
    q = tmp_path / "words.csv"
    q.write_text("a,b\n1,2\n3,x\n" + "4,5\n" * 300)
    assert "not numeric" in _one_line_error(path=q, fs_Hz=100)


def test_nan_inf_and_short(tmp_path):
    x = np.sin(np.arange(1000) / 3.0)
    x[17] = np.nan
    scipy.io.savemat(tmp_path / "nan.mat", {"v": x, "fs": 1000.0})
    assert "index 17" in _one_line_error(path=tmp_path / "nan.mat")
    x[17] = np.inf
    scipy.io.savemat(tmp_path / "inf.mat", {"v": x, "fs": 1000.0})
    assert "NaN/inf" in _one_line_error(path=tmp_path / "inf.mat")
    scipy.io.savemat(tmp_path / "short.mat", {"v": np.arange(10.0), "fs": 1000.0})
    assert "too short" in _one_line_error(path=tmp_path / "short.mat")
    scipy.io.savemat(tmp_path / "flat.mat", {"v": np.zeros(1000), "fs": 1000.0})
    assert "constant" in _one_line_error(path=tmp_path / "flat.mat")


def test_generic_mat_and_dtype(tmp_path):
    scipy.io.savemat(tmp_path / "g.mat", {"acc": np.sin(np.arange(2000) / 3.0), "fs": 5000.0})
    s = read_signal(tmp_path / "g.mat")
    assert s.fs_Hz == 5000 and s.channel == "acc"
    scipy.io.savemat(tmp_path / "two.mat", {"a": np.arange(500.0), "b": np.arange(500.0)})
    assert "several vectors" in _one_line_error(path=tmp_path / "two.mat", fs_Hz=100)
    assert read_signal(tmp_path / "two.mat", channel="b", fs_Hz=100).channel == "b"
    scipy.io.savemat(tmp_path / "str.mat", {"a": "hello"})
    _one_line_error(path=tmp_path / "str.mat", fs_Hz=100)
    scipy.io.savemat(tmp_path / "cplx.mat", {"a": np.arange(500.0) * 1j})
    assert "dtype" in _one_line_error(path=tmp_path / "cplx.mat", channel="a", fs_Hz=100)


@pytest.mark.data
@pytest.mark.parametrize("fs", [0, -12000, float("nan"), float("inf"), 1e12, "fast"])
def test_bad_fs(fs):
    assert "fs_Hz" in _one_line_error(path=DATA / "cwru" / "105.mat", fs_Hz=fs)


@pytest.mark.data
def test_overrides_and_missing_variable(tmp_path):
    s = read_signal(DATA / "cwru" / "105.mat", fs_Hz=48000, speed_rpm=1800)
    assert (s.fs_Hz, s.speed_rpm, s.metadata["fs_source"]) == (48000, 1800, "override")
    assert "rpm" in _one_line_error(path=DATA / "cwru" / "105.mat", speed_rpm=-5)
    shutil.copy(DATA / "mfpt" / "OuterRaceFault_vload_1.mat", tmp_path / "o.mat")
    assert "gs" in _one_line_error(path=tmp_path / "o.mat", channel="DE")


def test_signal_in_memory():
    s = Signal(np.arange(100.0) % 7, fs_Hz=1000.0, unit="g", channel="x", speed_rpm=600)
    assert s.duration_s == pytest.approx(0.1) and s.shaft_Hz == 10 and s.time_s[-1] == pytest.approx(0.099)
    with pytest.raises(InputError):
        Signal(np.array([1.0, np.nan]), fs_Hz=10.0)
    with pytest.raises(InputError):
        Signal(np.arange(5.0), fs_Hz=0.0)


def _mat73(path, variables: dict, structs: dict | None = None) -> None:
    """A MATLAB v7.3 file as MATLAB writes it: HDF5 with a 512-byte user block holding the text
    header, column-major data (dimensions reversed), MATLAB_class attributes, char arrays as uint16."""
    import h5py

    def put(group, name, value):
        if isinstance(value, str):
            ds = group.create_dataset(name, data=np.array([[ord(c)] for c in value], dtype=np.uint16))
            ds.attrs["MATLAB_class"] = np.bytes_("char")
        else:
            a = np.atleast_2d(np.asarray(value, dtype=float))
            ds = group.create_dataset(name, data=a.T.copy())  # HDF5 sees MATLAB's (n, 1) as (1, n)
            ds.attrs["MATLAB_class"] = np.bytes_("double")

    with h5py.File(path, "w", userblock_size=512) as f:
        for k, v in variables.items():
            put(f, k, np.asarray(v).reshape(-1, 1) if np.ndim(v) == 1 else v)
        for name, fields in (structs or {}).items():
            g = f.create_group(name)
            g.attrs["MATLAB_class"] = np.bytes_("struct")
            for k, v in fields.items():
                put(g, k, np.asarray(v).reshape(-1, 1) if np.ndim(v) == 1 else v)
    with open(path, "r+b") as f:
        f.write(b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Tue Dec 15 12:00:00 2026 HDF5 schema 1.00 .".ljust(116))
        f.write(b"\x00" * 8 + b"\x00\x02IM")


def test_mat73_files_read_like_v5(tmp_path):
    """v7.3 (HDF5) files give the same Signal as the v5 file with the same variables."""
    x = np.sin(np.arange(5000) / 7.0)
    v5, v73 = tmp_path / "105.mat", tmp_path / "v73" / "105.mat"
    v73.parent.mkdir()
    scipy.io.savemat(v5, {"X105_DE_time": x.reshape(-1, 1), "X105_FE_time": 2 * x.reshape(-1, 1), "X105RPM": 1797.0})
    _mat73(v73, {"X105_DE_time": x, "X105_FE_time": 2 * x, "X105RPM": 1797.0})
    for channel in (None, "FE"):
        a, b = read_signal(v5, channel=channel), read_signal(v73, channel=channel)
        assert (a.channel, a.fs_Hz, a.speed_rpm, a.unit) == (b.channel, b.fs_Hz, b.speed_rpm, b.unit)
        np.testing.assert_array_equal(a.samples, b.samples)
    mfpt = tmp_path / "outer.mat"
    _mat73(mfpt, {}, {"bearing": {"gs": x, "sr": 48828.0, "rate": 25.0, "load": "150"}})
    s = read_signal(mfpt)
    assert (s.fs_Hz, s.speed_rpm, s.metadata["load_lbs"], s.n_samples) == (48828.0, 1500.0, 150.0, 5000)
    np.testing.assert_array_equal(s.samples, x)
    broken = tmp_path / "broken.mat"
    broken.write_bytes(v73.read_bytes()[:3000])
    assert "v7.3" in _one_line_error(path=broken)
