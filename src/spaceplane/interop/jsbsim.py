"""Fly an exported vehicle in JSBSim, and linearise it there.

Needs the optional extra ``spaceplane[jsbsim]`` (``pip install jsbsim``, 1.3.3 or later); without
it every function raises one :class:`~spaceplane.errors.SpaceplaneError` saying so.

* :func:`load` writes nothing: it loads a folder written by
  :func:`spaceplane.interop.jsbsim_export.write_export` into ``jsbsim.FGFDMExec`` with JSBSim's log
  collected (:attr:`Flight.log`, level and text of each record), so that a caller can check that it
  loaded without a warning.
* :func:`start` sets the reference point of the export (the linear model's x0: h0, V0, alpha0,
  gamma0, wings level, no rates), the reference thrust (throttle 0.5), the surfaces at trim, and
  Adams-Bashforth 4 integrators for the rotational and translational rates and positions at the
  step :func:`load` set (1 ms; JSBSim's default 1/120 s costs 2 % in alpha
  over 20 s; at 1 ms with AB4 an independent RK4 model and JSBSim agree to 0.03 %).
* :func:`fly` steps it with pilot inputs (a function of time) and returns the time histories as a
  dict of NumPy arrays (:data:`HISTORY_KEYS`, SI with angles in degrees), the structure the 6-DOF
  simulation's results use, for a direct comparison.
* :func:`linearise` runs ``jsbsim.FGLinearization`` at the current state and returns its 12-state
  model and, converted into the paper's states (eq 20: alpha, beta, u, p, q, r, theta, Phi; SI),
  a :class:`~spaceplane.dynamics.linearize.LinearModel` whose modes classify as ``spaceplane modes``
  does, and the same with the altitude h as a ninth state (``modes --states full``). JSBSim's
  (Vt, Alpha, Theta, Q, Beta, Phi, P, R, Alt) rows and columns are kept, latitude, longitude and
  heading held. The conversion is exact also away from an equilibrium (the reference points of
  an ascent accelerate): ``u = V cos(alpha) cos(beta)`` is nonlinear, so besides its Jacobian the
  Hessian contracted with the drift enters (:func:`in_our_states`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from spaceplane.dynamics.eom import INPUT_NAMES, INPUT_UNITS, STATE_NAMES, STATE_UNITS
from spaceplane.dynamics.linearize import LinearModel
from spaceplane.dynamics.sixdof import FULL_STATES, FULL_UNITS
from spaceplane.errors import SpaceplaneError
from spaceplane.interop.jsbsim_export import FT, INPUT_RAD, LBF, THRUST_INPUT

if TYPE_CHECKING:
    from jsbsim import FGFDMExec

    from spaceplane.interop.jsbsim_export import JSBSimExport

__all__ = [
    "HISTORY_KEYS",
    "ADAMS_BASHFORTH_4",
    "JSBSIM_STATES",
    "available",
    "Flight",
    "load",
    "start",
    "fly",
    "doublet",
    "trim",
    "JSBSimLinearisation",
    "in_our_states",
    "linearise",
]

try:  # optional extra spaceplane[jsbsim]
    import jsbsim as _jsbsim
except ImportError:  # pragma: no cover - exercised only without the extra
    _jsbsim = None  # type: ignore[assignment]

#: Keys of :func:`fly`'s time histories (SI, angles in degrees, rates in deg/s).
HISTORY_KEYS = (
    "time_s",
    "alpha_deg",
    "beta_deg",
    "p_degps",
    "q_degps",
    "r_degps",
    "theta_deg",
    "phi_deg",
    "psi_deg",
    "V_mps",
    "h_m",
    "mach",
    "dynamic_pressure_Pa",
    "elevator_deg",
    "aileron_deg",
    "rudder_deg",
    "thrust_N",
)
_PROPS = {
    "alpha_deg": ("aero/alpha-deg", 1.0),
    "beta_deg": ("aero/beta-deg", 1.0),
    "p_degps": ("velocities/p-rad_sec", 180.0 / math.pi),
    "q_degps": ("velocities/q-rad_sec", 180.0 / math.pi),
    "r_degps": ("velocities/r-rad_sec", 180.0 / math.pi),
    "theta_deg": ("attitude/theta-deg", 1.0),
    "phi_deg": ("attitude/phi-deg", 1.0),
    "psi_deg": ("attitude/psi-deg", 1.0),
    "V_mps": ("velocities/vt-fps", FT),
    "h_m": ("position/h-sl-meters", 1.0),
    "mach": ("velocities/mach", 1.0),
    "dynamic_pressure_Pa": ("aero/qbar-psf", LBF / FT**2),
    "elevator_deg": ("fcs/elevator-pos-rad", 180.0 / math.pi),
    "aileron_deg": ("fcs/left-aileron-pos-rad", 180.0 / math.pi),
    "rudder_deg": ("fcs/rudder-pos-rad", 180.0 / math.pi),
    "thrust_N": ("fcs/spaceplane/thrust-N", 1.0),
}
#: JSBSim integrator codes (FGPropagate): 5 = Adams-Bashforth 4.
ADAMS_BASHFORTH_4 = 5
_INTEGRATORS = (
    "simulation/integrator/rate/rotational",
    "simulation/integrator/rate/translational",
    "simulation/integrator/position/rotational",
    "simulation/integrator/position/translational",
)
#: Our states (eq 20, and h of ``modes --states full``) and JSBSim's (FGLinearization) they come from.
JSBSIM_STATES = {
    "alpha": "Alpha",
    "beta": "Beta",
    "u": "Vt",
    "p": "P",
    "q": "Q",
    "r": "R",
    "theta": "Theta",
    "phi": "Phi",
    "h": "Alt",
}


def available() -> bool:
    """Whether the ``jsbsim`` module (the ``spaceplane[jsbsim]`` extra) is installed.

    Examples
    --------
    >>> import importlib.util
    >>> available() == (importlib.util.find_spec("jsbsim") is not None)   # the optional extra
    True
    """
    return _jsbsim is not None


def _require():
    if _jsbsim is None:
        raise SpaceplaneError("JSBSim is not installed: pip install 'spaceplane[jsbsim]' (jsbsim >= 1.3.3)")
    return _jsbsim


def _collecting_logger():
    js = _require()

    class _Collect(js.FGLogger):
        def __init__(self):
            super().__init__()
            self.records = []
            self._current = None

        def set_level(self, level):
            self._current = [int(level), ""]

        def message(self, message):
            if self._current is not None:
                self._current[1] += message

        def file_location(self, filename, line):
            if self._current is not None:
                self._current[1] += f"[{filename}:{line}] "

        def format(self, fmt):
            pass

        def flush(self):
            if self._current is not None:
                self.records.append((self._current[0], self._current[1]))
                self._current = None

    return _Collect()


@dataclass
class Flight:
    """A loaded JSBSim model of an export.

    Attributes
    ----------
    fdm : jsbsim.FGFDMExec
    export : JSBSimExport
    log : list of (int, str)
        JSBSim's log records (level: 3 warning, 4 error, 5 fatal) while loading and starting.

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> import tempfile
    >>> from spaceplane.interop.jsbsim_export import build_export, write_export
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex, root = build_export(load_vehicle(), 4.0), tempfile.mkdtemp()
    >>> _ = write_export(ex, root)
    >>> flight = load(ex, root)
    >>> flight.export is ex, flight.warnings()                  # JSBSim loaded the files without a warning
    (True, [])
    """

    fdm: FGFDMExec
    export: JSBSimExport
    log: list = field(default_factory=list)

    def warnings(self) -> list[str]:
        """The non-empty log records of warning level or worse (JSBSim opens some WARN records empty)."""
        js = _require()
        bad = {int(js.LogLevel.WARN), int(js.LogLevel.ERROR), int(js.LogLevel.FATAL)}
        return [text.strip() for level, text in self.log if level in bad and text.strip()]


def load(export, root_dir, dt_s: float = 0.001) -> Flight:
    """Load the aircraft written by :func:`~spaceplane.interop.jsbsim_export.write_export` into JSBSim.

    Parameters
    ----------
    export : JSBSimExport
        What was written (names the aircraft; its reference point is used by :func:`start`).
    root_dir : path-like
        The folder it was written to (JSBSim's root directory).
    dt_s : float
        Integration step [s], set before the model is loaded: JSBSim's flight-control components
        (the actuators' lag and rate limit) keep the step they were built with, so a later
        ``set_dt`` would leave them at the default 1/120 s (an actuator 8 times too fast).

    Returns
    -------
    Flight

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> import tempfile
    >>> from spaceplane.errors import SpaceplaneError
    >>> from spaceplane.interop.jsbsim_export import build_export, write_export
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex, root = build_export(load_vehicle(), 4.0), tempfile.mkdtemp()
    >>> try:
    ...     load(ex, root)                                      # nothing written there yet
    ... except SpaceplaneError as exc:
    ...     str(exc).endswith("no aircraft/nal-spaceplane/nal-spaceplane.xml (write the export first)")
    True
    >>> _ = write_export(ex, root)
    >>> flight = load(ex, root, dt_s=0.002)
    >>> flight.fdm.get_delta_t(), flight.warnings()             # the step set before the model was built
    (0.002, [])
    """
    js = _require()
    root = Path(root_dir)
    if not (root / "aircraft" / export.aircraft_id / f"{export.aircraft_id}.xml").is_file():
        raise SpaceplaneError(
            f"{root}: no aircraft/{export.aircraft_id}/{export.aircraft_id}.xml (write the export first)"
        )
    logger = _collecting_logger()
    js.set_logger(logger)
    fdm = js.FGFDMExec(str(root), None)
    fdm.set_debug_level(1)
    fdm.set_dt(dt_s)
    if not fdm.load_model(export.aircraft_id):
        raise SpaceplaneError(
            f"JSBSim could not load {export.aircraft_id}: " + "; ".join(t.strip() for _, t in logger.records[-3:])
        )
    flight = Flight(fdm=fdm, export=export, log=logger.records)
    flight._logger = logger  # type: ignore[attr-defined]  # kept alive with the flight (not a field)
    return flight


def start(flight: Flight, dt_s: float | None = None, initial: dict | None = None) -> Flight:
    """Put the model at the export's reference point, reference thrust, surfaces at trim, AB4 at ``dt_s``.

    Parameters
    ----------
    flight : Flight
    dt_s : float, optional
        Integration step [s]; it must be the one :func:`load` built the flight-control components
        with (default: that one).
    initial : dict, optional
        JSBSim initial-condition properties (``ic/...``, its units) set in this order instead of the
        export's :meth:`~spaceplane.interop.jsbsim_export.JSBSimExport.initial_conditions` (JSBSim
        applies each to the state the ones before it left: position before attitude, attitude
        before the body velocities).

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> import math, tempfile
    >>> from spaceplane.interop.jsbsim_export import FT, build_export, write_export
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex, root = build_export(load_vehicle(), 4.0), tempfile.mkdtemp()
    >>> _ = write_export(ex, root)
    >>> fdm = start(load(ex, root)).fdm
    >>> fc = ex.reference                                       # Table A.1 at Mach 4: 1310 m/s, alpha 2.85 deg, 17840 m
    >>> bool(math.isclose(fdm["velocities/vt-fps"] * FT, fc.V_mps, rel_tol=1e-12)), round(fdm["aero/alpha-deg"], 9)
    (True, 2.85)
    >>> round(fdm["position/h-sl-meters"], 6), fdm["simulation/integrator/rate/rotational"] == ADAMS_BASHFORTH_4
    (17840.0, True)
    """
    fdm = flight.fdm
    if dt_s is not None and not math.isclose(dt_s, fdm.get_delta_t(), rel_tol=1e-12):
        raise SpaceplaneError(
            f"dt_s = {dt_s:g} s differs from the {fdm.get_delta_t():g} s the flight was loaded "
            "with (JSBSim's actuators keep their load-time step): pass dt_s to load()"
        )
    for name, value in (flight.export.initial_conditions() if initial is None else initial).items():
        fdm[name] = value
    for name in _INTEGRATORS:
        fdm[name] = ADAMS_BASHFORTH_4
    fdm["fcs/throttle-cmd-norm[0]"] = 0.5
    for prop in INPUT_RAD.values():
        fdm[prop] = 0.0
    fdm[THRUST_INPUT] = 0.0
    if not fdm.run_ic():
        raise SpaceplaneError("JSBSim could not initialise the reference point")
    # Actuators start at their command (JSBSim re-initialises them in trim mode), the atmosphere
    # overrides at the initial altitude; integration is suspended, so the state does not move.
    fdm.suspend_integration()
    fdm.set_trim_status(True)
    fdm.run()
    fdm.set_trim_status(False)
    fdm.resume_integration()
    # FGFCS runs before FGAuxiliary, so in run_ic's own frame the augmentation saw the alpha of
    # before the initial condition (an elevator of -K1 alpha0), and run_ic started the integrators'
    # derivative history from that frame: a 0.04 deg/s pitch-rate kick at the first step, closed
    # loop. A second run_ic, with the actuators now at their command, starts it from the right one.
    if not fdm.run_ic():
        raise SpaceplaneError("JSBSim could not initialise the reference point")
    return flight


def _record(fdm, props=_PROPS) -> list[float]:
    return [fdm.get_sim_time()] + [fdm[p] * k for p, k in props.values()]


def fly(flight: Flight, duration_s: float, controls=None, record_every: int = 1, extra=None) -> dict:
    """Step the model for ``duration_s`` and return its time histories.

    Parameters
    ----------
    flight : Flight
        Started (:func:`start`).
    duration_s : float
        Flight time [s].
    controls : callable, optional
        ``controls(t_s) -> mapping`` with any of ``"elevator"``, ``"aileron"``, ``"rudder"`` [rad]
        (pilot inputs added to the augmentation, before the actuators) and ``"thrust"`` [N] (added
        to the reference thrust); applied before each step.
    record_every : int
        Record one step in this many (the first and last states are always kept).
    extra : dict, optional
        More histories, ``key -> (JSBSim property, factor)``; a key of :data:`HISTORY_KEYS` reads
        its history from that property instead (e.g. ``"p_degps": ("velocities/pi-rad_sec",
        180 / pi)``, the roll rate relative to inertial space instead of the Earth).

    Returns
    -------
    dict
        :data:`HISTORY_KEYS` (and the keys of ``extra``) -> ndarray.

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> import tempfile
    >>> from spaceplane.interop.jsbsim_export import build_export, write_export
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex, root = build_export(load_vehicle(), 4.0), tempfile.mkdtemp()
    >>> _ = write_export(ex, root)
    >>> h = fly(start(load(ex, root)), 0.5, record_every=10)    # 500 steps of 1 ms, every tenth kept
    >>> tuple(h) == HISTORY_KEYS, len(h["time_s"]), round(float(h["time_s"][-1]), 9)
    (True, 51, 0.5)
    >>> float(h["thrust_N"][-1]) == ex.reference.thrust_N, float(h["beta_deg"].max())   # reference thrust; no sideslip
    (True, 0.0)
    """
    fdm = flight.fdm
    dt = fdm.get_delta_t()
    n = int(round(duration_s / dt))
    props = dict(_PROPS, **(extra or {}))
    keys_out = ("time_s",) + tuple(props)
    rows = [_record(fdm, props)]
    keys = {
        "elevator": INPUT_RAD["elevator"],
        "aileron": INPUT_RAD["aileron"],
        "rudder": INPUT_RAD["rudder"],
        "thrust": THRUST_INPUT,
    }
    t0 = fdm.get_sim_time()
    for k in range(1, n + 1):
        if controls is not None:
            for name, value in controls(fdm.get_sim_time() - t0).items():
                fdm[keys[name]] = float(value)
        if not fdm.run():
            raise SpaceplaneError(f"JSBSim stopped at t = {fdm.get_sim_time() - t0:.3f} s")
        if k % record_every == 0 or k == n:
            rows.append(_record(fdm, props))
    data = np.array(rows)
    data[:, 0] -= t0
    return {key: data[:, i] for i, key in enumerate(keys_out)}


def doublet(amplitude_rad: float, start_s: float = 1.0, width_s: float = 1.0):
    """A doublet: +amplitude for ``width_s`` from ``start_s``, then -amplitude for ``width_s``.

    Parameters
    ----------
    amplitude_rad : float
    start_s, width_s : float
        Start and half-length [s].

    Returns
    -------
    callable
        ``t -> value``.

    Examples
    --------
    >>> d = doublet(0.01, start_s=1.0, width_s=0.5)
    >>> [d(t) for t in (0.9, 1.0, 1.49, 1.5, 1.99, 2.0)]        # + then - the amplitude, half a second each
    [0.0, 0.01, 0.01, -0.01, -0.01, 0.0]
    """

    def value(t):
        if start_s <= t < start_s + width_s:
            return amplitude_rad
        if start_s + width_s <= t < start_s + 2 * width_s:
            return -amplitude_rad
        return 0.0

    return value


def trim(flight: Flight) -> dict:
    """JSBSim's full trim (``simulation/do_simple_trim = 1``) from the current state.

    Returns the trimmed state in SI and degrees: ``alpha_deg``, ``theta_deg``, ``elevator_deg``,
    ``aileron_deg``, ``rudder_deg``, ``thrust_N``, ``V_mps``, ``h_m``.

    Parameters
    ----------
    flight : Flight

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> import math, tempfile
    >>> from spaceplane.interop.jsbsim_export import FT, build_export, write_export
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex, root = build_export(load_vehicle(), 4.0), tempfile.mkdtemp()
    >>> _ = write_export(ex, root)
    >>> flight = start(load(ex, root))
    >>> accel = linearise(flight).drift["Vt"] * FT              # the reference point accelerates: dV/dt [m/s^2]
    >>> t = trim(flight)                                        # steady flight at the same V, h and flight-path angle
    >>> round(t["V_mps"], 6), round(t["h_m"], 3), round(t["theta_deg"] - t["alpha_deg"], 9)
    (1310.0, 17840.0, 3.1)
    >>> fc = ex.reference                                       # less thrust by about m dV/dt: to 2 %
    >>> bool(abs((fc.thrust_N - t["thrust_N"]) / (fc.mass_kg * accel) - 1) < 0.02)
    True
    """
    js = _require()
    fdm = flight.fdm
    try:
        fdm["simulation/do_simple_trim"] = 1
    except js.TrimFailureError as exc:
        raise SpaceplaneError(f"JSBSim's trim failed: {exc}") from None
    rec = dict(zip(HISTORY_KEYS, _record(fdm)))
    return {
        k: rec[k]
        for k in ("alpha_deg", "theta_deg", "elevator_deg", "aileron_deg", "rudder_deg", "thrust_N", "V_mps", "h_m")
    }


@dataclass(frozen=True)
class JSBSimLinearisation:
    """FGLinearization's model and its conversion to the paper's states.

    Attributes
    ----------
    A, B : ndarray
        JSBSim's 12-state model (its units: ft/s, ft, rad; inputs normalised commands).
    state_names, state_units, input_names : tuple of str
    x0 : ndarray
        The state it linearised about.
    paper : LinearModel
        The model in the paper's states and inputs (eq 20-21, SI), altitude and position held.
    full : LinearModel
        The same with the altitude h [m] as a ninth state (the states of ``spaceplane modes
        --states full``); latitude, longitude and heading held.
    drift : dict
        JSBSim's dVt/dt [ft/s^2], d(alpha)/dt and d(beta)/dt [rad/s] at x0, which the conversion
        to u = V cos(alpha) cos(beta) needs away from an equilibrium.

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> import tempfile
    >>> import numpy as np
    >>> from spaceplane.interop.jsbsim_export import build_export, write_export
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex, root = build_export(load_vehicle(), 4.0), tempfile.mkdtemp()
    >>> _ = write_export(ex, root)
    >>> lin = linearise(start(load(ex, root)))
    >>> lin.A.shape, lin.state_names[:4], lin.paper.state_names == STATE_NAMES   # JSBSim's 12 states, ours 8
    ((12, 12), ('Vt', 'Alpha', 'Theta', 'Q'), True)
    >>> bool(np.allclose(np.sort_complex(lin.eigenvalues()), np.sort_complex(np.linalg.eigvals(lin.A))))
    True
    """

    A: np.ndarray
    B: np.ndarray
    state_names: tuple
    state_units: tuple
    input_names: tuple
    x0: np.ndarray
    paper: LinearModel
    full: LinearModel
    drift: dict

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of the full 12-state JSBSim model [1/s]."""
        return np.linalg.eigvals(self.A)


def _drift(fdm) -> dict:
    """dVt/dt, d(alpha)/dt, d(beta)/dt at the current state: the derivatives FGLinearization
    differentiates (FGStateSpace's ``getDeriv``: u . du/dt / Vt, FGAuxiliary's alpha-dot, beta-dot)."""
    uvw = np.array([fdm["velocities/u-fps"], fdm["velocities/v-fps"], fdm["velocities/w-fps"]])
    uvw_dot = np.array(
        [fdm["accelerations/udot-ft_sec2"], fdm["accelerations/vdot-ft_sec2"], fdm["accelerations/wdot-ft_sec2"]]
    )
    return {
        "Vt": float(uvw @ uvw_dot / np.linalg.norm(uvw)),
        "Alpha": float(fdm["aero/alphadot-rad_sec"]),
        "Beta": float(fdm["aero/betadot-rad_sec"]),
    }


def in_our_states(A, B, state_names, input_names, x0, drift, ours, export):
    """JSBSim's (A, B) in our states ``ours`` (:data:`~spaceplane.dynamics.eom.STATE_NAMES`, with ``"h"`` for
    the full ones).

    Parameters
    ----------
    A, B : ndarray
        JSBSim's 12-state model in FGLinearization's units (:attr:`JSBSimLinearisation.A`, ``.B``,
        or an edited copy).
    state_names, input_names : sequence of str
        JSBSim's state and input names, in the order of ``A`` and ``B``.
    x0 : ndarray
        The state linearised about.
    drift : dict
        :attr:`JSBSimLinearisation.drift`.
    ours : sequence of str
        Our states, a selection of :data:`JSBSIM_STATES`' keys.
    export : JSBSimExport
        For the inputs' scaling (position limits, reference thrust).

    Returns
    -------
    A, B : ndarray
        In SI and radians; inputs elevator, aileron, rudder [rad], thrust [N].

    Notes
    -----
    The states map one to one but for u = V cos(alpha) cos(beta) (V from ft/s) and h [m] from
    Alt [ft]: z = psi(x). The right-hand side in z is D psi(x) f(x), so its Jacobian is
    (D psi A + D^2 psi[f0]) D psi^-1, where the second term (the Hessian of u contracted with
    the drift f0 = (dVt/dt, d(alpha)/dt, d(beta)/dt)) is zero only at an equilibrium: at the NAL's
    Mach 4 point, which accelerates at 6.5 m/s^2 with d(alpha)/dt = 5.6e-4 rad/s, it is -1.06 m/s^2
    per rad in the u row's alpha column, 80 % of that entry.

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> import math, tempfile
    >>> import numpy as np
    >>> from spaceplane.interop.jsbsim_export import build_export, write_export
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex, root = build_export(load_vehicle(), 4.0), tempfile.mkdtemp()
    >>> _ = write_export(ex, root)
    >>> lin = linearise(start(load(ex, root)))
    >>> A, B = in_our_states(lin.A, lin.B, lin.state_names, lin.input_names, lin.x0, lin.drift, STATE_NAMES, ex)
    >>> bool(np.array_equal(A, lin.paper.A))                    # what linearise converts
    True
    >>> q, de = lin.state_names.index("Q"), lin.input_names.index("DeCmd")   # a normalised command to radians
    >>> bool(math.isclose(B[STATE_NAMES.index("q"), 0], lin.B[q, de] / math.radians(ex.actuators["elevator"].position_limit_deg)))
    True
    """
    ours = tuple(ours)
    jsb = tuple(JSBSIM_STATES[s] for s in ours)
    idx = {n: i for i, n in enumerate(state_names)}
    sel = [idx[n] for n in jsb]
    uidx = {n: i for i, n in enumerate(input_names)}
    Aj = A[np.ix_(sel, sel)]
    Bj = B[np.ix_(sel, [uidx["DeCmd"], uidx["DaCmd"], uidx["DrCmd"], uidx["ThtlCmd"]])]
    V0, a0, b0 = x0[idx["Vt"]] * FT, x0[idx["Alpha"]], x0[idx["Beta"]]
    ca, sa, cb, sb = math.cos(a0), math.sin(a0), math.cos(b0), math.sin(b0)
    Vd, ad, bd = drift["Vt"] * FT, drift["Alpha"], drift["Beta"]
    n = len(ours)
    T = np.zeros((n, n))  # D psi, rows ours, columns jsb (same order)
    for k, name in enumerate(ours):
        T[k, k] = FT if name == "h" else 1.0
    u, col = ours.index("u"), {s: k for k, s in enumerate(ours)}
    T[u, col["u"]] = ca * cb * FT
    T[u, col["alpha"]] = -V0 * sa * cb
    T[u, col["beta"]] = -V0 * ca * sb
    H = np.zeros((n, n))  # D^2 u [f0]: d/dx_j (sum_k du/dx_k f0_k) at fixed f0
    H[u, col["u"]] = (-sa * cb * ad - ca * sb * bd) * FT
    H[u, col["alpha"]] = -sa * cb * Vd - V0 * ca * cb * ad + V0 * sa * sb * bd
    H[u, col["beta"]] = -ca * sb * Vd + V0 * sa * sb * ad - V0 * ca * cb * bd
    A_ours = (T @ Aj + H) @ np.linalg.inv(T)
    # Inputs: elevator, aileron, rudder [rad] = norm * position limit; thrust [N] = 2 T0 throttle.
    lim = {s: math.radians(export.actuators[s].position_limit_deg) for s in ("elevator", "aileron", "rudder")}
    B_ours = T @ np.column_stack(
        [
            Bj[:, 0] / lim["elevator"],
            Bj[:, 1] / lim["aileron"],
            Bj[:, 2] / lim["rudder"],
            Bj[:, 3] / (2.0 * export.reference.thrust_N),
        ]
    )
    return A_ours, B_ours


def linearise(flight: Flight) -> JSBSimLinearisation:
    """FGLinearization at the current state, also in the paper's states (with and without altitude).

    Parameters
    ----------
    flight : Flight
        Started (and trimmed, if wanted). The actuators are static in JSBSim's linearisation (it
        runs the model with integration suspended), so their lags are not in the model.

    Returns
    -------
    JSBSimLinearisation

    Notes
    -----
    Three properties of FGLinearization (JSBSim 1.3.3) that its model has and its flight has not
    (docs/jsbsim.md, measured at the NAL's Mach 4 point): alpha-dot is that of the model run
    before, so the 1/(1 - k) of eq (16)'s solved alpha-dot is missing from the alpha row, and
    the altitude column of the alpha row is missing altogether (its state-space ``run`` stops after
    one frame when only Alt moved); and theta-dot, Phi-dot are Euler-angle rates relative to the
    Earth, without the local horizon's turning at V/r.

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("jsbsim")      # the jsbsim extra
    >>> import tempfile
    >>> import numpy as np
    >>> from spaceplane.interop.jsbsim_export import build_export, write_export
    >>> from spaceplane.vehicles import load_vehicle
    >>> ex, root = build_export(load_vehicle(), 4.0), tempfile.mkdtemp()   # with the step-1 SAS
    >>> _ = write_export(ex, root)
    >>> roots = np.linalg.eigvals(linearise(start(load(ex, root))).paper.A)
    >>> goals = [-0.5 + 1.25j, -1.0, -0.01]                    # step 1's dutch roll, roll and spiral at Mach 4
    >>> [bool(np.min(np.abs(roots - g)) < 0.01 * abs(g)) for g in goals]   # JSBSim's closed loop has them, to 1 %
    [True, True, True]
    """
    js = _require()
    drift = _drift(flight.fdm)
    lin = js.FGLinearization(flight.fdm)
    A = np.array(lin.system_matrix, dtype=float)
    B = np.array(lin.input_matrix, dtype=float)
    names, inputs = tuple(lin.x_names), tuple(lin.u_names)
    x0 = np.array(lin.x0, dtype=float)
    ex = flight.export
    models = {}
    for kind, states, units in (("paper", STATE_NAMES, STATE_UNITS), ("full", FULL_STATES, FULL_UNITS)):
        A_ours, B_ours = in_our_states(A, B, names, inputs, x0, drift, states, ex)
        models[kind] = LinearModel(
            A=A_ours,
            B=B_ours,
            state_names=states,
            state_units=units,
            input_names=INPUT_NAMES,
            input_units=INPUT_UNITS,
            drift=np.zeros(len(states)),
            mach=float(flight.fdm["velocities/mach"]),
            name="full",
            config="jsbsim",
            condition=ex.reference.to_dict(),
        )
    return JSBSimLinearisation(
        A=A,
        B=B,
        state_names=names,
        state_units=tuple(lin.x_units),
        input_names=inputs,
        x0=x0,
        paper=models["paper"],
        full=models["full"],
        drift=drift,
    )
