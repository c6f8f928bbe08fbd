"""Layout of the arrays the compiled dynamics work on (docs/model.rst §3-6 and 8).

The physical constants of one run travel in a float64 vector ``c`` whose slots are the ``C_*``
constants below; :mod:`thermobearing.model.simulate` fills it. The state vector is docs/model.rst
§3's

    x = (y_i, z_i, vy_i, vz_i, y_o, z_o, vy_o, vz_o, theta_o, omega_o, theta_c)

After the ``N_CONST`` scalar slots ``c`` carries tables: one row of ``D_STRIDE`` entries per
localized defect (race defects and ball spots, docs/model.rst §6), then the speed profile, the
distributed race profile and the cage slip, each located by its ``C_*_N`` / ``C_*_OFF`` slots.
The kernels (:mod:`thermobearing.model.impacts`, :mod:`thermobearing.model.dynamics`) read these
names as compile-time constants; :mod:`thermobearing.model.dynamics` re-exports them all.
"""
from __future__ import annotations

import math

# --- state slots (docs/model.rst §3) ---
YI, ZI, VYI, VZI, YO, ZO, VYO, VZO, THO, WO, THC = range(11)
N_STATE = 11

# --- constant slots ---
(C_MI, C_MO, C_JO, C_K, C_BETA, C_PD2, C_RHO_I, C_WI, C_DI, C_DO, C_DM, C_RACE_O, C_D0, C_CR,
 C_KP, C_CP, C_FP, C_VEP, C_MUT, C_VEB, C_G, C_FE_MODE, C_EU0, C_PHE0, C_FE_CLEAR,
 C_SPIN_MODE, C_WO_PRESC, C_TAU, C_SHAPE, C_CONTACT, C_MOMENT, C_FCENT,
 C_PSI_DIR, C_SPIN_SLIP, C_VEP_PER_N, C_N_DEF, C_PROF_N, C_PROF_OFF, C_DIST, C_DIST_N,
 C_DIST_OFF, C_SLIP_N, C_SLIP_OFF, C_SLIP_DT, C_CT) = range(45)
N_CONST = 45
# C_CT: the tangential damping c_t at the fit (pedestal.tangential_damping_N_s_m), on the ring
# centre's velocity along the bore, only while the ring is in contact.
# Cage slip (model.cage_slip_rms): C_SLIP_N values of the relative slip s(t) on a uniform grid of
# C_SLIP_DT from t = 0, at C_SLIP_OFF; the ball set turns at omega_m (1 - s(t)).
# C_WI is the shaft speed at constant speed; under a speed profile (C_PROF_N > 0 points, table at
# C_PROF_OFF: times, speeds, angles) it is the reference speed at which the impact forces, the
# centrifugal force and the prescribed spin are given; they scale with the speed (squared).

# --- the defect table: C_N_DEF rows of D_STRIDE entries from N_CONST (docs/model.rst §6) ---
(D_KIND, D_POS, D_HALFW, D_INC, D_F_A, D_F_B, D_H_A, D_H_B, D_RHO, D_CHI0, D_RATIO) = range(11)
D_STRIDE = 11
# D_KIND: 1 inner race, 2 outer race, 3 ball. D_POS: azimuth at t = 0 (race) or the ball's index
# j - 1 (ball). D_INC: inclination of the impact force (theta_i, theta_o, or half the spot angle).
# Pulse A: the race defect's impact, or a ball spot striking the inner race; B: the spot striking
# the outer race. D_CHI0, D_RATIO: spot angle at t = 0 and d_i / d_b (ball spin per relative turn).
KIND_INNER, KIND_OUTER, KIND_BALL = 1.0, 2.0, 3.0

# --- events: E_STRIDE entries per defect, carried between integrate calls ---
(E_T_A, E_T_B, E_N_A, E_N_B, E_FIRST_A, E_FIRST_B) = range(6)
E_STRIDE = 6

DEFECT_CODES = {"inner": 1, "outer": 2, "ball": 3}
DIST_CODES = {"none": 0, "inner": 1, "outer": 2}
SPIN_CODES = {"dynamic": 0, "prescribed": 1, "fixed": 2}
FE_CODES = {"ei": 0, "clearance": 1, "constant": 2}
SHAPE_CODES = {"rect": 0, "halfsine": 1}
CONTACT_CODES = {"lose": 0, "geometric": 1}

# --- record columns at the internal record rate ---
(R_YI, R_ZI, R_VYI, R_VZI, R_YO, R_ZO, R_VYO, R_VZO, R_THO, R_WO, R_QP, R_FPZ, R_FPY,
 R_CONTACT) = range(14)
N_RECORD = 14

# --- status codes returned by integrate ---
OK, DIVERGED_NAN, DIVERGED_RANGE = 0, 1, 2

TWO_PI = 2.0 * math.pi
