"""Mode classification from eigenvectors (not magnitudes), §4.2 numbers, and the mode map."""

import math

import numpy as np
import pytest

from spaceplane.dynamics.linearize import LATERAL_STATES, LONGITUDINAL_STATES, LinearModel
from spaceplane.dynamics.modes import Mode, analyse_modes, classify_modes, mode_map


def _model(A, states):
    n = len(states)
    return LinearModel(
        A=A,
        B=np.zeros((n, 1)),
        state_names=states,
        state_units=("-",) * n,
        input_names=("x",),
        input_units=("-",),
        drift=np.zeros(n),
        name="sub",
    )


def _block(lam):
    """A real 2x2 block with eigenvalues lam, conj(lam) (or lam as a pair of reals)."""
    if isinstance(lam, tuple):
        return np.array([[lam[0], 1.0], [0.0, lam[1]]])
    return np.array([[lam.real, lam.imag], [-lam.imag, lam.real]])


def test_classification_follows_states_not_magnitudes():
    """An (alpha, q) oscillation slower than the (u, theta) one is still the short period."""
    A = np.zeros((4, 4))
    A[:2, :2] = _block(complex(-0.01, 0.02))  # alpha, q
    A[2:, 2:] = _block(complex(-2.0, 3.0))  # u, theta
    A[0, 2] = 1e-3  # weak coupling
    modes = classify_modes(_model(A, LONGITUDINAL_STATES))
    assert modes["short_period"].eigenvalues[0] == pytest.approx(complex(-0.01, 0.02), abs=1e-3)
    assert modes["phugoid"].eigenvalues[0] == pytest.approx(complex(-2.0, 3.0), abs=1e-3)


def test_classification_is_invariant_to_state_scaling(nal):
    """Participation factors do not change under a change of units (similarity transform)."""
    sp = analyse_modes(nal, [7.1])[0]
    lon = sp.model.longitudinal()
    T = np.diag([1.0, 1.0, 1e-3, 1.0])  # u in km/s instead of m/s
    scaled = _model(T @ lon.A @ np.linalg.inv(T), LONGITUDINAL_STATES)
    again = classify_modes(scaled)
    for name in ("short_period", "phugoid"):
        np.testing.assert_allclose(
            sorted(z.real for z in again[name].eigenvalues),
            sorted(z.real for z in sp.modes[name].eigenvalues),
            rtol=1e-8,
        )


def test_split_short_period_and_dutch_roll_are_found(nal):
    """Mach 7.1: four real lateral roots and a real short-period pair, each assigned by its eigenvectors."""
    s = analyse_modes(nal, [7.1])[0]
    sp, dr, roll, spiral = s.short_period, s.dutch_roll, s.roll, s.spiral
    assert not sp.oscillatory and len(sp.eigenvalues) == 2 and s.phugoid.oscillatory
    assert sp.participation["alpha"] + sp.participation["q"] > 0.9
    assert not dr.oscillatory and dr.participation["beta"] + dr.participation["r"] > 0.8
    assert roll.participation["p"] > 0.8 and spiral.participation["phi"] > 0.7
    lam = sorted([z.real for z in dr.eigenvalues] + [roll.eigenvalues[0].real, spiral.eigenvalues[0].real])
    np.testing.assert_allclose(lam, sorted(np.linalg.eigvals(s.model.lateral().A).real), rtol=1e-10)


def test_eigenvectors_are_right_and_left(nal):
    s = analyse_modes(nal, [2.0])[0]
    A = s.model.longitudinal().A
    m = s.short_period
    for j, lam in enumerate(m.eigenvalues):
        np.testing.assert_allclose(A @ m.right_vectors[:, j], lam * m.right_vectors[:, j], atol=1e-12)
        np.testing.assert_allclose(m.left_vectors[j] @ A, lam * m.left_vectors[j], atol=1e-10)
        assert m.left_vectors[j] @ m.right_vectors[:, j] == pytest.approx(1.0)


def test_section_4_2_numbers():
    pair = Mode("x", (complex(-1, 2), complex(-1, -2)))
    assert pair.omega_n == pytest.approx(math.sqrt(5)) and pair.zeta == pytest.approx(1 / math.sqrt(5))
    assert pair.oscillatory and pair.stable and pair.time_constant_s == ()
    real = Mode("y", (complex(-0.5, 0), complex(0.25, 0)))
    assert real.time_constant_s == pytest.approx((2.0, -4.0))  # tau = -1/lambda, positive = convergent
    assert real.time_to_double_s[0] is None and real.time_to_double_s[1] == pytest.approx(math.log(2) / 0.25)
    assert real.time_to_half_s[1] is None and real.time_to_half_s[0] == pytest.approx(math.log(2) / 0.5)
    assert not real.stable and math.isnan(real.omega_n)
    d = real.to_dict()
    assert d["eigenvalues"] == [[-0.5, 0.0], [0.25, 0.0]] and set(d) == {
        "eigenvalues",
        "time_constant_s",
        "time_to_half_s",
        "time_to_double_s",
        "stable",
    }
    assert set(pair.to_dict()) == {"eigenvalues", "omega_n", "zeta", "stable"}


def test_merged_roll_and_spiral_are_flagged():
    """A lateral model whose roll and spiral form a complex pair (lateral phugoid)."""
    A = np.zeros((4, 4))
    A = np.zeros((4, 4))
    # states (beta, p, r, phi): dutch roll in (beta, r), a slow oscillation in (p, phi)
    A[np.ix_([0, 2], [0, 2])] = _block(complex(-0.3, 2.0))
    A[np.ix_([1, 3], [1, 3])] = _block(complex(-0.05, 0.1))
    modes = classify_modes(_model(A, LATERAL_STATES))
    assert modes["roll"].coupled and modes["spiral"].coupled
    assert not modes["dutch_roll"].coupled and "coupled" not in modes["dutch_roll"].to_dict()  # its docstring
    assert modes["dutch_roll"].eigenvalues[0] == pytest.approx(complex(-0.3, 2.0))
    assert modes["roll"].eigenvalues[0] == pytest.approx(complex(-0.05, 0.1))


def test_mode_map_along_the_ascent(nal, nal_ascent):
    mm = mode_map(nal, np.linspace(1.5, 12, 200), reference="trajectory", ascent=nal_ascent)
    assert mm.mach.size == 200 and all(v.shape[0] == 200 for v in mm.eigenvalues.values())
    # the map agrees with point-by-point analysis on the same trajectory
    pts = analyse_modes(nal, [mm.mach[37]], reference="trajectory", ascent=nal_ascent)[0]
    np.testing.assert_allclose(mm.eigenvalues["short_period"][37], pts.short_period.eigenvalues, rtol=1e-12)
    # the short period becomes unstable between the paper's Mach 3 and 4 points, and stays so
    ((start, end),) = mm.unstable_intervals("short_period")
    assert 3.0 < start < 4.0 and end == 12.0
    # the dutch roll ends non-oscillatory between Mach 4 and 7.1, up to Mach 12
    assert 4.0 < mm.non_oscillatory_intervals("dutch_roll")[-1][0] < 7.1
    assert mm.non_oscillatory_intervals("dutch_roll")[-1][1] == 12.0
    # away from the Cn_beta sign change the roll stays stable
    away = (mm.mach < 5.0) | (mm.mach > 7.0)
    assert (mm.max_real("roll")[away] < 0).all() and (mm.max_real("phugoid") < 0).all()
    s = mm.summary()
    assert set(s) == {"short_period", "phugoid", "dutch_roll", "roll", "spiral", "roll_spiral_coupled"}
    assert mm.to_csv().count("\n") == 201


def test_only_roll_and_spiral_carry_the_coupled_flag_along_the_ascent(nal, nal_ascent):
    """Issue 14: between Mach 5.25 and 6.2 roll and spiral form a complex pair; the dutch roll there
    is its own mode and must not say ``coupled``."""
    mm = mode_map(nal, np.linspace(5.0, 6.5, 31), reference="trajectory", ascent=nal_ascent)
    assert mm.coupled.any()
    machs = mm.mach[mm.coupled]
    for p in analyse_modes(nal, machs, reference="trajectory", ascent=nal_ascent):
        assert p.roll.coupled and p.spiral.coupled and not p.dutch_roll.coupled
        assert p.to_dict()["modes"]["dutch_roll"].get("coupled") is None


def test_a_longitudinal_only_vehicle_with_an_ascent_gets_a_longitudinal_mode_map(tmp_path):
    """A copy of the NAL Spaceplane without lateral derivatives still flies its ascent: its mode map
    and its answer show the longitudinal modes alone (its lateral roots are only kinematics)."""
    import dataclasses

    from spaceplane.report.builder import ReportContext
    from spaceplane.report.sections import modes as section
    from spaceplane.vehicles import load_vehicle

    nal = load_vehicle()
    tables = {}
    for config, t in nal.derivatives.items():
        cols = {k: (np.zeros_like(c) if k.startswith(("CY_", "Cl_", "Cn_")) else c) for k, c in t.columns.items()}
        tables[config] = dataclasses.replace(t, columns=cols)
    v = dataclasses.replace(nal, derivatives=tables)
    assert "lateral" in v.absent_axes("clean") and not v.missing("ascent", "polar", "engine")
    s = section.build(ReportContext(vehicle=v, out=tmp_path, quick=True))
    panels = (tmp_path / "figures" / "mode_map.csv").read_text()
    assert "longitudinal modes" in panels and "lateral modes" not in panels
    full = section.build(ReportContext(vehicle=nal, out=tmp_path / "nal", quick=True))
    assert "dutch roll" in full.answer[1] and "spiral" in full.answer[1]  # the NAL's own: unstable at high Mach
    assert "dutch roll" not in s.answer[1] and "spiral" not in s.answer[1]
    assert "Mode map: every longitudinal mode" in s.html
