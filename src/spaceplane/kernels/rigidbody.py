"""Compiled (numba) right-hand side of the nonlinear 6-DOF rigid-body model, and an RK4 integrator.

Plain arrays in, plain arrays out; the friendly layer (parameters from a vehicle and a reference
point, the linearisation, the paper's states) is :mod:`spaceplane.dynamics.sixdof`. The equations
are those of paper §4.1, eqs (16)-(18), written for a full simulation state (the linear model of
:mod:`spaceplane.dynamics.eom` is their restriction; see that module's notes for every convention
and erratum, which are kept here).

State vector ``x`` (SI, radians), :data:`STATE_NAMES`::

    0 h        altitude above the (flat or spherical) Earth [m]
    1 x        downrange: arc length along the initial great circle at the surface, R * lambda [m]
    2 y        cross-range, to the right of that circle, R * phi [m]
    3-5 u v w  inertial (= ground, non-rotating Earth) velocity in body axes [m/s]
    6-9 q0..q3 attitude quaternion (scalar first) of the body axes relative to the local-level
               frame L (x_L downrange, y_L cross-range to the right, z_L down)
    10-12 p q r  inertial angular velocity in body axes [rad/s]
    13 m       mass [kg]
    14...      reserved slots (:data:`N_RIGID` onwards): actuator states, Q-controller states and
               turbulence-filter states are appended here by the closed-loop simulation; this kernel
               gives them zero derivative and reads none of them.

Controls ``ctrl`` (perturbations from the reference, as eq 21): elevator, aileron, rudder [rad],
thrust [N]; optionally (length :data:`N_CTRL_WIND`) the wind and the trim of the closed-loop
simulation: gust velocities ``u_g, v_g, w_g`` [m/s] in body axes (the air's velocity; the
air-relative velocity is ``(u - u_g, v - v_g, w - w_g)``), the rolling gust ``p_g`` [rad/s] (the
rate terms of the rolling and yawing moments and of the side force see ``p - p_g``), and the
elevator deflection the polar is trimmed with [rad] (with ``aero_base = 1`` the force terms see
``elevator - trim``, the moment the whole deflection: Table 1 is the trimmed vehicle's polar).

Earth (``par[P_EARTH]``): ``0`` flat (constant g, L fixed in inertial space: today's model);
``1`` spherical, non-rotating: g = g0 (R/r)^2, and L turns with the transport rate
``omega_L = (V_y/r, -V_x/r, V_x tan(phi)/r)`` (in L), so a body that holds its attitude relative to
the horizon must pitch at -V/r: the V^2/r term of eq (39) comes from here. ``2``: the same curved
Earth with constant g, as the §6 equations (38)-(40) have it. ``3``: a rotating oblate Earth
(WGS-84): the same great-circle coordinates on the sphere of the equatorial radius ``R = a``, now
fixed to the Earth, which turns at ``omega`` about the unit axis ``k`` (``par[P_KX:P_KX + 3]``, in
the Cartesian frame of the launch point: x the radial at the start, y downrange, z = x cross y);
``u, v, w`` is then the velocity relative to the Earth (and to the still air), ``p, q, r`` stay
inertial and the quaternion is relative to L, so ``v_dot = F/m + g - (omega_b + Omega) x v`` and L
turns at ``omega_L + Omega`` in inertial space. Gravity is ``mu/r^2`` with J2 plus the centrifugal
``-Omega x (Omega x r)``; the air data are taken at the altitude above the ellipsoid along the
radial, ``r - b / sqrt(1 - e^2 cos^2 phi_c)`` (:func:`air_altitude`, within a metre of the geodetic
altitude below 100 km); the local level L stays the geocentric one (at most 0.19 deg from the
geodetic). With ``omega = J2 = e^2 = 0`` and ``mu = g0 R^2`` this is model ``1``.

Gravity components (``par[P_GRAV]``): ``0`` exact, ``C_bL (0, 0, g)``; ``1`` eq (17) as printed,
``(-sin(theta) cos(Phi), sin(Phi), cos(theta) cos(Phi)) g`` with the Euler angles of the quaternion.

Aerodynamics (eq 18): every coefficient is expanded about the aerodynamic reference of the row
interpolated in Mach from ``aero`` (columns :data:`AERO_COLUMNS`: alpha_ref, C_X0, C_Z0, C_m0 and
the derivatives of :data:`spaceplane.vehicles.model.DERIVATIVE_NAMES`, body axes). The Mach number
of the look-up is the reference M0 (``par[P_MACH_MODE] = 0``, the linear model's frozen
derivatives) or the flight Mach number V/a(h) (``1``). Speed derivatives multiply ``M/M0 - 1``,
which at the reference altitude is the linear model's ``V/V0 - 1``; off it, it carries the speed
of sound's gradient. Rate derivatives use ``c/(2 V_r)``, ``b/(2 V_r)`` with ``V_r = par[P_VRATE]``
(the reference V0, Appendix 1), or the flight airspeed if that is zero. Q = rho(h) V^2 / 2 of the
airspeed; rho(h) = rho_ref * rho_atm(h) / rho_atm(h0) and a(h) = a_ref * a_atm(h) / a_atm(h0) from
a cubic-Hermite table of the vehicle's atmosphere (values and exact slopes at the nodes), so the
reference point's density and speed of sound are exactly those of the linear model.
With ``par[P_AERO_BASE] = 1`` the body-axis force coefficients' dependence on alpha and Mach comes
instead from the trajectory polar (Table 1: ``polar`` rows at ``polar_mach``, CD (drag factor
applied) then CL coefficients in ascending powers of alpha in degrees, linear in the flight Mach
number, held at the ends): ``C_X = CL sin(alpha) - CD cos(alpha)``, ``C_Z = -CL cos(alpha) - CD
sin(alpha)``, plus the table's q, elevator and alpha-dot terms; moments and side force as above.
This is the §6 simulation's force model, for flights far from one reference point.

The alpha-dot terms make the equations implicit; ``alpha_dot = (u w_dot - w u_dot) / (u^2 + w^2)``
is linear in alpha-dot through C_X,alpha-dot and C_Z,alpha-dot, and is solved in closed form.

Thrust along the body x-axis: ``T = T0 + dT/dV (V - V0) + dT/dh (h - h0) + dT``; mass flow
``m_dot = -par[P_MDOT]`` (zero in the linear model).

Complex input: :func:`rhs` is generic in the dtype of ``x`` and ``ctrl`` (numba compiles a
complex128 version on first use) and every operation is analytic, so the complex-step derivative
``Im f(x + i h e_k) / h`` is exact to rounding. Branches (table cells) are chosen on real parts.
"""

from __future__ import annotations

import numpy as np

from spaceplane.kernels.cachedir import njit
from spaceplane.vehicles.model import DERIVATIVE_NAMES

__all__ = [
    "STATE_NAMES",
    "STATE_UNITS",
    "N_RIGID",
    "I_H",
    "I_X",
    "I_Y",
    "I_U",
    "I_V",
    "I_W",
    "I_Q0",
    "I_Q1",
    "I_Q2",
    "I_Q3",
    "I_P",
    "I_Q",
    "I_R",
    "I_M",
    "CONTROL_NAMES",
    "WIND_NAMES",
    "N_CTRL_WIND",
    "PAR_NAMES",
    "N_PAR",
    "P_S",
    "P_B",
    "P_C",
    "P_G0",
    "P_RE",
    "P_EARTH",
    "P_GRAV",
    "P_VRATE",
    "P_V0",
    "P_M0",
    "P_MACH_MODE",
    "P_T0",
    "P_DTDV",
    "P_DTDH",
    "P_H0",
    "P_MDOT",
    "P_LNRHO_OFF",
    "P_A_SCALE",
    "P_ATM_H0",
    "P_ATM_DH",
    "P_AERO_BASE",
    "P_I",
    "P_IINV",
    "P_OMEGA",
    "P_J2",
    "P_MU",
    "P_E2",
    "P_KX",
    "P_KY",
    "P_KZ",
    "EARTH_ROTATING",
    "AERO_COLUMNS",
    "A_ALPHA",
    "A_CX0",
    "A_CZ0",
    "A_CM0",
    "A_CX_ALPHA",
    "A_CX_Q",
    "A_CX_AD",
    "A_CX_DE",
    "A_CY_BETA",
    "A_CY_P",
    "A_CY_R",
    "A_CY_DA",
    "A_CY_DR",
    "A_CZ_ALPHA",
    "A_CZ_AD",
    "A_CZ_Q",
    "A_CZ_DE",
    "A_CL_BETA",
    "A_CL_P",
    "A_CL_R",
    "A_CL_DA",
    "A_CL_DR",
    "A_CM_ALPHA",
    "A_CM_AD",
    "A_CM_Q",
    "A_CM_DE",
    "A_CN_BETA",
    "A_CN_P",
    "A_CN_R",
    "A_CN_DA",
    "A_CN_DR",
    "A_CX_U",
    "A_CZ_U",
    "A_CM_U",
    "A_CY_U",
    "A_CL_U",
    "A_CN_U",
    "N_AERO",
    "ATM_ROWS",
    "N_ATM",
    "earth_axis",
    "air_frame",
    "air_altitude",
    "inertial_speed",
    "rhs",
    "rhs_air",
    "rk4",
    "air_data",
    "atmosphere",
    "atmosphere_slopes",
    "rhs_rows",
]

STATE_NAMES = ("h", "x", "y", "u", "v", "w", "q0", "q1", "q2", "q3", "p", "q", "r", "mass")
STATE_UNITS = ("m", "m", "m", "m/s", "m/s", "m/s", "1", "1", "1", "1", "rad/s", "rad/s", "rad/s", "kg")
N_RIGID = len(STATE_NAMES)
I_H, I_X, I_Y, I_U, I_V, I_W, I_Q0, I_Q1, I_Q2, I_Q3, I_P, I_Q, I_R, I_M = range(N_RIGID)
CONTROL_NAMES = ("elevator", "aileron", "rudder", "thrust")
#: The optional control slots after the four controls (see the module notes).
WIND_NAMES = ("u_gust", "v_gust", "w_gust", "p_gust", "elevator_trim")
N_CTRL_WIND = len(CONTROL_NAMES) + len(WIND_NAMES)

# ---- scalar parameters, par[...]
PAR_NAMES = (
    (
        "S",
        "b",
        "c",
        "g0",
        "R",
        "earth",
        "gravity",
        "V_rate",
        "V0",
        "M0",
        "mach_mode",
        "T0",
        "dT_dV",
        "dT_dh",
        "h0",
        "mdot",
        "lnrho_offset",
        "a_scale",
        "atm_h0",
        "atm_dh",
        "aero_base",
    )
    + tuple(f"I{i}{j}" for i in range(3) for j in range(3))
    + tuple(f"Iinv{i}{j}" for i in range(3) for j in range(3))
    + ("omega", "J2", "mu", "e2", "k_x", "k_y", "k_z")
)
N_PAR = len(PAR_NAMES)
(
    P_S,
    P_B,
    P_C,
    P_G0,
    P_RE,
    P_EARTH,
    P_GRAV,
    P_VRATE,
    P_V0,
    P_M0,
    P_MACH_MODE,
    P_T0,
    P_DTDV,
    P_DTDH,
    P_H0,
    P_MDOT,
    P_LNRHO_OFF,
    P_A_SCALE,
    P_ATM_H0,
    P_ATM_DH,
    P_AERO_BASE,
) = range(21)
P_I = PAR_NAMES.index("I00")
P_IINV = PAR_NAMES.index("Iinv00")
#: the rotating Earth (``earth = 3``): rotation rate, J2, mu, e^2 and the axis in the launch frame
P_OMEGA, P_J2, P_MU, P_E2, P_KX, P_KY, P_KZ = range(PAR_NAMES.index("omega"), PAR_NAMES.index("omega") + 7)
EARTH_ROTATING = 3.0

# ---- aerodynamic table columns, aero[k, ...]
AERO_COLUMNS = ("alpha_ref", "CX0", "CZ0", "Cm0") + DERIVATIVE_NAMES
_A = {name: k for k, name in enumerate(AERO_COLUMNS)}
A_ALPHA, A_CX0, A_CZ0, A_CM0 = 0, 1, 2, 3
A_CX_ALPHA, A_CX_Q, A_CX_AD, A_CX_DE = _A["CX_alpha"], _A["CX_q"], _A["CX_alphadot"], _A["CX_de"]
A_CY_BETA, A_CY_P, A_CY_R, A_CY_DA, A_CY_DR = (_A[k] for k in ("CY_beta", "CY_p", "CY_r", "CY_da", "CY_dr"))
A_CZ_ALPHA, A_CZ_AD, A_CZ_Q, A_CZ_DE = (_A[k] for k in ("CZ_alpha", "CZ_alphadot", "CZ_q", "CZ_de"))
A_CL_BETA, A_CL_P, A_CL_R, A_CL_DA, A_CL_DR = (_A[k] for k in ("Cl_beta", "Cl_p", "Cl_r", "Cl_da", "Cl_dr"))
A_CM_ALPHA, A_CM_AD, A_CM_Q, A_CM_DE = (_A[k] for k in ("Cm_alpha", "Cm_alphadot", "Cm_q", "Cm_de"))
A_CN_BETA, A_CN_P, A_CN_R, A_CN_DA, A_CN_DR = (_A[k] for k in ("Cn_beta", "Cn_p", "Cn_r", "Cn_da", "Cn_dr"))
A_CX_U, A_CZ_U, A_CM_U, A_CY_U, A_CL_U, A_CN_U = (_A[k] for k in ("CX_u", "CZ_u", "Cm_u", "CY_u", "Cl_u", "Cn_u"))
N_AERO = len(AERO_COLUMNS)

# ---- atmosphere table rows, atm[k, node]
ATM_ROWS = ("log_density", "dlog_density_dh", "speed_of_sound", "dspeed_of_sound_dh")
N_ATM = len(ATM_ROWS)


@njit(cache=True, error_model="numpy", inline="always")
def _hermite(atm, row, h0, dh, h):
    """Cubic Hermite interpolation of ``atm[row]`` (slopes in ``atm[row + 1]``) on the grid h0 + k dh;
    linear extrapolation from the end nodes. Generic in the dtype of ``h``."""
    n = atm.shape[1]
    s = (h.real - h0) / dh
    if s <= 0.0:
        return atm[row, 0] + atm[row + 1, 0] * (h - h0)
    if s >= n - 1:
        hn = h0 + (n - 1) * dh
        return atm[row, n - 1] + atm[row + 1, n - 1] * (h - hn)
    k = int(s)
    t = (h - (h0 + k * dh)) / dh
    t2 = t * t
    t3 = t2 * t
    return (
        (2.0 * t3 - 3.0 * t2 + 1.0) * atm[row, k]
        + (t3 - 2.0 * t2 + t) * dh * atm[row + 1, k]
        + (-2.0 * t3 + 3.0 * t2) * atm[row, k + 1]
        + (t3 - t2) * dh * atm[row + 1, k + 1]
    )


@njit(cache=True, error_model="numpy", inline="always")
def _hermite_slope(atm, row, h0, dh, h):
    """d/dh of :func:`_hermite` (the end nodes' slopes beyond the grid)."""
    n = atm.shape[1]
    s = (h - h0) / dh
    if s <= 0.0:
        return atm[row + 1, 0]
    if s >= n - 1:
        return atm[row + 1, n - 1]
    k = int(s)
    t = (h - (h0 + k * dh)) / dh
    t2 = t * t
    return (
        (6.0 * t2 - 6.0 * t) / dh * (atm[row, k] - atm[row, k + 1])
        + (3.0 * t2 - 4.0 * t + 1.0) * atm[row + 1, k]
        + (3.0 * t2 - 2.0 * t) * atm[row + 1, k + 1]
    )


@njit(cache=True, error_model="numpy", inline="always")
def _mach_cell(aero_mach, mach):
    """Rows ``lo, hi`` and the weight ``f`` of ``hi`` for linear interpolation in Mach (held at the
    ends); ``f`` has the dtype of ``mach``."""
    n = aero_mach.shape[0]
    if n == 1 or mach.real <= aero_mach[0]:
        return 0, 0, 0.0 * mach
    if mach.real >= aero_mach[n - 1]:
        return n - 1, n - 1, 0.0 * mach
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if aero_mach[mid] <= mach.real:
            lo = mid
        else:
            hi = mid
    return lo, lo + 1, (mach - aero_mach[lo]) / (aero_mach[lo + 1] - aero_mach[lo])


@njit(cache=True, error_model="numpy", inline="always")
def earth_axis(x, par):
    """Radius ``r`` [m] and the Earth's unit axis ``k`` in L at the state's position (``earth = 3``).

    ``sin(phi_c) = -k_z`` is the sine of the geocentric latitude.

    Parameters
    ----------
    x : ndarray
        State (:data:`STATE_NAMES`).
    par : ndarray, shape (N_PAR,)
    """
    Re = par[P_RE]
    rr = Re + x[I_H]
    lam = x[I_X] / Re
    ph = x[I_Y] / Re
    sl = np.sin(lam)
    cl = np.cos(lam)
    sp = np.sin(ph)
    cp = np.cos(ph)
    t = par[P_KX] * cl + par[P_KY] * sl
    return rr, -par[P_KX] * sl + par[P_KY] * cl, -sp * t - cp * par[P_KZ], -cp * t + sp * par[P_KZ]


@njit(cache=True, error_model="numpy", inline="always")
def air_frame(x, par):
    """:func:`air_altitude` and, over the rotating Earth, the :func:`earth_axis` it comes from.

    ``(h_air, r, k_x, k_y, k_z)``, the last four zero (of the state's dtype) over a non-rotating
    Earth. :func:`rhs_air` takes them, so that a caller that needs the altitude too evaluates the
    Earth's axis (four sines and cosines) once per state.

    Parameters
    ----------
    x : ndarray
        State (:data:`STATE_NAMES`).
    par : ndarray, shape (N_PAR,)
    """
    if par[P_EARTH] < 2.5:
        z = 0.0 * x[I_H]
        return x[I_H], z, z, z, z
    rr, kx, ky, kz = earth_axis(x, par)
    ecc2 = par[P_E2]
    return rr - par[P_RE] * np.sqrt((1.0 - ecc2) / (1.0 - ecc2 * (1.0 - kz * kz))), rr, kx, ky, kz


@njit(cache=True, error_model="numpy", inline="always")
def air_altitude(x, par):
    """Altitude [m] the air data are taken at: the state's ``h``, or over the rotating Earth
    (``earth = 3``) the height above the ellipsoid along the radial, ``r - b / sqrt(1 - e^2 cos^2 phi_c)``.

    Parameters
    ----------
    x : ndarray
        State (:data:`STATE_NAMES`).
    par : ndarray, shape (N_PAR,)
    """
    return air_frame(x, par)[0]


@njit(cache=True, error_model="numpy", inline="always")
def inertial_speed(x, par):
    """Speed [m/s] in the inertial frame: the state's speed, plus ``Omega x r`` over the rotating Earth.

    Parameters
    ----------
    x : ndarray
        State (:data:`STATE_NAMES`).
    par : ndarray, shape (N_PAR,)
    """
    u, v, w = x[I_U], x[I_V], x[I_W]
    if par[P_EARTH] < 2.5:
        return np.sqrt(u * u + v * v + w * w)
    e0, e1, e2, e3 = x[I_Q0], x[I_Q1], x[I_Q2], x[I_Q3]
    nq2 = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3
    vx = (
        (e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3) * u + 2.0 * (e1 * e2 - e0 * e3) * v + 2.0 * (e1 * e3 + e0 * e2) * w
    ) / nq2
    vy = (
        2.0 * (e1 * e2 + e0 * e3) * u + (e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3) * v + 2.0 * (e2 * e3 - e0 * e1) * w
    ) / nq2
    vz = (
        2.0 * (e1 * e3 - e0 * e2) * u + 2.0 * (e2 * e3 + e0 * e1) * v + (e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3) * w
    ) / nq2
    rr, kx, ky, kz = earth_axis(x, par)
    om = par[P_OMEGA]
    vx = vx - om * rr * ky  # Omega x (r e_r), e_r = -z_L
    vy = vy + om * rr * kx
    return np.sqrt(vx * vx + vy * vy + vz * vz)


@njit(cache=True, error_model="numpy", inline="always")
def rhs(x, ctrl, par, aero_mach, aero, polar_mach, polar, atm, xdot):
    """Write dx/dt into ``xdot`` (same length and dtype as ``x``); see the module notes.

    Parameters
    ----------
    x : ndarray (float64 or complex128), shape (n_state,), n_state >= N_RIGID
    ctrl : ndarray, shape (4,) or (N_CTRL_WIND,)
        Control perturbations (elevator, aileron, rudder [rad], thrust [N]), same dtype as ``x``;
        optionally the gusts and the elevator trim (module notes).
    par : ndarray, shape (N_PAR,)
    aero_mach : ndarray, shape (n_mach,)
    aero : ndarray, shape (n_mach, N_AERO)
    polar_mach : ndarray, shape (n_polar,)
    polar : ndarray, shape (n_polar, 2 n_coef)
        CD then CL polynomial coefficients (read only with ``par[P_AERO_BASE] = 1``).
    atm : ndarray, shape (N_ATM, n_nodes)
    xdot : ndarray, like ``x``
    """
    frame = air_frame(x, par)
    rho, asnd = air_data(atm, par, frame[0])
    rhs_air(x, ctrl, par, aero_mach, aero, polar_mach, polar, atm, xdot, rho, asnd, frame)


@njit(cache=True, error_model="numpy", inline="always")
def rhs_air(x, ctrl, par, aero_mach, aero, polar_mach, polar, atm, xdot, rho, asnd, frame):
    """:func:`rhs` given the density and speed of sound at :func:`air_altitude` (:func:`air_data`)
    and the state's :func:`air_frame`.

    For a caller that has them already (the closed loop reads them for its controllers): the same
    derivatives, bit for bit, without evaluating the atmosphere or the Earth's axis a second time.

    Parameters
    ----------
    x, ctrl, par, aero_mach, aero, polar_mach, polar, atm, xdot : ndarray
        As :func:`rhs`.
    rho, asnd : float or complex
        ``air_data(atm, par, air_altitude(x, par))``.
    frame : tuple
        ``air_frame(x, par)``.
    """
    h = x[I_H]
    u = x[I_U]
    v = x[I_V]
    w = x[I_W]
    e0 = x[I_Q0]
    e1 = x[I_Q1]
    e2 = x[I_Q2]
    e3 = x[I_Q3]
    p = x[I_P]
    q = x[I_Q]
    r = x[I_R]
    m = x[I_M]
    de = ctrl[0]
    da = ctrl[1]
    dr = ctrl[2]
    dT = ctrl[3]

    # Direction cosines C (body -> L) of the normalised quaternion.
    nq = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3)
    a0 = e0 / nq
    a1 = e1 / nq
    a2 = e2 / nq
    a3 = e3 / nq
    C00 = a0 * a0 + a1 * a1 - a2 * a2 - a3 * a3
    C01 = 2.0 * (a1 * a2 - a0 * a3)
    C02 = 2.0 * (a1 * a3 + a0 * a2)
    C10 = 2.0 * (a1 * a2 + a0 * a3)
    C11 = a0 * a0 - a1 * a1 + a2 * a2 - a3 * a3
    C12 = 2.0 * (a2 * a3 - a0 * a1)
    C20 = 2.0 * (a1 * a3 - a0 * a2)
    C21 = 2.0 * (a2 * a3 + a0 * a1)
    C22 = a0 * a0 - a1 * a1 - a2 * a2 + a3 * a3
    VLx = C00 * u + C01 * v + C02 * w
    VLy = C10 * u + C11 * v + C12 * w
    VLz = C20 * u + C21 * v + C22 * w

    # Earth: gravity, transport rate of L, position kinematics.
    g0 = par[P_G0]
    Re = par[P_RE]
    hair = h
    rotating = par[P_EARTH] > 2.5
    Wp = 0.0 * h
    Wq = 0.0 * h
    Wr = 0.0 * h
    if rotating:  # the rotating oblate Earth (module notes)
        hair, rr, kx, ky, kz = frame  # earth_axis and the height above the ellipsoid along the radial
        om = par[P_OMEGA]
        sphi = -kz
        G = par[P_MU] / (rr * rr)
        A = 1.5 * par[P_J2] * (Re / rr) * (Re / rr)
        cr = -2.0 * A * G * sphi - om * om * rr * sphi  # along k: J2 and the centrifugal term
        gLx = cr * kx
        gLy = cr * ky
        gLz = G * (1.0 + A * (1.0 - 5.0 * sphi * sphi)) - om * om * rr + cr * kz
        phic = x[I_Y] / Re
        Wx = om * kx  # the Earth's rate in L
        Wy = om * ky
        Wz = om * kz
        wLx = VLy / rr + Wx
        wLy = -VLx / rr + Wy
        wLz = VLx * np.tan(phic) / rr + Wz
        xdot[I_X] = Re * VLx / (rr * np.cos(phic))
        xdot[I_Y] = Re * VLy / rr
        g = G
    elif par[P_EARTH] > 0.5:
        rr = Re + h
        g = g0 * (Re / rr) * (Re / rr) if par[P_EARTH] < 1.5 else g0 + 0.0 * h
        phic = x[I_Y] / Re
        wLx = VLy / rr
        wLy = -VLx / rr
        wLz = VLx * np.tan(phic) / rr
        xdot[I_X] = Re * VLx / (rr * np.cos(phic))
        xdot[I_Y] = Re * VLy / rr
    else:
        g = g0 + 0.0 * h
        wLx = 0.0 * h
        wLy = 0.0 * h
        wLz = 0.0 * h
        xdot[I_X] = VLx
        xdot[I_Y] = VLy
    xdot[I_H] = -VLz
    if rotating:
        gbx = C00 * gLx + C10 * gLy + C20 * gLz
        gby = C01 * gLx + C11 * gLy + C21 * gLz
        gbz = C02 * gLx + C12 * gLy + C22 * gLz
        # the Earth's rate in body axes: v_dot gains -Omega x v (module notes)
        Wp = C00 * Wx + C10 * Wy + C20 * Wz
        Wq = C01 * Wx + C11 * Wy + C21 * Wz
        Wr = C02 * Wx + C12 * Wy + C22 * Wz
    elif par[P_GRAV] > 0.5:  # eq (17) as printed, with theta and Phi of the quaternion
        ct = np.sqrt(C21 * C21 + C22 * C22)
        gbx = g * C20 * C22 / ct
        gby = g * C21 / ct
        gbz = g * C22
    else:
        gbx = g * C20
        gby = g * C21
        gbz = g * C22

    # Air data (rho, asnd of the atmosphere at hair, given): the air-relative velocity and roll rate
    # (gusts in ctrl[4:8]).
    ua = u
    va = v
    wa = w
    pa = p
    de_force = de
    if ctrl.shape[0] >= N_CTRL_WIND:
        ua = u - ctrl[4]
        va = v - ctrl[5]
        wa = w - ctrl[6]
        pa = p - ctrl[7]
        de_force = de - ctrl[8]
    # the rate derivatives act on the rates relative to the (rotating) air
    pa = pa - Wp
    qd = q - Wq
    rd = r - Wr
    V = np.sqrt(ua * ua + va * va + wa * wa)
    alpha = np.arctan(wa / ua)
    if ua.real < 0.0:  # atan2's branch beyond |alpha| = 90 deg (a tumble), as JSBSim's aero/alpha-rad
        alpha = alpha + (np.pi if wa.real >= 0.0 else -np.pi)
    beta = np.arcsin(va / V)
    mach = V / asnd
    M0 = par[P_M0]
    mlook = mach if par[P_MACH_MODE] > 0.5 else M0 + 0.0 * mach
    Vr = par[P_VRATE] + 0.0 * V
    if par[P_VRATE] <= 0.0:
        Vr = V
    chat = par[P_C] / (2.0 * Vr)
    bhat = par[P_B] / (2.0 * Vr)
    dV = mach / M0 - 1.0 if M0 > 0.0 else 0.0 * mach  # M0 = 0: rows in Mach carry the speed dependence
    lo, hi, fm = _mach_cell(aero_mach, mlook)

    def k(col):
        return aero[lo, col] + fm * (aero[hi, col] - aero[lo, col])

    dal = alpha - k(A_ALPHA)

    if par[P_AERO_BASE] > 0.5:  # Table 1 polar at the flight Mach number
        plo, phi_, fp = _mach_cell(polar_mach, mach)
        nc = polar.shape[1] // 2
        ad = alpha * (180.0 / np.pi)
        CDp = 0.0 * ad
        CLp = 0.0 * ad
        for j in range(nc - 1, -1, -1):
            CDp = CDp * ad + polar[plo, j] + fp * (polar[phi_, j] - polar[plo, j])
            CLp = CLp * ad + polar[plo, nc + j] + fp * (polar[phi_, nc + j] - polar[plo, nc + j])
        CX = CLp * np.sin(alpha) - CDp * np.cos(alpha) + k(A_CX_Q) * qd * chat + k(A_CX_DE) * de_force
        CZ = -CLp * np.cos(alpha) - CDp * np.sin(alpha) + k(A_CZ_Q) * qd * chat + k(A_CZ_DE) * de_force
    else:
        CX = k(A_CX0) + k(A_CX_ALPHA) * dal + k(A_CX_Q) * qd * chat + k(A_CX_DE) * de + k(A_CX_U) * dV
        CZ = k(A_CZ0) + k(A_CZ_ALPHA) * dal + k(A_CZ_Q) * qd * chat + k(A_CZ_DE) * de + k(A_CZ_U) * dV
    Cm = k(A_CM0) + k(A_CM_ALPHA) * dal + k(A_CM_Q) * qd * chat + k(A_CM_DE) * de + k(A_CM_U) * dV
    CY = (
        k(A_CY_BETA) * beta
        + (k(A_CY_P) * pa + k(A_CY_R) * rd) * bhat
        + k(A_CY_DA) * da
        + k(A_CY_DR) * dr
        + k(A_CY_U) * dV
    )
    Cl = (
        k(A_CL_BETA) * beta
        + (k(A_CL_P) * pa + k(A_CL_R) * rd) * bhat
        + k(A_CL_DA) * da
        + k(A_CL_DR) * dr
        + k(A_CL_U) * dV
    )
    Cn = (
        k(A_CN_BETA) * beta
        + (k(A_CN_P) * pa + k(A_CN_R) * rd) * bhat
        + k(A_CN_DA) * da
        + k(A_CN_DR) * dr
        + k(A_CN_U) * dV
    )
    QS = 0.5 * rho * V * V * par[P_S]
    T = par[P_T0] + par[P_DTDV] * (V - par[P_V0]) + par[P_DTDH] * (hair - par[P_H0]) + dT

    # Translational equations in body axes, v_dot = F/m - omega x v; alpha-dot solved in closed form.
    ud0 = (QS * CX + T) / m + gbx + r * v - q * w
    vd = QS * CY / m + gby + p * w - r * u
    wd0 = QS * CZ / m + gbz + q * u - p * v
    if rotating:
        ud0 = ud0 + Wr * v - Wq * w
        vd = vd + Wp * w - Wr * u
        wd0 = wd0 + Wq * u - Wp * v
    kx = QS * k(A_CX_AD) * chat / m
    kz = QS * k(A_CZ_AD) * chat / m
    alpha_dot = (ua * wd0 - wa * ud0) / (ua * ua + wa * wa - (ua * kz - wa * kx))
    xdot[I_U] = ud0 + kx * alpha_dot
    xdot[I_V] = vd
    xdot[I_W] = wd0 + kz * alpha_dot
    Cm = Cm + k(A_CM_AD) * alpha_dot * chat

    # Euler's equations, omega_dot = I^-1 (M - omega x I omega) (eq 16).
    Lm = QS * par[P_B] * Cl
    Mm = QS * par[P_C] * Cm
    Nm = QS * par[P_B] * Cn
    hx = par[P_I + 0] * p + par[P_I + 1] * q + par[P_I + 2] * r
    hy = par[P_I + 3] * p + par[P_I + 4] * q + par[P_I + 5] * r
    hz = par[P_I + 6] * p + par[P_I + 7] * q + par[P_I + 8] * r
    mx = Lm - (q * hz - r * hy)
    my = Mm - (r * hx - p * hz)
    mz = Nm - (p * hy - q * hx)
    xdot[I_P] = par[P_IINV + 0] * mx + par[P_IINV + 1] * my + par[P_IINV + 2] * mz
    xdot[I_Q] = par[P_IINV + 3] * mx + par[P_IINV + 4] * my + par[P_IINV + 5] * mz
    xdot[I_R] = par[P_IINV + 6] * mx + par[P_IINV + 7] * my + par[P_IINV + 8] * mz

    # Attitude relative to L: q_dot = q (x) (0, omega_b) / 2 - (0, omega_L) (x) q / 2.
    xdot[I_Q0] = 0.5 * (-e1 * p - e2 * q - e3 * r) - 0.5 * (-wLx * e1 - wLy * e2 - wLz * e3)
    xdot[I_Q1] = 0.5 * (e0 * p + e2 * r - e3 * q) - 0.5 * (wLx * e0 + wLy * e3 - wLz * e2)
    xdot[I_Q2] = 0.5 * (e0 * q + e3 * p - e1 * r) - 0.5 * (wLy * e0 + wLz * e1 - wLx * e3)
    xdot[I_Q3] = 0.5 * (e0 * r + e1 * q - e2 * p) - 0.5 * (wLz * e0 + wLx * e2 - wLy * e1)
    xdot[I_M] = -par[P_MDOT] + 0.0 * m
    for i in range(N_RIGID, x.shape[0]):
        xdot[i] = 0.0 * x[i]


@njit(cache=True, error_model="numpy")
def rk4(x0, dt, n_steps, record_every, ctrl_values, par, aero_mach, aero, polar_mach, polar, atm):
    """Classical fixed-step RK4 from ``x0``; controls held constant over each step.

    Parameters
    ----------
    x0 : ndarray, shape (n_state,)
    dt : float
        Step [s].
    n_steps : int
    record_every : int
        Record the state every this many steps (and at the start).
    ctrl_values : ndarray, shape (n_steps, 4) or (1, 4)
        Control perturbations during each step (one row: constant).
    par, aero_mach, aero, polar_mach, polar, atm : ndarray
        As :func:`rhs`.

    Returns
    -------
    ndarray, shape (n_steps // record_every + 1, n_state)
    """
    n = x0.shape[0]
    out = np.empty((n_steps // record_every + 1, n))
    x = x0.copy()
    out[0] = x
    kk = np.empty((4, n))
    xs = np.empty(n)
    j = 1
    for step in range(n_steps):
        c = ctrl_values[step if ctrl_values.shape[0] > 1 else 0]
        for sg in range(4):  # one call site of the inlined right-hand side
            if sg == 0:
                for i in range(n):
                    xs[i] = x[i]
            else:
                w = dt if sg == 3 else 0.5 * dt
                for i in range(n):
                    xs[i] = x[i] + w * kk[sg - 1, i]
            rhs(xs, c, par, aero_mach, aero, polar_mach, polar, atm, kk[sg])
        for i in range(n):
            x[i] = x[i] + dt / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
        if (step + 1) % record_every == 0:
            out[j] = x
            j += 1
    return out


@njit(cache=True, error_model="numpy", inline="always")
def air_data(atm, par, h):
    """Density [kg/m^3] and speed of sound [m/s] at ``h``, as :func:`rhs` computes them (inlined).

    Parameters
    ----------
    atm : ndarray, shape (N_ATM, n_nodes)
    par : ndarray, shape (N_PAR,)
    h : float or complex
        Altitude [m].
    """
    rho = np.exp(par[P_LNRHO_OFF] + _hermite(atm, 0, par[P_ATM_H0], par[P_ATM_DH], h))
    a = par[P_A_SCALE] * _hermite(atm, 2, par[P_ATM_H0], par[P_ATM_DH], h)
    return rho, a


@njit(cache=True, error_model="numpy")
def atmosphere(atm, par, h):
    """Density [kg/m^3] and speed of sound [m/s] at ``h`` exactly as :func:`rhs` computes them.

    Parameters
    ----------
    atm : ndarray, shape (N_ATM, n_nodes)
    par : ndarray, shape (N_PAR,)
    h : float
        Altitude [m].
    """
    return air_data(atm, par, h)


@njit(cache=True, error_model="numpy", inline="always")
def atmosphere_slopes(atm, par, h, rho):
    """d rho / dh [kg/m^4] and d a / dh [1/s] of :func:`atmosphere` at ``h`` (real), given its ``rho``.

    Parameters
    ----------
    atm, par, h : ndarray, ndarray, float
        As :func:`atmosphere`.
    rho : float
        :func:`atmosphere`'s density at ``h``.
    """
    return (
        rho * _hermite_slope(atm, 0, par[P_ATM_H0], par[P_ATM_DH], h),
        par[P_A_SCALE] * _hermite_slope(atm, 2, par[P_ATM_H0], par[P_ATM_DH], h),
    )


@njit(cache=True, error_model="numpy")
def rhs_rows(X, C, par, aero_mach, aero, polar_mach, polar, atm, Xdot):
    """:func:`rhs` of every row: ``Xdot[i] = f(X[i], C[i])`` (one call for a complex-step Jacobian).

    Parameters
    ----------
    X : ndarray, shape (n, n_state)
    C : ndarray, shape (n, 4)
    par, aero_mach, aero, polar_mach, polar, atm : ndarray
        As :func:`rhs`.
    Xdot : ndarray, like ``X``
    """
    for i in range(X.shape[0]):
        rhs(X[i], C[i], par, aero_mach, aero, polar_mach, polar, atm, Xdot[i])
