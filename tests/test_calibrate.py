"""Spin-law calibration, thermometry and open-parameter calibration (docs/howto/thermometry.rst and calibrate.rst)."""
from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from thermobearing.diagnosis.spinlaw import TABLE5, LawConstant, fit_creep, fit_frequencies, law_constant, table5_fit
from thermobearing.diagnosis.spinlaw import run_clearance_growth_m as growth_m
from thermobearing.diagnosis.thermometry import temperature_from_creep
from thermobearing.errors import InputError
from thermobearing.model.params import preset, with_overrides

P = preset()
D0 = P.bearing.outer_diameter_m


def test_growth_is_the_model_clearance_table():
    """docs/model.rst §2: delta_0' = 3.00, 49.20, ..., 246.01 um at 100..600 K."""
    g = growth_m(P, [100, 200, 600]) * 1e6
    assert g == pytest.approx([0.0, 46.20, 243.01], abs=0.01)


def test_frequency_fit_recovers_a_known_constant_exactly():
    c = 4.2
    pts = [(s, T, a * (1 + c * float(growth_m(P, T)) / D0)) for s, a in (("inner", 197.9), ("outer", 122.4))
           for T in (100, 250, 400, 550)]
    fit = fit_frequencies(pts, P, 2400.0)
    assert fit.spin_law.coefficient == pytest.approx(c, rel=1e-6)
    assert fit.offsets["inner"] == pytest.approx(197.9, rel=1e-9)


def test_table5_fit_lies_between_its_two_series():
    fit = table5_fit()
    inner = fit_frequencies([("i", t, f) for t, f, _ in TABLE5], P, 2400.0).spin_law.coefficient
    outer = fit_frequencies([("o", t, f) for t, _, f in TABLE5], P, 2400.0).spin_law.coefficient
    assert min(inner, outer) < fit.spin_law.coefficient < max(inner, outer)
    assert fit.spin_law.dof == 3 and fit.low < fit.spin_law.coefficient < fit.high
    assert len(fit.loo) == 6 and sum(x.inside for x in fit.loo) >= 4


def test_creep_fit_recovers_its_input_within_the_interval():
    rng = np.random.default_rng(3)
    c = 6.35
    pts = []
    for T in (100, 300, 500):
        true = float(-c * 2400 * growth_m(P, T) / D0)
        pts.append((f"{T}", T, 2400.0, true + 0.02 * rng.standard_normal(), 0.02))
    fit = fit_creep(pts, P)
    assert fit.low <= c <= fit.high and fit.high - fit.low < 0.05


def test_a_common_systematic_bias_of_the_records_stays_inside_the_law_interval(tmp_path):
    """Records biased alike by their bound (a kinematic slip has one sign on one machine): the
    fitted c_s moves by exactly the law's bound sum w abs(x) b / sum w x^2, so the interval, which
    carries it on each side, holds the true c_s; the bound taken as independent uniform noise
    (variance b^2 / 3 in the std, as before) excluded it. The bound goes through the law file."""
    c, b = 6.35, 0.24  # 1e-4 of 2400 rpm
    temps = (100, 200, 300, 400, 500, 600)
    x = np.array([2400.0 * float(growth_m(P, T)) / D0 for T in temps])
    pts = [(f"{T}", T, 2400.0, -c * xi - b, 0.02, b) for T, xi in zip(temps, x)]
    fit = fit_creep(pts, P)
    w = 1 / (0.02**2 + b**2 / 3)
    assert fit.spin_law.bound == pytest.approx(np.sum(w * x * b) / np.sum(w * x * x), rel=1e-12)
    assert fit.spin_law.coefficient - c == pytest.approx(fit.spin_law.bound, rel=1e-9)
    assert fit.low <= c <= fit.high
    old = fit_creep([pt[:4] + (math.hypot(0.02, b / math.sqrt(3)),) for pt in pts], P)
    assert old.spin_law.bound == 0.0 and not old.low <= c <= old.high
    out = tmp_path / "law.toml"
    out.write_text(fit.spin_law.to_toml())
    assert law_constant(str(out)).bound == pytest.approx(fit.spin_law.bound, rel=1e-12)


def test_thermometry_adds_the_law_bound_to_each_side():
    """A law c_s +- 0 with bound 0.3: the interval ends are those of the exact laws c_s + 0.3 (low end)
    and c_s - 0.3 (high end)."""
    no = float(-6.35 * 2400 * growth_m(P, 450.0) / D0)
    th = temperature_from_creep(no, 0.0, 0.0, 2400.0, 0.0, LawConstant("t", 6.35, 0.0, "test", bound=0.3), P)
    lo = temperature_from_creep(no, 0.0, 0.0, 2400.0, 0.0, LawConstant("t", 6.65, 0.0, "test"), P)
    hi = temperature_from_creep(no, 0.0, 0.0, 2400.0, 0.0, LawConstant("t", 6.05, 0.0, "test"), P)
    assert th.temperature_K == pytest.approx(450.0, abs=0.01)
    assert th.low_K == pytest.approx(lo.temperature_K, abs=1e-9) and th.high_K == pytest.approx(hi.temperature_K, abs=1e-9)
    assert "bound" in th.note


def test_single_temperature_and_no_growth_are_refused():
    with pytest.raises(InputError, match="single temperature"):
        fit_creep([("a", 300, 2400, -30, 0.1), ("b", 300, 2400, -31, 0.1)], P)
    steel = with_overrides(P, {"bearing_material.expansion_per_K": 1.25e-5})
    with pytest.raises(InputError, match="grow no fit clearance"):
        fit_creep([("a", 200, 2400, -3, 0.1), ("b", 300, 2400, -6, 0.1)], steel)
    with pytest.raises(InputError, match="unknown law"):
        law_constant("nonsense")


def test_thermometry_inverts_the_law_and_carries_its_uncertainty():
    law = LawConstant("t", 6.35, 0.1, "test")
    no = float(-6.35 * 2400 * growth_m(P, 450.0) / D0)
    th = temperature_from_creep(no, 0.02, 0.0, 2400.0, 0.0, law, P)
    assert th.temperature_K == pytest.approx(450.0, abs=0.01)
    assert th.low_K < 450 < th.high_K
    exact = temperature_from_creep(no, 0.02, 0.0, 2400.0, 0.0, LawConstant("t", 6.35, 0.0, "test"), P)
    assert exact.high_K - exact.low_K < 0.2 * (th.high_K - th.low_K)  # the law's 1.6 % dominates
    zero = temperature_from_creep(0.3, 0.1, 0.0, 2400.0, 0.0, law, P)
    assert zero.below_reference and zero.temperature_K == pytest.approx(100.0)


def test_law_file_round_trip_through_the_cli(tmp_path, capsys):
    from thermobearing.cli import main

    out = tmp_path / "law.toml"
    assert main(["calibrate", "table5", "--spin-law-out", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    law = law_constant(str(out))
    assert law.coefficient == pytest.approx(d["spin_law"]["coefficient"]) and law.dof == 3
    assert main(["calibrate", "table5", "--spin-law-out", str(out)]) == 2  # no overwrite without consent
    assert "already exists" in capsys.readouterr().err


def _spec(tmp_path, text):
    f = tmp_path / "spec.toml"
    f.write_text(text)
    return str(f)


def test_bad_specs_are_one_line_exit_2(tmp_path, capsys):
    from thermobearing.cli import main

    single = _spec(tmp_path, '[calibrate]\nkind = "spin-law"\n[[point]]\nseries = "i"\ntemperature_K = 300\n'
                             'frequency_Hz = 199.0\n[[point]]\nseries = "i"\ntemperature_K = 300\nfrequency_Hz = 199.1\n')
    assert main(["calibrate", single]) == 2
    assert "single temperature" in capsys.readouterr().err
    closed = _spec(tmp_path, '[calibrate]\nkind = "parameters"\n[parameters]\n'
                             '"operating.load_N" = {range = [50, 200]}\n')
    assert main(["calibrate", closed, "--out", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not an open model parameter" in err


SMALL = """
[calibrate]
kind = "parameters"
generations = 1
pattern_rounds = 1
popsize = 2
seed = 3
temperatures_K = [600]
defects = ["outer"]
[base]
preset = "paper2021"
duration_s = 0.4
settle_time_s = 0.1
numerics.friction_regularization = "adaptive"
numerics.time_step_s = 4e-6
model.unbalance_mode = "constant"
[parameters]
"model.unbalance_offset_m" = {range = [1e-6, 1e-3], scale = "log"}
"model.contact_damping_s" = {range = [1e-7, 1e-4], scale = "log"}
"""


def _run(spec, out):
    return [sys.executable, "-m", "thermobearing", "calibrate", spec, "--out", str(out), "--workers", "0", "--json",
            "--quiet"]


def test_parameter_calibration_resumes_after_sigkill_with_no_evaluation_lost(tmp_path):
    spec = _spec(tmp_path, SMALL)
    ref = subprocess.run(_run(spec, tmp_path / "ref"), capture_output=True, text=True, timeout=600)
    assert ref.returncode == 0, ref.stderr
    full = json.loads(ref.stdout)
    total = full["n_simulations"]
    out = tmp_path / "killed"
    proc = subprocess.Popen(_run(spec, out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while time.time() - t0 < 300:
        done = sum(len(f.read_text().splitlines()) for f in out.glob("batches/*/index.jsonl"))
        if done >= 3:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = sum(len(f.read_text().splitlines()) for f in out.glob("batches/*/index.jsonl"))
    assert 3 <= before < total
    res = subprocess.run(_run(spec, out), capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    # Everything finished before the kill is read back, nothing else; the result is the uninterrupted one.
    assert d["n_read_back"] >= before and d["n_run"] + d["n_read_back"] == total
    assert d["best"] == full["best"] and d["best_objective"] == full["best_objective"]
    assert set(d["sensitivity"]) == {"model.unbalance_offset_m", "model.contact_damping_s"}
    assert (out / "report.json").is_file()


def test_the_examples_parse_and_the_frequency_example_is_table5():
    from thermobearing.calibrate.spec import ParameterSpec, load, run_spin_law

    root = Path(__file__).resolve().parents[1] / "examples"
    spec = load(root / "calibrate_tables34.toml")
    assert isinstance(spec, ParameterSpec) and len(spec.parameters) >= 3 and spec.target.n_values == 48
    fit = run_spin_law(load(root / "calibrate_frequencies.toml"))
    assert fit.spin_law.coefficient == pytest.approx(table5_fit().spin_law.coefficient, rel=1e-9)
