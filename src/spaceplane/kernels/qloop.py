"""The point-mass model of the Q loop (App. 3), compiled: eqs (1), (2), (3) in (V, nu, Q) and its Jacobian.

The rates are those of :mod:`spaceplane.kernels.pointmass` (the ascent's and the simulation's
equations), written for complex arguments, so the Jacobian is the complex step of the same code:
``df/dx_j = Im f(x + i h e_j) / h``, exact to rounding (no truncation error, no cancellation).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from spaceplane.kernels.cachedir import njit
from spaceplane.kernels.pointmass import (
    dynamic_pressure_rate,
    flight_state,
    point_mass_rates,
    polar,
    separable_rational,
)

__all__ = ["DEG", "QLoopModel", "q_loop_rates", "q_loop_jacobian"]

DEG = math.pi / 180.0

QLoopModel = namedtuple("QLoopModel", "mass S g R mach thrust scale_height moving_thrust moving_mach polar engine atm")
QLoopModel.__doc__ = """The reference point and the model tables: mass [kg], S [m^2], g [m/s^2], R [m], the reference
Mach number, thrust [N] and scale height [m], the flags ``moving_thrust`` (eq 12's maximum
thrust follows the state, scaled to the reference thrust at the reference) and ``moving_mach``
(the polar at the state's Mach number), and the polar, engine and atmosphere tables.

Examples
--------
>>> import math
>>> import numpy as np
>>> from spaceplane.control.qcontrol import reference_from_condition
>>> from spaceplane.kernels.pointmass import atmosphere_model, engine_model, polar_table
>>> from spaceplane.reference.conditions import flight_conditions
>>> from spaceplane.vehicles import load_vehicle
>>> v = load_vehicle()
>>> r = reference_from_condition(v, flight_conditions(v, "table").at(2.0)[0])
>>> p = QLoopModel(r.mass, r.reference_area, r.gravity, r.planet_radius, r.mach, r.thrust, r.scale_height, False,
...                False, polar_table(v.polar), engine_model(v.engine), atmosphere_model(v.atmosphere_model()))
>>> x = np.array([r.V, r.gamma, r.dynamic_pressure])
>>> V_dot = q_loop_rates(p, x, r.V, r.gamma, r.dynamic_pressure, r.alpha)[0]
>>> drag = r.CD * r.dynamic_pressure * r.reference_area     # eq (1) with the reference's thrust and CD
>>> bool(abs(V_dot - ((r.thrust * math.cos(r.alpha) - drag) / r.mass - r.gravity * math.sin(r.gamma))) < 1e-9)
True
"""


@njit(cache=True)
def q_loop_rates(p, x_ref, V, nu, Q, alpha):
    """Eqs (1), (2), (3) (erratum applied): (V', nu', Q') at (V, nu, Q) and angle of attack alpha [rad].

    Parameters
    ----------
    p : QLoopModel
        The model.
    x_ref : ndarray (3,)
        The reference state (V, nu, Q), where the moving thrust equals the reference thrust.
    V, nu, Q, alpha : float or complex
        State and input.
    """
    mach = p.mach + 0.0 * V
    T = p.thrust + 0.0 * V
    hs = p.scale_height + 0.0 * V
    if p.moving_thrust or p.moving_mach:
        h, _, mach_x, hs, _ = flight_state(p.atm, V, Q)
        if p.moving_mach:
            mach = mach_x
        if p.moving_thrust:
            h0, _, m0, _, _ = flight_state(p.atm, x_ref[0], x_ref[2])
            T = p.thrust * separable_rational(p.engine.thrust, h, mach_x) / separable_rational(p.engine.thrust, h0, m0)
    CD, CL = polar(p.polar, mach, alpha / DEG)
    Vdot, nudot, _, _, _ = point_mass_rates(T, alpha, CD, CL, 1.0, V, nu, p.mass, Q, p.S, p.g, p.R)
    return Vdot, nudot, dynamic_pressure_rate(V, nu, Q, hs, Vdot)


@njit(cache=True)
def q_loop_jacobian(p, x_ref, alpha):
    """A = d(V', nu', Q')/d(V, nu, Q) and b = d(V', nu', Q')/d alpha at the reference, by the complex step.

    Parameters
    ----------
    p : QLoopModel
        The model.
    x_ref : ndarray (3,)
        The reference state (V [m/s], nu [rad], Q [Pa]).
    alpha : float
        The reference angle of attack [rad].
    """
    A = np.empty((3, 3))
    b = np.empty(3)
    for j in range(4):
        h = 1e-20 * max(abs(x_ref[j]), 1.0) if j < 3 else 1e-20
        x = np.zeros(4, dtype=np.complex128)
        x[0], x[1], x[2], x[3] = x_ref[0], x_ref[1], x_ref[2], alpha
        x[j] += 1j * h
        f = q_loop_rates(p, x_ref, x[0], x[1], x[2], x[3])
        for i in range(3):
            if j < 3:
                A[i, j] = f[i].imag / h
            else:
                b[i] = f[i].imag / h
    return A, b
