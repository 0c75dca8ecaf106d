"""The rigid body's atmosphere slopes (the closed loop's Mach and Q rates) against a central
difference of the same cubic-Hermite atmosphere."""

import numpy as np
import pytest

from spaceplane.dynamics.modes import reference_conditions
from spaceplane.dynamics.sixdof import sixdof_model
from spaceplane.kernels import rigidbody as rb


@pytest.mark.parametrize("mach", [2.0, 7.1])
def test_slopes_are_the_derivative_of_the_interpolant(nal, mach):
    model = sixdof_model(nal, reference_conditions(nal, [mach])[0])
    par, atm = model.par, model.atm
    for h in (0.0, 3057.0, 11000.0, 24321.7, 30000.0, 2e5):
        rho, _ = rb.atmosphere(atm, par, h)
        d = 1e-3
        up, dn = rb.atmosphere(atm, par, h + d), rb.atmosphere(atm, par, h - d)
        rho_h, a_h = rb.atmosphere_slopes(atm, par, h, rho)
        assert rho_h == pytest.approx((up[0] - dn[0]) / (2 * d), rel=1e-6, abs=1e-14), h
        assert a_h == pytest.approx((up[1] - dn[1]) / (2 * d), rel=1e-5, abs=1e-9), h
    assert rho_h < 0 or np.isclose(rho_h, 0)
