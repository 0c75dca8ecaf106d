"""The report's answer to §7 (yaw-axis control sufficient at high Mach?) from synthetic campaign
summaries: each condition of the verdict switched on alone, for limits that are not the defaults."""

import numpy as np
import pytest

from spaceplane.kernels.closedloop import LOST_CAUSES
from spaceplane.simulation.yaw_axis import high_mach, loss_statistics, yaw_verdict

MACH = 1.0 + 0.25 * (np.arange(44) + 0.5)  # the kernel's demand bins (DEMAND_BINS)
RUNS = 4
LIMITS = {"elevator": (15.0, 30.0), "aileron": (12.0, 25.0), "rudder": (8.0, 10.0)}  # not the defaults


def _case(rudder_peak_deg=2.0, aileron_peak_deg=1.0, top_mach=12.0, lost=0.0, lost_phi=0.0, lost_at=3.0):
    reached = MACH <= top_mach
    env = {}
    for surface, peak in (("elevator", 0.5), ("aileron", aileron_peak_deg), ("rudder", rudder_peak_deg)):
        mx = np.where(reached, peak, np.nan)
        env[surface] = (0.5 * mx, 0.9 * mx, mx)
    # the runs' causes: the first lost_phi of them on Phi, the rest of the lost ones on alpha, lost at lost_at
    n_lost, n_phi = round(lost * RUNS), round(lost_phi * RUNS)
    cause = np.array(
        [LOST_CAUSES.index("phi")] * n_phi + [LOST_CAUSES.index("alpha")] * (n_lost - n_phi) + [0] * (RUNS - n_lost)
    )
    return {
        "envelope": env,
        "saturated_bins": np.zeros((RUNS, MACH.size, 3), bool),
        "limits_deg": LIMITS,
        "p_unstable": lost,
        "lost": loss_statistics(np.where(cause > 0, lost_at, 12.0), cause),
        "lost_mach": np.full(n_lost, lost_at),
        "lost_cause": cause[:n_lost],
        "mach_range": (1.5, 10.0),
    }


def _stats(**changes):
    cases = {(g, s): _case() for g in ("step1", "step2") for s in ("light", "moderate", "severe")}
    cases[("step2", "severe")] = _case(**changes)
    return {"mach": MACH, "cases": cases}


def test_high_mach_is_the_upper_half_of_the_flown_range():
    assert high_mach(_stats()) == pytest.approx(1.5 + 0.5 * 8.5)


def test_comfortable_margins_are_sufficient():
    v = yaw_verdict(_stats(), 5.75)
    assert v["sufficient"] and v["reasons"] == []
    assert v["rudder"]["peak_ratio"] == pytest.approx(2.0 / 8.0)
    assert v["aileron"]["peak_ratio"] == pytest.approx(1.0 / 12.0)


def test_rudder_at_its_position_limit_at_high_mach_is_not_sufficient():
    v = yaw_verdict(_stats(rudder_peak_deg=8.0), 5.75)
    assert not v["sufficient"]
    assert v["rudder"]["peak_ratio"] == pytest.approx(1.0) and v["rudder"]["peak_case"] == ("step2", "severe")
    # the same demand against a larger limit is fine: the verdict reads the limit, not a number
    stats = _stats(rudder_peak_deg=8.0)
    for c in stats["cases"].values():
        c["limits_deg"] = {**LIMITS, "rudder": (27.0, 14.0)}
    assert yaw_verdict(stats, 5.75)["sufficient"]


def test_saturation_below_high_mach_only_does_not_count():
    stats = _stats()
    c = stats["cases"][("step1", "moderate")]
    c["saturated_bins"][1, MACH < 5.75, 2] = True
    c["envelope"]["rudder"][2][MACH < 3.0] = 50.0
    assert yaw_verdict(stats, 5.75)["sufficient"]
    c["saturated_bins"][1, MACH >= 11.0, 2] = True  # a rate limit at high Mach: one run of four
    v = yaw_verdict(stats, 5.75)
    assert not v["sufficient"] and v["rudder"]["p_saturated"] == pytest.approx(1 / RUNS)


def test_aileron_saturation_is_reported_but_is_not_the_yaw_axis():
    stats = _stats(aileron_peak_deg=20.0)
    stats["cases"][("step2", "severe")]["saturated_bins"][:, MACH >= 6.0, 1] = True
    v = yaw_verdict(stats, 5.75)
    assert v["sufficient"]
    assert v["aileron"]["peak_ratio"] == pytest.approx(20.0 / 12.0) and v["aileron"]["p_saturated"] == 1.0


def test_a_run_lost_at_high_mach_is_not_sufficient():
    v = yaw_verdict(_stats(lost=0.25, lost_phi=0.25, lost_at=11.0), 5.75)
    assert not v["sufficient"] and v["p_lost"] == v["p_lost_high"] == 0.25 and v["caveats"] == []
    assert "(25.0 % on |Φ|), from Mach 11 (median 11," in v["reasons"][0]
    v = yaw_verdict(_stats(lost=0.75, lost_phi=0.25, lost_at=11.0), 5.75)  # each cause as a share of the runs
    assert "(50.0 % on |α − α_c|, 25.0 % on |Φ|)" in v["reasons"][0]  # in the order of LOST_CAUSES


def test_runs_lost_before_high_mach_qualify_the_answer_without_deciding_it():
    v = yaw_verdict(_stats(lost=0.25, lost_phi=0.25, lost_at=3.0), 5.75)
    assert v["sufficient"] and v["reasons"] == [] and v["p_lost"] == 0.25 and v["p_lost_high"] == 0.0
    assert "(25.0 % on |Φ|), from Mach 3 (median 3," in v["caveats"][0] and "before Mach 5.75" in v["caveats"][0]


def test_no_run_reaching_high_mach_is_not_sufficient():
    v = yaw_verdict(_stats(top_mach=4.0, lost=1.0), 5.75)
    assert not v["sufficient"] and v["unreached"] == [("step2", "severe")]


def test_a_rudder_never_commanded_still_reaches_high_mach(nal):
    """Without gusts over the non-rotating Earth the symmetric ascent never commands the rudder: its
    envelope is zero (not 'no run there') in every bin the runs fly through, and the verdict is the
    criteria's, not 'no run reaches high Mach'."""
    from spaceplane.simulation.sixdof_ascent import prepare_sixdof
    from spaceplane.simulation.yaw_axis import campaign_statistics

    setup = prepare_sixdof(nal, gains="step1", turbulence="none")
    stats = campaign_statistics({("step1", "none"): setup}, 1, 0)
    case = stats["cases"][("step1", "none")]
    peak = np.asarray(case["envelope"]["rudder"][2])
    flown = stats["mach"] - 0.5 * (stats["mach"][1] - stats["mach"][0]) <= setup.base.mach_final
    assert np.all(peak[flown] == 0.0) and not np.any(np.isnan(peak[flown]))
    vd = yaw_verdict(stats, high_mach(stats))
    assert vd["sufficient"] and not vd["unreached"] and vd["rudder"]["peak_ratio"] == 0.0
