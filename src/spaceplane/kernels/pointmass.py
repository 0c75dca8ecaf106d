"""The point-mass equations of the ascent, compiled once (paper eqs 1-4, 12-15', 38-40, Table 1).

One implementation of each, shared by the constant-Q ascent (:mod:`spaceplane.kernels.ascent`),
the Q-loop model's Jacobian (:mod:`spaceplane.control.qcontrol`) and the turbulent §6 simulation
(``spaceplane.simulation._kernel``):

* :func:`point_mass_rates`: eqs (1), (2), (4) and the kinematics h' = V sin nu, x' = V cos nu
  (§6 writes the same equations as (38)-(40) with the aerodynamic forces at alpha* = alpha +
  alpha_turb, eq 42: the caller passes the coefficients at whatever angle it flies);
* :func:`dynamic_pressure_rate`: eq (3) with the erratum applied, Q' = -(V/h_s) Q sin nu + rho V V';
* :func:`polar`: Table 1's CL and CD polynomials in alpha [deg], interpolated linearly in Mach
  (held constant outside the grid) and evaluated by Horner's rule (:func:`polar_batch`, its
  vectorised form, is what :class:`~spaceplane.aerodynamics.polar.Polar` evaluates for the linear
  analyses);
* :func:`ramped_thrust`: eq (14);
* :func:`separable_rational`: eqs (12), (13) (maximum thrust, specific impulse);
* :func:`flight_state`: altitude, density, Mach number and scale height of flight at (V, Q);
* :func:`constant_q_alpha`: eq (15'), the angle of attack that holds Q constant.

Every function but :func:`constant_q_alpha` is written with arithmetic and ``np.sin``-style
functions only, and takes its branch decisions on real parts, so it compiles for complex arguments
too: the Q-loop model differentiates the same code by the complex step.

The model data travel as named tuples of plain arrays (:class:`PolarTable`, :class:`EngineModel`,
:class:`AtmosphereModel`), built from the vehicle's objects by :func:`polar_table`,
:func:`engine_model` and :func:`atmosphere_model`.
"""

from __future__ import annotations

import functools
import math
from collections import namedtuple

import numpy as np

from spaceplane.environment.atmosphere import PaperAtmosphere
from spaceplane.kernels.cachedir import njit

__all__ = [
    "DEG",
    "PolarTable",
    "SeparableRational",
    "EngineModel",
    "AtmosphereModel",
    "OK",
    "OUTSIDE_ATMOSPHERE",
    "horner",
    "cell",
    "row_value",
    "polar",
    "polar_batch",
    "interpolated_row",
    "drag_coefficients",
    "ramped_thrust",
    "separable_rational",
    "point_mass_rates",
    "point_mass_rates_sc",
    "dynamic_pressure_rate",
    "flight_state",
    "CONVERGED",
    "NOT_CONVERGED",
    "NOT_CONVEX",
    "constant_q_alpha",
    "polar_table",
    "engine_model",
    "atmosphere_model",
]

DEG = math.pi / 180.0
# The functions are compiled into their callers with numba's IR-level inline="always": as plain
# calls the §6 Monte Carlo takes about twice the CPU per run, at the price of a longer cold compile
# of the kernels that call them (the 6-DOF closed-loop kernel, whose compile it multiplied, does not
# call them). numba's
# on-disk cache keys a compiled function on its own module's file only: after editing this module,
# touch the modules that call it (kernels/ascent.py, kernels/qloop.py, simulation/_kernel.py) or
# delete their __pycache__/*.nbi, or they keep the old code. The numpy error model (inf/nan, no exception
# paths) is the simulation kernel's; with tuple arguments it keeps the Monte Carlo rate.

PolarTable = namedtuple("PolarTable", "mach cd cl")
PolarTable.__doc__ = """Table 1 as plain arrays: Mach grid (n,), drag (drag factor applied) and lift rows (n, k).

Examples
--------
>>> import numpy as np
>>> from spaceplane.vehicles import load_vehicle
>>> p = load_vehicle().polar
>>> t = PolarTable(p.mach, 1.1 * np.asarray(p.cd_poly), np.asarray(p.cl_poly))   # what polar_table builds
>>> i = 3                                                    # at a grid node: the row's polynomials in alpha
>>> CD, CL = polar(t, float(p.mach[i]), 5.0)
>>> bool(np.isclose(CL, np.polynomial.polynomial.polyval(5.0, p.cl_poly[i]), rtol=1e-14, atol=0))
True
>>> bool(np.isclose(CD, 1.1 * np.polynomial.polynomial.polyval(5.0, p.cd_poly[i]), rtol=1e-14, atol=0))
True
"""
SeparableRational = namedtuple("SeparableRational", "scale h_num h_den m_num m_den")
SeparableRational.__doc__ = """``scale A(h [km]) B(M)``: the scale and the ascending numerator/denominator coefficients of A, B.

Examples
--------
>>> import numpy as np
>>> f = SeparableRational(2.0, np.array([1.0, 1.0]), np.array([1.0]), np.array([0.0, 1.0]), np.array([1.0, 0.5]))
>>> separable_rational(f, 1000.0, 2.0)                      # 2 (1 + h[km]) M / (1 + M/2) at 1 km, Mach 2
4.0
"""
EngineModel = namedtuple("EngineModel", "thrust isp")
EngineModel.__doc__ = """Eqs (12)-(13): the maximum thrust and the specific impulse, each a :class:`SeparableRational`.

Examples
--------
>>> from spaceplane.vehicles import load_vehicle
>>> engine = load_vehicle().engine
>>> e = engine_model(engine)
>>> e.thrust.scale, e.thrust.h_num.tolist()                 # eq (12): 9.63 (8000 - 190 h[km]) / (1 + 0.012 h[km]^2) ...
(9.63, [8000.0, -190.0])
>>> bool(abs(separable_rational(e.isp, 20e3, 5.0) - engine.specific_impulse(20e3, 5.0)) < 1e-9)   # eq (13)
True
"""
AtmosphereModel = namedtuple("AtmosphereModel", "kind params neg_log_rho h a hs")
AtmosphereModel.__doc__ = """``kind`` 0: the paper's closed forms, eqs (5)-(7), with their constants in ``params``;
``kind`` 1: tables on a uniform altitude grid, ascending in ``neg_log_rho``, of h, a and h_s.

Examples
--------
>>> import math
>>> from spaceplane.environment.atmosphere import get_atmosphere
>>> paper = atmosphere_model(get_atmosphere("paper"))
>>> paper.kind, float(paper.params[0]), float(paper.params[2])   # closed form: rho0 [kg/m^3], H [m] of eq (5)
(0, 1.225, 7092.0)
>>> std = atmosphere_model(get_atmosphere("ussa1976"))
>>> std.kind, float(std.h[1] - std.h[0])                    # tabulated every 5 m
(1, 5.0)
>>> i = int(abs(std.h).argmin())                            # sea level: the 1976 standard's 1.225 kg/m^3, 340.294 m/s
>>> round(math.exp(-std.neg_log_rho[i]), 4), round(float(std.a[i]), 3)
(1.225, 340.294)
"""

# flight_state status
OK, OUTSIDE_ATMOSPHERE = 0, 1


# ---------------------------------------------------------------------------------------- algebra
@njit(cache=True, error_model="numpy", inline="always")
def horner(coef, x):
    """Polynomial with ascending coefficients ``coef`` (1-D array) at ``x`` (Horner's rule).

    Parameters
    ----------
    coef : ndarray
        Ascending-power coefficients.
    x : float or complex
        Argument.
    """
    acc = 0.0 * x
    for j in range(coef.shape[0] - 1, -1, -1):
        acc = acc * x + coef[j]
    return acc


@njit(cache=True, error_model="numpy", inline="always")
def cell(grid, x):
    """Index ``i`` and weight ``w`` of linear interpolation in ``grid``, held constant outside.

    The value of a tabulated row is ``row[i] + w (row[i + 1] - row[i])``; ``w`` is 0 below the grid
    and 1 above it (and 0 for a one-point grid). The index follows the real part of ``x``, the
    weight carries ``x`` itself (complex step).

    Parameters
    ----------
    grid : ndarray
        Strictly increasing abscissae.
    x : float or complex
        Where to interpolate.
    """
    n = grid.shape[0]
    r = x.real
    if n == 1 or r <= grid[0]:
        return 0, 0.0 * x
    if r >= grid[n - 1]:
        return n - 2, 1.0 + 0.0 * x
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if grid[mid] <= r:
            lo = mid
        else:
            hi = mid
    return lo, (x - grid[lo]) / (grid[lo + 1] - grid[lo])


@njit(cache=True, error_model="numpy", inline="always")
def row_value(rows, i, w, j):
    """Column ``j`` of the 2-D table ``rows`` interpolated at (i, w) from :func:`cell`.

    Parameters
    ----------
    rows : ndarray (n, k)
        Tabulated rows.
    i, w : int, float or complex
        Interpolation cell and weight.
    j : int
        Column.
    """
    if rows.shape[0] == 1:
        return rows[0, j] + 0.0 * w
    return rows[i, j] + w * (rows[i + 1, j] - rows[i, j])


# ---------------------------------------------------------------------------------------- Table 1
@njit(cache=True, error_model="numpy", inline="always")
def polar(table, mach, alpha_deg):
    """Table 1: CD (drag factor included) and CL at ``mach`` and ``alpha_deg``.

    Coefficients linear in Mach between the grid points, held constant outside (the caller checks
    the range where that matters); polynomials in alpha [deg] by Horner's rule.

    Parameters
    ----------
    table : PolarTable
        From :func:`polar_table`.
    mach : float or complex
        Mach number.
    alpha_deg : float or complex
        Angle of attack [deg].
    """
    i, w = cell(table.mach, mach)
    CD = 0.0 * w * alpha_deg
    CL = 0.0 * w * alpha_deg
    for j in range(table.cd.shape[1] - 1, -1, -1):
        CD = CD * alpha_deg + row_value(table.cd, i, w, j)
    for j in range(table.cl.shape[1] - 1, -1, -1):
        CL = CL * alpha_deg + row_value(table.cl, i, w, j)
    return CD, CL


@njit(cache=True, error_model="numpy")
def polar_batch(table, mach, alpha_deg, cd_out, cl_out):
    """:func:`polar` at each point ``(mach[k], alpha_deg[k])`` into ``cd_out[k]``, ``cl_out[k]``.

    The vectorised form of the one Table 1 evaluation, for the linear analyses
    (:class:`~spaceplane.aerodynamics.polar.Polar`); a complex ``alpha_deg`` (and complex outputs)
    gives the slopes by the complex step.

    Parameters
    ----------
    table : PolarTable
        From :func:`polar_table`.
    mach : ndarray (n,)
        Mach numbers.
    alpha_deg : ndarray (n,), float or complex
        Angles of attack [deg].
    cd_out, cl_out : ndarray (n,)
        Filled with CD (drag factor included) and CL; of ``alpha_deg``'s type.
    """
    for k in range(mach.shape[0]):
        cd_out[k], cl_out[k] = polar(table, mach[k], alpha_deg[k])


@njit(cache=True, error_model="numpy", inline="always")
def interpolated_row(grid, rows, x, out):
    """Row of the 2-D table ``rows`` interpolated at ``x`` in ``grid`` (:func:`cell`) into ``out``;
    returns its length.

    Parameters
    ----------
    grid : ndarray (n,)
        Strictly increasing abscissae.
    rows : ndarray (n, k)
        Tabulated rows.
    x : float
        Where to interpolate (held constant outside the grid).
    out : ndarray
        At least ``k`` long.
    """
    i, w = cell(grid, x)
    k = rows.shape[1]
    for j in range(k):
        out[j] = row_value(rows, i, w, j)
    return k


@njit(cache=True, error_model="numpy", inline="always")
def drag_coefficients(table, mach, out):
    """Table 1's drag polynomial at ``mach`` (drag factor included) into ``out``; returns its length.

    Parameters
    ----------
    table : PolarTable
        From :func:`polar_table`.
    mach : float
        Mach number.
    out : ndarray
        At least as long as the polynomial.
    """
    return interpolated_row(table.mach, table.cd, mach, out)


# ---------------------------------------------------------------------------------------- thrust
@njit(cache=True, error_model="numpy", inline="always")
def ramped_thrust(t, ramp_s, initial_thrust, max_thrust_now):
    """Eq (14): ``T = T_I + t/t_ramp (T_max - T_I)`` for ``t < t_ramp``, ``T_max`` after.

    Parameters
    ----------
    t : float
        Time since the start of phase 2 [s].
    ramp_s : float
        Ramp duration [s] (60 s in the paper; 0: no ramp).
    initial_thrust : float or complex
        T_I [N].
    max_thrust_now : float or complex
        T_max of eq (12) at the current altitude and Mach number [N].
    """
    if t < ramp_s:
        return initial_thrust + (t / ramp_s) * (max_thrust_now - initial_thrust)
    return max_thrust_now + 0.0 * initial_thrust


@njit(cache=True, error_model="numpy", inline="always")
def separable_rational(factor, h, mach):
    """Eq (12) or (13): ``scale A(h [km]) B(M)``, A and B ratios of polynomials.

    ``engine.thrust`` gives T_max [N] (eq 12), ``engine.isp`` the specific impulse [s] (eq 13).

    Parameters
    ----------
    factor : SeparableRational
        Scale and the ascending coefficients of the altitude and Mach factors.
    h : float or complex
        Altitude [m].
    mach : float or complex
        Mach number.
    """
    hk = h / 1000.0
    return (
        factor.scale
        * horner(factor.h_num, hk)
        / horner(factor.h_den, hk)
        * horner(factor.m_num, mach)
        / horner(factor.m_den, mach)
    )


# ---------------------------------------------------------------------------------------- motion
@njit(cache=True, error_model="numpy", inline="always")
def point_mass_rates(thrust, alpha, CD, CL, isp, V, nu, m, Q, S, g, R):
    """Eqs (1), (2), (4) (§6: (38), (39), (40)) and the kinematics: (V', nu', m', h', x').

    ``V' = (T cos a - Q S CD)/m - g sin nu``, ``nu' = (T sin a + Q S CL)/(m V) + (V/R - g/V) cos nu``,
    ``m' = -T/(Isp g)``, ``h' = V sin nu``, ``x' = V cos nu``.

    Parameters
    ----------
    thrust : float or complex
        T [N], along the body x-axis.
    alpha : float or complex
        Angle of attack of the thrust axis [rad].
    CD, CL : float or complex
        Aerodynamic coefficients (at alpha, or at alpha* of eq 42 in turbulence).
    isp : float or complex
        Specific impulse [s].
    V, nu, m, Q : float or complex
        Speed [m/s], flight-path angle [rad], mass [kg], dynamic pressure [Pa].
    S, g, R : float
        Reference area [m^2], gravity [m/s^2], planet radius [m].
    """
    return point_mass_rates_sc(
        thrust, np.sin(alpha), np.cos(alpha), CD, CL, isp, V, np.sin(nu), np.cos(nu), m, Q, S, g, R
    )


@njit(cache=True, error_model="numpy", inline="always")
def point_mass_rates_sc(thrust, sa, ca, CD, CL, isp, V, sn, cn, m, Q, S, g, R):
    """:func:`point_mass_rates` given the sines and cosines of alpha and nu (``sa, ca, sn, cn``), for
    a caller that has one of them already: the same operations on the same values.

    Parameters
    ----------
    thrust, CD, CL, isp, V, m, Q, S, g, R : float or complex
        As :func:`point_mass_rates`.
    sa, ca, sn, cn : float or complex
        ``sin(alpha), cos(alpha), sin(nu), cos(nu)``.
    """
    QS = Q * S
    Vdot = (thrust * ca - QS * CD) / m - g * sn
    nudot = (thrust * sa + QS * CL) / (m * V) + (V / R - g / V) * cn
    return Vdot, nudot, -thrust / (isp * g), V * sn, V * cn


@njit(cache=True, error_model="numpy", inline="always")
def dynamic_pressure_rate(V, nu, Q, scale_height, Vdot):
    """Eq (3), erratum applied: ``Q' = -(V/h_s) Q sin nu + rho V V'`` with rho = 2Q/V^2 (eq 8).

    Parameters
    ----------
    V, nu, Q : float or complex
        Speed [m/s], flight-path angle [rad], dynamic pressure [Pa].
    scale_height : float or complex
        Density scale height h_s [m].
    Vdot : float or complex
        V' [m/s^2] from :func:`point_mass_rates`.
    """
    return -V / scale_height * Q * np.sin(nu) + 2.0 * Q / V * Vdot


# ---------------------------------------------------------------------------------------- atmosphere
@njit(cache=True, error_model="numpy", inline="always")
def flight_state(atm, V, Q):
    """Altitude, density, Mach number and scale height of flight at speed V with dynamic pressure Q.

    Eq (8) gives rho = 2Q/V^2; the paper's atmosphere inverts eq (5) for h and takes a from eqs
    (6)-(7); a tabulated atmosphere interpolates h, a and h_s linearly in -log rho.

    Returns ``(h, rho, mach, h_s, status)``, status :data:`OUTSIDE_ATMOSPHERE` beyond a table.

    Parameters
    ----------
    atm : AtmosphereModel
        From :func:`atmosphere_model`.
    V, Q : float or complex
        Speed [m/s] and dynamic pressure [Pa].
    """
    rho = 2.0 * Q / (V * V)
    if atm.kind == 0:
        rho0, p0, hs, gam, lapse, expo, sfac, srate, htrop = (
            atm.params[0],
            atm.params[1],
            atm.params[2],
            atm.params[3],
            atm.params[4],
            atm.params[5],
            atm.params[6],
            atm.params[7],
            atm.params[8],
        )
        h = hs * np.log(rho0 / rho)
        hk = h / 1000.0
        if h.real < htrop:
            p = p0 * (1.0 - lapse * hk) ** expo
        else:
            p = p0 * sfac * np.exp(-srate * hk)
        return h, rho, V / np.sqrt(gam * p / rho), hs + 0.0 * h, OK
    x = -np.log(rho)
    grid = atm.neg_log_rho
    n = grid.shape[0]
    status = OK if grid[0] <= x.real <= grid[n - 1] else OUTSIDE_ATMOSPHERE
    i, w = cell(grid, x)
    h = atm.h[i] + w * (atm.h[i + 1] - atm.h[i])
    a = atm.a[i] + w * (atm.a[i + 1] - atm.a[i])
    hs = atm.hs[i] + w * (atm.hs[i + 1] - atm.hs[i])
    return h, rho, V / a, hs, status


# ---------------------------------------------------------------------------------------- eq (15')
@njit(cache=True, error_model="numpy", inline="always")
def _f_and_derivatives(thrust, cd, k, QS, need, a):
    c = 0.0
    dc = 0.0
    ddc = 0.0
    for j in range(k - 1, -1, -1):
        ddc = ddc * a + 2.0 * dc
        dc = dc * a + c
        c = c * a + cd[j]
    ar = a * DEG
    ca, sa = math.cos(ar), math.sin(ar)
    return thrust * ca - QS * c - need, -thrust * sa * DEG - QS * dc, -thrust * ca * DEG * DEG - QS * ddc


# constant_q_alpha status
CONVERGED, NOT_CONVERGED, NOT_CONVEX = 0, 1, 2


@njit(cache=True, error_model="numpy", inline="always")
def constant_q_alpha(thrust, cd, k, QS, need):
    """Eq (15'): the angle of attack [deg] above the drag minimum with T cos a - Q S CD(a) = need.

    ``need = m (Q/(rho h_s) + g) sin nu`` is what constant Q asks of the thrust. f(a) = T cos a -
    Q S CD(a) - need is concave near the drag minimum. For Table 1's quadratic CD the second-order
    expansion of cos a gives the root to ~1e-4 deg and its maximum, the thrust margin, to the
    neglected fourth-order term; otherwise (or near a zero margin) Newton's method on f' finds the
    maximum a*. Newton's method on the exact f then converges (``|step|`` < 1e-11 deg, or the residual at
    rounding level).

    Returns ``(alpha_deg, margin_N, status)``: ``margin_N`` is the largest excess of thrust over
    what constant Q needs (negative where eq (15') has no solution; then alpha = a*); status is
    :data:`CONVERGED`, :data:`NOT_CONVERGED` or :data:`NOT_CONVEX`.

    Parameters
    ----------
    thrust : float
        T [N].
    cd : ndarray
        Drag polynomial in alpha [deg] (ascending, drag factor included); the first ``k`` entries.
    k : int
        Its length.
    QS : float
        Q S [N].
    need : float
        m (Q/(rho h_s) + g) sin nu [N].
    """
    tol = 1e-13 * (abs(thrust) + abs(need))
    if k == 3 and cd[2] > 0.0:
        c0, c1, c2 = cd[0], cd[1], cd[2]
        A = 0.5 * thrust * DEG * DEG + QS * c2
        B = QS * c1
        C = QS * c0 + need - thrust
        margin = B * B / (4.0 * A) - C
        if margin >= 1e-3 * abs(thrust):
            a = (-B + math.sqrt(B * B - 4.0 * A * C)) / (2.0 * A)
            for _ in range(30):
                ar = a * DEG
                f = thrust * math.cos(ar) - QS * (c0 + a * (c1 + a * c2)) - need
                df = -thrust * math.sin(ar) * DEG - QS * (c1 + 2.0 * c2 * a)
                step = -f / df
                a += step
                if abs(step) < 1e-11 or abs(f) <= tol:
                    return a, margin, CONVERGED
            return a, margin, NOT_CONVERGED
    c1 = cd[1] if k >= 2 else 0.0
    c2 = cd[2] if k >= 3 else 0.0
    a_star = -QS * c1 / (thrust * DEG * DEG + 2.0 * QS * c2)
    dd0 = -1.0
    for _ in range(60):
        f0, d0, dd0 = _f_and_derivatives(thrust, cd, k, QS, need, a_star)
        if dd0 >= 0.0:
            return a_star, f0, NOT_CONVEX
        step = -d0 / dd0
        a_star += step
        if abs(step) < 1e-11:
            break
    f0, _, dd0 = _f_and_derivatives(thrust, cd, k, QS, need, a_star)
    if f0 <= 0.0:
        return a_star, f0, CONVERGED
    a = a_star + math.sqrt(2.0 * f0 / -dd0)
    for _ in range(60):
        fa, da, _ = _f_and_derivatives(thrust, cd, k, QS, need, a)
        a_new = a - fa / da
        if a_new <= a_star:
            a_new = 0.5 * (a + a_star)
        if abs(a_new - a) < 1e-11 or abs(fa) <= tol:
            return a_new, f0, CONVERGED
        a = a_new
    return a, f0, NOT_CONVERGED


# ---------------------------------------------------------------------------------------- builders
def polar_table(polar) -> PolarTable:
    """Table 1 of a :class:`~spaceplane.aerodynamics.polar.Polar` as plain arrays (drag factor applied).

    Parameters
    ----------
    polar : Polar
        The vehicle's lift/drag polar.

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.vehicles import load_vehicle
    >>> p = load_vehicle().polar
    >>> t = polar_table(p)
    >>> bool(np.allclose(t.cd, p.drag_factor * np.asarray(p.cd_poly), rtol=1e-15, atol=0)), bool(np.array_equal(t.cl, p.cl_poly))
    (True, True)
    >>> t.mach.flags.c_contiguous, t.cd.shape == np.shape(p.cd_poly)   # plain contiguous arrays for the kernels
    (True, True)
    """
    return PolarTable(
        np.ascontiguousarray(polar.mach, dtype=float),
        np.ascontiguousarray(polar.drag_factor * np.asarray(polar.cd_poly, dtype=float)),
        np.ascontiguousarray(polar.cl_poly, dtype=float),
    )


def engine_model(engine) -> EngineModel:
    """Eqs (12)-(13) of a :class:`~spaceplane.propulsion.SeparableRationalEngine` as plain arrays.

    Parameters
    ----------
    engine : SeparableRationalEngine
        The vehicle's engine.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> engine = load_vehicle().engine
    >>> e = engine_model(engine)
    >>> bool(abs(separable_rational(e.thrust, 20e3, 5.0) - engine.max_thrust(20e3, 5.0)) < 1e-6)   # eq (12) [N]
    True
    >>> e.isp.scale == engine.isp_scale, e.isp.m_den.dtype.name
    (True, 'float64')
    """

    def factor(scale, alt, mach):
        arr = lambda c: np.ascontiguousarray(c, dtype=float)  # noqa: E731
        return SeparableRational(
            float(scale), arr(alt.numerator), arr(alt.denominator), arr(mach.numerator), arr(mach.denominator)
        )

    return EngineModel(
        factor(engine.thrust_scale, engine.thrust_altitude, engine.thrust_mach),
        factor(engine.isp_scale, engine.isp_altitude, engine.isp_mach),
    )


@functools.lru_cache(maxsize=8)
def atmosphere_model(atmosphere, dh_m: float = 5.0) -> AtmosphereModel:
    """An atmosphere as :func:`flight_state` reads it.

    The paper's model (eqs 5-7) by its constants, evaluated in closed form; any other model (the
    1976 standard) tabulated every ``dh_m`` metres over its altitude range: h, the speed of sound
    and the density scale height against -log rho (linear interpolation: altitude error below a
    millimetre, relative density error below 1e-7 for the 1976 standard).

    Parameters
    ----------
    atmosphere : atmosphere model
        From :func:`spaceplane.environment.atmosphere.get_atmosphere` (hashable).
    dh_m : float
        Table spacing [m] for a tabulated model.
    """
    empty = np.zeros(2)
    if isinstance(atmosphere, PaperAtmosphere):
        a = atmosphere
        params = np.array(
            [
                a.sea_level_density,
                a.sea_level_pressure,
                a.scale_height,
                a.gamma,
                a.lapse_per_km,
                a.exponent,
                a.strato_factor,
                a.strato_rate_per_km,
                a.tropopause_m,
            ]
        )
        return AtmosphereModel(0, params, empty, empty, empty, empty)
    h = np.arange(atmosphere.min_altitude, atmosphere.max_altitude + 0.5 * dh_m, dh_m)
    h = h[h <= atmosphere.max_altitude]
    rho = np.asarray(atmosphere.density(h), dtype=float)
    sound = np.asarray(atmosphere.speed_of_sound(h), dtype=float)
    hs = np.asarray(atmosphere.scale_height_at(np.clip(h, h[0] + 1.0, h[-1] - 1.0)), dtype=float)
    return AtmosphereModel(1, np.zeros(9), -np.log(rho), h, sound, hs)
