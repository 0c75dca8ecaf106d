"""§6's point mass as printed against the consistent split (``point_mass="perturbed"|"reference"``).

A gust's first effect on the flight path, read off the §6 kernel's right-hand side at the initial
state (every perturbation zero) for a small disturbing angle of attack eps (central difference):

* eq (35) alone turns the flight path at -c_alpha eps (nu = nu0 + d_theta - d_alpha, eq 43, with
  d_theta' = d_q = 0 and d_alpha' = c_alpha eps);
* eqs (38)-(39) as printed, with the airloads at alpha* = alpha + eps (eq 42), add
  Q S C_L,alpha / (m V) eps to nu0' -- the same lift again -- and -Q S C_D,alpha / m eps to V0'
  (the drag slope along the flight path, without the lift's tilt with the relative wind, which
  eq (35)'s C_x,alpha carries);
* the reference split flies the point mass at alpha_c and the reference state (V0, nu0): the gust
  acts through eq (35) only.
"""

import numpy as np
import pytest

from spaceplane.simulation import _kernel as k
from spaceplane.simulation.ascent import batch_inputs, prepare

EPS = 1e-5


def _response(setup):
    """(d nu'/d eps, d V0'/d eps, d nu0'/d eps, c, mach, state) at the initial state."""
    runs, _ = batch_inputs(setup, [np.random.default_rng(0)], record=False)
    y = runs.y0[0].copy()
    A, b, c, K = np.zeros((4, 4)), np.zeros(4), np.zeros(4), np.zeros(2)
    aux = np.zeros(8)
    k._rates(0.0, y, 0.0, 0, A, b, c, K, setup.model, runs, np.zeros(k.N_STATE), aux)
    mach = aux[0]
    k._schedule(0, runs, setup.model.design_mach, mach, A, b, c, K)
    up, dn = np.zeros(k.N_STATE), np.zeros(k.N_STATE)
    k._rates(0.0, y, EPS, 0, A, b, c, K, setup.model, runs, up, aux)
    k._rates(0.0, y, -EPS, 0, A, b, c, K, setup.model, runs, dn, aux)
    d = (up - dn) / (2 * EPS)
    nu_rate = d[1] + d[8] - d[5]  # eq (43)
    return nu_rate, d[0], d[1], c, mach, y, aux


@pytest.fixture(scope="module")
def responses(nal):
    return {pm: _response(prepare(nal, turbulence="paper", point_mass=pm)) for pm in ("perturbed", "reference")}


def test_the_reference_split_counts_a_gust_once(responses):
    nu_rate, v0_rate, nu0_rate, c, *_ = responses["reference"]
    assert nu0_rate == 0.0 and v0_rate == 0.0
    assert nu_rate == pytest.approx(-c[0], rel=1e-9)


def test_the_printed_point_mass_counts_the_gust_lift_twice_and_its_drag_untilted(nal, responses):
    nu_rate, v0_rate, nu0_rate, c, mach, y, aux = responses["perturbed"]
    V, m, Q, alpha = aux[6], y[2], aux[4], aux[1]
    S = nal.geometry.reference_area_m2
    polar = nal.polar
    M = max(mach, float(np.min(polar.mach)))  # the kernel holds the polar below its first Mach number
    cl_a = polar.lift_slope_per_rad(np.degrees(alpha), M)
    cd_a = polar.drag_slope_per_rad(np.degrees(alpha), M)
    assert nu0_rate == pytest.approx(Q * S * cl_a / (m * V), rel=1e-6)
    assert nu_rate == pytest.approx(-c[0] + nu0_rate, rel=1e-9)
    # the second count is the same lift: the polar's slope at the flight point against eq (35)'s
    # (Table A.2's C_L,alpha at the first design point, with that point's V and mass)
    assert nu0_rate / -c[0] == pytest.approx(1.0, abs=0.2)
    assert v0_rate == pytest.approx(-Q * S * cd_a / m, rel=1e-6)
