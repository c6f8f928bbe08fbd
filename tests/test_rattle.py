"""The outer ring's rattle at 400-600 K (docs/model.rst §10, "The rattle"): driven by the ``"ei"``
unbalance law (requested explicitly; the default is a balanced rotor), not by the step, and absent
for the default balanced rotor and without unbalance. Short runs (0.5 s, the last 0.3 s analysed)."""
import numpy as np
import pytest

from thermobearing.model import dynamics as dyn
from thermobearing.model.params import REFERENCE_NUMERICS, preset, with_overrides
from thermobearing.model.simulate import derive, integrate_record

#: The unbalance law that grows with the fit clearance (docs/model.rst §5): no longer the default.
EI = {"unbalance_mode": "ei", "unbalance_offset_m": 0.0}


def _motion(T, **kw):
    p = with_overrides(preset(), defect="inner", temperature_K=T, spin_mode="prescribed", duration_s=0.5,
                       settle_time_s=0.2, **kw)
    dv = derive(p)
    rec, _, _, _ = integrate_record(p, dv, progress=False)
    r = rec[(np.arange(rec.shape[0]) + 1) / p.numerics.record_rate_Hz > 0.2]
    e_o = np.hypot(r[:, dyn.R_YO], r[:, dyn.R_ZO])
    return r[:, dyn.R_CONTACT].mean(), e_o.min() / (dv.fit_clearance_m / 2)


def test_ei_unbalance_rattles_at_500K_with_any_step():
    # The unbalance of the "ei" law is 0.68 W at the bore at 500 K: the ring leaves the bore most of the
    # time, whichever scheme integrates it (measured 0.235 default, 0.228 reference, 0.221 at 0.5 us).
    c_default, e_default = _motion(500.0, **EI)
    c_ref, e_ref = _motion(500.0, **EI, **REFERENCE_NUMERICS)
    assert c_default < 0.5 and c_ref < 0.5
    assert e_default < 0.9 and e_ref < 0.9  # it crosses the clearance, not only lifts off
    assert c_default == pytest.approx(c_ref, abs=0.1)


@pytest.mark.parametrize("kw", [{}, {"unbalance_mode": "constant", "unbalance_offset_m": 0.0}],
                         ids=["default-balanced", "no-unbalance"])
def test_balanced_rotor_stays_on_the_bore_at_600K(kw):
    p = with_overrides(preset(), **kw)
    assert p.model.unbalance_mode == "constant"
    assert p.model.unbalance_offset_m == kw.get("unbalance_offset_m", 1e-5)  # the default: ISO 1940 G2.5
    contact, e_min = _motion(600.0, **kw)
    assert contact > 0.99
    assert e_min > 0.99


def test_at_300K_the_ei_ring_slides_along_the_bore_but_stays_seated():
    # At 300 K the "ei" law's unbalance (0.36 W) slides the ring along the bore (a swing of about
    # +-27 deg) without lifting it off.
    contact, e_min = _motion(300.0, **EI)
    assert contact > 0.99 and e_min > 0.98
