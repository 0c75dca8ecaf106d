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
#: "High Mach numbers" of §7: the upper half of the vehicle's flown Mach range (the NAL Spaceplane,
#: 1.33 to 12: Mach 6.7 on, where its dutch roll and spiral are unstable, §4.2).
HIGH_MACH_FRACTION = 0.5
#: The closed-loop kernel's loss criterion on the bank angle [rad] (spaceplane.kernels.closedloop).
LOST_PHI_RAD = 1.4
LOST_BETA_RAD = 0.5
SURFACES = ("elevator", "aileron", "rudder")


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
        saturated_bins = demand[:, :, 3:6] > 0.5  # (runs, bins, surface): at a limit in that bin
        demand = np.where(demand[:, :, :3] > 0, demand[:, :, :3], np.nan)
        sat = {s: summ[:, col[f"saturated_{s}"]] for s in SURFACES}
        completed = summ[:, col["completed"]] > 0.5
        rolled = ~completed & (summ[:, col["max_abs_phi_deg"]] >= np.degrees(LOST_PHI_RAD) * (1 - 1e-9))
        slipped = ~completed & (summ[:, col["max_abs_beta_deg"]] >= np.degrees(LOST_BETA_RAD) * (1 - 1e-9))
        with warnings.catch_warnings():  # bins no run reached are NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            env = {s: (np.nanmedian(demand[:, :, j], 0), np.nanpercentile(demand[:, :, j], 95, 0),
                       np.nanmax(demand[:, :, j], 0)) for j, s in enumerate(("elevator", "aileron", "rudder"))}
        out["cases"][key] = {
            "p_saturated": {s: float(np.mean(f > 0)) for s, f in sat.items()},
            "mean_time_saturated": {s: float(np.mean(f)) for s, f in sat.items()},
            "p_unstable": float(np.mean(~completed)),
            "p_lost_phi": float(np.mean(rolled)),
            "p_lost_beta": float(np.mean(slipped)),
            "max_rudder_deg": float(np.max(summ[:, col["max_abs_rudder_deg"]])),
            "max_aileron_deg": float(np.max(summ[:, col["max_abs_aileron_deg"]])),
            "max_beta_deg": float(np.max(summ[:, col["max_abs_beta_deg"]])),
            "max_phi_deg": float(np.max(summ[:, col["max_abs_phi_deg"]])),
            "envelope": env,
            "saturated_bins": saturated_bins,
            "limits_deg": setup.limits_deg,
            "mach_range": (float(setup.base.initial.mach), float(setup.base.mach_final)),
        }
    return out


def high_mach(stats) -> float:
    """Lower edge of the "high Mach numbers" of §7 for the campaign's vehicle.

    Parameters
    ----------
    stats : dict
        From :func:`campaign_statistics`.
    """
    lo = min(c["mach_range"][0] for c in stats["cases"].values())
    hi = max(c["mach_range"][1] for c in stats["cases"].values())
    return lo + HIGH_MACH_FRACTION * (hi - lo)


def yaw_verdict(stats, mach_high: float) -> dict:
    """The plain answer to §7 from the campaign numbers: is the yaw-axis control sufficient at high Mach?

    Sufficient only if, in every case (gains x severity): some run reaches ``mach_high``; no run is
    lost (anywhere along the ascent: the lateral motion must survive the climb to get there); and at
    Mach >= ``mach_high`` no run's rudder command reaches the rudder's position limit and no run has
    the rudder at a position or rate limit. Nothing here depends on the vehicle beyond the numbers.

    Parameters
    ----------
    stats : dict
        From :func:`campaign_statistics` (or the same keys: ``mach`` bin centres; per case
        ``envelope[surface]`` = (median, p95, max) per bin, ``saturated_bins`` (runs, bins, 3),
        ``limits_deg``, ``p_unstable``, ``p_lost_phi``, ``p_lost_beta``).
    mach_high : float
        Lower edge of "high Mach numbers".

    Returns
    -------
    dict
        ``sufficient``; ``reasons`` (why not, one string each); per surface (aileron, rudder) at high
        Mach the largest command as a fraction of its position limit (``peak_ratio``) with its case
        (``peak_case``) and the largest fraction of runs of a case at a limit (``p_saturated``);
        ``p_lost`` (largest over the cases) and ``unreached`` (cases with no run at high Mach).
    """
    hi = np.asarray(stats["mach"]) >= mach_high
    out = {"sufficient": True, "reasons": [], "mach_high": float(mach_high), "unreached": [], "p_lost": 0.0}
    for j, surface in ((1, "aileron"), (2, "rudder")):
        out[surface] = {"peak_ratio": 0.0, "peak_case": None, "p_saturated": 0.0, "p_saturated_case": None}
    for key, c in stats["cases"].items():
        peaks = np.asarray(c["envelope"]["rudder"][2])[hi]
        if not np.any(np.isfinite(peaks)):
            out["unreached"].append(key)
            continue
        for j, surface in ((1, "aileron"), (2, "rudder")):
            o = out[surface]
            m = np.asarray(c["envelope"][surface][2])[hi]
            ratio = float(np.nanmax(m)) / c["limits_deg"][surface][0] if np.any(np.isfinite(m)) else 0.0
            if o["peak_case"] is None or ratio > o["peak_ratio"]:
                o["peak_ratio"], o["peak_case"] = ratio, key
            bins = np.asarray(c["saturated_bins"])[:, hi, j]
            p = float(np.mean(np.any(bins, axis=1))) if bins.size else 0.0
            if o["p_saturated_case"] is None or p > o["p_saturated"]:
                o["p_saturated"], o["p_saturated_case"] = p, key
    cases = list(stats["cases"].values())
    worst = max(cases, key=lambda c: c["p_unstable"]) if cases else None
    out["p_lost"] = float(worst["p_unstable"]) if worst else 0.0
    r = out["rudder"]
    if not cases:
        out["reasons"].append("no case was flown")
    if out["unreached"]:
        out["reasons"].append("no run of the " + ", ".join(f"{g}/{s}" for g, s in out["unreached"])
                              + f" case(s) reaches Mach {mach_high:.3g}")
    if out["p_lost"] > 0.0:
        key = next(k for k, c in stats["cases"].items() if c is worst)
        out["reasons"].append(f"{100 * out['p_lost']:.1f} % of the runs of the {key[0]}/{key[1]} case are lost "
                              f"({100 * worst['p_lost_phi']:.1f} % on |Φ|, {100 * worst['p_lost_beta']:.1f} % on |β|, "
                              f"{100 * max(0.0, worst['p_unstable'] - worst['p_lost_phi'] - worst['p_lost_beta']):.1f} % "
                              "on α, q or the final Mach number)")
    if r["peak_ratio"] >= 1.0:
        out["reasons"].append(f"the rudder command reaches {100 * r['peak_ratio']:.0f} % of its position limit "
                              f"({r['peak_case'][0]}/{r['peak_case'][1]})")
    if r["p_saturated"] > 0.0:
        out["reasons"].append(f"{100 * r['p_saturated']:.1f} % of the runs of the {r['p_saturated_case'][0]}/"
                              f"{r['p_saturated_case'][1]} case have the rudder at a position or rate limit there")
    out["sufficient"] = not out["reasons"]
    return out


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
        {"gains": g, "severity": s, **{k: val for k, val in c.items() if k not in ("envelope", "limits_deg", "saturated_bins")},
         "limits_deg": {k: list(x) for k, x in c["limits_deg"].items()},
         "envelope_p95_deg": {k: e[1].tolist() for k, e in c["envelope"].items()}}
        for (g, s), c in stats["cases"].items()]})
    acts = "; ".join(f"{k}: lag {a.time_constant_s * 1e3:g} ms, ±{a.position_limit_deg:g}°, "
                     f"{a.rate_limit_deg_per_s:g}°/s (source: {a.source or 'the vehicle file'})"
                     for k, a in v.actuators.items())
    m_lo, m_hi = next(iter(stats["cases"].values()))["mach_range"]
    html = [f"<p>The paper's §7 asks for “a complete six degree of freedom simulation of Spaceplane ascent in "
            "disturbed atmosphere” and whether the yaw-axis control is effective enough at high Mach numbers. "
            "Here the nonlinear 6-DOF model (Table 1 polar, Table A.2 derivatives interpolated in Mach, spherical "
            f"Earth) flies the ascent from Mach {m_lo:.3g} to Mach {m_hi:.3g} with the Q controller of App. 3, "
            "the pitch loop K1, K2 and the lateral loops K3–K6 scheduled in Mach, first-order actuators with "
            f"position and rate limits ({esc(acts)}; the paper gives none: the vehicle file's [actuators], "
            "else the defaults of docs/vehicle-format.md) and MIL-F-8785C Dryden gusts "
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
    mh = high_mach(stats)
    vd = yaw_verdict(stats, mh)
    answer = "sufficient" if vd["sufficient"] else "not sufficient"
    r, a = vd["rudder"], vd["aileron"]
    why = (" It is not, because " + esc("; ".join(vd["reasons"])) + ".") if vd["reasons"] else ""
    figures_hi = ""
    if r["peak_case"] is not None:
        figures_hi = (f" At Mach ≥ {mh:.3g}, over the runs that get there, the largest rudder command is "
                      f"{100 * r['peak_ratio']:.1f} % of the rudder's position limit ({esc(r['peak_case'][0])} gains, "
                      f"{esc(r['peak_case'][1])} turbulence) and at most {100 * r['p_saturated']:.1f} % of the runs of "
                      f"a case have the rudder at a position or rate limit there; the aileron's largest command is "
                      f"{100 * a['peak_ratio']:.1f} % of its limit, at a limit in at most {100 * a['p_saturated']:.1f} % "
                      "of the runs.")
    html.append(f"<p><b>The answer to §7.</b> With the stated actuator limits the yaw-axis control is {answer} at "
                f"high Mach numbers (Mach ≥ {mh:.3g}, the upper half of the flown Mach range).{why}{figures_hi} "
                f"At most {100 * vd['p_lost']:.1f} % of the runs of a case are lost anywhere along the ascent "
                f"(a run is lost when α departs from α_c by 1 rad, |q| exceeds 10 rad/s, |β| {LOST_BETA_RAD:g} rad "
                f"({np.degrees(LOST_BETA_RAD):.1f}°) or |Φ| {LOST_PHI_RAD:g} rad ({np.degrees(LOST_PHI_RAD):.1f}°), "
                "or the final Mach number is not reached). The verdict needs, in every case, runs that reach high "
                "Mach, no lost run, and no rudder command at or beyond its position limit nor a rudder at a position "
                "or rate limit there. A saturated step is one where the command is beyond the position limit or the "
                "rate is at its limit. MIL-F-8785C's intensities fall with altitude (light: zero above 45 000 ft, "
                "13.7 km; moderate: above 65 000 ft, 19.8 km), so a case without gusts at the high-Mach altitudes "
                "does not test the rudder there.</p>")
    return Section(id="sixdof", title=TITLE if ctx.has_paper else TITLE_OTHER, html="\n".join(html))
