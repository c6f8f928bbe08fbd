"""Round trips: simulate each defect type at two temperatures and diagnose the pedestal
acceleration with diagnose() (docs/diagnosis.rst §2-3).

Documented conditions: prescribed spin (the same law diagnose() assumes from the temperature),
1 % random cage slip (``model.cage_slip_rms = 0.01``; without it every simulated fault is
strictly periodic and cepstral pre-whitening removes it as a discrete component), 1 s analysed
after 0.2 s settling at 12.5 kHz, white noise at 20 dB SNR, the default integration scheme. The
spin that diagnose() estimates from race-fault lines must lie within 6 rpm of the simulated one
(half an SES bin of BPFO, 0.5 Hz at 1 s).

Two rotors. The default is a balanced rotor (a constant unbalance of ISO 1940 grade G2.5 at
2400 rpm, ``model.unbalance_mode = "constant"``, ``model.unbalance_offset_m = 1e-5``: 6.4 N); it
stays on the bore at every temperature and every round trip is right at 100 and 500 K. The
``"ei"`` unbalance law (requested explicitly) makes the unbalance grow with the fit clearance, to
0.68 of the rotor weight at 500 K: the rotor then swings and rattles in the clearance
(docs/model.rst §10, "The rattle"), a converged motion of the model, and the 500 K records with a
defect read ``not diagnosable (impulsive)``: honest strict xfails.
"""
import pytest

from thermobearing import diagnose
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import simulate

SNR_DB = 20.0
RATTLE = ("500 K with a defect and the 'ei' unbalance law (0.68 W at the bore): the rotor swings through "
          "the clearance and the ring strikes the bore (in contact 24 % of the time, docs/model.rst §10, 'The "
          "rattle'); the diagnosis finds an impulsive band with no fault family in its SES (excess kurtosis "
          "40-160, also without slip) and answers not diagnosable")
# The healthy rotor at 500 K with the 'ei' law was read as a ball fault before varying_compliance
# (docs/diagnosis.rst §5): two slip-smeared windows near 3x and 5x BSF (237.3 Hz, 11 dB; 395.5 Hz,
# 5 dB) and one cage-rate line in the CPW SES; both windows lie within the slip-smeared lines of
# the ground-frame varying-compliance comb (Z f_c = 117.0 Hz) and its shaft products, and it is
# now read healthy.
#: The unbalance law that grows with the clearance (docs/model.rst §5); the default rotor is balanced.
EI = {"unbalance_mode": "ei", "unbalance_offset_m": 0.0}
KNOWN_MISSES = {
    # "ei" law only (reported in issue 14). Before the impulsive level of the diagnosis came in, these
    # three were read right (inner, outer, ball, spin within 2 rpm).
    ("inner", 500.0): RATTLE,
    ("outer", 500.0): RATTLE,
    ("ball", 500.0): RATTLE,
}
# The healthy 100 K record is marginal: the unbalance force turns with the shaft, so the varying
# compliance of the passing balls modulates it at BPFI, a real line of the model; with this noise
# seed the verdict is healthy, with other noise realisations at 10-30 dB it was read as inner.


def _case(defect, temperature_K, rotor):
    reason = KNOWN_MISSES.get((defect, temperature_K)) if rotor == "ei" else None
    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
    return pytest.param(defect, temperature_K, rotor, marks=marks, id=f"{defect}-{temperature_K:g}K-{rotor}")


@pytest.mark.parametrize("defect, temperature_K, rotor", [_case(d, t, r) for r in ("default", "ei")
                                                          for t in (100.0, 500.0)
                                                          for d in ("none", "inner", "outer", "ball")])
def test_simulated_fault_is_diagnosed(defect, temperature_K, rotor):
    p = with_overrides(preset(), defect=defect, temperature_K=temperature_K, spin_mode="prescribed",
                       cage_slip_rms=0.01, duration_s=1.2, settle_time_s=0.2, output_rate_Hz=12500.0,
                       snr_dB=SNR_DB, noise_seed=3, **(EI if rotor == "ei" else {}))
    ds = simulate(p)
    x = ds["pedestal_acceleration"].values[ds["time"].values > 0.2]
    # The simulation imposes its spin law (model.spin_law); the diagnosis is told which one.
    r = diagnose(x, 12500.0, bearing=p.bearing, speed_rpm=p.operating.speed_rpm, temperature_K=temperature_K,
                 spin_law=p.model.spin_law)
    expected = "healthy" if defect == "none" else defect
    assert r.verdict == expected, r.to_dict()["reason"]
    if defect != "none" and r.significance["ball"]["via"] == "cage" and defect == "ball":
        # Named by its cage comb, whose ratio is the cage's slip: no outer-ring spin is claimed.
        assert r.to_dict()["apparent_outer_rpm"] is None and r.apparent_slip is not None
    elif defect != "none":
        spin = r.to_dict()["apparent_outer_rpm"]
        assert spin == pytest.approx(ds.attrs["mean_omega_o_rpm"], abs=6.0)


def test_an_inner_fault_at_300_K_in_a_short_record_is_not_called_ball():
    """At 300 K on the paper's bearing at 2400 rpm, BPFI (200.4 Hz) lies 0.4 Hz from 5 f_r and BSF
    (80.6 Hz) 0.6 Hz from 2 f_r. In a 2.5 s record the inner comb cannot be told from the shaft
    harmonics, and its product BPFI - Z f_c (81.1 Hz) beside the 2 f_r line was read as 1 x BSF:
    the inner fault was called ``ball``. The ball windows now keep clear of the shaft lines' main
    lobes: never a wrong family; at 8 s the inner comb is resolved and stays the suspect."""
    for duration_s, allowed in ((2.5, ("inner", "not diagnosable")), (8.0, ("inner", "not diagnosable"))):
        p = with_overrides(preset(), defect="inner", temperature_K=300.0, spin_mode="prescribed",
                           output_rate_Hz=12500.0, duration_s=duration_s + 0.2,
                           **{"model.cage_slip_rms": 0.01, "sensor.snr_dB": 10.0})
        ds = simulate(p)
        x = ds["pedestal_acceleration"].values[ds["time"].values > 0.2]
        d = diagnose(x, 12500.0, bearing=p.bearing, speed_rpm=2400.0, temperature_K=300.0, spin_law=p.model.spin_law)
        assert d.verdict in allowed, (duration_s, d.reason)
        if duration_s == 8.0:
            assert d.verdict == "inner" or d.suspect == "inner", d.reason


def test_the_true_spin_does_not_lose_an_outer_fault_at_600_K():
    """A user's record (2 s at 25 kHz, settling kept) of a simulated outer defect at 600 K with the
    ring turning at -78 rpm (``tables`` law): read ``outer`` with no spin given (the symmetric 3 %
    window reaches the shifted BPFO), it read ``healthy`` given the true spin, because the first
    harmonic's window then held the load-zone sideband BPFO + abs(f_o), larger than the carrier,
    and the comb followed it off the higher harmonics (docs/diagnosis.rst §2)."""
    p = with_overrides(preset("paper2021"), defect="outer", temperature_K=600.0, spin_mode="prescribed",
                       cage_slip_rms=0.01, output_rate_Hz=25000.0, duration_s=2.0)
    ds = simulate(p)
    x = ds["pedestal_acceleration"].values
    spin = float(ds.attrs["mean_omega_o_rpm"])
    assert spin < -70.0
    for kw in ({}, {"outer_rpm": spin}, {"temperature_K": 600.0, "spin_law": "tables"}):
        d = diagnose(x, 25000.0, bearing="paper2021", speed_rpm=2400.0, **kw)
        assert d.verdict == "outer", (kw, d.reason)
