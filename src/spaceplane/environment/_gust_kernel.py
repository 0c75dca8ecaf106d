"""Compiled (numba) step of the MIL-F-8785C gust shaping filters; the forms, their sources and the
friendly layer are in :mod:`spaceplane.environment.gust_filters`.

Two plain arrays describe the filters (:func:`~spaceplane.environment.gust_filters.gust_filter_parameters`):

``table`` (n, 7)
    altitude [m], sigma_u, sigma_v, sigma_w [m/s], L_u, L_v, L_w [m] (increasing altitude).
``coef`` (4, N_COEF)
    one row per axis u, v, w, p: its order (0 for an axis left out), its offset in the state, the
    span b, the poles, Putzer's matrices A0 - l1 I and (A0 - l1 I)(A0 - l2 I), the unit state
    covariance P0 and its (lower) Cholesky factor, the output row C0 (layout: the ``C_*`` constants).

A run's filter state is ``n_states`` floats (axes u, v, w, p one after another), anywhere in a float
array (offset ``at``); a step's noise likewise (offset ``start``). No global random state.

Speed: each array argument of a call, inlined or not, and each
array view costs tens of ns in reference counting, so the step takes two arrays and indexes them.
"""

from __future__ import annotations

import math

import numpy as np

from spaceplane.kernels.cachedir import njit

# No fastmath, as the §6 kernel: runs must be bit-identical wherever they execute.
MAX_ORDER = 3
C_ORDER, C_OFFSET, C_SPAN, C_POLES = 0, 1, 2, 3
C_PUTZER1 = C_POLES + MAX_ORDER
C_PUTZER2 = C_PUTZER1 + MAX_ORDER * MAX_ORDER
C_COV = C_PUTZER2 + MAX_ORDER * MAX_ORDER
C_CHOL = C_COV + MAX_ORDER * MAX_ORDER
C_OUT = C_CHOL + MAX_ORDER * MAX_ORDER
N_COEF = C_OUT + MAX_ORDER
# scratch of one axis step: Phi, Qd, U (row-major 3 x 3) and the new state
W_PHI, W_Q, W_U, W_X = 0, 9, 18, 27
N_WORK = 30


@njit(cache=True, error_model="numpy", inline="always")
def _bracket(table, x):
    """Row index and fraction of altitude ``x`` in ``table[:, 0]`` (held at both ends)."""
    n = table.shape[0]
    if x <= table[0, 0]:
        return 0, 0.0
    if x >= table[n - 1, 0]:
        return n - 2, 1.0
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if table[mid, 0] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - table[lo, 0]) / (table[lo + 1, 0] - table[lo, 0])


@njit(cache=True, error_model="numpy", inline="always")
def _axis_rms_length(k, table, coef, i, f):
    """rms K and filter length l of axis k (0 u, 1 v, 2 w, 3 p) at the altitude of table row i + f."""
    c = 3 if k == 3 else k + 1
    sig = table[i, c] + f * (table[i + 1, c] - table[i, c])
    scl = table[i, c + 3] + f * (table[i + 1, c + 3] - table[i, c + 3])
    if k < 3:
        return sig, scl
    b = coef[k, C_SPAN]
    # sigma_p^2 = (sigma_w^2 / L_w) 0.8 (pi L_w / 4b)^(1/3) pi^2 / (8 b); l = 4b / pi
    rms = sig * math.sqrt(0.8 / scl * (math.pi * scl / (4.0 * b)) ** (1.0 / 3.0) * math.pi**2 / (8.0 * b))
    return rms, 4.0 * b / math.pi


@njit(cache=True, error_model="numpy", inline="always")
def _exp_divided_differences(coef, k, n, h):
    """Divided differences of exp(lambda h) over the poles of axis k (equal ones adjacent): Putzer's
    coefficients of exp(A0 h) = d1 I + d2 (A0 - l1 I) + d3 (A0 - l1 I)(A0 - l2 I)."""
    l1 = coef[k, C_POLES]
    e1 = math.exp(l1 * h)
    d2 = 0.0
    d3 = 0.0
    if n > 1:
        g = coef[k, C_POLES + 1] - l1
        d2 = h * e1 if g == 0.0 else e1 * math.expm1(g * h) / g
    if n > 2:
        e2 = math.exp(coef[k, C_POLES + 1] * h)
        g = coef[k, C_POLES + 2] - coef[k, C_POLES + 1]
        d23 = h * e2 if g == 0.0 else e2 * math.expm1(g * h) / g
        w = coef[k, C_POLES + 2] - l1
        d3 = 0.5 * h * h * e1 if w == 0.0 else (d23 - d2) / w
    return e1, d2, d3


@njit(cache=True, error_model="numpy", inline="always")
def _output(k, state, at, table, coef, i, f):
    n = int(coef[k, C_ORDER])
    if n == 0:
        return 0.0
    o = at + int(coef[k, C_OFFSET])
    rms, _ = _axis_rms_length(k, table, coef, i, f)
    s = 0.0
    for i in range(n):
        s += coef[k, C_OUT + i] * state[o + i]
    return rms * s


@njit(cache=True, error_model="numpy", inline="always")
def _advance_axis(k, state, at, noise, start, V, row, frac, dt, table, coef, work, reuse):
    """Exact discretisation of axis k over dt (V, l frozen at the step start); returns the gust at
    the step start and writes the state at the step end. work: 30 floats of scratch
    (Phi, Qd, its factor U, row-major 3 x 3 each, and the new state); with ``reuse``, Phi and U
    are those left in it by the previous axis (w after v: the same filter and length)."""
    n = int(coef[k, C_ORDER])
    if n == 0:
        return 0.0
    o = at + int(coef[k, C_OFFSET])
    z = start + int(coef[k, C_OFFSET])
    rms, length = _axis_rms_length(k, table, coef, row, frac)
    out = 0.0
    for i in range(n):
        out += coef[k, C_OUT + i] * state[o + i]
    if n == 1:
        d1, d2, d3 = _exp_divided_differences(coef, k, n, V * dt / length)
        q = coef[k, C_COV] * (1.0 - d1 * d1)
        state[o] = d1 * state[o] + (math.sqrt(q) if q > 0.0 else 0.0) * noise[z]
        return rms * out
    if not reuse:
        _transition(k, coef, n, V * dt / length, work)
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += work[W_PHI + MAX_ORDER * i + j] * state[o + j]
        for j in range(i, n):
            s += work[W_U + MAX_ORDER * i + j] * noise[z + j]
        work[W_X + i] = s
    for i in range(n):
        state[o + i] = work[W_X + i]
    return rms * out


@njit(cache=True, error_model="numpy", inline="always")
def _transition(k, coef, n, h, work):
    """Phi = exp(A0 h) and the factor U of Qd (Qd = U U^T) of axis k into ``work``."""
    d1, d2, d3 = _exp_divided_differences(coef, k, n, h)
    # Phi = d1 I + d2 M1 + d3 M2
    for i in range(n):
        for j in range(n):
            m = MAX_ORDER * i + j
            work[W_PHI + MAX_ORDER * i + j] = d2 * coef[k, C_PUTZER1 + m] + d3 * coef[k, C_PUTZER2 + m]
        work[W_PHI + MAX_ORDER * i + i] += d1
    # Qd = P0 - Phi P0 Phi^T: the stationary covariance is that of the unit filter, whatever V and l
    for i in range(n):
        for j in range(i + 1):
            s = 0.0
            for a in range(n):
                pa = 0.0
                for c in range(n):
                    pa += coef[k, C_COV + MAX_ORDER * a + c] * work[W_PHI + MAX_ORDER * j + c]
                s += work[W_PHI + MAX_ORDER * i + a] * pa
            work[W_Q + MAX_ORDER * i + j] = coef[k, C_COV + MAX_ORDER * i + j] - s
    # Qd = U U^T, U upper triangular (Cholesky from the last state, which the noise drives directly:
    # Qd's diagonal goes as h^5, h^3, h from the first state to the last, and a pivot lost to
    # rounding, taken as zero, then drops only the smallest terms)
    for j in range(n - 1, -1, -1):
        s = work[W_Q + MAX_ORDER * j + j]
        for c in range(j + 1, n):
            s -= work[W_U + MAX_ORDER * j + c] * work[W_U + MAX_ORDER * j + c]
        d = math.sqrt(s) if s > 0.0 else 0.0
        work[W_U + MAX_ORDER * j + j] = d
        for i in range(j):
            s = work[W_Q + MAX_ORDER * j + i]
            for c in range(j + 1, n):
                s -= work[W_U + MAX_ORDER * i + c] * work[W_U + MAX_ORDER * j + c]
            work[W_U + MAX_ORDER * i + j] = s / d if d > 0.0 else 0.0


@njit(cache=True, error_model="numpy", inline="always")
def init_gusts(state, noise, coef, at=0, start=0):
    """Start the filters in their stationary distribution: x = chol(P0) n per axis.

    Parameters
    ----------
    state : ndarray
        Written: state[at : at + n_states].
    noise : ndarray
        Standard normals noise[start : start + n_states] (row 0 of ``gust_noise``).
    coef : ndarray (4, N_COEF)
        From ``gust_filter_parameters``.
    at, start : int
        Offsets of the filter states in ``state`` and of this draw in ``noise``.
    """
    for k in range(4):
        o = at + int(coef[k, C_OFFSET])
        z = start + int(coef[k, C_OFFSET])
        for i in range(int(coef[k, C_ORDER])):
            s = 0.0
            for j in range(i + 1):
                s += coef[k, C_CHOL + MAX_ORDER * i + j] * noise[z + j]
            state[o + i] = s
    return state


@njit(cache=True, error_model="numpy", inline="always")
def gust_outputs(state, h, table, coef, at=0):
    """The gusts (u_g, v_g, w_g [m/s], p_g [rad/s]) of the filter state at altitude h [m].

    Parameters
    ----------
    state : ndarray
        Filter states at state[at : at + n_states].
    h : float
        Altitude [m] (intensity and, for p, L_w).
    table, coef : ndarray
        From ``gust_filter_parameters``.
    at : int
        Offset of the filter states in ``state``.
    """
    i, f = _bracket(table, h)
    return (
        _output(0, state, at, table, coef, i, f),
        _output(1, state, at, table, coef, i, f),
        _output(2, state, at, table, coef, i, f),
        _output(3, state, at, table, coef, i, f),
    )


@njit(cache=True, error_model="numpy", inline="always")
def advance_gusts(state, V, h, dt, noise, table, coef, at=0, start=0):
    """One step of every gust filter: returns (u_g, v_g, w_g, p_g) at the step start.

    :func:`advance_gusts_work` with scratch of its own; a kernel that steps the filters in a loop
    allocates the scratch once and calls that instead (an allocation per step cost the 6-DOF
    ascent a sixth of its time). The arguments are those of :func:`advance_gusts_work` less ``work``.
    """
    return advance_gusts_work(state, np.empty(N_WORK), V, h, dt, noise, table, coef, at, start)


@njit(cache=True, error_model="numpy", inline="always")
def advance_gusts_work(state, work, V, h, dt, noise, table, coef, at=0, start=0):
    """One step of every gust filter with the caller's scratch: returns (u_g, v_g, w_g, p_g) at the step start.

    The state (updated in place) is advanced by the exact discretisation over ``dt`` with the
    airspeed and the altitude's scale lengths frozen at the step start; the gusts returned are
    those of the state on entry, for a kernel to hold over the step (or, with
    :func:`gust_outputs` at the step end, to interpolate).

    Parameters
    ----------
    state : ndarray
        Filter states at state[at : at + n_states] (from :func:`init_gusts`), updated in place.
    work : ndarray (N_WORK,)
        Scratch, overwritten (its content on entry is not read).
    V : float
        Airspeed [m/s] (Taylor's frozen field: the filters run at V / l).
    h : float
        Altitude [m].
    dt : float
        Step [s]; any positive value (the discretisation is exact).
    noise : ndarray
        This step's standard normals at noise[start : start + n_states], from the run's Generator.
    table, coef : ndarray
        From ``gust_filter_parameters``.
    at, start : int
        Offsets of the filter states in ``state`` and of this step's draw in ``noise``.
    """
    i, f = _bracket(table, h)
    # v and w have the same filter; above 2000 ft (L_v = L_w) the same transition too
    same = coef[1, C_ORDER] > 0 and table[i, 5] == table[i, 6] and table[i + 1, 5] == table[i + 1, 6]
    # one call site in a loop: a kernel that inlines this function holds one copy of the axis code
    u = v = w = p = 0.0
    for k in range(4):
        g = _advance_axis(k, state, at, noise, start, V, i, f, dt, table, coef, work, same and k == 2)
        if k == 0:
            u = g
        elif k == 1:
            v = g
        elif k == 2:
            w = g
        else:
            p = g
    return u, v, w, p


@njit(cache=True, error_model="numpy")
def fly_gusts(V, h, dt, noise, table, coef):
    """The gusts along a given flight: V[k], h[k] over steps dt[k]; noise from ``gust_noise``.

    Returns (len(V) + 1, 4): u_g, v_g, w_g, p_g at the start of each step, then at the end.

    Parameters
    ----------
    V, h, dt : ndarray (n,)
        Airspeed [m/s], altitude [m] and step [s] of each step.
    noise : ndarray (n + 1, n_states)
        C-contiguous standard normals.
    table, coef : ndarray
        From ``gust_filter_parameters``.
    """
    n = V.shape[0]
    m = noise.shape[1]
    flat = noise.reshape(-1)
    out = np.zeros((n + 1, 4))
    state = np.zeros(m)
    work = np.empty(N_WORK)
    init_gusts(state, flat, coef, 0, 0)
    for k in range(n):
        out[k, 0], out[k, 1], out[k, 2], out[k, 3] = advance_gusts_work(
            state, work, V[k], h[k], dt[k], flat, table, coef, 0, (k + 1) * m
        )
    out[n, 0], out[n, 1], out[n, 2], out[n, 3] = gust_outputs(state, h[n - 1] if n > 0 else 0.0, table, coef, 0)
    return out
