"""The ground-frame varying-compliance comb (docs/diagnosis.rst §5, ``varying_compliance``).

A healthy bearing's balls pass the ground-fixed load zone at Z f_c; with the outer ring creeping
(the simulation's ``tables`` spin law: -1.03 Hz at 500 K, -0.50 Hz at 300 K) that comb is not at
BPFO, and its products with a load turning with the shaft, b Z f_c + a f_i, lie on the inner
pattern (BPFI = Z (f_i - f_c)). Diagnosed with the simulation's own spin law, such records are
called neither ``inner`` nor ``ball``; an inner-race defect, whose BPFI adds up with Z f_c to
Z f_i, keeps its verdict.
"""
from __future__ import annotations

import pytest

from thermobearing.diagnosis.evidence import FamilyEvidence, Line
from thermobearing.diagnosis.patterns import vc_explains, vc_window
from thermobearing.diagnosis.settings import DEFAULTS
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.model.catalogue import get_bearing
from thermobearing.model.params import preset, with_overrides
from thermobearing.model.simulate import simulate

FS, RPM = 50000.0, 2400.0


def _record(defect, temperature_K, snr_dB, seed):
    p = with_overrides(preset(), defect=defect, temperature_K=temperature_K, spin_mode="prescribed",
                       output_rate_Hz=FS, duration_s=1.2,
                       **{"sensor.snr_dB": snr_dB, "sensor.noise_seed": seed, "model.cage_slip_rms": 0.01})
    assert p.model.spin_law == "tables"
    return simulate(p)["pedestal_acceleration"].values[int(0.2 * FS):]


def _diagnose(x, temperature_K):
    return diagnose(x, FS, bearing=get_bearing("paper2021"), speed_rpm=RPM, temperature_K=temperature_K,
                    spin_law="tables")


@pytest.mark.parametrize("temperature_K, snr_dB, seed, family", [(500.0, 40.0, 0, "inner"), (300.0, 20.0, 1, "ball")])
def test_healthy_simulation_with_its_own_spin_law_is_not_called_faulty(temperature_K, snr_dB, seed, family):
    """Before the rule: 500 K ``inner`` (a comb at 0.966 x BPFI, lines 157, 197, 391, 588 Hz:
    VC products), 300 K ``ball`` (slip-smeared windows on the VC lattice near 239, 319, 398 Hz).
    The 300 K windows lie beside shaft harmonics (2 Z f_c = 239.2 Hz, 6 f_r = 240 Hz), whose main
    lobes the ball windows now keep clear of (``min_bins``), so there the rule is no longer what
    keeps the record from ``ball``: it need not fire, but the verdict must hold."""
    d = _diagnose(_record("none", temperature_K, snr_dB, seed), temperature_K)
    assert d.verdict in ("healthy", "not diagnosable"), d.reason
    if family == "ball":
        return
    assert any(family in m.vc_explained for m in d.methods.values()), d.reason
    assert "varying-compliance" in d.reason
    assert any(family in m["explained_by_varying_compliance"] for m in d.to_dict()["methods"].values())


def test_simulated_inner_fault_at_500_K_keeps_its_verdict_with_its_own_spin_law():
    d = _diagnose(_record("inner", 500.0, 20.0, 0), 500.0)
    assert d.verdict == "inner", d.reason


def _comb(fault, f0, freqs, ratio):
    lines = tuple(Line("harmonic", h, h * f0 * ratio, f, 20.0, True) for h, f in enumerate(freqs, 1))
    return FamilyEvidence(fault=fault, method="cpw", fundamental_Hz=f0, tolerance=0.03, lines=lines,
                          n_significant=len(freqs), n_sidebands=0, score=30.0, ratio=ratio, fundamental_dB=20.0)


def test_vc_window_needs_a_turning_ring_and_the_pass_sum_tells_a_defect_from_vc_products():
    """Z = 8, f_i = 40 Hz, f_c = 14.62 Hz: Z f_c = 116.96 Hz, BPFI = 203.04 Hz (sum Z f_i = 320 Hz)."""
    s, df, fr, z = DEFAULTS, 1.0, 40.0, 8
    assert vc_window(116.96, 116.96, s, df) is None          # a fixed outer ring: VC at BPFO
    centre, tol = vc_window(116.96, 125.21, s, df)            # BPFO 8.2 Hz away: resolved
    assert centre * (1 + tol) == pytest.approx(116.96 * (1 + s.speed_uncertainty))
    vc = _comb("varying compliance", 116.96, [116.96 * h for h in range(1, 6)], 1.0)
    products = [116.96 + 2 * fr, 3 * 116.96 + fr, 4 * 116.96 + 3 * fr - fr, 5 * 116.96 + 4 * fr - 2 * fr]
    fake = _comb("inner", 203.04, products, products[0] / 203.04)
    assert vc_explains(fake, vc, fr, z * fr, s, df)          # 196.96 + 116.96 != 320
    defect = _comb("inner", 203.04, [203.04 * h for h in (1, 2, 3)], 1.0)
    assert not vc_explains(defect, vc, fr, z * fr, s, df)    # 203.04 + 116.96 = 320: one cage
