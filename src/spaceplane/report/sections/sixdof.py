"""Report section: the 6-DOF ascent in turbulence with both loops and limited actuators (the paper's
§7 future work)."""

from __future__ import annotations

import numpy as np

from spaceplane.errors import SpaceplaneError
from spaceplane.kernels.closedloop import (
    LOST_ALPHA_RAD,
    LOST_BETA_RAD,
    LOST_H_M,
    LOST_PHI_RAD,
    LOST_Q_RADPS,
    compile_kernel,
)
from spaceplane.plots.sixdof import plot_demand_envelopes
from spaceplane.report.builder import Section
from spaceplane.report.html import esc, figure, fmt, table
from spaceplane.simulation.launch_sites import (
    LAUNCH_SITES,
    VERDICT_CASES,
    compare_launch_sites,
    fly_sites,
    site_verdicts,
)
from spaceplane.simulation.sixdof_ascent import prepare_sixdof
from spaceplane.simulation.yaw_axis import CAUSE_LABELS, campaign_statistics, fly_cases, high_mach, yaw_verdict

__all__ = [
    "TITLE",
    "TITLE_OTHER",
    "RUNS",
    "RUNS_QUICK",
    "SEVERITIES",
    "LAUNCH_RUNS",
    "flies",
    "compile_kernels",
    "build",
    "zero_above_m",
    "answer",
    "sites_sentence",
    "loss_cells",
]

TITLE = "6-DOF ascent in turbulence (the paper's future work)"
#: The title for a vehicle without the paper's published data.
TITLE_OTHER = "6-DOF ascent in turbulence"
#: Runs per (gains, severity) case by default (``spaceplane report --runs N`` sets it): a fraction
#: estimated from 50 runs has a standard error of at most 7 points, enough for the section's
#: statements; ``--runs 100`` halves the variance (5 points) in twice the time, and a campaign of its
#: own (``spaceplane montecarlo --dof 6``) flies as many as wanted.
RUNS = 50
#: Runs per case of a quick report (``build_report(quick=True)``).
RUNS_QUICK = 12
SEVERITIES = ("light", "moderate", "severe")
#: Runs per launch site (the same seeds at each; at most the campaign's runs per case).
LAUNCH_RUNS = 20


def _runs(ctx) -> int:
    """Runs per case: the report's ``runs``, else :data:`RUNS` (:data:`RUNS_QUICK` in a quick report)."""
    return ctx.runs or (RUNS_QUICK if ctx.quick else RUNS)


def flies(vehicle) -> bool:
    """Whether the vehicle file has what a 6-DOF ascent needs at the least (the [q_controller] gains,
    the ascent, polar and engine, the clean derivative table); without them the section is skipped
    and its kernel need not be compiled.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> flies(load_vehicle()), flies(load_vehicle("navion"))
    (True, False)
    """
    return not vehicle.missing("q_controller", "ascent", "polar", "engine") and "clean" in vehicle.derivatives


def compile_kernels() -> None:
    """Compile (or load from the cache) the 6-DOF closed-loop kernel this section flies, before its
    set-ups are ready (:func:`spaceplane.kernels.closedloop.compile_kernel`).

    Examples
    --------
    >>> from spaceplane.kernels.closedloop import simulate_serial
    >>> compile_kernels()
    >>> len(simulate_serial.signatures)                          # one machine code for every batch
    1
    """
    compile_kernel()


def build(ctx):
    """The 6-DOF section: Monte Carlo ascents in Dryden turbulence and §7's yaw-axis verdict.

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where the vehicle has no 6-DOF ascent (no Q
        controller gains, say).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> s = build(ReportContext(vehicle=load_vehicle("navion"), out=Path(tempfile.mkdtemp())))
    >>> s.id, s.title == TITLE_OTHER, s.html                    # not the paper's vehicle, and nothing to fly
    ('sixdof', True, '')
    >>> s.skipped
    "no 6-DOF ascent for this vehicle: vehicle 'navion' has no [q_controller] gain table (eq 33)"
    """
    v = ctx.vehicle
    try:
        setups = {}
        schedules = {}
        for gains in ("step1", "step2"):
            for sev in SEVERITIES:
                setups[(gains, sev)] = prepare_sixdof(
                    v,
                    gains=gains,
                    turbulence="dryden",
                    severity=sev,
                    schedule=schedules.get(gains),
                    reference=ctx.conditions,
                )
                schedules[gains] = setups[(gains, sev)].schedule
    except SpaceplaneError as exc:
        return Section(
            id="sixdof",
            title=TITLE if ctx.has_paper else TITLE_OTHER,
            skipped=f"no 6-DOF ascent for this vehicle: {exc}",
        )
    runs = _runs(ctx)
    flown = fly_cases(setups, runs, ctx.seed)
    stats = campaign_statistics(setups, runs, ctx.seed, flown=flown)
    mach = stats["mach"]
    figs = []
    for surface in ("rudder", "aileron"):
        for gains in ("step1", "step2"):
            env = {sev: stats["cases"][(gains, sev)]["envelope"][surface] for sev in SEVERITIES}
            lost = {sev: stats["cases"][(gains, sev)]["lost_mach"] for sev in SEVERITIES}
            lim = stats["cases"][(gains, SEVERITIES[0])]["limits_deg"][surface][0]
            figs.append(
                (
                    ctx.save_figure(
                        f"sixdof_{surface}_{gains}",
                        plot_demand_envelopes(
                            mach,
                            env,
                            lim,
                            surface,
                            f"{surface.capitalize()} demand along the ascent, {gains} gains, "
                            f"Dryden turbulence, {runs} runs per severity",
                            lost_mach=lost,
                        ),
                    ),
                    f"{surface.capitalize()} command against its ±{lim:g}° limit, {gains}: 95th percentile and maximum "
                    "of the largest |command| in each 0.25-Mach bin; ticks along the bottom: the Mach numbers where "
                    "runs were lost",
                )
            )
    ctx.write_json(
        "data/sixdof.json",
        {
            "runs_per_case": runs,
            "seed": ctx.seed,
            "mach": mach.tolist(),
            "cases": [
                {
                    "gains": g,
                    "severity": s,
                    **{
                        k: val
                        for k, val in c.items()
                        if k not in ("envelope", "limits_deg", "saturated_bins", "lost_mach")
                    },
                    "limits_deg": {k: list(x) for k, x in c["limits_deg"].items()},
                    "envelope_p95_deg": {k: e[1].tolist() for k, e in c["envelope"].items()},
                }
                for (g, s), c in stats["cases"].items()
            ],
        },
    )
    acts = "; ".join(
        f"{k}: lag {a.time_constant_s * 1e3:g} ms, ±{a.position_limit_deg:g}°, "
        f"{a.rate_limit_deg_per_s:g}°/s (source: {a.source or 'the vehicle file'})"
        for k, a in v.actuators.items()
    )
    m_lo, m_hi = next(iter(stats["cases"].values()))["mach_range"]
    html = [
        f"<p>The paper's §7 asks for “a complete six degree of freedom simulation of Spaceplane ascent in "
        "disturbed atmosphere” and whether the yaw-axis control is effective enough at high Mach numbers. "
        "Here the nonlinear 6-DOF model (Table 1 polar, Table A.2 derivatives interpolated in Mach, spherical "
        f"Earth) flies the ascent from Mach {m_lo:.3g} to Mach {m_hi:.3g} with the Q controller of App. 3, "
        "the pitch loop K1, K2 and the lateral loops K3–K6 scheduled in Mach, first-order actuators with "
        f"position and rate limits ({esc(acts)}; the paper gives none: the vehicle file's [actuators], "
        "else the package's defaults, each with its source as listed) and MIL-F-8785C Dryden gusts "
        f"in u, v, w and p. {runs} runs per case, the same gust draws in every case (a percentage below has a "
        f"standard error of at most {50 / np.sqrt(runs):.0f} points; <code>spaceplane report --runs N</code> "
        f"sets the number). Run <i>i</i> of a case is <code>spaceplane simulate --dof 6 --gains G --turbulence "
        f"dryden --severity S --seed {ctx.seed} --run <i>i</i></code>; <code>spaceplane montecarlo --dof 6 "
        "--runs N</code> flies a campaign of its own.</p>",
        "".join(figure(f, c) for f, c in figs),
    ]
    rows = []
    for (g, s), c in stats["cases"].items():
        rows.append(
            [
                g,
                s,
                fmt(100 * c["p_saturated"]["elevator"], 3),
                fmt(100 * c["p_saturated"]["aileron"], 3),
                fmt(100 * c["p_saturated"]["rudder"], 3),
                fmt(100 * c["mean_time_saturated"]["rudder"], 3),
                fmt(100 * c["p_unstable"], 3),
                *loss_cells(c["lost"]),
                fmt(c["max_rudder_deg"], 3),
                fmt(c["max_aileron_deg"], 3),
                fmt(c["max_beta_deg"], 3),
                fmt(c["max_phi_deg"], 3),
            ]
        )
    html.append(
        table(
            [
                "gains",
                "severity",
                "P(elevator sat.) [%]",
                "P(aileron sat.) [%]",
                "P(rudder sat.) [%]",
                "rudder time at limit [%]",
                "P(lost) [%]",
                "lost on (runs)",
                "lost at Mach: min, median [5–95 %]",
                "max |rudder| [deg]",
                "max |aileron| [deg]",
                "max |β| [deg]",
                "max |Φ| [deg]",
            ],
            rows,
            left_columns=2,
        )
    )
    mh = high_mach(stats)
    vd = yaw_verdict(stats, mh)
    verdict = "sufficient" if vd["sufficient"] else "not sufficient"
    r, a = vd["rudder"], vd["aileron"]
    why = (" It is not, because " + esc("; ".join(vd["reasons"])) + ".") if vd["reasons"] else ""
    but = (" But " + esc("; ".join(vd["caveats"])) + ".") if vd["caveats"] else ""
    figures_hi = ""
    if r["peak_case"] is not None:
        figures_hi = (
            f" At Mach ≥ {mh:.3g}, over the runs that get there, the largest rudder command is "
            f"{100 * r['peak_ratio']:.1f} % of the rudder's position limit ({esc(r['peak_case'][0])} gains, "
            f"{esc(r['peak_case'][1])} turbulence) and at most {100 * r['p_saturated']:.1f} % of the runs of "
            f"a case have the rudder at a position or rate limit there; the aileron's largest command is "
            f"{100 * a['peak_ratio']:.1f} % of its limit, at a limit in at most {100 * a['p_saturated']:.1f} % "
            "of the runs."
        )
    html.append(
        f"<p><b>The answer to §7.</b> With the stated actuator limits the yaw-axis control is {verdict} at "
        f"high Mach numbers (Mach ≥ {mh:.3g}, the upper half of the flown Mach range).{why}{figures_hi}{but} "
        f"At most {100 * vd['p_lost']:.1f} % of the runs of a case are lost anywhere along the ascent "
        f"(a run is lost when α departs from α_c by {LOST_ALPHA_RAD:g} rad, |q| exceeds "
        f"{LOST_Q_RADPS:g} rad/s, |β| {LOST_BETA_RAD:g} rad ({np.degrees(LOST_BETA_RAD):.1f}°) or |Φ| {LOST_PHI_RAD:g} rad ({np.degrees(LOST_PHI_RAD):.1f}°), "
        f"the altitude falls below {LOST_H_M:g} m, or the time limit comes before the final Mach number; the "
        "table gives the threshold that stopped each lost run and the Mach numbers where they were lost, "
        "checked at every step, the first threshold reached named). The verdict needs, in every case, runs that reach high "
        "Mach, no run lost there, and no rudder command at or beyond its position limit nor a rudder at a "
        "position or rate limit there; runs lost before high Mach are stated beside it. A saturated step is one where the command is beyond the position limit or the "
        "rate is at its limit. MIL-F-8785C's intensities fall with altitude (light: zero above 45 000 ft, "
        "13.7 km; moderate: above 65 000 ft, 19.8 km), so a case without gusts at the high-Mach altitudes "
        "does not test the rudder there.</p>"
    )
    sites_html, site_vd = _launch_sites(ctx, setups, flown)
    html.append(sites_html)
    ascent = ctx.cache.get("ascent")
    return Section(
        id="sixdof",
        title=TITLE if ctx.has_paper else TITLE_OTHER,
        html="\n".join(html),
        answer=answer(stats, mh, vd, ascent, sites=site_vd),
    )


def zero_above_m(severity) -> float | None:
    """The altitude [m] from which MIL-F-8785C's intensity of ``severity`` is zero (None: never, in the table).

    Examples
    --------
    >>> [zero_above_m(s) for s in SEVERITIES]                   # 45,000 ft and 65,000 ft; severe up to the table's end
    [13716.0, 19812.0, None]
    >>> zero_above_m("light") == 45000 * 0.3048
    True
    """
    from spaceplane.environment.turbulence import load_turbulence_table

    table = load_turbulence_table()
    sigma = np.asarray(table.sigma_high(table.altitude_m, table.probability_of(severity)), float)
    nonzero = np.flatnonzero(sigma > 0)
    if not nonzero.size or nonzero[-1] + 1 >= sigma.size:
        return None
    return float(table.altitude_m[nonzero[-1] + 1])


def answer(stats, mach_high, vd, ascent=None, sites=None) -> tuple:
    """§7's question answered in a few lines from the campaign: the verdict, its scope (gains,
    intensities, the altitudes where the gusts vanish), where runs are lost and why.

    Parameters
    ----------
    stats : dict
        :func:`spaceplane.simulation.yaw_axis.campaign_statistics`.
    mach_high : float
        Lower edge of "high Mach".
    vd : dict
        :func:`spaceplane.simulation.yaw_axis.yaw_verdict`.
    ascent : AscentResult, optional
        The reference ascent (its altitude says where each intensity vanishes along the flight).
    sites : dict, optional
        :func:`spaceplane.simulation.launch_sites.site_verdicts`: the answer from each launch site.

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.simulation.yaw_axis import loss_statistics
    >>> case = {"lost": loss_statistics(np.array([12.0, 12.0]), np.array([0, 0])), "lost_mach": [],
    ...         "max_phi_deg": 3.0, "max_rudder_deg": 1.5}
    >>> stats = {"cases": {("step1", "light"): case}}
    >>> vd = {"sufficient": True, "reasons": [], "rudder": {"peak_ratio": 0.25, "peak_case": ("step1", "light")}}
    >>> question, body = answer(stats, 6.7, vd)
    >>> question
    '§7: is the yaw-axis control sufficient at high Mach numbers?'
    >>> "Mach ≥ 6.7): sufficient</b>" in body, "25.0 % of its limit" in body, "No run is lost." in body
    (True, True, True)
    >>> "light turbulence is zero above 45,000 ft (13.7 km)" in body
    True
    """
    cases = stats["cases"]
    runs = next(iter(cases.values()))["lost"]["of"]
    r = vd["rudder"]
    verdict = "sufficient" if vd["sufficient"] else "not sufficient"
    lines = [
        f"<p><b>Yaw-axis control at high Mach (Mach ≥ {mach_high:.3g}): {verdict}</b>, with the stated "
        f"actuator limits, over {runs} runs per case (step-1 and step-2 gains; light, moderate and severe "
        "Dryden turbulence)."
    ]
    if r["peak_case"] is not None:
        lines[-1] += (
            f" There the largest rudder command is {100 * r['peak_ratio']:.1f} % of its limit "
            f"({esc(r['peak_case'][0])}, {esc(r['peak_case'][1])})."
        )
    if vd["reasons"]:
        lines[-1] += " Not sufficient because " + esc("; ".join(vd["reasons"])) + "."
    lines[-1] += "</p>"
    items = []
    for (g, sev), c in cases.items():
        lost = c["lost"]
        if not lost["runs"]:
            continue
        causes = ", ".join(f"{CAUSE_LABELS[k]}" for k, n in lost["by"].items() if n)
        m = lost["mach"]
        where = (
            f"Mach {m['p5']:.3g}–{m['p95']:.3g} (5th–95th percentile)"
            if m["p95"] - m["p5"] > 1e-3
            else f"Mach {m['median']:.3g}"
        )
        items.append(
            f"<li>{esc(g)}, {esc(sev)}: {100 * lost['fraction']:.0f} % of the runs lost, on {esc(causes)}, "
            f"at {where}</li>"
        )
    if items:
        lines.append("<p>Where runs are lost, and why:</p><ul>" + "".join(items) + "</ul>")
    else:
        lines.append("<p>No run is lost.</p>")
    scope = []
    for sev in SEVERITIES:
        h0 = zero_above_m(sev)
        if h0 is None:
            continue
        text = f"{sev} turbulence is zero above {h0 / 0.3048:,.0f} ft ({h0 / 1e3:.1f} km)"
        if ascent is not None:
            h, mach = np.asarray(ascent.history["h_m"]), np.asarray(ascent.history["mach"])
            above = np.flatnonzero(h >= h0)
            if above.size:
                text += f", which the ascent passes at Mach {mach[above[0]]:.3g}"
        scope.append(text)
    if scope:
        survive = []
        for (g, sev), c in cases.items():
            if sev == "severe":
                before = int(np.sum(np.asarray(c["lost_mach"], float) < mach_high))
                survive.append(f"{c['lost']['of'] - before} {esc(g)}")
        lines.append(
            "<p>" + esc("; ".join(scope)) + ". Where an intensity is zero its runs carry no gusts, so at "
            "high Mach the verdict rests on the severe runs that get there ("
            + ", ".join(survive)
            + " of "
            + str(runs)
            + ").</p>"
        )
    light = [(g, c) for (g, sev), c in cases.items() if sev == "light"]
    if light:
        g, c = max(light, key=lambda gc: gc[1]["max_phi_deg"])
        gr, cr = max(light, key=lambda gc: gc[1]["max_rudder_deg"])
        lines.append(
            f"<p>Even in light turbulence |Φ| reaches {c['max_phi_deg']:.0f}° ({esc(g)}) and the rudder "
            f"{cr['max_rudder_deg']:.1f}° ({esc(gr)}) somewhere along the ascent (largest over its runs).</p>"
        )
    if sites:
        lines.append("<p>" + esc(sites_sentence(sites)) + "</p>")
    return ("§7: is the yaw-axis control sufficient at high Mach numbers?", "".join(lines))


def sites_sentence(sites) -> str:
    """One sentence: whether §7's answer is the same from every launch site, and each site's.

    Parameters
    ----------
    sites : dict
        :func:`spaceplane.simulation.launch_sites.site_verdicts`.

    Examples
    --------
    >>> v = {"runs": 20, "cases": [["step1", "severe"]], "sufficient": True}
    >>> sites_sentence({"still": v, "east": dict(v, sufficient=False)})
    'From the launch sites (step1/severe, 20 runs each): sufficient from still; not sufficient from east.'
    >>> sites_sentence({"still": v, "east": v})
    'From every launch site (step1/severe, 20 runs each) the answer is the same: sufficient.'
    """
    first = next(iter(sites.values()))
    scope = ", ".join(f"{g}/{s}" for g, s in first["cases"]) + f", {first['runs']} runs each"
    words = {name: "sufficient" if v["sufficient"] else "not sufficient" for name, v in sites.items()}
    if len(set(words.values())) == 1:
        return f"From every launch site ({scope}) the answer is the same: {next(iter(words.values()))}."
    return f"From the launch sites ({scope}): " + "; ".join(f"{w} from {n}" for n, w in words.items()) + "."


def _launch_sites(ctx, setups, flown) -> tuple[str, dict]:
    """The paragraph and table of the ascent from launch sites over the rotating Earth, and §7's
    answer from each site (:func:`spaceplane.simulation.launch_sites.site_verdicts`), from one set of
    flights per site: the verdict case's, the non-rotating Earth's taken from the campaign's own runs."""
    case = VERDICT_CASES[0]
    n = min(LAUNCH_RUNS, _runs(ctx))  # the non-rotating Earth's: the campaign's first runs
    still = next(name for name, site in LAUNCH_SITES.items() if site is None)
    flights = fly_sites(
        ctx.vehicle,
        runs=n,
        seed=ctx.seed,
        cases=VERDICT_CASES,
        schedules={g: setups[(g, sev)].schedule for g, sev in VERDICT_CASES},
        reference=ctx.conditions,
        flown={still: {c: (setups[c], *flown[c]) for c in VERDICT_CASES if c in flown}},
    )
    rows_by_site = compare_launch_sites(ctx.vehicle, gains=case[0], severity=case[1], flights=flights)
    verdicts = site_verdicts(ctx.vehicle, seed=ctx.seed, cases=VERDICT_CASES, flights=flights)
    ctx.write_json(
        "data/sixdof_launch_sites.json",
        {
            "runs_per_site": n,
            "seed": ctx.seed,
            "gains": case[0],
            "turbulence": "dryden",
            "severity": case[1],
            "sites": rows_by_site,
            "verdict_cases": [list(c) for c in VERDICT_CASES],
            "verdicts": {
                name: {
                    k: v[k]
                    for k in (
                        "sufficient",
                        "reasons",
                        "caveats",
                        "mach_high",
                        "p_lost",
                        "p_lost_high",
                        "rudder",
                        "aileron",
                    )
                }
                for name, v in verdicts.items()
            },
        },
    )
    rows = []
    for name, r in rows_by_site.items():
        vd = verdicts[name]
        rows.append(
            [
                esc(name),
                f"{r['completed']}/{r['runs']}",
                fmt(r["median_time_s"], 4),
                fmt(r["median_inertial_speed_mps"], 4),
                fmt(r["max_elevator_deg"], 3),
                fmt(r["max_aileron_deg"], 3),
                fmt(r["max_rudder_deg"], 3),
                "sufficient" if vd["sufficient"] else "not sufficient",
                fmt(100 * vd["rudder"]["peak_ratio"], 3),
                fmt(100 * vd["p_lost"], 3),
            ]
        )
    cases = " and ".join(f"{g}/{s}" for g, s in VERDICT_CASES)
    plural = "s" if len(VERDICT_CASES) > 1 else ""
    return (
        "<p><b>From a launch site.</b> The same ascent over the rotating WGS-84 Earth with J2 gravity "
        "(`simulate --dof 6 --earth wgs84 --launch-latitude DEG --launch-longitude DEG --azimuth DEG`): the "
        "initial speed and the Q controller's airspeed are relative to the turning atmosphere, so an eastward "
        "start carries the Earth's own speed (465 m/s at the equator, 401 m/s at 30.4° N) and the Coriolis "
        "acceleration 2ΩV (about 0.5 m/s² at Mach 12) acts on the climb. The "
        f"{cases} case{plural}, the same {n} runs (gust draws) at each site, the non-rotating Earth's "
        "being runs 0 to "
        f"{n - 1} of the campaign above (severe is the one intensity not zero at the high-Mach "
        "altitudes; with the step-1 gains most severe runs are lost before high Mach, see the table above). "
        "The time and the inertial speed at the final Mach number are medians over the runs that reach it, "
        "the demands the largest over all runs (elevator about its trim). The last three columns decide §7 "
        "again from each site, with the criteria above: the answer, the largest rudder command at high Mach "
        "as a percentage of its limit, and the largest fraction of the runs lost anywhere. "
        + esc(sites_sentence(verdicts))
        + "</p>"
        + table(
            [
                "launch",
                "reached the final Mach",
                "time [s]",
                "inertial speed [m/s]",
                "max |elevator| [deg]",
                "max |aileron| [deg]",
                "max |rudder| [deg]",
                "§7 answer",
                "high-Mach rudder [% of limit]",
                "P(lost) [%]",
            ],
            rows,
            left_columns=1,
        ),
        verdicts,
    )


def loss_cells(lost) -> tuple[str, str]:
    """The table's two loss cells of a case: the threshold that stopped its lost runs (how many
    each), and the Mach numbers where they were lost (min, median and 5th to 95th percentile).

    Parameters
    ----------
    lost : dict
        :func:`spaceplane.simulation.yaw_axis.loss_statistics` of the case.

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.simulation.yaw_axis import loss_statistics
    >>> loss_cells(loss_statistics(np.array([12.0, 7.0, 12.0, 9.0]), np.array([0, 1, 0, 1])))   # two lost on alpha
    ('|α − α_c| 2', '7.00, 8.00 [7.10–8.90]')
    >>> loss_cells(loss_statistics(np.array([12.0]), np.array([0])))
    ('–', '–')
    """
    if not lost["runs"]:
        return "–", "–"
    m = lost["mach"]
    causes = ", ".join(f"{CAUSE_LABELS[name]} {n}" for name, n in lost["by"].items() if n)
    return causes, f"{fmt(m['min'], 3)}, {fmt(m['median'], 3)} [{fmt(m['p5'], 3)}–{fmt(m['p95'], 3)}]"
