"""Compiled (numba) rigid-body right-hand side over a planet: flat, spherical, curved (§6) or WGS-84.

The frame is **Earth-fixed and Earth-centred** (ECEF: x to the equator at the prime meridian, z
to the north pole; for the flat planet a fixed north-east-down frame with its origin at sea level),
with the rotation terms written out. It is chosen over an inertial frame because the equations are
then autonomous (no time, no sidereal angle: the complex-step Jacobian of a reference point is
that of a steady flight condition, as the linearisation of paper §4 needs), the atmosphere and the
winds are fixed in it, and a non-rotating planet is the same equations with ω = 0.

State ``x`` (:data:`STATE_NAMES`, SI)::

    0-2   r        position of the centre of mass in the Earth-fixed frame [m]
    3-5   v        velocity relative to the Earth, Earth-fixed axes [m/s]
    6-9   q0..q3   attitude quaternion (scalar first) of the body axes relative to the Earth-fixed
                   frame: C_eb (body to Earth-fixed) as in :mod:`spaceplane.kernels.rigidbody`
    10-12 p q r    angular velocity of the body relative to the inertial frame, body axes [rad/s]
    13    m        mass [kg]

Equations (Ω = (0, 0, ω) the planet's rotation, F and M the aerodynamic force and moment about
the centre of mass, body axes, g the gravitation)::

    r' = v
    v' = C_eb F / m + g(r) - 2 Ω x v - Ω x (Ω x r)
    q' = q (x) (0, ω_b - C_be Ω) / 2                  (the body's rate relative to the Earth)
    ω_b' = I^-1 (M - ω_b x I ω_b)                       (Euler's equations, eq 16's moment part)
    m' = -mass_flow

Planets (:class:`PlanetParams`): ``flat`` (constant g0 along the fixed down axis), ``spherical``
(μ/r², non-rotating), ``curved`` (the §6 equations (38)-(40): a sphere of radius R with a constant
g0 towards its centre, non-rotating) and ``wgs84`` (the WGS-84 ellipsoid rotating at ω, J2
gravitation, geodetic latitude and altitude). Atmospheres (:class:`AirParams`): the paper's eqs
(5)-(7), US 1976 (closed form by layers, geopotential altitude), exponential (ρ0 e^(-h/H) with a
speed-of-sound polynomial or the isothermal a = sqrt(γ g0 H)) and a table. Winds
(:class:`WindParams`): steady or a profile over altitude, north-east-down, the air moving over
the rotating Earth (the rotating atmosphere carries it).

Aerodynamics (:class:`BodyParams`): constant coefficients, drag, side force and lift in wind axes
(C_D, C_Y, C_L), moments in body axes (C_l, C_m, C_n), and damping derivatives per radian of the
rates p b/(2V), q c/(2V), r b/(2V) relative to the air (the rotating atmosphere). Each damping
term is written ρ V S b² C_lp p / 4, so that it is zero, not 0/0, at zero airspeed.

Complex input: :func:`rhs` is generic in the dtype of ``x`` (numba compiles a complex128 version
on first use) and every operation on the state is analytic; branches (atmosphere layers, table
cells, the pole) are chosen on real parts, so the complex-step derivative is exact to rounding.
The geodetic latitude is a fixed number of Bowring iterations, not a loop to a tolerance.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from spaceplane.kernels.cachedir import njit
from spaceplane.kernels.pointmass import cell
from spaceplane.kernels.stepping import rk4_step

__all__ = [
    "STATE_NAMES",
    "STATE_UNITS",
    "N_STATE",
    "PLANET_FLAT",
    "PLANET_SPHERICAL",
    "PLANET_CURVED",
    "PLANET_WGS84",
    "ATM_PAPER",
    "ATM_USSA1976",
    "ATM_EXPONENTIAL",
    "ATM_TABLE",
    "WIND_STEADY",
    "WIND_PROFILE",
    "AERO_NAMES",
    "N_AERO",
    "TABLE_ROWS",
    "USSA_ROWS",
    "WIND_ROWS",
    "OUTPUT_NAMES",
    "N_OUT",
    "PlanetParams",
    "AirParams",
    "WindParams",
    "BodyParams",
    "geodetic",
    "gravitation",
    "air_data",
    "wind_ned",
    "aero_forces",
    "rhs",
    "outputs",
    "fly",
    "rhs_rows",
]

STATE_NAMES = ("x_e", "y_e", "z_e", "vx_e", "vy_e", "vz_e", "q0", "q1", "q2", "q3", "p", "q", "r", "mass")
STATE_UNITS = ("m", "m", "m", "m/s", "m/s", "m/s", "1", "1", "1", "1", "rad/s", "rad/s", "rad/s", "kg")
N_STATE = len(STATE_NAMES)

PLANET_FLAT, PLANET_SPHERICAL, PLANET_CURVED, PLANET_WGS84 = 0, 1, 2, 3
ATM_PAPER, ATM_USSA1976, ATM_EXPONENTIAL, ATM_TABLE = 0, 1, 2, 3
WIND_STEADY, WIND_PROFILE = 0, 1

#: Constant aerodynamic coefficients of :attr:`BodyParams.coefficients`, in this order.
AERO_NAMES = ("CD", "CY", "CL", "Cl", "Cm", "Cn", "Cl_p", "Cl_r", "Cm_q", "Cn_p", "Cn_r")
N_AERO = len(AERO_NAMES)
#: Rows of :attr:`AirParams.table` for the tabulated atmosphere; for US 1976 the rows are
#: ``USSA_ROWS``, one column per layer.
TABLE_ROWS = ("altitude", "log_density", "speed_of_sound", "temperature", "log_pressure")
USSA_ROWS = ("geopotential_base", "temperature_base", "lapse_rate", "pressure_base")
#: Rows of :attr:`WindParams.profile`.
WIND_ROWS = ("altitude", "north", "east", "down")

#: Recorded quantities of :func:`outputs` (the NASA check cases' names, SI).
OUTPUT_NAMES = (
    "time",
    "gePosition_m_X",
    "gePosition_m_Y",
    "gePosition_m_Z",
    "feVelocity_m_s_X",
    "feVelocity_m_s_Y",
    "feVelocity_m_s_Z",
    "altitudeMsl_m",
    "longitude_rad",
    "latitude_rad",
    "localGravity_m_s2",
    "eulerAngle_rad_Yaw",
    "eulerAngle_rad_Pitch",
    "eulerAngle_rad_Roll",
    "bodyAngularRateWrtEi_rad_s_Roll",
    "bodyAngularRateWrtEi_rad_s_Pitch",
    "bodyAngularRateWrtEi_rad_s_Yaw",
    "altitudeRateWrtMsl_m_s",
    "speedOfSound_m_s",
    "airDensity_kg_m3",
    "ambientPressure_Pa",
    "ambientTemperature_K",
    "aero_bodyForce_N_X",
    "aero_bodyForce_N_Y",
    "aero_bodyForce_N_Z",
    "aero_bodyMoment_Nm_L",
    "aero_bodyMoment_Nm_M",
    "aero_bodyMoment_Nm_N",
    "mach",
    "dynamicPressure_Pa",
    "trueAirspeed_m_s",
)
N_OUT = len(OUTPUT_NAMES)
_O = {name: k for k, name in enumerate(OUTPUT_NAMES)}


class PlanetParams(NamedTuple):
    """The planet, as the kernel reads it (built by :mod:`spaceplane.environment.planet`).

    Examples
    --------
    >>> import math
    >>> from spaceplane.environment.planet import get_planet
    >>> p = get_planet("wgs84").kernel_params()
    >>> p.kind == PLANET_WGS84, p.radius, round(1 / p.flattening, 9)   # WGS-84: a [m], 1/f
    (True, 6378137.0, 298.257223563)
    >>> round(p.omega * 86164.0905 / (2 * math.pi), 6)             # one turn per sidereal day
    1.0
    """

    kind: int  #: PLANET_FLAT, PLANET_SPHERICAL, PLANET_CURVED or PLANET_WGS84
    mu: float  #: gravitational parameter [m^3/s^2] (spherical, wgs84)
    radius: float  #: equatorial radius a [m]
    flattening: float  #: f (wgs84; 0 otherwise)
    j2: float  #: second zonal harmonic (wgs84; 0 otherwise)
    omega: float  #: rotation rate [rad/s] (wgs84; 0 otherwise)
    g0: float  #: constant gravity [m/s^2] (flat, curved)
    lat0: float  #: flat planet: latitude of the frame's origin [rad], for the outputs
    lon0: float  #: flat planet: longitude of the frame's origin [rad]


class AirParams(NamedTuple):
    """The atmosphere, as the kernel reads it (built by :mod:`spaceplane.environment.atmosphere`).

    Examples
    --------
    >>> from spaceplane.environment.atmosphere import get_atmosphere, kernel_air_params
    >>> a = kernel_air_params(get_atmosphere("ussa1976"))
    >>> a.kind == ATM_USSA1976, a.table.shape[0] == len(USSA_ROWS)
    (True, True)
    >>> rho, sound, T, p = air_data(a, 0.0)                      # sea level of the 1976 standard
    >>> round(rho, 4), round(sound, 3), T, bool(abs(sound**2 - a.gamma * a.gas_constant * T) < 1e-9)
    (1.225, 340.294, 288.15, True)
    """

    kind: int  #: ATM_PAPER, ATM_USSA1976, ATM_EXPONENTIAL or ATM_TABLE
    gamma: float  #: ratio of specific heats
    gas_constant: float  #: specific gas constant [J/(kg K)]
    rho0: float  #: paper, exponential: sea-level density [kg/m^3]
    scale_height: float  #: paper, exponential: density scale height [m]
    p0: float  #: paper: sea-level pressure [Pa]; ussa1976: geopotential radius r0 [m]
    coefficients: np.ndarray  #: paper: lapse/km, exponent, strato factor, strato rate/km, tropopause [m];
    #: exponential: speed-of-sound polynomial, ascending powers of h [m] (empty: isothermal)
    table: np.ndarray  #: ATM_TABLE: TABLE_ROWS x nodes; ATM_USSA1976: USSA_ROWS x layers


class WindParams(NamedTuple):
    """The wind relative to the Earth, north-east-down [m/s] (built by :mod:`spaceplane.environment.wind`).

    Examples
    --------
    >>> from spaceplane.environment.wind import WindProfile
    >>> w = WindProfile(altitude=(0.0, 1000.0), north=(0.0, 10.0), east=(0.0, 0.0), down=(0.0, 0.0)).kernel_params()
    >>> w.kind == WIND_PROFILE, w.profile.shape == (len(WIND_ROWS), 2)
    (True, True)
    >>> [float(c) for c in wind_ned(w, 500.0)]                  # linear between the nodes
    [5.0, 0.0, 0.0]
    """

    kind: int  #: WIND_STEADY or WIND_PROFILE
    ned: np.ndarray  #: steady wind, shape (3,)
    profile: np.ndarray  #: WIND_ROWS x nodes, linear in altitude, held beyond the ends


class BodyParams(NamedTuple):
    """Mass properties and constant-coefficient aerodynamics of the rigid body.

    Examples
    --------
    >>> import numpy as np
    >>> I = np.diag([1.0e6, 3.0e7, 3.1e7])
    >>> body = BodyParams(I, np.linalg.inv(I), 532.5, 24.0, 14.0, np.zeros(N_AERO), 0.0)
    >>> coef = body.coefficients.copy(); coef[AERO_NAMES.index("CL")] = 0.2
    >>> Fx, Fy, Fz, L, M, N, V = aero_forces(body._replace(coefficients=coef), 0.5, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    >>> V, float(Fz), -0.5 * 0.5 * V**2 * 532.5 * 0.2          # lift alone, along -z at zero alpha: -q S CL [N]
    (100.0, -266250.0, -266250.0)
    """

    inertia: np.ndarray  #: (3, 3) about the centre of mass, body axes [kg m^2]
    inertia_inv: np.ndarray  #: its inverse
    area: float  #: reference area S [m^2]
    span: float  #: reference span b [m] (roll and yaw)
    chord: float  #: reference chord c [m] (pitch)
    coefficients: np.ndarray  #: AERO_NAMES, shape (N_AERO,)
    mass_flow: float  #: -dm/dt [kg/s]


# ---------------------------------------------------------------------------------- planet
@njit(cache=True, error_model="numpy", inline="always")
def geodetic(planet, x, y, z):
    """Latitude, its sine and cosine, sine and cosine of the longitude, and altitude of ``(x, y, z)``.

    WGS-84: geodetic latitude by three Bowring iterations from the reduced latitude (converged to
    rounding within 1000 km of the surface), ``h = p cos(phi) + z sin(phi) - a sqrt(1 - e^2 sin^2 phi)``.
    Spherical and curved: geocentric, ``h = |r| - R``. Flat: ``h = -z``, latitude and longitude of
    the tangent plane (``lat0 + x/R``, ``lon0 + y/(R cos lat0)``). At the pole (``p = 0``) the
    longitude is taken as 0.

    Parameters
    ----------
    planet : PlanetParams
    x, y, z : float or complex
        Position in the Earth-fixed frame [m].
    """
    a = planet.radius
    if planet.kind == PLANET_FLAT:
        lat = planet.lat0 + x / a
        lon = planet.lon0 + y / (a * np.cos(planet.lat0))
        return lat, np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon), -z
    p = np.sqrt(x * x + y * y)
    if p.real > 0.0:
        slon = y / p
        clon = x / p
    else:
        slon = 0.0 * p
        clon = 1.0 + 0.0 * p
    if planet.kind == PLANET_WGS84:
        f = planet.flattening
        e2 = f * (2.0 - f)
        b = a * (1.0 - f)
        ep2 = e2 / (1.0 - e2)
        beta = np.arctan(a * z / (b * p))
        lat = beta
        for _ in range(3):
            sb = np.sin(beta)
            cb = np.cos(beta)
            lat = np.arctan((z + ep2 * b * sb * sb * sb) / (p - e2 * a * cb * cb * cb))
            beta = np.arctan((1.0 - f) * np.tan(lat))
        slat = np.sin(lat)
        clat = np.cos(lat)
        h = p * clat + z * slat - a * np.sqrt(1.0 - e2 * slat * slat)
        return lat, slat, clat, slon, clon, h
    rr = np.sqrt(p * p + z * z)
    lat = np.arctan(z / p)
    return lat, z / rr, p / rr, slon, clon, rr - a


@njit(cache=True, error_model="numpy", inline="always")
def gravitation(planet, x, y, z):
    """Gravitational acceleration (no centrifugal term) in the Earth-fixed frame [m/s^2].

    WGS-84 with J2: ``g = -mu r/r^3 [1 - 1.5 J2 (a/r)^2 (5 z^2/r^2 - 1)]`` for x and y, ``... - 3)``
    for z. Spherical: ``-mu r/r^3``. Curved: ``-g0 r/|r|``. Flat: ``(0, 0, g0)`` (down).

    Parameters
    ----------
    planet : PlanetParams
    x, y, z : float or complex
        Position [m].
    """
    if planet.kind == PLANET_FLAT:
        return 0.0 * z, 0.0 * z, planet.g0 + 0.0 * z
    r2 = x * x + y * y + z * z
    r = np.sqrt(r2)
    if planet.kind == PLANET_CURVED:
        k = -planet.g0 / r
        return k * x, k * y, k * z
    k = -planet.mu / (r2 * r)
    if planet.kind == PLANET_SPHERICAL:
        return k * x, k * y, k * z
    c = 1.5 * planet.j2 * planet.radius * planet.radius / r2
    s = 5.0 * z * z / r2
    kxy = k * (1.0 - c * (s - 1.0))
    return kxy * x, kxy * y, k * (1.0 - c * (s - 3.0)) * z


# ---------------------------------------------------------------------------------- air
@njit(cache=True, error_model="numpy", inline="always")
def air_data(air, h):
    """Density [kg/m^3], speed of sound [m/s], temperature [K] and pressure [Pa] at altitude ``h``.

    Paper: eq (5) density, eq (6) pressure (ICAO below the tropopause, exponential above), eq (7)
    a = sqrt(γ p/ρ), T = p/(ρ R). US 1976: by layers of the geopotential altitude H = r0 h/(r0 + h),
    T = T_b + L (H - H_b), p = p_b (T_b/T)^(g0/(R L)) or p_b exp(-g0 (H - H_b)/(R T_b)) where L = 0;
    beyond the last layer its law continues. Exponential: ρ0 e^(-h/H), a from the polynomial (or
    sqrt(γ g0 H), the isothermal atmosphere of that scale height), T = a²/(γ R), p = ρ R T. Table:
    log-linear in density and pressure, linear in speed of sound and temperature, the end cells
    extended.

    Parameters
    ----------
    air : AirParams
    h : float or complex
        Altitude [m] (geodetic for WGS-84).
    """
    R = air.gas_constant
    g = air.gamma
    if air.kind == ATM_PAPER:
        c = air.coefficients
        rho = air.rho0 * np.exp(-h / air.scale_height)
        hk = h / 1000.0
        if h.real < c[4]:
            p = air.p0 * (1.0 - c[0] * hk) ** c[1]
        else:
            p = air.p0 * c[2] * np.exp(-c[3] * hk)
        return rho, np.sqrt(g * p / rho), p / (rho * R), p
    if air.kind == ATM_USSA1976:
        tb = air.table
        g0 = 9.80665
        r0 = air.p0
        H = r0 * h / (r0 + h)
        k = 0
        for j in range(1, tb.shape[1]):
            if H.real >= tb[0, j]:
                k = j
        Tb = tb[1, k]
        L = tb[2, k]
        dH = H - tb[0, k]
        T = Tb + L * dH
        if L == 0.0:
            p = tb[3, k] * np.exp(-g0 * dH / (R * Tb))
        else:
            p = tb[3, k] * (Tb / T) ** (g0 / (R * L))
        rho = p / (R * T)
        return rho, np.sqrt(g * R * T), T, p
    if air.kind == ATM_EXPONENTIAL:
        rho = air.rho0 * np.exp(-h / air.scale_height)
        c = air.coefficients
        if c.shape[0] == 0:
            a = np.sqrt(g * 9.80665 * air.scale_height) + 0.0 * h
        else:
            a = 0.0 * h
            for j in range(c.shape[0] - 1, -1, -1):
                a = a * h + c[j]
        T = a * a / (g * R)
        return rho, a, T, rho * R * T
    tb = air.table
    k = cell(tb[0], h)[0]
    w = (h - tb[0, k]) / (tb[0, k + 1] - tb[0, k])
    rho = np.exp(tb[1, k] + w * (tb[1, k + 1] - tb[1, k]))
    a = tb[2, k] + w * (tb[2, k + 1] - tb[2, k])
    T = tb[3, k] + w * (tb[3, k + 1] - tb[3, k])
    p = np.exp(tb[4, k] + w * (tb[4, k + 1] - tb[4, k]))
    return rho, a, T, p


@njit(cache=True, error_model="numpy", inline="always")
def wind_ned(wind, h):
    """Wind (north, east, down) [m/s] relative to the Earth at altitude ``h``: steady, or linear
    between the profile's nodes and held beyond its ends.

    Parameters
    ----------
    wind : WindParams
    h : float or complex
        Altitude [m].
    """
    if wind.kind == WIND_STEADY:
        return wind.ned[0] + 0.0 * h, wind.ned[1] + 0.0 * h, wind.ned[2] + 0.0 * h
    pr = wind.profile
    if pr.shape[1] == 1:
        return pr[1, 0] + 0.0 * h, pr[2, 0] + 0.0 * h, pr[3, 0] + 0.0 * h
    k, w = cell(pr[0], h)  # the weight held at 0 and 1 beyond the ends
    return (
        pr[1, k] + w * (pr[1, k + 1] - pr[1, k]),
        pr[2, k] + w * (pr[2, k + 1] - pr[2, k]),
        pr[3, k] + w * (pr[3, k + 1] - pr[3, k]),
    )


# ---------------------------------------------------------------------------------- aerodynamics
@njit(cache=True, error_model="numpy", inline="always")
def aero_forces(body, rho, ua, va, wa, pa, qa, ra):
    """Aerodynamic force [N] and moment [N m] in body axes, and the airspeed [m/s].

    Wind-axis C_D, C_Y, C_L to body axes through cos(alpha) cos(beta) = u/V, sin(beta) = v/V,
    sin(alpha) cos(beta) = w/V, so that the drag ``-rho S C_D V (u, v, w) / 2`` needs no angle;
    lift and side force divide by sqrt(u^2 + w^2) (taken as 1 where it is zero: both then vanish).

    Parameters
    ----------
    body : BodyParams
    rho : float or complex
        Air density [kg/m^3].
    ua, va, wa : float or complex
        Velocity relative to the air, body axes [m/s].
    pa, qa, ra : float or complex
        Angular velocity relative to the air, body axes [rad/s].
    """
    c = body.coefficients
    S = body.area
    b = body.span
    cb = body.chord
    V = np.sqrt(ua * ua + va * va + wa * wa)
    vxz = np.sqrt(ua * ua + wa * wa)
    if vxz.real <= 0.0:
        vxz = 1.0 + 0.0 * vxz
    hr = 0.5 * rho * S
    Fx = hr * (-c[0] * V * ua - c[1] * V * ua * va / vxz + c[2] * V * V * wa / vxz)
    Fy = hr * (-c[0] * V * va + c[1] * V * vxz)
    Fz = hr * (-c[0] * V * wa - c[1] * V * wa * va / vxz - c[2] * V * V * ua / vxz)
    qS = hr * V * V
    dq = 0.5 * hr * V  # rho V S / 4
    Lm = qS * b * c[3] + dq * b * b * (c[6] * pa + c[7] * ra)
    Mm = qS * cb * c[4] + dq * cb * cb * c[8] * qa
    Nm = qS * b * c[5] + dq * b * b * (c[9] * pa + c[10] * ra)
    return Fx, Fy, Fz, Lm, Mm, Nm, V


# ---------------------------------------------------------------------------------- the body
@njit(cache=True, error_model="numpy", inline="always")
def _dcm(e0, e1, e2, e3):
    """C_eb (body to Earth-fixed) of the normalised quaternion, row-major nine entries."""
    nq = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3)
    a0 = e0 / nq
    a1 = e1 / nq
    a2 = e2 / nq
    a3 = e3 / nq
    return (
        a0 * a0 + a1 * a1 - a2 * a2 - a3 * a3,
        2.0 * (a1 * a2 - a0 * a3),
        2.0 * (a1 * a3 + a0 * a2),
        2.0 * (a1 * a2 + a0 * a3),
        a0 * a0 - a1 * a1 + a2 * a2 - a3 * a3,
        2.0 * (a2 * a3 - a0 * a1),
        2.0 * (a1 * a3 - a0 * a2),
        2.0 * (a2 * a3 + a0 * a1),
        a0 * a0 - a1 * a1 - a2 * a2 + a3 * a3,
    )


@njit(cache=True, error_model="numpy", inline="always")
def _ned_axes(planet, slat, clat, slon, clon):
    """North, east and down unit vectors in the Earth-fixed frame (the columns of C_en)."""
    if planet.kind == PLANET_FLAT:
        z = 0.0 * slat
        return (1.0 + z, z, z), (z, 1.0 + z, z), (z, z, 1.0 + z)
    return ((-slat * clon, -slat * slon, clat), (-slon, clon, 0.0 * clat), (-clat * clon, -clat * slon, -slat))


@njit(cache=True, error_model="numpy", inline="always")
def _evaluate(x, planet, air, wind, body, xdot):
    """The right-hand side into ``xdot``; returns the intermediate quantities :func:`outputs` records."""
    rx = x[0]
    ry = x[1]
    rz = x[2]
    vx = x[3]
    vy = x[4]
    vz = x[5]
    e0 = x[6]
    e1 = x[7]
    e2 = x[8]
    e3 = x[9]
    p = x[10]
    q = x[11]
    r = x[12]
    m = x[13]
    C00, C01, C02, C10, C11, C12, C20, C21, C22 = _dcm(e0, e1, e2, e3)
    lat, slat, clat, slon, clon, h = geodetic(planet, rx, ry, rz)
    gx, gy, gz = gravitation(planet, rx, ry, rz)
    rho, asnd, T, pa_ = air_data(air, h)
    N, E, D = _ned_axes(planet, slat, clat, slon, clon)
    wn, we, wd = wind_ned(wind, h)
    # velocity relative to the air, Earth-fixed then body axes (C_be = C_eb^T)
    ax_ = vx - (N[0] * wn + E[0] * we + D[0] * wd)
    ay_ = vy - (N[1] * wn + E[1] * we + D[1] * wd)
    az_ = vz - (N[2] * wn + E[2] * we + D[2] * wd)
    ua = C00 * ax_ + C10 * ay_ + C20 * az_
    va = C01 * ax_ + C11 * ay_ + C21 * az_
    wa = C02 * ax_ + C12 * ay_ + C22 * az_
    # the planet's rotation in body axes; the body's rate relative to the Earth (and the air)
    om = planet.omega
    obx = C20 * om
    oby = C21 * om
    obz = C22 * om
    pr = p - obx
    qr = q - oby
    rr = r - obz
    Fx, Fy, Fz, Lm, Mm, Nm, V = aero_forces(body, rho, ua, va, wa, pr, qr, rr)
    fx = (C00 * Fx + C01 * Fy + C02 * Fz) / m
    fy = (C10 * Fx + C11 * Fy + C12 * Fz) / m
    fz = (C20 * Fx + C21 * Fy + C22 * Fz) / m
    xdot[0] = vx
    xdot[1] = vy
    xdot[2] = vz
    xdot[3] = fx + gx + 2.0 * om * vy + om * om * rx
    xdot[4] = fy + gy - 2.0 * om * vx + om * om * ry
    xdot[5] = fz + gz
    xdot[6] = 0.5 * (-e1 * pr - e2 * qr - e3 * rr)
    xdot[7] = 0.5 * (e0 * pr + e2 * rr - e3 * qr)
    xdot[8] = 0.5 * (e0 * qr + e3 * pr - e1 * rr)
    xdot[9] = 0.5 * (e0 * rr + e1 * qr - e2 * pr)
    I = body.inertia
    hx = I[0, 0] * p + I[0, 1] * q + I[0, 2] * r
    hy = I[1, 0] * p + I[1, 1] * q + I[1, 2] * r
    hz = I[2, 0] * p + I[2, 1] * q + I[2, 2] * r
    mx = Lm - (q * hz - r * hy)
    my = Mm - (r * hx - p * hz)
    mz = Nm - (p * hy - q * hx)
    J = body.inertia_inv
    xdot[10] = J[0, 0] * mx + J[0, 1] * my + J[0, 2] * mz
    xdot[11] = J[1, 0] * mx + J[1, 1] * my + J[1, 2] * mz
    xdot[12] = J[2, 0] * mx + J[2, 1] * my + J[2, 2] * mz
    xdot[13] = -body.mass_flow + 0.0 * m
    for i in range(N_STATE, x.shape[0]):
        xdot[i] = 0.0 * x[i]
    return (
        lat,
        slon,
        clon,
        h,
        gx,
        gy,
        gz,
        rho,
        asnd,
        T,
        pa_,
        N,
        E,
        D,
        Fx,
        Fy,
        Fz,
        Lm,
        Mm,
        Nm,
        V,
        (C00, C01, C02, C10, C11, C12, C20, C21, C22),
    )


@njit(cache=True, error_model="numpy", nogil=True)
def rhs(x, planet, air, wind, body, xdot):
    """Write dx/dt into ``xdot`` (same length and dtype as ``x``); see the module notes.

    Parameters
    ----------
    x : ndarray (float64 or complex128), shape (n,), n >= N_STATE
        State (:data:`STATE_NAMES`); slots beyond N_STATE get zero derivative.
    planet : PlanetParams
    air : AirParams
    wind : WindParams
    body : BodyParams
    xdot : ndarray, like ``x``
    """
    _evaluate(x, planet, air, wind, body, xdot)


@njit(cache=True, error_model="numpy", nogil=True)
def outputs(t, x, planet, air, wind, body, out):
    """The recorded quantities (:data:`OUTPUT_NAMES`) of state ``x`` at time ``t`` into ``out``.

    Euler angles (yaw, pitch, roll; 3-2-1) of the body relative to the local north-east-down
    frame; the Earth-relative velocity in that frame; the altitude rate ``-V_down``.

    Parameters
    ----------
    t : float
        Time [s].
    x : ndarray (float64), shape (N_STATE,)
    planet, air, wind, body
        As :func:`rhs`.
    out : ndarray (float64), shape (N_OUT,)
    """
    xdot = np.empty_like(x)
    (lat, slon, clon, h, gx, gy, gz, rho, asnd, T, pa_, N, E, D, Fx, Fy, Fz, Lm, Mm, Nm, V, C) = _evaluate(
        x, planet, air, wind, body, xdot
    )
    C00, C01, C02, C10, C11, C12, C20, C21, C22 = C
    out[0] = t
    out[1] = x[0]
    out[2] = x[1]
    out[3] = x[2]
    vN = N[0] * x[3] + N[1] * x[4] + N[2] * x[5]
    vE = E[0] * x[3] + E[1] * x[4] + E[2] * x[5]
    vD = D[0] * x[3] + D[1] * x[4] + D[2] * x[5]
    out[4] = vN
    out[5] = vE
    out[6] = vD
    out[7] = h
    out[8] = (
        np.arctan2(slon, clon)
        if planet.kind != PLANET_FLAT
        else planet.lon0 + x[1] / (planet.radius * np.cos(planet.lat0))
    )
    out[9] = lat
    out[10] = np.sqrt(gx * gx + gy * gy + gz * gz)
    # C_nb = C_ne C_eb: rows are N, E, D dotted with C_eb's columns
    n0 = N[0] * C00 + N[1] * C10 + N[2] * C20
    e0_ = E[0] * C00 + E[1] * C10 + E[2] * C20
    d0 = D[0] * C00 + D[1] * C10 + D[2] * C20
    d1 = D[0] * C01 + D[1] * C11 + D[2] * C21
    d2 = D[0] * C02 + D[1] * C12 + D[2] * C22
    out[11] = np.arctan2(e0_, n0)
    out[12] = -np.arcsin(min(1.0, max(-1.0, d0)))
    out[13] = np.arctan2(d1, d2)
    out[14] = x[10]
    out[15] = x[11]
    out[16] = x[12]
    out[17] = -vD
    out[18] = asnd
    out[19] = rho
    out[20] = pa_
    out[21] = T
    out[22] = Fx
    out[23] = Fy
    out[24] = Fz
    out[25] = Lm
    out[26] = Mm
    out[27] = Nm
    out[28] = V / asnd
    out[29] = 0.5 * rho * V * V
    out[30] = V


@njit(cache=True, error_model="numpy", nogil=True)
def fly(x0, dt, n_steps, record_every, planet, air, wind, body):
    """Classical fixed-step RK4 from ``x0``; the state and :func:`outputs` every ``record_every`` steps.

    Parameters
    ----------
    x0 : ndarray (float64), shape (N_STATE,)
    dt : float
        Step [s].
    n_steps : int
    record_every : int
        Record every this many steps, and at the start.
    planet, air, wind, body
        As :func:`rhs`.

    Returns
    -------
    states : ndarray, shape (n_steps // record_every + 1, N_STATE)
    recorded : ndarray, shape (n_steps // record_every + 1, N_OUT)
    """
    n = x0.shape[0]
    n_rec = n_steps // record_every + 1
    states = np.empty((n_rec, n))
    rec = np.empty((n_rec, N_OUT))
    x = x0.copy()
    kk = np.empty((4, n))
    xs = np.empty(n)
    states[0] = x
    outputs(0.0, x, planet, air, wind, body, rec[0])
    t = 0.0
    j = 1
    step = 0
    while step < n_steps:
        for sg in range(4):
            if sg == 0:
                for i in range(n):
                    xs[i] = x[i]
            else:
                w = dt if sg == 3 else 0.5 * dt
                for i in range(n):
                    xs[i] = x[i] + w * kk[sg - 1, i]
            _evaluate(xs, planet, air, wind, body, kk[sg])
        t, step = rk4_step(x, kk, t, dt, step, n)
        if step % record_every == 0:
            t_rec = step * dt
            states[j] = x
            outputs(t_rec, x, planet, air, wind, body, rec[j])
            j += 1
    return states, rec


@njit(cache=True, error_model="numpy", nogil=True)
def rhs_rows(X, planet, air, wind, body, Xdot):
    """:func:`rhs` of every row, ``Xdot[i] = f(X[i])`` (one call for a complex-step Jacobian).

    Parameters
    ----------
    X : ndarray, shape (k, n)
    planet, air, wind, body
        As :func:`rhs`.
    Xdot : ndarray, like ``X``
    """
    for i in range(X.shape[0]):
        _evaluate(X[i], planet, air, wind, body, Xdot[i])
