"""Report section: stability augmentation (paper §5, eqs 22-32, Figs. 8-12, Tables 2-6)."""

from __future__ import annotations

import numpy as np

from spaceplane.control.departure import spiral_study
from spaceplane.control.design import design_points
from spaceplane.dynamics.modes import default_machs
from spaceplane.errors import SpaceplaneError
from spaceplane.plots.design import plot_figure_8, plot_figure_9, plot_figure_10, plot_figure_11, plot_figure_12
from spaceplane.report.builder import Section
from spaceplane.report.html import ON_AXIS, column_formatter, comparison_html, esc, figure, fmt, fmt_root, table
from spaceplane.verification.design import compare_design

__all__ = [
    "TITLE",
    "NARRATIVE",
    "PAPER_REGION_TEXT",
    "LON_COLS",
    "LAT_COLS",
    "region_text",
    "step1_points",
    "answer",
    "build",
]

TITLE = "Stability augmentation: output feedback, handling-quality regions, sensitivities (§5, Figs. 8-12)"

NARRATIVE = (
    "Feedback (eqs 22, 26, 27): Δδe = K1 Δα + K2 Δq; Δδa = K3 Δp + K4 ΔΦ; Δδr = K5 Δβ + K6 Δr. Gain units: K1, K4, "
    "K5 in deg/deg (= rad/rad), K2, K3, K6 in s. Step 1 assigns the short period to {sp} (one input: "
    "the condition det(I − F(λI − A)⁻¹B) = 0 is linear in K1, K2 and solved exactly){lat}. Step 2 minimises ‖K‖² with the "
    "region's modes inside the region (SLSQP with smooth constraints on each mode's quadratic factor, gradients "
    "from eq 24), the phugoid free as in the paper; {region}. The problem has local minima: the optimum reached from "
    "the step-1 gains (along the paper's penalty cost, as its MINF1) and the best one found (several starts) are "
    "both reported; at Mach 10 the boundary between the two basins passes close to the descent from the step-1 "
    "gains, so which one 'the optimum from step 1' is depends on the descent (ours: penalty weight 100, BFGS to "
    "1e-9, then SLSQP). Sensitivities S = (dλ/λ)/(dK/K) (eq 25) for real and imaginary parts separately; for a root "
    "with |λ| < 10⁻³ 1/s dλ/dK itself (Table 6, footnote). Deflections by eq (23): the short-period eigenvector "
    "scaled to Δα = 1°, the dutch-roll eigenvector to Δβ = 1°."
)

LON_COLS = (("sp_re", "Re SP"), ("sp_im", "Im SP"), ("ph_re", "Re Ph"), ("ph_im", "Im Ph"))
LAT_COLS = (("dr_re", "Re dr"), ("dr_im", "Im dr"), ("ro_re", "Re ro"), ("s_re", "Re s"))


def _run(ctx, step):
    vehicle = ctx.vehicle
    reference = ctx.conditions
    lo, hi = reference.mach_range
    machs = [m for m in default_machs(vehicle) if lo - 1e-12 <= m <= hi + 1e-12]
    return design_points(vehicle, machs, step=step, reference=reference)  # step 2 in the vehicle's own region


def step1_points(ctx):
    """The report's step-1 design (computed once; Fig. 7 draws its assigned roots as the goals).

    Examples
    --------
    >>> import math, tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> ctx = ReportContext(vehicle=load_vehicle("navion"), out=Path(tempfile.mkdtemp()))
    >>> points = step1_points(ctx)
    >>> [p.mach for p in points], step1_points(ctx) is points   # its one reference point; computed once
    ([0.158], True)
    >>> lat = points[0].lateral.modes                           # class I, category B: T_R,max 1.4 s, T_2,min 20 s
    >>> bool(abs(lat["roll"][0].real + 2 / 1.4) < 1e-9), bool(abs(lat["spiral"][0].real + math.log(2) / 40) < 1e-9)
    (True, True)
    """
    return ctx.cached("design:step1", lambda: _run(ctx, 1))


def _lateral_roots(point) -> str:
    """'dutch roll ..., roll ..., spiral ...' of a design point's lateral modes."""
    lat = point.lateral.modes
    return f"dutch roll {_root(lat['dutch_roll'])}, roll {_root(lat['roll'])}, spiral {_root(lat['spiral'])}"


#: The step-2 region sentence of the paper's reconstructed region (the vehicle file's ``[design]`` says which).
PAPER_REGION_TEXT = (
    "the region is the reconstruction of the paper's 'acceptable' contours (short period Re ≤ −0.625, ω0 ≥ 1.25; "
    "dutch roll Re ≤ −0.125, ω0 ≥ 0.70; roll T ≤ 3 s; spiral ≤ 0), since its Fig. 7 contours are not in the text"
)


def region_text(vehicle) -> str:
    """The narrative's sentence on the step-2 region: the vehicle's own (its file's ``[design]``, else
    MIL-F-8785C at its class, category and level).

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> region_text(load_vehicle()) == PAPER_REGION_TEXT         # the NAL file asks for the paper's region
    True
    >>> region_text(load_vehicle("navion"))
    "the region is the vehicle's own: MIL-F-8785C level 1, class I, category B"
    """
    from spaceplane.control.goals import design_basis
    from spaceplane.control.regions import get_region

    basis = design_basis(vehicle)
    if basis.region == "paper":
        return PAPER_REGION_TEXT
    region = get_region(basis.region, cls=basis.hq_class, category=basis.category)
    return f"the region is the vehicle's own: {region.source or region.name}"


def _points(ctx):
    step1 = step1_points(ctx)
    step2 = ctx.cached("design:step2", lambda: _run(ctx, 2))
    return step1, step2, ctx.conditions


def _root(roots):
    z = roots[0]
    if len(roots) == 2 and abs(z.imag) > 0:
        return f"{fmt_root(z.real)} ± {fmt(abs(z.imag))}i"
    return ", ".join(fmt_root(r.real) for r in roots)


def _unstable_modes(point) -> list:
    """Closed-loop modes of a design point with a root right of the axis (beyond rounding)."""
    modes = {**point.longitudinal.modes, **(point.lateral.modes if point.lateral is not None else {})}
    return [m for m, roots in modes.items() if any(z.real >= ON_AXIS for z in roots)]


def _design_line(name, points) -> str:
    bad = {p.mach: _unstable_modes(p) for p in points}
    unstable = {m: b for m, b in bad.items() if b}
    if not unstable:
        verdict = "closed loop stable at every Mach number"
    else:
        verdict = "closed loop unstable: " + "; ".join(
            f"Mach {m:g} ({', '.join(b).replace('_', ' ')})" for m, b in unstable.items()
        )
    axis, key = ("lateral", "K_lat") if points[0].lateral is not None else ("longitudinal", "K_lon")
    norms = [getattr(p, axis).norm for p in points]
    size = fmt(norms[0], 3) if len(norms) == 1 else f"{fmt(min(norms), 3)}–{fmt(max(norms), 3)}"
    where = "at every Mach number" if len(points) > 1 else f"at Mach {points[0].mach:g}"
    verdict = verdict.replace("at every Mach number", where)
    return f"<li><b>{name}</b>: {verdict}; {axis} gain norm ‖{key}‖ {size} (deg/deg and s)</li>"


def answer(step1, step2) -> tuple:
    """The two designs in a few lines: stability, gain size, where step 2 is the open loop or infeasible.

    Examples
    --------
    >>> import tempfile
    >>> import numpy as np
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")
    >>> ctx = ReportContext(vehicle=v, out=Path(tempfile.mkdtemp()))
    >>> step1 = step1_points(ctx)
    >>> step2 = design_points(v, [0.158], step=2, region="paper", reference=ctx.conditions)
    >>> question, body = answer(step1, step2)
    >>> question
    'The two designs: do they stabilise the vehicle, and at what gains?'
    >>> "step 2 needs no feedback" in body, bool(np.any(step2[0].lateral.gains))   # the open loop is in the region
    (True, False)
    >>> body.count("closed loop stable at Mach 0.158")          # both designs
    2
    """
    p = step1[0]
    goals = f"short period {_root(p.longitudinal.modes['short_period'])}" + (
        f", {_lateral_roots(p)} [1/s]" if p.lateral is not None else " [1/s] (no lateral axis)"
    )
    lines = [
        _design_line("Step 1 (pole assignment)", step1),
        _design_line("Step 2 (minimum norm in the region)", step2),
    ]
    open_loop = [
        q.mach for q in step2 if (q.lateral is None or not np.any(q.lateral.gains)) and not np.any(q.longitudinal.gains)
    ]
    infeasible = [q.mach for q in step2 if q.feasible and not all(q.feasible.values())]
    extra = []
    if open_loop:
        extra.append(
            "step 2 needs no feedback (the open loop lies in the region) at Mach "
            + ", ".join(f"{m:g}" for m in open_loop)
        )
    if infeasible:
        extra.append("no step-2 design lies in the region at Mach " + ", ".join(f"{m:g}" for m in infeasible))
    region = step2[0].region or "the region"
    machs = (
        f"{len(step1)} Mach numbers ({step1[0].mach:g}–{step1[-1].mach:g})"
        if len(step1) > 1
        else f"Mach {step1[0].mach:g}"
    )
    body = (
        f"<p>Output feedback of eqs (22), (26), (27) at {machs}; step 1 assigns {goals}; step 2 minimises the "
        f"gains with the modes in the region '{esc(region)}'.</p><ul>{''.join(lines)}</ul>"
        + (f"<p>{esc('; '.join(extra))}.</p>" if extra else "")
    )
    return ("The two designs: do they stabilise the vehicle, and at what gains?", body)


def _gain_table(step1, step2) -> str:
    """The gains of both designs at each Mach number, with their norms and the lateral solution count."""
    columns = []  # the numbers of each gain column, formatted alike
    for p1, p2 in zip(step1, step2):
        columns.append(
            [
                *p1.longitudinal.gains,
                *p1.lateral.gains,
                p1.lateral.norm,
                *p2.longitudinal.gains,
                *p2.lateral.gains,
                p2.lateral.norm,
                p2.from_step1[1].norm,
            ]
        )
    formats = [column_formatter([row[j] for row in columns]) for j in range(len(columns[0]))] if columns else []
    rows = []
    for p1, values in zip(step1, columns):
        text = [f(v) for f, v in zip(formats, values)]
        rows.append(
            [
                f"{p1.mach:g}",
                *text[:7],
                f"{len(p1.lateral_solutions)} real / {p1.lateral_complex_solutions} (bound {p1.lateral_bound})",
                *text[7:],
            ]
        )
    return "<h3>Gains (K1, K4, K5 deg/deg; K2, K3, K6 s)</h3>" + table(
        [
            "Mach",
            "K1",
            "K2",
            "K3",
            "K4",
            "K5",
            "K6",
            "‖K_lat‖",
            "lateral solutions",
            "K1 (2)",
            "K2 (2)",
            "K3 (2)",
            "K4 (2)",
            "K5 (2)",
            "K6 (2)",
            "‖K_lat‖ best (2)",
            "‖K_lat‖ from step 1 (2)",
        ],
        rows,
    )


def _longitudinal_gain_table(step1, step2) -> str:
    """The pitch gains K1, K2 of both designs at each Mach number (a vehicle without a lateral axis)."""
    columns = [[*p1.longitudinal.gains, *p2.longitudinal.gains] for p1, p2 in zip(step1, step2)]
    formats = [column_formatter([row[j] for row in columns]) for j in range(4)] if columns else []
    rows = [[f"{p1.mach:g}", *(f(v) for f, v in zip(formats, values))] for p1, values in zip(step1, columns)]
    return "<h3>Gains (K1 deg/deg, K2 s; no lateral axis)</h3>" + table(["Mach", "K1", "K2", "K1 (2)", "K2 (2)"], rows)


_POLES_HEAD = (
    "<h3>Closed-loop poles [1/s]{what}</h3><p>Roots within {on:g} 1/s of the imaginary axis are shown as 0 "
    "(on the axis): neutral by structure, the rest is rounding.</p>"
)


def _pole_table(step1, step2) -> str:
    """Closed-loop poles of both designs and the departure parameters at each Mach number."""
    rows = []
    for p1, p2 in zip(step1, step2):
        f = p2.from_step1[1]
        rows.append(
            [
                f"{p1.mach:g}",
                _root(p1.longitudinal.modes["phugoid"]),
                _root(p2.longitudinal.modes["short_period"]),
                _root(p2.longitudinal.modes["phugoid"]),
                _root(f.modes["dutch_roll"]),
                _root(f.modes["roll"]),
                _root(f.modes["spiral"]),
                _root(p2.lateral.modes["dutch_roll"]),
                _root(p2.lateral.modes["roll"]),
                fmt(p1.lcdp_per_deg, 3),
                fmt(p1.cn_beta_dyn_per_deg, 3),
            ]
        )
    return _POLES_HEAD.format(what=" and departure parameters [1/deg]", on=ON_AXIS) + table(
        [
            "Mach",
            "phugoid (1)",
            "short period (2)",
            "phugoid (2)",
            "dutch roll (2, from step 1)",
            "roll (2, from step 1)",
            "spiral (2, from step 1)",
            "dutch roll (2, best)",
            "roll (2, best)",
            "LCDP (1)",
            "C_nβ,dyn (1)",
        ],
        rows,
    )


def _longitudinal_pole_table(step1, step2) -> str:
    """Closed-loop longitudinal poles of both designs at each Mach number (no lateral axis)."""
    rows = [
        [
            f"{p1.mach:g}",
            _root(p1.longitudinal.modes["short_period"]),
            _root(p1.longitudinal.modes["phugoid"]),
            _root(p2.longitudinal.modes["short_period"]),
            _root(p2.longitudinal.modes["phugoid"]),
        ]
        for p1, p2 in zip(step1, step2)
    ]
    return _POLES_HEAD.format(what="", on=ON_AXIS) + table(
        ["Mach", "short period (1)", "phugoid (1)", "short period (2)", "phugoid (2)"], rows
    )


def build(ctx):
    """The §5 section: the step-1 and step-2 output-feedback designs at the reference points,
    with their figures and, for the paper's vehicle, the paper's tables.

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where the vehicle file has no 'clean' derivative
        table or no design succeeds.

    Examples
    --------
    >>> import dataclasses, tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")                              # a textbook aircraft: one reference point, no paper values
    >>> ctx = ReportContext(vehicle=v, out=Path(tempfile.mkdtemp()))
    >>> s = build(ctx)
    >>> s.skipped, s.comparisons, s.html.count("<figure>"), "data/design_step1.json" in ctx.files
    ('', [], 1, True)
    >>> bare = ReportContext(vehicle=dataclasses.replace(v, derivatives={}), out=Path(tempfile.mkdtemp()))
    >>> build(bare).skipped                                     # nothing to design
    "the vehicle file has no 'clean' derivative table"
    """
    vehicle = ctx.vehicle
    if "clean" not in vehicle.derivatives:
        return Section(id="design", title=TITLE, skipped="the vehicle file has no 'clean' derivative table")
    try:
        step1, step2, reference = _points(ctx)
    except SpaceplaneError as exc:
        return Section(id="design", title=TITLE, skipped=f"no design: {exc}")
    machs = [p.mach for p in step1]
    fig10_machs = [m for m in (1.5, 7.1, 12.0) if machs[0] - 1e-9 <= m <= machs[-1] + 1e-9] or sorted(
        {machs[0], machs[-1]}
    )
    p0 = step1[0]
    lateral = p0.lateral is not None  # a longitudinal-only vehicle: K1, K2 and the longitudinal modes alone
    study = (
        ctx.cached("design:fig10", lambda: spiral_study(vehicle, fig10_machs, reference=reference)) if lateral else None
    )
    lat = (
        f" and the lateral poles to {_lateral_roots(p0)} (four bilinear conditions; all complex solutions are "
        "sought by Newton's method from seeded random starts with continuation in Mach, and the count is checked "
        "against the Bezout bound 6; the real ones are listed and the smallest norm is used)"
        if p0.lateral is not None
        else "; the vehicle file has no lateral axis, so there are no lateral gains (K3 to K6)"
    )
    narrative = NARRATIVE.format(sp=_root(p0.longitudinal.modes["short_period"]), lat=lat, region=region_text(vehicle))
    parts = [f"<p>{esc(narrative)}</p>"]
    curves = len(machs) > 1  # gains and deflections against Mach: for one Mach number the tables hold them
    if curves:
        parts.append(
            figure(
                ctx.save_figure("fig8", plot_figure_8(step1, step2)),
                "Fig. 8 Gains K1 [deg/deg], K2 [s] vs Mach (solid step 1, dashed step 2)",
            )
        )
        parts.append(
            figure(
                ctx.save_figure("fig9", plot_figure_9(step1, step2)),
                "Fig. 9 Controlled elevator deflection per 1° short-period amplitude in α (eq 23)",
            )
        )
    if study is not None:
        parts.append(
            figure(
                ctx.save_figure("fig10", plot_figure_10(study)),
                "Fig. 10 LCDP vs C_nβ,dyn for six spiral-root assignments (dutch roll and roll at their goals)",
            )
        )
    if curves and lateral:
        parts.append(
            figure(
                ctx.save_figure("fig11", plot_figure_11(step1, step2)),
                "Fig. 11 Lateral gains: (a) top row, to aileron K3 [s], K4 [deg/deg]; (b) bottom row, "
                "to rudder K5 [deg/deg], K6 [s]",
            )
        )
        parts.append(
            figure(
                ctx.save_figure("fig12", plot_figure_12(step1, step2)),
                "Fig. 12 Controlled rudder and aileron deflections per 1° dutch-roll amplitude in β",
            )
        )
    if not curves:
        rows = [
            [
                name,
                fmt(p.longitudinal.deflection_deg_per_deg.get("elevator", float("nan")), 3),
                *(
                    fmt(p.lateral.deflection_deg_per_deg.get(s, float("nan")), 3) if lateral else "–"
                    for s in ("aileron", "rudder")
                ),
            ]
            for name, p in (("step 1", step1[0]), ("step 2", step2[0]))
        ]
        parts.append(
            f"<p>One Mach number ({machs[0]:g}): the gains (Figs. 8 and 11) are in the table below, and "
            "the controlled deflections of Figs. 9 and 12 here.</p>"
            + table(
                [
                    "design",
                    "|δe| per 1° α (short period) [deg]",
                    "|δa| per 1° β (dutch roll) [deg]",
                    "|δr| per 1° β (dutch roll) [deg]",
                ],
                rows,
            )
        )
    ctx.write_json("data/design_step1.json", {"points": [p.to_dict() for p in step1]})
    ctx.write_json("data/design_step2_paper.json", {"points": [p.to_dict() for p in step2]})
    if study is not None:
        ctx.write_json("data/design_fig10.json", study.to_dict())

    parts.append(_gain_table(step1, step2) if lateral else _longitudinal_gain_table(step1, step2))
    parts.append(_pole_table(step1, step2) if lateral else _longitudinal_pole_table(step1, step2))

    comparisons = []
    if ctx.has_paper:
        written = set()
        for comp in compare_design(step1, step2):
            comp = ctx.scoring.apply(comp)
            comparisons.append(comp)
            ctx.write_json(f"data/{comp.label.replace(' ', '_').lower()}_comparison.json", comp.to_dict())
            parts.append(
                f"<h3>{esc(comp.label)}: {esc(comp.title)}</h3>" + comparison_html(comp, ctx.scoring.paper_label)
            )
            for anchor, title in comp.explanations.items():  # the scoreboard links to each, once
                if anchor in written:
                    continue
                written.add(anchor)
                parts.append(
                    f'<div class="note" id="{esc(anchor)}"><p><b>{esc(title)}.</b> '
                    f"{esc(comp.discrepancies[title])}</p></div>"
                )
    return Section(
        id="design", title=TITLE, html="\n".join(parts), comparisons=comparisons, answer=answer(step1, step2)
    )
