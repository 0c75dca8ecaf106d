"""The 6-DOF ascent in turbulence with both control loops and limited actuators (the paper's §7
future work).

The nonlinear rigid body of :mod:`spaceplane.kernels.rigidbody` (Table 1 polar at the flight alpha
and Mach number, Table A.2 moment, side-force, rotary and control derivatives interpolated in Mach)
flown by the closed loop of :mod:`spaceplane.kernels.closedloop`: the dynamic-pressure controller
of App. 3 with the §6 feed-forward, the pitch loop K1, K2 (eq 22), the lateral loops K3-K6 (eqs 26,
27) scheduled in Mach (step 1 or step 2 of :func:`spaceplane.control.schedule.design_schedule`),
first-order actuators with the vehicle file's ``[actuators]`` position and rate limits, and
MIL-F-8785C Dryden or von Karman gusts in u, v, w, p (:mod:`spaceplane.environment.gust_filters`), or
the paper's frozen vertical gust of eq 34.

Where it meets §6 (:mod:`spaceplane.simulation.ascent`): the same initial condition, engine model,
eq (14) ramp, Q controller, feed-forward alpha(M), gust intensity table and, with
``turbulence="paper"``, the very same frozen-gust numbers for the same seed (the cell index is the
horizontal distance flown, eq 40's x). Where it differs, by construction: the full nonlinear
moments instead of eq (35)'s interpolated linear perturbations; the elevator's own lift about the
trim (C_Z,de times the feedback deflection); gravity mu/r^2 with ``earth="spherical"`` (§6 keeps g
constant but has the V/R of eq 39, which only the spherical Earth provides); and actuator lag.

Seeds: one ``numpy.random.Generator`` per run draws the run's noise (the gust filters' normals in
step order, :func:`~spaceplane.environment.gust_filters.gust_noise`, or the frozen-gust normals), so a run depends on its seed only, not on the batch or worker count.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from spaceplane import config
from spaceplane.control.schedule import design_schedule
from spaceplane.dynamics.sixdof import sixdof_model, state_from_paper
from spaceplane.environment.gust_filters import gust_filter_parameters, gust_noise
from spaceplane.errors import SpaceplaneError
from spaceplane.formatting import history_csv
from spaceplane.kernels import closedloop as ck
from spaceplane.kernels import rigidbody as rb
from spaceplane.reference import as_conditions
from spaceplane.simulation.ascent import build_plant, gust_arrays, prepare

if TYPE_CHECKING:
    from spaceplane.control.schedule import GainSchedule
    from spaceplane.dynamics.sixdof import SixDofModel
    from spaceplane.environment.gust_filters import GustFilters
    from spaceplane.environment.planet import Planet
    from spaceplane.simulation.ascent import Setup

__all__ = [
    "DEG",
    "GAINS",
    "TURBULENCE",
    "EARTH",
    "DEFAULT_DT_S",
    "DEMAND_BIN_WIDTH",
    "HISTORY_UNITS",
    "SixDofSetup",
    "LaunchSite",
    "SixDofResult",
    "actuator_scalars",
    "prepare_sixdof",
    "initial_state",
    "run_batch_sixdof",
    "result_from_rows",
    "simulate_sixdof",
    "fly_reference_point",
]

DEG = math.pi / 180.0
GAINS = ("step1", "step2")
TURBULENCE = ("dryden", "von-karman", "paper", "none")
EARTH = ("flat", "spherical", "curved", "wgs84")
#: Default RK4 step [s] (as §6; the actuators' 20 1/s and the placed short period are resolved).
DEFAULT_DT_S = config.defaults["sixdof.dt_s"]
#: Width of the demand envelope's Mach bins (:attr:`SixDofSetup.demand_bins`).
DEMAND_BIN_WIDTH = 0.25
HISTORY_UNITS = dict(
    zip(
        ck.REC_NAMES,
        (
            "s",
            "-",
            "m",
            "m/s",
            "deg",
            "deg",
            "deg",
            "deg",
            "deg",
            "deg/s",
            "deg/s",
            "deg/s",
            "Pa",
            "deg",
            "deg",
            "deg",
            "deg",
            "deg",
            "deg",
            "deg",
            "m/s",
            "m/s",
            "m/s",
            "deg/s",
            "kg",
            "N",
            "m",
            "m",
        ),
    )
)


@dataclass
class SixDofSetup:
    """Everything the closed-loop kernel needs, built once per vehicle and options (reused by campaigns).

    Attributes
    ----------
    base : Setup
        The §6 setup (:func:`spaceplane.simulation.ascent.prepare`): initial condition, engine and
        gust-intensity tables, Q controller, feed-forward.
    model : SixDofModel
        Rigid-body parameters (``aero_base="polar"``, derivatives interpolated in Mach).
    schedule : GainSchedule
    K : ndarray (n, 6)
        K1..K6 at the schedule's Mach numbers.
    cl : ndarray (N_CL,)
        Closed-loop scalars of :mod:`spaceplane.kernels.closedloop`.
    options : dict
    gusts : GustFilters or None
        The continuous gust filters (None: none or the paper's gust).
    launch : LaunchSite or None
        The launch site over the rotating Earth (``earth="wgs84"``).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare_sixdof(load_vehicle())
    >>> setup.K.shape, [float(x) for x in setup.limits_deg["rudder"]]   # K1-K6 at seven points; rudder travel and rate
    ((7, 6), [27.0, 14.0])
    """

    base: Setup
    model: SixDofModel
    schedule: GainSchedule
    K: np.ndarray
    cl: np.ndarray
    options: dict
    gusts: GustFilters | None = None
    launch: LaunchSite | None = None

    @property
    def demand_bins(self) -> tuple[float, float, int]:
        """Mach bins of the demand envelope (lower edge, width, count): :data:`DEMAND_BIN_WIDTH` wide,
        from the bin edge below the initial Mach number to the bin holding the final one."""
        w = DEMAND_BIN_WIDTH
        lo = math.floor(self.base.initial.mach / w) * w
        return lo, w, int((self.base.mach_final - lo) / w) + 1

    @property
    def demand_mach(self) -> np.ndarray:
        """Centres of :attr:`demand_bins`."""
        lo, w, n = self.demand_bins
        return lo + w * (np.arange(n) + 0.5)

    @property
    def limits_deg(self) -> dict:
        """Position and rate limits per surface [deg, deg/s]."""
        c = self.cl
        return {
            s: (c[ck.C_POS + i] / DEG, c[ck.C_RATE + i] / DEG) for i, s in enumerate(("elevator", "aileron", "rudder"))
        }


@dataclass(frozen=True)
class LaunchSite:
    """Where the ascent starts over the rotating Earth, and the kernel's frame there.

    Attributes
    ----------
    planet : Planet
        The rotating planet (:func:`spaceplane.environment.planet.get_planet`).
    latitude_deg, longitude_deg : float
        Geodetic latitude and longitude of the start [deg].
    azimuth_deg : float
        Heading of the initial flight path from north [deg] (90: east).
    h_state_m : float
        The kernel's altitude state at the start: ``|r| - a`` (the air data's altitude is the initial one).
    axes : ndarray (3, 3)
        Columns: the launch frame's axes (radial, downrange, their cross product) in the Earth-fixed frame.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> site = prepare_sixdof(load_vehicle(), earth="wgs84").launch    # default: from (0, 0), heading east
    >>> site.planet.name, site.latitude_deg, site.longitude_deg, site.azimuth_deg
    ('wgs84', 0.0, 0.0, 90.0)
    """

    planet: Planet
    latitude_deg: float
    longitude_deg: float
    azimuth_deg: float
    h_state_m: float
    axes: np.ndarray

    @classmethod
    def at(cls, planet, latitude_deg: float, longitude_deg: float, azimuth_deg: float, h_m: float) -> LaunchSite:
        """The launch frame at geodetic ``latitude_deg``, ``longitude_deg`` and altitude ``h_m``, heading
        ``azimuth_deg``.

        Parameters
        ----------
        planet : Planet
        latitude_deg, longitude_deg, azimuth_deg, h_m : float
        """
        lon = longitude_deg * DEG
        p0 = planet.position(latitude_deg * DEG, lon, h_m)
        r0 = float(np.linalg.norm(p0))
        er = p0 / r0
        sc = er[2]
        cc = math.hypot(er[0], er[1])
        north = np.array([-sc * math.cos(lon), -sc * math.sin(lon), cc])  # geocentric north (the same meridian)
        east = np.array([-math.sin(lon), math.cos(lon), 0.0])
        sa, ca = math.sin(azimuth_deg * DEG), math.cos(azimuth_deg * DEG)
        axes = np.column_stack([er, ca * north + sa * east, sa * north - ca * east])
        return cls(planet, float(latitude_deg), float(longitude_deg), float(azimuth_deg), r0 - planet.radius_m, axes)

    def earth_axis(self) -> np.ndarray:
        """The Earth's rotation axis in the launch frame (the kernel's ``k``)."""
        return self.axes.T @ np.array([0.0, 0.0, 1.0])

    def geodetic(self, h_state_m: float, downrange_m: float, crossrange_m: float) -> tuple[float, float, float]:
        """Geodetic latitude, longitude [deg] and altitude [m] of a kernel position.

        Parameters
        ----------
        h_state_m, downrange_m, crossrange_m : float
            The kernel's ``h``, ``x``, ``y`` (:data:`spaceplane.kernels.rigidbody.STATE_NAMES`).
        """
        from spaceplane.kernels.rigidcore import geodetic

        a = self.planet.radius_m
        r = a + h_state_m
        lam, phi = downrange_m / a, crossrange_m / a
        local = r * np.array([math.cos(phi) * math.cos(lam), math.cos(phi) * math.sin(lam), -math.sin(phi)])
        x, y, z = self.axes @ local
        lat, _, _, slon, clon, h = geodetic(self.planet.kernel_params(), float(x), float(y), float(z))
        return lat / DEG, math.atan2(slon, clon) / DEG, float(h)


@dataclass(frozen=True)
class SixDofResult:
    """One 6-DOF ascent and its summary (``spaceplane simulate --dof 6``).

    Attributes
    ----------
    history : Mapping[str, ndarray]
        Time histories (:data:`HISTORY_UNITS`).
    summary_values : Mapping[str, float]
        The kernel's summary (:data:`spaceplane.kernels.closedloop.SUM_NAMES`).
    demand : ndarray (n_bins, 6)
        Largest ``|command|`` per Mach bin [deg] (elevator about its trim, aileron, rudder), then 1
        where the surface was at a limit in that bin, else 0.
    demand_mach : ndarray (n_bins,)
        The bins' centres.
    seed : int or None
    options : Mapping
    limits_deg : Mapping

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> r = simulate_sixdof(v, seed=3, setup=prepare_sixdof(v))
    >>> r.seed, r.summary()["final_mach"], "beta_deg" in r.history
    (3, 12.0, True)
    """

    history: Mapping[str, np.ndarray]
    summary_values: Mapping[str, float]
    demand: np.ndarray
    demand_mach: np.ndarray
    seed: int | None
    options: Mapping[str, object] = field(default_factory=dict)
    limits_deg: Mapping[str, tuple] = field(default_factory=dict)
    launch: LaunchSite | None = None

    def __post_init__(self):
        for name in ("history", "summary_values", "options", "limits_deg"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))

    @property
    def stable(self) -> bool:
        """Reached the final Mach number with bounded angles and rates."""
        return bool(self.summary_values["completed"])

    def summary(self) -> dict:
        """The result keys of ``spaceplane simulate --dof 6 --json``."""
        s = self.summary_values
        out: dict[str, Any] = {k: float(s[k]) for k in ("final_time_s", "final_mach")}
        out["stable"] = self.stable
        for k in (
            "max_abs_elevator_deg",
            "max_abs_aileron_deg",
            "max_abs_rudder_deg",
            "max_abs_beta_deg",
            "max_abs_phi_deg",
            "max_abs_q_deviation_percent",
        ):
            out[k] = float(s[k])
        out["saturated_fraction"] = {k: float(s[f"saturated_{k}"]) for k in ("elevator", "aileron", "rudder")}
        out["lost_by"] = self.lost_by
        if self.launch is not None:  # over the rotating Earth
            out["final_inertial_speed_mps"] = float(s["final_inertial_speed_mps"])
            lat, lon, _ = self.launch.geodetic(s["final_h_state_m"], s["final_downrange_m"], s["final_crossrange_m"])
            out["final_latitude_deg"] = lat
            out["final_longitude_deg"] = lon
        return out

    @property
    def lost_by(self) -> str | None:
        """Why the run stopped short of the final Mach number (:data:`spaceplane.kernels.closedloop.LOST_CAUSES`:
        "alpha", "q", "beta", "phi", "altitude", "non-finite", "time"), None when it reached it; it was lost at
        ``final_mach``."""
        return ck.LOST_CAUSES[int(self.summary_values["lost_cause"])]

    def history_csv(self) -> str:
        """The time histories as CSV text, header ``name [unit]``."""
        return history_csv(self.history, HISTORY_UNITS)


def _schedule(vehicle, gains, schedule, reference):
    if schedule is not None:
        return schedule
    if gains not in GAINS:
        raise SpaceplaneError(f"unknown gains {gains!r}; use one of {', '.join(GAINS)}")
    return design_schedule(vehicle, step=1 if gains == "step1" else 2, reference=reference)


def actuator_scalars(vehicle, cl):
    """Write the vehicle's ``[actuators]`` lag, position and rate limits into ``cl`` (SI).

    Parameters
    ----------
    vehicle : Vehicle
    cl : ndarray (N_CL,)

    Examples
    --------
    >>> import math
    >>> import numpy as np
    >>> from spaceplane.kernels import closedloop
    >>> from spaceplane.vehicles import load_vehicle
    >>> cl = np.zeros(closedloop.N_CL)
    >>> _ = actuator_scalars(load_vehicle(), cl)                # fills cl in place (and returns it)
    >>> names = list(closedloop.CL_NAMES)
    >>> float(cl[names.index("tau_r")]), bool(np.isclose(cl[names.index("pos_r")], math.radians(27.0)))   # SI: s, rad
    (0.05, True)
    """
    for i, s in enumerate(("elevator", "aileron", "rudder")):
        a = vehicle.actuators[s]
        cl[ck.C_TAU + i] = a.time_constant_s
        cl[ck.C_POS + i] = a.position_limit_deg * DEG
        cl[ck.C_RATE + i] = a.rate_limit_deg_per_s * DEG
    return cl


def _launch_site(earth, planet, latitude_deg, longitude_deg, azimuth_deg, h_m):
    """The :class:`LaunchSite` of ``earth="wgs84"`` (None otherwise), the arguments checked."""
    given = [
        n
        for n, v in (("launch latitude", latitude_deg), ("launch longitude", longitude_deg), ("azimuth", azimuth_deg))
        if v is not None
    ]
    if earth != "wgs84":
        if given:
            raise SpaceplaneError(f"a {given[0]} needs the rotating Earth (earth 'wgs84', not {earth!r})")
        return None
    lat = 0.0 if latitude_deg is None else float(latitude_deg)
    lon = 0.0 if longitude_deg is None else float(longitude_deg)
    az = 90.0 if azimuth_deg is None else float(azimuth_deg)
    if not (math.isfinite(lat) and -90.0 < lat < 90.0):
        raise SpaceplaneError(f"launch latitude {lat:g} deg is outside (-90, 90)")
    if not (math.isfinite(lon) and -360.0 <= lon <= 360.0):
        raise SpaceplaneError(f"launch longitude {lon:g} deg is outside [-360, 360]")
    if not (math.isfinite(az) and -360.0 <= az <= 360.0):
        raise SpaceplaneError(f"azimuth {az:g} deg is outside [-360, 360]")
    if planet is None:
        from spaceplane.environment.planet import get_planet

        planet = get_planet("wgs84")
    return LaunchSite.at(planet, lat, lon, az, h_m)


def prepare_sixdof(
    vehicle,
    *,
    gains: str | None = None,
    turbulence: str | None = None,
    severity=None,
    earth: str | None = None,
    dt: float | None = None,
    record_dt: float | None = None,
    lateral: bool = True,
    schedule=None,
    feedforward: str | None = None,
    reference="auto",
    launch_latitude_deg: float | None = None,
    launch_longitude_deg: float | None = None,
    azimuth_deg: float | None = None,
    planet=None,
) -> SixDofSetup:
    """Build the closed-loop kernel's inputs (see :func:`~spaceplane.simulation.sixdof_ascent.simulate_sixdof`
    for the options).

    Parameters
    ----------
    vehicle : Vehicle
    gains : {"step1", "step2"}
    turbulence : {"dryden", "von-karman", "paper", "none"}
    severity : str or float
    earth : {"flat", "spherical", "curved", "wgs84"}
        ``"curved"``: the spherical Earth's curvature with constant g, as §6's eqs (38)-(40);
        ``"wgs84"``: the rotating oblate Earth with J2 gravity (the module notes of
        :mod:`spaceplane.kernels.rigidbody`), from a launch site.
    dt, record_dt : float
    lateral : bool
        Fly the lateral states and gusts (False: v, p, r, Phi and the lateral surfaces held at zero).
    schedule : GainSchedule, optional
        Reused instead of a new design.
    feedforward : {"reference", "initial"}
    reference : FlightConditions or {"auto", "table", "trajectory"}
        Reference points (:mod:`spaceplane.reference`; a name is resolved once here): the gains are
        designed at them, the aerodynamic model is built about the one nearest the initial Mach
        number, and their flown ascent gives the initial condition and Q0.
    launch_latitude_deg, launch_longitude_deg : float, optional
        ``earth="wgs84"``: geodetic latitude and longitude of the start [deg] (default 0, 0); the
        initial condition's altitude is above the ellipsoid there.
    azimuth_deg : float, optional
        ``earth="wgs84"``: heading of the initial flight path from north [deg] (default 90, east).
        The initial speed, flight-path angle and the Q controller's airspeed are relative to the
        rotating atmosphere.
    planet : Planet, optional
        ``earth="wgs84"``: another rotating planet than WGS-84 (e.g. with its rotation or J2 set to zero).

    Options left at None take :data:`spaceplane.config.defaults` (``"sixdof.*"``).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare_sixdof(load_vehicle())
    >>> setup.options["gains"], setup.options["earth"], setup.options["turbulence"]
    ('step1', 'spherical', 'dryden')
    """
    gains = config.get("sixdof.gains", gains)
    turbulence = config.get("sixdof.turbulence", turbulence)
    severity = config.get("sixdof.severity", severity)
    earth = config.get("sixdof.earth", earth)
    dt = config.get("sixdof.dt_s", dt)
    record_dt = config.get("sixdof.record_dt_s", record_dt)
    feedforward = config.get("sixdof.feedforward", feedforward)
    if turbulence not in TURBULENCE:
        raise SpaceplaneError(f"unknown turbulence model {turbulence!r}; use one of {', '.join(TURBULENCE)}")
    if earth not in EARTH:
        raise SpaceplaneError(f"unknown earth model {earth!r}; use one of {', '.join(EARTH)}")
    reference = as_conditions(vehicle, reference)
    sched = _schedule(vehicle, gains, schedule, reference)
    plant = build_plant(vehicle, schedule=sched, reference=reference)
    base = prepare(
        vehicle,
        plant=plant,
        turbulence="paper" if turbulence == "paper" else "none",
        severity=severity,
        dt=dt,
        record_dt=record_dt,
        feedforward=feedforward,
        reference=reference,
        point_mass="perturbed",
    )
    init = base.initial
    # the model's point: the reference point nearest the initial Mach number that the derivative table covers
    lo, hi = vehicle.derivative_table("clean").mach_range
    fc = reference.at([reference.clamp(min(max(init.mach, lo), hi))])[0]
    launch = _launch_site(earth, planet, launch_latitude_deg, launch_longitude_deg, azimuth_deg, init.h_m)
    model = sixdof_model(
        vehicle,
        fc,
        gravity="exact",
        earth="flat" if earth == "flat" else "spherical",
        mach_dependence="interpolated",
        aero_base="polar",
        conditions=reference,
    )
    par = model.par
    if earth == "curved":
        par[rb.P_EARTH] = 2.0
    if launch is not None:
        pl = launch.planet
        par[rb.P_EARTH] = rb.EARTH_ROTATING
        par[rb.P_RE] = pl.radius_m
        par[rb.P_OMEGA], par[rb.P_J2], par[rb.P_MU] = pl.omega_rad_s, pl.j2, pl.mu_m3_s2
        par[rb.P_E2] = pl.flattening * (2.0 - pl.flattening)
        par[rb.P_KX : rb.P_KX + 3] = launch.earth_axis()
    # the real atmosphere (not scaled to one reference point), rate derivatives with the flight
    # airspeed, speed dependence through the Mach rows, thrust from the closed loop
    par[rb.P_LNRHO_OFF], par[rb.P_A_SCALE] = 0.0, 1.0
    par[rb.P_VRATE] = 0.0
    par[rb.P_M0] = 0.0
    par[rb.P_T0] = par[rb.P_DTDV] = par[rb.P_DTDH] = 0.0
    cl = np.zeros(ck.N_CL)
    env = vehicle.environment
    asc = vehicle.ascent
    cl[ck.C_Q0] = base.dynamic_pressure_Pa
    cl[ck.C_G0] = env.gravity_mps2
    cl[ck.C_RAMP] = max(asc.thrust_ramp_s, 1e-9)
    cl[ck.C_TI] = init.thrust_N
    cl[ck.C_TSCALE] = 1.0
    cl[ck.C_SPAN] = vehicle.geometry.span_m
    cl[ck.C_L] = base.cell_m
    actuator_scalars(vehicle, cl)
    cl[ck.C_QLOOP] = 1.0
    cl[ck.C_GUST] = {"none": ck.GUST_NONE, "paper": ck.GUST_PAPER}.get(turbulence, ck.GUST_FILTERS)
    gusts = None
    if cl[ck.C_GUST] == ck.GUST_FILTERS:
        gusts = gust_filter_parameters(
            severity, turbulence, axes="uvwp" if lateral else "uw", span_m=vehicle.geometry.span_m
        )
    cl[ck.C_LAT] = 1.0 if lateral else 0.0
    cl[ck.C_CELL] = base.cell_m
    K = np.hstack([np.asarray(sched.K_longitudinal, float), np.asarray(sched.K_lateral, float)])
    opts = {
        "dof": 6,
        "gains": gains if schedule is None else f"step{sched.step}",
        "turbulence": turbulence,
        "severity": severity,
        "probability": base.probability,
        "earth": earth,
        "dt_s": float(dt),
        "lateral": bool(lateral),
        "feedforward": feedforward,
        "design_mach": sched.mach.tolist(),
        "q0_kPa": base.dynamic_pressure_Pa / 1e3,
        "reference": reference.source,
    }
    if launch is not None:
        opts.update(
            launch_latitude_deg=launch.latitude_deg,
            launch_longitude_deg=launch.longitude_deg,
            azimuth_deg=launch.azimuth_deg,
        )
    return SixDofSetup(base=base, model=model, schedule=sched, K=K, cl=cl, options=opts, gusts=gusts, launch=launch)


def initial_state(setup: SixDofSetup) -> np.ndarray:
    """The §6 initial condition as a 6-DOF state: V_I at alpha_I, pitched gamma_I + alpha_I, wings level
    (with the Q controller the kernel starts the pitch rate at the trimmed climb's q_ref).

    Parameters
    ----------
    setup : SixDofSetup

    Examples
    --------
    >>> import math
    >>> from spaceplane.vehicles import load_vehicle
    >>> x0 = initial_state(prepare_sixdof(load_vehicle()))
    >>> round(float(x0[0])), round(math.hypot(x0[3], x0[5]), 1)   # h and V of section 3.2's start: 3057 m, 462.1 m/s
    (3057, 462.1)
    """
    init = setup.base.initial
    a, g = init.alpha_deg * DEG, init.gamma_deg * DEG
    z = np.array([a, 0.0, init.V_mps * math.cos(a), 0.0, 0.0, 0.0, g + a, 0.0, init.h_m])
    x = state_from_paper(z, init.mass_kg, ck.N_STATE - rb.N_RIGID)
    if setup.launch is not None:  # the radius of the start's altitude above the ellipsoid
        x[rb.I_H] = setup.launch.h_state_m
    return x


def run_batch_sixdof(
    setup: SixDofSetup,
    rngs,
    *,
    record=True,
    chunk: int = 4,
    mass_scale=None,
    thrust_scale=None,
    gain_scale=None,
    q_gain_scale=None,
):
    """Integrate one batch (one Generator per run), in chunks of ``chunk`` runs on threads.

    Each chunk draws its runs' gust normals and flies them on one of ``numba.get_num_threads()``
    threads (:func:`spaceplane.kernels.closedloop.map_on_threads`), so the draws run in parallel too
    and a chunk's normals (about 2 MB per Dryden run) stay small; small chunks balance the threads
    better than large ones (``benchmarks/bench_sixdof_ascent.py`` times them). A run's result does not
    depend on the chunk or thread count.

    Parameters
    ----------
    setup : SixDofSetup
    rngs : sequence of numpy.random.Generator
        One per run: the gust filters' normals in step order, or the frozen-gust normals.
    record : bool
        Record time histories.
    chunk : int
        Runs per kernel call (per thread task).
    mass_scale, thrust_scale, gain_scale, q_gain_scale : array_like, optional
        Per-run factors on the initial mass, the maximum thrust, K1..K6 and the Q controller's K(M).

    Returns
    -------
    summary : ndarray (R, N_SUM)
    history : ndarray (R, n, N_REC) or None
    n_rec : ndarray (R,)
    demand : ndarray (R, n_bins, 6)

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare_sixdof(load_vehicle())
    >>> summary, history, n_recorded, demand = run_batch_sixdof(setup, [np.random.default_rng(3)])
    >>> summary.shape[0], history.shape[0], int(n_recorded[0]) <= history.shape[1]   # one run
    (1, 1, True)
    >>> again = run_batch_sixdof(setup, [np.random.default_rng(3)], record=False)[0]
    >>> bool(np.array_equal(again, summary))                     # the same seed, the same run
    True
    """
    base, m = setup.base, setup.model
    off = gust_filter_parameters(axes="")
    g_table, g_coef = (setup.gusts or off).table, (setup.gusts or off).coef
    R = len(rngs)
    n_steps = int(base.t_max / base.dt) + 2
    n_record = int(base.t_max / base.dt / base.record_every) + 2 if record else 1
    x0 = initial_state(setup)
    ms = np.ones(R) if mass_scale is None else np.asarray(mass_scale, float)
    ts = np.ones(R) if thrust_scale is None else np.asarray(thrust_scale, float)
    gs = np.ones(R) if gain_scale is None else np.asarray(gain_scale, float)
    qs = np.ones(R) if q_gain_scale is None else np.asarray(q_gain_scale, float)
    sim = base.model  # the §6 set-up's tables (spaceplane.simulation._kernel.SimulationModel)
    atm_h0, atm_dh, atm_table = sim.atm_h0, sim.atm_dh, sim.atm
    env = np.ascontiguousarray(atm_table[2:5])
    mm0, mdm, mtab = sim.mach_m0, sim.mach_dm, sim.mach_table
    ff_mach = np.ascontiguousarray(base.ff_mach)
    ff_alpha = np.ascontiguousarray(base.ff_alpha)
    d0, ddm, nd = setup.demand_bins

    def fly(start):  # one chunk: its gust normals drawn on its own thread, then the compiled loop
        idx = range(start, min(R, start + chunk))
        sub = [rngs[i] for i in idx]
        gf = setup.gusts
        noise = (
            np.stack([gust_noise(rng, n_steps, gf).reshape(-1) for rng in sub])
            if gf is not None
            else np.zeros((len(sub), 2))
        )
        gz = gust_arrays(base, sub)[0] if setup.cl[ck.C_GUST] == ck.GUST_PAPER else np.zeros((len(sub), 1))
        X0 = np.tile(x0, (len(sub), 1))
        X0[:, rb.I_M] *= ms[list(idx)]
        cl = np.tile(setup.cl, (len(sub), 1))
        cl[:, ck.C_TSCALE] = ts[list(idx)]
        cl[:, ck.C_TI] *= ms[list(idx)]
        K = setup.K[None] * gs[list(idx)][:, None, None]
        qg = base.q_gain[None] * qs[list(idx)][:, None]
        par = np.tile(m.par, (len(sub), 1))
        return ck.run_serial(
            X0,
            par,
            m.aero_mach,
            m.aero,
            m.polar_mach,
            m.polar,
            m.atm,
            cl,
            setup.schedule.mach,
            K,
            base.q_mach,
            qg,
            ff_mach,
            ff_alpha,
            float(atm_h0),
            float(atm_dh),
            env,
            float(mm0),
            float(mdm),
            mtab,
            noise,
            g_table,
            g_coef,
            gz,
            np.zeros((1, 3)),
            base.dt,
            base.t_max,
            base.mach_final,
            base.record_every if record else 10**12,
            n_record,
            d0,
            ddm,
            nd,
        )

    parts = ck.map_on_threads(fly, range(0, R, chunk))
    summary = np.concatenate([p[0] for p in parts])
    hist = np.concatenate([p[1] for p in parts]) if record else None
    return summary, hist, np.concatenate([p[2] for p in parts]), np.concatenate([p[3] for p in parts])


def result_from_rows(setup: SixDofSetup, s, rows, demand, seed) -> SixDofResult:
    """A :class:`SixDofResult` from one run's kernel output.

    Parameters
    ----------
    setup : SixDofSetup
    s : ndarray (N_SUM,)
    rows : ndarray (n, N_REC)
    demand : ndarray (n_bins, 3)
    seed : int or None

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> setup = prepare_sixdof(v)
    >>> s, h, n, d = run_batch_sixdof(setup, [np.random.default_rng(3)])
    >>> r = result_from_rows(setup, s[0], h[0, : n[0]], d[0], 3)
    >>> r.summary() == simulate_sixdof(v, seed=3, setup=setup).summary()
    True
    """
    history = {name: rows[:, i].copy() for i, name in enumerate(ck.REC_NAMES)}
    return SixDofResult(
        history=history,
        summary_values=dict(zip(ck.SUM_NAMES, map(float, s))),
        demand=demand,
        demand_mach=setup.demand_mach,
        seed=seed,
        options=setup.options,
        limits_deg=setup.limits_deg,
        launch=setup.launch,
    )


def simulate_sixdof(
    vehicle,
    *,
    seed: int | None = None,
    gains: str | None = None,
    turbulence: str | None = None,
    severity=None,
    earth: str | None = None,
    dt: float | None = None,
    record_dt: float | None = None,
    lateral: bool = True,
    setup: SixDofSetup | None = None,
    reference="auto",
    launch_latitude_deg: float | None = None,
    launch_longitude_deg: float | None = None,
    azimuth_deg: float | None = None,
) -> SixDofResult:
    """Fly the 6-DOF ascent (Mach 1.33 to the final Mach number) with both loops in turbulence.

    Parameters
    ----------
    vehicle : Vehicle
    seed : int or None
        Seed of the run's ``numpy.random.Generator``.
    gains : {"step1", "step2"}
        The stability augmentation of §5.1/§5.3 (step 1) or the minimum-norm step 2.
    turbulence : {"dryden", "von-karman", "paper", "none"}
        MIL-F-8785C u, v, w, p gusts, the paper's frozen vertical gust (eq 34), or none.
    severity : {"light", "moderate", "severe"} or float
        Probability of exceedance of the intensity.
    earth : {"flat", "spherical", "curved", "wgs84"}
        Constant g and no curvature, mu/r^2 and the turning horizon (eq 39's V/R), §6's curvature
        with constant g, or the rotating WGS-84 Earth with J2 from a launch site.
    dt, record_dt : float
        Integration step and recording interval [s].
    lateral : bool
        Fly the lateral states (False: the longitudinal motion only, as §6).
    setup : SixDofSetup, optional
        A prepared setup, reused across runs.
    reference : FlightConditions or {"auto", "table", "trajectory"}
        Reference points (see :func:`prepare_sixdof`).
    launch_latitude_deg, launch_longitude_deg, azimuth_deg : float, optional
        The launch site and heading over the rotating Earth (see :func:`prepare_sixdof`).

    Options left at None take :data:`spaceplane.config.defaults` (``"seed"``, ``"sixdof.*"``).

    Examples
    --------
    >>> from spaceplane.simulation.sixdof_ascent import prepare_sixdof
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> s = simulate_sixdof(v, seed=3, setup=prepare_sixdof(v)).summary()
    >>> s["final_mach"], s["stable"], round(s["max_abs_q_deviation_percent"], 2), s["lost_by"]
    (12.0, True, 1.72, None)
    """
    seed = config.get("seed", seed)
    setup = setup or prepare_sixdof(
        vehicle,
        gains=gains,
        turbulence=turbulence,
        severity=severity,
        earth=earth,
        dt=dt,
        record_dt=record_dt,
        lateral=lateral,
        reference=reference,
        launch_latitude_deg=launch_latitude_deg,
        launch_longitude_deg=launch_longitude_deg,
        azimuth_deg=azimuth_deg,
    )
    summary, hist, n_rec, demand = run_batch_sixdof(setup, [np.random.default_rng(seed)])
    return result_from_rows(setup, summary[0], hist[0, : n_rec[0]], demand[0], seed)


def fly_reference_point(model, vehicle, gains, commands, dt: float, *, actuators: bool = True):
    """The closed loop about a reference point: alpha held at alpha0, the model's own thrust, no gusts.

    For small-perturbation checks against the linear closed loop (the gains fixed, no schedule, no
    Q controller); the surface commands are ``K z + commands``.

    Parameters
    ----------
    model : SixDofModel
        Built with ``n_extra = N_STATE - N_RIGID`` slots or fewer (padded here).
    vehicle : Vehicle
        Its ``[actuators]``.
    gains : array_like (6,)
        K1..K6.
    commands : ndarray (n_steps, 3)
        Extra elevator, aileron, rudder commands per step [rad].
    dt : float
        Step [s].
    actuators : bool
        The vehicle's lags and limits, or ideal surfaces.

    Returns
    -------
    summary : ndarray (N_SUM,)
    history : ndarray (n_steps, N_REC)

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.kernels.closedloop import REC_NAMES
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> model = prepare_sixdof(v).model                         # the first reference point, Mach 1.5
    >>> step = np.zeros((250, 3))
    >>> step[:, 0] = np.radians(0.1)                            # 0.1 deg more elevator for 1 s
    >>> free, one, two = (fly_reference_point(model, v, np.zeros(6), k * step, 0.004)[1] for k in (0, 1, 2))
    >>> a = REC_NAMES.index("alpha_deg")
    >>> bool(abs((two[-1, a] - free[-1, a]) / (one[-1, a] - free[-1, a]) - 2) < 1e-3)   # small perturbations: linear
    True
    >>> lateral = [REC_NAMES.index(k) for k in ("beta_deg", "phi_deg", "p_degps", "r_degps")]
    >>> float(np.abs(two[:, lateral]).max())                    # a symmetric input moves no lateral state
    0.0
    """
    x0 = np.zeros(ck.N_STATE)
    x0[: rb.N_RIGID] = model.reference_state()[: rb.N_RIGID]
    cl = np.zeros(ck.N_CL)
    if actuators:
        actuator_scalars(vehicle, cl)
    else:
        cl[ck.C_POS : ck.C_POS + 3] = np.inf
    cl[ck.C_AHOLD] = model.condition.alpha_rad
    cl[ck.C_LAT] = 1.0
    cl[ck.C_SPAN] = vehicle.geometry.span_m
    cl[ck.C_L] = 1.0
    cl[ck.C_CELL] = 1.0
    commands = np.ascontiguousarray(commands, dtype=float)
    n = commands.shape[0]
    off = gust_filter_parameters(axes="")
    one = np.ones(2)
    summary, hist, n_rec, _ = ck.simulate_batch(
        x0[None],
        model.par[None].copy(),
        model.aero_mach,
        model.aero,
        model.polar_mach,
        model.polar,
        model.atm,
        cl[None],
        np.array([model.condition.mach]),
        np.asarray(gains, float).reshape(1, 1, 6),
        np.zeros(1),
        np.zeros((1, 1)),
        np.zeros(1),
        np.zeros(1),
        0.0,
        1.0,
        np.ones((3, 2)),
        0.0,
        1.0,
        np.vstack([one, one]),
        np.zeros((1, 2)),
        off.table,
        off.coef,
        np.zeros((1, 1)),
        commands,
        float(dt),
        n * dt - 0.5 * dt,
        1e9,
        1,
        n,
        0.0,
        1.0,
        1,
    )
    return summary[0], hist[0, : n_rec[0]]
