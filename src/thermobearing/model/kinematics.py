"""Ball-bearing kinematics with both rings turning (docs/model.rst eq 14 and section 10; docs/diagnosis.rst §1).

Two forms are provided:

* :func:`defect_frequencies` -- the classical formulas in gamma = (d/D) cos(alpha), generalised to a
  turning outer ring (docs/diagnosis.rst §1). This is what monitoring uses.
* :func:`race_frequencies` -- the simulator's form, eq 14 with the raceway diameters d_i, d_o that
  include the internal clearance; with it f_I / f_O = d_o / d_i exactly for any omega_o.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from thermobearing.analysis.checks import check_int, check_number
from thermobearing.io.results import SavedAsJson
from thermobearing.model.catalogue import get_bearing
from thermobearing.renames import renamed_kwargs
from thermobearing.model.params import Bearing, RunParams

RPM = 2 * math.pi / 60  # rad/s per rpm


@dataclass(frozen=True, eq=False)
class DefectFrequencies(SavedAsJson):
    """Characteristic frequencies of a bearing at one operating point, in Hz.

    ``shaft_Hz`` (inner ring) and ``outer_Hz`` are the signed ring speeds; ``bdf_Hz``, the ball
    defect frequency, is 2 x BSF: a ball defect strikes both races once per ball revolution.
    :meth:`plot` draws them with their harmonics; :meth:`save` / :meth:`load` a JSON file.
    """

    shaft_Hz: float
    outer_Hz: float
    ftf_Hz: float
    bpfo_Hz: float
    bpfi_Hz: float
    bsf_Hz: float

    @property
    def bdf_Hz(self) -> float:
        return 2.0 * self.bsf_Hz

    def as_dict(self) -> dict[str, float]:
        d = asdict(self)
        d["bdf_Hz"] = self.bdf_Hz
        return d

    def __repr__(self) -> str:  # the dataclass repr would leave out bdf_Hz, a property
        return "DefectFrequencies(" + ", ".join(f"{k}={v!r}" for k, v in self.as_dict().items()) + ")"

    def plot(self, n_harmonics: int = 5, path=None, *, overwrite=False):
        """The frequencies and their first ``n_harmonics`` harmonics, as a matplotlib Figure;
        ``path`` also writes it (an existing file only with ``overwrite=True``)."""
        from thermobearing.model.plots import plot_frequencies

        return plot_frequencies(self, check_int(n_harmonics, "n_harmonics", 1, 100), path, overwrite)


@renamed_kwargs(rpm="speed_rpm")
def defect_frequencies(speed_rpm, outer_rpm=0.0, *, n_balls, ball_diameter_m, pitch_diameter_m,
                       contact_angle_deg=0.0) -> DefectFrequencies:
    """FTF, BPFO, BPFI, BSF and BDF with signed shaft and outer-ring speeds (docs/diagnosis.rst §1).

    ``speed_rpm`` is the shaft (inner-ring) speed (``rpm``: its deprecated spelling) and ``outer_rpm`` the outer ring's, both in rpm and
    signed (negative: turning against the shaft), as in :func:`~thermobearing.diagnosis.verdict.diagnose`.
    With f_i = speed_rpm / 60, f_o = outer_rpm / 60 and gamma = (d / D) cos(alpha):
    FTF = [f_i (1 - gamma) + f_o (1 + gamma)] / 2 in the ground frame;
    BPFO = Z abs(f_i - f_o) (1 - gamma) / 2; BPFI = Z abs(f_i - f_o) (1 + gamma) / 2;
    BSF = abs(f_i - f_o) (D / 2d) (1 - gamma^2); BDF = 2 BSF. With f_o = 0 these are Harris &
    Kotzalas' fixed-ring values (docs/model.rst §10 table).

    >>> round(defect_frequencies(2400.0, n_balls=8, ball_diameter_m=7.9375e-3,
    ...                          pitch_diameter_m=33.4772e-3).bpfi_Hz, 3)
    197.936
    """
    speed_rpm = check_number(speed_rpm, "speed_rpm", allowed="a finite shaft speed, rpm (signed)")
    outer_rpm = check_number(outer_rpm, "outer_rpm", allowed="a finite outer-ring speed, rpm (signed)")
    n_balls = check_int(n_balls, "n_balls", 1)
    pitch_diameter_m = check_number(pitch_diameter_m, "pitch_diameter_m", lo=0, lo_open=True)
    ball_diameter_m = check_number(ball_diameter_m, "ball_diameter_m", lo=0, hi=pitch_diameter_m, lo_open=True,
                                   hi_open=True, allowed=f"must be > 0 and < pitch_diameter_m = {pitch_diameter_m!r}")
    contact_angle_deg = check_number(contact_angle_deg, "contact_angle_deg", lo=0, hi=90, hi_open=True)
    gamma = ball_diameter_m / pitch_diameter_m * math.cos(math.radians(contact_angle_deg))
    inner_Hz, outer_Hz = speed_rpm / 60.0, outer_rpm / 60.0
    rel = abs(inner_Hz - outer_Hz)
    return DefectFrequencies(
        shaft_Hz=float(inner_Hz), outer_Hz=float(outer_Hz),
        ftf_Hz=(inner_Hz * (1 - gamma) + outer_Hz * (1 + gamma)) / 2,
        bpfo_Hz=n_balls * rel * (1 - gamma) / 2,
        bpfi_Hz=n_balls * rel * (1 + gamma) / 2,
        bsf_Hz=rel * pitch_diameter_m / (2 * ball_diameter_m) * (1 - gamma * gamma),
    )


@renamed_kwargs(rpm="speed_rpm")
def bearing_frequencies(bearing, speed_rpm, outer_rpm=0.0) -> DefectFrequencies:
    """:func:`defect_frequencies` of a bearing: a :class:`~thermobearing.model.sections.Bearing` or a
    catalogue name (:func:`~thermobearing.model.catalogue.get_bearing`), speeds in rpm (``rpm``: the
    deprecated spelling of ``speed_rpm``).

    >>> round(bearing_frequencies("6205-2RS", 1797).bpfi_Hz, 2)
    162.19
    """
    bearing = get_bearing(bearing)
    return defect_frequencies(speed_rpm, outer_rpm, n_balls=bearing.n_balls,
                              ball_diameter_m=bearing.ball_diameter_m,
                              pitch_diameter_m=bearing.pitch_diameter_m,
                              contact_angle_deg=bearing.contact_angle_deg)


def cage_speed(omega_i, omega_o, d_i, d_o, d_m):
    """Ball-set (cage) angular speed omega_m = (omega_i d_i + omega_o d_o) / (2 d_m) (docs/model.rst eq 14).

    Pure rolling on both races. The printed (1 + lambda_o dT) factor is left out: it multiplies a
    ratio of diameters that all scale by s_T (docs/model.rst §3).
    """
    return (omega_i * d_i + omega_o * d_o) / (2.0 * d_m)


def race_frequencies(omega_i, omega_o, *, n_balls, d_i, d_o):
    """Inner- and outer-defect impact rates f_I, f_O in Hz (docs/model.rst §10).

    f_I = N (omega_i - omega_m) / 2 pi = N (omega_i - omega_o) d_o / (4 pi d_m),
    f_O = N (omega_m - omega_o) / 2 pi = N (omega_i - omega_o) d_i / (4 pi d_m), with
    d_m = (d_i + d_o) / 2 so that f_I / f_O = d_o / d_i for any omega_o.
    """
    d_m = (d_i + d_o) / 2.0
    omega_m = cage_speed(omega_i, omega_o, d_i, d_o, d_m)
    return n_balls * (omega_i - omega_m) / (2 * math.pi), n_balls * (omega_m - omega_o) / (2 * math.pi)


def prescribed_spin_rad_s(p: RunParams, temperature_K=None):
    """Outer-ring spin of the prescribed closure (docs/model.rst §10), rad/s.

    omega_o(T) = -c_s omega_i (delta_0'(T) - delta_0) / d_0 with c_s of the run's named law
    ``model.spin_law`` (or ``model.spin_coefficient`` when set), for the run's own materials; see
    :mod:`thermobearing.model.spin`. Zero at T_0, negative (backward) above.
    """
    from thermobearing.model.spin import spin_rpm_for

    return spin_rpm_for(p, temperature_K) * RPM


def spin_law_rpm(p: RunParams, temperature_K=None):
    """:func:`prescribed_spin_rad_s` in rpm."""
    return prescribed_spin_rad_s(p, temperature_K) / RPM
