"""One spelling per concept (thermobearing.renames): the new spellings work end to end, the old ones
still work with a one-line notice naming the new one, and both at once are a one-line error."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from thermobearing import datasets
from thermobearing.cli import build_parser, main
from thermobearing.diagnosis.creep import estimate_creep, fault_multiples
from thermobearing.errors import InputError
from thermobearing.model.catalogue import get_bearing
from thermobearing.renames import RenamedWarning

PAPER = get_bearing("paper2021")
FR, FO, FS = 40.0, -1.0, 5000.0  # shaft 2400 rpm, outer ring creeping backward at 60 rpm


def _creep_record(duration_s=6.0, seed=0, fs=FS, fr=FR, fo=FO):
    """Outer-race resonance bursts at m_O (f_r - f_o), projected by the turning ring (as in test_creep)."""
    rng = np.random.default_rng(seed)
    fd = fault_multiples(PAPER)["outer"] * (fr - fo)
    n = int(fs * duration_s)
    x = np.zeros(n)
    tk = np.arange(0.01, duration_s - 0.01, 1.0 / fd)
    np.add.at(x, np.round(tk * fs).astype(int), np.cos(2 * np.pi * fo * tk + 0.3))
    th = np.arange(int(0.01 * fs)) / fs
    x = np.convolve(x, np.exp(-th / 2e-3) * np.sin(2 * np.pi * 1600 * th))[:n]
    return x + 0.5 * x.std() * rng.standard_normal(n)


@pytest.fixture(scope="module")
def creep_csv(tmp_path_factory):
    f = tmp_path_factory.mktemp("creep") / "rec.csv"
    np.savetxt(f, _creep_record(), fmt="%.6g")
    return str(f)


@pytest.fixture(scope="module")
def noise_csv(tmp_path_factory):
    f = tmp_path_factory.mktemp("noise") / "rec.csv"
    f.write_text("\n".join(f"{v:.6f}" for v in np.random.default_rng(1).standard_normal(30000)))
    return str(f)


def run(capsys, argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def new_and_old(capsys, new_argv, old_argv, notices):
    """Both command lines succeed with the same JSON; the old one prints exactly the notices."""
    code, out_new, err_new = run(capsys, new_argv)
    assert code == 0 and err_new == "", err_new
    code, out_old, err_old = run(capsys, old_argv)
    assert code == 0, err_old
    lines = err_old.splitlines()
    assert len(lines) == len(notices), err_old
    for line, (old, new) in zip(lines, notices):
        assert line == f"warning: {old} is deprecated: use {new}"
    return json.loads(out_new), json.loads(out_old)


def refused_both(capsys, argv, *values):
    """Exit 2, one line on stderr naming both spellings and both values, no traceback."""
    code, out, err = run(capsys, argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("error: ") and "Traceback" not in err, err
    for v in values:
        assert v in err, err
    return err


# --- the shaft speed: speed_rpm / --speed-rpm --------------------------------------------------

def test_frequencies_speed_rpm(capsys):
    new, old = new_and_old(capsys, ["frequencies", "--bearing", "6205-2RS", "--speed-rpm", "1797", "--json"],
                           ["frequencies", "--bearing", "6205-2RS", "--rpm", "1797", "--json"],
                           [("--rpm", "--speed-rpm")])
    assert new == old and new["speed_rpm"] == 1797.0 and "rpm" not in new
    # CWRU's published BPFI multiple for the 6205 drive-end bearing: 5.4152 x the shaft rate
    assert new["fixed"]["bpfi_Hz"] == pytest.approx(5.4152 * 1797 / 60, rel=1e-4)
    err = refused_both(capsys, ["frequencies", "--speed-rpm", "1797", "--rpm", "1800"],
                       "--speed-rpm", "--rpm", "1797", "1800")
    assert "give only --speed-rpm" in err


def test_frequencies_needs_a_speed(capsys):
    code, _, err = run(capsys, ["frequencies", "--bearing", "6205-2RS"])
    assert code == 2 and err.count("\n") == 1 and "--speed-rpm is required" in err


def test_diagnose_speed_rpm_and_set(capsys, noise_csv):
    base = ["diagnose", noise_csv, "--fs-Hz", "12000", "--bearing", "6205-2RS", "--json"]
    new, old = new_and_old(capsys, base + ["--speed-rpm", "1797", "--set", "threshold_dB=12"],
                           base + ["--rpm", "1797", "--setting", "threshold_dB=12"],
                           [("--rpm", "--speed-rpm"), ("--setting", "--set")])
    assert new["speed_rpm"] == old["speed_rpm"] == 1797.0 and "rpm" not in new
    assert new["settings"]["threshold_dB"] == old["settings"]["threshold_dB"] == 12.0
    assert (new["verdict"], new["level"], new["scores"]) == (old["verdict"], old["level"], old["scores"])
    # the shaft line sets the search: the fault frequencies follow the speed given
    assert new["frequencies"]["shaft_Hz"] == pytest.approx(1797 / 60)
    refused_both(capsys, base + ["--speed-rpm", "1797", "--rpm", "1750"], "--speed-rpm", "--rpm", "1797", "1750")
    refused_both(capsys, base + ["--speed-rpm", "1797", "--set", "threshold_dB=12", "--setting", "threshold_dB=13"],
                 "--set", "--setting", "threshold_dB=12", "threshold_dB=13")


def test_sidecar_key_rpm_is_read_with_a_notice(capsys, tmp_path, noise_csv):
    rec = tmp_path / "rec.csv"
    rec.write_text(open(noise_csv).read())
    side = tmp_path / "rec.csv.json"
    side.write_text(json.dumps({"fs_Hz": 12000, "speed_rpm": 1797, "bearing": "6205-2RS"}))
    code, out, err = run(capsys, ["diagnose", rec, "--json"])
    assert code == 0 and err == "" and json.loads(out)["speed_rpm"] == 1797.0
    side.write_text(json.dumps({"fs_Hz": 12000, "rpm": 1797, "bearing": "6205-2RS"}))
    code, out, err = run(capsys, ["diagnose", rec, "--json"])
    assert code == 0 and json.loads(out)["speed_rpm"] == 1797.0
    assert err.count("\n") == 1 and "key 'rpm' is deprecated" in err and "use 'speed_rpm'" in err
    side.write_text(json.dumps({"fs_Hz": 12000, "rpm": 1797, "speed_rpm": 1750, "bearing": "6205-2RS"}))
    refused_both(capsys, ["diagnose", rec], "speed_rpm = 1750", "rpm = 1797")


def test_creep_speed_rpm_and_confidence_level(capsys, creep_csv):
    base = ["creep", creep_csv, "--fs-Hz", FS, "--bearing", "paper2021", "--slip", "0", "--json"]
    new, old = new_and_old(capsys, base + ["--speed-rpm", "2400", "--speed-rpm-std", "0.5", "--confidence-level", "0.95"],
                           base + ["--rpm", "2400", "--rpm-std", "0.5", "--level", "0.95"],
                           [("--rpm", "--speed-rpm"), ("--rpm-std", "--speed-rpm-std"),
                            ("--level", "--confidence-level")])
    assert new == old
    assert (new["speed_rpm"], new["speed_rpm_std"], new["confidence_level"]) == (2400.0, 0.5, 0.95)
    assert new["speed_rpm_source"] == "--speed-rpm"
    # where a value came from is the option that gave it, as diagnose says (was "given")
    assert (new["bearing_source"], new["slip_source"]) == ("--bearing", "--slip")
    for gone in ("level", "shaft_rpm", "shaft_std_rpm", "shaft_source", "rpm"):
        assert gone not in new
    # the record was made creeping at 60 f_o = -60 rpm: the estimate finds it
    assert new["combined"]["outer_rpm"] == pytest.approx(60 * FO, abs=1.0) and new["verdict"] == "creeping"
    refused_both(capsys, base + ["--speed-rpm", "2400", "--rpm", "2400"], "--speed-rpm", "--rpm")
    refused_both(capsys, base + ["--confidence-level", "0.9", "--level", "0.95"],
                 "--confidence-level", "--level", "0.9", "0.95")


def test_thermometry_spin_law_and_confidence_level(capsys, creep_csv):
    base = ["thermometry", creep_csv, "--fs-Hz", FS, "--bearing", "paper2021", "--slip", "0", "--json"]
    new, old = new_and_old(capsys, base + ["--spin-law", "tables", "--speed-rpm", "2400", "--confidence-level", "0.8"],
                           base + ["--law", "tables", "--rpm", "2400", "--level", "0.8"],
                           [("--rpm", "--speed-rpm"), ("--level", "--confidence-level"), ("--law", "--spin-law")])
    assert new == old
    th = new["thermometry"]
    assert th["confidence_level"] == 0.8 and "level" not in th and th["low_K"] < th["temperature_K"] < th["high_K"]
    # the law used is spin_law, as in diagnose and frequencies, with tables' fitted c_s (docs/model.rst §10)
    assert th["spin_law"]["name"] == "tables" and th["spin_law"]["coefficient"] == pytest.approx(6.3138) and "law" not in th
    # backward creep reads as a temperature above the 100 K reference of the fit
    assert th["temperature_K"] > 100.0 and not th["below_reference"]
    refused_both(capsys, base + ["--spin-law", "tables", "--law", "rolling"], "--spin-law", "--law", "tables", "rolling")
    code, _, err = run(capsys, base)
    assert code == 2 and err.count("\n") == 1 and "--spin-law is required" in err


def test_calibrate_spin_law_out(capsys, tmp_path):
    code, _, err = run(capsys, ["calibrate", "table5", "--spin-law-out", tmp_path / "new.toml"])
    assert code == 0 and err == ""
    code, _, err = run(capsys, ["calibrate", "table5", "--law-out", tmp_path / "old.toml"])
    assert code == 0 and err == "warning: --law-out is deprecated: use --spin-law-out\n"
    assert (tmp_path / "new.toml").read_text() == (tmp_path / "old.toml").read_text()
    refused_both(capsys, ["calibrate", "table5", "--spin-law-out", tmp_path / "a.toml", "--law-out", tmp_path / "b.toml"],
                 "a.toml", "b.toml")
    assert not (tmp_path / "a.toml").exists() and not (tmp_path / "b.toml").exists()


def test_calibrate_confidence_level(capsys):
    new, old = new_and_old(capsys, ["calibrate", "table5", "--confidence-level", "0.95", "--json"],
                           ["calibrate", "table5", "--level", "0.95", "--json"], [("--level", "--confidence-level")])
    assert new == old and new["confidence_level"] == 0.95 and "level" not in new
    narrow = json.loads(run(capsys, ["calibrate", "table5", "--confidence-level", "0.5", "--json"])[1])
    # a lower confidence level gives a narrower interval around the same c_s
    assert narrow["spin_law"]["coefficient"] == new["spin_law"]["coefficient"]
    assert narrow["high"] - narrow["low"] < new["high"] - new["low"]
    refused_both(capsys, ["calibrate", "table5", "--confidence-level", "0.9", "--level", "0.95"], "0.9", "0.95")


def test_calibration_spec_record_keys(tmp_path):
    from thermobearing.calibrate.spec import load

    def spec(point):
        f = tmp_path / "cal.toml"
        f.write_text('[calibrate]\nkind = "spin-law"\n\n'
                     + "".join(f'[[point]]\nrecord = "r{i}.csv"\ntemperature_K = {t}\n{point}\n'
                               for i, t in enumerate((300, 400))))
        return load(f)

    s = spec("speed_rpm = 2400\nspeed_rpm_std = 1.0")
    assert [(p["speed_rpm"], p["speed_rpm_std"]) for *_, p in s.record_points] == [(2400, 1.0)] * 2
    with pytest.warns(RenamedWarning) as rec:
        old = spec("rpm = 2400\nrpm_std = 1.0")
    messages = {str(w.message).replace(str(tmp_path / "cal.toml"), "cal.toml") for w in rec}
    assert messages == {f"key {o!r} is deprecated (cal.toml: point {i}): use {n!r}"
                        for i in (1, 2) for o, n in (("rpm", "speed_rpm"), ("rpm_std", "speed_rpm_std"))}
    assert [(p["speed_rpm"], p["speed_rpm_std"]) for *_, p in old.record_points] == [(2400, 1.0)] * 2
    with pytest.raises(InputError, match="speed_rpm = 2400 and rpm = 2401 are both given") as e:
        spec("speed_rpm = 2400\nrpm = 2401")
    assert "\n" not in str(e.value)


def test_old_flags_are_hidden_from_help():
    sub = build_parser()._subparsers._group_actions[0].choices
    hidden = {"diagnose": ("--rpm", "--setting"), "creep": ("--rpm", "--rpm-std", "--level"),
              "thermometry": ("--rpm", "--level", "--law"), "frequencies": ("--rpm",),
              "calibrate": ("--level", "--law-out")}
    shown = {"diagnose": ("--speed-rpm", "--set"), "creep": ("--speed-rpm", "--speed-rpm-std", "--confidence-level"),
             "thermometry": ("--speed-rpm", "--confidence-level", "--spin-law"), "frequencies": ("--speed-rpm",),
             "calibrate": ("--confidence-level", "--spin-law-out")}
    for cmd, flags in hidden.items():
        text = sub[cmd].format_help()
        for flag in flags:
            assert f"{flag} " not in text and f"{flag}\n" not in text, (cmd, flag)
        for flag in shown[cmd]:
            assert flag in text, (cmd, flag)


def test_registry_spells_the_shaft_speed_speed_rpm():
    files = [f for d in datasets.registry().values() for f in d["files"]]
    with_speed = [f for f in files if "speed_rpm" in f]
    assert len(with_speed) >= 30 and all(math.isfinite(f["speed_rpm"]) and f["speed_rpm"] > 0 for f in with_speed)
    assert not [f["file"] for f in files if {"rpm", "rpm_source", "rpm_nominal_for_load"} & set(f)]


# --- the Python API --------------------------------------------------------------------------

def test_api_keywords_and_attributes():
    from thermobearing import bearing_frequencies, diagnose, outer_spin_rpm
    from thermobearing.io.readers import Signal

    x = np.random.default_rng(2).standard_normal(24000)
    d = diagnose(x, 12000.0, bearing="6205-2RS", speed_rpm=1797)
    with pytest.warns(RenamedWarning, match=r"diagnose\(rpm=\) is deprecated: use speed_rpm="):
        d_old = diagnose(x, 12000.0, bearing="6205-2RS", rpm=1797)
    assert (d_old.verdict, d_old.scores, d_old.speed_rpm) == (d.verdict, d.scores, 1797.0)
    assert d.to_dict()["speed_rpm"] == 1797.0
    with pytest.warns(DeprecationWarning, match=r"Diagnosis\.rpm is deprecated"):
        assert d.rpm == 1797.0
    with pytest.raises(InputError, match="speed_rpm = 1797 and rpm = 1800 are both given") as e:
        diagnose(x, 12000.0, bearing="6205-2RS", speed_rpm=1797, rpm=1800)
    assert "\n" not in str(e.value)

    ref = bearing_frequencies("6205-2RS", 1797, -20)
    with pytest.warns(RenamedWarning):
        assert bearing_frequencies("6205-2RS", rpm=1797, outer_rpm=-20) == ref
    with pytest.raises(InputError, match="both given"):
        bearing_frequencies("6205-2RS", 1797, rpm=1797)
    with pytest.warns(RenamedWarning, match=r"outer_spin_rpm\(shaft_rpm=\)"):
        assert outer_spin_rpm("rolling", shaft_rpm=2400.0, temperature_K=600.0) == \
            outer_spin_rpm("rolling", 2400.0, 600.0)

    with pytest.warns(RenamedWarning, match=r"Signal\(rpm=\) is deprecated"):
        s = Signal(np.arange(100.0) % 7, fs_Hz=1000.0, rpm=600)
    assert s.speed_rpm == 600.0 and s.shaft_Hz == 10.0
    with pytest.warns(RenamedWarning, match=r"Signal\.rpm is deprecated: use Signal\.speed_rpm"):
        assert s.rpm == 600.0


def test_api_creep_keywords_and_attributes():
    x = _creep_record(duration_s=3.0, seed=4)
    r = estimate_creep(x, FS, bearing=PAPER, speed_rpm=2400.0, speed_rpm_std=0.2, confidence_level=0.8, slip=0.0)
    with pytest.warns(RenamedWarning) as rec:
        old = estimate_creep(x, fs=FS, bearing=PAPER, rpm=2400.0, rpm_std=0.2, level=0.8, slip=0.0)
    assert sorted(str(w.message).split(" is")[0] for w in rec) == [
        "estimate_creep(fs=)", "estimate_creep(level=)", "estimate_creep(rpm=)", "estimate_creep(rpm_std=)"]
    assert old.to_dict() == r.to_dict()
    assert (r.speed_rpm, r.speed_rpm_std, r.confidence_level) == (2400.0, 0.2, 0.8)
    for name, new in (("shaft_rpm", "speed_rpm"), ("shaft_std_rpm", "speed_rpm_std"), ("shaft_source", "speed_rpm_source"),
                      ("level", "confidence_level")):
        with pytest.warns(RenamedWarning, match=rf"CreepResult\.{name} is deprecated: use CreepResult\.{new}"):
            assert getattr(r, name) == getattr(r, new)
    with pytest.raises(InputError, match="fs_Hz = 5000.0 and fs = 5000.0 are both given"):
        estimate_creep(x, FS, fs=FS, bearing=PAPER, speed_rpm=2400.0)
    with pytest.raises(InputError, match="confidence_level = 0.9 and level = 0.8 are both given"):
        estimate_creep(x, FS, bearing=PAPER, speed_rpm=2400.0, confidence_level=0.9, level=0.8)


# --- the outer-ring spin law: spin_law in every JSON, result and law file -----------------------

def test_spin_law_is_one_key_in_every_json(capsys):
    """calibrate and thermometry wrote ``law``, diagnose and frequencies ``spin_law`` (with the law's
    name under ``law``, where calibrate and thermometry say ``name``)."""
    code, out, _ = run(capsys, ["calibrate", "table5", "--json"])
    cal = json.loads(out)
    assert code == 0 and "law" not in cal and cal["spin_law"]["name"] == "table5"
    assert cal["spin_law"]["coefficient"] > 0 and cal["low"] < cal["spin_law"]["coefficient"] < cal["high"]
    code, out, _ = run(capsys, ["frequencies", "--bearing", "paper2021", "--speed-rpm", "2400", "--temperature-K",
                                "600", "--spin-law", "tables", "--json"])
    f = json.loads(out)["spin_law"]
    assert code == 0 and f["name"] == "tables" and "law" not in f
    # n_o = -c_s n_i g / d_0 with the fitted c_s: 78.3 rpm backward at 600 K (docs/model.rst §10)
    assert f["outer_rpm"] == pytest.approx(-78.35, abs=0.01)


def test_law_file_table_spin_law_and_old_law(tmp_path):
    from thermobearing.diagnosis.spinlaw import law_constant, table5_fit

    fit = table5_fit()
    new = tmp_path / "new.toml"
    new.write_text(fit.spin_law.to_toml())
    assert new.read_text().startswith("[spin_law]\n")
    old = tmp_path / "old.toml"
    old.write_text(new.read_text().replace("[spin_law]", "[law]"))
    with pytest.warns(RenamedWarning, match=r"key 'law' is deprecated \(.*old.toml\): use 'spin_law'"):
        assert law_constant(str(old)) == law_constant(str(new)) == fit.spin_law
    both = tmp_path / "both.toml"
    both.write_text(new.read_text() + old.read_text())
    with pytest.raises(InputError, match="spin_law = .* and law = .* are both given") as e:
        law_constant(str(both))
    assert "\n" not in str(e.value)


def test_thermometry_reads_an_old_law_file_with_one_notice(capsys, tmp_path, creep_csv):
    from thermobearing.diagnosis.spinlaw import table5_fit

    law = tmp_path / "old.toml"
    law.write_text(table5_fit().spin_law.to_toml().replace("[spin_law]", "[law]"))
    code, out, err = run(capsys, ["thermometry", creep_csv, "--fs-Hz", FS, "--bearing", "paper2021", "--slip", "0",
                                  "--speed-rpm", "2400", "--spin-law", law, "--json"])
    assert code == 0 and err == f"warning: key 'law' is deprecated ({law}): use 'spin_law'\n"
    th = json.loads(out)["thermometry"]
    assert th["spin_law"]["name"] == "table5" and th["temperature_K"] > 100.0


def test_spin_law_attributes_and_keywords():
    from thermobearing.diagnosis.spin_source import recording_spin_law
    from thermobearing.diagnosis.spinlaw import LawConstant, table5_fit
    from thermobearing.diagnosis.thermometry import temperature_from_creep
    from thermobearing.model.params import preset
    from thermobearing.model.spin import spin_for_bearing

    fit = table5_fit()
    with pytest.warns(RenamedWarning, match=r"LawFit\.law is deprecated: use LawFit\.spin_law"):
        assert fit.law == fit.spin_law
    assert "law" not in fit.to_dict() and fit.to_dict()["spin_law"]["coefficient"] == fit.spin_law.coefficient
    est = spin_for_bearing("paper2021", 2400.0, 600.0, "tables")
    with pytest.warns(RenamedWarning, match=r"SpinEstimate\.law is deprecated: use SpinEstimate\.name"):
        assert est.law == est.name == "tables"
    law = LawConstant("t", 6.35, 0.0, "test")
    th = temperature_from_creep(-40.0, 0.0, 0.0, 2400.0, 0.0, spin_law=law, fit=preset())
    with pytest.warns(RenamedWarning, match=r"temperature_from_creep\(law=\) is deprecated: use spin_law="):
        old = temperature_from_creep(-40.0, 0.0, 0.0, 2400.0, 0.0, law=law, fit=preset())
    assert old == th and th.spin_law["coefficient"] == 6.35 and th.temperature_K > 300.0
    with pytest.warns(RenamedWarning, match=r"Thermometry\.law is deprecated: use Thermometry\.spin_law"):
        assert th.law == th.spin_law
    with pytest.raises(InputError, match="spin_law = .* and law = .* are both given"):
        temperature_from_creep(-40.0, 0.0, 0.0, 2400.0, 0.0, law, fit=preset(), law=law)
    from thermobearing.model.spin import outer_spin_rpm, spin_rpm_for, temperature_for_spin_K

    n_o = outer_spin_rpm(spin_law="tables", speed_rpm=2400.0, temperature_K=600.0)
    assert n_o == pytest.approx(-78.35, abs=0.01)  # the tables' law at 600 K (docs/model.rst §10)
    with pytest.warns(RenamedWarning, match=r"outer_spin_rpm\(law=\) is deprecated: use spin_law="):
        assert outer_spin_rpm(law="tables", speed_rpm=2400.0, temperature_K=600.0) == n_o
    with pytest.warns(RenamedWarning, match=r"temperature_for_spin_K\(law=\)"):
        assert temperature_for_spin_K(law="tables", speed_rpm=2400.0, outer_rpm=n_o) == pytest.approx(600.0, abs=1e-6)
    with pytest.warns(RenamedWarning, match=r"spin_for_bearing\(law=\)"):
        assert spin_for_bearing("paper2021", 2400.0, 600.0, law="tables") == est
    with pytest.warns(RenamedWarning, match=r"spin_rpm_for\(law=\)"):
        assert spin_rpm_for(preset(), 600.0, law="tables") == spin_rpm_for(preset(), 600.0, spin_law="tables")
    with pytest.raises(InputError, match="spin_law = 'tables' and law = 'rolling' are both given"):
        outer_spin_rpm("tables", 2400.0, 600.0, law="rolling")
    with pytest.warns(RenamedWarning, match=r"recording_spin_law\(law=\) is deprecated: use spin_law="):
        assert recording_spin_law({}, PAPER, 2400.0, 600.0, law="tables") == \
            recording_spin_law({}, PAPER, 2400.0, 600.0, spin_law="tables")


def test_the_measured_slip_of_a_diagnosis_is_apparent_slip():
    """``slip`` is a bound in Settings and in creep (the slip allowed); what the diagnosis measures
    (1 - ratio) is ``apparent_slip``, in the result and its JSON. The old attribute still reads, with
    a notice."""
    from test_diagnosis import FS as DFS, RPM, B6205, freqs, impulse_train
    from thermobearing.diagnosis.verdict import diagnose

    d = diagnose(impulse_train(freqs().bpfo_Hz * 0.99, snr=0.5, seed=3), DFS, bearing=B6205, speed_rpm=RPM)
    assert d.verdict == "outer" and abs(d.apparent_slip - 0.01) < 0.003
    with pytest.warns(RenamedWarning, match="Diagnosis.apparent_slip"):
        assert d.slip == d.apparent_slip
    out = d.to_dict()
    assert out["apparent_slip"] == d.apparent_slip and "slip" not in out
