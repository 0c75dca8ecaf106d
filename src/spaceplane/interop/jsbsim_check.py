"""Our compiled 6-DOF model against JSBSim, time history against time history.

:func:`cross_check` flies one reference point of a vehicle in both, with the same physics and the
same input, and returns both histories in the structure of :func:`spaceplane.interop.jsbsim.fly`
(:data:`~spaceplane.interop.jsbsim.HISTORY_KEYS`) and their differences.

Matched physics (:data:`MATCHED`; every setting is an option of one of the two, nothing is
special to a vehicle):

* **Planet**: a non-rotating sphere with gravity mu/r^2, mu = g0 R^2 (ours ``earth="spherical"``;
  the export's ``<planet>``), gravity components from the direction cosines (ours
  ``gravity="exact"``: JSBSim has no other).
* **Atmosphere**: the vehicle's (the paper's eqs 5-7), scaled to the reference point's density and
  speed of sound, at the current altitude (ours a cubic-Hermite table; the export a 100 m table of
  log density and speed of sound written to JSBSim's ``atmosphere/override/*``).
* **Aerodynamics**: the coefficient build-up of eq (18) about each derivative-table row's own
  Table A.1 point, every column interpolated linearly in the flight Mach number and held at the
  table's ends (ours ``mach_dependence="interpolated"``, the export's ``<table>`` over
  ``velocities/mach``). Base force: **the reference C_L0, C_D0 of each row rotated into body axes
  at that row's alpha0** (C_X0, C_Z0), plus C_X,alpha (alpha - alpha0(M)) etc. (ours
  ``aero_base="reference"``; the export has only this one). Rate derivatives per c/2V of the
  current airspeed (ours ``rate_scaling="airspeed"``, JSBSim's ``aero/ci2vel``).
* **Thrust**: the reference thrust T0 along body x (the vehicle's dT/dV where it has one: zero for
  the NAL Spaceplane), constant mass.
* **Integration**: JSBSim at ``dt_s`` (1 ms) with Adams-Bashforth 4 for rates and positions; ours
  classical RK4 at the same step (its truncation error, (lambda dt)^5 per step, is far below
  JSBSim's at these roots).

The input: the pilot's doublets enter JSBSim's flight control before the export's actuators
(first-order lag, rate and position limits); our model flies the surface positions JSBSim's
actuators produce, each RK4 step with their mean over the step (JSBSim evaluates its forces with
the surface position of the step's start, the AB4 then extrapolates). Open loop the two rigid-body
models then see the same surfaces; what is compared is the flight, not the actuator.

Over the rotating Earth (``cross_check(..., earth="wgs84")``; the export's ``earth="wgs84"``):

* **Planet**: ours the 6-DOF ascent's kernel over ``--earth wgs84`` (:mod:`spaceplane.kernels.rigidbody`,
  ``earth = 3``: the WGS-84 ellipsoid turning at omega, mu/r^2 with J2 and the centrifugal term,
  Coriolis, velocity relative to the Earth, body rates inertial, attitude relative to the
  geocentric local level), JSBSim its own rotating ellipsoid with the same a, b = a (1 - f),
  omega, GM and J2 and its J2 gravity model (``simulation/gravity-model`` 1, the default). Both
  read the atmosphere at the radius less the ellipsoid's radius along it (ours
  :func:`~spaceplane.kernels.rigidbody.air_altitude`, JSBSim's ``position/h-sl-*``: the same formula).
* **The start**: our reference state at the launch point (geodetic latitude, longitude, altitude
  h0; heading the azimuth, wings level and pitched theta0 on the local level, zero inertial
  rates), carried over to JSBSim exactly (:func:`jsbsim_initial_state`): JSBSim's Euler angles are
  relative to the geodetic north-east-down axes and its ``ic/p-rad_sec`` ... relative to the Earth.
* **Rate derivatives**: both multiply them with the body rates relative to the air (the rotating
  atmosphere: the inertial rates less the Earth's rotation), JSBSim's own physics. Put on the
  inertial rates instead (``build_export(damping_rates="inertial")``), the pitch damping of
  omega's body component costs 0.30 deg in alpha at Mach 4 over 12 s.
* **Closed loop** (:func:`cross_check_closed_loop`): the export's augmentation feeds back the
  inertial rates over the rotating Earth (rate gyros; our kernel's feedback). Its roll loop's Phi
  is relative to the geodetic axes, ours to the geocentric level: the same on the equator.

What stays different, and is not physics: JSBSim forms alpha-dot from the previous step's body
accelerations (ours solves eq (16)'s implicit alpha-dot), and reads the atmosphere override one
step behind the altitude. Both are O(dt).
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from spaceplane.dynamics.sixdof import sixdof_model
from spaceplane.environment.gust_filters import gust_filter_parameters
from spaceplane.errors import SpaceplaneError
from spaceplane.interop import jsbsim as J
from spaceplane.interop.jsbsim_export import build_export, write_export
from spaceplane.kernels import closedloop as ck
from spaceplane.kernels import rigidbody as rb
from spaceplane.reference.table import condition_from_table

__all__ = [
    "MATCHED",
    "ERROR_KEYS",
    "ANGLE_KEYS",
    "POSITION_KEYS",
    "CrossCheck",
    "doublet_inputs",
    "our_histories",
    "cross_check",
    "cross_check_closed_loop",
    "earth_fixed",
    "sea_level_radius",
    "jsbsim_initial_state",
    "ROTATING_PROPERTIES",
]

#: The options of :func:`spaceplane.dynamics.sixdof.sixdof_model` that are JSBSim's physics.
MATCHED: dict[str, Any] = {
    "earth": "spherical",
    "gravity": "exact",
    "mach_dependence": "interpolated",
    "aero_base": "reference",
    "rate_scaling": "airspeed",
    "thrust_speed": "file",
}
#: Quantities of :meth:`CrossCheck.max_errors` and their units (V as a percentage of V0).
ERROR_KEYS = {
    "alpha_deg": "deg",
    "beta_deg": "deg",
    "p_degps": "deg/s",
    "q_degps": "deg/s",
    "r_degps": "deg/s",
    "V_percent": "%",
    "h_m": "m",
}
#: Over the rotating Earth, :meth:`CrossCheck.max_errors` adds the geodetic latitude's and the
#: longitude's differences as distances along the surface (equatorial radius).
POSITION_KEYS = {"north_m": "m", "east_m": "m"}
_EARTH_RADIUS_M = 6378137.0
ANGLE_KEYS = ("alpha_deg", "beta_deg", "theta_deg", "phi_deg", "psi_deg")
_SURFACE_KEYS = {"elevator": "elevator_deg", "aileron": "aileron_deg", "rudder": "rudder_deg"}


@dataclass(frozen=True)
class CrossCheck:
    """Both flights of :func:`cross_check`.

    Attributes
    ----------
    ours, jsbsim : dict
        :data:`~spaceplane.interop.jsbsim.HISTORY_KEYS` -> ndarray, at the same times.
    difference : dict
        ``ours - jsbsim`` for every key but ``time_s`` (which is shared).
    mach : float
        Reference Mach number.
    options : dict
        What was flown (model options, step, input amplitudes and times).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.array([0.0, 1.0])
    >>> jsb = {k: np.zeros(2) for k in ERROR_KEYS} | {"time_s": t, "V_mps": np.array([1000.0, 1000.0])}
    >>> ours = {k: np.zeros(2) for k in ERROR_KEYS} | {"time_s": t, "V_mps": np.array([1000.0, 1002.0]),
    ...                                                 "alpha_deg": np.array([0.0, 0.01])}
    >>> c = CrossCheck(ours, jsb, {k: ours[k] - jsb[k] for k in ours if k != "time_s"}, 4.0)
    >>> e = c.max_errors()
    >>> e["alpha_deg"], round(e["V_percent"], 12)                # 2 m/s of 1000 m/s: 0.2 %
    (0.01, 0.2)
    >>> c.max_errors(until_s=0.5)["V_percent"]                  # only the first record
    0.0
    """

    ours: dict
    jsbsim: dict
    difference: dict
    mach: float
    options: dict = field(default_factory=dict)

    def max_errors(self, until_s: float = np.inf) -> dict:
        """Largest absolute differences, :data:`ERROR_KEYS` (V relative to V0, in %); over the
        rotating Earth also :data:`POSITION_KEYS` (latitude and longitude as distances [m]).

        Parameters
        ----------
        until_s : float
            Only the records before this time [s] (default the whole flight).
        """
        keep = self.jsbsim["time_s"] < until_s
        d = {k: v[keep] for k, v in self.difference.items()}
        out = {k: float(np.max(np.abs(d[k]))) for k in ERROR_KEYS if k in d}
        out["V_percent"] = float(np.max(np.abs(d["V_mps"])) / self.jsbsim["V_mps"][0] * 100.0)
        keys = tuple(ERROR_KEYS)
        if "latitude_deg" in d:
            a = _EARTH_RADIUS_M
            lat = np.radians(self.jsbsim["latitude_deg"][keep])
            out["north_m"] = float(np.max(np.abs(np.radians(d["latitude_deg"])))) * a
            out["east_m"] = float(np.max(np.abs(np.radians(d["longitude_deg"]) * np.cos(lat)))) * a
            keys += tuple(POSITION_KEYS)
        return {k: out[k] for k in keys}


def doublet_inputs(elevator_deg=0.5, rudder_deg=0.5, *, elevator_start_s=1.0, rudder_start_s=3.0, width_s=1.0):
    """Pilot input of the cross-check: an elevator doublet, then a rudder doublet (1 s each way).

    Parameters
    ----------
    elevator_deg, rudder_deg : float
        Amplitudes [deg] (0: none).
    elevator_start_s, rudder_start_s, width_s : float
        Start of each doublet and its half-length [s].

    Returns
    -------
    callable
        ``t -> {"elevator": rad, "rudder": rad}`` (the form :func:`spaceplane.interop.jsbsim.fly` takes).

    Examples
    --------
    >>> import math
    >>> f = doublet_inputs(elevator_deg=0.5, rudder_deg=1.0)    # elevator from 1 s, rudder from 3 s, 1 s each way
    >>> [round(math.degrees(f(t)["elevator"]), 9) for t in (0.5, 1.5, 2.5)], round(math.degrees(f(3.5)["rudder"]), 9)
    ([0.0, 0.5, -0.5], 1.0)
    """
    de = J.doublet(math.radians(elevator_deg), elevator_start_s, width_s)
    dr = J.doublet(math.radians(rudder_deg), rudder_start_s, width_s)
    return lambda t: {"elevator": de(t), "rudder": dr(t)}


def our_histories(model, t, X, surfaces_rad, launch=None) -> dict:
    """Our 6-DOF states as :data:`~spaceplane.interop.jsbsim.HISTORY_KEYS` histories.

    Parameters
    ----------
    model : SixDofModel
    t : ndarray, shape (n,)
        Times [s].
    X : ndarray, shape (n, n_state)
        States (:data:`spaceplane.kernels.rigidbody.STATE_NAMES`).
    surfaces_rad : ndarray, shape (n, 3)
        Elevator, aileron, rudder at those times [rad].
    launch : LaunchSite, optional
        Over the rotating Earth: the Euler angles relative to the geodetic north-east-down axes,
        ``h_m`` the air data's altitude (JSBSim's ``h-sl``), and ``latitude_deg``, ``longitude_deg``
        added (:func:`cross_check`'s ``earth="wgs84"``).

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.dynamics.sixdof import sixdof_model
    >>> from spaceplane.reference.table import condition_from_table
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> fc = condition_from_table(v, 4.0)
    >>> model = sixdof_model(v, fc, **MATCHED)
    >>> h = our_histories(model, np.array([0.0]), model.reference_state()[None], np.zeros((1, 3)))
    >>> round(float(h["alpha_deg"][0]), 9), round(float(h["V_mps"][0]), 9), round(float(h["mach"][0]), 9)   # the reference
    (2.85, 1310.0, 4.0)
    >>> bool(np.isclose(h["dynamic_pressure_Pa"][0], fc.dynamic_pressure_Pa)), float(h["thrust_N"][0]) == fc.thrust_N
    (True, True)
    """
    u, v, w = X[:, rb.I_U], X[:, rb.I_V], X[:, rb.I_W]
    V = np.sqrt(u * u + v * v + w * w)
    e0, e1, e2, e3 = (X[:, k] for k in (rb.I_Q0, rb.I_Q1, rb.I_Q2, rb.I_Q3))
    c00 = e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3
    c10 = 2 * (e1 * e2 + e0 * e3)
    c20 = 2 * (e1 * e3 - e0 * e2)
    c21 = 2 * (e2 * e3 + e0 * e1)
    c22 = e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3
    rho, a = np.array([rb.atmosphere(model.atm, model.par, float(h)) for h in X[:, rb.I_H]]).T
    deg = 180.0 / math.pi
    thrust = model.par[rb.P_T0] + model.par[rb.P_DTDV] * (V - model.par[rb.P_V0])
    h = X[:, rb.I_H]
    theta, phi, psi = -np.arcsin(np.clip(c20, -1, 1)), np.arctan2(c21, c22), np.arctan2(c10, c00)
    more = {}
    if launch is not None:
        r_e, C_eb = earth_fixed(launch, X)
        lat, lon, lat_gc, C_ne = _geodetic_frames(launch.planet, r_e)
        psi, theta, phi = _euler_321(C_ne @ C_eb)
        h = np.linalg.norm(r_e, axis=1) - sea_level_radius(launch.planet, lat_gc)
        rho, a = np.array([rb.atmosphere(model.atm, model.par, float(hh)) for hh in h]).T
        more = {"latitude_deg": lat * deg, "longitude_deg": lon * deg}
    return {
        "time_s": np.asarray(t, dtype=float),
        "alpha_deg": np.arctan2(w, u) * deg,
        "beta_deg": np.arcsin(v / V) * deg,
        "p_degps": X[:, rb.I_P] * deg,
        "q_degps": X[:, rb.I_Q] * deg,
        "r_degps": X[:, rb.I_R] * deg,
        "theta_deg": theta * deg,
        "phi_deg": phi * deg,
        "psi_deg": psi * deg,
        "V_mps": V,
        "h_m": h,
        "mach": V / a,
        "dynamic_pressure_Pa": 0.5 * rho * V * V,
        "elevator_deg": surfaces_rad[:, 0] * deg,
        "aileron_deg": surfaces_rad[:, 1] * deg,
        "rudder_deg": surfaces_rad[:, 2] * deg,
        "thrust_N": thrust,
        **more,
    }


def cross_check(
    vehicle,
    mach,
    duration_s=12.0,
    *,
    controls=None,
    dt_s=0.001,
    record_every=10,
    config="clean",
    model_options=None,
    export_options=None,
    switch_off=(),
    workdir=None,
    earth="spherical",
    launch_latitude_deg=None,
    launch_longitude_deg=None,
    azimuth_deg=None,
) -> CrossCheck:
    """Fly the reference point at ``mach`` in JSBSim and in our 6-DOF model with matched physics.

    Parameters
    ----------
    vehicle : Vehicle
        Needs reference conditions with altitudes and a derivative table (as the export).
    mach : float
        Reference point (starting state of both: h0, V0, alpha0, gamma0, wings level, no rotation).
    duration_s : float
        Flight time [s].
    controls : callable, optional
        Pilot input ``t -> {"elevator"|"aileron"|"rudder": rad}``; default :func:`doublet_inputs`
        (0.5 deg elevator doublet at 1 s, 0.5 deg rudder doublet at 3 s).
    dt_s : float
        Step of both [s] (1 ms, as :func:`spaceplane.interop.jsbsim.load`).
    record_every : int
        Keep one step in this many.
    config : str
        Derivative table.
    model_options : dict, optional
        Overrides of :data:`MATCHED` for our model (to switch a term off in ours).
    export_options : dict, optional
        Extra keyword arguments of :func:`~spaceplane.interop.jsbsim_export.build_export`
        (``mach_dependence="frozen"`` switches the Mach tables off in JSBSim).
    switch_off : sequence of str
        Derivatives (Appendix 1 names, e.g. ``"Cm_alphadot"``) set to zero in both models, to
        isolate the term behind a difference.
    workdir : path-like, optional
        Where the export is written (default a temporary folder, removed afterwards).
    earth : {"spherical", "wgs84"}
        The planet both fly over: the non-rotating sphere (:data:`MATCHED`), or the rotating WGS-84
        Earth with J2 gravity (ours the 6-DOF ascent's kernel over ``--earth wgs84``, JSBSim its
        own rotating Earth with the same constants; module notes). Over the rotating Earth both start from one state, given in ours and carried
        over exactly (:func:`jsbsim_initial_state`), and the histories' rates are relative to
        inertial space, the Euler angles relative to the geodetic north-east-down axes, ``h_m`` is
        JSBSim's ``position/h-sl-meters`` (the radial height above the ellipsoid, at which both
        read the atmosphere), with ``latitude_deg`` (geodetic) and ``longitude_deg`` added.
    launch_latitude_deg, launch_longitude_deg, azimuth_deg : float, optional
        ``earth="wgs84"``: the start's geodetic latitude and longitude [deg] (default 0, 0) and the
        heading of its flight path from north [deg] (default 90, east).

    Returns
    -------
    CrossCheck

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> from spaceplane.vehicles import load_vehicle
    >>> c = cross_check(load_vehicle(), 4.0, 2.0)        # 2 s at Mach 4: the elevator doublet at 1 s
    >>> e = c.max_errors()
    >>> sorted(e)
    ['V_percent', 'alpha_deg', 'beta_deg', 'h_m', 'p_degps', 'q_degps', 'r_degps']
    >>> max(e["alpha_deg"], e["q_degps"]) < 1e-4        # [deg], [deg/s]: the same flight
    True
    """
    controls = doublet_inputs() if controls is None else controls
    opts = dict(MATCHED, **(model_options or {}))
    launch_opts = {
        "earth": earth,
        "launch_latitude_deg": launch_latitude_deg,
        "launch_longitude_deg": launch_longitude_deg,
        "azimuth_deg": azimuth_deg,
    }
    ex = build_export(vehicle, mach, gains="none", config=config, **dict(launch_opts, **(export_options or {})))
    unknown = [k for k in switch_off if k not in ex.columns or k not in rb.AERO_COLUMNS]
    if unknown:
        raise SpaceplaneError(f"switch_off: no derivative named {', '.join(map(repr, unknown))}")
    ex = replace(ex, columns={k: (0.0 * v if k in switch_off else v) for k, v in ex.columns.items()})
    model = sixdof_model(vehicle, condition_from_table(vehicle, float(mach)), config=config, **opts)
    aero = model.aero.copy()
    aero[:, [rb.AERO_COLUMNS.index(k) for k in switch_off]] = 0.0
    model = replace(model, aero=aero)
    x0, launch, initial, extra = model.reference_state(), None, None, None
    if ex.earth == "wgs84":
        model, launch = _rotating_model(model, ex)
        x0[rb.I_H] = launch.h_state_m
        initial = jsbsim_initial_state(launch, x0)
        extra = ROTATING_PROPERTIES
    with tempfile.TemporaryDirectory(prefix="spaceplane-jsbsim-") as tmp:
        root = tmp if workdir is None else workdir
        write_export(ex, root)
        flight = J.start(J.load(ex, root, dt_s), initial=initial)
        theirs = J.fly(flight, duration_s, controls, extra=extra)
    surf = np.radians(np.column_stack([theirs[_SURFACE_KEYS[s]] for s in ("elevator", "aileron", "rudder")]))
    n = len(theirs["time_s"]) - 1
    ctrl = np.zeros((n, 4))
    ctrl[:, :3] = 0.5 * (surf[:-1] + surf[1:])
    t, X = model.simulate(x0, n * dt_s, dt_s, controls=ctrl)
    keep = np.arange(0, n + 1, record_every)
    ours = our_histories(model, t[keep], X[keep], surf[keep], launch=launch)
    jsb = {k: v[keep] for k, v in theirs.items()}
    ours["time_s"] = jsb["time_s"]
    diff = {k: ours[k] - jsb[k] for k in jsb if k != "time_s"}
    for k in ANGLE_KEYS + ("longitude_deg",):  # the difference of two angles, not of their branches
        if k in diff:
            diff[k] = (diff[k] + 180.0) % 360.0 - 180.0
    exported = dict(export_options or {})
    if launch is not None:
        exported.setdefault("damping_rates", ex.damping_rates)
    options = {
        "model": opts,
        "export": exported,
        "dt_s": dt_s,
        "duration_s": duration_s,
        "record_every": record_every,
        "switch_off": tuple(switch_off),
    }
    if launch is not None:
        options.update(
            earth="wgs84",
            launch_latitude_deg=launch.latitude_deg,
            launch_longitude_deg=launch.longitude_deg,
            azimuth_deg=launch.azimuth_deg,
        )
    return CrossCheck(ours=ours, jsbsim=jsb, difference=diff, mach=float(mach), options=options)


#: JSBSim's histories over the rotating Earth that differ from :func:`spaceplane.interop.jsbsim.fly`'s
#: (rates relative to inertial space, as our state's) or add to them (geodetic latitude, longitude).
ROTATING_PROPERTIES = {
    "p_degps": ("velocities/pi-rad_sec", 180.0 / math.pi),
    "q_degps": ("velocities/qi-rad_sec", 180.0 / math.pi),
    "r_degps": ("velocities/ri-rad_sec", 180.0 / math.pi),
    "latitude_deg": ("position/lat-geod-deg", 1.0),
    "longitude_deg": ("position/long-gc-deg", 1.0),
}


def _rotating_model(model, ex):
    """Our model over the export's rotating planet, and its launch frame.

    The kernel's rotating oblate Earth (:mod:`spaceplane.kernels.rigidbody`, ``earth = 3``; the
    6-DOF ascent's ``--earth wgs84``) with the export's constants and launch point: the start's
    geodetic altitude is the reference point's h0.
    """
    from spaceplane.environment.planet import Planet
    from spaceplane.simulation.sixdof_ascent import LaunchSite

    planet = Planet("wgs84", ex.planet_radius_m, ex.flattening, ex.gm_m3ps2, ex.j2, ex.omega_rad_s)
    lat, lon, az = ex.launch_deg
    launch = LaunchSite.at(planet, lat, lon, az, ex.reference.h_m)
    par = model.par.copy()
    par[rb.P_EARTH] = rb.EARTH_ROTATING
    par[rb.P_RE] = planet.radius_m
    par[rb.P_OMEGA], par[rb.P_J2], par[rb.P_MU] = planet.omega_rad_s, planet.j2, planet.mu_m3_s2
    par[rb.P_E2] = planet.flattening * (2.0 - planet.flattening)
    par[rb.P_KX : rb.P_KX + 3] = launch.earth_axis()
    return replace(model, par=par), launch


def earth_fixed(launch, X):
    """Earth-fixed position [m] and C_eb (body to Earth-fixed) of our states over the rotating Earth.

    The kernel's position is great-circle arcs on the sphere of radius a about the launch frame
    (radial, downrange, cross-range: the ``axes`` of :class:`~spaceplane.simulation.sixdof_ascent.LaunchSite`), its attitude relative to the local
    level L there (x downrange, y to the right, z down along the radial).

    Parameters
    ----------
    launch : LaunchSite
    X : ndarray, shape (n, n_state)
        States (:data:`spaceplane.kernels.rigidbody.STATE_NAMES`).

    Returns
    -------
    r_e : ndarray, shape (n, 3)
    C_eb : ndarray, shape (n, 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.simulation.sixdof_ascent import initial_state, prepare_sixdof
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare_sixdof(load_vehicle(), earth="wgs84")   # from (0, 0), heading east
    >>> x0 = initial_state(setup)
    >>> r_e, C_eb = earth_fixed(setup.launch, x0)
    >>> bool(np.allclose(r_e[0], [setup.launch.planet.radius_m + x0[rb.I_H], 0.0, 0.0]))   # above (0, 0), along x
    True
    >>> bool(np.allclose(C_eb[0] @ C_eb[0].T, np.eye(3), atol=1e-15))   # a rotation
    True
    """
    X = np.atleast_2d(X)
    a = launch.planet.radius_m
    lam, phi = X[:, rb.I_X] / a, X[:, rb.I_Y] / a
    cl, sl, cp, sp = np.cos(lam), np.sin(lam), np.cos(phi), np.sin(phi)
    er = np.stack([cp * cl, cp * sl, -sp], axis=-1)
    C_launch_L = np.stack([np.stack([-sl, cl, 0.0 * sl], -1), np.stack([-sp * cl, -sp * sl, -cp], -1), -er], -1)
    e0, e1, e2, e3 = (X[:, k] for k in (rb.I_Q0, rb.I_Q1, rb.I_Q2, rb.I_Q3))
    nq = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3
    C_Lb = (
        np.stack(
            [
                np.stack([e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3, 2 * (e1 * e2 - e0 * e3), 2 * (e1 * e3 + e0 * e2)], -1),
                np.stack([2 * (e1 * e2 + e0 * e3), e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3, 2 * (e2 * e3 - e0 * e1)], -1),
                np.stack([2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1), e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3], -1),
            ],
            -2,
        )
        / nq[:, None, None]
    )
    r_e = ((a + X[:, rb.I_H])[:, None] * er) @ launch.axes.T
    return r_e, launch.axes @ C_launch_L @ C_Lb


def _geodetic_frames(planet, r_e):
    """Geodetic latitude, longitude [rad], geocentric latitude and C_ne (Earth-fixed to geodetic NED) per row."""
    from spaceplane.kernels.rigidcore import geodetic

    kp = planet.kernel_params()
    lat = np.empty(len(r_e))
    lon = np.empty(len(r_e))
    C_ne = np.empty((len(r_e), 3, 3))
    for i, (x, y, z) in enumerate(r_e):
        la, _, _, slon, clon, _ = geodetic(kp, float(x), float(y), float(z))
        lat[i], lon[i] = la, math.atan2(slon, clon)
        C_ne[i] = planet.ned_axes(la, lon[i]).T
    lat_gc = np.arctan2(r_e[:, 2], np.hypot(r_e[:, 0], r_e[:, 1]))
    return lat, lon, lat_gc, C_ne


def _euler_321(C_nb):
    """Yaw, pitch, roll [rad] of body-to-NED matrices (3-2-1)."""
    return (
        np.arctan2(C_nb[:, 1, 0], C_nb[:, 0, 0]),
        -np.arcsin(np.clip(C_nb[:, 2, 0], -1.0, 1.0)),
        np.arctan2(C_nb[:, 2, 1], C_nb[:, 2, 2]),
    )


def sea_level_radius(planet, lat_gc):
    """JSBSim's sea-level radius [m] at geocentric latitude ``lat_gc``, b / sqrt(1 - e^2 cos^2 lat_gc)
    (FGLocation; its ``position/h-sl-*`` is the radius less this, as our kernel's air altitude).

    Parameters
    ----------
    planet : Planet
        The ellipsoid (equatorial radius a, flattening f; b = a (1 - f)).
    lat_gc : float or ndarray
        Geocentric latitude [rad].

    Examples
    --------
    >>> import math
    >>> from spaceplane.environment.planet import get_planet
    >>> p = get_planet("wgs84")
    >>> float(sea_level_radius(p, 0.0)), round(float(sea_level_radius(p, math.pi / 2)), 6)   # a at the equator, b at the pole
    (6378137.0, 6356752.314245)
    >>> bool(math.isclose(sea_level_radius(p, math.pi / 2), p.radius_m * (1 - p.flattening)))
    True
    """
    e2 = planet.flattening * (2.0 - planet.flattening)
    return planet.radius_m * math.sqrt(1.0 - e2) / np.sqrt(1.0 - e2 * np.cos(lat_gc) ** 2)


def jsbsim_initial_state(launch, x0) -> dict:
    """JSBSim's initial-condition properties of our state ``x0`` over the rotating Earth, in the order to set.

    Position as geocentric latitude, longitude and radius less JSBSim's sea-level radius
    (``ic/h-sl-ft``), then the 3-2-1 Euler angles relative to the geodetic north-east-down axes
    (JSBSim's local frame), then the body velocity relative to the Earth (ours, no wind), then the
    body rates relative to the Earth (JSBSim's ``ic/p-rad_sec`` ...; ours are inertial, so the
    planet's rotation in body axes comes off).

    Parameters
    ----------
    launch : LaunchSite
    x0 : ndarray, shape (n_state,)
        Our state (:data:`spaceplane.kernels.rigidbody.STATE_NAMES`).

    Examples
    --------
    >>> import math
    >>> from spaceplane.simulation.sixdof_ascent import initial_state, prepare_sixdof
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare_sixdof(load_vehicle(), earth="wgs84")   # from (0, 0), heading east, zero inertial rates
    >>> ic = jsbsim_initial_state(setup.launch, initial_state(setup))
    >>> ic["ic/lat-gc-rad"], ic["ic/long-gc-rad"], ic["ic/psi-true-rad"] == math.pi / 2
    (0.0, 0.0, True)
    >>> rates = math.hypot(ic["ic/p-rad_sec"], ic["ic/q-rad_sec"], ic["ic/r-rad_sec"])   # relative to the Earth
    >>> bool(math.isclose(rates, setup.launch.planet.omega_rad_s))   # the Earth's rotation, come off
    True
    """
    planet = launch.planet
    r_e, C_eb = earth_fixed(launch, x0[None])
    _, lon, lat_gc, C_ne = _geodetic_frames(planet, r_e)
    psi, theta, phi = _euler_321(C_ne @ C_eb)
    radius = float(np.linalg.norm(r_e[0]))
    omega_b = C_eb[0].T @ np.array([0.0, 0.0, planet.omega_rad_s])
    rates = x0[[rb.I_P, rb.I_Q, rb.I_R]] - omega_b
    from spaceplane.interop.jsbsim_export import M_TO_FT

    return {
        "ic/long-gc-rad": float(lon[0]),
        "ic/lat-gc-rad": float(lat_gc[0]),
        "ic/h-sl-ft": float(radius - sea_level_radius(planet, lat_gc[0])) * M_TO_FT,
        "ic/psi-true-rad": float(psi[0]),
        "ic/theta-rad": float(theta[0]),
        "ic/phi-rad": float(phi[0]),
        "ic/u-fps": float(x0[rb.I_U]) * M_TO_FT,
        "ic/v-fps": float(x0[rb.I_V]) * M_TO_FT,
        "ic/w-fps": float(x0[rb.I_W]) * M_TO_FT,
        "ic/p-rad_sec": float(rates[0]),
        "ic/q-rad_sec": float(rates[1]),
        "ic/r-rad_sec": float(rates[2]),
    }


def _closed_loop_scalars(ex, alpha_hold_rad) -> np.ndarray:
    """The closed-loop kernel's scalars for the export's SAS: held alpha, constant thrust, no gusts."""
    cl = np.zeros(ck.N_CL)
    cl[ck.C_RAMP] = 0.0  # no engine model: constant thrust T_I, constant mass
    cl[ck.C_TI] = ex.reference.thrust_N
    cl[ck.C_TSCALE] = 1.0
    cl[ck.C_SPAN] = ex.span_m
    cl[ck.C_L] = cl[ck.C_CELL] = 1.0  # gust scales (unused without gusts)
    for i, s in enumerate(("elevator", "aileron", "rudder")):
        a = ex.actuators[s]
        cl[ck.C_TAU + i] = a.time_constant_s
        cl[ck.C_POS + i] = math.radians(a.position_limit_deg)
        cl[ck.C_RATE + i] = math.radians(a.rate_limit_deg_per_s)
    cl[ck.C_QLOOP] = 0.0
    cl[ck.C_AHOLD] = alpha_hold_rad
    cl[ck.C_GUST] = ck.GUST_NONE
    cl[ck.C_LAT] = 1.0
    return cl


def cross_check_closed_loop(
    vehicle,
    mach,
    duration_s=20.0,
    *,
    gains="step1",
    controls=None,
    dt_s=0.001,
    record_every=10,
    config="clean",
    mach_dependence="interpolated",
    sas_alpha="held",
    workdir=None,
    earth="spherical",
    launch_latitude_deg=None,
    launch_longitude_deg=None,
    azimuth_deg=None,
) -> CrossCheck:
    """The closed loop of both: JSBSim flying the export's ``<flight_control>`` (eqs 22, 26, 27 and
    the actuators) against our closed-loop kernel (:mod:`spaceplane.kernels.closedloop`) with the
    same gains, actuators and pilot input.

    Our kernel holds alpha_c = alpha0(M0) and adds the trim deflection that zeroes C_m at alpha_c;
    the export does the same with ``sas_alpha="held"`` (default here). Its own default,
    ``sas_alpha="row"``, feeds back alpha - alpha0(M) about each Mach row's trim: the same law
    where alpha0 does not change with Mach (``mach_dependence="frozen"``), and different by
    (alpha0(M) - alpha0(M0)) (C_m,alpha / C_m,de + K1) in the elevator command otherwise.

    Parameters
    ----------
    vehicle : Vehicle
    mach : float
        Reference point.
    duration_s : float
        Flight time [s].
    gains : {"step1", "step2"}
        The §5 design, scheduled in Mach (the export's table, given to both).
    controls : callable, optional
        Pilot input (default :func:`doublet_inputs`), added to the augmentation before the actuators.
    dt_s : float
        Step of both [s].
    record_every : int
        Keep one step in this many.
    config : str
        Derivative table.
    mach_dependence : {"interpolated", "frozen"}
        Coefficient (and gain) tables over Mach in both, or frozen at M0 in both.
    sas_alpha : {"held", "row"}
        The export's pitch-loop law (:func:`~spaceplane.interop.jsbsim_export.build_export`):
        ``"held"`` is our kernel's; ``"row"`` (the export's default) feeds back alpha - alpha0(M).
    workdir : path-like, optional
        Where the export is written (default a temporary folder).
    earth : {"spherical", "wgs84"}
        The planet, as :func:`cross_check` (over the rotating Earth the export's augmentation feeds
        back the inertial rates, as our kernel's does). Our records' theta and Phi are relative to
        the geocentric local level, JSBSim's to the geodetic axes: the same on the equator (the
        default start), apart by the two latitudes' difference elsewhere (where the roll loop's
        K4 Phi differs by it too).
    launch_latitude_deg, launch_longitude_deg, azimuth_deg : float, optional
        ``earth="wgs84"``: the start, as :func:`cross_check`.

    Returns
    -------
    CrossCheck
        ``ours`` from the closed-loop kernel's records (no heading: ``psi_deg`` is NaN).

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> from spaceplane.vehicles import load_vehicle
    >>> c = cross_check_closed_loop(load_vehicle(), 4.0, 2.0)   # step-1 SAS, the elevator doublet at 1 s
    >>> e = c.max_errors()
    >>> e["alpha_deg"] < 1e-3, e["q_degps"] < 1e-2, e["V_percent"] < 1e-4   # [deg], [deg/s], [%]: the same flight
    (True, True, True)
    >>> e["beta_deg"], e["p_degps"], e["r_degps"]               # before the rudder doublet at 3 s: symmetric
    (0.0, 0.0, 0.0)
    """
    if gains not in ("step1", "step2"):
        raise SpaceplaneError(f"gains must be step1 or step2 for the closed loop, not {gains!r}")
    controls = doublet_inputs() if controls is None else controls
    ex = build_export(
        vehicle,
        mach,
        gains=gains,
        config=config,
        mach_dependence=mach_dependence,
        sas_alpha=sas_alpha,
        earth=earth,
        launch_latitude_deg=launch_latitude_deg,
        launch_longitude_deg=launch_longitude_deg,
        azimuth_deg=azimuth_deg,
    )
    opts = dict(MATCHED, mach_dependence=mach_dependence)
    fc = condition_from_table(vehicle, float(mach))
    model = sixdof_model(vehicle, fc, config=config, n_extra=ck.N_STATE - rb.N_RIGID, **opts)
    x0, launch, initial, extra = model.reference_state(), None, None, None
    if ex.earth == "wgs84":
        model, launch = _rotating_model(model, ex)
        x0[rb.I_H] = launch.h_state_m
        initial = jsbsim_initial_state(launch, x0)
        extra = ROTATING_PROPERTIES
    with tempfile.TemporaryDirectory(prefix="spaceplane-jsbsim-") as tmp:
        root = tmp if workdir is None else workdir
        write_export(ex, root)
        theirs = J.fly(
            J.start(J.load(ex, root, dt_s), initial=initial),
            duration_s,
            controls,
            record_every=record_every,
            extra=extra,
        )
    par = model.par.copy()
    par[rb.P_T0] = 0.0  # the closed loop supplies the thrust
    n = int(round(duration_s / dt_s))
    # JSBSim's flight control sees the pilot input set before a step at the step's end, through a
    # trapezoidal lag: the mean of consecutive samples, one step later, held over each step, is the
    # same signal to O(dt^2).
    names = ("elevator", "aileron", "rudder")
    u = np.array([[controls(k * dt_s).get(s, 0.0) for s in names] for k in range(n + 1)])
    ext = np.ascontiguousarray(np.vstack([np.zeros((1, 3)), 0.5 * u[:1], 0.5 * (u[:-3] + u[1:-2])]))
    assert ex.gains is not None  # built with step1 or step2 gains
    K = np.column_stack([ex.gains[f"K{i + 1}"] for i in range(6)])[None]
    one = np.ones(1)
    off = gust_filter_parameters(axes="")  # no gusts: the filters switched off
    summary, hist, n_rec, _ = ck.simulate_batch(
        x0[None],
        par[None],
        model.aero_mach,
        model.aero,
        model.polar_mach,
        model.polar,
        model.atm,
        _closed_loop_scalars(ex, fc.alpha_rad)[None],
        np.ascontiguousarray(ex.machs, dtype=float),
        K,
        one * fc.mach,
        one[None] * 0.0,
        one * fc.mach,
        one * fc.alpha_rad,
        0.0,
        1.0e5,
        np.ones((3, 2)),
        0.0,
        100.0,
        np.ones((2, 2)),
        np.zeros((1, 2)),
        off.table,
        off.coef,
        np.zeros((1, 1)),
        ext,
        dt_s,
        duration_s + 0.5 * dt_s,
        1.0e9,
        record_every,
        n // record_every + 1,
        0.0,
        1.0,
        1,
    )
    rows = hist[0, : n_rec[0]]
    rec = {name: rows[:, i] for i, name in enumerate(ck.REC_NAMES)}
    ours = {k: rec[k] if k in rec else np.full(len(rows), np.nan) for k in J.HISTORY_KEYS}
    m = min(len(rows), len(theirs["time_s"]))
    if m < len(theirs["time_s"]):
        raise SpaceplaneError(f"our closed loop stopped at t = {summary[0, 0]:.3f} s (angles or rates out of bounds)")
    if launch is not None:
        ours.update(_recorded_position(launch, rec))
    jsb = theirs
    ours["time_s"] = jsb["time_s"]
    diff = {k: ours[k] - jsb[k] for k in jsb if k != "time_s"}
    for k in ANGLE_KEYS + ("longitude_deg",):
        if k in diff:
            diff[k] = (diff[k] + 180.0) % 360.0 - 180.0
    options = {
        "model": opts,
        "gains": gains,
        "sas_alpha": sas_alpha,
        "dt_s": dt_s,
        "duration_s": duration_s,
        "record_every": record_every,
        "closed_loop": True,
    }
    if launch is not None:
        options.update(
            earth="wgs84",
            launch_latitude_deg=launch.latitude_deg,
            launch_longitude_deg=launch.longitude_deg,
            azimuth_deg=launch.azimuth_deg,
        )
    return CrossCheck(ours=ours, jsbsim=jsb, difference=diff, mach=float(mach), options=options)


def _recorded_position(launch, rec) -> dict:
    """Geodetic latitude and longitude [deg] of the closed-loop kernel's records over the rotating Earth
    (their downrange and cross-range give the radial's direction, their air altitude the radius)."""
    a = launch.planet.radius_m
    lam, phi = rec["downrange_m"] / a, rec["crossrange_m"] / a
    er = np.stack([np.cos(phi) * np.cos(lam), np.cos(phi) * np.sin(lam), -np.sin(phi)], axis=-1) @ launch.axes.T
    lat_gc = np.arctan2(er[:, 2], np.hypot(er[:, 0], er[:, 1]))
    r_e = (rec["h_m"] + sea_level_radius(launch.planet, lat_gc))[:, None] * er
    lat, lon, _, _ = _geodetic_frames(launch.planet, r_e)
    return {"latitude_deg": np.degrees(lat), "longitude_deg": np.degrees(lon)}
