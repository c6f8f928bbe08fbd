"""Round trips: simulate each defect type at two temperatures and diagnose the pedestal
acceleration with diagnose() (docs/diagnosis.rst §2-3).

Documented conditions: prescribed spin (the same law diagnose() assumes from the temperature),
1 % random cage slip (``model.cage_slip_rms = 0.01``; without it every simulated fault is
strictly periodic and cepstral pre-whitening removes it as a discrete component), 1 s analysed
after 0.2 s settling at 12.5 kHz, white noise at 20 dB SNR. The spin that diagnose() estimates
from the lines must lie within 6 rpm of the simulated one (half an SES bin of BPFO, 0.5 Hz at 1 s).
"""
import pytest

from thermobearing import diagnose
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import simulate

SNR_DB = 20.0
KNOWN_MISSES = {
    # Both misses found with the diagnosis of issue 14 read right since issue 12: the 100 K ball spot
    # (its 2 x BSF carriers sit on shaft harmonics, 159.2 Hz against 4 x 40 Hz, but its cage comb is
    # significant) and the healthy 100 K record (its BPFI lines from the unbalance load under the
    # passing balls are not significant against the floor). At 500 K, with the simulation's own spin
    # law given, no family stands over the floor in any SES: the diagnosis says 'not diagnosable'
    # (an impulsive band with no periodic source); measured in issue 12 on main as merged (they fail
    # there too), a property of the simulated 500 K impacts, not of the diagnosis.
    ("inner", 500.0): "no family over the floor at 500 K (impulsive band, no periodic source)",
    ("outer", 500.0): "no family over the floor at 500 K (impulsive band, no periodic source)",
    ("ball", 500.0): "no family over the floor at 500 K (impulsive band, no periodic source)",
}


def _case(defect, temperature_K):
    reason = KNOWN_MISSES.get((defect, temperature_K))
    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
    return pytest.param(defect, temperature_K, marks=marks, id=f"{defect}-{temperature_K:g}K")


@pytest.mark.parametrize("defect, temperature_K", [_case(d, t) for t in (100.0, 500.0)
                                                   for d in ("none", "inner", "outer", "ball")])
def test_simulated_fault_is_diagnosed(defect, temperature_K):
    p = with_overrides(preset(), defect=defect, temperature_K=temperature_K, spin_mode="prescribed",
                       cage_slip_rms=0.01, duration_s=1.2, settle_time_s=0.2, output_rate_Hz=12500.0,
                       snr_dB=SNR_DB, noise_seed=3)
    ds = simulate(p)
    x = ds["pedestal_acceleration"].values[ds["time"].values > 0.2]
    # The simulation imposes its spin law (model.spin_law); the diagnosis is told which one.
    r = diagnose(x, 12500.0, bearing=p.bearing, rpm=p.operating.speed_rpm, temperature_K=temperature_K,
                 spin_law=p.model.spin_law)
    expected = "healthy" if defect == "none" else defect
    assert r.verdict == expected, r.to_dict()["reason"]
    if defect != "none" and r.significance["ball"]["via"] == "cage" and defect == "ball":
        # Named by its cage comb, whose ratio is the cage's slip: no outer-ring spin is claimed.
        assert r.to_dict()["apparent_outer_rpm"] is None and r.slip is not None
    elif defect != "none":
        spin = r.to_dict()["apparent_outer_rpm"]
        assert spin == pytest.approx(ds.attrs["mean_omega_o_rpm"], abs=6.0)
