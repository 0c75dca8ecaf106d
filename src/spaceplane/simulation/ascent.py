"""The augmented ascent in clear-air turbulence (paper §6, eqs 33-45, Fig. 14).

Three-degree-of-freedom longitudinal motion in two coupled parts, as in §6:

* the rigid-body perturbations ``dx = (d_alpha, d_q, d_u, d_theta)`` of eq (35), with the
  longitudinal matrices A, b (elevator) and c (turbulence) of the reference points interpolated
  linearly in Mach, and the step-1 output feedback ``d_delta_e = K1 d_alpha + K2 d_q`` (eq 22)
  with its gains interpolated too;
* the point-mass trajectory, eqs (38)-(40), (4) with the definitions (41)-(44), thrust ramped
  (eq 14) then at its maximum as in §3, and the dynamic-pressure controller
  ``alpha_c = K(M) (Q - Q0) + alpha(M = 1.33)`` (eq A3-1; see :mod:`spaceplane.control.qcontrol`
  for the sign of eq 33). The vehicle is trimmed at alpha_c (footnote 6): the elevator angle is the
  perturbation only.

The altitude is a state (eq 40) and Q follows from eq (8); eq (3) is its derivative and is not
integrated separately. The turbulence column c is the derivative of eq (16) with respect to the
aerodynamic angle of attack alone (the gust changes the flow angle, not the attitude), computed by
the complex step; eq (45) prints its first entry with C_L,alpha for C_Z,alpha and its second
without the chord.

Integration: classical fourth-order Runge-Kutta at a fixed step (default
``spaceplane.config.defaults["simulation.dt_s"]``, 0.04 s, and its convergence in
:mod:`spaceplane.config`), the gust held over each step
(zero-order hold; the paper's frozen gust changes once per scale length, 0.15-1 s). The compiled
kernel (``spaceplane.simulation._kernel``) advances a whole batch of runs per call, which the
Monte Carlo campaigns use.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from spaceplane import config
from spaceplane.control.schedule import design_schedule
from spaceplane.dynamics.eom import state_derivative, vehicle_parameters
from spaceplane.environment.turbulence import SpectralGustField, load_turbulence_table
from spaceplane.errors import SpaceplaneError
from spaceplane.formatting import history_csv, short_repr
from spaceplane.kernels.pointmass import polar_table
from spaceplane.reference import as_conditions
from spaceplane.simulation._kernel import N_STATE, REC_NAMES, BatchRuns, SimulationModel, Stepping, simulate_batch
from spaceplane.simulation.seeds import run_seed

if TYPE_CHECKING:
    from spaceplane.trajectory import AscentResult, InitialCondition
    from spaceplane.vehicles.model import Vehicle

__all__ = [
    "DEG",
    "LONGITUDINAL",
    "DEFAULT_DT_S",
    "RK4_STABLE_RADIUS",
    "GUST_MODES",
    "HISTORY_UNITS",
    "LongitudinalPlant",
    "turbulence_columns",
    "build_plant",
    "SimulationResult",
    "Setup",
    "FEEDFORWARDS",
    "POINT_MASSES",
    "DEFAULT_POINT_MASS",
    "prepare",
    "gust_arrays",
    "run_batch",
    "batch_inputs",
    "simulate_ascent",
]

DEG = math.pi / 180.0
LONGITUDINAL = (0, 4, 2, 6)  # alpha, q, u, theta in the 8-state vector of eq (20)
#: Default integration step [s] (:mod:`spaceplane.config`, where its convergence is stated).
DEFAULT_DT_S = config.defaults["simulation.dt_s"]
#: RK4 is stable (``|R(z)|`` <= 0.87) for every z = lambda dt in the left half-disk ``|z|`` <= 2.5
#: (the real-axis limit is 2.785, the imaginary-axis limit 2.828).
RK4_STABLE_RADIUS = 2.5
GUST_MODES = {"none": 0, "paper": 1, "dryden": 2, "von-karman": 2}
HISTORY_UNITS = {
    "time_s": "s",
    "V_mps": "m/s",
    "gamma_deg": "deg",
    "mach": "-",
    "alpha_deg": "deg",
    "alpha_c_deg": "deg",
    "h_m": "m",
    "downrange_m": "m",
    "alpha_turb_deg": "deg",
    "elevator_deg": "deg",
    "dynamic_pressure_Pa": "Pa",
    "d_u_mps": "m/s",
    "d_theta_deg": "deg",
    "d_alpha_deg": "deg",
    "d_q_degps": "deg/s",
    "mass_kg": "kg",
    "thrust_N": "N",
}


@dataclass(frozen=True)
class LongitudinalPlant:
    """Eq (35)'s matrices and eq (22)'s gains at the design Mach numbers.

    Attributes
    ----------
    mach : ndarray (n,)
    A : ndarray (n, 4, 4)
        Open-loop longitudinal matrix, states (alpha, q, u, theta).
    b : ndarray (n, 4)
        Elevator column [per rad].
    c : ndarray (n, 4)
        Turbulence column [per rad of disturbing angle of attack].
    K : ndarray (n, 2)
        (K1 [rad/rad], K2 [s]).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> plant = build_plant(load_vehicle(), [2.0, 3.0])
    >>> plant.A.shape, plant.b.shape, plant.c.shape, plant.K.shape   # eq (35) at two design points
    ((2, 4, 4), (2, 4), (2, 4), (2, 2))
    """

    mach: np.ndarray
    A: np.ndarray
    b: np.ndarray
    c: np.ndarray
    K: np.ndarray

    def closed_loop(self) -> np.ndarray:
        """A + b (K1, K2, 0, 0) at each design point."""
        k = np.zeros((self.mach.size, 4))
        k[:, 0], k[:, 1] = self.K[:, 0], self.K[:, 1]
        return self.A + self.b[:, :, None] * k[:, None, :]


def turbulence_columns(params) -> np.ndarray:
    """c of eq (35): d f / d alpha_aero at each reference point, by the complex step (8 states).

    Parameters
    ----------
    params : EOMParameters
        Reference points (from :func:`spaceplane.dynamics.eom.vehicle_parameters`).

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.dynamics.eom import vehicle_parameters
    >>> from spaceplane.reference import flight_conditions
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> p = vehicle_parameters(v, flight_conditions(v).at([2.0]))
    >>> c = turbulence_columns(p)
    >>> c.shape, bool(np.allclose(c[0, [1, 3, 5]], 0.0))      # the gust moves no lateral state
    ((1, 8), True)
    >>> np.round(c[0, [0, 2, 4]], 4)                          # d(alpha-dot, u-dot, q-dot) / d alpha_aero
    array([-0.4094, -0.563 , -9.8968])
    """
    h = 1e-30
    shifted = dataclasses.replace(params, alpha0=params.alpha0 - 1j * h)
    x0 = params.reference_state().astype(complex)
    f = state_derivative(x0, np.zeros((len(params), 4), dtype=complex), shifted)
    return f.imag / h


def build_plant(
    vehicle, machs=None, *, gains=None, schedule=None, reference="auto", gravity=None, config="clean"
) -> LongitudinalPlant:
    """The §6 plant from the vehicle's linear models and a step-1 gain schedule.

    Parameters
    ----------
    vehicle : Vehicle
    machs : sequence of float, optional
        Design points (default: the schedule's, else the vehicle's default reference points).
    gains : ndarray (n, 2), optional
        (K1, K2) per design point, overriding the schedule's.
    schedule : GainSchedule, optional
        Default: a new step-1 design (:func:`spaceplane.control.schedule.design_schedule`, §5.1) with
        this ``reference`` and ``gravity``. A given schedule brings its own A and b (linearised at its
        own reference points); ``reference`` and ``gravity`` then set the turbulence columns c only.
    reference : FlightConditions or {"auto", "table", "trajectory"}
        Reference points of the linear models (:mod:`spaceplane.reference`; a name is resolved once
        here), passed on as the one object to the design and the linearisation.
    gravity : {"paper", "exact"}, optional
        Side-force gravity of every linearisation here (the design's and the turbulence columns').
        Default: the vehicle file's ``gravity_components``, as every analysis (``"paper"`` for the NAL
        Spaceplane). The longitudinal plant is the same for both at a wings-level reference (eq 17:
        only the side force's Phi column differs, by cos(theta0)); the lateral gains differ.
    config : str
        Derivative table.

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.control.schedule import design_schedule
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> plant = build_plant(v, [2.0, 3.0])                    # a step-1 design at the same points
    >>> bool(np.allclose(plant.K, design_schedule(v, [2.0, 3.0]).K_longitudinal))
    True
    """
    reference = as_conditions(vehicle, reference)
    if schedule is None:
        schedule = design_schedule(vehicle, machs, step=1, reference=reference, config=config, gravity=gravity)
    machs = np.asarray(schedule.mach if machs is None else machs, dtype=float)
    point = schedule.at(machs)
    conds = reference.at(machs)
    params = vehicle_parameters(vehicle, conds, config=config, gravity=gravity)
    c_lon = turbulence_columns(params)[:, np.array(LONGITUDINAL)]
    K = point.K_longitudinal if gains is None else np.asarray(gains, dtype=float).reshape(machs.size, 2)
    return LongitudinalPlant(
        mach=machs, A=np.array(point.A_longitudinal), b=np.array(point.b_elevator), c=c_lon, K=np.array(K)
    )


@dataclass(frozen=True)
class SimulationResult:
    """One simulated ascent (Fig. 14) and its summary.

    Attributes
    ----------
    history : Mapping[str, ndarray]
        Time histories (keys and units in :data:`HISTORY_UNITS`), every ``record_dt_s``.
    final_time_s, final_mach, max_abs_elevator_deg, max_abs_q_deviation_percent, max_abs_alpha_turb_deg : float
    stable : bool
        Reached the final Mach number with bounded perturbations and a closed loop whose poles, at
        every design point, have negative real parts (short period, phugoid).
    seed : int or None
    options : Mapping

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> s = simulate_ascent(v, seed=3, setup=prepare(v)).summary()
    >>> s["final_mach"], s["stable"]
    (12.0, True)
    """

    history: Mapping[str, np.ndarray]
    final_time_s: float
    final_mach: float
    max_abs_elevator_deg: float
    max_abs_q_deviation_percent: float
    max_abs_alpha_turb_deg: float
    max_abs_d_alpha_deg: float
    stable: bool
    seed: int | None
    options: Mapping[str, object] = field(default_factory=dict)

    def __repr__(self) -> str:
        return short_repr(
            "SimulationResult",
            f"seed {self.seed}",
            f"Mach {self.final_mach:g} at {self.final_time_s:.2f} s",
            "stable" if self.stable else "unstable",
            max_abs_elevator_deg=self.max_abs_elevator_deg,
            max_abs_q_deviation_percent=self.max_abs_q_deviation_percent,
        )

    def __post_init__(self):
        object.__setattr__(self, "history", MappingProxyType(dict(self.history)))
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))

    def summary(self) -> dict:
        """The JSON of ``spaceplane simulate --json``."""
        return {
            "final_time_s": self.final_time_s,
            "final_mach": self.final_mach,
            "max_abs_elevator_deg": self.max_abs_elevator_deg,
            "max_abs_q_deviation_percent": self.max_abs_q_deviation_percent,
            "max_abs_alpha_turb_deg": self.max_abs_alpha_turb_deg,
            "stable": self.stable,
        }

    def state_at_mach(self, mach: float) -> dict:
        """Every recorded variable at ``mach``, interpolated in the recorded histories.

        Parameters
        ----------
        mach : float
            Mach number inside the flown range.
        """
        M = self.history["mach"]
        return {k: float(np.interp(mach, M, v)) for k, v in self.history.items()}

    def history_csv(self) -> str:
        """The time histories as CSV text, header ``name [unit]``."""
        return history_csv(self.history, HISTORY_UNITS)


@dataclass
class Setup:
    """Everything the kernel needs, built once per vehicle and options (reused by campaigns).

    ``initial`` and ``dynamic_pressure_Pa`` are those of the reference ``ascent`` (its initial
    condition and constant Q); ``model`` holds the tables every run shares.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare(load_vehicle())
    >>> type(setup).__name__, setup.closed_loop_stable
    ('Setup', True)
    """

    vehicle: Vehicle
    plant: LongitudinalPlant
    initial: InitialCondition
    q_mach: np.ndarray
    q_gain: np.ndarray
    ff_mach: np.ndarray
    ff_alpha: np.ndarray
    feedforward: str
    point_mass: str
    model: SimulationModel
    dynamic_pressure_Pa: float
    ascent: AscentResult
    turbulence: str
    severity: str | float
    probability: float
    cell_m: float
    distance_m: float
    dt: float
    record_every: int
    t_max: float
    mach_final: float
    closed_loop_stable: bool


FEEDFORWARDS = ("reference", "initial")
#: The angle of attack of the point mass of eqs (38)-(39): "reference" (alpha_c, each gust counted
#: once), or "perturbed" as printed (thrust at alpha = alpha_c + d_alpha, airloads at alpha* = alpha
#: + d_alpha_turb, so that eqs (43)-(44) count the gust's lift and drag a second time).
POINT_MASSES = ("reference", "perturbed")
#: The default point mass (:data:`spaceplane.config.defaults` ``"simulation.point_mass"``): each gust once.
DEFAULT_POINT_MASS = config.defaults["simulation.point_mass"]


def prepare(
    vehicle,
    *,
    plant=None,
    turbulence=None,
    severity=None,
    dt=None,
    record_dt=None,
    reference="auto",
    feedforward=None,
    point_mass=None,
) -> Setup:
    """Build the kernel inputs for ``vehicle`` (see :func:`~spaceplane.simulation.ascent.simulate_ascent` for
    the options).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (its [q_controller], derivatives, ascent).
    plant : LongitudinalPlant, optional
        Default: :func:`build_plant` with the step-1 gains.
    turbulence : {"paper", "dryden", "von-karman", "none"}, optional
        Gust model.
    severity : str or float, optional
        ``light``, ``moderate``, ``severe`` or a probability of exceedance.
    dt : float, optional
        RK4 step [s].
    record_dt : float, optional
        Recording interval [s].
    (Options left at None take :data:`spaceplane.config.defaults` ``"simulation.*"``.)
    reference : FlightConditions or {"auto", "table", "trajectory"}
        Reference points (:mod:`spaceplane.reference`; a name is resolved once here). Their flown
        ascent gives the initial condition, the constant dynamic pressure Q0, the atmosphere, the
        final Mach number and (``feedforward="reference"``) the feed-forward alpha(M); their points the
        linear models.
    feedforward : {"reference", "initial"}
        Angle-of-attack offset of the Q controller (see :func:`simulate_ascent`).
    point_mass : {"reference", "perturbed"}
        Angle of attack of the point mass of eqs (38)-(39) (see :func:`simulate_ascent`; default
        ``"reference"``, each gust counted once).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare(load_vehicle())       # linear models, step-1 gains, eq (33)'s K, gusts
    >>> setup.closed_loop_stable, setup.dt, setup.q_gain.tolist()
    (True, 0.04, [0.29, 0.47, 0.71, 0.95, 1.25, 1.33, 1.7])
    """
    turbulence = config.get("simulation.turbulence", turbulence)
    severity = config.get("simulation.severity", severity)
    dt = config.get("simulation.dt_s", dt)
    record_dt = config.get("simulation.record_dt_s", record_dt)
    feedforward = config.get("simulation.feedforward", feedforward)
    point_mass = config.get("simulation.point_mass", point_mass)
    if turbulence not in GUST_MODES:
        raise SpaceplaneError(f"unknown turbulence model {turbulence!r}; use one of {', '.join(GUST_MODES)}")
    if not dt > 0 or not record_dt > 0:
        raise SpaceplaneError("the time step and the recording interval must be positive")
    if feedforward not in FEEDFORWARDS:
        raise SpaceplaneError(f"unknown feedforward {feedforward!r}; use one of {', '.join(FEEDFORWARDS)}")
    if point_mass not in POINT_MASSES:
        raise SpaceplaneError(f"unknown point mass {point_mass!r}; use one of {', '.join(POINT_MASSES)}")
    if vehicle.q_controller is None:
        raise SpaceplaneError(f"vehicle {vehicle.id!r} has no [q_controller] gain table (eq 33)")
    reference = as_conditions(vehicle, reference)
    # The reference ascent gives the initial condition, the constant Q0, the atmosphere, the final
    # Mach number and the feed-forward alpha(M).
    ascent = reference.flown("the simulated ascent of §6")
    plant = plant or build_plant(vehicle, reference=reference)
    init = ascent.initial
    Q0 = reference.dynamic_pressure_Pa
    mach_final = float(ascent.final.mach)
    table = load_turbulence_table()
    probability = table.probability_of(severity)
    # Atmosphere, gust intensity and the altitude factors of eqs (12)-(13) tabulated on a uniform
    # altitude grid (25 m), the Mach factors on a uniform Mach grid (0.001): the kernel interpolates
    # linearly (relative errors below 1e-6 for these smooth functions).
    atm = ascent.atmosphere or vehicle.atmosphere_model()
    h_top = 80000.0 if getattr(atm, "name", "") == "ussa1976" else 120000.0
    h = np.arange(0.0, h_top + 1.0, 25.0)
    eng = vehicle.engine
    hk = h / 1000.0
    atm_table = np.stack(
        [
            np.log(np.asarray(atm.density(h), dtype=float)),
            np.asarray(atm.speed_of_sound(h), dtype=float),
            np.asarray(table.sigma_w(h, probability), dtype=float),
            eng.thrust_scale * np.asarray(eng.thrust_altitude(hk), dtype=float),
            eng.isp_scale * np.asarray(eng.isp_altitude(hk), dtype=float),
        ]
    )
    m_grid = np.arange(0.0, mach_final + 1.0, 0.001)
    mach_table = np.stack(
        [np.asarray(eng.thrust_mach(m_grid), dtype=float), np.asarray(eng.isp_mach(m_grid), dtype=float)]
    )
    if feedforward == "reference":
        # resampled on a uniform Mach grid (direct indexing in the kernel)
        M_hist = np.asarray(ascent.history["mach"], float)
        ff_mach = np.linspace(M_hist[0], M_hist[-1], int((M_hist[-1] - M_hist[0]) / 0.002) + 2)
        ff_alpha = np.interp(ff_mach, M_hist, np.asarray(ascent.history["alpha_deg"], float) * DEG)
    else:
        ff_mach, ff_alpha = np.array([init.mach]), np.array([init.alpha_deg * DEG])
    env = vehicle.environment
    model = SimulationModel(
        Q0=Q0,
        S=float(vehicle.geometry.reference_area_m2),
        g=float(env.gravity_mps2),
        R=float(env.planet_radius_m),
        ramp_s=float(vehicle.ascent.thrust_ramp_s),
        **{f"polar_{k}": v for k, v in polar_table(vehicle.polar)._asdict().items()},
        design_mach=np.ascontiguousarray(plant.mach, dtype=float),
        q_mach=np.asarray(vehicle.q_controller.mach, float),
        ff_m0=float(ff_mach[0]),
        ff_dm=float(ff_mach[1] - ff_mach[0]) if ff_mach.size > 1 else 1.0,
        ff_alpha=ff_alpha,
        atm_h0=0.0,
        atm_dh=25.0,
        atm=atm_table,
        mach_m0=0.0,
        mach_dm=0.001,
        mach_table=mach_table,
        pm_at_alpha_c=1.0 if point_mass == "reference" else 0.0,
    )
    eig = np.linalg.eigvals(plant.closed_loop())
    fastest = float(np.abs(eig).max())
    if dt * fastest > RK4_STABLE_RADIUS:
        raise SpaceplaneError(
            f"time step dt = {dt:g} s is beyond the RK4 stability limit "
            f"{RK4_STABLE_RADIUS:g}/|lambda| = {RK4_STABLE_RADIUS / fastest:.3g} s of the augmented "
            f"vehicle's fastest mode (|lambda| = {fastest:.3g} 1/s)"
        )
    return Setup(
        vehicle=vehicle,
        plant=plant,
        initial=init,
        q_mach=model.q_mach,
        q_gain=np.asarray(vehicle.q_controller["K_deg_per_kPa"], float),
        ff_mach=ff_mach,
        ff_alpha=ff_alpha,
        feedforward=feedforward,
        point_mass=point_mass,
        model=model,
        dynamic_pressure_Pa=Q0,
        ascent=ascent,
        turbulence=turbulence,
        severity=severity,
        probability=probability,
        cell_m=table.dryden_scale_m,
        distance_m=1.5 * float(ascent.final.downrange_m) + 1e5,
        dt=float(dt),
        record_every=max(1, int(round(record_dt / dt))),
        t_max=3.0 * float(ascent.final.time_s),
        mach_final=mach_final,
        closed_loop_stable=bool(np.all(eig.real < 0)),
    )


def gust_arrays(setup: Setup, rngs) -> tuple[np.ndarray, np.ndarray, float]:
    """Per-run gust data from one Generator per run: frozen-gust normals or a unit spectral field.

    Parameters
    ----------
    setup : Setup
        From :func:`prepare`.
    rngs : sequence of numpy.random.Generator
        One per run.

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare(load_vehicle())                       # the paper's frozen gust
    >>> normals, field, dx = gust_arrays(setup, [np.random.default_rng(0), np.random.default_rng(1)])
    >>> normals.shape[0], field.shape[0], dx                  # one row per run
    (2, 2, 1.0)
    """
    R = len(rngs)
    if setup.turbulence == "paper":
        n = int(setup.distance_m / setup.cell_m) + 2
        z = np.stack([rng.standard_normal(n) for rng in rngs])
        return z, np.zeros((R, 1)), 1.0
    if setup.turbulence in ("dryden", "von-karman"):
        fields = [
            SpectralGustField(rng, setup.turbulence, setup.probability, length_m=setup.distance_m) for rng in rngs
        ]
        return np.zeros((R, 1)), np.stack([f.field for f in fields]), fields[0].dx_m
    return np.zeros((R, 1)), np.zeros((R, 1)), 1.0


def run_batch(setup: Setup, rngs, **factors):
    """Integrate one batch (one Generator per run); optional per-run dispersion factors.

    Returns (summary (R, k), history (R, n, m) or None, n_recorded (R,)).

    Parameters
    ----------
    setup, rngs : Setup, sequence of numpy.random.Generator
        As :func:`batch_inputs`.
    factors : keyword arguments
        The per-run dispersion factors and ``record`` of :func:`batch_inputs`.

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> setup = prepare(v)
    >>> summary, history, n = run_batch(setup, [np.random.default_rng(3)], record=False)
    >>> summary.shape, history, round(float(summary[0, 1]), 6)   # final Mach 12, no history asked for
    ((1, 7), None, 12.0)
    """
    runs, stepping = batch_inputs(setup, rngs, **factors)
    summary, hist, n_rec = simulate_batch(setup.model, runs, stepping)
    return summary, (hist if factors.get("record", True) else None), n_rec


def batch_inputs(
    setup: Setup,
    rngs,
    *,
    A_scale=None,
    mass_scale=None,
    thrust_scale=None,
    drag_scale=None,
    gain_scale=None,
    q_gain_scale=None,
    record=True,
    A_entry_scale=None,
    b_scale=None,
):
    """The kernel's per-run arrays and stepping of one batch (one Generator per run).

    ``A_scale`` (R,) multiplies A, b and c of eq (35); ``A_entry_scale`` (R, 4, 4) multiplies A
    entry by entry and ``b_scale`` (R, 4) the elevator column (states alpha, q, u, theta), at every
    design point; the other factors are (R,).

    Returns (BatchRuns, Stepping) of ``spaceplane.simulation._kernel``.

    Parameters
    ----------
    setup : Setup
        From :func:`prepare`.
    rngs : sequence of numpy.random.Generator
        One per run (its gusts).
    A_scale : array_like, optional
        Per-run factor on A, b and c (derivative dispersion).
    mass_scale, thrust_scale, drag_scale : array_like, optional
        Per-run factors on the initial mass, the maximum thrust and the drag.
    gain_scale, q_gain_scale : array_like, optional
        Per-run factors on (K1, K2) and on the Q controller's K(M).
    A_entry_scale : ndarray (R, 4, 4), optional
        Per-run factors on single entries of A.
    b_scale : ndarray (R, 4), optional
        Per-run factors on single entries of b.
    record : bool
        Record time histories.

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.vehicles import load_vehicle
    >>> setup = prepare(load_vehicle())
    >>> rngs = [np.random.default_rng(0), np.random.default_rng(1)]
    >>> runs, stepping = batch_inputs(setup, rngs, mass_scale=[1.0, 1.1], A_scale=[1.0, 2.0])
    >>> bool(np.isclose(runs.y0[1, 2] / runs.y0[0, 2], 1.1)), bool(np.isclose(runs.initial_thrust[1] / runs.initial_thrust[0], 1.1))
    (True, True)
    >>> bool(np.array_equal(runs.A[1], 2 * runs.A[0])), bool(np.array_equal(runs.K[0], setup.plant.K))   # eq (35) scaled
    (True, True)
    >>> stepping.n_record == int(setup.t_max / setup.dt / setup.record_every) + 2, batch_inputs(setup, rngs, record=False)[1].n_record
    (True, 1)
    """
    R = len(rngs)
    ones = np.ones(R)
    p = setup.plant
    A = np.broadcast_to(p.A, (R,) + p.A.shape).copy()
    b = np.broadcast_to(p.b, (R,) + p.b.shape).copy()
    c = np.broadcast_to(p.c, (R,) + p.c.shape).copy()
    K = np.broadcast_to(p.K, (R,) + p.K.shape).copy()
    if A_scale is not None:
        A *= np.asarray(A_scale)[:, None, None, None]
        b *= np.asarray(A_scale)[:, None, None]
        c *= np.asarray(A_scale)[:, None, None]
    if A_entry_scale is not None:
        A *= np.asarray(A_entry_scale, float)[:, None, :, :]
    if b_scale is not None:
        b *= np.asarray(b_scale, float)[:, None, :]
    if gain_scale is not None:
        K *= np.asarray(gain_scale)[:, None, None]
    q_gain = np.broadcast_to(setup.q_gain, (R, setup.q_gain.size)).copy()
    if q_gain_scale is not None:
        q_gain *= np.asarray(q_gain_scale)[:, None]
    init = setup.initial
    ms = ones if mass_scale is None else np.asarray(mass_scale, float)
    y0 = np.zeros((R, N_STATE))
    y0[:, 0] = init.V_mps
    y0[:, 1] = init.gamma_deg * DEG
    y0[:, 2] = init.mass_kg * ms
    y0[:, 3] = init.h_m
    gz, field, fdx = gust_arrays(setup, rngs)
    runs = BatchRuns(
        y0=y0,
        initial_thrust=init.thrust_N * ms,  # T_I holds the dispersed mass's initial condition (to first order)
        drag_scale=ones if drag_scale is None else np.asarray(drag_scale, float),
        thrust_scale=ones if thrust_scale is None else np.asarray(thrust_scale, float),
        A=A,
        b=b,
        c=c,
        K=K,
        q_gain=q_gain,
        gust_z=gz,
        gust_field=field,
    )
    n_record = int(setup.t_max / setup.dt / setup.record_every) + 2 if record else 1
    stepping = Stepping(
        dt=setup.dt,
        t_max=setup.t_max,
        mach_final=setup.mach_final,
        record_every=setup.record_every if record else 10**12,
        n_record=n_record,
        gust_mode=GUST_MODES[setup.turbulence],
        cell_m=float(setup.cell_m),
        field_dx=float(fdx),
    )
    return runs, stepping


def simulate_ascent(
    vehicle,
    *,
    seed: int | None = None,
    turbulence=None,
    severity=None,
    plant=None,
    dt=None,
    record_dt=None,
    reference="auto",
    feedforward=None,
    point_mass=None,
    setup: Setup | None = None,
    run: int | None = None,
) -> SimulationResult:
    """Simulate the augmented ascent in clear-air turbulence (§6, Fig. 14).

    Parameters
    ----------
    vehicle : Vehicle
    seed : int, optional
        Seed of the ``numpy.random.Generator`` of the gusts (same seed, same result); with ``run``,
        the seed the run's seed is derived from.
    turbulence : {"paper", "dryden", "von-karman", "none"}
        The paper's frozen gust (eq 34) or a continuous MIL-F-8785C model.
    severity : {"light", "moderate", "severe"} or float
        Probability of exceedance of the intensity (MIL-F-8785C Fig. 7).
    plant : LongitudinalPlant, optional
        Default: the vehicle's linear models with the step-1 gains (§5.1).
    dt, record_dt : float
        Integration step and recording interval [s].
    reference : FlightConditions or {"auto", "table", "trajectory"}
        Reference points and their flown ascent (see :func:`prepare`).
    feedforward : {"reference", "initial"}
        The angle-of-attack offset of the Q controller: ``"initial"`` is eq (33) as printed, the
        angle of attack at Mach 1.33, so the proportional loop leaves a Q offset of
        (alpha_ref - alpha_I) / K (2.6 % for the NAL Spaceplane, not the paper's "about 1 %");
        ``"reference"`` adds the reference ascent's angle of attack at the current Mach number, so
        that without turbulence the simulation flies the reference trajectory.
    point_mass : {"reference", "perturbed"}
        The angle of attack of the point mass of eqs (38)-(39). ``"reference"`` (the default) flies
        the point mass at alpha_c, the reference of the small-perturbation split, and the
        perturbations enter through eqs (43)-(44) only: each gust is counted once, as in the 6-DOF
        model, whose Q deviation it matches (the elevator is the same either way: it comes from eq
        35 alone). ``"perturbed"`` is §6 as printed:
        the thrust at alpha = alpha_c + d_alpha (eq 41) and the airloads at alpha* = alpha +
        d_alpha_turb (eq 42), while eq (43) adds d_theta - d_alpha and eq (44) d_u, which eq (35)
        drives with the same perturbation lift and drag, so the gusts act twice on nu and V
        (about twice the Q deviation).
    setup : Setup, optional
        A prepared setup (from :func:`prepare`), to reuse across runs.
    run : int, optional
        Fly run ``run`` of ``seed``: the gusts of ``default_rng(run_seed(seed, run))``
        (:func:`spaceplane.simulation.seeds.run_seed`), the same run as a campaign's or the report's.

    Options left at None take :data:`spaceplane.config.defaults` (``"seed"``, ``"simulation.*"``).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> run = simulate_ascent(v, seed=3, setup=prepare(v))     # Fig. 14
    >>> s = run.summary()
    >>> s["final_mach"], round(s["max_abs_elevator_deg"], 2), round(s["max_abs_q_deviation_percent"], 3)
    (12.0, 1.66, 0.133)
    """
    seed = config.get("seed", seed)
    if run is not None:
        seed = int(run_seed(int(seed), run)[0])
    setup = setup or prepare(
        vehicle,
        plant=plant,
        turbulence=turbulence,
        severity=severity,
        dt=dt,
        record_dt=record_dt,
        reference=reference,
        feedforward=feedforward,
        point_mass=point_mass,
    )
    rng = np.random.default_rng(seed)
    summary, hist, n_rec = run_batch(setup, [rng])
    return _result(setup, summary[0], hist[0, : n_rec[0]], seed)


def _result(setup: Setup, s, rows, seed) -> SimulationResult:
    history = {name: rows[:, i].copy() for i, name in enumerate(REC_NAMES)}
    completed = bool(s[6])
    return SimulationResult(
        history=history,
        final_time_s=float(s[0]),
        final_mach=float(s[1]),
        max_abs_elevator_deg=float(s[2]),
        max_abs_q_deviation_percent=float(s[3]),
        max_abs_alpha_turb_deg=float(s[4]),
        max_abs_d_alpha_deg=float(s[5]),
        stable=completed and setup.closed_loop_stable,
        seed=seed,
        options={
            "turbulence": setup.turbulence,
            "severity": setup.severity,
            "feedforward": setup.feedforward,
            "point_mass": setup.point_mass,
            "q0_kPa": setup.dynamic_pressure_Pa / 1e3,
            "probability": setup.probability,
            "dt_s": setup.dt,
            "design_mach": setup.plant.mach.tolist(),
        },
    )
