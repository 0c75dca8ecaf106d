"""The constant-dynamic-pressure ascent (paper §3, eqs 1-15', Fig. 4, Table A.1).

Phase 2 of the ascent: from the initial Mach number at dynamic pressure Q (Mach 1.33, 85 kPa for
the NAL Spaceplane) to the final Mach number, with

* eqs (1), (2), (4) integrated for V, nu (flight-path angle) and m, plus the ground distance;
* Q held constant, so the altitude follows from V algebraically (eq 8 with eq 5: rho = 2Q/V^2);
* thrust ramped linearly to its maximum in ``thrust_ramp_s`` seconds (eq 14), then at its maximum;
* the angle of attack at each instant from eq (15'),
  ``m (Q/(rho h_s) + g) sin nu = T cos alpha - Q S C_D(alpha, M)``, taking the root above the drag
  minimum.

The initial angle of attack and thrust solve eqs (2) and (15') with ``nu_dot = 0`` (§3.2). The
equations and the integrator are compiled (:mod:`spaceplane.kernels.ascent`: Dormand-Prince 5(4),
landing exactly on the reference Mach numbers and the polar's Mach nodes).

**The step in alpha and CL at t = 60 s** (Fig. 4 b, f) is the model's, not an artefact. Eq (15')
makes alpha an algebraic function of the thrust and the flight-path angle nu, and nu has a fast
mode (lambda = -1.21 1/s at t = 60 s for the NAL Spaceplane). While the thrust ramps up (+12.1
kN/s), nu lags its quasi-steady value and alpha sits above its own; at the end of the ramp dT/dt
jumps to that of the maximum thrust (-5.1 kN/s, a jump of -17.9 kN/s), the lag goes, and within
3 s alpha falls from 1.585 deg to 1.444 deg (-8.9 %), CL by 9.7 %. The first-order estimate
(d alpha/d nu)(d nu'/d T) Delta(dT/dt) / lambda^2 gives 0.165 deg (:func:`ramp_end_transient`). The
drop scales with the jump of dT/dt: a 120 s ramp (jump -6.8 kN/s) gives 2.8 %; DOP853 at rtol
1e-12 flies the same values.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from spaceplane.errors import DataRangeError, TrajectoryError
from spaceplane.formatting import history_csv, short_repr
from spaceplane.kernels.ascent import (
    DONE,
    EQ15_NOT_CONVERGED,
    EQ15_NOT_CONVEX,
    LEFT_ATMOSPHERE,
    NO_SOLUTION,
    TIMEOUT,
    AscentModel,
    fly,
    histories,
    initial_alpha,
)
from spaceplane.kernels.pointmass import atmosphere_model, engine_model, polar_table

__all__ = [
    "DEG",
    "HISTORY_UNITS",
    "InitialCondition",
    "AscentPoint",
    "AscentResult",
    "ascent_model",
    "solve_initial_condition",
    "fly_ascent",
    "RampEndTransient",
    "ramp_end_transient",
]

DEG = math.pi / 180.0

#: Time histories an :class:`AscentResult` carries, with units (Fig. 4 (a)-(g)).
HISTORY_UNITS = {
    "time_s": "s",
    "mach": "-",
    "V_mps": "m/s",
    "gamma_deg": "deg",
    "alpha_deg": "deg",
    "h_m": "m",
    "mass_kg": "kg",
    "downrange_m": "m",
    "thrust_N": "N",
    "isp_s": "s",
    "acceleration_mps2": "m/s^2",
    "CL": "-",
    "CD": "-",
    "thrust_to_weight": "-",
    "drag_to_weight": "-",
    "dynamic_pressure_Pa": "Pa",
    "gamma_dot_degps": "deg/s",
}


@dataclass(frozen=True)
class InitialCondition:
    """Initial state of phase 2 (paper §3.2-3.3): h_I, V_I, alpha_I, T_I.

    Attributes
    ----------
    h_m, V_mps, alpha_deg, thrust_N, mass_kg, gamma_deg, mach : float
        The state; ``alpha_deg`` and ``thrust_N`` solve eqs (2) and (15') with nu_dot = 0.
    max_thrust_N : float
        Eq (12) at the initial point, for reference (the initial thrust must not exceed it).
    dynamic_pressure_Pa : float
        The constant Q [Pa] the initial condition (and the ascent from it) holds.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> ic = fly_ascent(load_vehicle()).initial                   # section 3.3: h_I 3057 m, V_I 462.1 m/s
    >>> round(ic.h_m), round(ic.V_mps, 1), ic.gamma_deg, ic.mass_kg
    (3057, 462.1, 3.0, 332500.0)
    """

    h_m: float
    V_mps: float
    alpha_deg: float
    thrust_N: float
    mass_kg: float
    gamma_deg: float
    mach: float
    max_thrust_N: float
    dynamic_pressure_Pa: float = float("nan")

    def __repr__(self) -> str:
        return short_repr(
            "InitialCondition",
            mach=self.mach,
            h_m=self.h_m,
            V_mps=self.V_mps,
            alpha_deg=self.alpha_deg,
            gamma_deg=self.gamma_deg,
            mass_kg=self.mass_kg,
            thrust_N=self.thrust_N,
        )

    def to_dict(self) -> dict:
        return {
            "h_m": self.h_m,
            "V_mps": self.V_mps,
            "alpha_deg": self.alpha_deg,
            "thrust_N": self.thrust_N,
            "mass_kg": self.mass_kg,
            "gamma_deg": self.gamma_deg,
            "mach": self.mach,
            "max_thrust_N": self.max_thrust_N,
            "dynamic_pressure_Pa": self.dynamic_pressure_Pa,
        }


@dataclass(frozen=True)
class AscentPoint:
    """The ascent state at one instant (e.g. a reference Mach number), SI units and degrees.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> p = fly_ascent(load_vehicle()).point_at_mach(2.0)
    >>> p.mach, round(p.V_mps, 1), round(p.h_m)                   # beside Table A.1's 700.8 m/s, 8978 m
    (2.0, 701.7, 8981)
    """

    time_s: float
    mach: float
    V_mps: float
    gamma_deg: float
    alpha_deg: float
    h_m: float
    mass_kg: float
    downrange_m: float
    thrust_N: float
    isp_s: float
    acceleration_mps2: float
    CL: float
    CD: float
    thrust_to_weight: float
    drag_to_weight: float
    dynamic_pressure_Pa: float
    gamma_dot_degps: float

    def __repr__(self) -> str:
        return short_repr(
            "AscentPoint",
            mach=self.mach,
            time_s=self.time_s,
            V_mps=self.V_mps,
            alpha_deg=self.alpha_deg,
            gamma_deg=self.gamma_deg,
            h_m=self.h_m,
            mass_kg=self.mass_kg,
            thrust_N=self.thrust_N,
        )

    def to_dict(self) -> dict:
        """The JSON form of ``spaceplane trajectory --json`` (SI units, angles in degrees)."""
        return {
            "mach": self.mach,
            "time_s": self.time_s,
            "mass_kg": self.mass_kg,
            "alpha_deg": self.alpha_deg,
            "gamma_deg": self.gamma_deg,
            "V_mps": self.V_mps,
            "h_m": self.h_m,
            "thrust_N": self.thrust_N,
            "CL": self.CL,
            "CD": self.CD,
        }


@dataclass(frozen=True)
class AscentResult:
    """Result of :func:`fly_ascent`.

    Attributes
    ----------
    initial : InitialCondition
    reference_points : tuple of AscentPoint
        The state at each reference Mach number reached, located exactly by event detection.
    final : AscentPoint
        The state at the final Mach number.
    history : Mapping[str, ndarray]
        Time histories (keys and units in :data:`HISTORY_UNITS`), sampled on the integrator's dense
        output at ``sample_dt_s`` plus every event.
    vehicle_id : str
    options : Mapping
        The options the ascent was flown with.
    n_rhs_evaluations : int
        Right-hand-side evaluations the integration took.
    atmosphere : atmosphere model or None
        The atmosphere flown in (so that users of the ascent evaluate the same one).

    Examples
    --------
    >>> from spaceplane.trajectory import fly_ascent
    >>> from spaceplane.vehicles import load_vehicle
    >>> a = fly_ascent(load_vehicle())
    >>> [round(p.mach, 2) for p in a.reference_points]
    [1.5, 2.0, 3.0, 4.0, 7.1, 10.0, 12.0]
    >>> q = a.history["dynamic_pressure_Pa"]               # held at 85 kPa once the ramp is over
    >>> round(float(q[a.history["mach"] > 2].min())), round(float(q.max()))
    (85000, 85000)
    """

    initial: InitialCondition
    reference_points: tuple[AscentPoint, ...]
    final: AscentPoint
    history: Mapping[str, np.ndarray]
    vehicle_id: str
    options: Mapping[str, object] = field(default_factory=dict)
    n_rhs_evaluations: int = 0
    atmosphere: Any = None  # the atmosphere model flown (spaceplane.environment.atmosphere), None: the vehicle's

    def __repr__(self) -> str:
        M, t = self.history["mach"], self.history["time_s"]
        return short_repr(
            "AscentResult",
            repr(self.vehicle_id),
            f"Mach {M[0]:g}-{M[-1]:g} in {t[-1]:.1f} s",
            f"{len(self.reference_points)} reference points",
            f"{len(t)} samples",
            dynamic_pressure_Pa=self.options.get("dynamic_pressure_Pa", float("nan")),
        )

    def __post_init__(self):
        object.__setattr__(self, "history", MappingProxyType(dict(self.history)))
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))

    def point_at_mach(self, mach: float) -> AscentPoint:
        """The recorded reference point at ``mach``.

        Parameters
        ----------
        mach : float
            One of the reference Mach numbers.
        """
        for p in self.reference_points:
            if abs(p.mach - mach) < 1e-9:
                return p
        raise DataRangeError(
            f"Mach {mach:g} is not a reference point of this ascent "
            f"({', '.join(f'{p.mach:g}' for p in self.reference_points)})"
        )

    def state_at_mach(self, mach: float) -> dict:
        """Interpolated state at any Mach number inside the flown range (histories are monotone in M).

        Parameters
        ----------
        mach : float
            Mach number inside the flown range.
        """
        M = self.history["mach"]
        if not (M[0] - 1e-9 <= mach <= M[-1] + 1e-9):
            raise DataRangeError(f"Mach {mach:g} is outside the flown ascent (Mach {M[0]:g} to {M[-1]:g})")
        return {k: float(np.interp(mach, M, v)) for k, v in self.history.items()}

    def to_dict(self) -> dict:
        return {
            "vehicle": self.vehicle_id,
            "initial": self.initial.to_dict(),
            "reference_points": [p.to_dict() for p in self.reference_points],
            "final": self.final.to_dict(),
            "options": dict(self.options),
        }

    def history_csv(self) -> str:
        """The time histories as CSV text, header ``name [unit]``."""
        return history_csv(self.history, HISTORY_UNITS)


def ascent_model(vehicle, *, atmosphere, dynamic_pressure, initial_thrust=0.0) -> AscentModel:
    """The compiled ascent's inputs (:class:`~spaceplane.kernels.ascent.AscentModel`) for ``vehicle``.

    Parameters
    ----------
    vehicle : Vehicle
        Geometry, environment, ascent, polar and engine.
    atmosphere : atmosphere model
        The atmosphere flown in.
    dynamic_pressure : float
        Q [Pa].
    initial_thrust : float
        T_I [N] of eq (14).

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> p = ascent_model(v, atmosphere=v.atmosphere_model(), dynamic_pressure=85e3, initial_thrust=1.0e6)
    >>> p.Q, p.S, p.g, p.R, p.T_I                               # Q [Pa], S [m^2], g [m/s^2], R [m], T_I [N]
    (85000.0, 532.5, 9.80665, 6378137.0, 1000000.0)
    >>> bool(np.allclose(p.polar.cd, v.polar.drag_factor * np.asarray(v.polar.cd_poly), rtol=1e-15, atol=0)), p.atm.kind
    (True, 0)
    """
    env = vehicle.environment
    return AscentModel(
        float(dynamic_pressure),
        float(vehicle.geometry.reference_area_m2),
        float(env.gravity_mps2),
        float(env.planet_radius_m),
        float(vehicle.ascent.thrust_ramp_s),
        float(initial_thrust),
        polar_table(vehicle.polar),
        engine_model(vehicle.engine),
        atmosphere_model(atmosphere),
    )


def solve_initial_condition(
    vehicle,
    *,
    atmosphere=None,
    dynamic_pressure=None,
    initial_mach=None,
    initial_flight_path_angle_deg=None,
    initial_mass_kg=None,
) -> InitialCondition:
    """Initial state of phase 2: h from eqs (10)/(11), V from eq (8), alpha and T from eqs (2), (15').

    With nu_dot = 0, eq (15') gives T(alpha) = (m (Q/(rho h_s) + g) sin nu + Q S C_D) / cos alpha,
    and eq (2) becomes one equation in alpha: its first root in [-10, 30] deg, bracketed on a
    0.1 deg grid and refined by bisection (:func:`spaceplane.kernels.ascent.initial_alpha`).

    Parameters
    ----------
    vehicle : Vehicle
    atmosphere : atmosphere model, optional
        Default: the one the vehicle file names.
    dynamic_pressure, initial_mach, initial_flight_path_angle_deg, initial_mass_kg : float, optional
        Override the vehicle file's ``[ascent]`` values.

    Raises
    ------
    TrajectoryError
        When no angle of attack in [-10, 30] deg satisfies both equations, or the thrust needed
        exceeds the maximum of eq (12).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> ic = solve_initial_condition(load_vehicle())          # eq 15': lift and thrust at Mach 1.33
    >>> round(ic.alpha_deg, 3), round(ic.thrust_N / 1e3), round(ic.h_m)   # paper: 1.53 deg, 2366 kN
    (1.506, 2375, 3057)
    """
    vehicle.require("ascent", "polar", "engine", what="the constant-dynamic-pressure ascent (§3)")
    spec = vehicle.ascent
    atm = atmosphere or vehicle.atmosphere_model()
    Q = float(spec.dynamic_pressure_Pa if dynamic_pressure is None else dynamic_pressure)
    M = float(spec.initial_mach if initial_mach is None else initial_mach)
    nu = (
        spec.initial_flight_path_angle_deg if initial_flight_path_angle_deg is None else initial_flight_path_angle_deg
    ) * DEG
    m = float(spec.initial_mass_kg if initial_mass_kg is None else initial_mass_kg)
    h = float(atm.altitude_from_dynamic_pressure(Q, M))
    rho = float(atm.density(h))
    V = math.sqrt(2.0 * Q / rho)
    hs = float(atm.scale_height_at(h))
    model = ascent_model(vehicle, atmosphere=atm, dynamic_pressure=Q)
    alpha, T, found = initial_alpha(model, V, nu, m, rho, hs, M, -10.0, 30.0, 401)
    if not found:
        raise TrajectoryError(
            f"no initial angle of attack in [-10, 30] deg gives nu_dot = 0 at Mach {M:g}, Q = {Q / 1e3:g} kPa",
            time_s=0.0,
            mach=M,
        )
    tmax = float(vehicle.engine.max_thrust(h, M))
    if T > tmax:
        raise TrajectoryError(
            f"the initial condition at Mach {M:g} needs {T / 1e3:.1f} kN, above the maximum thrust "
            f"{tmax / 1e3:.1f} kN of eq (12)",
            time_s=0.0,
            mach=M,
            thrust_shortfall_N=T - tmax,
        )
    return InitialCondition(
        h_m=h,
        V_mps=V,
        alpha_deg=float(alpha),
        thrust_N=float(T),
        mass_kg=m,
        gamma_deg=nu / DEG,
        mach=M,
        max_thrust_N=tmax,
        dynamic_pressure_Pa=Q,
    )


def fly_ascent(
    vehicle,
    *,
    atmosphere=None,
    dynamic_pressure=None,
    final_mach=None,
    reference_mach=None,
    rtol=1e-10,
    atol=None,
    sample_dt_s=1.0,
    max_time_s=1.0e4,
) -> AscentResult:
    """Fly the constant-dynamic-pressure ascent (paper §3.2) of ``vehicle``.

    Compiled (:func:`spaceplane.kernels.ascent.fly`): Dormand-Prince 5(4) with adaptive steps,
    landing exactly on every reference Mach number and on every node of the polar's Mach grid
    (where the right-hand side has a kink, linear interpolation in Mach), the end of the thrust
    ramp (eq 14) a step boundary too. Each piece is smooth, so the integrator keeps its order.

    Parameters
    ----------
    vehicle : Vehicle
        Any vehicle file; its ``[ascent]`` table gives Q, the initial and final Mach numbers, etc.
    atmosphere : atmosphere model, optional
        Default: the vehicle's (``"paper"`` for the NAL Spaceplane).
    dynamic_pressure : float, optional
        Q [Pa], overriding the vehicle file.
    final_mach : float, optional
        Where to stop (default: the file's ``final_mach``).
    reference_mach : sequence of float, optional
        Mach numbers at which to record the state exactly (default: the file's ``reference_mach``).
    rtol, atol : float
        Integrator tolerances (``atol`` per state V [m/s], nu [rad], m [kg], distance [m]). The
        default rtol 1e-10 keeps every Table A.1 quantity within 1e-6 (relative, or 1e-5 deg) of
        DOP853 at rtol 1e-12 (tests/unit/test_trajectory.py).
    sample_dt_s : float
        Spacing of the time histories [s] (from the integrator's dense output).
    max_time_s : float
        Give up (TrajectoryError) if the final Mach number is not reached by then.

    Returns
    -------
    AscentResult

    Raises
    ------
    TrajectoryError
        Where eq (15') has no solution (names time, Mach and the thrust shortfall), or the final
        Mach number is not reached.
    DataRangeError
        When the ascent would leave the Mach range of the vehicle's polar.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> ascent = fly_ascent(load_vehicle("nal-spaceplane"))     # Fig. 4: Mach 1.33 to 12 at Q = 85 kPa
    >>> p = ascent.point_at_mach(7.1)
    >>> round(p.h_m), round(p.V_mps, 1), round(p.alpha_deg, 2)     # Table A.1: 25130 m, 2190 m/s, 3.93 deg
    (25094, 2185.3, 3.94)
    >>> round(ascent.final.time_s, 1), round(ascent.final.mass_kg)
    (546.5, 263258)
    """
    vehicle.require("ascent", "polar", "engine", what="the constant-dynamic-pressure ascent (§3)")
    spec = vehicle.ascent
    atm = atmosphere or vehicle.atmosphere_model()
    Q = float(spec.dynamic_pressure_Pa if dynamic_pressure is None else dynamic_pressure)
    M_end = float(spec.final_mach if final_mach is None else final_mach)
    refs = tuple(spec.reference_mach if reference_mach is None else reference_mach)
    if not sample_dt_s > 0:
        raise TrajectoryError(f"the sampling step must be positive, not {sample_dt_s!r}")
    if M_end > vehicle.polar.mach[-1] + 1e-12:
        raise DataRangeError(
            f"final Mach {M_end:g} is above the lift/drag polar "
            f"({vehicle.polar.source or 'no source'}), which ends at Mach {vehicle.polar.mach[-1]:g}"
        )
    init = solve_initial_condition(vehicle, atmosphere=atm, dynamic_pressure=Q)
    if M_end <= init.mach:
        raise TrajectoryError(f"final Mach {M_end:g} is not above the initial Mach {init.mach:g}")
    model = ascent_model(vehicle, atmosphere=atm, dynamic_pressure=Q, initial_thrust=init.thrust_N)
    atol = np.array([1e-6, 1e-8, 1e-4, 1e-3]) if atol is None else np.broadcast_to(np.asarray(atol, float), (4,))
    refs_inside = sorted(float(r) for r in refs if init.mach < r <= M_end + 1e-12)
    targets = np.array(
        sorted(
            {float(m) for m in vehicle.polar.mach if init.mach < m < M_end}
            | {r for r in refs_inside if r < M_end}
            | {M_end}
        )
    )
    y0 = np.array([init.V_mps, init.gamma_deg * DEG, init.mass_kg, 0.0])
    (status, t_stop, y_stop, event_t, event_y, n_events, sample_t, sample_y, n_samples, nfev, _, _) = fly(
        model,
        y0,
        targets,
        float(max_time_s),
        float(rtol),
        np.ascontiguousarray(atol, dtype=float),
        float(sample_dt_s),
        0.5,
    )
    if status != DONE:
        _raise_stop(model, status, t_stop, y_stop, sample_t[:n_samples], sample_y[:n_samples], M_end, max_time_s)
    times, states = sample_t[:n_samples], sample_y[:n_samples]
    aux = histories(model, times, states)
    history = _histories(model, times, states, aux)
    at = dict(zip(targets.tolist(), range(targets.size)))
    event_aux = histories(model, event_t, event_y)
    # Each event is landed on to rounding: label the point with its target Mach number.
    points = {r: _point(model, event_t[at[r]], event_y[at[r]], event_aux[at[r]], r) for r in refs_inside + [M_end]}
    options = {
        "dynamic_pressure_Pa": Q,
        "final_mach": M_end,
        "atmosphere": getattr(atm, "name", str(atm)),
        "rtol": rtol,
        "method": "DOP5 (compiled, spaceplane.kernels.ascent)",
        "sample_dt_s": sample_dt_s,
        "reference_mach": list(refs_inside),
    }
    return AscentResult(
        initial=init,
        reference_points=tuple(points[r] for r in refs_inside),
        final=points[M_end],
        history=history,
        vehicle_id=vehicle.id,
        options=options,
        n_rhs_evaluations=int(nfev),
        atmosphere=atm,
    )


def _raise_stop(model, status, t, y, sample_t, sample_y, M_end, max_time_s):
    """The error of an ascent that stopped before its final Mach number."""
    aux = histories(model, np.array([t]), y.reshape(1, -1))[0]
    mach, a_deg, T, margin = aux[5], aux[6], aux[7], aux[11]
    if status == NO_SOLUTION:
        cos_a = math.cos(a_deg * DEG)
        # the shortfall's growth rate from the last history sample at least 0.5 s before the stop
        k = np.nonzero(sample_t <= t - 0.5)[0]
        rate = 0.0
        if k.size:
            before = histories(model, sample_t[k[-1] : k[-1] + 1], sample_y[k[-1] : k[-1] + 1])[0, 11]
            rate = max(0.0, (before - margin) / (t - sample_t[k[-1]]) / cos_a)
        raise TrajectoryError(
            f"eq (15') has no solution from t = {t:.2f} s, Mach {mach:.3f}: constant dynamic pressure "
            f"needs more than the {T / 1e3:.1f} kN of thrust available, the shortfall growing by "
            f"{rate / 1e3:.2f} kN/s",
            time_s=t,
            mach=mach,
            thrust_shortfall_N=max(0.0, -margin / cos_a),
            shortfall_rate_N_per_s=rate,
        )
    if status == TIMEOUT:
        raise TrajectoryError(
            f"Mach {M_end:g} not reached within {max_time_s:g} s (Mach {mach:.3f} at the end)", time_s=t, mach=mach
        )
    if status == LEFT_ATMOSPHERE:
        raise DataRangeError(
            f"the ascent leaves the atmosphere model's table at t = {t:.2f} s "
            f"(density {2.0 * model.Q / y[0] ** 2:.4g} kg/m^3)"
        )
    what = {
        EQ15_NOT_CONVERGED: "eq (15') did not converge",
        EQ15_NOT_CONVEX: "eq (15'): the drag polar is not convex near the drag minimum",
    }.get(status, "the integration failed (step size too small)")
    raise TrajectoryError(f"{what} at t = {t:.2f} s, Mach {mach:.3f}", time_s=t, mach=mach)


def _point(model, t, y, aux, mach) -> AscentPoint:
    W = float(y[2]) * model.g
    return AscentPoint(
        time_s=float(t),
        mach=float(mach),
        V_mps=float(y[0]),
        gamma_deg=float(y[1]) / DEG,
        alpha_deg=float(aux[6]),
        h_m=float(aux[4]),
        mass_kg=float(y[2]),
        downrange_m=float(y[3]),
        thrust_N=float(aux[7]),
        isp_s=float(aux[8]),
        acceleration_mps2=float(aux[0]),
        CL=float(aux[9]),
        CD=float(aux[10]),
        thrust_to_weight=float(aux[7]) / W,
        drag_to_weight=model.Q * model.S * float(aux[10]) / W,
        dynamic_pressure_Pa=model.Q,
        gamma_dot_degps=float(aux[1]) / DEG,
    )


def _histories(model, times, states, aux) -> dict[str, np.ndarray]:
    W = states[:, 2] * model.g
    return {
        "time_s": times.copy(),
        "mach": aux[:, 5],
        "V_mps": states[:, 0].copy(),
        "gamma_deg": states[:, 1] / DEG,
        "alpha_deg": aux[:, 6],
        "h_m": aux[:, 4],
        "mass_kg": states[:, 2].copy(),
        "downrange_m": states[:, 3].copy(),
        "thrust_N": aux[:, 7],
        "isp_s": aux[:, 8],
        "acceleration_mps2": aux[:, 0],
        "CL": aux[:, 9],
        "CD": aux[:, 10],
        "thrust_to_weight": aux[:, 7] / W,
        "drag_to_weight": model.Q * model.S * aux[:, 10] / W,
        "dynamic_pressure_Pa": np.full(times.size, model.Q),
        "gamma_dot_degps": aux[:, 1] / DEG,
    }


@dataclass(frozen=True)
class RampEndTransient:
    """The drop of alpha and CL after the end of the thrust ramp (eq 14), and its first-order model.

    Attributes
    ----------
    ramp_s : float
        End of the ramp [s].
    alpha_deg, alpha_min_deg, time_min_s : float
        Alpha at the ramp's end, its minimum within 6 s after it, and when.
    alpha_drop_percent, CL_drop_percent : float
        The drops, in % of the values at the ramp's end.
    thrust_rate_jump_Nps : float
        dT/dt after the ramp minus before it [N/s].
    fast_root_per_s : float
        The flight-path mode lambda = d(nu')/d(nu) with alpha from eq (15') [1/s].
    predicted_drop_deg : float
        ``-(d alpha/d nu) (d nu'/d T) / lambda^2 x jump``: the change of the flight-path lag.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> r = ramp_end_transient(v, fly_ascent(v))
    >>> r.ramp_s, round(r.alpha_drop_percent, 1), round(r.time_min_s, 1)   # alpha falls ~9 % within 3 s
    (60.0, 8.9, 63.0)
    """

    ramp_s: float
    alpha_deg: float
    alpha_min_deg: float
    time_min_s: float
    alpha_drop_percent: float
    CL_drop_percent: float
    thrust_rate_jump_Nps: float
    fast_root_per_s: float
    predicted_drop_deg: float


def ramp_end_transient(vehicle, result: AscentResult) -> RampEndTransient:
    """Why alpha and CL fall by ~9 % within 3 s of the end of the thrust ramp (Fig. 4 b, f).

    Eq (15') makes alpha an algebraic function of the thrust and the flight-path angle nu; nu
    follows eq (2) with a fast mode, lambda = d nu'/d nu < 0 (alpha from eq 15'). While the thrust
    rises, the quasi-steady nu rises with it and nu lags behind it by nu_qs'/``|lambda|``, which holds
    alpha above its quasi-steady value by (d alpha/d nu) x that lag. At the ramp's end dT/dt jumps
    (eq 14: from the ramp's slope to that of the maximum thrust), the lag changes by
    (d nu'/dT) Delta(dT/dt)/lambda^2, and alpha settles within a few 1/``|lambda|`` to its new value.
    The model's own response, not an artefact of integration: the same with DOP853 at rtol 1e-12,
    and proportional to the jump of dT/dt (tests/unit/test_trajectory.py).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle flown (polar slopes, geometry, environment).
    result : AscentResult
        Its ascent, sampled finely enough to show the transient (1 s will do).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> r = ramp_end_transient(v, fly_ascent(v))
    >>> r.fast_root_per_s < 0, abs(r.predicted_drop_deg / (r.alpha_deg - r.alpha_min_deg) - 1) < 0.2   # the lag model
    (True, True)
    """
    h = result.history
    t, a, T = h["time_s"], h["alpha_deg"], h["thrust_N"]
    ramp = vehicle.ascent.thrust_ramp_s
    i = int(np.argmin(np.abs(t - ramp)))
    after = (t >= ramp) & (t <= ramp + 6.0)
    j = np.nonzero(after)[0][np.argmin(a[after])]
    before = (t >= ramp - 5.0) & (t < ramp)
    late = (t > ramp) & (t <= ramp + 5.0)
    jump = np.polyfit(t[late], T[late], 1)[0] - np.polyfit(t[before], T[before], 1)[0]
    V, nu, m, M = h["V_mps"][i], h["gamma_deg"][i] * DEG, h["mass_kg"][i], h["mach"][i]
    Q, S = result.initial.dynamic_pressure_Pa, vehicle.geometry.reference_area_m2
    g, R = vehicle.environment.gravity_mps2, vehicle.environment.planet_radius_m
    atm = result.atmosphere or vehicle.atmosphere_model()
    rho, hs = 2.0 * Q / V**2, float(atm.scale_height_at(h["h_m"][i]))
    ar, QS = a[i] * DEG, Q * S
    CD_a = float(vehicle.polar.drag_slope_per_rad(a[i], M))
    CL_a = float(vehicle.polar.lift_slope_per_rad(a[i], M))
    # eq (15'): T cos a - Q S CD(a) = m (Q/(rho h_s) + g) sin nu, differentiated at fixed V, m
    den = T[i] * math.sin(ar) + QS * CD_a
    a_nu = -m * (Q / (rho * hs) + g) * math.cos(nu) / den
    a_T = math.cos(ar) / den
    # eq (2), with alpha(T, nu) from eq (15')
    k = (T[i] * math.cos(ar) + QS * CL_a) / (m * V)
    lam = k * a_nu - (V / R - g / V) * math.sin(nu)
    nudot_T = math.sin(ar) / (m * V) + k * a_T
    return RampEndTransient(
        ramp_s=float(ramp),
        alpha_deg=float(a[i]),
        alpha_min_deg=float(a[j]),
        time_min_s=float(t[j]),
        alpha_drop_percent=float(100.0 * (a[i] - a[j]) / a[i]),
        CL_drop_percent=float(100.0 * (h["CL"][i] - h["CL"][after].min()) / h["CL"][i]),
        thrust_rate_jump_Nps=float(jump),
        fast_root_per_s=float(lam),
        predicted_drop_deg=float(a_nu * nudot_T / lam**2 * jump / DEG),
    )
