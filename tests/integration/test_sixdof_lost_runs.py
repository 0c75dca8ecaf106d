"""Where and why a 6-DOF run is lost, as the closed-loop kernel records it (issue 15: the summary's
``lost_cause`` and ``final_mach``), checked against the run's own time history.

Forced losses: the lateral loops switched off (K3-K6 = 0) in severe Dryden turbulence must lose the
roll axis; an initial bank or sideslip beyond its threshold is lost at the first step; a time limit
shorter than the climb stops on "time". Every step is recorded, so the history's last row is the
step the kernel stopped at.
"""

import dataclasses

import numpy as np
import pytest

from spaceplane.kernels import closedloop as ck
from spaceplane.kernels import rigidbody as rb
from spaceplane.simulation import sixdof_ascent as sa
from spaceplane.simulation.seeds import run_seed
from spaceplane.simulation.yaw_axis import campaign_statistics

DT = sa.DEFAULT_DT_S
COL = {k: i for i, k in enumerate(ck.SUM_NAMES)}


@pytest.fixture(scope="module")
def severe(nal):
    return sa.prepare_sixdof(nal, gains="step1", turbulence="dryden", severity="severe", dt=DT, record_dt=DT)


def _fly(setup, seeds):
    summary, hist, n_rec, _ = sa.run_batch_sixdof(setup, [np.random.default_rng(s) for s in seeds])
    return summary, [hist[i, : n_rec[i]] for i in range(len(seeds))]


def test_no_lateral_loops_in_severe_turbulence_is_lost_on_the_bank_angle(severe):
    K = severe.K.copy()
    K[:, 2:] = 0.0  # K3..K6: no aileron, no rudder feedback
    summary, hists = _fly(dataclasses.replace(severe, K=K), range(4))
    h = {k: i for i, k in enumerate(ck.REC_NAMES)}
    for s, rows in zip(summary, hists):
        assert ck.LOST_CAUSES[int(s[COL["lost_cause"]])] == "phi" and s[COL["completed"]] == 0.0
        last, before = rows[-1], rows[:-1]
        # the step the kernel stopped at: its time and Mach are the summary's, |Phi| is at the threshold
        assert last[h["time_s"]] == s[COL["final_time_s"]] and last[h["mach"]] == s[COL["final_mach"]]
        assert s[COL["final_mach"]] < severe.base.mach_final
        assert abs(last[h["phi_deg"]]) >= np.degrees(ck.LOST_PHI_RAD) * (1 - 1e-12)
        assert abs(last[h["beta_deg"]]) < np.degrees(ck.LOST_BETA_RAD)  # not lost on beta first
        assert np.all(np.abs(before[:, h["phi_deg"]]) < np.degrees(ck.LOST_PHI_RAD))  # reached there, not before
        assert s[COL["max_abs_phi_deg"]] >= abs(last[h["phi_deg"]])
    # the result keys of simulate --dof 6 --json name it
    r = sa.result_from_rows(severe, summary[0], hists[0], np.zeros((1, 3)), 0)
    assert r.summary()["lost_by"] == "phi" and not r.stable


@pytest.mark.parametrize("slot, value, cause", [("phi", 1.5, "phi"), ("beta", 0.6, "beta")])
def test_an_initial_state_beyond_a_threshold_is_lost_at_the_first_step(severe, monkeypatch, slot, value, cause):
    x0 = sa.initial_state(severe)
    if slot == "phi":  # a bank about the body x axis: q' = q (cos Phi/2, sin Phi/2, 0, 0)
        e = x0[rb.I_Q0 : rb.I_Q3 + 1].copy()
        c, s = np.cos(value / 2), np.sin(value / 2)
        x0[rb.I_Q0 : rb.I_Q3 + 1] = [c * e[0] - s * e[1], c * e[1] + s * e[0], c * e[2] + s * e[3], c * e[3] - s * e[2]]
    else:  # sideslip: v = V sin(beta), the speed kept
        V = np.linalg.norm(x0[[rb.I_U, rb.I_V, rb.I_W]])
        x0[rb.I_V] = V * np.sin(value)
        x0[[rb.I_U, rb.I_W]] *= np.sqrt(V * V - x0[rb.I_V] ** 2) / np.linalg.norm(x0[[rb.I_U, rb.I_W]])
    monkeypatch.setattr(sa, "initial_state", lambda setup: x0)
    summary, hists = _fly(severe, [0])
    s = summary[0]
    assert ck.LOST_CAUSES[int(s[COL["lost_cause"]])] == cause
    assert s[COL["final_time_s"]] == 0.0 and s[COL["n_steps"]] == 0 and len(hists[0]) == 1
    assert s[COL["final_mach"]] == pytest.approx(severe.base.initial.mach, rel=1e-9)


def test_a_time_limit_before_the_final_mach_is_recorded_as_time(severe):
    short = dataclasses.replace(severe, base=dataclasses.replace(severe.base, t_max=2.0))
    s = _fly(short, [0])[0][0]
    assert ck.LOST_CAUSES[int(s[COL["lost_cause"]])] == "time" and s[COL["completed"]] == 0.0
    assert s[COL["final_time_s"]] == pytest.approx(2.0, abs=DT) and s[COL["final_mach"]] < severe.base.mach_final


def test_a_completed_run_is_not_lost(nal):
    setup = sa.prepare_sixdof(nal, gains="step1", turbulence="none")
    r = sa.simulate_sixdof(nal, seed=0, setup=setup)
    assert r.stable and r.summary_values["lost_cause"] == ck.LOST_NONE and r.summary()["lost_by"] is None
    assert r.summary()["final_mach"] == setup.base.mach_final


def test_campaign_statistics_report_where_and_why_the_runs_are_lost(severe):
    runs, seed = 6, 11
    c = campaign_statistics({("step1", "severe"): severe}, runs, seed)["cases"][("step1", "severe")]
    summary, _ = _fly(
        severe, [int(s) for s in run_seed(seed, range(runs))]
    )  # run i: run_seed(seed, i), as simulate --run i
    cause = summary[:, COL["lost_cause"]].astype(int)
    lost = cause > 0
    assert lost.any()  # severe Dryden gusts lose step-1 runs (docs/sixdof.md)
    assert c["lost"]["runs"] == lost.sum() and c["p_unstable"] == np.mean(lost)
    assert c["lost"]["by"] == {name: int(np.sum(cause == k)) for k, name in enumerate(ck.LOST_CAUSES) if k}
    assert np.array_equal(c["lost_mach"], summary[lost, COL["final_mach"]])
    assert c["lost"]["mach"]["min"] == np.min(summary[lost, COL["final_mach"]])
