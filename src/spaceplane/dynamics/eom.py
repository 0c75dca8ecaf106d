"""Nonlinear rigid-body equations of motion (paper §4.1, eqs 16-18).

The kernel :func:`state_derivative` is a pure, NumPy-vectorised function of arrays (real or complex,
so that the complex-step Jacobian of :mod:`spaceplane.dynamics.linearize` is exact). The friendly
layer on top builds its parameters from a :class:`~spaceplane.vehicles.Vehicle` and a
:class:`FlightCondition` (one reference point of the ascent).

State and controls (eqs 20-21)::

    x = (alpha, beta, u, p, q, r, theta, Phi)      rad, rad, m/s, rad/s, rad/s, rad/s, rad, rad
    delta = (d_elevator, d_aileron, d_rudder, dT)  rad, rad, rad, N  (perturbations)

``u`` is the velocity along the body x-axis (the printed "w-direction" of §4.1 is a misprint; the
equations are those of u), so the airspeed is ``V = u / (cos(alpha) cos(beta))``.

Conventions and the choices this module makes where the paper is silent or in error
-----------------------------------------------------------------------------------
* Forces and moments (eq 17) use the dynamic pressure of the *perturbed* airspeed,
  ``Q = rho V^2 / 2``, with the density of the reference altitude (the altitude is not a state).
* Rate derivatives are per non-dimensional rate with the *reference* speed V0 (Appendix 1):
  ``q c / 2V0``, ``p b / 2V0``, ``r b / 2V0``, ``alpha_dot c / 2V0``.
* Rolling and yawing moments are ``L = Q S b C_l`` and ``N = Q S b C_n`` (Appendix 1 defines C_l and
  C_n with the span b; eq 17 prints c, a misprint).
* Eq (18) prints beta-dot terms in C_Y, C_l, C_n; the tables give p-derivatives (C_Yp, C_lp, C_np),
  and those are used.
* The body-axis coefficients at the reference are the lift and drag of Table A.1 rotated by alpha0:
  ``C_X0 = CL0 sin(alpha0) - CD0 cos(alpha0)``, ``C_Z0 = -CL0 cos(alpha0) - CD0 sin(alpha0)``;
  the reference is trimmed in pitch, ``C_m0 = 0`` (the elevator trim of Table A.1 cancels the basic
  C_m,0), and ``C_Y0 = C_l0 = C_n0 = 0`` (symmetric flight).
* Gravity: ``gravity="paper"`` uses eq (17) as printed (``F_x = ... - m g sin(theta) cos(Phi)``,
  ``F_y = ... + m g sin(Phi)``); ``gravity="exact"`` the flat-earth components
  ``-m g sin(theta)``, ``m g cos(theta) sin(Phi)``. Both give the same linear model at a
  wings-level reference except the ``Phi`` column of the side force, which differs by cos(theta0).
* The alpha-dot terms (C_Z alpha-dot, C_m alpha-dot, and C_X alpha-dot if a file gives one) make
  eq (16) implicit. The alpha-dot equation is linear in alpha-dot, ``alpha_dot = a + k alpha_dot``,
  and is solved in closed form, ``alpha_dot = a / (1 - k)``; the other equations then follow
  explicitly.
* The inertia tensor may be full (``I_xz`` etc.); ``Omega_dot = I^-1 (M - Omega x I Omega)`` (eq 16),
  gyroscopic terms included.
* Speed derivatives (issue 9) are per ``dV/V0`` at constant alpha and beta (``V`` the airspeed):
  ``C_X += C_X,u (V/V0 - 1)`` and likewise for C_Y, C_Z, C_l, C_m, C_n. They are the *aerodynamic*
  coefficients' own variation (Mach, aeroelastic); the dynamic-pressure part (``2 C_X0`` ...) comes
  from ``Q = rho V^2 / 2`` and the thrust part from the thrust model ``T = T0 + dT/dV (V - V0) + dT``
  (constant thrust by default). A derivative table in Etkin & Reid's convention, whose ``C_X,u``
  includes ``C_T,u`` (``-2 C_T0`` at constant thrust), says so (``CX_u_includes_thrust``) and the
  thrust term is removed once (:func:`spaceplane.dynamics.axes.remove_thrust_from_CX_u`).
* Derivative tables in stability axes are converted to body axes at each point's alpha0
  (:mod:`spaceplane.dynamics.axes`) before they reach the kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from types import MappingProxyType
from typing import Mapping

import numpy as np

from spaceplane.dynamics.axes import derivatives_to_body, inertia_to_body, remove_thrust_from_CX_u
from spaceplane.errors import DataRangeError, SpaceplaneError
from spaceplane.vehicles.model import DERIVATIVE_NAMES, inertia_tensor

DEG = math.pi / 180.0

#: State vector of eq (20), with units.
STATE_NAMES = ("alpha", "beta", "u", "p", "q", "r", "theta", "phi")
STATE_UNITS = ("rad", "rad", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad")
#: Control vector of eq (21), with units.
INPUT_NAMES = ("elevator", "aileron", "rudder", "thrust")
INPUT_UNITS = ("rad", "rad", "rad", "N")

GRAVITY_MODELS = ("paper", "exact")

#: Derivatives the kernel uses (Appendix 1 names; a table without one means zero): the same
#: names a vehicle file's derivative table may carry.
KERNEL_DERIVATIVES = DERIVATIVE_NAMES


@dataclass(frozen=True)
class FlightCondition:
    """One reference point: the state and vehicle properties the equations are linearised about.

    Parameters
    ----------
    mach : float
        Mach number (selects the derivatives).
    V_mps : float
        Airspeed V0 [m/s].
    alpha_rad, gamma_rad : float
        Angle of attack alpha0 and flight-path angle gamma0 [rad]; the pitch angle is
        ``theta0 = alpha0 + gamma0`` (wings level, no sideslip).
    density_kgpm3 : float
        Air density at the reference altitude [kg/m^3].
    mass_kg : float
    inertia_kgm2 : tuple of tuple
        3x3 body-axis inertia tensor [kg m^2] (``[[Ixx, -Ixy, -Ixz], ...]``).
    thrust_N : float
        Thrust T0 along the body x-axis [N].
    CL, CD : float
        Lift and drag coefficients at the reference (Table A.1).
    Cm : float
        Pitching-moment coefficient at the reference (0: trimmed).
    h_m : float
        Reference altitude [m] (for information).
    source : str
        Where the condition comes from (``"table"``, ``"trajectory"``, a citation ...).
    dthrust_dV_N_per_mps : float
        Thrust variation with airspeed at fixed throttle, dT/dV [N s/m] (0: constant thrust).
    time_s : float
        Time of the reference point on the ascent [s] (for information; NaN if unknown).
    dynamic_pressure_Pa : float, optional
        Q0 [Pa] as the source states it (the ascent's constant Q); default rho V0^2 / 2 (eq 8).
    """

    mach: float
    V_mps: float
    alpha_rad: float
    gamma_rad: float
    density_kgpm3: float
    mass_kg: float
    inertia_kgm2: tuple
    thrust_N: float
    CL: float
    CD: float
    Cm: float = 0.0
    h_m: float = float("nan")
    source: str = ""
    dthrust_dV_N_per_mps: float = 0.0
    time_s: float = float("nan")
    dynamic_pressure_Pa: float | None = None

    def __post_init__(self):
        if self.dynamic_pressure_Pa is None:  # eq (8) from the density, unless the source states Q0
            object.__setattr__(self, "dynamic_pressure_Pa", 0.5 * self.density_kgpm3 * self.V_mps ** 2)
        inertia = np.asarray(self.inertia_kgm2, dtype=float)
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        if inertia.shape != (3, 3) or not np.allclose(inertia, inertia.T):
            raise SpaceplaneError("inertia_kgm2 must be a symmetric 3x3 tensor or (Ixx, Iyy, Izz)")
        object.__setattr__(self, "inertia_kgm2", tuple(map(tuple, inertia.tolist())))
        for name in ("V_mps", "density_kgpm3", "mass_kg"):
            if not getattr(self, name) > 0:
                raise SpaceplaneError(f"flight condition at Mach {self.mach:g}: {name} must be positive")

    @property
    def theta_rad(self) -> float:
        """Pitch angle theta0 = alpha0 + gamma0 [rad]."""
        return self.alpha_rad + self.gamma_rad

    @property
    def speed_of_sound_mps(self) -> float:
        """a0 = V0 / M0 [m/s]."""
        return self.V_mps / self.mach

    def __repr__(self) -> str:
        return (f"FlightCondition(Mach {self.mach:g}, {self.source or 'unknown source'}: V {self.V_mps:.6g} m/s, "
                f"alpha {self.alpha_rad / DEG:.4g} deg, h {self.h_m:.6g} m, m {self.mass_kg:.6g} kg, "
                f"Q {self.dynamic_pressure_Pa:.6g} Pa)")

    def to_dict(self) -> dict:
        return {"mach": self.mach, "time_s": self.time_s, "V_mps": self.V_mps, "alpha_deg": self.alpha_rad / DEG,
                "gamma_deg": self.gamma_rad / DEG, "theta_deg": self.theta_rad / DEG, "h_m": self.h_m,
                "density_kgpm3": self.density_kgpm3, "dynamic_pressure_Pa": self.dynamic_pressure_Pa,
                "mass_kg": self.mass_kg, "inertia_kgm2": [list(r) for r in self.inertia_kgm2],
                "thrust_N": self.thrust_N, "dthrust_dV_N_per_mps": self.dthrust_dV_N_per_mps,
                "CL": self.CL, "CD": self.CD, "Cm": self.Cm, "source": self.source}


@dataclass(frozen=True)
class EOMParameters:
    """Everything :func:`state_derivative` needs, as arrays over a batch of reference points.

    Every field is an array of shape ``(n,)`` (``inertia_inv``: ``(n, 3, 3)``), one entry per
    reference point; ``derivatives`` maps each name of :data:`KERNEL_DERIVATIVES` to an ``(n,)``
    array (names left out are zero), in body axes. ``dthrust_dV`` is dT/dV [N s/m] (default zero:
    constant thrust). Build with :func:`eom_parameters`; select points with :meth:`take`.
    """

    mach: np.ndarray
    S: np.ndarray
    b: np.ndarray
    c: np.ndarray
    g: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    inertia_inv: np.ndarray
    rho: np.ndarray
    V0: np.ndarray
    alpha0: np.ndarray
    theta0: np.ndarray
    thrust0: np.ndarray
    CX0: np.ndarray
    CZ0: np.ndarray
    Cm0: np.ndarray
    derivatives: Mapping[str, np.ndarray]
    gravity: str = "paper"
    dthrust_dV: np.ndarray = None

    def __post_init__(self):
        n = len(self)
        derivs = dict(self.derivatives)
        for name in KERNEL_DERIVATIVES:
            if name not in derivs:
                derivs[name] = np.zeros(n)
        object.__setattr__(self, "derivatives", MappingProxyType(derivs))
        if self.dthrust_dV is None:
            object.__setattr__(self, "dthrust_dV", np.zeros(n))
        if self.gravity not in GRAVITY_MODELS:
            raise SpaceplaneError(f"gravity must be one of {', '.join(GRAVITY_MODELS)}, not {self.gravity!r}")

    def __len__(self) -> int:
        return int(np.asarray(self.mach).shape[0])

    def take(self, index) -> "EOMParameters":
        """The parameters of a subset of the points (``index``: int, slice or index array).

        Parameters
        ----------
        index : int, slice or array of int
            Which reference points.
        """
        idx = np.atleast_1d(np.arange(len(self))[index])
        kw = {}
        for f in fields(self):
            val = getattr(self, f.name)
            if f.name == "derivatives":
                kw[f.name] = {k: v[idx] for k, v in val.items()}
            elif f.name == "gravity":
                kw[f.name] = val
            else:
                kw[f.name] = np.asarray(val)[idx]
        return EOMParameters(**kw)

    def reference_state(self) -> np.ndarray:
        """The reference state x0 of every point, shape ``(n, 8)`` (beta = rates = Phi = 0)."""
        n = len(self)
        x0 = np.zeros((n, 8))
        x0[:, 0] = self.alpha0
        x0[:, 2] = self.V0 * np.cos(self.alpha0)
        x0[:, 6] = self.theta0
        return x0


def state_derivative(x, delta, params: EOMParameters, *, return_alpha_dot: bool = False):
    """Right-hand side of eq (16) with the forces and moments of eqs (17)-(18).

    Parameters
    ----------
    x : array_like, shape (..., 8)
        States (alpha, beta, u, p, q, r, theta, Phi); absolute values, SI, radians. The leading
        shape must broadcast with the batch of ``params``: with ``n`` reference points, use
        ``(n, 8)`` or ``(n, k, 8)`` (``k`` evaluations per point). Complex input is allowed
        (complex-step differentiation).
    delta : array_like, shape (..., 4)
        Control perturbations (d_elevator, d_aileron, d_rudder [rad], dT [N]) from the reference.
    params : EOMParameters
    return_alpha_dot : bool
        Also return the solved alpha-dot (it is the first component of the result anyway).

    Returns
    -------
    ndarray, shape (..., 8)
        d x / dt.

    Notes
    -----
    The alpha-dot terms enter C_X, C_Z and C_m. Writing the alpha equation of eq (16) as
    ``alpha_dot = a + k alpha_dot`` with ``k = cos(alpha) Q S c/(2 V0) (C_Z,alpha_dot cos(alpha)
    - C_X,alpha_dot sin(alpha)) / (m u)``, it is solved exactly, ``alpha_dot = a / (1 - k)``.
    """
    x = np.asarray(x)
    delta = np.asarray(delta)
    extra = x.ndim - 2  # dimensions between the batch axis and the state axis

    def P(a):
        a = np.asarray(a)
        return a.reshape(a.shape + (1,) * extra) if a.ndim == 1 else a

    D = {k: P(v) for k, v in params.derivatives.items()}
    S, b, c, g, m = P(params.S), P(params.b), P(params.c), P(params.g), P(params.mass)
    rho, V0, alpha0 = P(params.rho), P(params.V0), P(params.alpha0)

    alpha, beta, u, p, q, r, theta, phi = (x[..., i] for i in range(8))
    de, da, dr, dT = (delta[..., i] for i in range(4))

    ca, sa = np.cos(alpha), np.sin(alpha)
    cb, sb = np.cos(beta), np.sin(beta)
    tb = sb / cb
    V = u / (ca * cb)
    QS = 0.5 * rho * V * V * S
    chat = c / (2.0 * V0)
    bhat = b / (2.0 * V0)
    dalpha = alpha - alpha0

    # Eq (18), without the alpha-dot terms; speed derivatives per dV/V0 (zero in the paper's tables:
    # adding an exact zero leaves its results bit for bit as they were).
    dV = V / V0 - 1.0
    CX = P(params.CX0) + D["CX_alpha"] * dalpha + D["CX_q"] * q * chat + D["CX_de"] * de + D["CX_u"] * dV
    CZ = P(params.CZ0) + D["CZ_alpha"] * dalpha + D["CZ_q"] * q * chat + D["CZ_de"] * de + D["CZ_u"] * dV
    Cm = P(params.Cm0) + D["Cm_alpha"] * dalpha + D["Cm_q"] * q * chat + D["Cm_de"] * de + D["Cm_u"] * dV
    CY = (D["CY_beta"] * beta + (D["CY_p"] * p + D["CY_r"] * r) * bhat + D["CY_da"] * da + D["CY_dr"] * dr
          + D["CY_u"] * dV)
    Cl = (D["Cl_beta"] * beta + (D["Cl_p"] * p + D["Cl_r"] * r) * bhat + D["Cl_da"] * da + D["Cl_dr"] * dr
          + D["Cl_u"] * dV)
    Cn = (D["Cn_beta"] * beta + (D["Cn_p"] * p + D["Cn_r"] * r) * bhat + D["Cn_da"] * da + D["Cn_dr"] * dr
          + D["Cn_u"] * dV)

    # Eq (17): gravity and thrust.
    st, ct = np.sin(theta), np.cos(theta)
    sp, cp = np.sin(phi), np.cos(phi)
    if params.gravity == "paper":
        gx, gy = -st * cp, sp
    else:
        gx, gy = -st, ct * sp
    gz = ct * cp
    T = P(params.thrust0) + dT + P(params.dthrust_dV) * (V - V0)
    Fx = QS * CX + m * g * gx + T
    Fy = QS * CY + m * g * gy
    Fz = QS * CZ + m * g * gz

    # The alpha equation of eq (16) is linear in alpha-dot: solve it exactly.
    mu = m * u
    a_part = q - (p * ca + r * sa) * tb + (ca / mu) * (Fz * ca - Fx * sa)
    k_part = (ca / mu) * QS * chat * (D["CZ_alphadot"] * ca - D["CX_alphadot"] * sa)
    alpha_dot = a_part / (1.0 - k_part)
    ahat = alpha_dot * chat
    Fx = Fx + QS * D["CX_alphadot"] * ahat
    Fz = Fz + QS * D["CZ_alphadot"] * ahat
    Cm = Cm + D["Cm_alphadot"] * ahat

    beta_dot = p * sa - r * ca + (ca * cb / mu) * (Fy * cb - Fx * ca * sb - Fz * sa * sb)
    u_dot = Fx / m - (q * u * sa / ca - r * u * tb / ca)

    # Moments and Euler's equations, Omega_dot = I^-1 (M - Omega x I Omega).
    Lm = QS * b * Cl
    Mm = QS * c * Cm
    Nm = QS * b * Cn
    I = params.inertia
    Iinv = params.inertia_inv
    Ie = I.reshape(I.shape[:1] + (1,) * extra + (3, 3))
    Iie = Iinv.reshape(Iinv.shape[:1] + (1,) * extra + (3, 3))
    omega = np.stack([p, q, r], axis=-1)
    h = np.einsum("...ij,...j->...i", Ie, omega)
    rhs = np.stack([Lm, Mm, Nm], axis=-1) - np.cross(omega, h)
    omega_dot = np.einsum("...ij,...j->...i", Iie, rhs)

    tt = st / ct
    phi_dot = p + q * sp * tt + r * cp * tt
    theta_dot = q * cp - r * sp

    out = np.stack([alpha_dot, beta_dot, u_dot, omega_dot[..., 0], omega_dot[..., 1], omega_dot[..., 2],
                    theta_dot, phi_dot], axis=-1)
    return (out, alpha_dot) if return_alpha_dot else out


# ---------------------------------------------------------------------------------------------
# Friendly layer: flight conditions from a vehicle file or a flown ascent, parameters from both.
# ---------------------------------------------------------------------------------------------

def _inertia_rows(vehicle) -> np.ndarray:
    """Body-axis inertia tensors at the rows of ``[reference_conditions]``, shape ``(n, 3, 3)``.

    Columns the table lacks come from ``[mass]`` (the take-off values, body axes). A table with
    ``inertia_axes = "stability"`` gives its own moments of inertia (and products, zero if absent) in
    the stability axes of each row, rotated here to body axes at the row's alpha0 (``R J R^T``,
    :func:`spaceplane.dynamics.axes.inertia_to_body`).
    """
    ref = vehicle.reference_conditions
    mass = vehicle.mass
    n = len(ref.mach)
    stability = ref.meta.get("inertia_axes", "body") == "stability"

    def col(name):
        if name in ref:
            return np.asarray(ref[name], dtype=float)
        return np.zeros(n) if stability else np.full(n, getattr(mass, name))

    J = inertia_tensor(*(col(k) for k in ("Ixx_kgm2", "Iyy_kgm2", "Izz_kgm2", "Ixy_kgm2", "Ixz_kgm2", "Iyz_kgm2")))
    if stability:
        J = inertia_to_body(J, np.asarray(ref["alpha_deg"], dtype=float) * DEG)
    return J


def _interp_tensor(machs, grid, J) -> np.ndarray:
    """Each element of the ``(n, 3, 3)`` tensors ``J`` interpolated linearly in Mach (clamped at the ends)."""
    machs = np.atleast_1d(np.asarray(machs, dtype=float))
    out = np.empty((machs.size, 3, 3))
    for i in range(3):
        for j in range(3):
            out[:, i, j] = np.interp(machs, grid, J[:, i, j])
    return out


def inertia_at_mass(vehicle, mass_kg) -> np.ndarray:
    """Body-axis inertia tensors at the masses ``mass_kg``, from the file's inertia data, shape ``(n, 3, 3)``.

    The paper interpolates the moments of inertia linearly between take-off and landing (ref. 3, not
    given); Table A.1 lists the interpolated values with the mass at each point. So the inertia is a
    function of the mass: piecewise linear through the ``[reference_conditions]`` rows (mass,
    inertia) and the take-off values of ``[mass]``, extrapolated linearly beyond them, so that a
    heavier or lighter ascent moves the inertias with it. A file whose rows all have one mass (or
    no table) gives its tensor at every mass.

    Parameters
    ----------
    vehicle : Vehicle
    mass_kg : array_like
        Masses [kg].
    """
    mass_kg = np.atleast_1d(np.asarray(mass_kg, dtype=float))
    m_pts = [vehicle.mass.takeoff_mass_kg]
    J_pts = [vehicle.mass.inertia_tensor()]
    ref = vehicle.reference_conditions
    if ref is not None:
        rows = _inertia_rows(vehicle)
        masses = np.asarray(ref["mass_kg"], dtype=float) if "mass_kg" in ref else np.full(len(ref.mach), m_pts[0])
        if "mass_kg" not in ref or not any(k in ref for k in ("Ixx_kgm2", "Iyy_kgm2", "Izz_kgm2", "Ixz_kgm2")):
            m_pts, J_pts = [], []  # no inertia data as a function of mass: the rows' tensors alone
        m_pts += list(masses)
        J_pts += list(rows)
    order = np.argsort(m_pts, kind="stable")
    m = np.asarray(m_pts)[order]
    J = np.asarray(J_pts)[order]
    m, first = np.unique(m, return_index=True)
    J = J[first]
    if m.size == 1:
        return np.tile(J[0], (mass_kg.size, 1, 1))
    k = np.clip(np.searchsorted(m, mass_kg) - 1, 0, m.size - 2)
    w = ((mass_kg - m[k]) / (m[k + 1] - m[k]))[:, None, None]
    return J[k] * (1.0 - w) + J[k + 1] * w


def _vehicle_inertia(vehicle, machs) -> np.ndarray:
    """Body-axis inertia at ``machs``: the reference-condition rows interpolated, else the vehicle's [mass]."""
    machs = np.atleast_1d(np.asarray(machs, dtype=float))
    if vehicle.reference_conditions is not None:
        return _interp_tensor(machs, vehicle.reference_conditions.mach, _inertia_rows(vehicle))
    return np.tile(vehicle.mass.inertia_tensor(), (machs.size, 1, 1))


def trimmed_lift_and_thrust(*, mass_kg, V_mps, density_kgpm3, alpha_rad, gamma_rad, CD, reference_area_m2,
                            gravity_mps2=9.80665):
    """CL and thrust T (along the body x-axis) that balance the forces in steady flight.

    Along and normal to the flight path, with thrust at alpha to the velocity::

        T cos(alpha) - D - W sin(gamma) = 0,     L + T sin(alpha) - W cos(gamma) = 0

    so that the state derivative of eq (16) at the reference is zero (with ``C_m0 = 0``).

    Parameters
    ----------
    mass_kg, V_mps, density_kgpm3 : float
    alpha_rad, gamma_rad : float
        Body angle of attack and flight-path angle [rad].
    CD : float
        Drag coefficient at the reference.
    reference_area_m2 : float
    gravity_mps2 : float

    Returns
    -------
    CL, thrust_N : float
    """
    QS = 0.5 * density_kgpm3 * V_mps ** 2 * reference_area_m2
    W = mass_kg * gravity_mps2
    thrust = (QS * CD + W * math.sin(gamma_rad)) / math.cos(alpha_rad)
    CL = (W * math.cos(gamma_rad) - thrust * math.sin(alpha_rad)) / QS
    return CL, thrust


def condition_from_table(vehicle, mach: float) -> FlightCondition:
    """The reference point at ``mach`` from the vehicle's tabulated reference conditions (Table A.1).

    Between table rows every column is interpolated linearly in Mach. The density is the row's
    ``density_kgpm3`` if the file gives it, else ``2 Q0 / V0^2`` from its ``dynamic_pressure_Pa``,
    else that of the vehicle's atmosphere model at the tabulated altitude h0 (for the NAL Spaceplane this gives Q0 = 84.9-85.0 kPa, the constant dynamic
    pressure of the ascent). Columns a conventional aircraft may leave out: ``gamma_deg`` (0, or
    ``theta_deg - alpha_deg`` from a pitch angle ``theta_deg``),
    ``mass_kg`` and the inertias (``[mass]``), ``Cm`` (0), ``dthrust_dV_N_per_mps`` (0). With
    ``trim = true`` the lift coefficient and the thrust come from :func:`trimmed_lift_and_thrust`.

    Parameters
    ----------
    vehicle : Vehicle
        Its ``reference_conditions`` table (columns of Table A.1) and atmosphere model are used.
    mach : float
        Mach number inside the table.

    Returns
    -------
    FlightCondition

    Raises
    ------
    SpaceplaneError
        If the vehicle file has no reference conditions.
    DataRangeError
        Outside the table's Mach range.
    """
    ref = vehicle.reference_conditions
    if ref is None:
        raise SpaceplaneError(f"vehicle {vehicle.id!r} has no reference conditions table; "
                              "use the computed trajectory (--reference trajectory)")
    row = ref.row(mach)
    h = row.get("h_m", float("nan"))
    if "density_kgpm3" in row:
        rho = row["density_kgpm3"]
    elif "dynamic_pressure_Pa" in row:
        rho = 2.0 * row["dynamic_pressure_Pa"] / row["V_mps"] ** 2
    else:
        rho = float(vehicle.atmosphere_model().density(h))
    mass = row.get("mass_kg", vehicle.mass.takeoff_mass_kg)
    alpha = row["alpha_deg"] * DEG
    gamma = (row["gamma_deg"] if "gamma_deg" in row else row.get("theta_deg", row["alpha_deg"]) - row["alpha_deg"]) * DEG
    if ref.meta.get("trim", False):
        CL, thrust = trimmed_lift_and_thrust(
            mass_kg=mass, V_mps=row["V_mps"], density_kgpm3=rho, alpha_rad=alpha, gamma_rad=gamma, CD=row["CD"],
            reference_area_m2=vehicle.geometry.reference_area_m2, gravity_mps2=vehicle.environment.gravity_mps2)
    else:
        CL, thrust = row["CL"], row["thrust_N"]
    return FlightCondition(
        mach=float(mach), V_mps=row["V_mps"], alpha_rad=alpha, gamma_rad=gamma,
        density_kgpm3=rho, mass_kg=mass, inertia_kgm2=_vehicle_inertia(vehicle, mach)[0], thrust_N=thrust,
        CL=CL, CD=row["CD"], Cm=row.get("Cm", 0.0), h_m=h,
        dthrust_dV_N_per_mps=row.get("dthrust_dV_N_per_mps", 0.0), time_s=row.get("time_s", float("nan")),
        dynamic_pressure_Pa=row.get("dynamic_pressure_Pa"),
        source=f"table ({ref.source})" if ref.source else "table")


def conditions_from_ascent(vehicle, ascent, machs) -> list[FlightCondition]:
    """Reference points at any Mach numbers of a flown ascent (:func:`spaceplane.trajectory.fly_ascent`).

    The state (t, V, gamma, alpha, h, m, T, CL, CD, Q) is interpolated in Mach on the ascent's time
    histories, which are monotone in Mach. Moments of inertia: the paper interpolates linearly
    between take-off and landing values (ref. 3, not given); we take them from the file's inertia
    data as a function of the flown mass (:func:`inertia_at_mass`), so a changed mass moves them.

    Parameters
    ----------
    vehicle : Vehicle
        Supplies the inertias (Table A.1 columns, else the take-off values).
    ascent : AscentResult
        The flown ascent (:func:`spaceplane.trajectory.fly_ascent`).
    machs : array_like
        Mach numbers inside the flown range.

    Returns
    -------
    list of FlightCondition
    """
    hist = ascent.history
    M = np.asarray(hist["mach"])
    machs = np.atleast_1d(np.asarray(machs, dtype=float))

    bad = (machs < M[0] - 1e-9) | (machs > M[-1] + 1e-9)
    if np.any(bad):
        raise DataRangeError(f"Mach {machs[bad][0]:g} is outside the flown ascent (Mach {M[0]:g} to {M[-1]:g})")
    cols = {k: np.interp(machs, M, hist[k]) for k in
            ("time_s", "V_mps", "gamma_deg", "alpha_deg", "h_m", "mass_kg", "thrust_N", "CL", "CD",
             "dynamic_pressure_Pa")}
    inertia = inertia_at_mass(vehicle, cols["mass_kg"])
    out = []
    for i, mach in enumerate(machs):
        V = float(cols["V_mps"][i])
        out.append(FlightCondition(
            mach=float(mach), V_mps=V, alpha_rad=float(cols["alpha_deg"][i]) * DEG,
            gamma_rad=float(cols["gamma_deg"][i]) * DEG,
            density_kgpm3=2.0 * float(cols["dynamic_pressure_Pa"][i]) / V ** 2, mass_kg=float(cols["mass_kg"][i]),
            dynamic_pressure_Pa=float(cols["dynamic_pressure_Pa"][i]),
            inertia_kgm2=inertia[i], thrust_N=float(cols["thrust_N"][i]), CL=float(cols["CL"][i]),
            CD=float(cols["CD"][i]), h_m=float(cols["h_m"][i]), time_s=float(cols["time_s"][i]),
            source="trajectory"))
    return out


def derivatives_at(table, machs) -> dict[str, np.ndarray]:
    """Every derivative of :data:`KERNEL_DERIVATIVES` at ``machs`` (missing columns are zero).

    ``table`` is a :class:`~spaceplane.mach_table.MachTable` (interpolated linearly, raising
    :class:`~spaceplane.errors.DataRangeError` outside its grid) or a plain mapping name -> value
    for a single point.

    Parameters
    ----------
    table : MachTable or Mapping[str, float]
    machs : array_like
        Mach numbers.

    Returns
    -------
    dict
        Name -> array of shape ``(len(machs),)``.
    """
    machs = np.atleast_1d(np.asarray(machs, dtype=float))
    out = {}
    if hasattr(table, "at"):
        table.check_mach(machs)
        for name in KERNEL_DERIVATIVES:
            out[name] = (np.interp(machs, table.mach, table[name]) if name in table
                         else np.zeros(machs.size))
    else:
        unknown = set(table) - set(KERNEL_DERIVATIVES)
        if unknown:
            raise SpaceplaneError(f"unknown derivative name(s): {', '.join(sorted(unknown))}")
        for name in KERNEL_DERIVATIVES:
            out[name] = np.full(machs.size, float(table.get(name, 0.0)))
    return out


def eom_parameters(conditions, derivatives, *, span_m, mean_chord_m, reference_area_m2,
                   gravity_mps2=9.80665, gravity="paper", axes=None, CX_u_includes_thrust=None) -> EOMParameters:
    """Kernel parameters for a batch of reference points.

    Parameters
    ----------
    conditions : sequence of FlightCondition
    derivatives : MachTable or Mapping[str, float]
        A derivative table (interpolated at each condition's Mach number) or, for one condition,
        the derivative values themselves (Appendix 1 names, per rad and per non-dimensional rate;
        speed derivatives per dV/V0).
    span_m, mean_chord_m, reference_area_m2 : float
        b, c and S.
    gravity_mps2 : float
    gravity : {"paper", "exact"}
        Gravity components of eq (17) as printed, or the exact flat-earth ones (see module notes).
    axes : {"body", "stability"}, optional
        Axes of the derivatives; default the table's ``meta["axes"]``, else ``"body"``. Stability-axis
        derivatives are rotated to body axes at each condition's alpha0
        (:func:`spaceplane.dynamics.axes.derivatives_to_body`).
    CX_u_includes_thrust : bool, optional
        Whether ``CX_u`` includes the thrust coefficient's variation (Etkin & Reid's convention);
        default the table's ``meta["CX_u_includes_thrust"]``, else False. If so, the thrust term of
        the conditions' thrust model is removed once, in the table's axes, before any rotation
        (:func:`spaceplane.dynamics.axes.remove_thrust_from_CX_u`).

    Returns
    -------
    EOMParameters
    """
    conditions = list(conditions)
    if not conditions:
        raise SpaceplaneError("no flight conditions given")
    n = len(conditions)
    machs = np.array([fc.mach for fc in conditions])
    if not hasattr(derivatives, "at") and n != 1:
        derivs = {k: np.full(n, v[0]) for k, v in derivatives_at(derivatives, machs[:1]).items()}
    else:
        derivs = derivatives_at(derivatives, machs)
    meta = getattr(derivatives, "meta", None) or {}
    axes = meta.get("axes", "body") if axes is None else axes
    if axes not in ("body", "stability"):
        raise SpaceplaneError(f"axes must be 'body' or 'stability', not {axes!r}")
    includes_thrust = bool(meta.get("CX_u_includes_thrust", False)) if CX_u_includes_thrust is None \
        else bool(CX_u_includes_thrust)
    alpha0 = np.array([fc.alpha_rad for fc in conditions])
    V0 = np.array([fc.V_mps for fc in conditions])
    thrust0 = np.array([fc.thrust_N for fc in conditions])
    dTdV = np.array([fc.dthrust_dV_N_per_mps for fc in conditions], dtype=float)
    if includes_thrust:
        # the thrust (body x-axis) along the table's x-axis: at alpha0 to it in stability axes
        derivs["CX_u"] = remove_thrust_from_CX_u(derivs["CX_u"], thrust0, dTdV, V0,
                                                 [fc.dynamic_pressure_Pa for fc in conditions], reference_area_m2,
                                                 thrust_angle_rad=alpha0 if axes == "stability" else 0.0)
    if axes == "stability":
        body = derivatives_to_body(derivs, alpha0)
        stray = [k for k, v in body.items() if k not in KERNEL_DERIVATIVES and np.any(v != 0)]
        if stray:  # cannot happen for a symmetric vehicle's derivatives; never drop a term silently
            raise SpaceplaneError(f"stability-to-body rotation produced derivatives the equations do not "
                                  f"carry: {', '.join(sorted(stray))}")
        derivs = {k: np.asarray(body.get(k, np.zeros(n)), dtype=float) for k in KERNEL_DERIVATIVES}
    CL = np.array([fc.CL for fc in conditions])
    CD = np.array([fc.CD for fc in conditions])
    inertia = np.array([fc.inertia_kgm2 for fc in conditions], dtype=float)
    full = lambda v: np.full(n, float(v))  # noqa: E731
    return EOMParameters(
        mach=machs, S=full(reference_area_m2), b=full(span_m), c=full(mean_chord_m), g=full(gravity_mps2),
        mass=np.array([fc.mass_kg for fc in conditions]), inertia=inertia, inertia_inv=np.linalg.inv(inertia),
        rho=np.array([fc.density_kgpm3 for fc in conditions]), V0=V0,
        alpha0=alpha0, theta0=np.array([fc.theta_rad for fc in conditions]),
        thrust0=thrust0,
        CX0=CL * np.sin(alpha0) - CD * np.cos(alpha0), CZ0=-CL * np.cos(alpha0) - CD * np.sin(alpha0),
        Cm0=np.array([fc.Cm for fc in conditions]), derivatives=derivs, gravity=gravity, dthrust_dV=dTdV)


THRUST_SPEED_MODELS = ("file", "engine")


def engine_thrust_slope(vehicle, condition) -> float:
    """dT/dV [N s/m] at fixed throttle from the vehicle's engine model (eq 12) at the reference altitude.

    The throttle is ``T0 / T_max(h0, M0)``; the speed of sound is the vehicle atmosphere's at h0, so
    ``dT/dV = (T0 / T_max) (d T_max / d M) / a(h0)`` (central difference in Mach, step 1e-4).

    Parameters
    ----------
    vehicle : Vehicle
        Needs its ``[propulsion]`` table.
    condition : FlightCondition
        Needs a finite altitude ``h_m``.
    """
    vehicle.require("engine", what="the engine thrust model of --thrust engine")
    h = condition.h_m
    if not math.isfinite(h):
        raise SpaceplaneError(f"the flight condition at Mach {condition.mach:g} has no altitude, which the "
                              "engine thrust model needs")
    eng = vehicle.engine
    M0, dM = condition.mach, 1e-4
    tmax = float(eng.max_thrust(h, M0))
    slope = (float(eng.max_thrust(h, M0 + dM)) - float(eng.max_thrust(h, M0 - dM))) / (2 * dM)
    a = float(vehicle.atmosphere_model().speed_of_sound(h))
    return condition.thrust_N / tmax * slope / a


def vehicle_parameters(vehicle, conditions, config: str = "clean", gravity: str | None = None,
                       thrust_speed: str = "file") -> EOMParameters:
    """:func:`eom_parameters` with the geometry, gravity and derivative table of ``vehicle``.

    Parameters
    ----------
    vehicle : Vehicle
    conditions : sequence of FlightCondition
    config : str
        Derivative table of the vehicle (``"clean"``: Table A.2, ``"canard"``: Table A.3). Its axes
        and thrust convention come from the file.
    gravity : {"paper", "exact"}, optional
        See :func:`eom_parameters`; default the vehicle file's ``[environment] gravity_components``
        (``"paper"`` unless it says otherwise).
    thrust_speed : {"file", "engine"}
        Thrust variation with speed: the conditions' ``dthrust_dV_N_per_mps`` (from the file; zero,
        constant thrust, unless given), or the slope of the engine model at fixed throttle and at the
        reference altitude (:func:`engine_thrust_slope`).
    """
    import dataclasses

    if thrust_speed not in THRUST_SPEED_MODELS:
        raise SpaceplaneError(f"thrust_speed must be one of {', '.join(THRUST_SPEED_MODELS)}, not {thrust_speed!r}")
    conditions = list(conditions)
    if thrust_speed == "engine":
        conditions = [dataclasses.replace(fc, dthrust_dV_N_per_mps=engine_thrust_slope(vehicle, fc))
                      for fc in conditions]
    geo = vehicle.geometry
    gravity = vehicle.environment.gravity_components if gravity is None else gravity
    return eom_parameters(conditions, vehicle.derivative_table(config), span_m=geo.span_m,
                          mean_chord_m=geo.mean_chord_m, reference_area_m2=geo.reference_area_m2,
                          gravity_mps2=vehicle.environment.gravity_mps2, gravity=gravity)
