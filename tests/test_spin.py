"""Named outer-ring spin laws (model.spin, docs/model.rst §10): values, evidence, materials, inverse."""
import math

import numpy as np
import pytest

from thermobearing.errors import InputError
from thermobearing.model import spin
from thermobearing.model.catalogue import BEARINGS, bearing_materials
from thermobearing.model.thermal import fit_clearance_for, fit_clearance_m


def test_registry_names_and_kinds():
    laws = spin.spin_laws()
    assert tuple(laws) == spin.LAW_NAMES and spin.DEFAULT_LAW == "rolling"
    assert laws["rolling"].coefficient == 1.0 and laws["rolling"].kind == "physics"
    assert laws["tables-2pi"].coefficient == pytest.approx(2 * math.pi)
    lo, hi = laws["tables"].interval
    assert lo < laws["tables"].coefficient < hi
    with pytest.raises(InputError, match="spin law 'nope' is not allowed") as e:
        spin.get_law("nope")
    assert "\n" not in str(e.value)


def test_rolling_is_the_hypocycloid_of_the_clearance_growth():
    # omega_o = -n_i (delta_0'(T) - delta_0) / d_0 with the eq 2 values of docs/model.rst §2.
    growth_um = {200: 49.20 - 3.0, 400: 145.22 - 3.0, 600: 246.01 - 3.0}
    for t, g in growth_um.items():
        assert spin.outer_spin_rpm("rolling", 2400.0, t) == pytest.approx(-2400 * g * 1e-6 / 47e-3, abs=2e-3)
    # a standing load does not orbit: no rolling creep
    assert spin.outer_spin_rpm("rolling", 2400.0, 600.0, orbit_ratio=0.0) == 0.0
    # every law is zero at the reference temperature and backward above it
    for law in spin.LAW_NAMES:
        assert spin.outer_spin_rpm(law, 2400.0, 100.0) == pytest.approx(0.0, abs=1e-9)
        assert spin.outer_spin_rpm(law, 2400.0, 450.0) < 0


def test_tables_law_counts_and_leave_out_checks():
    c = spin.get_law("tables").coefficient
    exact, within = spin.count_bins(c)
    assert (exact, within) == (11, 12)
    # rigid rolling at shaft speed is far from the tables: it misses the high-temperature bins
    assert spin.count_bins(1.0)[0] < 6
    checks = {d["fit_on"]: d for d in spin.leave_out_checks()}
    assert set(checks) == {"Table 3 (inner)", "Table 4 (outer)", "100-300 K (both tables)"}
    for d in checks.values():
        assert d["fit_exact"] == d["n_fit"]  # each part alone can be fitted exactly
        assert 0 <= d["exact"] <= d["within_1"] <= d["n"] == 6
        # the parameter-free 2 pi predicts the left-out bins at least as well as the part's own fit
        assert d["exact_2pi"] >= d["exact"]


def test_experiment_law_and_its_interval():
    e = spin.experiment_fit()
    lo, hi = e["ci95"]
    assert lo < e["c_s"] < hi and e["dof"] == 3
    assert e["outer"] < e["c_s"] < e["inner"]
    # docs/model.rst §10: about 6.5 (inner) and 4.6 (outer)
    assert e["inner"] == pytest.approx(6.5, abs=0.1) and e["outer"] == pytest.approx(4.6, abs=0.1)
    # rigid rolling (c_s = 1) lies outside the interval: the measured shifts are not rigid rolling
    assert lo > 1.0


def test_steel_in_steel_no_spin_and_other_housings():
    for name, b in BEARINGS.items():
        m = bearing_materials(b)
        assert m is not None
        if m.ring == m.housing:
            assert spin.outer_spin_rpm("tables", 1797.0, 600.0, bearing=b) == 0.0
    # a steel 6205 in an aluminium housing: the clearance opens (linear eq 2)
    g = spin.clearance_growth_m(400.0, bearing="6205-2RS", housing_material="aluminium")
    d0 = BEARINGS["6205-2RS"].outer_diameter_m
    expect = fit_clearance_m(400.0, outer_diameter_m=d0, fit_clearance_ref_m=3e-6,
                             pedestal_outer_diameter_m=0.12 / 0.047 * d0, reference_temperature_K=100.0,
                             bearing_expansion_per_K=1.25e-5, pedestal_expansion_per_K=2.3e-5,
                             formula="linear") - 3e-6
    assert g == pytest.approx(float(expect)) and g > 0


def test_unknown_materials_refused_in_one_line():
    from thermobearing.model.params import Bearing
    b = Bearing(name="custom", n_balls=9)
    assert bearing_materials(b) is None
    with pytest.raises(InputError, match="material is not known") as e:
        spin.outer_spin_rpm("rolling", 1800.0, 400.0, bearing=b)
    assert "\n" not in str(e.value)
    # given materials, it works
    assert spin.outer_spin_rpm("rolling", 1800.0, 400.0, bearing=b, ring_material="Si3N4",
                               housing_material="steel") < 0


@pytest.mark.parametrize("law", spin.LAW_NAMES)
def test_inverse_gives_back_the_temperature(law):
    for t in (150.0, 420.0, 600.0):
        n = spin.outer_spin_rpm(law, 2400.0, t)
        assert spin.temperature_for_spin_K(law, 2400.0, n) == pytest.approx(t, abs=1e-6)
    with pytest.raises(InputError, match="no temperature"):
        spin.temperature_for_spin_K(law, 2400.0, +5.0)  # a forward spin is never reached
    with pytest.raises(InputError, match="no temperature"):
        spin.temperature_for_spin_K(law, 1797.0, -1.0, bearing="6205-2RS")  # steel in steel


def test_spin_estimate_says_why():
    est = spin.spin_for_bearing("paper2021", 2400.0, 600.0)
    assert est.name == "rolling" and "default law" in est.reason and "Si3N4" in est.reason
    est = spin.spin_for_bearing("cwru-de", 1797.0, 600.0, "tables")
    assert est.outer_rpm == 0.0 and "no spin" in est.reason and "assumed" in est.reason
    assert np.isfinite(spin.spin_for_bearing("paper2021", 2400.0, 300.0, "experiment").outer_rpm)


def _dynamic_spin_rpm(temperature_K, offset_m):
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate
    p = with_overrides(preset(), defect="none", spin_mode="dynamic", temperature_K=temperature_K,
                       unbalance_mode="constant", unbalance_offset_m=offset_m, duration_s=0.6)
    return simulate(p).attrs["mean_omega_o_rpm"]


@pytest.mark.parametrize("temperature_K", [400.0, 500.0, 600.0])
def test_dynamic_model_creeps_at_the_rolling_law_under_a_turning_load(temperature_K):
    # m_i e omega_i^2 = 10.19 kg x 0.6 mm x (251.3 rad/s)^2 = 386 N turning with the shaft, about 4x the
    # 100 N static load: eqs 22-25 alone (no prescribed spin) roll the ring in its bore at the law's value.
    law = spin.outer_spin_rpm("rolling", 2400.0, temperature_K)
    got = _dynamic_spin_rpm(temperature_K, 6e-4)
    assert got == pytest.approx(law, rel=0.05), (got, law)


def test_dynamic_model_does_not_creep_under_a_standing_load():
    # gravity only: the load stands, the orbit is zero, so is the rolling law's c_s
    law = spin.outer_spin_rpm("rolling", 2400.0, 600.0)
    got = _dynamic_spin_rpm(600.0, 0.0)
    assert abs(got) < 0.05 * abs(law), (got, law)


def test_prescribed_spin_injects_no_energy_at_600K():
    """docs/model.rst §10: the imposed spin rolls (it is left out of the pedestal slip of eq 25),
    so the pedestal friction only dissipates: no whirl, the mean pedestal force stays near the
    static load (the sliding form drove a 226 Hz whirl at about 35 x the static load)."""
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate
    p = with_overrides(preset(), defect="inner", spin_mode="prescribed", temperature_K=600.0, duration_s=0.6)
    assert p.model.prescribed_spin_slip == "rolling"
    ds = simulate(p)
    t = ds["time"].values
    q = ds["pedestal_force"].values[t > p.numerics.settle_time_s]
    assert q.mean() < 5 * p.operating.load_N, q.mean()
    assert ds.attrs["mean_omega_o_rpm"] == pytest.approx(spin.outer_spin_rpm("tables", 2400.0, 600.0), rel=1e-9)


def test_runaway_is_called_the_model_not_the_step():
    from thermobearing.errors import DivergenceError
    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate
    # A run that leaves its clearance with a step inside the stability limit. The departure depends on
    # the friction law's regularisation (measured at 300 K, mu_t = 0.1: the 1 us fixed reference leaves at
    # 0.1372 s, the adaptive law at 5 us at 0.1365 s; at 1, 2.5 and 6.67 us adaptive it stays within 0.4 s),
    # so the case pins the 5 us adaptive scheme: what is tested is the message.
    p = with_overrides(preset(), temperature_K=300.0, traction_coefficient=0.1, duration_s=0.15, settle_time_s=0.0,
                       time_step_s=5e-6)
    with pytest.raises(DivergenceError, match="not the step") as e:
        simulate(p)
    assert "traction_coefficient = 0.1" in str(e.value) and "\n" not in str(e.value)


def test_diagnose_says_which_law_it_used(tmp_path, capsys):
    import json

    from thermobearing.cli import main
    x = tmp_path / "noise.csv"
    np.savetxt(x, np.random.default_rng(0).standard_normal(40000))
    base = ["diagnose", str(x), "--fs", "20000", "--speed-rpm", "2400", "--json"]
    assert main(base + ["--bearing", "paper2021", "--temperature-K", "600", "--spin-law", "tables"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["spin_law"]["name"] == "tables"
    assert out["spin_law"]["outer_rpm"] == pytest.approx(spin.outer_spin_rpm("tables", 2400.0, 600.0))
    assert out["frequencies"]["outer_Hz"] * 60 == pytest.approx(out["spin_law"]["outer_rpm"])
    # default law: rolling; a steel bearing in a steel housing: no spin, and the output says why
    assert main(base + ["--bearing", "paper2021", "--temperature-K", "600"]) == 0
    assert json.loads(capsys.readouterr().out)["spin_law"]["name"] == "rolling"
    assert main(base + ["--bearing", "6205-2RS", "--temperature-K", "600"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["spin_law"]["outer_rpm"] == 0.0 and "no spin" in out["spin_law"]["reason"]
    # unknown materials: a one-line refusal, exit 2
    b = tmp_path / "mine.toml"
    b.write_text('[bearing]\nname = "mine"\n')
    assert main(base + ["--bearing", str(b), "--temperature-K", "400"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err and "material is not known" in err
    assert main(base + ["--bearing", "paper2021", "--temperature-K", "400", "--spin-law", "nope"]) == 2
    assert "--spin-law 'nope'" in capsys.readouterr().err


def test_an_interference_fit_does_not_creep_and_holds_the_ring():
    """Below the temperature at which delta_0'(T) closes (eq 2; 93.4 K for the paper's bearing and
    pedestal) the fit is an interference fit. No law turns the ring (forwards or backwards); the
    simulator holds the ring line-to-line in the bore, whatever the spin mode, so the bore carries
    the rotor's weight without the preload chatter that a negative radial room used to cause
    (mean Q_p 2.67 kN for a 100 N rotor at 50 K), or refuses with model.interference_fit = 'refuse'."""
    from thermobearing.model.params import ParameterError, preset, with_overrides
    from thermobearing.model.simulate import fit_closing_temperature_K, simulate

    p = preset()
    t_close = fit_closing_temperature_K(p)
    assert float(fit_clearance_for(p, t_close)) == pytest.approx(0.0, abs=1e-12)
    assert 90.0 < t_close < p.pedestal.reference_temperature_K
    for law in spin.LAW_NAMES:
        assert spin.outer_spin_rpm(law, 2400.0, 50.0) == 0.0
        assert spin.outer_spin_rpm(law, 2400.0, 600.0) < 0.0
    for mode in ("dynamic", "prescribed"):
        ds = simulate(with_overrides(p, defect="none", temperature_K=50.0, spin_mode=mode, duration_s=0.15,
                                     settle_time_s=0.05))
        assert ds.attrs["fit_clearance_m"] < 0 and ds.attrs["outer_ring_fit"].startswith("interference")
        assert ds["omega_o"].values.max() == ds["omega_o"].values.min() == 0.0
        late = ds["time"].values > 0.05
        weight = (ds.attrs["inner_mass_kg"] + ds.attrs["outer_mass_kg"]) * p.model.gravity_m_s2
        assert ds["pedestal_force"].values[late].mean() == pytest.approx(weight, rel=0.02)
    with pytest.raises(ParameterError, match=r"temperature_K = 50 .*-19.6 um.*closes at 93.4"):
        simulate(with_overrides(p, temperature_K=50.0, interference_fit="refuse", duration_s=0.15,
                                settle_time_s=0.05))
