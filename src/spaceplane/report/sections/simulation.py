"""Report section: the augmented ascent in clear-air turbulence (§6, Figs. 13 and 14)."""

from __future__ import annotations

import numpy as np

from spaceplane.environment.turbulence import load_turbulence_table
from spaceplane.plots.montecarlo import PAPER_LINES
from spaceplane.plots.simulation import FIGURE_14, plot_figure_14
from spaceplane.plots.turbulence import plot_figure_13
from spaceplane.report.builder import Section
from spaceplane.report.html import comparison_html, esc, figure, table
from spaceplane.report.sections.trajectory import ascent
from spaceplane.simulation._kernel import SUM_NAMES
from spaceplane.simulation.ascent import prepare, run_batch, simulate_ascent
from spaceplane.simulation.seeds import run_seed
from spaceplane.verification.simulation import A_ELEVATOR, compare_section_6

__all__ = ["TITLE", "N_SEEDS", "N_SEEDS_QUICK", "build", "answer"]

TITLE = "Augmented ascent in clear-air turbulence (§6, Figs. 13-14)"
N_SEEDS = 20
N_SEEDS_QUICK = 5


#: The per-run peaks of the §6 kernel's summary the seeds table gives.
_PEAKS = ("max_abs_elevator_deg", "max_abs_q_deviation_percent", "max_abs_alpha_turb_deg")


def _named(summary) -> dict:
    """The §6 kernel's per-run summary (runs x :data:`~spaceplane.simulation._kernel.SUM_NAMES`) by column name."""
    return {name: summary[:, k] for k, name in enumerate(SUM_NAMES)}


def build(ctx):
    """The §6 section: the augmented linearised ascent in clear-air turbulence (Figs. 13-14).

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where the vehicle file lacks the Q controller, the
        clean table or the reference conditions.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")
    >>> s = build(ReportContext(vehicle=v, out=Path(tempfile.mkdtemp())))
    >>> s.id, v.q_controller is None, s.answer                  # left out: no answer box
    ('simulation', True, ())
    >>> "lacks the [q_controller] gains" in s.skipped
    True
    """
    vehicle = ctx.vehicle
    if vehicle.q_controller is None or "clean" not in vehicle.derivatives or vehicle.reference_conditions is None:
        return Section(
            id="simulation",
            title=TITLE,
            skipped="the vehicle file lacks the [q_controller] gains, the clean derivative table or the "
            "[reference_conditions] (the plant's linear models are taken there) that the §6 "
            "simulation needs",
        )
    ref = ascent(ctx)
    table_t = load_turbulence_table()
    parts = [
        figure(
            ctx.save_figure("fig13", plot_figure_13(table_t, ref)),
            "Fig. 13 Intensity of clear-air turbulence (MIL-F-8785C Fig. 7), reference points dotted",
        )
    ]
    setup = prepare(vehicle, turbulence="paper", severity="light", reference=ctx.conditions)
    ctx.cache["simulation_setup"] = setup
    sim = simulate_ascent(vehicle, seed=ctx.seed, run=0, setup=setup)  # run 0 of the report's seed, each gust once
    printed_setup = prepare(
        vehicle,
        turbulence="paper",
        severity="light",
        reference=ctx.conditions,
        plant=setup.plant,
        point_mass="perturbed",
    )  # eqs (38)-(39) as printed: gusts twice
    printed = simulate_ascent(vehicle, seed=ctx.seed, run=0, setup=printed_setup)
    ctx.write_text("data/simulation_history.csv", sim.history_csv())
    claims = {k: v for k, (v, _) in PAPER_LINES.items()} if ctx.has_paper else {}
    figs = plot_figure_14(
        sim,
        ref,
        elevator_limit_deg=claims.get("max_abs_elevator_deg"),
        q_band_percent=claims.get("max_abs_q_deviation_percent"),
    )
    parts.append(
        f"<p>The paper's frozen gust (eq 34), MIL-F-8785C light turbulence (probability of exceedance "
        f"1e-2), run 0 of seed {ctx.seed} (<code>spaceplane simulate --seed {ctx.seed} --run 0</code>); "
        "step-1 gains (eq 22); Q controller with the K(M) of §6 and the reference "
        "ascent's angle of attack as feedforward (see below). Time histories: "
        '<a href="data/simulation_history.csv">simulation_history.csv</a>.</p>'
    )
    parts.append("".join(figure(ctx.save_figure(f"fig{k}", fig), FIGURE_14[k][0]) for k, fig in figs.items()))

    n = N_SEEDS_QUICK if ctx.quick else N_SEEDS
    seeds = run_seed(ctx.seed, np.arange(n))  # runs 0..n-1: the first n of the Monte Carlo section's
    runs = f"runs 0-{n - 1} of seed {ctx.seed}"
    rows, summary = [], {}
    for sev in ("light", "moderate", "severe", 0.1):
        st = (
            setup
            if sev == "light"
            else prepare(vehicle, turbulence="paper", severity=sev, reference=ctx.conditions, plant=setup.plant)
        )
        s = _named(run_batch(st, [np.random.default_rng(int(k)) for k in seeds], record=False)[0])
        summary[str(sev)] = {
            "stable_fraction": float(np.mean((s["completed"] > 0.5) & st.closed_loop_stable)),
            **{k: float(s[k].max()) for k in _PEAKS},
        }
        rows.append(
            [
                str(sev),
                f"{summary[str(sev)]['stable_fraction'] * 100:.0f} %",
                summary[str(sev)]["max_abs_elevator_deg"],
                summary[str(sev)]["max_abs_q_deviation_percent"],
                summary[str(sev)]["max_abs_alpha_turb_deg"],
            ]
        )
    s_printed = _named(run_batch(printed_setup, [np.random.default_rng(int(k)) for k in seeds], record=False)[0])
    point_mass = {
        "reference": {
            "run0_max_abs_q_deviation_percent": sim.max_abs_q_deviation_percent,
            "max_abs_q_deviation_percent": summary["light"]["max_abs_q_deviation_percent"],
            "max_abs_elevator_deg": summary["light"]["max_abs_elevator_deg"],
        },
        "perturbed": {
            "run0_max_abs_q_deviation_percent": printed.max_abs_q_deviation_percent,
            "max_abs_q_deviation_percent": float(s_printed["max_abs_q_deviation_percent"].max()),
            "max_abs_elevator_deg": float(s_printed["max_abs_elevator_deg"].max()),
        },
    }
    ctx.write_json(
        "data/simulation_seeds.json",
        {
            "runs": runs,
            "seeds": seeds.tolist(),
            "by_severity": summary,
            "example": sim.summary(),
            "point_mass_light": point_mass,
        },
    )
    parts.append(
        f"<h3>{n} runs per severity ({runs}, the first {n} of the Monte Carlo section's; run 0 is "
        "the one above)</h3>"
        + table(["severity", "stable", "max |Δδe| [deg]", "max |Q−Q0| [%]", "max |α_turb| [deg]"], rows)
    )
    light = summary["light"]
    note = (
        f'<div class="note" id="{A_ELEVATOR}"><p><b>Elevator deflection.</b> The paper finds the elevator '
        "perturbation below 0.3°. With MIL-F-8785C light turbulence (probability 1e-2) the largest "
        f"deflection over {runs} is {light['max_abs_elevator_deg']:.2f}° (run 0 alone: "
        f"{sim.max_abs_elevator_deg:.2f}°), almost all of it below Mach 2, where the "
        "vehicle is low (3-9 km), slow and the gusts strong; from Mach 3 on the deflections are tiny, as "
        "the paper says. The paper's figure is about what the intensity of the 0.1 exceedance curve "
        f"gives (max {summary['0.1']['max_abs_elevator_deg']:.2f}° over the same runs): the paper does "
        "not state which curve of its Fig. 13 it used.</p><p><b>The Q controller.</b> Eq (33) as printed offsets α<sub>c</sub> "
        "by the angle of attack at Mach 1.33; a proportional loop then has to hold the reference angle of "
        "attack through Q − Q0 = (α<sub>ref</sub> − α<sub>I</sub>)/K, 2.6 % of Q0 with the K(M) of §6, "
        'not the paper\'s "about 1 %". The simulation adds the reference angle of attack at the current '
        "Mach number instead (<code>--feedforward reference</code>), so that without turbulence it flies "
        "the reference trajectory; <code>--feedforward initial</code> gives eq (33) as printed.</p>"
        "</div>"
    )
    if ctx.has_paper:  # the paper's findings and their explanation, beside the paper's vehicle only
        parts.append(note)
    # how the gusts are counted, for every vehicle: the simulation's physics, with both forms' numbers
    parts.append(
        '<div class="note" id="simulation-point-mass"><p><b>Each gust counted once.</b> Eqs (38)-(39) as printed '
        "fly the point mass with the airloads at α* = α + Δα<sub>turb</sub> (eq 42), and eqs (43)-(44) add Δθ − Δα "
        "and Δu of eq (35), whose {c} vector already carries the same gust lift (c1) and axial force (c3): each "
        "gust turns and slows the flight path twice, and no reading of the text counts it once. The simulation "
        "therefore flies the point mass at α<sub>c</sub> and the reference state (<code>--point-mass "
        "reference</code>, the default), so that the perturbations enter through eqs (43)-(44) only, as in the "
        "6-DOF model; <code>--point-mass perturbed</code> gives §6 as printed. Light turbulence, max |Q−Q0|: "
        f"run 0 {sim.max_abs_q_deviation_percent:.3f} % counted once against "
        f"{printed.max_abs_q_deviation_percent:.3f} % as printed; over {runs}: "
        f"{summary['light']['max_abs_q_deviation_percent']:.3f} % against "
        f"{point_mass['perturbed']['max_abs_q_deviation_percent']:.3f} %. The largest elevator deflection is the "
        f"same either way ({summary['light']['max_abs_elevator_deg']:.2f}° against "
        f"{point_mass['perturbed']['max_abs_elevator_deg']:.2f}°: it comes from eq (35) alone). The figures, the "
        "table above and the claims below count each gust once.</p></div>"
    )
    comparisons = []
    if ctx.has_paper:
        comp = ctx.scoring.apply(compare_section_6(light, runs))
        comparisons.append(comp)
        parts.append("<h3>The paper's claims (§6)</h3>" + comparison_html(comp, ctx.scoring.paper_label))
    return Section(
        id="simulation",
        title=TITLE,
        html="\n".join(parts),
        comparisons=comparisons,
        answer=answer(summary, runs, comparisons[0] if comparisons else None),
    )


def answer(summary: dict, runs: str, comparison=None) -> tuple:
    """§6's question (is the augmented ascent stable in turbulence, with Q held and a small elevator?)
    answered from the runs of each severity; with the paper's claims where the vehicle is the paper's.

    Parameters
    ----------
    summary : dict
        Severity -> ``stable_fraction``, ``max_abs_q_deviation_percent``, ``max_abs_elevator_deg``.
    runs : str
        Which runs.
    comparison : ComparisonTable, optional
        The §6 claims beside the paper.

    Examples
    --------
    >>> summary = {
    ...     "light": {"stable_fraction": 1.0, "max_abs_q_deviation_percent": 0.123, "max_abs_elevator_deg": 0.4},
    ...     "0.1": {"stable_fraction": 0.95, "max_abs_q_deviation_percent": 0.5, "max_abs_elevator_deg": 1.25},
    ... }
    >>> question, body = answer(summary, "5 seeds")
    >>> question.startswith("§6: does the augmented ascent stay stable"), body.count("<li>")
    (True, 2)
    >>> "<li>0.1 exceedance: stable in 95 % of the runs, max |Q−Q0| 0.50 % of Q0, max |Δδe| 1.25°</li>" in body
    True
    """
    names = {"0.1": "0.1 exceedance"}
    items = "".join(
        f"<li>{names.get(sev, sev)}: stable in {v['stable_fraction'] * 100:.0f} % of the runs, max |Q−Q0| "
        f"{v['max_abs_q_deviation_percent']:.2f} % of Q0, max |Δδe| {v['max_abs_elevator_deg']:.2f}°</li>"
        for sev, v in summary.items()
    )
    body = (
        f"<p>The linearised §6 ascent with the step-1 gains and the Q controller, in the paper's frozen "
        f"gust with MIL-F-8785C intensities, {runs} per intensity:</p><ul>{items}</ul>"
    )
    if comparison is not None:
        body += (
            "<p>The paper's claims in light turbulence: "
            + "; ".join(
                f"{esc(c.column)}: {'holds' if c.computed >= 0.5 else 'does not hold'} ({esc(c.note)})"
                for c in comparison.cells
            )
            + ".</p>"
        )
    return ("§6: does the augmented ascent stay stable in turbulence, with Q held and a small elevator?", body)
