"""Compiled (numba) closed-loop 6-DOF ascent: both control loops, actuators and turbulence around the
rigid-body right-hand side of :mod:`spaceplane.kernels.rigidbody`.

Plain arrays in, plain arrays out; the friendly layer is :mod:`spaceplane.simulation.sixdof_ascent`.
One call integrates a batch of runs (chunks of runs on threads, the compiled loop releasing the GIL;
each run reads only its own rows, so a run does not depend on the batch it is in).

State per run: the rigid-body state (slots 0-13 of :data:`~spaceplane.kernels.rigidbody.STATE_NAMES`)
followed by :data:`EXTRA_NAMES`:

* ``elevator, aileron, rudder`` [rad]: the surface positions, first-order actuators
  ``delta_dot = (clip(c, +-position limit) - delta) / tau``, the rate held inside its limit (an ideal
  actuator, tau = 0, follows the clipped command and has no rate limit);
* ``s`` [m]: horizontal distance flown (eq 40's x), the coordinate of the paper's frozen gust field;

The MIL-F-8785C u, v, w and rolling-gust p shaping filters (Dryden or von Karman) of
:mod:`spaceplane.environment.gust_filters` run in the same loop: their states (a per-run array
beside ``x``) are advanced once per step by the filters' exact discretisation
(``_gust_kernel.advance_gusts``, airspeed and altitude of the step
start) and the gusts of the step start are held over the step's four stages.

Control laws (evaluated at every Runge-Kutta stage, an analogue controller):

* the dynamic-pressure controller of App. 3, ``alpha_c = K(M) (Q - Q0) + alpha_ff(M)`` (eq A3-1
  with K [deg/kPa] interpolated in Mach, the feed-forward alpha_ff of the reference ascent as in
  :mod:`spaceplane.simulation.ascent`), Q = rho V^2 / 2 of the inertial speed as in §6; or a held
  angle of attack (``cl[C_QLOOP] = 0``);
* elevator ``delta_e,c = delta_trim(alpha_c, q_ref, M) + K1 (alpha - alpha_c) + K2 (q - q_ref)``
  (eq 22), where q_ref is the pitch rate of the trimmed climb at alpha_c (theta = gamma + alpha):
  the point mass's inertial flight-path turn rate (eq 39 without the horizon's V/R) plus alpha_c's
  own rate along it (eq A3-1 differentiated with the point mass's Mach and Q rates at alpha_c,
  eqs 38, 40, 3), and the trim deflection zeroes C_m at (alpha_c, q_ref): §6's "trimmed at
  alpha_c", the feedback acting on the perturbations d_alpha, d_q of eq (36) only, and a run starts
  pitching at q_ref. (Feeding back the whole q instead opposes the climb's own pitch rate, about
  0.12 deg/s at Mach 1.4: a standing 0.14 deg elevator offset and 0.05 deg alpha error that the §6
  simulation does not have; without alpha_c's rate, alpha lags the reference ascent's alpha(M)
  where it moves fast, 0.16 deg in the thrust ramp's first 3 s: an undisturbed Q error of 0.061 %
  instead of 0.020 %, §6's own being 0.012 %.) With a held alpha, q_ref = 0;
* aileron ``K3 p + K4 Phi`` and rudder ``K5 beta + K6 r`` (eqs 26, 27);
* gains linear in the flight Mach number between the design points, held outside.

alpha, beta are the inertial angles (state feedback, as the linear design assumes); the airloads see
the gusts. Thrust as the ascent: eq (14)'s ramp, then eq (12)'s maximum, mass flow T / (Isp g0)
(eq 13); with ``cl[C_RAMP] <= 0`` the rigid body's own thrust law plus ``cl[C_TI]`` at constant mass
(the linear model's, for small-perturbation checks). Saturation: a surface counts as saturated at a step when its command is beyond the
position limit or its rate is at the rate limit.
"""

from __future__ import annotations

import inspect
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import get_num_threads

from spaceplane.environment import _gust_kernel as gk
from spaceplane.kernels import rigidbody as rb
from spaceplane.kernels.cachedir import njit
from spaceplane.kernels.stepping import (
    GO_ON,
    LOST_ALPHA_RAD,
    LOST_BETA_RAD,
    LOST_H_M,
    LOST_PHI_RAD,
    LOST_Q_RADPS,
    REACHED,
    end_of_step_start,
    rk4_step,
)

__all__ = [
    "EXTRA_NAMES",
    "N_STATE",
    "I_DE",
    "I_DA",
    "I_DR",
    "I_S",
    "CL_NAMES",
    "N_CL",
    "C_Q0",
    "C_G0",
    "C_RAMP",
    "C_TI",
    "C_TSCALE",
    "C_SPAN",
    "C_L",
    "C_TAU",
    "C_POS",
    "C_RATE",
    "C_QLOOP",
    "C_AHOLD",
    "C_GUST",
    "C_LAT",
    "C_CELL",
    "C_T0",
    "GUST_NONE",
    "GUST_PAPER",
    "GUST_FILTERS",
    "REC_NAMES",
    "N_REC",
    "SUM_NAMES",
    "END_STATE_NAMES",
    "N_SUM",
    "N_AUX",
    "DEG",
    "LOST_CAUSES",
    "LOST_NONE",
    "LOST_BY_ALPHA",
    "LOST_BY_Q",
    "LOST_BY_BETA",
    "LOST_BY_PHI",
    "LOST_BY_ALTITUDE",
    "LOST_BY_NONFINITE",
    "LOST_BY_TIME",
    "simulate_serial",
    "kernel_array",
    "run_serial",
    "compile_kernel",
    "simulate_batch",
    "map_on_threads",
]

EXTRA_NAMES = ("elevator", "aileron", "rudder", "s")
N_STATE = rb.N_RIGID + len(EXTRA_NAMES)
I_DE, I_DA, I_DR, I_S = range(rb.N_RIGID, N_STATE)

#: Closed-loop scalars, cl[...] (per run).
CL_NAMES = (
    "Q0",
    "g0",
    "ramp_s",
    "T_I",
    "thrust_scale",
    "span",
    "L_m",
    "tau_e",
    "tau_a",
    "tau_r",
    "pos_e",
    "pos_a",
    "pos_r",
    "rate_e",
    "rate_a",
    "rate_r",
    "q_loop",
    "alpha_hold",
    "gust_mode",
    "lateral",
    "cell_m",
    "t_ramp0",
)
N_CL = len(CL_NAMES)
(
    C_Q0,
    C_G0,
    C_RAMP,
    C_TI,
    C_TSCALE,
    C_SPAN,
    C_L,
    C_TAU,
    _C_TAU_A,
    _C_TAU_R,
    C_POS,
    _C_POS_A,
    _C_POS_R,
    C_RATE,
    _C_RATE_A,
    _C_RATE_R,
    C_QLOOP,
    C_AHOLD,
    C_GUST,
    C_LAT,
    C_CELL,
    C_T0,
) = range(N_CL)
#: gust_mode values
GUST_NONE, GUST_PAPER, GUST_FILTERS = 0, 1, 2

REC_NAMES = (
    "time_s",
    "mach",
    "h_m",
    "V_mps",
    "alpha_deg",
    "alpha_c_deg",
    "beta_deg",
    "phi_deg",
    "theta_deg",
    "p_degps",
    "q_degps",
    "r_degps",
    "dynamic_pressure_Pa",
    "elevator_deg",
    "elevator_cmd_deg",
    "elevator_trim_deg",
    "aileron_deg",
    "aileron_cmd_deg",
    "rudder_deg",
    "rudder_cmd_deg",
    "u_gust_mps",
    "v_gust_mps",
    "w_gust_mps",
    "p_gust_degps",
    "mass_kg",
    "thrust_N",
    "downrange_m",
    "crossrange_m",
)
N_REC = len(REC_NAMES)
SUM_NAMES = (
    "final_time_s",
    "final_mach",
    "completed",
    "max_abs_elevator_deg",
    "max_abs_aileron_deg",
    "max_abs_rudder_deg",
    "max_abs_beta_deg",
    "max_abs_phi_deg",
    "max_abs_q_deviation_percent",
    "saturated_elevator",
    "saturated_aileron",
    "saturated_rudder",
    "n_steps",
    "lost_cause",
    "final_inertial_speed_mps",
    "final_h_state_m",
    "final_downrange_m",
    "final_crossrange_m",
)
#: The summary's end state (for the latitude and longitude), not a campaign result.
END_STATE_NAMES = SUM_NAMES[-4:]
N_SUM = len(SUM_NAMES)
N_AUX = 17
DEG = math.pi / 180.0
_N_CELLS = 5
#: Why a run stopped short of the final Mach number: the summary's ``lost_cause`` is an index into
#: this (0: it reached the final Mach number). The thresholds (LOST_*, of
#: :mod:`spaceplane.kernels.stepping`) are checked at each step start in
#: this order (a non-finite state first) and the first one reached names the cause; "time" is the
#: time limit ``t_max`` reached below the final Mach number. The summary's ``final_mach`` of a lost run
#: is the Mach number where it was lost.
LOST_CAUSES = (None, "alpha", "q", "beta", "phi", "altitude", "non-finite", "time")
(LOST_NONE, LOST_BY_ALPHA, LOST_BY_Q, LOST_BY_BETA, LOST_BY_PHI, LOST_BY_ALTITUDE, LOST_BY_NONFINITE, LOST_BY_TIME) = (
    range(len(LOST_CAUSES))
)


@njit(cache=True, error_model="numpy", inline="always")
def _cell(grid, x, hint):
    """:func:`~spaceplane.kernels.rigidbody._mach_cell` of ``x`` in a non-decreasing ``grid``, tried
    first in the cell ``hint`` (the previous stage's: Mach moves by a cell at most per step).

    The cell found there is the bisection's own (the one ``lo`` with ``grid[lo] <= x < grid[lo + 1]``),
    so are ``lo, hi, f``; ``hint < 0``: the bisection.
    """
    n = grid.shape[0]
    if hint >= 0 and hint < n - 1 and grid[hint] <= x and x < grid[hint + 1] and x > grid[0]:
        return hint, hint + 1, (x - grid[hint]) / (grid[hint + 1] - grid[hint])
    return rb._mach_cell(grid, x)


@njit(cache=True, error_model="numpy", inline="always")
def _non_decreasing(grid):
    """Whether ``grid`` never decreases (a cell hint of :func:`_cell` is then valid)."""
    n = grid.shape[0]
    i = 1
    while i < n and grid[i] >= grid[i - 1]:
        i += 1
    return i >= n


@njit(cache=True, error_model="numpy", inline="always")
def _same(a, b):
    """Whether two grids are equal element by element (their cells at one ``x`` are then one)."""
    n = a.shape[0]
    if n != b.shape[0]:
        return False
    i = 0
    while i < n and a[i] == b[i]:
        i += 1
    return i == n


@njit(cache=True, error_model="numpy", inline="always")
def _lerp(grid, table, x, lo, hi, f):
    """Linear interpolation of ``table`` (rows on ``grid``) at ``x``, held at the ends, and its slope
    d table / dx: zero where it is held beyond the ends, the end cell's on an end node (within 1e-9
    of a cell: a flight starting on the first node climbs into the first cell). ``lo, hi, f``: the
    cell of ``x`` (:func:`~spaceplane.kernels.rigidbody._mach_cell`)."""
    value = table[lo] + f * (table[hi] - table[lo])
    n = grid.shape[0]
    if n < 2:
        return value, 0.0
    tol = 1e-9 * (grid[n - 1] - grid[0]) / (n - 1)
    if x < grid[0] - tol or x > grid[n - 1] + tol:
        return value, 0.0
    if hi == lo:
        lo, hi = (0, 1) if lo == 0 else (n - 2, n - 1)
    return value, (table[hi] - table[lo]) / (grid[hi] - grid[lo])


@njit(cache=True, error_model="numpy", inline="always")
def _uniform(x0, dx, row, x):
    """Linear interpolation on the uniform grid x0 + k dx, held at the ends."""
    n = row.shape[0]
    u = (x - x0) / dx
    if u <= 0.0:
        return row[0]
    if u >= n - 1:
        return row[n - 1]
    i = int(u)
    return row[i] + (u - i) * (row[i + 1] - row[i])


@njit(cache=True, error_model="numpy", inline="always")
def _actuator(c_raw, d, tau, lim, rate):
    """Position used, its derivative and the saturation flag of one actuator."""
    c = min(max(c_raw, -lim), lim)
    sat = abs(c_raw) > lim
    if tau <= 0.0:
        return c, 0.0, sat
    dd = (c - d) / tau
    if rate > 0.0 and abs(dd) > rate:
        dd = rate if dd > 0.0 else -rate
        sat = True
    return min(max(d, -lim), lim), dd, sat


@njit(cache=True, error_model="numpy", inline="always")
def _lost_cause(d_alpha, q, beta, phi, h, u):
    """The :data:`LOST_CAUSES` index of the first loss threshold reached (0: none).

    ``d_alpha = alpha - alpha_c``, ``q``, ``beta``, ``Phi`` [rad, rad/s], altitude ``h`` [m] and the
    body speed ``u`` [m/s] at a step start.
    """
    if not (
        math.isfinite(u)
        and math.isfinite(d_alpha)
        and math.isfinite(q)
        and math.isfinite(beta)
        and math.isfinite(phi)
        and math.isfinite(h)
    ):
        return LOST_BY_NONFINITE
    if abs(d_alpha) >= LOST_ALPHA_RAD:
        return LOST_BY_ALPHA
    if abs(q) >= LOST_Q_RADPS:
        return LOST_BY_Q
    if abs(beta) >= LOST_BETA_RAD:
        return LOST_BY_BETA
    if abs(phi) >= LOST_PHI_RAD:
        return LOST_BY_PHI
    if h <= LOST_H_M:
        return LOST_BY_ALTITUDE
    return LOST_NONE


@njit(cache=True, error_model="numpy", inline="always")
def _stage(
    t,
    x,
    ug,
    vg,
    wg,
    pg,
    ext,
    cl,
    par,
    aero_mach,
    aero,
    polar_mach,
    polar,
    atm,
    sched_mach,
    K,
    q_mach,
    q_gain,
    ff_mach,
    ff_alpha,
    env_h0,
    env_dh,
    env,
    mach_m0,
    mach_dm,
    mtab,
    ctrl,
    xdot,
    aux,
    cells,
):
    """Closed-loop derivatives of one run at one stage; ``aux`` gets the recorded algebraic values.

    ``cells`` (int, :data:`_N_CELLS`): the feed-forward's Mach cell, a hint for the next stage
    (:func:`_cell`; -1: none), then 1 where ``q_mach``, ``polar_mach``, ``aero_mach`` equal
    ``sched_mach`` (one cell for all), then 1 for the values only the recorder reads too
    (``aux[14]``, the pitch angle). One array: a call of 30 arguments or fewer is one numba can inline.
    """
    frame = rb.air_frame(x, par)  # the altitude, and over the rotating Earth its axis, for rhs_air too
    h = frame[0]
    u = x[rb.I_U]
    v = x[rb.I_V]
    w = x[rb.I_W]
    e0, e1, e2, e3 = x[rb.I_Q0], x[rb.I_Q1], x[rb.I_Q2], x[rb.I_Q3]
    nq2 = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3
    c21 = 2.0 * (e2 * e3 + e0 * e1) / nq2
    c22 = (e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3) / nq2
    phi = math.atan2(c21, c22)
    rho, asnd = rb.air_data(atm, par, h)  # and the rigid body's, passed on below
    V = math.sqrt(u * u + v * v + w * w)
    mach = V / asnd
    Q = 0.5 * rho * V * V
    alpha = math.atan(w / u)
    beta = math.asin(v / V)
    # gains (eqs 22, 26, 27) in Mach
    lo, hi, f = rb._mach_cell(sched_mach, mach)
    # dynamic-pressure controller (eq A3-1) or a held alpha
    if cl[C_QLOOP] > 0.5:
        if cells[1] != 0:
            qlo, qhi, qf = lo, hi, f
        else:
            qlo, qhi, qf = rb._mach_cell(q_mach, mach)
        Kq, Kq_m = _lerp(q_mach, q_gain, mach, qlo, qhi, qf)  # and their slopes in Mach, for alpha_c's rate below
        flo, fhi, ff = _cell(ff_mach, mach, cells[0])
        if cells[0] >= 0:
            cells[0] = flo
        a_ff, a_ff_m = _lerp(ff_mach, ff_alpha, mach, flo, fhi, ff)
        alpha_c = Kq * DEG / 1000.0 * (Q - cl[C_Q0]) + a_ff
    else:
        alpha_c = cl[C_AHOLD]
    # thrust: eq (14) ramp, then eq (12); mass flow from eq (13)
    thr_h = _uniform(env_h0, env_dh, env[1], h)
    isp_h = _uniform(env_h0, env_dh, env[2], h)
    thr_m = _uniform(mach_m0, mach_dm, mtab[0], mach)
    isp_m = _uniform(mach_m0, mach_dm, mtab[1], mach)
    tmax = cl[C_TSCALE] * thr_h * thr_m
    tr = t + cl[C_T0]
    if cl[C_RAMP] <= 0.0:  # no engine model: the rigid body's own thrust law plus T_I, constant mass
        T = cl[C_TI]
        par[rb.P_MDOT] = 0.0
    else:
        T = cl[C_TI] + (tr / cl[C_RAMP]) * (tmax - cl[C_TI]) if tr < cl[C_RAMP] else tmax
        par[rb.P_MDOT] = T / (isp_h * isp_m * cl[C_G0]) if isp_h * isp_m > 0.0 else 0.0
    # the pitch rate of the trimmed climb at alpha_c (q_ref, zero with a held alpha): the inertial
    # turn rate of the flight path of the point mass, eqs (39) less its V/R (the horizon's own turn),
    # (T sin(alpha_c) + Q S C_L(alpha_c, M)) / (m V) - g cos(gamma) / V, in body axes (cos Phi).
    # Eq (22) feeds back the perturbations d_q = q - q_ref and d_alpha = alpha - alpha_c about the
    # trimmed flight; the trim holds (alpha_c, q_ref): C_m0 + C_m,alpha (alpha_c - alpha_ref)
    # + C_m,q q_ref c / 2V + C_m,de delta_trim = 0.
    q_ref = 0.0
    if cl[C_QLOOP] > 0.5:
        if cells[2] != 0:
            plo, phh, fp = lo, hi, f
        else:
            plo, phh, fp = rb._mach_cell(polar_mach, mach)
        nc = polar.shape[1] // 2
        ad = alpha_c / DEG
        cd_c = 0.0
        cl_c = 0.0
        for j in range(nc - 1, -1, -1):
            cd_c = cd_c * ad + polar[plo, j] + fp * (polar[phh, j] - polar[plo, j])
            cl_c = cl_c * ad + polar[plo, nc + j] + fp * (polar[phh, nc + j] - polar[plo, nc + j])
        g = par[rb.P_G0]
        if par[rb.P_EARTH] > 0.5 and par[rb.P_EARTH] < 1.5:
            g = g * (par[rb.P_RE] / (par[rb.P_RE] + h)) ** 2
        elif par[rb.P_EARTH] > 2.5:  # the rotating Earth: mu/r^2 (its J2 and centrifugal parts left out here)
            g = par[rb.P_MU] / (par[rb.P_RE] + x[rb.I_H]) ** 2
        sg = -(
            2.0 * (e1 * e3 - e0 * e2) * u + 2.0 * (e2 * e3 + e0 * e1) * v + (e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3) * w
        ) / (nq2 * V)
        cg = math.sqrt(max(1.0 - sg * sg, 0.0))
        m = x[rb.I_M]
        q_ref = ((T * math.sin(alpha_c) + Q * par[rb.P_S] * cl_c) / (m * V) - g * cg / V) * math.cos(phi)
        # and alpha_c's own rate along that climb (theta = gamma + alpha): eq (A3-1) differentiated,
        # with the speed and Q rates of the point mass at alpha_c (eqs 38, 40, 3)
        v_dot = (T * math.cos(alpha_c) - Q * par[rb.P_S] * cd_c) / m - g * sg
        h_dot = V * sg
        rho_h, a_h = rb.atmosphere_slopes(atm, par, h, rho)
        mach_dot = v_dot / asnd - V / (asnd * asnd) * a_h * h_dot
        q_dot = rho * V * v_dot + 0.5 * V * V * rho_h * h_dot
        kq = Kq * DEG / 1000.0
        q_ref += (Kq_m * DEG / 1000.0 * (Q - cl[C_Q0]) + a_ff_m) * mach_dot + kq * q_dot
    # trim deflection at (alpha_c, q_ref), with the Mach rows the rigid body uses
    if cells[3] != 0:
        la, ha, fa = lo, hi, f
    else:
        la, ha, fa = rb._mach_cell(aero_mach, mach)
    cm0 = aero[la, rb.A_CM0] + fa * (aero[ha, rb.A_CM0] - aero[la, rb.A_CM0])
    cma = aero[la, rb.A_CM_ALPHA] + fa * (aero[ha, rb.A_CM_ALPHA] - aero[la, rb.A_CM_ALPHA])
    cmq = aero[la, rb.A_CM_Q] + fa * (aero[ha, rb.A_CM_Q] - aero[la, rb.A_CM_Q])
    cmd = aero[la, rb.A_CM_DE] + fa * (aero[ha, rb.A_CM_DE] - aero[la, rb.A_CM_DE])
    aref = aero[la, rb.A_ALPHA] + fa * (aero[ha, rb.A_ALPHA] - aero[la, rb.A_ALPHA])
    vr = par[rb.P_VRATE] if par[rb.P_VRATE] > 0.0 else V
    de_trim = -(cm0 + cma * (alpha_c - aref) + cmq * q_ref * par[rb.P_C] / (2.0 * vr)) / cmd
    k1 = K[lo, 0] + f * (K[hi, 0] - K[lo, 0])
    k2 = K[lo, 1] + f * (K[hi, 1] - K[lo, 1])
    c_e = de_trim + k1 * (alpha - alpha_c) + k2 * (x[rb.I_Q] - q_ref) + ext[0]
    lateral = cl[C_LAT] > 0.5
    c_a = ext[1]
    c_r = ext[2]
    if lateral:
        k3 = K[lo, 2] + f * (K[hi, 2] - K[lo, 2])
        k4 = K[lo, 3] + f * (K[hi, 3] - K[lo, 3])
        k5 = K[lo, 4] + f * (K[hi, 4] - K[lo, 4])
        k6 = K[lo, 5] + f * (K[hi, 5] - K[lo, 5])
        c_a += k3 * x[rb.I_P] + k4 * phi
        c_r += k5 * beta + k6 * x[rb.I_R]
    d_e, dd_e, s_e = _actuator(c_e, x[I_DE], cl[C_TAU], cl[C_POS], cl[C_RATE])
    d_a, dd_a, s_a = _actuator(c_a, x[I_DA], cl[C_TAU + 1], cl[C_POS + 1], cl[C_RATE + 1])
    d_r, dd_r, s_r = _actuator(c_r, x[I_DR], cl[C_TAU + 2], cl[C_POS + 2], cl[C_RATE + 2])
    ctrl[0] = d_e
    ctrl[1] = d_a
    ctrl[2] = d_r
    ctrl[3] = T
    ctrl[4] = ug
    ctrl[5] = vg if lateral else 0.0
    ctrl[6] = wg
    ctrl[7] = pg if lateral else 0.0
    ctrl[8] = de_trim
    rb.rhs_air(x, ctrl, par, aero_mach, aero, polar_mach, polar, atm, xdot, rho, asnd, frame)
    # the rigid-body kernel leaves the extra slots at zero; fill them
    xdot[I_DE] = dd_e
    xdot[I_DA] = dd_a
    xdot[I_DR] = dd_r
    c00 = (e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3) / nq2
    c01 = 2.0 * (e1 * e2 - e0 * e3) / nq2
    c02 = 2.0 * (e1 * e3 + e0 * e2) / nq2
    xdot[I_S] = c00 * u + c01 * v + c02 * w
    if not lateral:
        xdot[rb.I_V] = 0.0
        xdot[rb.I_P] = 0.0
        xdot[rb.I_R] = 0.0
        xdot[I_DA] = 0.0
        xdot[I_DR] = 0.0
    aux[0] = mach
    aux[1] = Q
    aux[2] = alpha
    aux[3] = alpha_c
    aux[4] = beta
    aux[5] = phi
    aux[6] = c_e
    aux[7] = c_a
    aux[8] = c_r
    aux[9] = de_trim
    aux[10] = T
    aux[11] = 1.0 if s_e else 0.0
    aux[12] = 1.0 if s_a else 0.0
    aux[13] = 1.0 if s_r else 0.0
    if cells[4] != 0:
        c20 = 2.0 * (e1 * e3 - e0 * e2) / nq2
        aux[14] = -math.asin(min(max(c20, -1.0), 1.0))
    aux[15] = V
    aux[16] = q_ref


@njit(cache=True, error_model="numpy", _nrt=False)
def _stage_called(
    t,
    x,
    ug,
    vg,
    wg,
    pg,
    ext,
    cl,
    par,
    aero_mach,
    aero,
    polar_mach,
    polar,
    atm,
    sched_mach,
    K,
    q_mach,
    q_gain,
    ff_mach,
    ff_alpha,
    env_h0,
    env_dh,
    env,
    mach_m0,
    mach_dm,
    mtab,
    ctrl,
    xdot,
    aux,
    cells,
):
    """:func:`_stage` as a called function, for the two evaluations before a run's first step.

    The RK4 loop inlines :func:`_stage` (its calls would cost their array arguments' reference
    counting at every stage); these two run once per run, and calling them keeps one inlined copy
    of the derivatives in :func:`simulate_serial` instead of three (numba's compile time grows
    faster than the code it inlines).
    """
    _stage(
        t,
        x,
        ug,
        vg,
        wg,
        pg,
        ext,
        cl,
        par,
        aero_mach,
        aero,
        polar_mach,
        polar,
        atm,
        sched_mach,
        K,
        q_mach,
        q_gain,
        ff_mach,
        ff_alpha,
        env_h0,
        env_dh,
        env,
        mach_m0,
        mach_dm,
        mtab,
        ctrl,
        xdot,
        aux,
        cells,
    )


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def _fly(arrays, reals, counts, out, work):
    """The loop of :func:`simulate_serial` over its runs, into ``out`` (summary, history, n_rec, demand).

    Compiled without numba's reference counting (``_nrt=False``): it allocates nothing, its arrays
    (``work``: the scratch) made by :func:`simulate_serial`, which holds them for the call.
    ``arrays``, ``reals``, ``counts``: the arguments of :func:`simulate_serial`, arrays, floats and
    integers, in its order (``counts`` then the gust filters' state count).
    """
    (
        x0,
        par_all,
        aero_mach,
        aero,
        polar_mach,
        polar,
        atm,
        cl_all,
        sched_mach,
        K_all,
        q_mach,
        q_gain_all,
        ff_mach,
        ff_alpha,
        env,
        mtab,
        noise,
        g_table,
        g_coef,
        gust_z,
        ext,
    ) = arrays
    env_h0, env_dh, mach_m0, mach_dm, dt, t_max, mach_final, demand_m0, demand_dm = reals
    record_every, n_record, n_demand, ng = counts
    summary, history, n_rec, demand = out
    kk, xs, x, par, aux, ctrl, sat, no_ext, gstate, gwork, cells = work
    R = x0.shape[0]
    n = x0.shape[1]
    # Mach cells: one for the grids equal to the schedule's; the feed-forward's (the longest) hunted
    # from the previous stage's cell, where its grid allows (the same cells as the bisection)
    same_q = _same(q_mach, sched_mach)
    same_p = _same(polar_mach, sched_mach)
    same_a = _same(aero_mach, sched_mach)
    ff_hunt = _non_decreasing(ff_mach)
    for r in range(R):
        cl = cl_all[r]
        for i in range(par.shape[0]):  # the run's own copies, and the scratch zeroed, for every run
            par[i] = par_all[r, i]
        K = K_all[r]
        q_gain = q_gain_all[r]
        for i in range(n):
            x[i] = x0[r, i]
            xs[i] = 0.0
            for j in range(4):
                kk[j, i] = 0.0
        aux[:] = 0.0
        ctrl[:] = 0.0
        sat[:] = 0.0
        no_ext[:] = 0.0
        gstate[:] = 0.0
        gwork[:] = 0.0
        cells[0] = 0 if ff_hunt else -1
        cells[1] = 1 if same_q else 0
        cells[2] = 1 if same_p else 0
        cells[3] = 1 if same_a else 0
        cells[4] = 1  # the first two evaluations: everything
        Q0 = cl[C_Q0]
        mode = cl[C_GUST]
        # the run starts on the trimmed climb: pitching at its q_ref (zero with a held alpha), then
        # the actuators at their commands without the extra ones
        # (with the Q loop twice: the first evaluation gives q_ref, the second the commands at it)
        for first in range(2 if cl[C_QLOOP] > 0.5 else 1):
            _stage_called(
                0.0,
                x,
                0.0,
                0.0,
                0.0,
                0.0,
                no_ext,
                cl,
                par,
                aero_mach,
                aero,
                polar_mach,
                polar,
                atm,
                sched_mach,
                K,
                q_mach,
                q_gain,
                ff_mach,
                ff_alpha,
                env_h0,
                env_dh,
                env,
                mach_m0,
                mach_dm,
                mtab,
                ctrl,
                kk[0],
                aux,
                cells,
            )
            if first == 0 and cl[C_QLOOP] > 0.5:
                x[rb.I_Q] = aux[16]
        for j in range(3):
            lim = cl[C_POS + j]
            x[I_DE + j] = min(max(aux[6 + j], -lim), lim)
        t = 0.0
        step = 0
        max_de = 0.0
        max_da = 0.0
        max_dr = 0.0
        max_b = 0.0
        max_f = 0.0
        max_q = 0.0
        prev_mach, prev_t = 0.0, 0.0
        done = False
        stop = False
        nrows = noise.shape[1] // ng if ng > 0 else 1
        if mode == GUST_FILTERS:
            gk.init_gusts(gstate, noise[r], g_coef, 0, 0)
        while t < t_max and not stop:
            h_start = rb.air_altitude(x, par)  # the step start's: the gusts, the recorder, the loss test
            ug = 0.0
            vg = 0.0
            wgs = 0.0
            pg = 0.0
            if mode == GUST_FILTERS:
                Va = math.sqrt(x[rb.I_U] ** 2 + x[rb.I_V] ** 2 + x[rb.I_W] ** 2)
                kn = 1 + step % (nrows - 1)
                ug, vg, wgs, pg = gk.advance_gusts_work(
                    gstate, gwork, Va, h_start, dt, noise[r], g_table, g_coef, 0, kn * ng
                )
            if ext.shape[0] == 1:
                e = ext[0]
            elif step < ext.shape[0]:
                e = ext[step]
            else:
                e = no_ext
            if mode == GUST_PAPER:
                sig = _uniform(env_h0, env_dh, env[0], h_start)
                kc = int(x[I_S] / cl[C_CELL])
                if kc >= gust_z.shape[1]:
                    kc = gust_z.shape[1] - 1
                wgs = -sig * gust_z[r, kc]
            for sg in range(4):
                if sg == 0:
                    ts = t
                    for i in range(n):
                        xs[i] = x[i]
                else:
                    wgt = dt if sg == 3 else 0.5 * dt
                    ts = t + wgt
                    for i in range(n):
                        xs[i] = x[i] + wgt * kk[sg - 1, i]
                cells[4] = 1 if sg == 0 else 0
                _stage(
                    ts,
                    xs,
                    ug,
                    vg,
                    wgs,
                    pg,
                    e,
                    cl,
                    par,
                    aero_mach,
                    aero,
                    polar_mach,
                    polar,
                    atm,
                    sched_mach,
                    K,
                    q_mach,
                    q_gain,
                    ff_mach,
                    ff_alpha,
                    env_h0,
                    env_dh,
                    env,
                    mach_m0,
                    mach_dm,
                    mtab,
                    ctrl,
                    kk[sg],
                    aux,
                    cells,
                )
                if sg > 0:
                    continue
                mach = aux[0]
                de_p = abs(x[I_DE] - aux[9]) / DEG
                da = abs(x[I_DA]) / DEG
                drr = abs(x[I_DR]) / DEG
                max_de = max(max_de, de_p)
                max_da = max(max_da, da)
                max_dr = max(max_dr, drr)
                max_b = max(max_b, abs(aux[4]) / DEG)
                max_f = max(max_f, abs(aux[5]) / DEG)
                max_q = max(max_q, abs(aux[1] - Q0) / Q0 * 100.0)
                for j in range(3):
                    sat[j] += aux[11 + j]
                kb = int((mach - demand_m0) / demand_dm)
                if 0 <= kb < n_demand:
                    demand[r, kb, 0] = max(demand[r, kb, 0], abs(aux[6] - aux[9]) / DEG)
                    demand[r, kb, 1] = max(demand[r, kb, 1], abs(aux[7]) / DEG)
                    demand[r, kb, 2] = max(demand[r, kb, 2], abs(aux[8]) / DEG)
                    for j in range(3):
                        demand[r, kb, 3 + j] = max(demand[r, kb, 3 + j], aux[11 + j])
                if step % record_every == 0 and n_rec[r] < n_record:
                    row = history[r, n_rec[r]]
                    row[0] = t
                    row[1] = mach
                    row[2] = h_start
                    row[3] = aux[15]
                    row[4] = aux[2] / DEG
                    row[5] = aux[3] / DEG
                    row[6] = aux[4] / DEG
                    row[7] = aux[5] / DEG
                    row[8] = aux[14] / DEG
                    row[9] = x[rb.I_P] / DEG
                    row[10] = x[rb.I_Q] / DEG
                    row[11] = x[rb.I_R] / DEG
                    row[12] = aux[1]
                    row[13] = x[I_DE] / DEG
                    row[14] = aux[6] / DEG
                    row[15] = aux[9] / DEG
                    row[16] = x[I_DA] / DEG
                    row[17] = aux[7] / DEG
                    row[18] = x[I_DR] / DEG
                    row[19] = aux[8] / DEG
                    row[20] = ctrl[4]
                    row[21] = ctrl[5]
                    row[22] = ctrl[6]
                    row[23] = ctrl[7] / DEG
                    row[24] = x[rb.I_M]
                    row[25] = aux[10]
                    row[26] = x[rb.I_X]
                    row[27] = x[rb.I_Y]
                    n_rec[r] += 1
                cause = _lost_cause(aux[2] - aux[3], x[rb.I_Q], aux[4], aux[5], h_start, x[rb.I_U])
                end, t_end, m_end = end_of_step_start(mach, mach_final, t, step, cause != LOST_NONE, prev_mach, prev_t)
                prev_mach, prev_t = mach, t  # for the next step's crossing
                if end != GO_ON:
                    summary[r, 0] = t_end
                    summary[r, 1] = m_end
                    done = end == REACHED
                    if not done:
                        summary[r, 13] = cause
                    stop = True
                    break
            if stop:
                break
            t, step = rk4_step(x, kk, t, dt, step, n)
        if not done and not stop:
            summary[r, 0] = t
            summary[r, 1] = aux[0]
            summary[r, 13] = LOST_BY_TIME
        summary[r, 2] = 1.0 if done else 0.0
        summary[r, 3] = max_de
        summary[r, 4] = max_da
        summary[r, 5] = max_dr
        summary[r, 6] = max_b
        summary[r, 7] = max_f
        summary[r, 8] = max_q
        ns = max(step, 1)
        for j in range(3):
            summary[r, 9 + j] = sat[j] / ns
        summary[r, 12] = step
        summary[r, 14] = rb.inertial_speed(x, par)
        summary[r, 15] = x[rb.I_H]
        summary[r, 16] = x[rb.I_X]
        summary[r, 17] = x[rb.I_Y]


@njit(cache=True, nogil=True, error_model="numpy")
def simulate_serial(
    x0,
    par_all,
    aero_mach,
    aero,
    polar_mach,
    polar,
    atm,
    cl_all,
    sched_mach,
    K_all,
    q_mach,
    q_gain_all,
    ff_mach,
    ff_alpha,
    env_h0,
    env_dh,
    env,
    mach_m0,
    mach_dm,
    mtab,
    noise,
    g_table,
    g_coef,
    gust_z,
    ext,
    dt,
    t_max,
    mach_final,
    record_every,
    n_record,
    demand_m0,
    demand_dm,
    n_demand,
):
    """Integrate every run of the batch with classical RK4 at step ``dt`` until Mach ``mach_final``.

    Parameters
    ----------
    x0 : ndarray (R, N_STATE)
        Initial states (actuator slots are set to the initial commands).
    par_all : ndarray (R, N_PAR)
        Rigid-body parameters per run (``P_MDOT`` is overwritten at every stage).
    aero_mach, aero, polar_mach, polar, atm : ndarray
        As :func:`spaceplane.kernels.rigidbody.rhs`.
    cl_all : ndarray (R, N_CL)
        Closed-loop scalars (:data:`CL_NAMES`).
    sched_mach : ndarray (n,)
    K_all : ndarray (R, n, 6)
        K1..K6 at the design points.
    q_mach : ndarray (nq,)
    q_gain_all : ndarray (R, nq)
        Q-controller gain [deg/kPa].
    ff_mach, ff_alpha : ndarray (nf,)
        Feed-forward angle of attack [rad] against Mach.
    env_h0, env_dh : float
    env : ndarray (3, n_h)
        Gust intensity sigma [m/s], eq (12)'s and eq (13)'s altitude factors on a uniform altitude grid.
    mach_m0, mach_dm : float
    mtab : ndarray (2, n_m)
        Eq (12)'s and eq (13)'s Mach factors on a uniform Mach grid.
    noise : ndarray (R, (n_noise + 1) n_g)
        The runs' gust noise (:func:`spaceplane.environment.gust_filters.gust_noise`, flattened):
        row 0 starts the filters, row k + 1 drives step k; the step index wraps at n_noise.
    g_table, g_coef : ndarray
        The gust filters (:func:`spaceplane.environment.gust_filters.gust_filter_parameters`);
        ``n_g`` states.
    gust_z : ndarray (R, n_cell)
        The paper's frozen gust: unit normals per cell of ``cl[C_CELL]`` metres.
    ext : ndarray (n_ext, 3)
        Extra surface commands per step (doublets); one row: held.
    dt, t_max, mach_final : float
    record_every, n_record : int
    demand_m0, demand_dm : float
        Mach bins of the demand envelope.
    n_demand : int

    Returns
    -------
    summary : ndarray (R, N_SUM)
    history : ndarray (R, n_record, N_REC)
    n_rec : ndarray (R,)
    demand : ndarray (R, n_demand, 6)
        Largest ``|command|`` [deg] per Mach bin (elevator about its trim, aileron, rudder), then 1 where
        the surface was saturated at a step in that bin (elevator, aileron, rudder), else 0.
    """
    R = x0.shape[0]
    n = x0.shape[1]
    summary = np.zeros((R, N_SUM))
    history = np.full((R, n_record, N_REC), np.nan)
    n_rec = np.zeros(R, dtype=np.int64)
    demand = np.zeros((R, n_demand, 6))
    ng = 0
    for k in range(4):
        ng += int(g_coef[k, gk.C_ORDER])
    # every array the loop uses is made here, once per batch: _fly, compiled without numba's reference
    # counting, makes none (and counts none: the counts' atomic updates cost the loop half its time)
    work = (
        np.zeros((4, n)),  # the stages' derivatives
        np.zeros(n),  # a stage's state
        np.zeros(n),  # the run's state
        np.zeros(par_all.shape[1]),  # its parameters (P_MDOT written at every stage)
        np.zeros(N_AUX),
        np.zeros(rb.N_CTRL_WIND),
        np.zeros(3),  # saturated steps
        np.zeros(3),  # no extra command
        np.zeros(max(ng, 1)),  # gust filter states
        np.zeros(gk.N_WORK),  # the filters' scratch
        np.zeros(_N_CELLS, dtype=np.int64),
    )
    _fly(
        (
            x0,
            par_all,
            aero_mach,
            aero,
            polar_mach,
            polar,
            atm,
            cl_all,
            sched_mach,
            K_all,
            q_mach,
            q_gain_all,
            ff_mach,
            ff_alpha,
            env,
            mtab,
            noise,
            g_table,
            g_coef,
            gust_z,
            ext,
        ),
        (env_h0, env_dh, mach_m0, mach_dm, dt, t_max, mach_final, demand_m0, demand_dm),
        (record_every, n_record, n_demand, ng),
        (summary, history, n_rec, demand),
        work,
    )
    return summary, history, n_rec, demand


#: The argument names of :func:`simulate_serial`, in its order.
_PARAMETERS = tuple(inspect.signature(simulate_serial.py_func).parameters)
#: Positions of the arguments of :func:`simulate_serial` with one row per run (sliced into chunks of runs).
_PER_RUN = frozenset(
    i
    for i, name in enumerate(_PARAMETERS)
    if name in ("x0", "par_all", "cl_all", "K_all", "q_gain_all", "noise", "gust_z")
)


def kernel_array(a) -> np.ndarray:
    """An array argument as :func:`simulate_serial` takes it: float64, C-contiguous and writable.

    numba compiles one machine code per argument type, and an array's type includes its layout and
    whether it is read-only (a vehicle's tables are): an array that is not so is copied, so that
    every call, whatever vehicle and options it comes from, has one signature, compiled (or loaded
    from the cache) once, as :func:`compile_kernel` does ahead of a batch.

    Parameters
    ----------
    a : array_like

    Examples
    --------
    >>> import numpy as np
    >>> table = np.arange(6.0).reshape(2, 3)
    >>> table.flags.writeable = False                            # as a vehicle's frozen tables
    >>> k = kernel_array(table)
    >>> bool(k.flags.writeable), bool(k.flags.c_contiguous), bool(np.array_equal(k, table))
    (True, True, True)
    >>> fresh = np.zeros((2, 3))
    >>> kernel_array(fresh) is fresh                             # already so: no copy
    True
    """
    return np.require(a, dtype=np.float64, requirements=("C", "W"))


def run_serial(*args):
    """:func:`simulate_serial` with its array arguments through :func:`kernel_array`.

    Every caller goes through here, so that the kernel is compiled for one signature.

    Parameters
    ----------
    *args : object
        The arguments of :func:`simulate_serial`, in its order.

    Returns
    -------
    summary, history, n_rec, demand : as :func:`simulate_serial`

    Examples
    --------
    A batch of no run returns empty results (what :func:`compile_kernel` calls):

    >>> summary = compile_kernel()[0]
    >>> summary.shape == (0, N_SUM)
    True
    """
    return simulate_serial(*(kernel_array(a) if isinstance(a, np.ndarray) else a for a in args))


def compile_kernel():
    """Compile :func:`simulate_serial` (or load it from numba's cache) with a batch of no run.

    A process can so compile the 6-DOF kernel, the package's longest compile, while another
    prepares the batches that will use it (the report does, in its second process). The arguments
    have the dimensions and types of every call (:func:`run_serial`).

    Returns
    -------
    summary, history, n_rec, demand : as :func:`simulate_serial`, with no row

    Examples
    --------
    >>> before = len(simulate_serial.signatures)
    >>> n_rec = compile_kernel()[2]
    >>> n_rec.shape, len(simulate_serial.signatures) == max(before, 1)   # one signature, whatever called first
    ((0,), True)
    """
    row, table, per_run = np.zeros(1), np.zeros((1, 1)), np.zeros((0, 1))
    values = {
        "x0": np.zeros((0, N_STATE)),
        "par_all": np.zeros((0, rb.N_PAR)),
        "cl_all": np.zeros((0, N_CL)),
        "K_all": np.zeros((0, 1, 6)),
        "q_gain_all": per_run,
        "noise": per_run,
        "gust_z": per_run,
        "ext": np.zeros((1, 3)),
        **dict.fromkeys(("aero_mach", "polar_mach", "sched_mach", "q_mach", "ff_mach", "ff_alpha"), row),
        **dict.fromkeys(("aero", "polar", "atm", "env", "mtab", "g_table", "g_coef"), table),
        **dict.fromkeys(("env_h0", "mach_m0", "t_max", "demand_m0"), 0.0),
        **dict.fromkeys(("env_dh", "mach_dm", "mach_final", "demand_dm"), 1.0),
        "dt": 0.04,
        **dict.fromkeys(("record_every", "n_record", "n_demand"), 1),
    }
    return run_serial(*(values[name] for name in _PARAMETERS))  # in the kernel's own order


def simulate_batch(
    x0,
    par_all,
    aero_mach,
    aero,
    polar_mach,
    polar,
    atm,
    cl_all,
    sched_mach,
    K_all,
    q_mach,
    q_gain_all,
    ff_mach,
    ff_alpha,
    env_h0,
    env_dh,
    env,
    mach_m0,
    mach_dm,
    mtab,
    noise,
    g_table,
    g_coef,
    gust_z,
    ext,
    dt,
    t_max,
    mach_final,
    record_every,
    n_record,
    demand_m0,
    demand_dm,
    n_demand,
):
    """Integrate every run of the batch: :func:`simulate_serial` over chunks of runs on threads.

    ``numba.get_num_threads()`` threads (``numba.set_num_threads`` sets it); the compiled kernel
    releases the GIL, so the chunks run in parallel. Each run reads only its own rows, so the results
    do not depend on the chunking or on the number of threads.

    Parameters
    ----------
    x0, par_all, aero_mach, aero, polar_mach, polar, atm, cl_all, sched_mach, K_all, q_mach, q_gain_all,
    ff_mach, ff_alpha, env_h0, env_dh, env, mach_m0, mach_dm, mtab, noise, g_table, g_coef, gust_z, ext, dt,
    t_max, mach_final, record_every, n_record, demand_m0, demand_dm, n_demand : as :func:`simulate_serial`

    Returns
    -------
    summary, history, n_rec, demand : as :func:`simulate_serial`

    Examples
    --------
    >>> import numpy as np
    >>> from unittest import mock
    >>> from spaceplane.kernels import closedloop
    >>> from spaceplane.simulation.sixdof_ascent import fly_reference_point, prepare_sixdof
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> with mock.patch.object(closedloop, "simulate_batch", wraps=simulate_batch) as batch:   # its arguments
    ...     _ = fly_reference_point(prepare_sixdof(v).model, v, np.zeros(6), np.zeros((100, 3)), 0.004)
    >>> args = batch.call_args.args
    >>> summary, history, n_rec, demand = simulate_batch(*args)
    >>> serial = run_serial(*args)                              # one thread, no chunks: the same run
    >>> bool(np.array_equal(summary, serial[0])), bool(np.array_equal(history, serial[1])), int(n_rec[0])
    (True, True, 100)
    """
    args = (
        x0,
        par_all,
        aero_mach,
        aero,
        polar_mach,
        polar,
        atm,
        cl_all,
        sched_mach,
        K_all,
        q_mach,
        q_gain_all,
        ff_mach,
        ff_alpha,
        env_h0,
        env_dh,
        env,
        mach_m0,
        mach_dm,
        mtab,
        noise,
        g_table,
        g_coef,
        gust_z,
        ext,
        dt,
        t_max,
        mach_final,
        record_every,
        n_record,
        demand_m0,
        demand_dm,
        n_demand,
    )
    R = x0.shape[0]
    if R <= 1:  # nothing to share out (and an empty batch gives empty arrays)
        return run_serial(*args)
    size = -(-R // (4 * get_num_threads()))  # a few chunks per thread: runs that stop early leave none idle

    def chunk(lo):
        return run_serial(*(a[lo : lo + size] if i in _PER_RUN else a for i, a in enumerate(args)))

    parts = map_on_threads(chunk, range(0, R, size))
    return tuple(np.concatenate([p[k] for p in parts]) for k in range(4))


def map_on_threads(fn, items) -> list:
    """``[fn(item) for item in items]``, on ``numba.get_num_threads()`` threads.

    For functions that spend their time in :func:`simulate_serial` (which releases the GIL). On an
    interrupt, the items not yet started are dropped, not run.

    Parameters
    ----------
    fn : callable
        Called once per item, results returned in the order of ``items``.
    items : iterable

    Examples
    --------
    >>> map_on_threads(lambda k: k * k, range(6))               # in the order of the items, whatever the threads
    [0, 1, 4, 9, 16, 25]
    >>> map_on_threads(len, [])
    []
    """
    items = list(items)
    n_threads = max(1, min(get_num_threads(), len(items)))
    if n_threads == 1:
        return [fn(item) for item in items]
    pool = ThreadPoolExecutor(n_threads)
    try:
        return list(pool.map(fn, items))
    finally:  # on an interrupt, the items not started are dropped, not run
        pool.shutdown(wait=True, cancel_futures=True)
