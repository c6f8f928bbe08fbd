"""Bearing catalogue: published defect multiples (docs/diagnosis.rst §1), lookup, TOML geometry."""
from __future__ import annotations

import math

import pytest

from thermobearing.model.catalogue import BEARINGS, NOTES, get_bearing, load_bearing_toml
from thermobearing.errors import InputError
from thermobearing.model.kinematics import bearing_frequencies
from thermobearing.model.params import INCH, Bearing


def close4(value: float, published: float) -> bool:
    """Agreement to 4 significant digits: relative difference at most 5e-4.

    CWRU rounded its published multiples (e.g. fan-end FTF 0.3817 where the geometry gives
    0.38164), so a relative tolerance is used rather than comparing rounded strings.
    """
    return abs(value - published) <= 5e-4 * abs(published)


# (catalogue name, BPFI, BPFO, FTF, fourth value, which the fourth is)
PUBLISHED = [
    ("6205-2RS", 5.4152, 3.5848, 0.39828, 4.7135, "BDF"),   # CWRU drive end
    ("6203-2RS", 4.9469, 3.0530, 0.3817, 3.9874, "BDF"),    # CWRU fan end
    ("MFPT", 4.7550, 3.2450, 0.4056, 2.5546, "BSF"),          # MFPT README
    ("ZA-2115", 8.9079, 7.0921, 0.4433, 4.1975, "BSF"),       # data/ims/manifest.json
]


@pytest.mark.parametrize("name,bpfi,bpfo,ftf,fourth,kind", PUBLISHED)
def test_published_multiples(name, bpfi, bpfo, ftf, fourth, kind):
    f = bearing_frequencies(get_bearing(name), 60.0)
    assert close4(f.bpfi_Hz, bpfi), f.bpfi_Hz
    assert close4(f.bpfo_Hz, bpfo), f.bpfo_Hz
    assert close4(f.ftf_Hz, ftf), f.ftf_Hz
    got = f.bdf_Hz if kind == "BDF" else f.bsf_Hz
    assert close4(got, fourth), got


def test_ims_frequencies_at_2000_rpm():
    f = bearing_frequencies(get_bearing("ims"), 2000)
    assert f.bpfo_Hz == pytest.approx(236.4, abs=0.05)
    assert f.bpfi_Hz == pytest.approx(296.9, abs=0.05)
    assert f.bsf_Hz == pytest.approx(139.9, abs=0.05)
    assert f.ftf_Hz == pytest.approx(14.8, abs=0.05)


def test_cwru_geometry_fields():
    de = get_bearing("6205-2RS")
    assert de.n_balls == 9
    assert de.ball_diameter_m == pytest.approx(0.3126 * INCH)
    assert de.pitch_diameter_m == pytest.approx(1.537 * INCH)
    assert de.outer_diameter_m == pytest.approx(2.0472 * INCH)
    assert de.width_m == pytest.approx(0.5906 * INCH)
    assert get_bearing("cwru-fe").n_balls == 8


def test_paper_is_default():
    assert get_bearing("paper2021") == Bearing()
    assert get_bearing() == Bearing()


@pytest.mark.parametrize("alias,target", [
    ("6205", "6205-2RS"), ("CWRU-DE", "6205-2RS"), ("6205-2rs", "6205-2RS"), ("cwru_de", "6205-2RS"),
    ("cwru-fe", "6203-2RS"), ("6203", "6203-2RS"), ("nice", "MFPT"), ("mfpt", "MFPT"),
    ("Paper2021", "paper2021"), ("skf 6204", "6204"), ("za2115", "ZA-2115"), ("IMS", "ZA-2115"),
])
def test_aliases_case_insensitive(alias, target):
    assert get_bearing(alias) is BEARINGS[target]


def test_every_entry_documented_and_valid():
    for name, b in BEARINGS.items():
        assert isinstance(b, Bearing) and NOTES[name]
        assert b.contact_angle_deg >= 0 and math.isfinite(b.internal_clearance_m)


def test_bearing_instance_passes_through():
    b = Bearing(n_balls=9)
    assert get_bearing(b) is b


def test_unknown_name_lists_known():
    with pytest.raises(InputError) as exc:
        get_bearing("6206")
    msg = str(exc.value)
    assert "\n" not in msg and "'6206'" in msg
    for name in BEARINGS:
        assert name in msg


def test_toml_custom_geometry(tmp_path):
    p = tmp_path / "my.toml"
    p.write_text('[bearing]\nname = "mine"\nn_balls = 9\nball_diameter_m = 0.3126e-1\n'
                 'pitch_diameter_m = 0.1\nouter_diameter_m = 0.2\nouter_ring_bore_m = 0.15\n'
                 'contact_angle_deg = 10\n')
    b = get_bearing(str(p))
    assert (b.name, b.n_balls, b.contact_angle_deg) == ("mine", 9, 10.0)
    assert get_bearing(p) == b
    assert load_bearing_toml(p) == b


def test_toml_base_entry(tmp_path):
    p = tmp_path / "de_hot.toml"
    p.write_text('[bearing]\nbase = "cwru-de"\ninternal_clearance_m = 20e-6\n')
    b = get_bearing(str(p))
    assert b.n_balls == 9 and b.internal_clearance_m == 20e-6
    assert b.pitch_diameter_m == BEARINGS["6205-2RS"].pitch_diameter_m


@pytest.mark.parametrize("text,needle", [
    ('[bearing]\nn_balls = 9\nfoo = 1\n', "unknown key 'foo'"),
    ('[other]\nx = 1\n', "no [bearing] table"),
    ('[bearing\nn_balls = 9\n', "not valid TOML"),
    ('[bearing]\nball_diameter_m = 0.05\npitch_diameter_m = 0.04\n', "ball_diameter_m"),
    ('[bearing]\nn_balls = "nine"\n', "n_balls"),
    ('[bearing]\nbase = "nope"\n', "unknown bearing 'nope'"),
])
def test_toml_errors_one_line(tmp_path, text, needle):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(InputError) as exc:
        get_bearing(str(p))
    msg = str(exc.value)
    assert "\n" not in msg and needle in msg, msg


def test_missing_toml():
    with pytest.raises(InputError, match="does not exist"):
        get_bearing("/nonexistent/dir/geometry.toml")
