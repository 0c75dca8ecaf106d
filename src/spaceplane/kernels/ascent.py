"""The constant-dynamic-pressure ascent, compiled: right-hand side and integrator (paper §3.2).

The right-hand side (:func:`rates`) is eqs (1), (2), (4) with alpha from eq (15'), all from
:mod:`spaceplane.kernels.pointmass`. :func:`fly` integrates it with the Dormand-Prince 5(4) pair
(adaptive step, the error of the fifth-order solution controlled per component as in
``scipy.integrate.solve_ivp``'s RK45, its fourth-order dense output for the time histories).

Events are *landed on*: when a step crosses a target Mach number (a reference Mach number, a
node of the polar's Mach grid, where the right-hand side has a kink, or the final Mach number), the
crossing is first located on the dense output and then the step is retaken from its start with
the length that ends there, corrected by Newton's method until the Mach number matches to
rounding. The integration continues from that point, so no step straddles a kink of the
right-hand side (the end of the thrust ramp, eq 14, is a step boundary too) and each recorded
point has the accuracy of a regular step. A thrust margin of eq (15') that turns negative stops
the ascent at its zero, located the same way.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from spaceplane.kernels.cachedir import njit
from spaceplane.kernels.pointmass import (
    NOT_CONVERGED,
    NOT_CONVEX,
    OUTSIDE_ATMOSPHERE,
    constant_q_alpha,
    drag_coefficients,
    flight_state,
    point_mass_rates,
    polar,
    ramped_thrust,
    separable_rational,
)

__all__ = [
    "DEG",
    "AscentModel",
    "AUX",
    "N_AUX",
    "DONE",
    "NO_SOLUTION",
    "TIMEOUT",
    "EQ15_NOT_CONVERGED",
    "EQ15_NOT_CONVEX",
    "LEFT_ATMOSPHERE",
    "STEP_TOO_SMALL",
    "rates",
    "fly",
    "histories",
    "initial_alpha",
]

DEG = math.pi / 180.0

AscentModel = namedtuple("AscentModel", "Q S g R ramp_s T_I polar engine atm")
AscentModel.__doc__ = """Everything the ascent's right-hand side reads: Q [Pa], S [m^2], g [m/s^2], R [m], the ramp
duration [s] and initial thrust [N] of eq (14), and the polar, engine and atmosphere tables.

Examples
--------
>>> import numpy as np
>>> from spaceplane.trajectory import ascent_model
>>> from spaceplane.vehicles import load_vehicle
>>> v = load_vehicle()
>>> p = ascent_model(v, atmosphere=v.atmosphere_model(), dynamic_pressure=85e3)
>>> p.Q, p.S, p.ramp_s, p.T_I                               # Q [Pa], S [m^2], eq (14)'s ramp [s] and T_I [N]
(85000.0, 532.5, 60.0, 0.0)
>>> y, out, aux = np.array([800.0, 0.05, 3.0e5, 0.0]), np.empty(4), np.empty(N_AUX)
>>> status = rates(p, 100.0, y, np.empty(p.polar.cd.shape[1]), out, aux)
>>> a = dict(zip(AUX, aux))
>>> bool(np.isclose(out[3], 800.0 * np.cos(0.05))), bool(np.isclose(out[2], -a["thrust"] / (a["isp"] * p.g)))
(True, True)
"""

#: Columns of :func:`rates`' auxiliary output.
AUX = ("Vdot", "nudot", "mdot", "xdot", "h", "mach", "alpha_deg", "thrust", "isp", "CL", "CD", "margin")
N_AUX = len(AUX)

# fly() status
DONE, NO_SOLUTION, TIMEOUT, EQ15_NOT_CONVERGED, EQ15_NOT_CONVEX, LEFT_ATMOSPHERE, STEP_TOO_SMALL = range(7)

# Dormand-Prince 5(4): nodes, stages, fifth-order weights, error weights and the dense output
# (the coefficients of scipy.integrate.RK45, Shampine's fourth-order interpolant).
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    ]
)
_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
_P = np.array(
    [
        [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
        [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)


@njit(cache=True)
def rates(p, t, y, work, out, aux):
    """Eqs (1), (2), (4) and x' = V cos nu, with alpha from eq (15'), at time t and state y.

    ``y = (V [m/s], nu [rad], m [kg], x [m])``; ``out`` receives y', ``aux`` the columns of
    :data:`AUX`. Returns a status of :func:`fly` (:data:`DONE` when the state is valid).

    Parameters
    ----------
    p : AscentModel
        The model.
    t : float
        Time [s] (the thrust ramp, eq 14).
    y : ndarray (4,)
        State.
    work : ndarray
        Scratch space for the drag polynomial.
    out : ndarray (4,)
        Derivatives (output).
    aux : ndarray (N_AUX,)
        Algebraic variables (output).
    """
    V, nu, m = y[0], y[1], y[2]
    h, rho, mach, hs, atm_status = flight_state(p.atm, V, p.Q)
    k = drag_coefficients(p.polar, mach, work)
    T = ramped_thrust(t, p.ramp_s, p.T_I, separable_rational(p.engine.thrust, h, mach))
    need = m * (p.Q / (rho * hs) + p.g) * math.sin(nu)
    a_deg, margin, status = constant_q_alpha(T, work, k, p.Q * p.S, need)
    CD, CL = polar(p.polar, mach, a_deg)
    isp = separable_rational(p.engine.isp, h, mach)
    Vdot, nudot, mdot, _, xdot = point_mass_rates(T, a_deg * DEG, CD, CL, isp, V, nu, m, p.Q, p.S, p.g, p.R)
    out[0], out[1], out[2], out[3] = Vdot, nudot, mdot, xdot
    aux[0], aux[1], aux[2], aux[3], aux[4], aux[5] = Vdot, nudot, mdot, xdot, h, mach
    aux[6], aux[7], aux[8], aux[9], aux[10], aux[11] = a_deg, T, isp, CL, CD, margin
    if atm_status == OUTSIDE_ATMOSPHERE:
        return LEFT_ATMOSPHERE
    if status == NOT_CONVERGED:
        return EQ15_NOT_CONVERGED
    if status == NOT_CONVEX:
        return EQ15_NOT_CONVEX
    return DONE


@njit(cache=True)
def _step(p, t, y, f0, h, K, ynew, err, work, tmp, aux):
    """One Dormand-Prince step of length h from (t, y) with f0 = f(t, y): ynew, the error estimate
    and the stages K (K[6] = f(t + h, ynew)); returns the first bad status of a stage."""
    n = y.shape[0]
    for i in range(n):
        K[0, i] = f0[i]
    for s in range(1, 6):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += _A[s, j] * K[j, i]
            tmp[i] = y[i] + h * acc
        st = rates(p, t + _C[s] * h, tmp, work, K[s], aux)
        if st != DONE:
            return st
    for i in range(n):
        acc = 0.0
        for j in range(6):
            acc += _B[j] * K[j, i]
        ynew[i] = y[i] + h * acc
    st = rates(p, t + h, ynew, work, K[6], aux)
    for i in range(n):
        acc = 0.0
        for j in range(7):
            acc += _E[j] * K[j, i]
        err[i] = h * acc
    return st


@njit(cache=True)
def _dense(y, K, h, theta, out):
    """The fourth-order interpolant of a step at fraction theta of it."""
    for i in range(y.shape[0]):
        acc = 0.0
        for s in range(7):
            q = theta * (_P[s, 0] + theta * (_P[s, 1] + theta * (_P[s, 2] + theta * _P[s, 3])))
            acc += K[s, i] * q
        out[i] = y[i] + h * acc


@njit(cache=True)
def _grow(times, states, n):
    if n < times.shape[0]:
        return times, states
    t2 = np.empty(2 * times.shape[0])
    s2 = np.empty((2 * times.shape[0], states.shape[1]))
    t2[:n] = times[:n]
    s2[:n] = states[:n]
    return t2, s2


@njit(cache=True)
def _mach(p, V):
    return flight_state(p.atm, V, p.Q)[2]


@njit(cache=True)
def fly(p, y0, targets, t_max, rtol, atol, sample_dt, h_init):
    """Integrate the ascent from (0, y0) to the last of the increasing Mach numbers ``targets``.

    Returns ``(status, t_stop, y_stop, event_t, event_y, n_events, sample_t, sample_y, n_samples,
    nfev, margin_start, t_start)``: the state at each target reached (in order), the time histories
    every ``sample_dt`` seconds plus every event, and for a stop on a negative thrust margin the
    margin and time at the start of the step where it turned (for its rate).

    Parameters
    ----------
    p : AscentModel
        The model.
    y0 : ndarray (4,)
        Initial state (V, nu, m, x).
    targets : ndarray
        Increasing Mach numbers at which to land (reference points, polar nodes, the final Mach).
    t_max : float
        Give up (:data:`TIMEOUT`) at this time [s].
    rtol : float
        Relative tolerance.
    atol : ndarray (4,)
        Absolute tolerances.
    sample_dt : float
        History sampling interval [s].
    h_init : float
        First trial step [s].
    """
    n = y0.shape[0]
    K = np.empty((7, n))
    Ktry = np.empty((7, n))
    y = y0.copy()
    ynew = np.empty(n)
    err = np.empty(n)
    f0 = np.empty(n)
    tmp = np.empty(n)
    work = np.empty(max(p.polar.cd.shape[1], 3))
    aux = np.empty(N_AUX)
    nt = targets.shape[0]
    event_t = np.full(nt, np.nan)
    event_y = np.full((nt, n), np.nan)
    cap = 64
    sample_t = np.empty(cap)
    sample_y = np.empty((cap, n))
    t = 0.0
    st = rates(p, t, y, work, f0, aux)
    nfev = 1
    if st != DONE:
        return st, t, y, event_t, event_y, 0, sample_t, sample_y, 0, nfev, aux[11], t
    sample_t[0] = 0.0
    sample_y[0] = y
    ns = 1
    k_next = 1
    ki = 0
    h = h_init
    g_prev = _mach(p, y[0]) - targets[0]
    # The thrust margin of eq (15') tends to touch zero (margin ~ c (t - t0)^2) rather than cross
    # it, so its zero moves by seconds with a 1e-8 rad error of nu. The last state with a margin
    # above 1e-5 T is kept; a margin turning negative sends the integration back there to fly on
    # with tolerances 1e-4 tighter (nu to 1e-12 rad) before the zero is located.
    tol_a = atol.copy()
    tol_r = rtol
    tight = False
    ck_t, ck_y, ck_f, ck_h, ck_ns, ck_k, ck_ki = t, y.copy(), f0.copy(), h, ns, k_next, ki
    while True:
        if t >= t_max:
            return TIMEOUT, t, y, event_t, event_y, ki, sample_t, sample_y, ns, nfev, aux[11], t
        t_bound = p.ramp_s if t < p.ramp_s else t_max
        hit_bound = False
        if t + h >= t_bound:
            h = t_bound - t
            hit_bound = True
        st = _step(p, t, y, f0, h, K, ynew, err, work, tmp, aux)
        nfev += 6
        if st != DONE:
            return st, t, y, event_t, event_y, ki, sample_t, sample_y, ns, nfev, aux[11], t
        e2 = 0.0
        for i in range(n):
            sc = tol_a[i] + tol_r * max(abs(y[i]), abs(ynew[i]))
            e2 += (err[i] / sc) ** 2
        e = math.sqrt(e2 / n)
        if e > 1.0:
            h *= max(0.2, 0.9 * e**-0.2)
            if h < 1e-10 * max(1.0, t):
                return STEP_TOO_SMALL, t, y, event_t, event_y, ki, sample_t, sample_y, ns, nfev, aux[11], t
            continue
        factor = 10.0 if e == 0.0 else min(10.0, 0.9 * e**-0.2)
        h_done = h
        t_new = t_bound if hit_bound else t + h
        g_new = _mach(p, ynew[0]) - targets[ki]
        landed = False
        if g_new >= 0.0:
            # a target Mach number in this step: locate it on the dense output (Illinois) ...
            lo, hi, glo, ghi = 0.0, 1.0, g_prev, g_new
            side = 0
            for _ in range(60):
                th = (lo * ghi - hi * glo) / (ghi - glo)
                _dense(y, K, h, th, tmp)
                gm = _mach(p, tmp[0]) - targets[ki]
                if gm >= 0.0:
                    hi, ghi = th, gm
                    if side == 1:
                        glo *= 0.5
                    side = 1
                else:
                    lo, glo = th, gm
                    if side == -1:
                        ghi *= 0.5
                    side = -1
                if hi - lo < 1e-14 or gm == 0.0:
                    break
            # ... then retake the step to end there, corrected by Newton's method on the Mach number
            slope = (g_new - g_prev) / h
            hs = hi * h
            for _ in range(8):
                st = _step(p, t, y, f0, hs, Ktry, ynew, err, work, tmp, aux)
                nfev += 6
                if st != DONE:
                    return st, t, y, event_t, event_y, ki, sample_t, sample_y, ns, nfev, aux[11], t
                g = aux[5] - targets[ki]
                if abs(g) <= 4e-16 * targets[ki]:
                    break
                hs -= g / slope
            for s in range(7):
                for i in range(n):
                    K[s, i] = Ktry[s, i]
            h_done = hs
            t_new = t + hs
            hit_bound = False
            landed = True
        margin = aux[11]
        if margin < 0.0 and not tight:
            tight = True
            tol_r = min(rtol, 1e-12)
            for i in range(n):
                tol_a[i] = 1e-4 * atol[i]
            t, h, ns, k_next, ki = ck_t, min(ck_h, 0.1), ck_ns, ck_k, ck_ki
            for i in range(n):
                y[i] = ck_y[i]
                f0[i] = ck_f[i]
            g_prev = _mach(p, y[0]) - targets[ki]
            continue
        if margin < 0.0:
            # the thrust margin of eq (15') turned negative: locate its zero (Illinois, retaken steps)
            m_start = _margin_at(p, t, y, work, tmp, aux)
            lo, hi, mlo, mhi = 0.0, h_done, m_start, margin
            side = 0
            for _ in range(100):
                hm = (lo * mhi - hi * mlo) / (mhi - mlo)
                st = _step(p, t, y, f0, hm, Ktry, ynew, err, work, tmp, aux)
                nfev += 6
                mm = aux[11]
                if mm >= 0.0:
                    lo, mlo = hm, mm
                    if side == -1:
                        mhi *= 0.5
                    side = -1
                else:
                    hi, mhi = hm, mm
                    if side == 1:
                        mlo *= 0.5
                    side = 1
                if hi - lo < 1e-10 * max(1.0, t) or abs(mm) < 1e-9 * aux[7]:
                    break
            return NO_SOLUTION, t + hm, ynew.copy(), event_t, event_y, ki, sample_t, sample_y, ns, nfev, m_start, t
        # histories: the regular samples inside the step, then the event itself
        while k_next * sample_dt <= t_new:
            ts = k_next * sample_dt
            sample_t, sample_y = _grow(sample_t, sample_y, ns)
            sample_t[ns] = ts
            if ts == t_new:
                sample_y[ns] = ynew
            else:
                _dense(y, K, h_done, (ts - t) / h_done, tmp)
                sample_y[ns] = tmp
            ns += 1
            k_next += 1
        if landed and sample_t[ns - 1] != t_new:
            sample_t, sample_y = _grow(sample_t, sample_y, ns)
            sample_t[ns] = t_new
            sample_y[ns] = ynew
            ns += 1
        t = t_new
        for i in range(n):
            y[i] = ynew[i]
            f0[i] = K[6, i]
        h = h_done * factor if not landed else h
        if landed:
            event_t[ki] = t
            event_y[ki] = y
            ki += 1
            if ki == nt:
                return DONE, t, y, event_t, event_y, ki, sample_t, sample_y, ns, nfev, margin, t
        g_prev = _mach(p, y[0]) - targets[ki]
        if not tight and margin > 1e-5 * abs(aux[7]):
            ck_t, ck_h, ck_ns, ck_k, ck_ki = t, h, ns, k_next, ki
            for i in range(n):
                ck_y[i] = y[i]
                ck_f[i] = f0[i]


@njit(cache=True)
def _margin_at(p, t, y, work, tmp, aux):
    rates(p, t, y, work, tmp, aux)
    return aux[11]


@njit(cache=True)
def histories(p, times, states):
    """:data:`AUX` at each sampled (t, state), as an array (n, N_AUX).

    Parameters
    ----------
    p : AscentModel
        The model.
    times : ndarray (n,)
        Times [s].
    states : ndarray (n, 4)
        States (V, nu, m, x).
    """
    n = times.shape[0]
    out = np.empty((n, N_AUX))
    work = np.empty(max(p.polar.cd.shape[1], 3))
    f = np.empty(states.shape[1])
    for j in range(n):
        rates(p, times[j], states[j], work, f, out[j])
    return out


@njit(cache=True)
def initial_alpha(p, V, nu, m, rho, hs, mach, lo, hi, n_grid):
    """Alpha [deg] and T [N] of the initial condition: eq (15') for T(alpha) and eq (2) with nu' = 0.

    The first sign change of nu'(alpha) on an ``n_grid``-point grid over [lo, hi] deg, refined by
    bisection to the last bit. Returns ``(alpha_deg, thrust_N, found)``.

    Parameters
    ----------
    p : AscentModel
        The model (its T_I is not used).
    V, nu, m, rho, hs, mach : float
        Initial speed, flight-path angle [rad], mass, density, scale height and Mach number.
    lo, hi : float
        Search interval [deg].
    n_grid : int
        Grid points.
    """
    need = m * (p.Q / (rho * hs) + p.g) * math.sin(nu)
    a_prev = lo
    f_prev = _initial_residual(p, V, nu, m, need, mach, lo)
    for j in range(1, n_grid):
        a = lo + (hi - lo) * j / (n_grid - 1)
        f = _initial_residual(p, V, nu, m, need, mach, a)
        if (f > 0.0) != (f_prev > 0.0) or f == 0.0:
            x0, x1, f0 = a_prev, a, f_prev
            while True:
                xm = 0.5 * (x0 + x1)
                if xm <= x0 or xm >= x1:
                    break
                fm = _initial_residual(p, V, nu, m, need, mach, xm)
                if fm == 0.0:
                    x0 = x1 = xm
                    break
                if (fm > 0.0) == (f0 > 0.0):
                    x0, f0 = xm, fm
                else:
                    x1 = xm
            a = (
                x0
                if abs(_initial_residual(p, V, nu, m, need, mach, x0))
                <= abs(_initial_residual(p, V, nu, m, need, mach, x1))
                else x1
            )
            return a, _initial_thrust(p, need, mach, a), True
        a_prev, f_prev = a, f
    return lo, 0.0, False


@njit(cache=True)
def _initial_thrust(p, need, mach, a_deg):
    CD, _ = polar(p.polar, mach, a_deg)
    return (need + p.Q * p.S * CD) / math.cos(a_deg * DEG)


@njit(cache=True)
def _initial_residual(p, V, nu, m, need, mach, a_deg):
    CD, CL = polar(p.polar, mach, a_deg)
    T = (need + p.Q * p.S * CD) / math.cos(a_deg * DEG)
    return point_mass_rates(T, a_deg * DEG, CD, CL, 1.0, V, nu, m, p.Q, p.S, p.g, p.R)[1]
