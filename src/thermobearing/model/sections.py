"""The parameter groups of a run: validated, frozen dataclasses (docs/model.rst §1 and 7).

One class per concept: bearing geometry (:class:`Bearing`), materials (:class:`BearingMaterial`,
:class:`PedestalMaterial`), pedestal, operating condition, defect, model options, numerics and
sensor. Every default is the value of docs/model.rst §1 and 7; every field carries its unit in its
name and, in its metadata, a one-line description and the allowed range, checked on construction.
:class:`~thermobearing.model.params.RunParams` bundles them (:data:`SECTIONS`) and checks the
constraints that span groups; :mod:`thermobearing.model.params` re-exports every name here.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from thermobearing.model.validated import INCH, ParameterError, _f, _Validated

GRAVITY_M_S2 = 9.81


@dataclass(frozen=True)
class Bearing(_Validated):
    """Ball-bearing geometry (docs/model.rst §1). Diameters at the reference temperature."""

    section = "bearing"
    name: str = _f("paper2021", "designation, for reports only")
    n_balls: int = _f(8, "number of balls N", 3, 100)
    ball_diameter_m: float = _f(0.3125 * INCH, "ball diameter d_b", 1e-4, 1.0)
    pitch_diameter_m: float = _f(1.318 * INCH, "pitch diameter d_m", 1e-3, 5.0)
    contact_angle_deg: float = _f(0.0, "nominal contact angle (kinematics only)", 0.0, 60.0)
    outer_diameter_m: float = _f(47e-3, "outer-ring outside diameter d_0", 1e-3, 5.0)
    outer_ring_bore_m: float = _f(40.6e-3, "outer-ring shoulder bore D_2, for m_o and J_o", 1e-3, 5.0)
    width_m: float = _f(15e-3, "ring width B", 1e-4, 1.0)
    groove_conformity_inner: float = _f(0.52, "inner groove radius / d_b (f_i)", 0.5, 1.0, lo_open=True)
    groove_conformity_outer: float = _f(0.52, "outer groove radius / d_b (f_o)", 0.5, 1.0, lo_open=True)
    internal_clearance_m: float = _f(10e-6, "diametral internal clearance P_d", 0.0, 1e-3)

    def _check(self):
        db, dm = self.ball_diameter_m, self.pitch_diameter_m
        if db >= dm:
            raise ParameterError(f"bearing.ball_diameter_m = {db:g} is not allowed: must be < "
                                 f"pitch_diameter_m = {dm:g} (the balls do not fit between the raceways)")
        # Neighbouring balls must not overlap: chord between centres > d_b.
        chord = dm * math.sin(math.pi / self.n_balls)
        if chord <= db:
            raise ParameterError(f"bearing.n_balls = {self.n_balls} is not allowed: {self.n_balls} balls of "
                                 f"{db * 1e3:g} mm overlap on a {dm * 1e3:g} mm pitch circle "
                                 f"(at most {int(math.pi / math.asin(min(1.0, db / dm)))})")
        if self.outer_diameter_m <= dm + db:
            raise ParameterError(f"bearing.outer_diameter_m = {self.outer_diameter_m:g} is not allowed: must be > "
                                 f"pitch_diameter_m + ball_diameter_m = {dm + db:g}")
        if not dm < self.outer_ring_bore_m < self.outer_diameter_m:
            # The shoulder bore lies between the pitch circle and the OD.
            raise ParameterError(f"bearing.outer_ring_bore_m = {self.outer_ring_bore_m:g} is not allowed: must lie "
                                 f"between pitch_diameter_m = {dm:g} and outer_diameter_m = {self.outer_diameter_m:g}")

    @property
    def inner_race_diameter_m(self) -> float:
        """d_i = d_m - d_b - P_d/2 (docs/model.rst §1)."""
        return self.pitch_diameter_m - self.ball_diameter_m - self.internal_clearance_m / 2

    @property
    def outer_race_diameter_m(self) -> float:
        """d_o = d_m + d_b + P_d/2 (docs/model.rst §1)."""
        return self.pitch_diameter_m + self.ball_diameter_m + self.internal_clearance_m / 2


@dataclass(frozen=True)
class Material(_Validated):
    """Isotropic elastic material with linear thermal expansion."""

    section = "material"
    name: str = _f("Si3N4", "material name, for reports only")
    youngs_modulus_Pa: float = _f(3.3e11, "Young's modulus E", 1e6, 2e12)
    poisson_ratio: float = _f(0.26, "Poisson's ratio", 0.0, 0.5, hi_open=True)
    density_kg_m3: float = _f(3100.0, "density", 1.0, 3e4)
    expansion_per_K: float = _f(2.8e-6, "linear thermal expansion coefficient", -1e-4, 1e-4)


@dataclass(frozen=True)
class BearingMaterial(Material):
    """Material of rings and balls (Si3N4, docs/model.rst Table 2: lambda_o)."""

    section = "bearing_material"


@dataclass(frozen=True)
class PedestalMaterial(Material):
    """Material of the pedestal (steel, docs/model.rst Table 2: lambda_p)."""

    section = "pedestal_material"
    name: str = _f("steel", "material name, for reports only")
    youngs_modulus_Pa: float = _f(2.16e11, "Young's modulus E", 1e6, 2e12)
    poisson_ratio: float = _f(0.3, "Poisson's ratio", 0.0, 0.5, hi_open=True)
    density_kg_m3: float = _f(7850.0, "density", 1.0, 3e4)
    expansion_per_K: float = _f(1.25e-5, "linear thermal expansion coefficient", -1e-4, 1e-4)


@dataclass(frozen=True)
class Pedestal(_Validated):
    """Pedestal ring and its contact with the outer ring (docs/model.rst §1, 2, eqs 23-25)."""

    section = "pedestal"
    outer_diameter_m: float = _f(0.120, "pedestal outside diameter D_1", 1e-3, 10.0)
    width_m: float = _f(0.010, "pedestal width L (cancels in eq 2)", 1e-4, 1.0)
    fit_clearance_m: float = _f(3e-6, "diametral fit clearance delta_0 at reference_temperature_K", 0.0, 1e-3)
    reference_temperature_K: float = _f(100.0, "temperature T_0 at which delta_0 holds", 1.0, 3000.0)
    contact_stiffness_N_m: float = _f(2.5e8, "Hooke contact stiffness k_p (eq 24)", 1e3, 1e12)
    contact_damping_N_s_m: float = _f(0.0, "contact damping c_p (eq 24)", 0.0, 1e7)
    tangential_damping_N_s_m: float = _f(0.0, "tangential damping c_t at the fit (not in the paper): while in contact, "
                                         "a viscous force -c_t v_c on the ring centre against its velocity v_c along "
                                         "the bore; 0 is the paper", 0.0, 1e7)
    friction_coefficient: float = _f(0.2, "Coulomb friction f_p (eq 25)", 0.0, 2.0)
    friction_velocity_m_s: float = _f(5e-3, "regularisation velocity v_eps_p of the friction sign", 1e-6, 10.0)


@dataclass(frozen=True)
class Operating(_Validated):
    """Operating condition (docs/model.rst §7); the shaft speed may follow a profile (§3)."""

    section = "operating"
    temperature_K: float = _f(300.0, "operating temperature T", 0.0, 3000.0, lo_open=True)
    speed_rpm: float = _f(2400.0, "inner-ring (shaft) speed, anticlockwise; the start speed of a ramp", 0.0, 1e5)
    load_N: float = _f(100.0, "radial load W, applied as the rotor weight m_i g along -Z (m_i = W / 9.81 m/s^2); with rotor_mass_kg set the load is m_i g and load_N is not used", 1e-3, 1e6)
    rotor_mass_kg: float | None = _f(None, "inner ring + lumped rotor m_i; its weight m_i g is then the radial load and load_N is not used; unset: W/g", 1e-4, 1e5,
                                     optional=True)
    speed_profile: str = _f("constant", "shaft speed in time: constant speed_rpm; ramp from speed_rpm to "
                            "ramp_end_rpm; or the table speed_table_s / speed_table_rpm (linear between points)",
                            choices=("constant", "ramp", "table"))
    ramp_end_rpm: float = _f(2400.0, "speed at the end of a ramp", 0.0, 1e5)
    ramp_start_s: float = _f(0.0, "time at which a ramp starts (speed_rpm before)", 0.0, 1e4)
    ramp_duration_s: float = _f(1.0, "duration of a ramp (ramp_end_rpm after)", 0.0, 1e4, lo_open=True)
    speed_table_s: tuple = _f((), "times of the speed table, strictly increasing (speed held before the first "
                              "and after the last)", 0.0, 1e4, max_len=10000)
    speed_table_rpm: tuple = _f((), "shaft speeds of the speed table", 0.0, 1e5, max_len=10000)

    def _check(self):
        if self.speed_profile != "constant" and not self.max_speed_rpm > 0:
            raise ParameterError(f"operating.speed_profile = {self.speed_profile!r} is not allowed with a shaft that "
                                 "never turns: some speed of the profile must be > 0")
        if self.speed_profile != "table":
            return
        ts, rs = self.speed_table_s, self.speed_table_rpm
        if len(ts) < 2 or len(ts) != len(rs):
            raise ParameterError(f"operating.speed_table_s ({len(ts)} times) and operating.speed_table_rpm "
                                 f"({len(rs)} speeds) are not allowed: give the same number of each, at least 2")
        for a, b in zip(ts, ts[1:]):
            if not b > a:
                raise ParameterError(f"operating.speed_table_s = {list(ts)!r} is not allowed: times must increase "
                                     f"strictly ({a:g} is followed by {b:g})")

    def speed_points(self) -> tuple[tuple[float, ...], tuple[float, ...]] | None:
        """(times in s, speeds in rpm) of the piecewise-linear profile, or None at constant speed."""
        if self.speed_profile == "constant":
            return None
        if self.speed_profile == "ramp":
            t0 = self.ramp_start_s
            return (t0, t0 + self.ramp_duration_s), (self.speed_rpm, self.ramp_end_rpm)
        return self.speed_table_s, self.speed_table_rpm

    @property
    def max_speed_rpm(self) -> float:
        """Highest shaft speed of the run (the profile's maximum)."""
        pts = self.speed_points()
        return self.speed_rpm if pts is None or not pts[1] else float(max(pts[1]))


#: Localized defect kinds of ``defect.location`` (joined by "+" for several at once).
DEFECT_KINDS = ("inner", "outer", "ball")


def defect_parts(location: str) -> tuple[str, ...]:
    """The defect kinds in ``defect.location`` ("none" -> (), "inner+ball" -> ("inner", "ball"))."""
    return () if location == "none" else tuple(location.split("+"))


@dataclass(frozen=True)
class Defect(_Validated):
    """Localized defects on the races and on balls, and a distributed race defect (docs/model.rst §6).

    Every race defect is ``size_deg`` wide; ``inner_extra_positions_deg`` and
    ``outer_extra_positions_deg`` add defects on a race that ``location`` names, and
    ``ball_extra_numbers`` spots on more balls (all ``ball_size_deg`` wide).
    """

    section = "defect"
    location: str = _f("inner", "localized defects: none, inner, outer, ball, or several joined by '+' "
                       "(e.g. inner+ball)")
    size_deg: float = _f(2.0, "angular width theta_s of each race defect", 0.0, 90.0, lo_open=True)
    inner_position_deg: float = _f(0.0, "inner defect azimuth psi_si0 at t = 0", -360.0, 360.0)
    outer_position_deg: float = _f(270.0, "outer defect azimuth phi_so0 on the outer ring", -360.0, 360.0)
    inner_extra_positions_deg: tuple = _f((), "azimuths of further inner-race defects at t = 0", -360.0, 360.0,
                                          max_len=15)
    outer_extra_positions_deg: tuple = _f((), "azimuths of further outer-race defects on the outer ring",
                                          -360.0, 360.0, max_len=15)
    ball_number: int = _f(1, "ball j that carries the spot (ball 1 starts at azimuth 0)", 1, 100)
    ball_extra_numbers: tuple = _f((), "further balls with a spot (whole numbers)", 1, 100, max_len=15)
    ball_size_deg: float | None = _f(None, "angular width of a ball spot, seen from the ball centre; unset: "
                                     "the chord of size_deg on the inner race (2 theta_i of eq 13)", 0.0, 180.0,
                                     lo_open=True, hi_open=True, optional=True)
    ball_spot_angle_deg: float = _f(90.0, "spot angle on the ball at t = 0, from the inner-race contact, "
                                    "in the ball's spin direction", -360.0, 360.0)
    impact_mass: str = _f("ball", "mass in eqs 15/19: ball mass or the paper's ring mass", choices=("ball", "paper"))
    impulse_shape: str = _f("rect", "time shape of the impact pulse", choices=("rect", "halfsine"))
    impact_duration_s: float = _f(4e-4, "impact pulse duration tau_imp", 1e-7, 0.1)
    contact: str = _f("lose", "ball contact inside the defect window", choices=("lose", "geometric"))
    impact_moment: bool = _f(True, "include the moment of the inclined impact force (eq 22)")
    distributed: str = _f("none", "distributed race defect: none, waviness or roughness",
                          choices=("none", "waviness", "roughness"))
    distributed_race: str = _f("outer", "race that carries the distributed defect", choices=("inner", "outer"))
    waviness_order: int = _f(10, "waviness order: lobes around the race", 1, 500)
    waviness_amplitude_m: float = _f(0.5e-6, "waviness amplitude (radial, peak)", 0.0, 1e-4)
    roughness_rms_m: float = _f(0.2e-6, "RMS of the random roughness (radial)", 0.0, 1e-4)
    roughness_max_order: int = _f(200, "highest order of the random roughness (orders 1 to max, equal "
                                  "amplitudes, random phases)", 1, 2000)
    roughness_seed: int = _f(0, "random roughness seed", 0, 2**63 - 1)

    def _check(self):
        parts = defect_parts(self.location)
        if self.location != "none" and (any(k not in DEFECT_KINDS for k in parts) or len(set(parts)) != len(parts)):
            raise ParameterError(f"defect.location = {self.location!r} is not allowed: none, inner, outer, ball, "
                                 "or several of inner, outer, ball joined by '+' (each once, e.g. 'inner+ball')")
        for kind in ("inner", "outer"):
            extra = getattr(self, f"{kind}_extra_positions_deg")
            if extra and kind not in parts:
                raise ParameterError(f"defect.{kind}_extra_positions_deg = {list(extra)!r} is not allowed without "
                                     f"an {kind} defect in defect.location = {self.location!r}")
            pos = [getattr(self, f"{kind}_position_deg"), *extra]
            for i, a in enumerate(pos):
                for b in pos[:i]:
                    gap = abs((a - b + 180.0) % 360.0 - 180.0)
                    if gap <= self.size_deg:
                        raise ParameterError(
                            f"defect.{kind}_extra_positions_deg: the {kind} defects at {b:g} and {a:g} deg overlap "
                            f"({gap:g} deg apart, each defect.size_deg = {self.size_deg:g} wide): the model "
                            f"represents separate spots only; give positions more than defect.size_deg apart")
        if self.ball_extra_numbers:
            if "ball" not in parts:
                raise ParameterError(f"defect.ball_extra_numbers = {list(self.ball_extra_numbers)!r} is not "
                                     f"allowed without a ball defect in defect.location = {self.location!r}")
            nums = [self.ball_number, *self.ball_extra_numbers]
            if any(not float(n).is_integer() for n in nums) or len(set(nums)) != len(nums):
                raise ParameterError(f"defect.ball_extra_numbers = {list(self.ball_extra_numbers)!r} is not allowed: "
                                     f"whole ball numbers, each once and other than defect.ball_number = "
                                     f"{self.ball_number} (one spot per ball)")

    @property
    def parts(self) -> tuple[str, ...]:
        """The localized defect kinds (see :func:`defect_parts`)."""
        return defect_parts(self.location)

    def ball_numbers(self) -> tuple[int, ...]:
        """Numbers of the balls with a spot (empty without a ball defect)."""
        if "ball" not in self.parts:
            return ()
        return (self.ball_number, *(int(n) for n in self.ball_extra_numbers))


@dataclass(frozen=True)
class Model(_Validated):
    """Open modelling choices (docs/model.rst §3-5, 10, 13)."""

    section = "model"
    spin_mode: str = _f("dynamic", "outer-ring spin: eq 22, prescribed law, or fixed",
                        choices=("dynamic", "prescribed", "fixed"))
    spin_law: str = _f("tables", "named outer-ring spin law of the prescribed mode (section 10, model.spin)",
                       choices=("rolling", "tables", "tables-2pi", "experiment"))
    spin_coefficient: float | None = _f(None, "c_s of the prescribed spin law; unset: the constant of spin_law "
                                        "(section 10)", 0.0, 100.0, optional=True)
    prescribed_spin_slip: str = _f("rolling", "prescribed spin in the pedestal slip velocity v_t (eq 25): rolling "
                                   "(left out: the friction only dissipates) or sliding (the literal eq 25; the imposed "
                                   "spin then feeds a whirl at 500-600 K)", choices=("rolling", "sliding"))
    traction_coefficient: float = _f(0.002, "ball-raceway rolling-drag coefficient mu_t", 0.0, 1.0)
    friction_limit: float = _f(0.1, "ball-raceway Coulomb limit mu (|mu_t| <= mu)", 0.0, 1.0)
    traction_velocity_m_s: float = _f(1e-3, "regularisation velocity v_eps_b of the traction sign", 1e-6, 10.0)
    contact_damping_s: float = _f(1e-5, "stiffness-proportional Hertz contact damping beta", 0.0, 1e-2)
    unbalance_mode: str = _f("constant", "unbalance eccentricity law F_e (section 5): constant (e_F = e_u0, a "
                             "balanced rotor by default), ei (e_i(t) + e_u0, grows with the clearance and makes the "
                             "ring rattle at 400-600 K) or clearance", choices=("ei", "clearance", "constant"))
    unbalance_offset_m: float = _f(1e-5, "constant eccentricity e_u0 (default 10 um: ISO 1940 G2.5 at 2400 rpm, "
                                   "6.4 N at 100 N; a choice the paper leaves open, section 5)", 0.0, 1e-2)
    unbalance_phase_deg: float = _f(0.0, "unbalance phase phi_e0", -360.0, 360.0)
    clearance_formula: str = _f("paper", "fit clearance vs temperature (eq 2)", choices=("paper", "linear"))
    interference_fit: str = _f("held", "below the temperature at which the fit clearance delta_0'(T) closes (eq 2; "
                               "an interference fit, outside the paper's 100-600 K): held (the ring sits line-to-line "
                               "in the bore and does not spin, whatever spin_mode) or refuse (an error)",
                               choices=("held", "refuse"))
    eq14_literal: bool = _f(False, "apply the printed (1 + lambda_o dT) factor of eq 14")
    ball_centrifugal: bool = _f(False, "add the ball centrifugal force to the outer contacts")
    initial_condition: str = _f("paper", "initial state (section 9); centred: both rings at O, at rest",
                                 choices=("paper", "static", "centred"))
    outer_contact_direction: str = _f("phi", "direction of Q_j on the outer ring: phi_j of eqs 11-12, or psi_j "
                                      "(equal and opposite to the inner-ring force, exactly conservative)",
                                      choices=("phi", "psi"))
    outer_ring_mass_kg: float | None = _f(None, "outer-ring mass m_o; unset: from geometry and density", 1e-5, 100.0,
                                          optional=True)
    outer_ring_inertia_kg_m2: float | None = _f(None, "outer-ring polar inertia J_o; unset: from m_o", 1e-12, 10.0,
                                                optional=True)
    gravity_m_s2: float = _f(GRAVITY_M_S2, "gravitational acceleration g (0, or 1e-3 and more)", 0.0, 100.0)
    cage_slip_rms: float = _f(0.0, "random slip of the ball set: RMS of the relative fluctuation of the cage "
                              "speed of eq 14 (real bearings: 0.01-0.02; 0 is pure rolling)", 0.0, 0.2)
    cage_slip_time_s: float = _f(0.01, "correlation time of the cage slip (first-order random process)",
                                 1e-4, 10.0)
    cage_slip_seed: int = _f(0, "cage slip generator seed", 0, 2**63 - 1)

    def _check(self):
        if 0.0 < self.gravity_m_s2 < 1e-3:
            raise ParameterError(f"model.gravity_m_s2 = {self.gravity_m_s2!r} is not allowed: 0 (no gravity) or "
                                 ">= 0.001")


@dataclass(frozen=True)
class Numerics(_Validated):
    """Integrator and output (docs/model.rst §8)."""

    section = "numerics"
    time_step_s: float = _f(1.0 / 150000.0, "fixed RK4 step dt (default 1/150000 s = 6.67 us, three steps per record interval; the "
                            "1 us reference scheme: 1e-6 with fixed friction regularization)", 1e-9, 1e-3)
    duration_s: float = _f(1.0, "simulated time, settling included", 0.0, 1e4, lo_open=True)
    settle_time_s: float = _f(0.2, "initial transient, excluded from the spectra", 0.0, 1e4)
    record_rate_Hz: float = _f(50000.0, "internal record rate (divides 1/dt)", 1.0, 1e8)
    output_rate_Hz: float = _f(2500.0, "output sample rate (divides record_rate_Hz)", 1.0, 1e8)
    output: str = _f("decimate", "anti-alias decimation or plain sub-sampling", choices=("decimate", "sample"))
    n_fft: int = _f(2001, "samples in the analysed spectrum", 16, 10**8)
    store_ball_forces: bool = _f(False, "store per-ball contact forces in the result")
    friction_regularization: str = _f("adaptive", "pedestal friction sign: adaptive (v_eps_p grows with Q_p so that "
                                      "the step is set by the 25 kHz ring mode) or fixed v_eps_p (needs about 1 us)",
                                      choices=("adaptive", "fixed"))
    keep_record: bool = _f(False, "also return the internal-rate record of z-velocities")


@dataclass(frozen=True)
class Sensor(_Validated):
    """Pedestal accelerometer model: a mass-spring-damper driven by the pedestal contact force."""

    section = "sensor"
    resonance_Hz: float = _f(3000.0, "pedestal (sensor) resonance frequency", 1.0, 1e6)
    damping_ratio: float = _f(0.05, "pedestal modal damping ratio", 1e-4, 10.0)
    mass_kg: float | None = _f(None, "pedestal mass; unset: from pedestal dimensions and density", 1e-4, 1e5,
                               optional=True)
    snr_dB: float | None = _f(None, "additive white noise SNR of the acceleration; unset: no noise",
                              -60.0, 200.0, optional=True)
    noise_seed: int = _f(0, "noise generator seed", 0, 2**63 - 1)
    tachometer_pulse_deg: float = _f(36.0, "shaft angle over which the once-per-revolution tachometer "
                                     "pulse is high (its rising edge marks shaft angle 0)", 0.0, 360.0,
                                     lo_open=True, hi_open=True)
    tachometer_high_V: float = _f(5.0, "tachometer pulse level", 0.0, 1e3, lo_open=True)


SECTIONS: dict[str, type] = {
    "bearing": Bearing,
    "bearing_material": BearingMaterial,
    "pedestal": Pedestal,
    "pedestal_material": PedestalMaterial,
    "operating": Operating,
    "defect": Defect,
    "model": Model,
    "numerics": Numerics,
    "sensor": Sensor,
}
