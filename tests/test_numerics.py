"""The default scheme against the 1 us reference, and the batched integrator (docs/model.rst §8).

Short runs and a few cases only; ``benchmarks/bench_simulate.py`` runs the full check (every
temperature 100-600 K, both defects, both spin modes, 1 s runs) and prints it.
"""
import re
import math

import numpy as np
import pytest

from thermobearing.errors import DivergenceError
from thermobearing.model import params as params_mod
from thermobearing.model.batch import shape_key, simulate_many
from thermobearing.model.convergence import compare_ensembles, ensemble_features, reference_features
from thermobearing.model.params import REFERENCE_NUMERICS, ParameterError, preset, with_overrides
from thermobearing.model.simulate import simulate

PHASES = (0.0, 1.0, 2.0)


@pytest.mark.parametrize("spin_mode,defect,temperature_K", [
    ("prescribed", "inner", 100.0),   # regular motion: the runs do not scatter, the floors apply
    ("dynamic", "outer", 100.0),
    ("prescribed", "inner", 300.0),   # regular, with the outer ring sliding at the pedestal
    ("dynamic", "inner", 600.0),      # chaotic rattling: ensemble statistics
])
def test_default_scheme_agrees_with_the_1us_reference(spin_mode, defect, temperature_K):
    p = with_overrides(preset(), spin_mode=spin_mode, defect=defect, temperature_K=temperature_K,
                       duration_s=0.6, settle_time_s=0.2)
    assert p.numerics.time_step_s >= 5 * REFERENCE_NUMERICS["numerics.time_step_s"]
    cmp = compare_ensembles(reference_features(p, PHASES), ensemble_features(p, None, PHASES))
    assert len(cmp) == 8
    bad = {k: v for k, v in cmp.items() if not v["agree"]}
    assert not bad, bad


def test_the_comparison_can_fail():
    """A scheme with a 10x larger friction regularisation velocity is not the same model at 100 K:
    the spin in dynamic mode (a creep of the ring in its bore) moves far outside the allowed band."""
    p = with_overrides(preset(), spin_mode="dynamic", defect="inner", temperature_K=100.0, duration_s=0.6,
                       settle_time_s=0.2)
    cmp = compare_ensembles(reference_features(p, PHASES[:2]),
                            ensemble_features(p, {"pedestal.friction_velocity_m_s": 0.05}, PHASES[:2]))
    assert not cmp["mean_omega_o_rpm"]["agree"], cmp["mean_omega_o_rpm"]


IMPACT_TIME = re.compile(r"^(first|last)_impact_\w+_s$")


def _assert_identical(a, b):
    assert sorted(a.data_vars) == sorted(b.data_vars)
    for k in list(a.data_vars) + list(a.coords):
        assert a[k].values.tobytes() == b[k].values.tobytes(), k
    for k, v in a.attrs.items():
        if IMPACT_TIME.match(k) and v == v:
            # The crossing time interpolated inside a step (dynamics._crossing) is compiled in another
            # context in the batch kernel and may differ in its last bit; the state never does.
            assert b.attrs[k] == pytest.approx(v, rel=1e-12, abs=1e-15), k
            continue
        assert b.attrs[k] == v or (v != v and b.attrs[k] != b.attrs[k]), k


def test_batched_integrator_is_bit_identical_to_single_runs():
    base = with_overrides(preset(), duration_s=0.05, settle_time_s=0.01)
    points = [with_overrides(base, temperature_K=t, defect=d, spin_mode=m)
              for t, d, m in [(100.0, "inner", "dynamic"), (600.0, "outer", "prescribed"), (350.0, "none", "fixed"),
                              (450.0, "outer", "dynamic")]]
    points.append(with_overrides(base, temperature_K=300.0, store_ball_forces=True, keep_record=True))
    points.append(with_overrides(base, {"temperature_K": 200.0, **REFERENCE_NUMERICS}))
    assert len({shape_key(p) for p in points}) == 3  # three groups are batched separately
    many = simulate_many(points, batch_size=3)
    for p, ds in zip(points, many):
        _assert_identical(ds, simulate(p, progress=False))


def test_batched_integrator_reports_what_a_single_run_raises(monkeypatch):
    monkeypatch.setattr(params_mod, "ring_step_limit_s", lambda p, q=None: math.inf)
    base = with_overrides(preset(), duration_s=0.05, settle_time_s=0.0)
    bad = with_overrides(base, time_step_s=4e-5, record_rate_Hz=25000.0)
    good = with_overrides(base, time_step_s=4e-5, record_rate_Hz=25000.0, temperature_K=100.0, speed_rpm=0.0,
                          defect="none", gravity_m_s2=0.0, unbalance_mode="constant", unbalance_offset_m=0.0,
                          initial_condition="centred")
    results = simulate_many([bad, good])
    with pytest.raises(DivergenceError) as single:
        simulate(bad)
    assert isinstance(results[0], DivergenceError) and str(results[0]) == str(single.value)
    _assert_identical(results[1], simulate(good))
    seen = []
    assert simulate_many([good], on_result=lambda i, r: seen.append((i, r))) == [None]
    assert seen[0][0] == 0 and np.array_equal(seen[0][1]["vz_inner"].values, results[1]["vz_inner"].values)
    with pytest.raises(ValueError, match="batch_size"):
        simulate_many([good], batch_size=0)


def test_default_step_is_set_by_the_ring_mode_not_the_friction():
    p = preset()
    assert p.numerics.friction_regularization == "adaptive"
    assert params_mod.ring_step_limit_s(p) == pytest.approx(2.83 / (2 * math.pi * 25e3))
    with pytest.raises(ParameterError, match="time_step_s"):
        with_overrides(preset(), friction_regularization="fixed")  # 5 us is beyond the fixed form's limit


def test_the_radial_load_is_the_rotor_weight():
    """docs/model.rst §7: the load is applied as the rotor weight m_i g, so with rotor_mass_kg set the
    load, and every limit derived from it, is m_i g and not operating.load_N."""
    from thermobearing.model.limits import ring_step_limit_s
    base = with_overrides(preset(), friction_regularization="fixed", time_step_s=1e-7)
    assert base.static_load_N == pytest.approx(100.0)
    heavy = with_overrides(base, rotor_mass_kg=20.0)
    assert heavy.static_load_N == pytest.approx(20.0 * 9.81)
    # the fixed regularisation's friction eigenvalue grows with the pedestal force: the limit follows m_i g
    assert ring_step_limit_s(heavy) == pytest.approx(ring_step_limit_s(base) * 100.0 / (20.0 * 9.81), rel=1e-9)
    assert with_overrides(heavy, load_N=5000.0).static_load_N == pytest.approx(20.0 * 9.81)
