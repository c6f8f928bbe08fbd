"""A healthy simulated bearing's deterministic lines are not fault evidence (docs/diagnosis.rst §5).

The paper's bearing at 2400 rpm (1.2 s at 50 kHz, the 0.2 s settling dropped, 1 % cage slip, sensor
white noise): its varying-compliance comb at the BPFO harmonics and their intermodulation with
the shaft fall on the inner family (BPFI + BPFO = Z (f_i - f_o)) and near 2 x BSF; such a record is never
called faulty, while simulated faults at 20 dB keep their verdicts.
"""
from __future__ import annotations

import dataclasses

import pytest

from thermobearing.diagnosis.evidence import FamilyEvidence, Line
from thermobearing.diagnosis.levels import cage_sidebands
from thermobearing.diagnosis.patterns import intermodulation_of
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
    return simulate(p)["pedestal_acceleration"].values[int(0.2 * FS):]


@pytest.mark.parametrize("temperature_K, seed", [(100.0, 0), (500.0, 0), (500.0, 1)])
def test_healthy_simulation_at_30_dB_is_not_called_faulty(temperature_K, seed):
    """Before corroborate_verdict and ball_comb_cage: 100 K seed 0 ``inner`` (the raw SES's comb,
    which the CPW and kurtogram SES hold only beside rivals as strong), 500 K ``ball`` (a comb of
    157 Hz lines without cage modulation)."""
    d = diagnose(_record("none", temperature_K, 30.0, seed), FS, bearing=get_bearing("paper2021"), speed_rpm=RPM,
                 temperature_K=temperature_K)
    assert d.verdict in ("healthy", "not diagnosable"), d.reason


@pytest.mark.parametrize("defect, temperature_K", [("outer", 100.0), ("ball", 500.0)])
def test_simulated_faults_at_20_dB_keep_their_verdicts(defect, temperature_K):
    d = diagnose(_record(defect, temperature_K, 20.0, 0), FS, bearing=get_bearing("paper2021"), speed_rpm=RPM,
                 temperature_K=temperature_K)
    assert d.verdict == defect, d.reason


def _comb(fault, f0, found, ratio, sidebands=()):
    lines = tuple(Line("harmonic", h, h * f0 * ratio, f, 20.0, True) for h, f in found)
    lines += tuple(Line(kind, h, 0.0, 0.0, p, True) for kind, h, p in sidebands)
    return FamilyEvidence(fault=fault, method="cpw", fundamental_Hz=f0, tolerance=0.03, lines=lines,
                          n_significant=len(found), n_sidebands=len(sidebands), score=30.0, ratio=ratio,
                          fundamental_dB=20.0)


def test_an_inner_comb_of_shaft_intermodulation_products_is_told_from_an_inner_defect():
    """Z = 8, f_i = 40 Hz, BPFO = 122.06 Hz, BPFI = 197.94 Hz (BPFI + BPFO = 320 Hz). Lines at
    b x F_o + a x f_i (abs(a) <= 2) read as an inner comb 2.5 % fast: intermodulation. A defect's
    comb at the same cage speed as the outer comb (F_i + F_o = 320 Hz) is not, though its lines
    are on the same lattice too."""
    bpfo, bpfi, fr = 122.06, 197.94, 40.0
    outer = _comb("outer", bpfo, [(h, h * bpfo * 0.9962) for h in (2, 3, 4, 5)], 0.9962)
    fo = bpfo * 0.9962
    products = [fo + 2 * fr, 3 * fo + fr, 5 * fo, 7 * fo - fr]
    fake = _comb("inner", bpfi, list(zip((1, 2, 3, 4), products)), products[-1] / (4 * bpfi))
    df = 1.0
    assert intermodulation_of(fake, outer, fr, bpfi + bpfo, DEFAULTS, df)
    r = (bpfi + bpfo - fo) / bpfi  # the cage speed the outer comb measured
    defect = _comb("inner", bpfi, [(h, h * bpfi * r) for h in (1, 2, 3)], r)
    assert not intermodulation_of(defect, outer, fr, bpfi + bpfo, DEFAULTS, df)


def test_a_cage_sideband_stronger_than_its_carrier_is_not_cage_modulation():
    ev = _comb("ball", 159.2, [(1, 157.0), (3, 471.0)], 0.986,
               sidebands=[("lower sideband", 3, 25.0), ("upper sideband", 1, 15.0)])
    assert cage_sidebands(ev) == 1  # the order-1 one (15 dB, under its 20 dB line) counts
    assert cage_sidebands(dataclasses.replace(ev, lines=ev.lines[:-1])) == 0


def test_a_comb_of_healthy_lines_with_one_cage_sideband_is_not_a_ball_fault():
    """500 K, 40 dB sensor noise, seed 1: a comb of Z f_c + f_i lines (157, 314, 471, 628 Hz, ratio
    0.982 to 2 x BSF) with one cage sideband (3 x - FTF, 10.7 dB) read ``ball`` while one
    sideband was enough; ``ball_min_cage`` = 2 (docs/diagnosis.rst §5)."""
    x = _record("none", 500.0, 40.0, 1)
    d = diagnose(x, FS, bearing=get_bearing("paper2021"), speed_rpm=RPM, temperature_K=500.0)
    assert d.verdict in ("healthy", "not diagnosable"), d.reason
    one = dataclasses.replace(DEFAULTS, ball_min_cage=1)
    d1 = diagnose(x, FS, bearing=get_bearing("paper2021"), speed_rpm=RPM, temperature_K=500.0, settings=one)
    assert d1.verdict == "ball"  # the case the default guards against


def test_a_ball_comb_needs_two_cage_sidebands_no_stronger_than_their_carriers():
    from thermobearing.diagnosis.levels import qualifies

    harmonics = ((1, 116.0), (2, 232.0), (3, 348.0))
    one = _comb("ball", 116.0, harmonics, 1.0, sidebands=(("lower sideband", 2, 12.0),))
    two = _comb("ball", 116.0, harmonics, 1.0, sidebands=(("lower sideband", 2, 12.0), ("upper sideband", 3, 11.0)))
    loud = _comb("ball", 116.0, harmonics, 1.0, sidebands=(("lower sideband", 2, 12.0), ("upper sideband", 3, 25.0)))
    assert not qualifies(one, 30.0, DEFAULTS)
    assert qualifies(two, 30.0, DEFAULTS)
    assert not qualifies(loud, 30.0, DEFAULTS)  # a sideband over its 20 dB carrier is no modulation


def test_a_not_diagnosable_method_says_which_families_and_what_a_comb_lacks():
    from thermobearing.diagnosis.levels import method_decision

    inner = _comb("inner", 160.0, ((1, 160.0), (2, 320.0), (3, 480.0)), 1.0)
    outer = _comb("outer", 107.0, ((1, 107.0), (2, 214.0), (3, 321.0)), 1.0)
    v, margin, cause = method_decision({"inner": inner, "outer": outer}, {"inner": 30.0, "outer": 25.0}, DEFAULTS)
    assert (v, margin) == ("not diagnosable", 0.0)
    assert cause == "inner (30.0) and outer (25.0) of similar strength (within ambiguity_ratio 0.6)"
    v, margin, cause = method_decision({"inner": inner, "outer": outer}, {"inner": 30.0, "outer": 5.0}, DEFAULTS)
    assert (v, cause) == ("inner", "") and margin == 25.0
    lone = _comb("outer", 107.0, ((1, 107.0),), 1.0)
    v, _, cause = method_decision({"outer": lone}, {"outer": 15.0}, DEFAULTS)
    assert v == "not diagnosable"
    assert cause == "an outer comb scoring 15.0 that does not qualify (1 significant harmonic, 2 needed)"
