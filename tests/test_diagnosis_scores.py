"""What docs/diagnosis.rst §3 says of the ``scores`` line, on the records it cites: ``healthy`` is
``min_score`` less the best fault score (clipped at 0), each fault score is the family's best over
the three SES, so a verdict can come with a higher score for another family, or with a ``healthy``
score above its own family's. Skips without the recorded data (tests/datafiles.py)."""
from __future__ import annotations

import pytest

from thermobearing.diagnosis.verdict import diagnose
from thermobearing.io.readers import read_signal

from datafiles import need

FAULTS = ("outer", "inner", "ball")


def _diagnose(name):
    return diagnose(read_signal(need(name)))


def _healthy_is_the_shortfall(d):
    best = max(d.scores[k] for k in FAULTS)
    assert d.scores["healthy"] == pytest.approx(max(0.0, d.settings.min_score - best))
    for k in FAULTS:  # each family's best over the three SES, clipped at 0
        assert d.scores[k] == pytest.approx(max(0.0, max(m.contrast[k] for m in d.methods.values())))


def test_a_family_strong_in_the_raw_ses_only_can_outscore_the_verdict():
    d = _diagnose("cwru/222.mat")
    _healthy_is_the_shortfall(d)
    assert d.verdict == "ball" and d.method != "raw"
    assert d.scores["inner"] > d.scores["ball"] >= d.settings.min_score
    assert d.methods["raw"].contrast["inner"] == pytest.approx(d.scores["inner"])


def test_a_verdict_named_on_its_p_value_can_come_with_a_higher_healthy_score():
    d = _diagnose("cwru_fan_end/286.mat")
    _healthy_is_the_shortfall(d)
    assert d.verdict == "ball" and d.significance["ball"]["via"] == "cage"
    assert d.scores["healthy"] > d.scores["ball"] and d.significance["ball"]["significant"]
