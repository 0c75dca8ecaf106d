"""Report section: the 6-DOF ascent in turbulence with both loops and limited actuators (issue 15 item 6,
the paper's §7 future work)."""

from __future__ import annotations

import warnings

import numpy as np

from spaceplane.errors import SpaceplaneError
from spaceplane.kernels.closedloop import SUM_NAMES
from spaceplane.plots.sixdof import plot_demand_envelopes
from spaceplane.report.builder import Section
from spaceplane.report.html import esc, figure, fmt, table
from spaceplane.simulation.sixdof_ascent import DEMAND_BINS, prepare_sixdof, run_batch_sixdof

TITLE = "6-DOF ascent in turbulence (the paper's future work)"
#: The title for a vehicle without the paper's published data.
TITLE_OTHER = "6-DOF ascent in turbulence"
RUNS = 200
SEVERITIES = ("light", "moderate", "severe")
HIGH_MACH = 7.0


def campaign_statistics(setups, runs: int, seed: int) -> dict:
    """Monte Carlo of each prepared case: saturation and stability fractions and demand envelopes.

    Parameters
    ----------
    setups : Mapping[tuple, SixDofSetup]
        (gains, severity) -> setup.
    runs : int
        Runs per case (seeds ``seed .. seed + runs - 1``).
    seed : int
        First seed.
    """
    d0, ddm, nd = DEMAND_BINS
    centres = d0 + ddm * (np.arange(nd) + 0.5)
    out = {"mach": centres, "cases": {}}
    col = {k: SUM_NAMES.index(k) for k in SUM_NAMES}
    for key, setup in setups.items():
        rngs = [np.random.default_rng(seed + i) for i in range(runs)]
        summ, _, _, demand = run_batch_sixdof(setup, rngs, record=False, chunk=32)
        demand = np.where(demand > 0, demand, np.nan)
        sat = {s: summ[:, col[f"saturated_{s}"]] for s in ("elevator", "aileron", "rudder")}
        completed = summ[:, col["completed"]] > 0.5
        with warnings.catch_warnings():  # bins no run reached are NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            env = {s: (np.nanmedian(demand[:, :, j], 0), np.nanpercentile(demand[:, :, j], 95, 0),
                       np.nanmax(demand[:, :, j], 0)) for j, s in enumerate(("elevator", "aileron", "rudder"))}
        out["cases"][key] = {
            "p_saturated": {s: float(np.mean(f > 0)) for s, f in sat.items()},
            "mean_time_saturated": {s: float(np.mean(f)) for s, f in sat.items()},
            "p_unstable": float(np.mean(~completed)),
            "max_rudder_deg": float(np.max(summ[:, col["max_abs_rudder_deg"]])),
            "max_aileron_deg": float(np.max(summ[:, col["max_abs_aileron_deg"]])),
            "max_beta_deg": float(np.max(summ[:, col["max_abs_beta_deg"]])),
            "max_phi_deg": float(np.max(summ[:, col["max_abs_phi_deg"]])),
            "envelope": env,
            "limits_deg": setup.limits_deg,
        }
    return out


def _verdict(stats, high_mach):
    """The plain answer to §7 from the campaign numbers."""
    mach = stats["mach"]
    hi = mach >= high_mach
    worst = 0.0
    worst_case = None
    for key, c in stats["cases"].items():
        lim = c["limits_deg"]["rudder"][0]
        peak = float(np.nanmax(c["envelope"]["rudder"][2][hi])) if np.any(np.isfinite(c["envelope"]["rudder"][2][hi])) \
            else 0.0
        if peak / lim >= worst:
            worst, worst_case = peak / lim, key
    sat = max(c["p_saturated"]["rudder"] for c in stats["cases"].values())
    unstable = max(c["p_unstable"] for c in stats["cases"].values())
    unreached = [key for key, c in stats["cases"].items() if not np.any(np.isfinite(c["envelope"]["rudder"][2][hi]))]
    sufficient = worst < 1.0 and unstable == 0.0 and not unreached
    return sufficient, worst, worst_case, sat, unstable, unreached


def build(ctx):
    v = ctx.vehicle
    try:
        setups = {}
        schedules = {}
        for gains in ("step1", "step2"):
            for sev in SEVERITIES:
                setups[(gains, sev)] = prepare_sixdof(v, gains=gains, turbulence="dryden", severity=sev,
                                                      schedule=schedules.get(gains))
                schedules[gains] = setups[(gains, sev)].schedule
    except SpaceplaneError as exc:
        return Section(id="sixdof", title=TITLE if ctx.has_paper else TITLE_OTHER,
                       html=f"<p>No 6-DOF ascent for this vehicle: {esc(exc)}.</p>")
    stats = campaign_statistics(setups, RUNS, ctx.seed)
    mach = stats["mach"]
    figs = []
    for surface in ("rudder", "aileron"):
        for gains in ("step1", "step2"):
            env = {sev: stats["cases"][(gains, sev)]["envelope"][surface] for sev in SEVERITIES}
            lim = stats["cases"][(gains, SEVERITIES[0])]["limits_deg"][surface][0]
            figs.append((ctx.save_figure(f"sixdof_{surface}_{gains}", plot_demand_envelopes(
                mach, env, lim, surface, f"{surface.capitalize()} demand along the ascent, {gains} gains, "
                f"Dryden turbulence, {RUNS} runs per severity")),
                f"{surface.capitalize()} command against its ±{lim:g}° limit, {gains}: 95th percentile and maximum "
                "of the largest |command| in each 0.25-Mach bin"))
    ctx.write_json("data/sixdof.json", {"runs_per_case": RUNS, "mach": mach.tolist(), "cases": [
        {"gains": g, "severity": s, **{k: val for k, val in c.items() if k not in ("envelope", "limits_deg")},
         "limits_deg": {k: list(x) for k, x in c["limits_deg"].items()},
         "envelope_p95_deg": {k: e[1].tolist() for k, e in c["envelope"].items()}}
        for (g, s), c in stats["cases"].items()]})
    acts = "; ".join(f"{k}: lag {a.time_constant_s * 1e3:g} ms, ±{a.position_limit_deg:g}°, "
                     f"{a.rate_limit_deg_per_s:g}°/s" for k, a in v.actuators.items())
    html = [f"<p>The paper's §7 asks for “a complete six degree of freedom simulation of Spaceplane ascent in "
            "disturbed atmosphere” and whether the yaw-axis control is effective enough at high Mach numbers. "
            "Here the nonlinear 6-DOF model (Table 1 polar, Table A.2 derivatives interpolated in Mach, spherical "
            "Earth) flies the ascent from Mach 1.33 to the final Mach number with the Q controller of App. 3, "
            "the pitch loop K1, K2 and the lateral loops K3–K6 scheduled in Mach, first-order actuators with "
            f"position and rate limits ({esc(acts)}; the vehicle file's [actuators]) and MIL-F-8785C Dryden gusts "
            f"in u, v, w and p. {RUNS} seeds per case; `spaceplane simulate --dof 6` flies one.</p>",
            "".join(figure(f, c) for f, c in figs)]
    rows = []
    for (g, s), c in stats["cases"].items():
        rows.append([g, s, fmt(100 * c["p_saturated"]["elevator"], 3), fmt(100 * c["p_saturated"]["aileron"], 3),
                     fmt(100 * c["p_saturated"]["rudder"], 3), fmt(100 * c["mean_time_saturated"]["rudder"], 3),
                     fmt(100 * c["p_unstable"], 3), fmt(c["max_rudder_deg"], 3), fmt(c["max_aileron_deg"], 3),
                     fmt(c["max_beta_deg"], 3), fmt(c["max_phi_deg"], 3)])
    html.append(table(["gains", "severity", "P(elevator sat.) [%]", "P(aileron sat.) [%]", "P(rudder sat.) [%]",
                       "rudder time at limit [%]", "P(lost) [%]", "max |rudder| [deg]", "max |aileron| [deg]",
                       "max |β| [deg]", "max |Φ| [deg]"], rows, left_columns=2))
    sufficient, worst, case, sat, unstable, unreached = _verdict(stats, HIGH_MACH)
    answer = "sufficient" if sufficient else "not sufficient"
    missing = ""
    if unreached:
        missing = (" No run of the " + esc(", ".join(f"{g}/{s}" for g, s in unreached)) + " case(s) reaches Mach "
                   f"{HIGH_MACH:g}: the lateral motion is lost lower in the climb.")
    html.append(f"<p><b>The answer to §7.</b> With the stated actuator limits the yaw-axis control is {answer} at "
                f"Mach ≥ {HIGH_MACH:g}: the largest rudder command there, over the runs that get there, "
                f"is {100 * worst:.0f} % of the rudder's position limit ({esc(case[0])} gains, {esc(case[1])} "
                f"turbulence).{missing} At most {100 * sat:.1f} % of the runs of a case touch a rudder position or rate limit "
                f"anywhere along the ascent, and {100 * unstable:.1f} % lose stability (a run is lost when α departs "
                "from α_c by 1 rad, |q| exceeds 10 rad/s, |β| 0.5 rad or |Φ| 80°, or the final Mach number is not "
                "reached). A saturated step is one where the command is beyond the position limit or the rate is "
                "at its limit. MIL-F-8785C's intensities fall with altitude (the light curve is zero above 45 000 ft, "
                "13.7 km), so the high-Mach part of the climb sees the moderate and severe gusts only.</p>")
    return Section(id="sixdof", title=TITLE if ctx.has_paper else TITLE_OTHER, html="\n".join(html))
