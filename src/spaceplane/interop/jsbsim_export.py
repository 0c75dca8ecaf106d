"""A vehicle as a JSBSim aircraft: the XML of ``spaceplane export jsbsim``.

The export flies the linear model's physics in JSBSim's nonlinear equations:

* **Aerodynamics**: the coefficient build-up of eqs (17)-(18) as :mod:`spaceplane.dynamics.eom`
  writes it, body axes (JSBSim ``<axis name="X|Y|Z">``; stability-axis files are rotated at each
  row's alpha0 by :func:`spaceplane.dynamics.eom.vehicle_parameters`, the thrust term of an
  Etkin-Reid ``C_X,u`` removed once)::

      C_X = C_X0(M) + C_X,alpha(M) (alpha - alpha0(M)) + C_X,q q c/2V + C_X,alphadot alphadot c/2V
            + C_X,de de + C_X,u (V/V0(M) - 1)

  and likewise for C_Z, C_m (longitudinal) and C_Y, C_l, C_n (beta, p b/2V, r b/2V, da, dr, u).
  ``C_X0 = CL0 sin(alpha0) - CD0 cos(alpha0)``, ``C_Z0 = -CL0 cos(alpha0) - CD0 sin(alpha0)``: the
  reference lift and drag rotated into body axes inside the functions (JSBSim cannot mix lift/drag
  axes with body X/Z in one model). Every coefficient is a JSBSim ``<table>`` over
  ``velocities/mach`` at the rows of the derivative table (linear, held at the ends, as JSBSim
  does), a constant for a one-row table. Rate derivatives use the current speed (``aero/ci2vel``,
  ``aero/bi2vel``); at a reference point with zero rates this is the linear model's c/2V0. The
  surface deflections are perturbations from the reference trim (``C_m0 = 0``, §4.1).
* **Mass and inertia** of the chosen reference point (the aircraft file is built for it), the
  reference point at the centre of gravity (moments about the c.g., as eq 17).
* **Thrust** along body x through an ``<external_reactions>`` force, ``T = 2 T0 throttle + dT/dV
  (V - V0) + dT``: throttle 0.5 is the reference thrust T0, so that JSBSim's trim and
  FGLinearization (which need an engine, given as a zero-thrust one) act on it.
* **Planet** (``earth``): ``"spherical"``, a non-rotating sphere of the vehicle's radius R,
  ``GM = g0 R^2``, J2 = 0 (gravity mu/r^2), the start at latitude and longitude 0 heading north;
  or ``"wgs84"``, JSBSim's rotating WGS-84 Earth (the values of
  :mod:`spaceplane.environment.planet`: a, b = a (1 - f), omega, GM and J2, gravity with J2), the
  start at a geodetic launch latitude and longitude, heading along the launch azimuth, with the
  speed and flight-path angle relative to the rotating atmosphere. **Atmosphere**: the vehicle's model (the paper's, eqs 5-7) tabulated in altitude (log
  density and speed of sound, so that an exponential density is exact) and injected through
  ``atmosphere/override/{density,pressure,temperature}``, scaled so that at the reference altitude
  it gives the reference point's own density and speed of sound (V0/M0), as the linear model does.
* **Stability augmentation** (eqs 22, 26, 27): ``de = K1 (alpha - alpha0(M)) + K2 q``,
  ``da = K3 p + K4 Phi``, ``dr = K5 beta + K6 r`` (over the rotating Earth p, q, r are the inertial
  rates, as rate gyros measure them), gains scheduled linearly in Mach as
  :func:`spaceplane.control.schedule.design_schedule` designs them; pilot inputs add to it
  (``fcs/elevator-cmd-norm`` times the position limit, or ``fcs/elevator-input-rad`` in rad).
* **Actuators**: first-order lags with position and rate limits (``<actuator>``), from the vehicle
  file's ``[actuators]`` table where it has one, else the documented defaults
  (docs/vehicle-format.md).

Units: every number is written in JSBSim's native English units, converted here with the exact
factors (JSBSim's own XML unit factors are rounded to 5-7 digits).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from spaceplane.control.schedule import design_schedule
from spaceplane.dynamics.eom import vehicle_parameters
from spaceplane.environment.planet import get_planet
from spaceplane.errors import SpaceplaneError
from spaceplane.io.atomic import atomic_directory
from spaceplane.reference import as_conditions

if TYPE_CHECKING:
    from spaceplane.reference.point import FlightCondition

__all__ = [
    "FT",
    "SLUG",
    "LBM",
    "LBF",
    "M_TO_FT",
    "KGPM3_TO_SLUGPFT3",
    "PA_TO_PSF",
    "KGM2_TO_SLUGFT2",
    "JSBSIM_RENG",
    "JSBSIM_GAMMA",
    "SURFACES",
    "POSITION_PROPERTY",
    "COMMAND_NORM",
    "TRIM_NORM",
    "INPUT_RAD",
    "THRUST_INPUT",
    "THRUST_PROPERTY",
    "GAIN_CHOICES",
    "DAMPING_RATES",
    "SAS_ALPHA_CHOICES",
    "H_AHEAD",
    "TRIM_AT_HOLD",
    "JSBSimExport",
    "build_export",
    "engine_xml",
    "nozzle_xml",
    "initialize_xml",
    "write_export",
]

# Exact unit factors (SI -> JSBSim's English units).
FT = 0.3048  # m per ft
SLUG = 14.593902937206364  # kg per slug (lbf s^2 / ft)
LBM = 0.45359237  # kg per lb (mass)
LBF = SLUG * FT  # N per lbf
M_TO_FT = 1.0 / FT
KGPM3_TO_SLUGPFT3 = FT**3 / SLUG
PA_TO_PSF = FT**2 / LBF
KGM2_TO_SLUGFT2 = 1.0 / (SLUG * FT**2)
#: JSBSim's gas constant of air [ft lbf / (slug R)] (FGAtmosphere: Rstar / Mair) and gamma.
JSBSIM_RENG = 8.31432 * 1000.0 / (28.9645 * 1.8 * FT * FT)
JSBSIM_GAMMA = 1.4

#: Surfaces and the FCS positions the aerodynamics read.
SURFACES = ("elevator", "aileron", "rudder")
POSITION_PROPERTY = {
    "elevator": "fcs/elevator-pos-rad",
    "aileron": "fcs/left-aileron-pos-rad",
    "rudder": "fcs/rudder-pos-rad",
}
COMMAND_NORM = {"elevator": "fcs/elevator-cmd-norm", "aileron": "fcs/aileron-cmd-norm", "rudder": "fcs/rudder-cmd-norm"}
#: JSBSim's trim commands (FGTrim's "Pitch Trim" control moves the first), added to the pilot's.
TRIM_NORM = {
    "elevator": "fcs/pitch-trim-cmd-norm",
    "aileron": "fcs/roll-trim-cmd-norm",
    "rudder": "fcs/yaw-trim-cmd-norm",
}
INPUT_RAD = {s: f"fcs/{s}-input-rad" for s in SURFACES}
THRUST_INPUT = "fcs/thrust-input-N"
THRUST_PROPERTY = "propulsion/spaceplane/thrust-lbf"
GAIN_CHOICES = ("step1", "step2", "none")
#: The pitch loop's alpha reference (``build_export(sas_alpha=...)``, ``export jsbsim --sas-alpha``).
SAS_ALPHA_CHOICES = ("row", "held")
#: The altitude the atmosphere override is looked up at (one step ahead; see _atmosphere_system).
H_AHEAD = "spaceplane/atmosphere/h-ahead-m"
#: The trim deflection at a held alpha (``sas_alpha="held"``).
TRIM_AT_HOLD = "fcs/spaceplane/elevator-trim-rad"
#: The planets of ``build_export(earth=...)`` (``export jsbsim --earth``).
EARTH_CHOICES = ("spherical", "wgs84")


#: Coefficient -> (constant term, [(derivative, JSBSim variable or None for the alpha perturbation)]).
_VARIABLES = {
    "alpha": None,
    "beta": "aero/beta-rad",
    "q": "q",
    "p": "p",
    "r": "r",
    "alphadot": "alphadot",
    "de": POSITION_PROPERTY["elevator"],
    "da": POSITION_PROPERTY["aileron"],
    "dr": POSITION_PROPERTY["rudder"],
    "u": "u",
}
_COEFFICIENTS = {
    "CX": ("CX0", ("alpha", "q", "alphadot", "de", "u")),
    "CZ": ("CZ0", ("alpha", "q", "alphadot", "de", "u")),
    "Cm": ("Cm0", ("alpha", "q", "alphadot", "de", "u")),
    "CY": (None, ("beta", "p", "r", "da", "dr", "u")),
    "Cl": (None, ("beta", "p", "r", "da", "dr", "u")),
    "Cn": (None, ("beta", "p", "r", "da", "dr", "u")),
}
#: Rate variable -> (rate property, normalisation property).
_RATES = {
    "q": ("velocities/q-aero-rad_sec", "aero/ci2vel"),
    "alphadot": ("aero/alphadot-rad_sec", "aero/ci2vel"),
    "p": ("velocities/p-aero-rad_sec", "aero/bi2vel"),
    "r": ("velocities/r-aero-rad_sec", "aero/bi2vel"),
}
#: The body rates the rate derivatives multiply (``build_export(damping_rates=...)``): relative to the
#: air (JSBSim's ``velocities/*-aero-rad_sec``; over the rotating Earth, relative to the rotating
#: atmosphere) or relative to inertial space (``velocities/*i-rad_sec``: not physical, the air turns with the
#: Earth; kept to show what the rotation does). The same over a non-rotating planet.
DAMPING_RATES = ("air", "inertial")
_INERTIAL_RATES = {"q": "velocities/qi-rad_sec", "p": "velocities/pi-rad_sec", "r": "velocities/ri-rad_sec"}


@dataclass(frozen=True)
class JSBSimExport:
    """Everything the JSBSim files say, in SI, before writing.

    Attributes
    ----------
    aircraft_id : str
        File and folder name (the vehicle id).
    vehicle_name : str
    reference : FlightCondition
        The reference point the aircraft (mass, inertia, thrust, atmosphere scale) and the script are
        built for.
    machs : ndarray
        Mach numbers of the aerodynamic and gain tables.
    columns : dict
        Table name -> array over ``machs``: ``alpha0``, ``V0``, ``CX0``, ``CZ0``, ``Cm0`` and every
        body-axis derivative (Appendix 1 names).
    gains : dict or None
        ``K1`` ... ``K6`` over ``machs`` (SI: rad/rad and s), None without augmentation.
    gains_label : str
        ``"step1"``, ``"step2"`` or ``"none"``.
    actuators : dict
        Surface -> :class:`~spaceplane.vehicles.model.Actuator` (the vehicle file's, defaults included).
    span_m, chord_m, area_m2 : float
    planet_radius_m, gm_m3ps2 : float
        Sphere radius and gravitational parameter (``g0 R^2``).
    atmosphere_h_m, atmosphere_log_density, atmosphere_sound_speed_mps : ndarray
        The atmosphere table (already scaled to the reference point).
    dthrust_dV : float
        dT/dV [N s/m] of the thrust model.
    earth : {"spherical", "wgs84"}
        The planet (module notes): the non-rotating sphere of ``planet_radius_m`` and ``gm_m3ps2``,
        or the rotating WGS-84 ellipsoid.
    flattening, omega_rad_s, j2 : float
        The planet's flattening f, rotation rate [rad/s] and J2 (zero for the sphere).
    launch_deg : tuple of float
        Geodetic latitude, longitude and heading (azimuth from north) of the start [deg].
    damping_rates : {"air", "inertial"}
        The rates of the rate derivatives (:data:`DAMPING_RATES`).
    alpha_hold_rad : float or None
        None: the pitch loop feeds back alpha - alpha0(M) about each Mach row's trim (eq 22 as
        designed). A value alpha_c: it feeds back alpha - alpha_c plus the deflection that trims
        C_m at alpha_c, -(C_m0(M) + C_m,alpha(M) (alpha_c - alpha0(M))) / C_m,de(M) (the law of
        the 6-DOF closed-loop kernel with a held alpha).
    source : str
        Provenance line written into the file header.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex = build_export(load_vehicle(), 4.0)
    >>> ex.script_name, ex.initialize_name, ex.gains_label
    ('nal-spaceplane_mach4.xml', 'nal-spaceplane_ic_mach4', 'step1')
    >>> ic = ex.initial_conditions()                            # JSBSim's English units
    >>> round(ic["ic/vt-fps"] * 0.3048, 9), round(ic["ic/h-sl-ft"] * 0.3048, 6)
    (1310.0, 17840.0)
    >>> bool(abs(ex.gm_m3ps2 / (9.80665 * ex.planet_radius_m**2) - 1) < 1e-12)   # mu = g0 R^2
    True
    """

    aircraft_id: str
    vehicle_name: str
    reference: FlightCondition
    machs: np.ndarray
    columns: dict
    gains: dict | None
    gains_label: str
    actuators: dict
    span_m: float
    chord_m: float
    area_m2: float
    planet_radius_m: float
    gm_m3ps2: float
    atmosphere_h_m: np.ndarray
    atmosphere_log_density: np.ndarray
    atmosphere_sound_speed_mps: np.ndarray
    dthrust_dV: float = 0.0
    earth: str = "spherical"
    flattening: float = 0.0
    omega_rad_s: float = 0.0
    j2: float = 0.0
    launch_deg: tuple = (0.0, 0.0, 0.0)
    damping_rates: str = "air"
    alpha_hold_rad: float | None = None
    source: str = ""
    notes: tuple = field(default_factory=tuple)

    @property
    def script_name(self) -> str:
        """File name of the script that starts at the reference point."""
        return f"{self.aircraft_id}_mach{self.reference.mach:g}.xml"

    @property
    def initialize_name(self) -> str:
        """Name of the initial-condition file in the aircraft folder (no dot: JSBSim adds ``.xml``
        when the name has no extension)."""
        return f"{self.aircraft_id}_ic_mach{self.reference.mach:g}".replace(".", "p")

    def aircraft_xml(self) -> str:
        """The aircraft file ``aircraft/<id>/<id>.xml``."""
        return _aircraft_xml(self)

    def script_xml(self, end_time_s: float = 20.0, dt_s: float = 0.001) -> str:
        """The script ``scripts/<id>_mach<M>.xml``: this aircraft at the reference point, open loop.

        Parameters
        ----------
        end_time_s : float
            Flight time [s].
        dt_s : float
            Integration step [s] (1 ms: JSBSim's default 1/120 s is too coarse for a 0.05 % comparison).
        """
        return _script_xml(self, end_time_s, dt_s)

    def initial_conditions(self) -> dict:
        """The reference point as JSBSim initial-condition properties (``ic/...``, English units).

        At the launch point (:attr:`launch_deg`; the sphere's is latitude and longitude 0, heading
        north), heading along its azimuth, wings level, the speed, alpha and flight-path angle
        relative to the air (over the rotating Earth: the rotating atmosphere), the body rates
        zero relative to the Earth (JSBSim's ``ic/p-rad_sec`` ... are relative to it).
        """
        fc = self.reference
        lat, lon, az = (math.radians(v) for v in self.launch_deg)
        return {
            "ic/h-sl-ft": fc.h_m * M_TO_FT,
            "ic/vt-fps": fc.V_mps * M_TO_FT,
            "ic/alpha-rad": fc.alpha_rad,
            "ic/beta-rad": 0.0,
            "ic/gamma-rad": fc.gamma_rad,
            "ic/phi-rad": 0.0,
            "ic/psi-true-rad": az,
            "ic/lat-geod-rad": lat,
            "ic/long-gc-rad": lon,
            "ic/p-rad_sec": 0.0,
            "ic/q-rad_sec": 0.0,
            "ic/r-rad_sec": 0.0,
        }


def _atmosphere_table(vehicle, reference, step_m=100.0):
    """Log density and speed of sound of the vehicle's atmosphere over altitude, scaled at h0."""
    atm = vehicle.atmosphere_model()
    h0 = reference.h_m
    lo = getattr(atm, "min_altitude", 0.0)
    hi = getattr(atm, "max_altitude", 120000.0)
    h = np.arange(max(lo, 0.0), min(hi, max(h0 + 40000.0, 60000.0)) + 0.5 * step_m, step_m)
    log_rho = np.log(np.asarray(atm.density(h), dtype=float))
    a = np.asarray(atm.speed_of_sound(h), dtype=float)
    rho_h0 = float(atm.density(h0))
    a_h0 = float(atm.speed_of_sound(h0))
    log_rho = log_rho + math.log(reference.density_kgpm3 / rho_h0)
    a = a * (reference.V_mps / reference.mach) / a_h0
    return h, log_rho, a


def build_export(
    vehicle,
    mach=None,
    *,
    gains: str = "step1",
    config: str = "clean",
    mach_dependence: str = "interpolated",
    sas_alpha: str = "row",
    reference="auto",
    earth: str = "spherical",
    launch_latitude_deg: float | None = None,
    launch_longitude_deg: float | None = None,
    azimuth_deg: float | None = None,
    damping_rates: str = "air",
) -> JSBSimExport:
    """The JSBSim export of ``vehicle`` for its reference point at ``mach``.

    Parameters
    ----------
    vehicle : Vehicle
        Needs ``[reference_conditions]`` with altitudes (``h_m``) and a derivative table.
    mach : float, optional
        Reference point of the aircraft and its script; default the vehicle's first reference Mach.
    gains : {"step1", "step2", "none"}
        Stability augmentation K1-K6 of the §5 design (scheduled in Mach), or none.
    config : str
        Derivative table (``"clean"``: Table A.2).
    mach_dependence : {"interpolated", "frozen"}
        Coefficient tables over the derivative table's Mach rows, or constants at the reference
        Mach number (the linear model's frozen coefficients; gains too).
    sas_alpha : {"row", "held"}
        The pitch loop's alpha reference: each Mach row's alpha0 (eq 22 about each design point's
        trim), or the reference point's alpha0 held, with the trim deflection at it
        (:attr:`JSBSimExport.alpha_hold_rad`; the closed-loop 6-DOF kernel's law).
    reference : FlightConditions or {"auto", "table", "trajectory"}
        The reference points (:mod:`spaceplane.reference`): the aircraft's point, the Mach rows' trims
        and the gains' design points all come from them.
    earth : {"spherical", "wgs84"}
        The planet (module notes): the non-rotating sphere (gravity mu/r^2), or the rotating WGS-84
        Earth with J2 gravity.
    launch_latitude_deg, launch_longitude_deg, azimuth_deg : float, optional
        ``earth="wgs84"``: geodetic latitude and longitude of the start [deg] (default 0, 0) and the
        heading of the initial flight path from north [deg] (default 90, east).
    damping_rates : {"air", "inertial"}
        The body rates the rate derivatives multiply: relative to the air (default; JSBSim's own),
        or relative to inertial space (:data:`DAMPING_RATES`; they differ by the planet's rotation).

    Returns
    -------
    JSBSimExport

    Raises
    ------
    SpaceplaneError
        For a vehicle without what the export needs, or a Mach number outside its tables.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex = build_export(load_vehicle(), 4.0)     # the aircraft, its Mach 4 trim and the step-1 SAS
    >>> ex.machs.tolist(), round(float(ex.gains["K1"][3]), 3), ex.reference.h_m
    ([1.5, 2.0, 3.0, 4.0, 7.1, 10.0, 12.0], 9.74, 17840.0)
    """
    if gains not in GAIN_CHOICES:
        raise SpaceplaneError(f"--gains must be one of {', '.join(GAIN_CHOICES)}, not {gains!r}")
    planet = _export_planet(vehicle, earth, launch_latitude_deg, launch_longitude_deg, azimuth_deg)
    if damping_rates not in DAMPING_RATES:
        raise SpaceplaneError(f"damping_rates must be one of {', '.join(DAMPING_RATES)}, not {damping_rates!r}")
    points = as_conditions(vehicle, reference)
    table = vehicle.derivative_table(config)
    if points.source == "table" and "h_m" not in vehicle.reference_conditions:
        raise SpaceplaneError(
            f"vehicle {vehicle.id!r}: [reference_conditions] has no h_m column, which the "
            "JSBSim export needs (the aircraft starts at an altitude)"
        )
    lo = max(table.mach_range[0], points.mach_range[0])
    hi = min(table.mach_range[1], points.mach_range[1])
    if mach is None:
        inside = [m for m in vehicle.reference_machs() if lo - 1e-12 <= m <= hi + 1e-12]
        if not inside:
            raise SpaceplaneError(f"vehicle {vehicle.id!r} has no reference point inside its derivative table")
        mach = inside[0]
    mach = float(mach)
    if not lo - 1e-12 <= mach <= hi + 1e-12:
        raise SpaceplaneError(
            f"--mach {mach:g} is outside the vehicle's reference conditions and derivative "
            f"table (Mach {lo:g} to {hi:g})"
        )
    reference = points.at([mach])[0]
    if not math.isfinite(reference.h_m):
        raise SpaceplaneError(f"vehicle {vehicle.id!r}: the reference point at Mach {mach:g} has no altitude")
    if sas_alpha not in SAS_ALPHA_CHOICES:
        raise SpaceplaneError(f"--sas-alpha must be one of {', '.join(SAS_ALPHA_CHOICES)}, not {sas_alpha!r}")
    if sas_alpha == "held" and gains == "none":
        raise SpaceplaneError(
            "--sas-alpha held sets the pitch loop's alpha reference: it needs --gains step1 or step2, not none"
        )
    if mach_dependence not in ("interpolated", "frozen"):
        raise SpaceplaneError(f"mach_dependence must be 'interpolated' or 'frozen', not {mach_dependence!r}")
    machs = np.array([float(m) for m in table.mach if lo - 1e-12 <= m <= hi + 1e-12])
    if mach_dependence == "frozen":
        machs = np.array([mach])
    rows = points.at(machs)
    params = vehicle_parameters(vehicle, rows, config)
    columns = {
        "alpha0": np.asarray(params.alpha0),
        "V0": np.asarray(params.V0),
        "CX0": np.asarray(params.CX0),
        "CZ0": np.asarray(params.CZ0),
        "Cm0": np.asarray(params.Cm0),
    }
    columns.update({k: np.asarray(v, dtype=float) for k, v in params.derivatives.items()})
    ref_params = vehicle_parameters(vehicle, [reference], config)
    gain_cols = None
    if gains != "none":
        design_machs = machs if len(machs) > 1 else np.array([mach])
        sched = design_schedule(vehicle, design_machs, step=int(gains[-1]), config=config, reference=points)
        K = np.concatenate([sched.K_longitudinal, sched.K_lateral], axis=1)
        gain_cols = {f"K{i + 1}": np.interp(machs, sched.mach, K[:, i]) for i in range(6)}
    h, log_rho, a = _atmosphere_table(vehicle, reference)
    return JSBSimExport(
        aircraft_id=vehicle.id,
        vehicle_name=vehicle.name,
        reference=reference,
        machs=machs,
        columns=columns,
        gains=gain_cols,
        gains_label=gains,
        actuators=dict(vehicle.actuators),
        span_m=vehicle.geometry.span_m,
        chord_m=vehicle.geometry.mean_chord_m,
        area_m2=vehicle.geometry.reference_area_m2,
        atmosphere_h_m=h,
        atmosphere_log_density=log_rho,
        atmosphere_sound_speed_mps=a,
        dthrust_dV=float(ref_params.dthrust_dV[0]),
        alpha_hold_rad=reference.alpha_rad if sas_alpha == "held" else None,
        source=f"spaceplane export of {vehicle.id} ({vehicle.path.name if vehicle.path else 'embedded'}, "
        f"sha256 {vehicle.sha256[:12]}), config {config}, gains {gains}, reference Mach {mach:g}"
        + ("" if earth == "spherical" else ", rotating WGS-84 Earth"),
        damping_rates=damping_rates,
        **planet,
    )


def _export_planet(vehicle, earth, latitude_deg, longitude_deg, azimuth_deg) -> dict:
    """The planet fields of :class:`JSBSimExport` for ``earth``, the launch arguments checked."""
    if earth not in EARTH_CHOICES:
        raise SpaceplaneError(f"--earth must be one of {', '.join(EARTH_CHOICES)}, not {earth!r}")
    given = [
        n
        for n, v in (("launch latitude", latitude_deg), ("launch longitude", longitude_deg), ("azimuth", azimuth_deg))
        if v is not None
    ]
    if earth == "spherical":
        if given:
            raise SpaceplaneError(f"a {given[0]} needs the rotating Earth (earth 'wgs84', not 'spherical')")
        env = vehicle.environment
        return {"planet_radius_m": env.planet_radius_m, "gm_m3ps2": env.gravity_mps2 * env.planet_radius_m**2}
    lat = 0.0 if latitude_deg is None else float(latitude_deg)
    lon = 0.0 if longitude_deg is None else float(longitude_deg)
    az = 90.0 if azimuth_deg is None else float(azimuth_deg)
    if not (math.isfinite(lat) and -90.0 < lat < 90.0):
        raise SpaceplaneError(f"launch latitude {lat:g} deg is outside (-90, 90)")
    if not (math.isfinite(lon) and -360.0 <= lon <= 360.0):
        raise SpaceplaneError(f"launch longitude {lon:g} deg is outside [-360, 360]")
    if not (math.isfinite(az) and -360.0 <= az <= 360.0):
        raise SpaceplaneError(f"azimuth {az:g} deg is outside [-360, 360]")
    pl = get_planet("wgs84")
    return {
        "earth": "wgs84",
        "planet_radius_m": pl.radius_m,
        "gm_m3ps2": pl.mu_m3_s2,
        "flattening": pl.flattening,
        "omega_rad_s": pl.omega_rad_s,
        "j2": pl.j2,
        "launch_deg": (lat, lon, az),
    }


# ---------------------------------------------------------------------------------------------
# XML
# ---------------------------------------------------------------------------------------------


def _sub(parent, tag, text=None, **attrib):
    el = ET.SubElement(parent, tag, {k.rstrip("_"): v for k, v in attrib.items()})
    if text is not None:
        el.text = text
    return el


def _num(x) -> str:
    return f"{float(x):.12g}"


def _mach_table(parent, machs, values):
    """A 1-D table over Mach, or a constant for one row (JSBSim holds a table at its ends)."""
    values = np.asarray(values, dtype=float)
    if len(machs) == 1 or np.all(values == values[0]):
        return _sub(parent, "value", _num(values[0]))
    t = _sub(parent, "table")
    _sub(t, "independentVar", "velocities/mach", lookup="row")
    rows = "\n".join(f"          {_num(m)}  {_num(v)}" for m, v in zip(machs, values))
    _sub(t, "tableData", "\n" + rows + "\n        ")
    return t


def _coefficient_function(aero, ex: JSBSimExport, name: str):
    """``aero/coefficient/<name>``: the build-up of eq (18) for one coefficient."""
    const, variables = _COEFFICIENTS[name]
    fn = _sub(aero, "function", name=f"aero/coefficient/{name}")
    _sub(fn, "description", f"{name}, body axes: the linear model's build-up (eq 18)")
    total = _sub(fn, "sum")
    if const is not None:
        _mach_table(total, ex.machs, ex.columns[const])
    _sub(total, "value", "0")  # a sum needs two terms even where a coefficient has one
    for var in variables:
        col = ex.columns.get(f"{name}_{var}")
        if col is None or not np.any(col):
            continue
        term = _sub(total, "product")
        _mach_table(term, ex.machs, col)
        if var == "alpha":
            diff = _sub(term, "difference")
            _sub(diff, "property", "aero/alpha-rad")
            _mach_table(diff, ex.machs, ex.columns["alpha0"])
        elif var in _RATES:
            rate, norm = _RATES[var]
            if ex.damping_rates == "inertial":
                rate = _INERTIAL_RATES.get(var, rate)
            _sub(term, "property", rate)
            _sub(term, "property", norm)
        elif var == "u":
            diff = _sub(term, "difference")
            ratio = _sub(diff, "quotient")
            _sub(ratio, "property", "velocities/vt-fps")
            _mach_table(ratio, ex.machs, ex.columns["V0"] * M_TO_FT)
            _sub(diff, "value", "1")
        else:
            _sub(term, "property", _VARIABLES[var])


def _axis(aero, axis, coefficient, length_property=None):
    ax = _sub(aero, "axis", name=axis)
    fn = _sub(ax, "function", name=f"aero/force-or-moment/{axis}")
    _sub(
        fn, "description", f"{axis}: qbar S {coefficient}" + (" times the reference length" if length_property else "")
    )
    prod = _sub(fn, "product")
    _sub(prod, "property", "aero/qbar-psf")
    _sub(prod, "property", "metrics/Sw-sqft")
    if length_property:
        _sub(prod, "property", length_property)
    _sub(prod, "property", f"aero/coefficient/{coefficient}")


def _location(parent, tag, name):
    loc = _sub(parent, tag, unit="IN", **({"name": name} if name else {}))
    for c in "xyz":
        _sub(loc, c, "0")
    return loc


def _atmosphere_system(root, ex: JSBSimExport):
    """Channel writing atmosphere/override/* from the tabulated, scaled vehicle atmosphere."""
    sysel = _sub(root, "system", name="spaceplane-atmosphere")
    _sub(
        sysel,
        "description",
        "The vehicle's atmosphere (paper eqs 5-7 for the NAL Spaceplane), tabulated in "
        "geometric altitude and scaled to the reference point; injected through the "
        "atmosphere override properties (read by FGAtmosphere on the next step).",
    )
    for prop, val in (
        ("atmosphere/override/density", 0.0),
        ("atmosphere/override/pressure", 0.0),
        ("atmosphere/override/temperature", 0.0),
    ):
        fc = ex.reference
        if prop.endswith("density"):
            val = fc.density_kgpm3 * KGPM3_TO_SLUGPFT3
        a_fps = (fc.V_mps / fc.mach) * M_TO_FT
        if prop.endswith("pressure"):
            val = fc.density_kgpm3 * KGPM3_TO_SLUGPFT3 * a_fps**2 / JSBSIM_GAMMA
        if prop.endswith("temperature"):
            val = a_fps**2 / (JSBSIM_GAMMA * JSBSIM_RENG)
        _sub(sysel, "property", prop, value=_num(val))
    ch = _sub(sysel, "channel", name="atmosphere", execrate="1")
    # FGAtmosphere reads the override on the next step, after FGPropagate has moved the vehicle:
    # look the table up at the altitude one step ahead (h + h_dot dt), so that the density the
    # forces see lags by O(dt^2) instead of one step (dh/H ~ 7e-6 per ms at Mach 7 climbing).
    f = _sub(ch, "fcs_function", name=H_AHEAD)
    _sub(f, "description", "altitude one integration step ahead [m]: where the override will be read")
    total = _sub(_sub(f, "function"), "sum")
    _sub(total, "property", "position/h-sl-meters")
    prod = _sub(total, "product")
    _sub(prod, "value", _num(FT))
    _sub(prod, "property", "velocities/h-dot-fps")
    _sub(prod, "property", "simulation/dt")

    def htable(parent, values):
        t = _sub(parent, "table")
        _sub(t, "independentVar", H_AHEAD, lookup="row")
        rows = "\n".join(f"          {_num(h)}  {_num(v)}" for h, v in zip(ex.atmosphere_h_m, values))
        _sub(t, "tableData", "\n" + rows + "\n        ")

    f = _sub(ch, "fcs_function", name="spaceplane/atmosphere/density-slugft3")
    fn = _sub(f, "function")
    prod = _sub(fn, "product")
    _sub(prod, "value", _num(KGPM3_TO_SLUGPFT3))
    htable(_sub(prod, "exp"), ex.atmosphere_log_density)
    _sub(f, "output", "atmosphere/override/density")
    f = _sub(ch, "fcs_function", name="spaceplane/atmosphere/sound-speed-fps")
    fn = _sub(f, "function")
    prod = _sub(fn, "product")
    _sub(prod, "value", _num(M_TO_FT))
    htable(prod, ex.atmosphere_sound_speed_mps)
    f = _sub(ch, "fcs_function", name="spaceplane/atmosphere/temperature-R")
    fn = _sub(f, "function")
    prod = _sub(fn, "product")
    _sub(prod, "value", _num(1.0 / (JSBSIM_GAMMA * JSBSIM_RENG)))
    _sub(prod, "property", "spaceplane/atmosphere/sound-speed-fps")
    _sub(prod, "property", "spaceplane/atmosphere/sound-speed-fps")
    _sub(f, "output", "atmosphere/override/temperature")
    f = _sub(ch, "fcs_function", name="spaceplane/atmosphere/pressure-psf")
    fn = _sub(f, "function")
    prod = _sub(fn, "product")
    _sub(prod, "value", _num(1.0 / JSBSIM_GAMMA))
    _sub(prod, "property", "atmosphere/override/density")
    _sub(prod, "property", "spaceplane/atmosphere/sound-speed-fps")
    _sub(prod, "property", "spaceplane/atmosphere/sound-speed-fps")
    _sub(f, "output", "atmosphere/override/pressure")


def _trim_deflection(ch, ex: JSBSimExport):
    """``fcs/spaceplane/elevator-trim-rad``: the deflection trimming C_m at the held alpha_c."""
    f = _sub(ch, "fcs_function", name=TRIM_AT_HOLD)
    _sub(f, "description", "-(Cm0(M) + Cm_alpha(M) (alpha_c - alpha0(M))) / Cm_de(M)")
    quot = _sub(_sub(f, "function"), "quotient")
    prod = _sub(quot, "product")
    _sub(prod, "value", "-1")
    total = _sub(prod, "sum")
    _mach_table(total, ex.machs, ex.columns["Cm0"])
    term = _sub(total, "product")
    _mach_table(term, ex.machs, ex.columns["Cm_alpha"])
    diff = _sub(term, "difference")
    _sub(diff, "value", _num(ex.alpha_hold_rad))
    _mach_table(diff, ex.machs, ex.columns["alpha0"])
    _mach_table(quot, ex.machs, ex.columns["Cm_de"])


def _flight_control(root, ex: JSBSimExport):
    fcs = _sub(root, "flight_control", name="spaceplane-sas")
    for s in SURFACES:
        _sub(fcs, "property", INPUT_RAD[s], value="0")
    _sub(fcs, "property", THRUST_INPUT, value="0")
    ch = _sub(fcs, "channel", name="stability-augmentation")
    feedback: dict[str, tuple[tuple[str, str], ...]] = {
        "elevator": (("K1", "alpha-error"), ("K2", "velocities/q-aero-rad_sec")),
        "aileron": (("K3", "velocities/p-aero-rad_sec"), ("K4", "attitude/phi-rad")),
        "rudder": (("K5", "aero/beta-rad"), ("K6", "velocities/r-aero-rad_sec")),
    }
    if ex.earth == "wgs84":  # rate gyros measure the inertial rates (the same over a still planet)
        feedback = {
            s: tuple(
                (k, _INERTIAL_RATES.get(v.split("/")[1][0], v) if v.endswith("-aero-rad_sec") else v) for k, v in loops
            )
            for s, loops in feedback.items()
        }
    if ex.gains is not None:
        f = _sub(ch, "fcs_function", name="fcs/spaceplane/alpha-error-rad")
        diff = _sub(_sub(f, "function"), "difference")
        _sub(diff, "property", "aero/alpha-rad")
        if ex.alpha_hold_rad is None:
            _mach_table(diff, ex.machs, ex.columns["alpha0"])
        else:
            _sub(diff, "value", _num(ex.alpha_hold_rad))
            _trim_deflection(ch, ex)
    for s in SURFACES:
        act = ex.actuators[s]
        limit = math.radians(act.position_limit_deg)
        f = _sub(ch, "fcs_function", name=f"fcs/spaceplane/{s}-cmd-rad")
        _sub(
            f, "description", f"{s} command: pilot input plus the augmentation of eqs 22/26/27 (gains {ex.gains_label})"
        )
        total = _sub(_sub(f, "function"), "sum")
        prod = _sub(total, "product")
        norm = _sub(prod, "sum")
        _sub(norm, "property", COMMAND_NORM[s])
        _sub(norm, "property", TRIM_NORM[s])
        _sub(prod, "value", _num(limit))
        _sub(total, "property", INPUT_RAD[s])
        if ex.gains is not None and s == "elevator" and ex.alpha_hold_rad is not None:
            _sub(total, "property", TRIM_AT_HOLD)
        if ex.gains is not None:
            for k, var in feedback[s]:
                term = _sub(total, "product")
                _mach_table(term, ex.machs, ex.gains[k])
                _sub(term, "property", "fcs/spaceplane/alpha-error-rad" if var == "alpha-error" else var)
        a = _sub(ch, "actuator", name=f"fcs/spaceplane/{s}-actuator")
        _sub(
            a,
            "description",
            f"first-order lag tau = {act.time_constant_s:g} s, +-{act.position_limit_deg:g} deg, "
            f"+-{act.rate_limit_deg_per_s:g} deg/s ({act.source})",
        )
        _sub(a, "input", f"fcs/spaceplane/{s}-cmd-rad")
        if act.time_constant_s > 0:
            _sub(a, "lag", _num(1.0 / act.time_constant_s))
        _sub(a, "rate_limit", _num(math.radians(act.rate_limit_deg_per_s)))
        clip = _sub(a, "clipto")
        _sub(clip, "min", _num(-limit))
        _sub(clip, "max", _num(limit))
        _sub(a, "output", POSITION_PROPERTY[s])
    ch = _sub(fcs, "channel", name="thrust")
    f = _sub(ch, "fcs_function", name="fcs/spaceplane/thrust-N")
    _sub(f, "description", "T = 2 T0 throttle + dT/dV (V - V0) + dT: throttle 0.5 is the reference thrust")
    total = _sub(_sub(f, "function"), "sum")
    prod = _sub(total, "product")
    _sub(prod, "value", _num(2.0 * ex.reference.thrust_N))
    _sub(prod, "property", "fcs/throttle-cmd-norm[0]")
    _sub(total, "property", THRUST_INPUT)
    if ex.dthrust_dV:
        prod = _sub(total, "product")
        _sub(prod, "value", _num(ex.dthrust_dV * FT))
        diff = _sub(prod, "difference")
        _sub(diff, "property", "velocities/vt-fps")
        _sub(diff, "value", _num(ex.reference.V_mps * M_TO_FT))
    f = _sub(ch, "fcs_function", name="fcs/spaceplane/thrust-lbf")
    prod = _sub(_sub(f, "function"), "product")
    _sub(prod, "value", _num(1.0 / LBF))
    _sub(prod, "property", "fcs/spaceplane/thrust-N")
    _sub(f, "output", THRUST_PROPERTY)


def _aircraft_xml(ex: JSBSimExport) -> str:
    fc = ex.reference
    root = ET.Element("fdm_config", {"name": ex.aircraft_id, "version": "2.0", "release": "BETA"})
    hdr = _sub(root, "fileheader")
    _sub(hdr, "author", "spaceplane export jsbsim")
    _sub(hdr, "description", f"{ex.vehicle_name}: {ex.source}")
    _sub(hdr, "note", "Angles and surface positions are perturbations from the reference trim; see docs/jsbsim.md.")

    _planet(root, ex)
    met = _sub(root, "metrics")
    _sub(met, "wingarea", _num(ex.area_m2 * M_TO_FT**2), unit="FT2")
    _sub(met, "wingspan", _num(ex.span_m * M_TO_FT), unit="FT")
    _sub(met, "chord", _num(ex.chord_m * M_TO_FT), unit="FT")
    for tag, name in (("location", "AERORP"), ("location", "EYEPOINT"), ("location", "VRP")):
        _location(met, tag, name)

    # negated_crossproduct_inertia="false": <ixz> is the product I_xz = integral of x z dm, entered as
    # -ixz in JSBSim's tensor (FGMassBalance), the convention of our tensor [[Ixx, -Ixy, -Ixz], ...].
    mb = _sub(root, "mass_balance", negated_crossproduct_inertia="false")
    J = np.asarray(fc.inertia_kgm2, dtype=float) * KGM2_TO_SLUGFT2
    _sub(mb, "ixx", _num(J[0, 0]), unit="SLUG*FT2")
    _sub(mb, "iyy", _num(J[1, 1]), unit="SLUG*FT2")
    _sub(mb, "izz", _num(J[2, 2]), unit="SLUG*FT2")
    _sub(mb, "ixy", _num(-J[0, 1]), unit="SLUG*FT2")
    _sub(mb, "ixz", _num(-J[0, 2]), unit="SLUG*FT2")
    _sub(mb, "iyz", _num(-J[1, 2]), unit="SLUG*FT2")
    _sub(mb, "emptywt", _num(fc.mass_kg / LBM), unit="LBS")
    _location(mb, "location", "CG")

    _sub(root, "ground_reactions")

    prop = _sub(root, "propulsion")
    eng = _sub(prop, "engine", file="spaceplane_zero_thrust")
    thr = _sub(eng, "thruster", file="spaceplane_zero_nozzle")
    _location(thr, "location", None)

    _atmosphere_system(root, ex)
    _flight_control(root, ex)

    ext = _sub(root, "external_reactions")
    force = _sub(ext, "force", name="thrust", frame="BODY", unit="LBS")
    _sub(_sub(force, "function"), "property", THRUST_PROPERTY)
    _location(force, "location", None)
    d = _sub(force, "direction")
    _sub(d, "x", "1")
    _sub(d, "y", "0")
    _sub(d, "z", "0")

    aero = _sub(root, "aerodynamics")
    for name in _COEFFICIENTS:
        _coefficient_function(aero, ex, name)
    _axis(aero, "X", "CX")
    _axis(aero, "Y", "CY")
    _axis(aero, "Z", "CZ")
    _axis(aero, "ROLL", "Cl", "metrics/bw-ft")
    _axis(aero, "PITCH", "Cm", "metrics/cbarw-ft")
    _axis(aero, "YAW", "Cn", "metrics/bw-ft")
    return _serialise(root, "http://jsbsim.sourceforge.net/JSBSim.xsl")


def _planet(parent, ex: JSBSimExport):
    """The ``<planet>`` element: a non-rotating sphere with gravity mu/r^2 (J2 = 0), or the rotating
    WGS-84 ellipsoid with J2 (JSBSim's default gravity model, ``simulation/gravity-model`` 1, takes
    J2; with J2 = 0 it is mu/r^2)."""
    r_ft = ex.planet_radius_m * M_TO_FT
    if ex.earth == "wgs84":
        root = _sub(parent, "planet", name=f"{ex.aircraft_id}-wgs84")
        _sub(
            root,
            "description",
            "The rotating WGS-84 Earth with J2 gravity (NIMA TR8350.2; J2 of EGM96), "
            "the values of spaceplane's wgs84 planet",
        )
        _sub(root, "semimajor_axis", f"{r_ft:.15g}", unit="FT")
        _sub(root, "semiminor_axis", f"{r_ft * (1.0 - ex.flattening):.15g}", unit="FT")
        _sub(root, "rotation_rate", f"{ex.omega_rad_s:.15g}", unit="RAD/SEC")
        _sub(root, "GM", f"{ex.gm_m3ps2 * M_TO_FT**3:.15g}", unit="FT3/SEC2")
        _sub(root, "J2", f"{ex.j2:.15g}")
        return
    root = _sub(parent, "planet", name=f"{ex.aircraft_id}-sphere")
    _sub(root, "description", "Non-rotating spherical planet, GM = g0 R^2, no J2 (the model of spaceplane)")
    _sub(root, "semimajor_axis", _num(r_ft), unit="FT")
    _sub(root, "semiminor_axis", _num(r_ft), unit="FT")
    _sub(root, "rotation_rate", "0", unit="RAD/SEC")
    _sub(root, "GM", _num(ex.gm_m3ps2 * M_TO_FT**3), unit="FT3/SEC2")
    _sub(root, "J2", "0")


def engine_xml() -> str:
    """A rocket engine that never fires (FGLinearization needs an engine; the thrust is external).

    Examples
    --------
    >>> import xml.etree.ElementTree as ET
    >>> root = ET.fromstring(engine_xml())
    >>> root.tag, root.get("name"), root.findtext("isp")        # the thrust is external: this engine never fires
    ('rocket_engine', 'spaceplane_zero_thrust', '1')
    """
    root = ET.Element("rocket_engine", {"name": "spaceplane_zero_thrust"})
    _sub(root, "isp", "1")
    return _serialise(root)


def nozzle_xml() -> str:
    """The zero-thrust engine's nozzle.

    Examples
    --------
    >>> import xml.etree.ElementTree as ET
    >>> area = ET.fromstring(nozzle_xml()).find("area")
    >>> area.text, area.get("unit")
    ('1', 'FT2')
    """
    root = ET.Element("nozzle", {"name": "spaceplane_zero_nozzle"})
    _sub(root, "area", "1", unit="FT2")
    return _serialise(root)


def _script_xml(ex: JSBSimExport, end_time_s: float, dt_s: float) -> str:
    root = ET.Element("runscript", {"name": f"{ex.aircraft_id} at Mach {ex.reference.mach:g}"})
    _sub(
        root,
        "description",
        f"{ex.vehicle_name} from its reference point at Mach {ex.reference.mach:g}, "
        "reference thrust, surfaces at trim; 1 ms steps",
    )
    _sub(root, "use", aircraft=ex.aircraft_id, initialize=ex.initialize_name)
    run = _sub(root, "run", start="0", end=_num(end_time_s), dt=_num(dt_s))
    _sub(run, "property", "simulation/integrator/rate/rotational", value="5")
    ev = _sub(run, "event", name="reference thrust")
    _sub(ev, "condition", "simulation/sim-time-sec ge 0")
    _sub(ev, "set", name="fcs/throttle-cmd-norm[0]", value="0.5")
    return _serialise(root, "http://jsbsim.sf.net/JSBSimScript.xsl")


def initialize_xml(ex: JSBSimExport) -> str:
    """The initial-condition file ``aircraft/<id>/<initialize_name>.xml`` (the reference point).

    Parameters
    ----------
    ex : JSBSimExport

    Examples
    --------
    >>> import math
    >>> import xml.etree.ElementTree as ET
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex = build_export(load_vehicle(), 4.0)
    >>> root = ET.fromstring(initialize_xml(ex))
    >>> root.get("name") == ex.initialize_name, round(float(root.findtext("altitude")) * 0.3048, 6)   # ft
    (True, 17840.0)
    >>> round(float(root.findtext("vt")) * 0.3048, 6), math.isclose(float(root.findtext("alpha")), ex.reference.alpha_rad)
    (1310.0, True)
    """
    fc = ex.reference
    lat, lon, az = ex.launch_deg
    root = ET.Element("initialize", {"name": ex.initialize_name})
    if ex.earth == "wgs84":
        _sub(root, "latitude", _num(lat), unit="DEG", type="geodetic")
        _sub(root, "longitude", _num(lon), unit="DEG")
    else:
        _sub(root, "latitude", "0", unit="RAD", type="geocentric")
        _sub(root, "longitude", "0", unit="RAD")
    _sub(root, "altitude", _num(fc.h_m * M_TO_FT), unit="FT")
    _sub(root, "vt", _num(fc.V_mps * M_TO_FT), unit="FT/SEC")
    _sub(root, "alpha", _num(fc.alpha_rad), unit="RAD")
    _sub(root, "beta", "0", unit="RAD")
    _sub(root, "gamma", _num(fc.gamma_rad), unit="RAD")
    _sub(root, "phi", "0", unit="RAD")
    if ex.earth == "wgs84":
        _sub(root, "psi", _num(az), unit="DEG")
    else:
        _sub(root, "psi", "0", unit="RAD")
    return _serialise(root)


def _serialise(root, xsl=None) -> str:
    ET.indent(root, space="  ")
    head = '<?xml version="1.0"?>\n'
    if xsl:
        head += f'<?xml-stylesheet type="text/xsl" href="{xsl}"?>\n'
    return head + ET.tostring(root, encoding="unicode") + "\n"


def write_export(ex: JSBSimExport, out_dir) -> list[Path]:
    """Write the aircraft folder, planet, engine and script files into ``out_dir`` (atomically).

    Parameters
    ----------
    ex : JSBSimExport
    out_dir : path-like
        Root folder (JSBSim's root directory: ``aircraft/``, ``engine/``, ``scripts/``).

    Returns
    -------
    list of Path
        The files written, relative to ``out_dir``.

    Examples
    --------
    >>> import tempfile
    >>> from spaceplane.vehicles import load_vehicle
    >>> files = write_export(build_export(load_vehicle(), 4.0), tempfile.mkdtemp())
    >>> [str(f) for f in files][:2]
    ['aircraft/nal-spaceplane/nal-spaceplane.xml', 'aircraft/nal-spaceplane/nal-spaceplane_ic_mach4.xml']
    """
    files = {
        Path("aircraft") / ex.aircraft_id / f"{ex.aircraft_id}.xml": ex.aircraft_xml(),
        Path("aircraft") / ex.aircraft_id / f"{ex.initialize_name}.xml": initialize_xml(ex),
        Path("engine") / "spaceplane_zero_thrust.xml": engine_xml(),
        Path("engine") / "spaceplane_zero_nozzle.xml": nozzle_xml(),
        Path("scripts") / ex.script_name: ex.script_xml(),
    }
    with atomic_directory(out_dir) as tmp:
        for rel, text in files.items():
            (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
            (tmp / rel).write_text(text)
    return list(files)
