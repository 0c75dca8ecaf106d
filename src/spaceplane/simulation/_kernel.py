"""Compiled (numba) kernel of the §6 ascent: fixed-step RK4 over a batch of runs.

Named arrays in, plain arrays out; the friendly layer is :mod:`spaceplane.simulation.ascent`.
One call advances every run of a batch (``prange`` over runs, so a batch uses every core); each
run is independent and reads only its own rows, so results do not depend on batch size.

The point-mass equations (38)-(40), the polar and the thrust ramp (eq 14) are those of
:mod:`spaceplane.kernels.pointmass`, which the constant-Q ascent and the Q-loop model use too;
this module adds the perturbation equations (35), the Q controller, the gusts and the integrator.

State per run (9): V0, nu0, m, h, x (ground distance), d_alpha, d_q, d_u, d_theta.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import prange

from spaceplane.kernels.cachedir import njit
from spaceplane.kernels.pointmass import PolarTable, cell, point_mass_rates, point_mass_rates_sc, polar, ramped_thrust
from spaceplane.kernels.stepping import (
    GO_ON,
    LOST_ALPHA_RAD,
    LOST_H_M,
    LOST_Q_RADPS,
    REACHED,
    end_of_step_start,
    rk4_step,
)

N_STATE = 9
#: What every run shares: Q0 [Pa], S [m^2], g [m/s^2], R [m], the ramp duration [s] of eq (14),
#: the polar (the fields of :class:`~spaceplane.kernels.pointmass.PolarTable`: numba's parallel
#: loops take flat tuples only), the design Mach numbers of eq
#: (35)'s matrices, the Mach numbers of K(M), the feed-forward alpha(M) [rad] on a uniform Mach grid
#: (first Mach, spacing), the uniform altitude table (first altitude, spacing; rows log rho, a,
#: sigma_w, thrust and Isp altitude factors), the uniform Mach table (first Mach, spacing; rows
#: the thrust and Isp Mach factors) and the point mass's angle of attack (0: eqs 38-39 as printed,
#: alpha and alpha*; 1: alpha_c at the reference state, the perturbations entering through eqs
#: 43-44 only).
SimulationModel = namedtuple(
    "SimulationModel",
    "Q0 S g R ramp_s polar_mach polar_cd polar_cl design_mach q_mach "
    "ff_m0 ff_dm ff_alpha atm_h0 atm_dh atm mach_m0 mach_dm mach_table "
    "pm_at_alpha_c",
)
#: Per run (first axis R): the initial state (R, 9), the initial thrust T_I [N], the drag and
#: maximum-thrust factors, eq (35)'s A (R, n, 4, 4), b and c (R, n, 4), the gains (K1, K2) (R, n, 2)
#: and K(M) [deg/kPa] (R, nq), the frozen-gust normals (R, cells) and the unit gust field (R, nx).
BatchRuns = namedtuple("BatchRuns", "y0 initial_thrust drag_scale thrust_scale A b c K q_gain gust_z gust_field")
#: Integration: RK4 step [s], time limit [s], final Mach, record every n steps, rows recorded,
#: gust model (0 none, 1 the paper's frozen gust, 2 a spectral field), frozen-gust cell [m], field spacing [m].
Stepping = namedtuple("Stepping", "dt t_max mach_final record_every n_record gust_mode cell_m field_dx")

# indices of the recorded variables
REC_NAMES = (
    "time_s",
    "V_mps",
    "gamma_deg",
    "mach",
    "alpha_deg",
    "alpha_c_deg",
    "h_m",
    "downrange_m",
    "alpha_turb_deg",
    "elevator_deg",
    "dynamic_pressure_Pa",
    "d_u_mps",
    "d_theta_deg",
    "d_alpha_deg",
    "d_q_degps",
    "mass_kg",
    "thrust_N",
)
N_REC = len(REC_NAMES)
# summary columns
SUM_NAMES = (
    "final_time_s",
    "final_mach",
    "max_abs_elevator_deg",
    "max_abs_q_deviation_percent",
    "max_abs_alpha_turb_deg",
    "max_abs_d_alpha_deg",
    "completed",
)
N_SUM = len(SUM_NAMES)
DEG = math.pi / 180.0
# No fastmath: with it, a freshly compiled kernel and the same kernel loaded from numba's cache
# gave results differing in the last bits (seen across Dask workers), and runs must be identical
# wherever they execute.


@njit(cache=True, error_model="numpy", inline="always")
def _uniform_cell(x0, dx, n, x):
    """Cell index and fraction of ``x`` on the uniform grid x0 + k dx, k < n (clamped to the ends)."""
    u = (x - x0) / dx
    if u < 0.0:
        u = 0.0
    if u > n - 1.000001:
        u = n - 1.000001
    i = int(u)
    return i, u - i


@njit(cache=True, error_model="numpy", inline="always")
def _atmos(atm_h0, atm_dh, atm, h):
    """From the uniform altitude table ``atm`` (rows: log rho, a, sigma_w, thrust and Isp altitude
    factors): density, speed of sound, gust intensity, A(h) of eq (12), C(h) of eq (13)."""
    i, f = _uniform_cell(atm_h0, atm_dh, atm.shape[1], h)
    rho = math.exp(atm[0, i] + f * (atm[0, i + 1] - atm[0, i]))
    a = atm[1, i] + f * (atm[1, i + 1] - atm[1, i])
    sig = atm[2, i] + f * (atm[2, i + 1] - atm[2, i])
    th = atm[3, i] + f * (atm[3, i + 1] - atm[3, i])
    ih = atm[4, i] + f * (atm[4, i + 1] - atm[4, i])
    return rho, a, sig, th, ih


@njit(cache=True, error_model="numpy", inline="always")
def _lerp_uniform(x0, dx, table, x):
    """Linear interpolation in a table on a uniform grid (held constant outside it)."""
    if table.shape[0] == 1:
        return table[0]
    i, f = _uniform_cell(x0, dx, table.shape[0], x)
    return table[i] + f * (table[i + 1] - table[i])


@njit(cache=True, error_model="numpy", inline="always")
def _machtab(m0, dm, mtab, mach):
    """The Mach factors B(M) of eq (12) and D(M) of eq (13) from their uniform table."""
    i, f = _uniform_cell(m0, dm, mtab.shape[1], mach)
    return mtab[0, i] + f * (mtab[0, i + 1] - mtab[0, i]), mtab[1, i] + f * (mtab[1, i + 1] - mtab[1, i])


@njit(cache=True, error_model="numpy", inline="always")
def _schedule(r, runs, design_mach, mach, Ast, bst, cst, kst):
    """Eq (35)'s matrices and eq (22)'s gains of run r at ``mach`` (linear in Mach, clamped)."""
    im, wm = cell(design_mach, mach)
    one = design_mach.shape[0] == 1
    A, b, c, K = runs.A, runs.b, runs.c, runs.K
    for i in range(4):
        for j in range(4):
            Ast[i, j] = A[r, 0, i, j] if one else A[r, im, i, j] + wm * (A[r, im + 1, i, j] - A[r, im, i, j])
        bst[i] = b[r, 0, i] if one else b[r, im, i] + wm * (b[r, im + 1, i] - b[r, im, i])
        cst[i] = c[r, 0, i] if one else c[r, im, i] + wm * (c[r, im + 1, i] - c[r, im, i])
    kst[0] = K[r, 0, 0] if one else K[r, im, 0] + wm * (K[r, im + 1, 0] - K[r, im, 0])
    kst[1] = K[r, 0, 1] if one else K[r, im, 1] + wm * (K[r, im + 1, 1] - K[r, im, 1])


@njit(cache=True, error_model="numpy", inline="always")
def _rates(t, y, dat_alpha_turb, r, Ast, bst, cst, kst, mod, runs, out, aux):
    """Derivatives of one run's state; ``aux`` receives the recorded algebraic variables.

    The perturbation matrices ``Ast, bst, cst`` and gains ``kst`` are those of the step start (they
    change with Mach by a few 1e-4 per step); everything of the point-mass motion is evaluated here.
    """
    V0, nu0, m, h = y[0], y[1], y[2], y[3]
    da, dq, du, dth = y[5], y[6], y[7], y[8]
    rho, a_snd, _, thr_h, isp_h = _atmos(mod.atm_h0, mod.atm_dh, mod.atm, h)
    # eqs (41)-(44), (8): alpha_c = K(M) (Q - Q0) + alpha_ff(M) (eq A3-1; alpha_ff is eq 33's
    # alpha(M = 1.33) or the reference ascent's alpha at the current Mach number). The Mach number
    # of the table lookups uses V0 + du (cos(alpha) = 1 there: a relative error below 1e-3 of du/V);
    # V and Q then follow exactly from eq (44) and eq (8).
    mach_l = (V0 + du) / a_snd
    q_gain = runs.q_gain
    iq, wq = cell(mod.q_mach, mach_l)
    Kq = (q_gain[r, iq] + wq * (q_gain[r, iq + 1] - q_gain[r, iq])) if mod.q_mach.shape[0] > 1 else q_gain[r, 0]
    a_ff = _lerp_uniform(mod.ff_m0, mod.ff_dm, mod.ff_alpha, mach_l)
    kq = Kq * DEG / 1000.0
    V = V0 + du
    alpha = 0.0
    ca = 1.0
    cac = 1.0  # cos(alpha_c), for the point mass at alpha_c below
    for _ in range(2):
        alpha = kq * (0.5 * rho * V * V - mod.Q0) + a_ff + da
        ca = math.cos(alpha)
        if mod.pm_at_alpha_c > 0.5:
            cac = math.cos(alpha - da)
            V = (V0 * cac + du) / ca
        else:
            V = V0 + du / ca
    Q = 0.5 * rho * V * V
    mach = V / a_snd
    alpha_c = alpha - da
    alpha_star = alpha + dat_alpha_turb  # eq (42)
    nu = nu0 + dth - da  # eq (43)
    # thrust: eq (14) ramp, then maximum; eqs (12)-(13) are products of an altitude factor and a
    # Mach factor, each tabulated on a fine uniform grid
    thr_m, isp_m = _machtab(mod.mach_m0, mod.mach_dm, mod.mach_table, mach)
    T = ramped_thrust(t, mod.ramp_s, runs.initial_thrust[r], runs.thrust_scale[r] * thr_h * thr_m)
    # polar (Table 1) at the aerodynamic angle of attack alpha* (eq 42), held constant below the
    # first Mach point; eqs (38), (39), (40), (4). As printed, the thrust acts at alpha and the
    # airloads at alpha*: the perturbation lift and drag of d_alpha and d_alpha_turb then act on
    # nu and V twice, once here and once through eq (35)'s d_theta - d_alpha and d_u (eqs 43-44).
    # With pm_at_alpha_c the point mass flies the reference at alpha_c and the reference state (V0,
    # nu0, rho V0^2 / 2; the altitude is the flown one, which eq 35 lacks) and they act once; V
    # comes from u and alpha exactly, (V0 cos alpha_c + d_u) / cos alpha (eq 44 lacks V0 tan(alpha_c) d_alpha).
    if mod.pm_at_alpha_c > 0.5:
        CD, CL = polar(PolarTable(mod.polar_mach, mod.polar_cd, mod.polar_cl), mach, alpha_c / DEG)
        # the loop's last cos(alpha - da) is cos(alpha_c): passed on, not evaluated again
        Vd, nud, md, _, _ = point_mass_rates_sc(
            T,
            np.sin(alpha_c),
            cac,
            CD * runs.drag_scale[r],
            CL,
            isp_h * isp_m,
            V0,
            np.sin(nu0),
            np.cos(nu0),
            m,
            0.5 * rho * V0 * V0,
            mod.S,
            mod.g,
            mod.R,
        )
        hd, xd = V * math.sin(nu), V * math.cos(nu)
    else:
        CD, CL = polar(PolarTable(mod.polar_mach, mod.polar_cd, mod.polar_cl), mach, alpha_star / DEG)
        Vd, nud, md, hd, xd = point_mass_rates(
            T, alpha, CD * runs.drag_scale[r], CL, isp_h * isp_m, V, nu, m, Q, mod.S, mod.g, mod.R
        )
    out[0], out[1], out[2], out[3], out[4] = Vd, nud, md, hd, xd
    # eq (35) with eq (22)
    de = kst[0] * da + kst[1] * dq
    for i in range(4):
        out[5 + i] = (
            Ast[i, 0] * da + Ast[i, 1] * dq + Ast[i, 2] * du + Ast[i, 3] * dth + bst[i] * de + cst[i] * dat_alpha_turb
        )
    aux[0] = mach
    aux[1] = alpha
    aux[2] = alpha_c
    aux[3] = de
    aux[4] = Q
    aux[5] = T
    aux[6] = V
    aux[7] = nu


@njit(cache=True, error_model="numpy", inline="always")
def _gust(mode, y, r, V, gust_z, cell_m, field, field_dx, sigma):
    """Disturbing angle of attack (eq 34) for run r at the state y (zero-order hold per step)."""
    if mode == 0:
        return 0.0
    x = y[4]
    if mode == 1:
        k = int(x / cell_m)
        if k >= gust_z.shape[1]:
            k = gust_z.shape[1] - 1
        return sigma * gust_z[r, k] / V
    n = field.shape[1]
    u = x / field_dx
    i = int(u)
    f = u - i
    i0 = i % n
    i1 = (i + 1) % n
    return sigma * ((1.0 - f) * field[r, i0] + f * field[r, i1]) / V


@njit(cache=True, error_model="numpy", _nrt=False)
def _fly_run(r, mod, runs, stepping, y, kk, tmp, aux, Ast, bst, cst, kst, summary, history, n_rec):
    """Run ``r`` of :func:`simulate_batch` from its state ``y`` (advanced in place), into its rows of
    ``summary``, ``history`` and ``n_rec``; ``kk`` ... ``kst``: its scratch.

    Compiled without numba's reference counting (``_nrt=False``): it allocates nothing (the caller
    makes the run's arrays), so the stages bind their arrays without atomic count updates.
    """
    dt, t_max, mach_final = stepping.dt, stepping.t_max, stepping.mach_final
    record_every, n_record = stepping.record_every, stepping.n_record
    atm_h0, atm_dh, atm = mod.atm_h0, mod.atm_dh, mod.atm
    Q0 = mod.Q0
    t = 0.0
    step = 0
    max_de = 0.0
    max_dq = 0.0
    max_at = 0.0
    max_da = 0.0
    done = 0.0
    prev_mach, prev_t = 0.0, 0.0
    stop = False
    while t < t_max and not stop:
        # gust held over the step, evaluated at the step start (eq 34); matrices of eq (35) too
        # (intensity and speed of sound only: no density needed here)
        ih, fh = _uniform_cell(atm_h0, atm_dh, atm.shape[1], y[3])
        sig = atm[2, ih] + fh * (atm[2, ih + 1] - atm[2, ih])
        a_snd = atm[1, ih] + fh * (atm[1, ih + 1] - atm[1, ih])
        V_est = y[0] + y[7]  # cos(alpha) ~ 1: the gust's 1/V to 1e-3 of du/V
        at = _gust(
            stepping.gust_mode, y, r, V_est, runs.gust_z, stepping.cell_m, runs.gust_field, stepping.field_dx, sig
        )
        _schedule(r, runs, mod.design_mach, V_est / a_snd, Ast, bst, cst, kst)
        # classical RK4; one call site of the right-hand side
        for sg in range(4):
            if sg == 0:
                ts = t
                for i in range(N_STATE):
                    tmp[i] = y[i]
            elif sg < 3:
                ts = t + 0.5 * dt
                for i in range(N_STATE):
                    tmp[i] = y[i] + 0.5 * dt * kk[sg - 1, i]
            else:
                ts = t + dt
                for i in range(N_STATE):
                    tmp[i] = y[i] + dt * kk[2, i]
            _rates(ts, tmp, at, r, Ast, bst, cst, kst, mod, runs, kk[sg], aux)
            if sg > 0:
                continue
            # record and summarise at the step start
            mach = aux[0]
            de_deg = aux[3] / DEG
            dq_pct = abs(aux[4] - Q0) / Q0 * 100.0
            if abs(de_deg) > max_de:
                max_de = abs(de_deg)
            if dq_pct > max_dq:
                max_dq = dq_pct
            if abs(at) / DEG > max_at:
                max_at = abs(at) / DEG
            if abs(y[5]) / DEG > max_da:
                max_da = abs(y[5]) / DEG
            if step % record_every == 0 and n_rec[r] < n_record:
                j = n_rec[r]
                row = history[r, j]
                row[0] = t
                row[1] = aux[6]
                row[2] = aux[7] / DEG
                row[3] = mach
                row[4] = aux[1] / DEG
                row[5] = aux[2] / DEG
                row[6] = y[3]
                row[7] = y[4]
                row[8] = at / DEG
                row[9] = de_deg
                row[10] = aux[4]
                row[11] = y[7]
                row[12] = y[8] / DEG
                row[13] = y[5] / DEG
                row[14] = y[6] / DEG
                row[15] = y[2]
                row[16] = aux[5]
                n_rec[r] = j + 1
            lost = not (
                abs(y[5]) < LOST_ALPHA_RAD and abs(y[6]) < LOST_Q_RADPS and y[3] > LOST_H_M and math.isfinite(y[0])
            )
            end, t_end, m_end = end_of_step_start(mach, mach_final, t, step, lost, prev_mach, prev_t)
            prev_mach, prev_t = mach, t  # for the next step's crossing
            if end != GO_ON:
                summary[r, 0] = t_end
                summary[r, 1] = m_end
                done = 1.0 if end == REACHED else 0.0
                stop = True
                break
        if stop:
            break
        t, step = rk4_step(y, kk, t, dt, step, N_STATE)
    if done == 0.0 and summary[r, 0] == 0.0:
        summary[r, 0] = t
    summary[r, 2] = max_de
    summary[r, 3] = max_dq
    summary[r, 4] = max_at
    summary[r, 5] = max_da
    summary[r, 6] = done


@njit(cache=True, parallel=True, error_model="numpy")
def simulate_batch(mod, runs, stepping):
    """Integrate every run of the batch with classical RK4 at step ``stepping.dt`` until Mach ``stepping.mach_final``.

    Returns (summary (R, N_SUM), history (R, n_record, N_REC), n_recorded (R,)).

    Parameters
    ----------
    mod : SimulationModel
        What every run shares.
    runs : BatchRuns
        Per-run arrays.
    stepping : Stepping
        Integration and gust settings.
    """
    y0 = runs.y0
    R = y0.shape[0]
    n_record = stepping.n_record
    summary = np.zeros((R, N_SUM))
    history = np.full((R, n_record, N_REC), np.nan)
    n_rec = np.zeros(R, dtype=np.int64)
    for r in prange(R):
        y = y0[r].copy()
        kk = np.zeros((4, N_STATE))
        tmp = np.zeros(N_STATE)
        aux = np.zeros(8)
        Ast = np.zeros((4, 4))
        bst = np.zeros(4)
        cst = np.zeros(4)
        kst = np.zeros(2)
        _fly_run(r, mod, runs, stepping, y, kk, tmp, aux, Ast, bst, cst, kst, summary, history, n_rec)
    return summary, history, n_rec
