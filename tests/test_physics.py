"""Exact checks of docs/model.rst §12: fit clearance, Hertz constants, static case, kinematics."""
import math

import numpy as np
import pytest

from thermobearing.model.contact import hertz_constants_for, static_deflection
from thermobearing.model.kinematics import (bearing_frequencies, prescribed_spin_rad_s, race_frequencies,
                                      spin_law_rpm)
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import derive, geometric_drops_m
from thermobearing.model.thermal import fit_clearance_for, pedestal_bore_m

T = [100, 200, 300, 400, 500, 600]


def test_fit_clearance_table_paper_formula():
    got = [fit_clearance_for(preset(), t) * 1e6 for t in T]
    np.testing.assert_allclose(got, [3.00, 49.20, 96.61, 145.22, 195.02, 246.01], atol=0.01)


def test_fit_clearance_table_linear_formula():
    p = with_overrides(preset(), clearance_formula="linear")
    got = [fit_clearance_for(p, t) * 1e6 for t in T]
    np.testing.assert_allclose(got, [3.00, 48.59, 94.19, 139.78, 185.38, 230.97], atol=0.01)


def test_pedestal_bore_table():
    d = [pedestal_bore_m(t, bore_m=47.003e-3, pedestal_outer_diameter_m=0.12, reference_temperature_K=100,
                         pedestal_expansion_per_K=1.25e-5) * 1e3 for t in T]
    np.testing.assert_allclose(d, [47.00300, 47.06236, 47.12293, 47.18470, 47.24766, 47.31181], atol=1e-5)


def test_hertz_constants_hamrock_brewe_and_exact():
    k_i, k_o, k = hertz_constants_for(preset())
    assert k_i == pytest.approx(3.99e10, rel=5e-3)
    assert k_o == pytest.approx(4.20e10, rel=5e-3)
    assert k == pytest.approx(1.447e10, rel=5e-3)
    e_i, e_o, e = hertz_constants_for(preset(), method="exact")
    assert e_i == pytest.approx(3.94e10, rel=5e-3)
    assert e_o == pytest.approx(4.21e10, rel=5e-3)
    assert e == pytest.approx(1.439e10, rel=5e-3)


def test_static_case():
    k = hertz_constants_for(preset())[2]
    s = static_deflection(100.0, stiffness=k, n_balls=8, clearance_m=10e-6)
    assert s["deflection_m"] == pytest.approx(8.24e-6, rel=0.01)
    assert s["n_loaded"] == 3
    assert s["q_max_N"] == pytest.approx(84.5, rel=0.01)
    assert s["q_sum_N"] == pytest.approx(106, rel=0.01)
    assert s["stiffness_N_m"] == pytest.approx(5.9e7, rel=0.01)


def test_classical_defect_frequencies():
    f = bearing_frequencies(preset().bearing, 2400.0)
    assert f.ftf_Hz == pytest.approx(15.258, abs=0.01)
    assert f.bpfo_Hz == pytest.approx(122.064, abs=0.01)
    assert f.bpfi_Hz == pytest.approx(197.936, abs=0.01)
    assert f.bsf_Hz == pytest.approx(79.610, abs=0.01)
    assert f.bdf_Hz == pytest.approx(159.22, abs=0.01)


@pytest.mark.parametrize("omega_o", [-20.0, -8.8, 0.0, 3.0])
def test_race_frequency_ratio_is_diameter_ratio(omega_o):
    dv = derive(preset())
    f_i, f_o = race_frequencies(dv.omega_i, omega_o, n_balls=8, d_i=dv.d_i, d_o=dv.d_o)
    assert f_i / f_o == pytest.approx(dv.d_o / dv.d_i, rel=1e-12)
    # Both scale with (omega_i - omega_o): a backward spin raises them by 1 - omega_o / omega_i.
    f_i0, _ = race_frequencies(dv.omega_i, 0.0, n_balls=8, d_i=dv.d_i, d_o=dv.d_o)
    assert f_i / f_i0 == pytest.approx(1 - omega_o / dv.omega_i, rel=1e-12)


def test_prescribed_spin_law_values():
    # docs/model.rst §10: c_s = 6.35 gives 0, -15.0, -30.4, -46.1, -62.3, -78.8 rpm
    p635 = with_overrides(preset(), spin_coefficient=6.35)
    got = [float(spin_law_rpm(p635, t)) for t in T]
    np.testing.assert_allclose(got, [0, -15.0, -30.4, -46.1, -62.3, -78.8], atol=0.05)
    # the default is the named tables' law, whose c_s is fitted (model.spin), the same linear law
    from thermobearing.model.spin import get_law
    c = get_law("tables").coefficient
    np.testing.assert_allclose([float(spin_law_rpm(preset(), t)) for t in T], np.array(got) * c / 6.35, rtol=1e-9)
    assert prescribed_spin_rad_s(preset(), 600) < 0


def test_defect_geometry_section6():
    dv = derive(preset())
    assert math.degrees(dv.theta_i) == pytest.approx(3.22, abs=0.01)
    assert math.degrees(dv.theta_o) == pytest.approx(5.22, abs=0.01)
    h_i, h_o = geometric_drops_m(with_overrides(preset(), temperature_K=100))
    assert h_i * 1e6 == pytest.approx(8.20, abs=0.01)
    assert h_o * 1e6 == pytest.approx(13.34, abs=0.01)
    p100 = with_overrides(preset(), temperature_K=100)
    d100 = derive(p100)
    assert d100.impact_inner_N == pytest.approx(0.25, abs=0.005)
    assert d100.impact_outer_N == pytest.approx(0.155, abs=0.005)
    assert derive(with_overrides(p100, impact_mass="paper")).impact_inner_N == pytest.approx(3150, rel=0.01)


def test_masses_section1():
    dv = derive(preset())
    assert dv.m_i == pytest.approx(10.194, abs=1e-3)
    assert dv.m_o == pytest.approx(20.5e-3, rel=0.01)
    assert dv.j_o == pytest.approx(9.87e-6, rel=0.01)
