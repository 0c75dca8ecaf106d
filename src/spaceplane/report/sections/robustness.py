"""Report section: stability margins of both designs (beyond the paper)."""

from __future__ import annotations

import math

from spaceplane.control.margins import MIL_F_9490D, MIL_F_9490D_EDGE, loop_responses, margins_over_mach
from spaceplane.control.robustness import compare_designs, instability_probability
from spaceplane.control.schedule import design_schedule
from spaceplane.errors import SpaceplaneError
from spaceplane.plots.margins import plot_margins_vs_mach, plot_nichols
from spaceplane.report.builder import Section
from spaceplane.report.html import esc, figure, fmt, table

__all__ = ["TITLE", "TITLE_OTHER", "build"]

TITLE = "Robustness (beyond the paper)"
#: The title for a vehicle without the paper's published data (nothing there is "beyond the paper").
TITLE_OTHER = "Robustness: stability margins"


def _db(x):
    return 20 * math.log10(x) if 0 < x < math.inf else (math.inf if x == math.inf else -math.inf)


def _worst(lms):
    """(GM up dB, GM down dB, PM deg, DM ms, disk alpha) worst over the active loops, or None."""
    lms = [lm for lm in lms if lm.active]
    if not lms:
        return None
    return (
        _db(min(lm.gain_upper for lm in lms)),
        _db(max(lm.gain_lower for lm in lms)),
        math.degrees(min(lm.phase_margin for lm in lms)),
        1e3 * min(lm.delay_margin for lm in lms),
        min(lm.disk_alpha for lm in lms),
    )


def _clean(x):
    """Rounding noise of a neutral loop (1e-13 dB) shown as 0."""
    return 0.0 if abs(x) < 1e-6 else x


def _cells(w):
    if w is None:
        return ["no loop", "", "", "", ""]
    return [fmt(_clean(x), 3) for x in w]


def _spiral_goal(ctx) -> str:
    """' (λ 1/s)': the spiral root the report's step-1 design assigns, or '' without one."""
    from spaceplane.report.sections.design import step1_points

    try:
        points = step1_points(ctx)
    except SpaceplaneError:
        return ""
    return f" ({fmt(points[0].lateral.modes['spiral'][0].real, 3)} 1/s)" if points else ""


def _multiloop_table(results) -> list:
    """The lateral multi-loop disk margins of both designs (aileron and rudder together), as page parts."""
    html = []
    ml_rows = []
    for p1, p2 in zip(results["step1"], results["step2"]):
        row = [f"{p1.mach:g}"]
        for p in (p1, p2):
            ml = p.multiloop["lateral"]
            if not any(lm.active for lm in p.loops["lateral"]):
                row += ["no loop", "", ""]
                continue
            var = ", ".join(
                f"{k}: {_clean(_db(g)) + 0.0:+.2f} dB {_clean(math.degrees(ph)) + 0.0:+.1f}°"
                for k, g, ph in zip(ml.inputs, ml.worst_gain, ml.worst_phase)
            )
            row += [fmt(_clean(ml.alpha), 3), fmt(ml.frequency, 3), var]
        ml_rows.append(row)
    html.append("<h3>Multi-loop disk margin, aileron and rudder together (plant input)</h3>")
    html.append(
        "<p>Independent simultaneous gain and phase changes in both channels (structured singular value, "
        "exact for two channels); the last column is the smallest simultaneous variation that puts a "
        "closed-loop root on the imaginary axis at that frequency (gain-only at ω = 0).</p>"
    )
    html.append(
        table(
            [
                "Mach",
                "α (1)",
                "ω [rad/s] (1)",
                "destabilising variation (1)",
                "α (2)",
                "ω [rad/s] (2)",
                "destabilising variation (2)",
            ],
            ml_rows,
            left_columns=1,
        )
    )
    return html


def build(ctx):
    """The robustness section: loop-at-a-time stability margins of both designs (Nichols charts).

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where there is no design to analyse.

    Examples
    --------
    >>> import dataclasses, tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")
    >>> s = build(ReportContext(vehicle=v, out=Path(tempfile.mkdtemp())))
    >>> s.title == TITLE_OTHER, s.skipped, s.html.count("<figure>")   # not the paper's vehicle; a Nichols chart per design
    (True, '', 2)
    >>> build(ReportContext(vehicle=dataclasses.replace(v, derivatives={}), out=Path(tempfile.mkdtemp()))).skipped
    "no design to analyse: vehicle 'navion' has no derivative table for configuration 'clean' (it has: none)"
    """
    v = ctx.vehicle
    title = TITLE if ctx.has_paper else TITLE_OTHER
    try:
        schedules = {f"step{n}": design_schedule(v, step=n, reference=ctx.conditions) for n in (1, 2)}
    except SpaceplaneError as exc:
        return Section(id="robustness", title=title, skipped=f"no design to analyse: {exc}")
    draws = 300 if ctx.quick else 2000
    results = {n: margins_over_mach(v, s) for n, s in schedules.items()}
    probs = {n: instability_probability(v, s, draws=draws, seed=ctx.seed) for n, s in schedules.items()}
    comp = compare_designs(results["step1"], results["step2"])
    machs = [p.mach for p in results["step1"]]
    m_fig = 7.1 if 7.1 in machs else machs[len(machs) // 2]
    # against Mach only where there is more than one Mach number (the table below holds one point's)
    figs = (
        [
            ctx.save_figure(
                "margins_vs_mach",
                plot_margins_vs_mach(
                    results,
                    gm_db=MIL_F_9490D["gain_margin_db"],
                    pm_deg=MIL_F_9490D["phase_margin_deg"],
                    title="Worst loop margins, actuators in the loop (dotted: MIL-F-9490D)",
                ),
            )
        ]
        if len(machs) > 1
        else [None]
    )
    for n, s in schedules.items():
        figs.append(
            ctx.save_figure(f"nichols_{n}", plot_nichols(loop_responses(v, s, m_fig), title=f"{n}, Mach {m_fig:g}"))
        )
    ctx.write_json(
        "data/margins.json",
        {
            "designs": {n: [p.to_dict() for p in pts] for n, pts in results.items()},
            "instability_probability": {n: pr.to_dict() for n, pr in probs.items()},
            "comparison": comp.to_dict(),
        },
    )
    absent = v.absent_axes("clean").get("lateral")  # a longitudinal-only vehicle: its pitch loops alone
    axes = ("longitudinal",) if absent else ("longitudinal", "lateral")
    surfaces, sensors = (("elevator",), "α, q") if absent else (("elevator", "aileron", "rudder"), "α, q; β, p, r, φ")
    taus = ", ".join(f"{k} {a.time_constant_s * 1e3:g} ms" for k, a in v.actuators.items() if k in surfaces)
    html = [
        f"<p>The paper judges robustness by eigenvalue sensitivities (eqs 24–25) and concludes (§7) that the "
        "step-2 design “has a lower robustness”. Here each loop of both designs is broken at a surface "
        f"command ({', '.join(surfaces)}) or a fed-back sensor ({sensors}), the other loops closed, "
        f"with the actuator lags of the vehicle file ({esc(taus)}) in the loop: upper and lower gain margin, "
        "phase margin, delay margin and the balanced disk margin α (gains within "
        "[(1 − α/2)/(1 + α/2), (1 + α/2)/(1 − α/2)] or phases ±2 atan(α/2) are tolerated). Open-loop "
        "unstable loops (an unstable short period, say) have a lower gain margin: the gain reduction that "
        "loses the Nyquist encirclement. MIL-F-9490D asks "
        f"{MIL_F_9490D['gain_margin_db']:g} dB both ways and {MIL_F_9490D['phase_margin_deg']:g}° at each "
        f"break point ({MIL_F_9490D_EDGE['gain_margin_db']:g} dB / {MIL_F_9490D_EDGE['phase_margin_deg']:g}° "
        "at the envelope edges, here the first and last design Mach number; no phase margin for loop modes "
        "below 0.06 Hz). `spaceplane margins` gives every loop, a delay option and the JSON."
        + (f" No lateral loops: {esc(absent)}." if absent else "")
        + "</p>",
        "".join(
            figure(f, c)
            for f, c in zip(
                figs,
                [
                    "Worst margins over the loops of each axis against Mach",
                    f"Nichols chart, step 1, Mach {m_fig:g} (boxes: ±6 dB, ±45° around the critical point)",
                    f"Nichols chart, step 2, Mach {m_fig:g}",
                ],
            )
            if f is not None
        ),
    ]
    rows = []
    for p1, p2 in zip(results["step1"], results["step2"]):
        for axis in axes:
            rows.append([f"{p1.mach:g}", axis] + _cells(_worst(p1.loops[axis])) + _cells(_worst(p2.loops[axis])))
    html.append("<h3>Step 1 against step 2, margin by margin (worst loop of each axis)</h3>")
    html.append(
        table(
            [
                "Mach",
                "axis",
                "GM up [dB] (1)",
                "GM down [dB] (1)",
                "PM [deg] (1)",
                "DM [ms] (1)",
                "α (1)",
                "GM up [dB] (2)",
                "GM down [dB] (2)",
                "PM [deg] (2)",
                "DM [ms] (2)",
                "α (2)",
            ],
            rows,
            left_columns=2,
        )
    )
    lower = comp.machs_step2_lower
    holds = comp.step2_lower_fraction > 0.5 and bool(lower)
    judged = "holds" if holds else "does not hold"
    if math.isnan(comp.step2_lower_fraction):
        judged = "cannot be judged (no loop is active in both designs)"
    neutral = [p.mach for p in results["step2"] if any(lm.active and lm.disk_alpha < 1e-6 for lm in p.all_loops())]
    verdict = (
        f"<p><b>{'The paper' + chr(39) + 's claim, measured' if ctx.has_paper else 'Step 2 against step 1'}."
        f"</b> Step 2 has the smaller disk margin in "
        f"{100 * comp.step2_lower_fraction:.0f}% of the loops that are active in both designs, and its worst "
        f"loop is below step 1's at Mach {esc(', '.join(f'{m:g}' for m in lower) or 'none')}: the §7 "
        f"conclusion that step 2 is less robust {judged} in margin terms."
    )
    if neutral:
        verdict += (
            f" At Mach {esc(', '.join(f'{m:g}' for m in neutral))} the step-2 optimum puts the spiral on the "
            "boundary of its region (Re λ = 0): the lateral loops have no margin at all (0 dB), a stronger "
            "statement than the paper's sensitivities."
        )
    step1_spiral = [
        p.mach for p in results["step1"] if any(lm.active and lm.disk_alpha < 0.05 for lm in p.loops["lateral"])
    ]
    if step1_spiral:
        verdict += (
            f" Step 1 is not robust either in the lateral axis at Mach "
            f"{esc(', '.join(f'{m:g}' for m in step1_spiral))}: its spiral goal{_spiral_goal(ctx)} leaves a "
            "lower gain margin of a fraction of a dB in the rudder and β loops (a static crossing, ω = 0)."
        )
    verdict += "</p>"
    html.append(verdict)
    meets = {n: [p.mach for p in pts if p.meets_mil_f_9490d] for n, pts in results.items()}
    html.append(
        "<p>MIL-F-9490D met at every loop: "
        + "; ".join(f"{n} at Mach {esc(', '.join(f'{m:g}' for m in ms) or 'none')}" for n, ms in meets.items())
        + ".</p>"
    )
    if not absent:
        html += _multiloop_table(results)

    (c1, sc1), (c2, sc2) = ((probs[d].criterion_either, probs[d].criterion_standard_error) for d in ("step1", "step2"))
    pr_rows = [
        [
            f"{m:g}",
            f"{100 * k1:.1f} ± {100 * e1:.1f}",
            f"{100 * a:.1f} ± {100 * sa:.1f}",
            f"{100 * fa:.1f}",
            f"{100 * k2:.1f} ± {100 * e2:.1f}",
            f"{100 * b:.1f} ± {100 * sb:.1f}",
            f"{100 * fb:.1f}",
        ]
        for m, k1, e1, a, sa, fa, k2, e2, b, sb, fb in zip(
            probs["step1"].mach,
            c1,
            sc1,
            probs["step1"].either,
            probs["step1"].standard_error,
            probs["step1"].fast,
            c2,
            sc2,
            probs["step2"].either,
            probs["step2"].standard_error,
            probs["step2"].fast,
        )
    ]
    lim = probs["step1"].criterion
    lon = lim["longitudinal_time_to_double_min_s"]
    html.append(f"<h3>Probability of instability under the campaign dispersions ({draws} draws per point)</h3>")
    html.append(
        "<p>The dispersions of the shipped <code>dispersed</code> Monte Carlo campaign (plant ±5 %, pitch "
        "stiffness and elevator power ±10 %, gains ±5 %; applied to both axes) on the linear closed loop "
        "with the actuators; the same draws at every point and for both designs. “Beyond the criterion”: "
        "a draw whose closed loop diverges faster than MIL-F-8785C allows the vehicle's class "
        f"{esc(lim['class'])}, category {esc(lim['category'])}, level {lim['level']} (a spiral doubling in "
        f"less than {lim['spiral_time_to_double_min_s']:g} s; "
        + ("no other divergence" if lon is None else f"other divergences doubling in less than {lon:g} s")
        + f"; {esc(lim['source'])}), the handling-quality reading; “any root right of the axis”: the strict "
        "count, where a mode left neutral on the axis (the spiral of step 2) counts as a coin toss; "
        "“fast”: a divergence doubling in less than 20 s. ± one binomial standard error.</p>"
    )
    html.append(
        table(
            [
                "Mach",
                "P beyond the criterion [%] (1)",
                "P any root right of the axis [%] (1)",
                "P fast [%] (1)",
                "P beyond the criterion [%] (2)",
                "P any root right of the axis [%] (2)",
                "P fast [%] (2)",
            ],
            pr_rows,
            left_columns=1,
        )
    )
    return Section(id="robustness", title=title, html="\n".join(html))
