"""Ball spots, several defects at once and distributed race defects (docs/model.rst §6): impact
timing against the kinematics with both rings turning (docs/diagnosis.rst §1), the spectral
pattern of a ball fault, superposition of defects, the race profiles, and the bad-input rules."""
import math

import numpy as np
import pytest

from thermobearing.analysis.envelope import squared_envelope_spectrum
from thermobearing.model.kinematics import bearing_frequencies
from thermobearing.model.params import ParameterError, preset, with_overrides
from thermobearing.model.simulate import derive, race_profile_m, simulate

RPM = 2 * math.pi / 60


def _rate(a, name):
    n, t0, t1 = a[f"n_impacts_{name}"], a[f"first_impact_{name}_s"], a[f"last_impact_{name}_s"]
    assert n > 10
    return (n - 1) / (t1 - t0)


@pytest.mark.parametrize("temperature_K", [100.0, 600.0])
def test_ball_spot_strikes_each_race_at_the_ball_spin_frequency(temperature_K):
    """Each race is struck once per ball revolution relative to the cage (BSF), so the impact
    sequence runs at 2 x BSF; at 600 K the outer ring spins backwards (-79 rpm) and the rate
    follows the kinematics with both rings turning (docs/diagnosis.rst §1) to 0.1 %."""
    p = with_overrides(preset(), defect="ball", spin_mode="prescribed", temperature_K=temperature_K,
                       duration_s=0.6, settle_time_s=0.0)
    a = simulate(p).attrs
    fq = bearing_frequencies(p.bearing, p.operating.speed_rpm, a["mean_omega_o_rpm"])
    for name in ("ball_on_inner", "ball_on_outer"):
        assert _rate(a, name) == pytest.approx(fq.bsf_Hz, rel=1e-3)
    both = (a["n_impacts_ball"] - 2) / (max(a["last_impact_ball_on_inner_s"], a["last_impact_ball_on_outer_s"])
                                         - min(a["first_impact_ball_on_inner_s"], a["first_impact_ball_on_outer_s"]))
    assert both == pytest.approx(fq.bdf_Hz, rel=2e-2)  # the two sequences interleave
    if temperature_K == 600.0:  # the spin matters: the fixed-ring BSF is off by more than 3 %
        fixed = bearing_frequencies(p.bearing, p.operating.speed_rpm, 0.0).bsf_Hz
        assert abs(_rate(a, "ball_on_inner") / fixed - 1) > 0.03
    # The spot at 90 deg from the inner contact reaches the outer race first, a quarter turn later.
    assert a["first_impact_ball_on_outer_s"] == pytest.approx(0.25 / fq.bsf_Hz, rel=2e-2)


def test_ball_fault_spectrum_shows_the_2bsf_family_with_cage_sidebands():
    """Squared envelope of the pedestal acceleration: lines at 2 x BSF and 4 x BSF, and sidebands at
    2 x BSF +- FTF (the spot orbits with the cage through the load zone), all well above the floor
    and within one bin of the kinematic values."""
    p = with_overrides(preset(), defect="ball", spin_mode="prescribed", temperature_K=300.0, duration_s=1.2,
                       settle_time_s=0.2, output_rate_Hz=10000.0)
    ds = simulate(p)
    a = ds.attrs
    x = ds["pedestal_acceleration"].values[ds["time"].values > 0.2]
    f, S = squared_envelope_spectrum(x, 10000.0, band_Hz=(1000.0, 4500.0))
    floor = np.median(S[(f > 20) & (f < 600)])
    bsf, ftf = a["f_ball_spin_Hz"], a["f_cage_Hz"]
    fq = bearing_frequencies(p.bearing, 2400.0, a["mean_omega_o_rpm"])
    assert bsf == pytest.approx(fq.bsf_Hz, rel=1e-3) and ftf == pytest.approx(fq.ftf_Hz, rel=1e-3)
    for f0 in (2 * bsf, 4 * bsf, 2 * bsf - ftf, 2 * bsf + ftf):
        i = np.argmin(abs(f - f0))
        k = i - 1 + int(np.argmax(S[i - 1:i + 2]))
        assert S[k] > 4 * floor, (f0, S[k] / floor)
        assert abs(f[k] - f0) <= f[1] - f[0]


def test_several_defects_keep_each_defects_impact_sequence():
    """inner + outer + ball, with a second inner defect half a turn away: every defect keeps the
    impact times it has alone (the timing follows the kinematics, not the forces), and the two
    inner defects double the inner count."""
    base = dict(spin_mode="prescribed", temperature_K=300.0, duration_s=0.3, settle_time_s=0.0)
    alone = {k: simulate(with_overrides(preset(), defect=k, **base)).attrs for k in ("inner", "outer", "ball")}
    mix = simulate(with_overrides(preset(), defect="inner+outer+ball", inner_extra_positions_deg=[180.0],
                                  **base)).attrs
    assert mix["n_impacts_outer"] == alone["outer"]["n_impacts_outer"]
    assert mix["first_impact_outer_s"] == pytest.approx(alone["outer"]["first_impact_outer_s"], abs=1e-9)
    assert mix["n_impacts_ball"] == alone["ball"]["n_impacts_ball"]
    assert abs(mix["n_impacts_inner"] - 2 * alone["inner"]["n_impacts_inner"]) <= 1
    assert mix["first_impact_inner_s"] <= alone["inner"]["first_impact_inner_s"]


def test_outer_waviness_of_order_n_balls_excites_bpfo_without_a_spot():
    """Outer-race waviness with as many lobes as balls: every ball meets a lobe at once, so the
    vertical force pulses at N x the cage-to-ring rate (BPFO) with no localized defect at all."""
    base = dict(defect="none", spin_mode="fixed", temperature_K=100.0, duration_s=0.5, settle_time_s=0.1)
    wavy = simulate(with_overrides(preset(), distributed="waviness", distributed_race="outer", waviness_order=8,
                                   waviness_amplitude_m=0.5e-6, **base))
    smooth = simulate(with_overrides(preset(), **base))
    bpfo = wavy.attrs["f_outer_defect_Hz"]

    def line(ds):
        x = ds["pedestal_force_z"].values[ds["time"].values > 0.1]
        f = np.fft.rfftfreq(x.size, 1 / 2500.0)
        amp = np.abs(np.fft.rfft(x - x.mean())) * 2 / x.size
        i = np.argmin(abs(f - bpfo))
        return amp[i - 1:i + 2].max()

    # (the smooth bearing has its own BPFO line: the varying compliance as the balls pass, 0.4 N here)
    assert line(wavy) > 5 * line(smooth)


def test_roughness_profile_has_the_rms_asked_and_is_seeded():
    p = with_overrides(preset(), distributed="roughness", roughness_rms_m=0.3e-6, roughness_max_order=50)
    r = race_profile_m(p)
    assert np.sqrt(np.mean(r**2)) == pytest.approx(0.3e-6, rel=1e-9)
    assert abs(r.mean()) < 1e-12
    np.testing.assert_array_equal(r, race_profile_m(p))
    other = race_profile_m(with_overrides(p, roughness_seed=1))
    assert not np.allclose(r, other)
    # Only orders 1..50: nothing above order 50 in the profile's spectrum.
    spec = np.abs(np.fft.rfft(r))
    assert spec[51:].max() < 1e-9 * spec[1:51].max()


def test_ball_spot_impact_force_is_the_rolling_m_v2_over_r():
    """F = m_b (omega_b r_b)^2 / r_b with omega_b the ball spin relative to the cage (docs/model.rst §6)."""
    p = with_overrides(preset(), defect="ball", temperature_K=100.0)
    dv = derive(p)
    omega_m = (dv.omega_i * dv.d_i) / (2 * dv.d_m)
    omega_b = (dv.omega_i - omega_m) * dv.d_i / dv.d_b
    m_b = 3100 * math.pi * (0.3125 * 25.4e-3) ** 3 / 6
    assert dv.impact_ball_inner_N == pytest.approx(m_b * omega_b**2 * dv.d_b / 2, rel=1e-12)
    assert dv.impact_ball_outer_N == dv.impact_ball_inner_N


@pytest.mark.parametrize("kw, key", [
    (dict(defect="inner+inner"), "defect.location"),
    (dict(defect="wheel"), "defect.location"),
    (dict(defect="outer", outer_extra_positions_deg=[271.0]), "defect.outer_extra_positions_deg"),
    (dict(defect="inner", outer_extra_positions_deg=[90.0]), "defect.outer_extra_positions_deg"),
    (dict(defect="ball", ball_number=9), "defect.ball_number"),
    (dict(defect="ball", ball_extra_numbers=[1]), "defect.ball_extra_numbers"),
    (dict(defect="ball", ball_size_deg=180.0), "defect.ball_size_deg"),
    (dict(defect="ball", ball_size_deg=0.05), "numerics.time_step_s"),
    (dict(size_deg=45.0), "defect.size_deg"),
])
def test_defects_the_model_cannot_represent_are_one_line_errors(kw, key):
    with pytest.raises(ParameterError) as exc:
        with_overrides(preset(), **kw)
    msg = str(exc.value)
    assert "\n" not in msg and key in msg
