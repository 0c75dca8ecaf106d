"""The demand envelope's Mach bins follow the vehicle's flown range (not the NAL Spaceplane's 1.33-12)."""

from types import SimpleNamespace

import numpy as np
import pytest

from spaceplane.simulation.sixdof_ascent import DEMAND_BIN_WIDTH, SixDofSetup, prepare_sixdof, run_batch_sixdof


def _setup(mach_initial, mach_final):
    base = SimpleNamespace(initial=SimpleNamespace(mach=mach_initial), mach_final=mach_final)
    return SixDofSetup(base=base, model=None, schedule=None, K=None, cl=None, options={})


@pytest.mark.parametrize("m0, m1", [(1.33, 12.0), (1.33, 20.0), (0.8, 3.1), (2.0, 2.0)])
def test_bins_cover_the_flown_range(m0, m1):
    lo, w, n = _setup(m0, m1).demand_bins
    assert w == DEMAND_BIN_WIDTH
    assert lo <= m0 < lo + w  # the first bin holds the initial Mach number
    assert lo + (n - 1) * w <= m1 < lo + n * w  # the last the final one
    centres = _setup(m0, m1).demand_mach
    assert centres.shape == (n,) and np.allclose(np.diff(centres), w)


def test_a_run_fills_the_first_and_last_bins(nal):
    setup = prepare_sixdof(nal, turbulence="none", lateral=False)
    _, _, _, demand = run_batch_sixdof(setup, [np.random.default_rng(0)], record=False)
    lo, w, n = setup.demand_bins
    assert (lo, n) == (1.25, 44)
    assert demand.shape == (1, n, 6)
    assert demand[0, 0, 0] > 0 and demand[0, -1, 0] > 0  # the elevator command about its trim is never exactly zero
