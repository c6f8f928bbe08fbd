"""``thermobearing frequencies`` through ``thermobearing.cli.main`` (docs/diagnosis.rst §1)."""
from __future__ import annotations

import json

import pytest

from thermobearing.model.catalogue import get_bearing
from thermobearing.cli import main
from thermobearing.model.kinematics import bearing_frequencies, spin_law_rpm
from thermobearing.model.params import preset, with_overrides

from datafiles import need


def run_json(capsys, *args) -> dict:
    assert main(["frequencies", *args, "--json"]) == 0
    out = capsys.readouterr().out
    return json.loads(out)


def test_cwru_de_fixed_matches_published_multiples(capsys):
    r = run_json(capsys, "--bearing", "6205-2RS", "--speed-rpm", "1797")
    shaft = 1797 / 60
    assert r["shaft_Hz"] == pytest.approx(shaft)
    f = r["fixed"]
    assert f["outer_Hz"] == 0.0
    for key, published in (("bpfi_Hz", 5.4152), ("bpfo_Hz", 3.5848), ("ftf_Hz", 0.39828), ("bdf_Hz", 4.7135)):
        assert f[key] / shaft == pytest.approx(published, rel=5e-4)
    assert f["bsf_Hz"] == pytest.approx(f["bdf_Hz"] / 2)
    assert r["spinning"] is None and r["spin_factor"] is None


def test_outer_rpm_scales_defect_frequencies(capsys):
    r = run_json(capsys, "--bearing", "cwru-de", "--speed-rpm", "1797", "--outer-rpm", "-40")
    s, f = r["spinning"], r["fixed"]
    factor = 1 + 40 / 1797
    assert r["spin_factor"] == pytest.approx(factor)
    for key in ("bpfo_Hz", "bpfi_Hz", "bsf_Hz", "bdf_Hz"):
        assert s[key] == pytest.approx(f[key] * factor)
    expect = bearing_frequencies(get_bearing("6205-2RS"), 1797, -40)
    assert s["ftf_Hz"] == pytest.approx(expect.ftf_Hz)
    assert s["outer_Hz"] == pytest.approx(-40 / 60) and s["source"] == "--outer-rpm"


def test_steel_bearing_in_steel_housing_does_not_spin(capsys):
    # docs/model.rst §10: the laws act on the clearance growth of the actual materials.
    for law in ([], ["--spin-law", "tables"], ["--spin-law", "paper2021"]):
        r = run_json(capsys, "--bearing", "6205-2RS", "--speed-rpm", "1797", "--temperature-K", "600", *law)
        assert r["spinning"]["outer_rpm"] == 0.0 and r["spin_factor"] == 1.0
        assert r["spin_law"]["ring_material"] == r["spin_law"]["housing_material"] == "steel"
        assert "no spin" in r["spin_law"]["reason"]
    # An aluminium housing expands faster than the steel rings: the clearance opens, backward spin.
    r = run_json(capsys, "--bearing", "6205-2RS", "--speed-rpm", "1797", "--temperature-K", "400",
                 "--housing-material", "aluminium")
    assert r["spinning"]["outer_rpm"] < 0


def test_paper_bearing_spin_laws(capsys):
    r = run_json(capsys, "--bearing", "paper2021", "--speed-rpm", "2400", "--temperature-K", "600", "--spin-law", "rolling")
    # rigid rolling with a shaft-synchronous load: -n_i g(T) / d_0 = -2400 x 243.0 um / 47 mm
    assert r["spinning"]["outer_rpm"] == pytest.approx(-2400 * 243.01e-6 / 47e-3, rel=1e-3)
    assert r["spin_law"]["name"] == "rolling" and r["spin_law"]["coefficient"] == 1.0
    # --temperature-K alone: the default law is rolling, and the output says so
    r2 = run_json(capsys, "--bearing", "paper2021", "--speed-rpm", "2400", "--temperature-K", "600")
    assert r2["spinning"]["outer_rpm"] == r["spinning"]["outer_rpm"] and "default law" in r2["spin_law"]["reason"]
    # the tables' law (c_s fitted to Tables 3-4), under its earlier name too
    t = run_json(capsys, "--bearing", "paper2021", "--speed-rpm", "2400", "--temperature-K", "600", "--spin-law", "paper2021")
    law = float(spin_law_rpm(with_overrides(preset("paper2021"), temperature_K=600), 600))
    assert t["spin_law"]["name"] == "tables" and t["spinning"]["outer_rpm"] == pytest.approx(law)
    assert t["spinning"]["outer_rpm"] / r["spinning"]["outer_rpm"] == pytest.approx(t["spin_law"]["coefficient"])


def test_bearing_without_known_materials_is_refused_with_a_temperature(capsys, tmp_path):
    p = tmp_path / "mine.toml"
    p.write_text('[bearing]\nname = "mine"\nn_balls = 9\n')
    assert main(["frequencies", "--bearing", str(p), "--speed-rpm", "1797", "--temperature-K", "400"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err and "material is not known" in err
    # a given spin needs no materials
    assert run_json(capsys, "--bearing", str(p), "--speed-rpm", "1797", "--outer-rpm", "-5")["spinning"]["outer_rpm"] == -5


def test_harmonics_and_sidebands(capsys):
    r = run_json(capsys, "--bearing", "MFPT", "--speed-rpm", "1500", "--outer-rpm", "-30", "--harmonics", "4")
    for case in ("fixed", "spinning"):
        c = r[case]
        fam = c["families"]
        assert [h["order"] for h in fam["bpfi"]] == [1, 2, 3, 4]
        for h in fam["bpfi"]:
            assert h["Hz"] == pytest.approx(h["order"] * c["bpfi_Hz"])
            assert h["lower_Hz"] == [pytest.approx(h["Hz"] - 25.0)] and h["upper_Hz"] == [pytest.approx(h["Hz"] + 25.0)]
        for h in fam["bdf"]:
            assert h["Hz"] == pytest.approx(h["order"] * c["bdf_Hz"])
            assert h["upper_Hz"][0] - h["Hz"] == pytest.approx(abs(c["ftf_Hz"]))
    assert all(h["lower_Hz"] == [] for h in r["fixed"]["families"]["bpfo"])   # fixed ring: no BPFO sidebands
    for h in r["spinning"]["families"]["bpfo"]:
        assert h["Hz"] - h["lower_Hz"][0] == pytest.approx(0.5)                 # |f_o| = 30 rpm = 0.5 Hz


def test_table_output(capsys):
    assert main(["frequencies", "--bearing", "6205", "--speed-rpm", "1797", "--outer-rpm", "-40"]) == 0
    out = capsys.readouterr().out
    for word in ("FTF", "BPFO", "BPFI", "BSF", "BDF", "SKF 6205-2RS", "spinning", "+- f_shaft", "+- FTF"):
        assert word in out
    assert "162.18" in out          # BPFI at 1797 rpm, fixed ring


def test_custom_toml_bearing(tmp_path, capsys):
    p = tmp_path / "my.toml"
    p.write_text('[bearing]\nbase = "6205-2RS"\nname = "my 6205"\n')
    r = run_json(capsys, "--bearing", str(p), "--speed-rpm", "1797")
    assert r["bearing"]["name"] == "my 6205" and r["bearing"]["n_balls"] == 9


@pytest.mark.parametrize("args,needle", [
    (["--bearing", "nope", "--speed-rpm", "1797"], "unknown bearing 'nope'"),
    (["--speed-rpm", "0"], "--speed-rpm"),
    (["--speed-rpm", "-5"], "--speed-rpm"),
    (["--speed-rpm", "abc"], "--speed-rpm"),
    (["--speed-rpm", "nan"], "--speed-rpm"),
    (["--speed-rpm", "1797", "--spin-law", "paper2021"], "needs --temperature-K"),
    (["--speed-rpm", "1797", "--spin-law", "other", "--temperature-K", "300"], "--spin-law 'other'"),
    (["--speed-rpm", "1797", "--temperature-K", "300", "--housing-material", "wood"], "--housing-material 'wood'"),
    (["--speed-rpm", "1797", "--outer-rpm", "-40", "--spin-law", "paper2021", "--temperature-K", "300"], "not allowed together"),
    (["--speed-rpm", "1797", "--temperature-K", "-1"], "--temperature-K"),
    (["--speed-rpm", "1797", "--harmonics", "0"], "--harmonics"),
    (["--speed-rpm", "1797", "--harmonics", "2.5"], "--harmonics"),
    (["--speed-rpm", "1797", "--outer-rpm", "1797"], "equal to the shaft speed"),
    (["--speed-rpm", "1797", "--bearing", "/no/such.toml"], "does not exist"),
])
def test_bad_input_exit_2_one_line(capsys, args, needle):
    assert main(["frequencies", *args]) == 2
    cap = capsys.readouterr()
    err = cap.err.strip()
    assert cap.out == ""
    assert err.startswith("error: ") and "\n" not in err and needle in err, err


@pytest.mark.parametrize("rel, channel, bearing, verdict", [
    ("cwru/105.mat", None, "SKF 6205-2RS JEM", "inner"),
    ("cwru/105.mat", "FE", "SKF 6203-2RS JEM", "healthy"),  # the fan-end bearing is the healthy one
    ("mfpt/OuterRaceFault_vload_1.mat", None, "MFPT NICE bearing", "outer"),
])
def test_diagnose_takes_the_bearing_the_recording_names(rel, channel, bearing, verdict, capsys):
    path = need(rel)
    argv = ["diagnose", str(path), "--json"] + (["--channel", channel] if channel else [])
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["bearing"], out["verdict"]) == (bearing, verdict), out["reason"]
    assert out["bearing_source"] != "--bearing"


def test_closed_pipe_is_a_quiet_exit():
    """`thermobearing frequencies ... | head -1`: no BrokenPipeError traceback, nothing on stderr."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    p = subprocess.Popen([sys.executable, "-m", "thermobearing", "frequencies", "--bearing", "6205-2RS",
                          "--speed-rpm", "1797"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    p.stdout.close()  # closed before the program starts writing: its first write meets a closed pipe
    err = p.stderr.read().decode()
    assert p.wait(timeout=60) == 141 and err == "", err


@pytest.mark.parametrize("args", [["--temperature-K", "100"],  # the reference temperature: no clearance growth
                                  ["--bearing", "6205-2RS", "--temperature-K", "400", "--spin-law", "tables"],
                                  ["--outer-rpm", "-0"]])
def test_no_spin_is_zero_not_a_signed_zero_and_has_no_sidebands(capsys, args):
    """Where the ring does not turn (at T_0, or steel in steel) the spin is exactly 0: printed as
    0, never -0.000 or +0.000, and no BPFO sideband pair (|f_o| = 0) is listed."""
    r = run_json(capsys, "--speed-rpm", "2400", *args)
    assert r["spinning"]["outer_rpm"] == 0.0 and str(r["spinning"]["outer_rpm"]) == "0.0"
    assert all(h["lower_Hz"] == [] for h in r["spinning"]["families"]["bpfo"])
    assert main(["frequencies", "--speed-rpm", "2400", *args]) == 0
    out = capsys.readouterr().out
    assert "-0.000" not in out and "+0.000" not in out and "|f_o| = 0.000" not in out, out
    assert "outer     not spinning: 0 rpm" in out and out.count("(no sidebands: |f_o| = 0)") == 6


def test_spin_law_is_exactly_zero_at_the_reference_temperature():
    from thermobearing.model.spin import LAW_NAMES, outer_spin_rpm

    for law in LAW_NAMES:
        assert outer_spin_rpm(law, 2400.0, 100.0) == 0.0, law
        assert outer_spin_rpm(law, 2400.0, 100.5) < 0.0, law  # and a backward spin just above it


def test_defect_frequencies_repr_includes_bdf():
    f = bearing_frequencies(get_bearing("6205-2RS"), speed_rpm=1797, outer_rpm=-20)
    text = repr(f)
    assert text.startswith("DefectFrequencies(shaft_Hz=29.95, ") and f"bdf_Hz={f.bdf_Hz!r}" in text
    assert f.bdf_Hz == 2 * f.bsf_Hz


def test_the_laws_not_used_are_shown_beside_the_one_used(capsys):
    """The spin laws differ by up to 6x at one temperature (rolling -12.4 rpm, tables -78.3 rpm at
    600 K), and a prescribed-mode simulation uses its own model.spin_law (default tables): the
    output gives every other law's spin, as the simulation with that law would turn."""
    from thermobearing.model.spin import LAW_NAMES, spin_for_bearing
    assert main(["frequencies", "--speed-rpm", "2400", "--temperature-K", "600", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    others = d["other_spin_laws_rpm"]
    assert set(others) == set(LAW_NAMES) - {d["spin_law"]["name"]}
    for name, rpm in others.items():
        assert rpm == pytest.approx(spin_for_bearing("paper2021", 2400.0, 600.0, name).outer_rpm)
    sim = with_overrides(preset(), temperature_K=600.0, spin_mode="prescribed")
    assert others[sim.model.spin_law] == pytest.approx(spin_law_rpm(sim), rel=1e-9)
    assert main(["frequencies", "--speed-rpm", "2400", "--temperature-K", "600"]) == 0
    out = capsys.readouterr().out
    assert "model.spin_law" in out and "tables -78.35 rpm (fit)" in out  # a fitted law says so


def test_fit_clearance_is_printed_with_a_temperature(capsys):
    """delta_0'(T) of eq 2 (docs/model.rst §2), from which the spin laws are built, in the JSON and
    the table: that of thermal.fit_clearance_for for the paper's bearing, in the paper form of eq 2
    (the default of preset paper2021), none without a temperature."""
    from thermobearing.model.spin import clearance_growth_m
    from thermobearing.model.thermal import fit_clearance_for

    p = preset("paper2021")
    assert p.model.clearance_formula == "paper"
    linear = with_overrides(p, clearance_formula="linear")
    for T, um in ((100, 3.000), (300, 96.61), (600, 246.0)):
        r = run_json(capsys, "--speed-rpm", "2400", "--temperature-K", str(T))
        assert r["fit_clearance_m"] == pytest.approx(float(fit_clearance_for(p, T)), rel=1e-12)
        assert r["fit_clearance_m"] * 1e6 == pytest.approx(um, abs=0.01)
        assert "paper form" in r["fit_clearance_source"] and "Si3N4 rings in a steel housing" in r["fit_clearance_source"]
        # the spin law acts on its growth from T_0 = 100 K
        assert r["fit_clearance_m"] - 3e-6 == pytest.approx(float(clearance_growth_m(T)), abs=1e-12)
        if T > 100:  # the linear form of eq 2 would give another number (94.19 um at 300 K)
            assert abs(r["fit_clearance_m"] - float(fit_clearance_for(linear, T))) > 1e-6
    assert main(["frequencies", "--speed-rpm", "2400", "--temperature-K", "300"]) == 0
    out = capsys.readouterr().out
    assert "fit       clearance delta_0'(T) = 96.609 um, computed from eq 2 (paper form)" in out
    # no temperature: not computed, and said so
    for args in ([], ["--outer-rpm", "-5"]):
        r = run_json(capsys, "--speed-rpm", "2400", *args)
        assert r["fit_clearance_m"] is None and "needs --temperature-K" in r["fit_clearance_source"]
    assert main(["frequencies", "--speed-rpm", "2400"]) == 0
    assert "delta_0'(T) not computed: it needs --temperature-K" in capsys.readouterr().out
    # another catalogue bearing: its own materials and eq 2 form, the housing assumed
    r = run_json(capsys, "--bearing", "6205-2RS", "--speed-rpm", "1797", "--temperature-K", "600")
    assert "linear form" in r["fit_clearance_source"] and "housing assumed" in r["fit_clearance_source"]
    assert r["fit_clearance_m"] == pytest.approx(3e-6 * (1 + 1.25e-5 * 500), rel=1e-3)  # steel in steel: delta_0 scales
