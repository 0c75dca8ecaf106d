"""Typed, immutable description of a vehicle, as loaded from its TOML file."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import ClassVar

import numpy as np

from spaceplane.aerodynamics.polar import Polar
from spaceplane.environment.atmosphere import get_atmosphere
from spaceplane.errors import SpaceplaneError
from spaceplane.formatting import short_repr
from spaceplane.mach_table import MachTable
from spaceplane.propulsion import SeparableRationalEngine

__all__ = [
    "DERIVATIVE_NAMES",
    "Geometry",
    "MassProperties",
    "inertia_tensor",
    "Environment",
    "AscentSpec",
    "SURFACES",
    "Actuator",
    "DEFAULT_ACTUATORS",
    "HQ_CLASSES",
    "HQ_CATEGORIES",
    "GOAL_MODES",
    "OSCILLATORY_GOALS",
    "DesignSpec",
    "Vehicle",
    "frozen_array",
]

# Aerodynamic derivative names a derivative table may carry (Appendix 1; per radian, rates per
# non-dimensional rate). Missing ones are zero.
DERIVATIVE_NAMES = (
    "CX_alpha",
    "CX_q",
    "CX_alphadot",
    "CX_de",
    "CY_beta",
    "CY_p",
    "CY_r",
    "CY_da",
    "CY_dr",
    "CZ_alpha",
    "CZ_alphadot",
    "CZ_q",
    "CZ_de",
    "Cl_beta",
    "Cl_p",
    "Cl_r",
    "Cl_da",
    "Cl_dr",
    "Cm_alpha",
    "Cm_alphadot",
    "Cm_q",
    "Cm_de",
    "Cn_beta",
    "Cn_p",
    "Cn_r",
    "Cn_da",
    "Cn_dr",
    # Speed derivatives d C / d(dV/V0) at constant alpha and beta (see docs/vehicle-format.md
    # for the thrust convention). The lateral ones are zero for a symmetric vehicle unless a source gives them.
    "CX_u",
    "CZ_u",
    "Cm_u",
    "CY_u",
    "Cl_u",
    "Cn_u",
)


@dataclass(frozen=True)
class Geometry:
    """Reference geometry (paper §2). ``length_m`` and ``cg_from_nose_fraction`` are None when the file
    does not give them (only the NAL panel geometry of Appendix 2 uses them).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> g = load_vehicle().geometry
    >>> g.span_m, g.reference_area_m2, round(g.cg_from_nose_m, 2)     # c.g. at 68 % of 64 m
    (29.8, 532.5, 43.52)
    >>> load_vehicle("boeing-747-cruise").geometry.length_m is None   # not given, not needed
    True
    """

    length_m: float | None
    cg_from_nose_fraction: float | None
    span_m: float
    mean_chord_m: float
    reference_area_m2: float
    source: str = ""

    @property
    def cg_from_nose_m(self) -> float:
        if self.length_m is None or self.cg_from_nose_fraction is None:
            raise SpaceplaneError("the vehicle file gives no length_m and cg_from_nose_fraction ([geometry])")
        return self.length_m * self.cg_from_nose_fraction


@dataclass(frozen=True)
class MassProperties:
    """Take-off (or reference) mass and body-axis inertia tensor (paper §2, eq 16's [I]).

    Products of inertia are ``I_xy = ∫ x y dm``, ``I_xz = ∫ x z dm``, ``I_yz = ∫ y z dm`` (body axes:
    x forward, y right, z down), so that the tensor is ::

        [[ Ixx, -Ixy, -Ixz],
         [-Ixy,  Iyy, -Iyz],
         [-Ixz, -Iyz,  Izz]]

    (the convention of Etkin & Reid, Nelson and Stevens & Lewis). Zero by default.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> m = load_vehicle().mass
    >>> m.takeoff_mass_kg, m.Iyy_kgm2
    (350000.0, 37700000.0)
    """

    takeoff_mass_kg: float
    Ixx_kgm2: float
    Iyy_kgm2: float
    Izz_kgm2: float
    source: str = ""
    Ixy_kgm2: float = 0.0
    Ixz_kgm2: float = 0.0
    Iyz_kgm2: float = 0.0

    def inertia_tensor(self) -> np.ndarray:
        """The 3x3 body-axis inertia tensor [kg m^2] (see the class notes for the signs)."""
        return inertia_tensor(self.Ixx_kgm2, self.Iyy_kgm2, self.Izz_kgm2, self.Ixy_kgm2, self.Ixz_kgm2, self.Iyz_kgm2)


def inertia_tensor(Ixx, Iyy, Izz, Ixy=0.0, Ixz=0.0, Iyz=0.0) -> np.ndarray:
    """The inertia tensor from moments and products of inertia (``I_xz = ∫ x z dm``, entries ``-I_xz``).

    Parameters
    ----------
    Ixx, Iyy, Izz : float or array_like
        Moments of inertia [kg m^2].
    Ixy, Ixz, Iyz : float or array_like
        Products of inertia [kg m^2], defined as integrals of ``x y``, ``x z``, ``y z`` dm.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> inertia_tensor(1.0, 2.0, 3.0, Ixz=0.5)                   # products enter with a minus sign
    array([[ 1. , -0. , -0.5],
           [-0. ,  2. , -0. ],
           [-0.5, -0. ,  3. ]])
    """
    Ixx, Iyy, Izz, Ixy, Ixz, Iyz = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (Ixx, Iyy, Izz, Ixy, Ixz, Iyz))
    )
    return np.stack(
        [np.stack([Ixx, -Ixy, -Ixz], -1), np.stack([-Ixy, Iyy, -Iyz], -1), np.stack([-Ixz, -Iyz, Izz], -1)], -2
    )


@dataclass(frozen=True)
class Environment:
    """Atmosphere model name, gravity and planet radius used with the vehicle.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> load_vehicle().environment.gravity_components, load_vehicle("navion").environment.gravity_components
    ('paper', 'exact')
    """

    atmosphere: str = "paper"
    gravity_mps2: float = 9.80665
    planet_radius_m: float = 6378137.0
    source: str = ""
    #: Gravity components of eq (17) used by default for this vehicle: ``"paper"`` (as printed, to
    #: reproduce the paper's tables) or ``"exact"`` (side force m g cos(theta) sin(Phi)).
    gravity_components: str = "paper"


@dataclass(frozen=True)
class AscentSpec:
    """The constant-dynamic-pressure ascent to fly (paper §3.1-3.2).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> a = load_vehicle().ascent
    >>> a.dynamic_pressure_Pa, a.initial_mach, a.final_mach
    (85000.0, 1.33, 12.0)
    >>> load_vehicle("navion").ascent is None                    # a conventional aircraft flies no ascent
    True
    """

    dynamic_pressure_Pa: float
    initial_mach: float
    initial_flight_path_angle_deg: float
    initial_mass_kg: float
    final_mach: float
    thrust_ramp_s: float
    reference_mach: tuple[float, ...]
    source: str = ""


#: Control surfaces that have an actuator model (``[actuators.NAME]`` of the vehicle file).
SURFACES = ("elevator", "aileron", "rudder")


@dataclass(frozen=True)
class Actuator:
    """One control-surface actuator: a first-order lag with position and rate limits.

    ``delta_dot = (delta_command - delta) / time_constant_s``, the position held inside
    ``+-position_limit_deg`` and the rate inside ``+-rate_limit_deg_per_s`` (the linear analyses
    use the lag only; the limits are for the simulations). The paper gives no actuator data; the
    defaults (:data:`DEFAULT_ACTUATORS`) and their sources are in docs/vehicle-format.md.

    Attributes
    ----------
    time_constant_s : float
        Lag time constant [s]; 0 is an ideal actuator.
    position_limit_deg : float
        Largest deflection either way [deg].
    rate_limit_deg_per_s : float
        Largest deflection rate either way [deg/s].
    source : str

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> rudder = load_vehicle().actuators["rudder"]
    >>> rudder.time_constant_s, rudder.position_limit_deg, rudder.rate_limit_deg_per_s
    (0.05, 27.0, 14.0)
    """

    time_constant_s: float
    position_limit_deg: float
    rate_limit_deg_per_s: float
    source: str = ""


#: Defaults when a vehicle file has no ``[actuators]`` entry for a surface (docs/vehicle-format.md).
#: Lag 0.05 s: a 20 rad/s first-order servo (Stevens & Lewis's 20.2/(s + 20.2) surface actuator,
#: rounded); limits of the Space Shuttle orbiter: elevons +20/-35 deg (the smaller travel, 20 deg,
#: for elevator and aileron) and 20 deg/s, rudder +-27 deg and 14 deg/s.
DEFAULT_ACTUATORS = MappingProxyType(
    {
        "elevator": Actuator(0.05, 20.0, 20.0, "default: 20 rad/s lag; Shuttle orbiter elevon travel and rate"),
        "aileron": Actuator(0.05, 20.0, 20.0, "default: 20 rad/s lag; Shuttle orbiter elevon travel and rate"),
        "rudder": Actuator(0.05, 27.0, 14.0, "default: 20 rad/s lag; Shuttle orbiter rudder travel and rate"),
    }
)


#: Handling-quality classes and flight-phase categories of MIL-F-8785C (1.3, 1.5) a ``[design]`` may name.
HQ_CLASSES = ("I", "II", "II-C", "II-L", "III", "IV")
HQ_CATEGORIES = ("A", "B", "C")
#: Step-1 design goals a ``[design.goals]`` table may give: the oscillatory modes as a pair
#: [Re, Im] (the conjugate implied), the real ones as one root [1/s].
GOAL_MODES = ("short_period", "dutch_roll", "roll", "spiral")
OSCILLATORY_GOALS = ("short_period", "dutch_roll")


@dataclass(frozen=True)
class DesignSpec:
    """The ``[design]`` table: what the stability augmentation is designed to (§5).

    Attributes
    ----------
    hq_class : str or None
        MIL-F-8785C aircraft class (``"I"`` ... ``"IV"``); None if the file does not say.
    category : str or None
        Flight-phase category ``"A"``, ``"B"`` or ``"C"``.
    level : int or None
        The MIL-F-8785C level asked for (1-3): the default step-2 region ``mil-l<level>``.
    region : str or None
        Default step-2 region (``"paper"``, ``"mil-l1"`` ...), overriding ``level``'s.
    goal_mach : ndarray or None
        Mach numbers of per-Mach goals (None: each goal holds for every Mach number).
    goals : Mapping[str, ndarray]
        Mode (:data:`GOAL_MODES`) -> complex goal root(s) [1/s], one per ``goal_mach`` entry (or
        one); the upper root of an oscillatory pair. Modes not given are derived from the class.
    source, goals_source : str

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> d = load_vehicle().design
    >>> d.hq_class, d.category, d.level, d.region
    ('III', 'B', 1, 'paper')
    >>> complex(d.goals["short_period"][0])                      # the section 5.1 goal
    (-2.66+2.713j)
    """

    hq_class: str | None = None
    category: str | None = None
    level: int | None = None
    region: str | None = None
    goal_mach: np.ndarray | None = None
    goals: Mapping[str, np.ndarray] = field(default_factory=dict)
    source: str = ""
    goals_source: str = ""

    def __post_init__(self):
        object.__setattr__(self, "goals", MappingProxyType(dict(self.goals)))


@dataclass(frozen=True)
class Vehicle:
    """A vehicle: geometry, mass, aerodynamics, propulsion and its tabulated data.

    Build one with :func:`spaceplane.vehicles.load_vehicle`.

    Attributes
    ----------
    id, name, description, source : str
        Identification; ``id`` is what ``--vehicle`` accepts for embedded vehicles.
    geometry, mass, environment, ascent
        See the respective classes.
    polar : Polar or None
        CL, CD polynomials (Table 1); None if the file has no ``[aerodynamics.polar]``.
    engine : SeparableRationalEngine or None
        Thrust and specific impulse (eqs 12-13); None if the file has no ``[propulsion]``.
    ascent : AscentSpec or None
        None if the file has no ``[ascent]`` (e.g. a conventional aircraft): analyses that fly the
        ascent then fail with one clear line (:meth:`require`).
    reference_conditions : MachTable or None
        Tabulated reference conditions (Table A.1, or an aircraft's trimmed flight conditions), if the
        file has them. ``meta`` carries ``inertia_axes`` and ``trim``.
    derivatives : Mapping[str, MachTable]
        Derivative tables by configuration (``"clean"``: Table A.2, ``"canard"``: Table A.3).
    trim : Mapping[str, MachTable]
        Trim tables by configuration.
    q_controller : MachTable or None
        Gains K [deg/kPa] of the dynamic-pressure controller (eq 33), against Mach.
    published : Mapping[str, Mapping[str, float]]
        Results published for this vehicle, for comparison in reports (e.g. ``"ascent_initial"``).
    actuators : Mapping[str, Actuator]
        Surface -> actuator (:data:`SURFACES`), defaults where the file has none.
    design : DesignSpec
        The ``[design]`` table (empty where the file has none).
    path : Path or None
        The file it was read from; ``sha256`` its hash.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")
    >>> v.id, v.polar is None, len(v.sha256)     # no Table 1 polar: a textbook aircraft in cruise
    ('navion', True, 64)
    """

    id: str
    name: str
    description: str
    source: str
    geometry: Geometry
    mass: MassProperties
    environment: Environment
    polar: Polar | None = None
    engine: SeparableRationalEngine | None = None
    ascent: AscentSpec | None = None
    reference_conditions: MachTable | None = None
    derivatives: Mapping[str, MachTable] = field(default_factory=dict)
    trim: Mapping[str, MachTable] = field(default_factory=dict)
    q_controller: MachTable | None = None
    published: Mapping[str, Mapping[str, object]] = field(default_factory=dict)
    actuators: Mapping[str, Actuator] = field(default_factory=lambda: dict(DEFAULT_ACTUATORS))
    design: DesignSpec = field(default_factory=DesignSpec)
    path: Path | None = None
    sha256: str = ""

    def __repr__(self) -> str:
        where = self.path.name if self.path else "in memory"
        return short_repr(
            "Vehicle",
            repr(self.id),
            repr(self.name),
            where,
            f"sha256 {self.sha256[:12]}" if self.sha256 else "no file hash",
        )

    def __post_init__(self):
        for name in ("derivatives", "trim", "published", "actuators"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))

    def derivative_table(self, config: str = "clean") -> MachTable:
        """The derivative table of a configuration, with a clear error if the file lacks it.

        Parameters
        ----------
        config : str
            Configuration, e.g. ``"clean"`` (Table A.2) or ``"canard"`` (Table A.3).
        """
        try:
            return self.derivatives[config]
        except KeyError:
            have = ", ".join(self.derivatives) or "none"
            raise SpaceplaneError(
                f"vehicle {self.id!r} has no derivative table for configuration {config!r} (it has: {have})"
            ) from None

    def absent_axes(self, config: str = "clean") -> dict:
        """The axes the vehicle file does not describe, with the reason.

        A derivative table without any non-zero lateral derivative (C_Y, C_l, C_n), the longitudinal
        model of a hypersonic cruiser for instance, leaves only the kinematics in the lateral
        equations: nothing to design or analyse there.

        Parameters
        ----------
        config : str
            Derivative table.

        Returns
        -------
        dict
            ``{"lateral": reason}`` or ``{}``.
        """
        table = self.derivative_table(config)
        names = [n for n in DERIVATIVE_NAMES if n.startswith(("CY_", "Cl_", "Cn_")) and n in table.columns]
        if any(np.any(np.asarray(table.columns[n]) != 0) for n in names):
            return {}
        return {"lateral": f"derivative table '{config}' has no lateral derivatives (C_Y, C_l, C_n)"}

    #: Table of the vehicle file behind each optional attribute, for :meth:`require`.
    _TABLES: ClassVar[dict[str, str]] = {
        "ascent": "[ascent]",
        "polar": "[aerodynamics.polar]",
        "engine": "[propulsion]",
        "reference_conditions": "[reference_conditions]",
        "q_controller": "[q_controller]",
    }

    def missing(self, *attributes: str) -> list[str]:
        """The file tables (``"[ascent]"``...) of the optional ``attributes`` the vehicle lacks.

        Parameters
        ----------
        *attributes : str
            As :meth:`require`.

        Examples
        --------
        >>> from spaceplane.vehicles import load_vehicle
        >>> load_vehicle("navion").missing("ascent", "q_controller"), load_vehicle().missing("ascent")
        (['[ascent]', '[q_controller]'], [])
        """
        return [self._TABLES[a] for a in attributes if getattr(self, a) is None]

    def require(self, *attributes: str, what: str = "this analysis") -> None:
        """Raise one clear :class:`~spaceplane.errors.SpaceplaneError` if any of the optional tables is missing.

        Parameters
        ----------
        *attributes : str
            ``"ascent"``, ``"polar"``, ``"engine"``, ``"reference_conditions"``, ``"q_controller"``.
        what : str
            The analysis that needs them, for the message.
        attributes : str
            Vehicle attributes an analysis needs (e.g. ``"ascent"``, ``"polar"``).
        """
        missing = self.missing(*attributes)
        if missing:
            where = f" ({self.path.name})" if self.path else ""
            raise SpaceplaneError(f"vehicle {self.id!r}{where} has no {' or '.join(missing)} table, which {what} needs")

    def reference_machs(self) -> tuple:
        """The Mach numbers of the vehicle's reference points: the ascent's ``reference_mach``, else the
        rows of ``[reference_conditions]``, else ()."""
        if self.ascent is not None and self.ascent.reference_mach:
            return tuple(float(m) for m in self.ascent.reference_mach)
        if self.reference_conditions is not None:
            return tuple(float(m) for m in self.reference_conditions.mach)
        return ()

    def atmosphere_model(self):
        """The atmosphere model object the vehicle file selects."""
        return get_atmosphere(self.environment.atmosphere)

    def summary(self) -> dict:
        """Identification and key numbers, for provenance."""
        return {
            "id": self.id,
            "name": self.name,
            "path": str(self.path) if self.path else None,
            "sha256": self.sha256,
            "reference_area_m2": self.geometry.reference_area_m2,
            "span_m": self.geometry.span_m,
            "mean_chord_m": self.geometry.mean_chord_m,
        }


def frozen_array(values) -> np.ndarray:
    """A read-only float array.

    Parameters
    ----------
    values : array_like
        The numbers.

    Examples
    --------
    >>> a = frozen_array([1, 2])
    >>> a, a.flags.writeable
    (array([1., 2.]), False)
    """
    arr = np.array(values, dtype=float)
    arr.setflags(write=False)
    return arr
