"""MIL-F-8785C shaping filters for the gusts u, v, w and the rolling gust p (Dryden and von Kármán).

Continuous turbulence as white noise through linear filters, for a simulation that flies through
it (the 6-DOF ascent). Unlike :class:`~spaceplane.environment.turbulence.SpectralGustField`, which
synthesises a whole field in advance for the §6 vertical gust, these filters carry a few states per
run, advanced step by step in compiled code (``spaceplane.environment._gust_kernel``).

Forms (Omega the spatial frequency [rad/m], one-sided spectra, MIL-F-8785C §3.7.2.2-3; they are
the functions of :mod:`spaceplane.environment.turbulence`, tested against these filters):

=========  ===============================================================  ===========================
axis       spectrum Phi(Omega)                                              filter G(s^), s^ = s l / V
=========  ===============================================================  ===========================
u Dryden   sigma_u^2 (2 L_u/pi) / (1 + (L_u Omega)^2)                       sqrt2 / (1 + s^)
v, w Dry.  sigma^2 (L/pi) (1 + 3 (L Omega)^2) / (1 + (L Omega)^2)^2         (1 + sqrt3 s^) / (1 + s^)^2
u v.K.     sigma_u^2 (2 L_u/pi) / (1 + (1.339 L_u Omega)^2)^(5/6)           sqrt2 (1 + 0.25 s^) /
                                                                            (1 + 1.357 s^ + 0.1987 s^2)
v, w v.K.  sigma^2 (L/pi) (1 + 8/3 (1.339 L Omega)^2)                       (1 + 2.7478 s^ + 0.3398 s^2) /
           / (1 + (1.339 L Omega)^2)^(11/6)                                 (1 + 2.9958 s^ + 1.9754 s^2
                                                                            + 0.1539 s^3)
p (both)   (sigma_w^2/L_w) 0.8 (pi L_w/(4b))^(1/3) / (1 + (4b Omega/pi)^2)  sqrt2 / (1 + s^), l = 4b/pi
=========  ===============================================================  ===========================

The filter length l is the axis' scale length (L_u, L_v, L_w) or, for p, 4b/pi (b the span), and
every spectrum is Phi(Omega) = K^2 (l/pi) ``|G(i l Omega)|^2`` with K the axis' rms: sigma_u, sigma_v,
sigma_w, or for p, sigma_p = sigma_w sqrt(0.8 pi^2 / (8 b L_w)) (pi L_w / (4 b))^(1/6) [rad/s]. The
Dryden filters are exact. **The von Kármán spectra are irrational**; the rational approximations
above are those of the MathWorks Aerospace Blockset "Von Karman Wind Turbulence Model (Continuous)"
block (its MIL-F-8785C transfer functions; the same coefficients, with 2L for L, are its
MIL-HDBK-1797 form). Measured here: over 0.2/L to 5/L their spectra are within -3.3 %/+1.5 % (u)
and -4.4 %/+1.5 % (v, w) of the exact von Kármán spectra, and, rolling off as Omega^-2 rather than
Omega^-5/3, they carry 96.9 % (u) and 96.2 % (v, w) of sigma^2: the rms is 1.6 % and 1.9 % low.
MIL-F-8785C gives the rolling gust of both forms in the Dryden-like form above; q_g and r_g (which
depend on w_g and v_g) are not modelled.

Intensities and scale lengths by altitude and probability of exceedance:
:meth:`~spaceplane.environment.turbulence.TurbulenceTable.intensities` and
:meth:`~spaceplane.environment.turbulence.TurbulenceTable.scale_lengths` (Fig. 7 above 2000 ft,
held above 80 000 ft; the low-altitude model below 1000 ft; linear between), tabulated against
altitude for the compiled code (exactly at Fig. 7's breakpoints above 2000 ft, 256 points below
1000 ft).

Realisation and discretisation. With tau = l/V the filter is, in time,
``A = A0 / tau, B = B0 / sqrt(tau), C = K C0, D = 0`` (controllable canonical form of G, driven by
white noise of unit intensity, E[eta(t) eta(t')] = delta(t - t')): its state covariance P0 solves
A0 P0 + P0 A0^T + B0 B0^T = 0 whatever V and l, so a change of speed or scale length never starts a
transient, and C0 P0 C0^T = (1/pi) int_0^inf ``|G|^2`` (1 for the Dryden forms). The compiled step is
the **exact discretisation** over dt with V, l and K frozen at the step start:
``x+ = Phi x + U n``, ``Phi = exp(A0 h)``, ``U U^T = Qd = P0 - Phi P0 Phi^T`` (U upper
triangular), h = V dt / l (the distance flown in filter lengths), n ~ N(0, I) per state: sampled
values have exactly the filter's statistics for any dt, fixed or variable; for small h,
Qd -> B0 B0^T h, i.e. the white noise's step average has variance 1/dt. Phi comes from Putzer's
formula with the divided differences of exp over the filter's (real) poles. More, with the
kernel-side API: ``docs/turbulence.md``. The gust is the output at the state it is asked at; a kernel
holds it over a step (as the §6 kernel holds its gust) or interpolates between the step's ends. A
variable-step integrator must draw the noise only for accepted steps.

Seeds: the noise is standard normals from the run's own :class:`numpy.random.Generator`
(:func:`gust_noise`), in step order, so a run's gusts do not depend on the batch or worker split.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from spaceplane.environment import _gust_kernel as kernel
from spaceplane.environment.turbulence import load_turbulence_table
from spaceplane.errors import SpaceplaneError

__all__ = [
    "AXES",
    "MODELS",
    "MAX_ORDER",
    "SQRT2",
    "SQRT3",
    "FILTERS",
    "SOURCE",
    "GustFilters",
    "dimensionless_filter",
    "state_space",
    "rolling_gust_rms",
    "filter_psd",
    "gust_filter_parameters",
    "gust_noise",
    "simulate_gusts",
]

#: Gust axes in the order of the compiled code's state and outputs.
AXES = ("u", "v", "w", "p")
MODELS = ("dryden", "von-karman")
MAX_ORDER = kernel.MAX_ORDER
SQRT2, SQRT3 = math.sqrt(2.0), math.sqrt(3.0)
#: Dimensionless filters G(s^) = num / den, polynomials in s^ = s l / V (ascending powers).
FILTERS = {
    ("dryden", "u"): ((SQRT2,), (1.0, 1.0)),
    ("dryden", "v"): ((1.0, SQRT3), (1.0, 2.0, 1.0)),
    ("von-karman", "u"): ((SQRT2, 0.25 * SQRT2), (1.0, 1.357, 0.1987)),
    ("von-karman", "v"): ((1.0, 2.7478, 0.3398), (1.0, 2.9958, 1.9754, 0.1539)),
    ("rolling", "p"): ((SQRT2,), (1.0, 1.0)),
}
SOURCE = (
    "MIL-F-8785C §3.7.2 (spectra, scale lengths, Fig. 7 intensities); von Kármán rational "
    "approximations: MathWorks Aerospace Blockset, Von Karman Wind Turbulence Model (Continuous)"
)


@dataclass(frozen=True)
class GustFilters:
    """The shaping filters of one severity, form and set of axes, as the compiled step takes them.

    Attributes
    ----------
    table : ndarray (n, 7)
        Altitude [m], sigma_u, sigma_v, sigma_w [m/s], L_u, L_v, L_w [m].
    coef : ndarray (4, N_COEF)
        Per axis u, v, w, p: order, state offset, span, poles, Putzer matrices, P0, chol(P0), C0
        (layout in ``spaceplane.environment._gust_kernel``).
    n_states : int
        Size of a run's filter state and of each step's noise draw.
    model, axes, probability, span_m
        What was asked for.

    Examples
    --------
    >>> g = gust_filter_parameters("moderate", "von-karman", axes="w")
    >>> g.axes, g.probability, g.n_states                     # the von Karman w filter: third order
    (('w',), 0.001, 3)
    >>> g.table.shape[1]                                      # altitude, sigma_u, v, w, L_u, v, w
    7
    """

    table: np.ndarray
    coef: np.ndarray
    n_states: int
    model: str
    axes: tuple
    probability: float
    span_m: float


def _filter_key(model: str, axis: str):
    if axis == "p":
        return ("rolling", "p")
    return (model, "u" if axis == "u" else "v")


def dimensionless_filter(model: str, axis: str):
    """The filter G of one axis in controllable canonical form: (A0, B0, C0) in s^ = s l / V.

    Parameters
    ----------
    model : {"dryden", "von-karman"}
        Spectral form.
    axis : {"u", "v", "w", "p"}
        Gust axis.

    Examples
    --------
    >>> dimensionless_filter("dryden", "u")                      # G(s^) = sqrt(2) / (s^ + 1)
    (array([[-1.]]), array([1.]), array([1.41421356]))
    """
    num, den = (np.asarray(c, float) for c in FILTERS[_filter_key(model, axis)])
    n = den.size - 1
    lead = den[-1]
    A0 = np.zeros((n, n))
    A0[:-1, 1:] = np.eye(n - 1)
    A0[-1, :] = -den[:-1] / lead
    B0 = np.zeros(n)
    B0[-1] = 1.0 / lead
    C0 = np.zeros(n)
    C0[: num.size] = num
    return A0, B0, C0


def state_space(model: str, axis: str, V, scale_length, rms):
    """Continuous realisation (A, B, C, D) of one axis' shaping filter at speed V.

    Driven by white noise of unit intensity, its output has the MIL-F-8785C spectrum
    Phi(Omega) = rms^2 (l/pi) ``|G(i l Omega)|^2`` (see the module docstring): A = A0 V/l,
    B = B0 sqrt(V/l), C = rms C0, D = 0.

    Parameters
    ----------
    model, axis : str
        Spectral form and gust axis, as :func:`dimensionless_filter`.
    V : float
        Airspeed [m/s].
    scale_length : float
        Filter length l [m]: L_u, L_v, L_w, or 4b/pi for p.
    rms : float
        K: sigma_u, sigma_v, sigma_w [m/s], or sigma_p [rad/s] (:func:`rolling_gust_rms`).

    Examples
    --------
    >>> A, B, C, D = state_space("dryden", "u", 100.0, 500.0, 2.0)    # A = -V/l, B = sqrt(V/l), C = rms sqrt(2)
    >>> float(A[0, 0]), round(float(B[0, 0]) ** 2, 12), round(float(C[0, 0]), 6), float(D[0, 0])
    (-0.2, 0.2, 2.828427, 0.0)
    """
    A0, B0, C0 = dimensionless_filter(model, axis)
    rate = float(V) / float(scale_length)
    return A0 * rate, (B0 * math.sqrt(rate))[:, None], (float(rms) * C0)[None, :], np.zeros((1, 1))


def rolling_gust_rms(sigma_w, scale_length_w, span):
    """sigma_p [rad/s] of the MIL-F-8785C rolling gust: the integral of its spectrum over Omega.

    sigma_p^2 = (sigma_w^2 / L_w) 0.8 (pi L_w / (4 b))^(1/3) pi^2 / (8 b).

    Parameters
    ----------
    sigma_w : float or array_like
        Vertical rms intensity [m/s].
    scale_length_w : float or array_like
        L_w [m].
    span : float
        Wing span b [m].

    Examples
    --------
    >>> import math
    >>> sigma_w, L_w, b = 1.0, 500.0, 20.0
    >>> by_hand = math.sqrt(sigma_w**2 / L_w * 0.8 * (math.pi * L_w / (4 * b)) ** (1 / 3) * math.pi**2 / (8 * b))
    >>> round(float(rolling_gust_rms(sigma_w, L_w, b)), 6), bool(abs(rolling_gust_rms(sigma_w, L_w, b) - by_hand) < 1e-15)
    (0.016318, True)
    """
    return np.sqrt(
        np.asarray(sigma_w, float) ** 2
        / scale_length_w
        * 0.8
        * (np.pi * scale_length_w / (4.0 * span)) ** (1.0 / 3.0)
        * np.pi**2
        / (8.0 * span)
    )


def filter_psd(omega, model: str, axis: str, scale_length, rms):
    """One-sided spatial PSD of a filter's output, from its state-space form (not the spec formula).

    Phi(Omega) = V (1/pi) ``|C (i V Omega I - A)^-1 B|^2`` at V = 1 (the result does not depend on V).

    Parameters
    ----------
    omega : array_like
        Spatial frequency Omega [rad/m].
    model, axis : str
        Spectral form and gust axis, as :func:`dimensionless_filter`.
    scale_length : float
        Filter length l [m].
    rms : float
        K (see :func:`state_space`).

    Examples
    --------
    >>> import math
    >>> import numpy as np
    >>> omega, L, sigma = np.array([1e-4, 1e-2]), 500.0, 2.0
    >>> dryden = sigma**2 * 2 * L / math.pi / (1 + (L * omega) ** 2)     # MIL-F-8785C Dryden u spectrum
    >>> bool(np.allclose(filter_psd(omega, "dryden", "u", L, sigma), dryden))
    True
    """
    A, B, C, _ = state_space(model, axis, 1.0, scale_length, rms)
    om = np.atleast_1d(np.asarray(omega, float))
    eye = np.eye(A.shape[0])
    h = np.array([(C @ np.linalg.solve(1j * w * eye - A, B))[0, 0] for w in om])
    return np.abs(h) ** 2 / np.pi


def _real_poles(A0):
    """Eigenvalues of A0, real (all the MIL-F-8785C filters' are), descending, repeated ones made equal."""
    lam = np.linalg.eigvals(A0)
    if np.max(np.abs(lam.imag)) > 1e-6:
        raise ValueError("the gust filters have real poles")
    lam = np.sort(lam.real)[::-1]
    for i in range(1, lam.size):
        if abs(lam[i] - lam[i - 1]) < 1e-6:  # a double pole (Dryden v, w) comes back split by rounding
            lam[i - 1 : i + 1] = 0.5 * (lam[i - 1] + lam[i])
    return lam


def _altitude_grid(table):
    """Fig. 7's breakpoints above the blend, the blend's ends, and 256 geometric points below 1000 ft."""
    low = np.geomspace(table.low_min_m, table.low_upper_m, 256)
    high = table.altitude_m[table.altitude_m > table.blend_to_m]
    return np.unique(np.concatenate([low, [table.blend_to_m], high]))


def gust_filter_parameters(severity="light", model="dryden", axes="uvwp", span_m=None, table=None) -> GustFilters:
    """The arrays the compiled gust step needs, for a severity, a spectral form and a set of axes.

    Parameters
    ----------
    severity : str or float
        ``"light"``, ``"moderate"``, ``"severe"`` or a probability of exceedance (MIL-F-8785C Fig. 7).
    model : {"dryden", "von-karman"}
        Spectral form (scale lengths 1750 or 2500 ft above 2000 ft).
    axes : str or sequence of str
        Gust axes among ``"u", "v", "w", "p"``; the others give zero and carry no state.
    span_m : float, optional
        Wing span b [m]; required for the rolling gust p.
    table : TurbulenceTable, optional
        Default: the shipped MIL-F-8785C table.

    Returns
    -------
    GustFilters

    Examples
    --------
    >>> g = gust_filter_parameters("light", "dryden", axes="uvw")
    >>> g.axes, g.n_states, g.probability                        # first-order u, second-order v and w
    (('u', 'v', 'w'), 5, 0.01)
    """
    if model not in MODELS:
        raise SpaceplaneError(f"unknown continuous turbulence model {model!r}; use one of {', '.join(MODELS)}")
    axes = tuple(axes)
    bad = [a for a in axes if a not in AXES]
    if bad:
        raise SpaceplaneError(f"unknown gust axis {bad[0]!r}; use some of {', '.join(AXES)}")
    if "p" in axes and not (span_m is not None and float(span_m) > 0):
        raise SpaceplaneError("the rolling gust p needs the wing span (span_m > 0)")
    table = table or load_turbulence_table()
    alt = _altitude_grid(table)
    tab = np.column_stack([alt, *table.intensities(alt, severity), *table.scale_lengths(alt, model)])
    coef = np.zeros((4, kernel.N_COEF))
    n_states = 0
    for k, axis in enumerate(AXES):
        coef[k, kernel.C_OFFSET] = n_states
        coef[k, kernel.C_SPAN] = float(span_m or 0.0)
        if axis not in axes:
            continue
        A0, B0, C0 = dimensionless_filter(model, axis)
        n = A0.shape[0]
        lam = _real_poles(A0)
        P0 = linalg.solve_continuous_lyapunov(A0, -np.outer(B0, B0))
        m1 = A0 - lam[0] * np.eye(n)
        m2 = m1 @ (A0 - lam[1] * np.eye(n)) if n > 2 else np.zeros((n, n))
        coef[k, kernel.C_ORDER] = n
        coef[k, kernel.C_POLES : kernel.C_POLES + n] = lam
        for col, mat in (
            (kernel.C_PUTZER1, m1),
            (kernel.C_PUTZER2, m2),
            (kernel.C_COV, P0),
            (kernel.C_CHOL, np.linalg.cholesky(P0)),
        ):
            square = np.zeros((MAX_ORDER, MAX_ORDER))
            square[:n, :n] = mat
            coef[k, col : col + MAX_ORDER * MAX_ORDER] = square.ravel()
        coef[k, kernel.C_OUT : kernel.C_OUT + n] = C0
        n_states += n
    return GustFilters(
        table=np.ascontiguousarray(tab),
        coef=coef,
        n_states=int(n_states),
        model=model,
        axes=axes,
        probability=table.probability_of(severity),
        span_m=float(span_m or 0.0),
    )


def gust_noise(rng: np.random.Generator, n_steps: int, params: GustFilters) -> np.ndarray:
    """Standard normals for one run: row 0 starts the filters (``init_gusts``), row k+1 is step k.

    Drawn from the run's own Generator in step order: the same seed gives the same gusts whatever
    the batch or worker split.

    Parameters
    ----------
    rng : numpy.random.Generator
        The run's generator.
    n_steps : int
        Number of steps.
    params : GustFilters
        From :func:`gust_filter_parameters`.

    Examples
    --------
    >>> import numpy as np
    >>> g = gust_filter_parameters(axes="uvw")
    >>> z = gust_noise(np.random.default_rng(0), 3, g)
    >>> z.shape                                                  # start row + 3 steps, one draw per state
    (4, 5)
    >>> bool(np.array_equal(z, gust_noise(np.random.default_rng(0), 3, g)))
    True
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError("rng must be a numpy.random.Generator")
    return rng.standard_normal((int(n_steps) + 1, params.n_states))


def simulate_gusts(params: GustFilters, V, h, dt, rng: np.random.Generator) -> np.ndarray:
    """The gusts along a flight (V[k], h[k] over steps dt[k]) from the run's Generator.

    Returns (len(V) + 1, 4): u_g, v_g, w_g [m/s] and p_g [rad/s] at the start of each step, then at
    the end of the last.

    Parameters
    ----------
    params : GustFilters
        From :func:`gust_filter_parameters`.
    V, h, dt : array_like (n,)
        Airspeed [m/s], altitude [m] and step [s] of each step (broadcast).
    rng : numpy.random.Generator
        The run's generator.

    Examples
    --------
    >>> import numpy as np
    >>> g = gust_filter_parameters(axes="uvw")
    >>> gusts = simulate_gusts(g, 200.0, 1000.0, np.full(3, 0.01), np.random.default_rng(0))
    >>> gusts.shape, bool(np.all(gusts[:, 3] == 0.0))           # no rolling gust asked for
    ((4, 4), True)
    >>> again = simulate_gusts(g, 200.0, 1000.0, np.full(3, 0.01), np.random.default_rng(0))
    >>> bool(np.array_equal(gusts, again))                       # the same seed, the same gusts
    True
    """
    V, h, dt = (np.ascontiguousarray(a, dtype=float) for a in np.broadcast_arrays(V, h, dt))
    noise = gust_noise(rng, V.size, params)
    return kernel.fly_gusts(V.ravel(), h.ravel(), dt.ravel(), noise, params.table, params.coef)


# The compiled API (numba; call these from a kernel): see their docstrings.
init_gusts = kernel.init_gusts
advance_gusts = kernel.advance_gusts
advance_gusts_work = kernel.advance_gusts_work
gust_outputs = kernel.gust_outputs
