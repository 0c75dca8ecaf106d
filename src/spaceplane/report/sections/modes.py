"""Report section: unaugmented dynamic stability (paper §4, eqs 16-21, Fig. 7, Table 3 at K = 0)."""

from __future__ import annotations

from spaceplane.control.regions import mil_region, paper_region
from spaceplane.dynamics.modes import LATERAL_MODES, MODE_LABELS, MODE_NAMES, analyse_modes, default_machs, mode_map
from spaceplane.errors import SpaceplaneError
from spaceplane.plots.modes import plot_figure_7a, plot_figure_7b, plot_mode_map
from spaceplane.report.builder import Section
from spaceplane.report.html import ON_AXIS, comparison_html, esc, figure, fmt, fmt_root, table
from spaceplane.verification.modes import compare_claims, compare_unaugmented, published_modes

__all__ = ["TITLE", "NARRATIVE", "GRAVITY_TEXT", "design_goals", "answer", "build"]

TITLE = "Unaugmented dynamic stability (§4, eqs 16-21, Fig. 7)"

NARRATIVE = (
    "Eq (16) with the forces of eqs (17)-(18) is linearised at each reference point by the complex step "
    "(exact to rounding; checked against central differences in the tests). The reference points are not "
    "equilibria (the ascent accelerates): the state derivative there is kept as the model's drift. Modes are "
    "classified by participation factors from the right and left eigenvectors, so that the short period is "
    "still found when it splits into two real roots. Choices where the paper is silent or in error: u is the "
    "body x-velocity; forces use the dynamic pressure of the perturbed speed; body-axis C_X0, C_Z0 are "
    "the reference conditions' CL0, CD0 rotated by alpha0; the reference is trimmed in pitch "
    "(C_m0 = 0); p-derivatives replace eq (18)'s beta-dot terms; rolling and yawing moments use the span b "
    "(Appendix 1), not the chord printed in eq (17); side-force gravity {gravity}. "
    "Moments of inertia along the trajectory: the file's inertia data as a function of the flown mass "
    "(the paper interpolates between take-off and landing values). A real root lambda is given with its "
    "time constant tau = -1/lambda (positive = convergent; the paper's T = 1/Re of §4.2 is -tau)."
)

GRAVITY_TEXT = {
    "paper": "m g sin(Phi) as printed (option: m g cos(theta) sin(Phi))",
    "exact": "m g cos(theta) sin(Phi) (the vehicle file's choice; eq (17) prints m g sin(Phi))",
}


def _points(ctx, config):
    vehicle = ctx.vehicle
    reference = ctx.conditions

    def compute():
        lo, hi = reference.mach_range
        machs = [m for m in default_machs(vehicle, config) if lo - 1e-12 <= m <= hi + 1e-12]
        return analyse_modes(vehicle, machs, config=config, reference=reference)

    return ctx.cached(f"modes:{config}:{reference.source}", compute)


def _ascent(ctx):
    return ctx.ascent


def _mode_text(mode):
    ev = mode.eigenvalues
    if mode.oscillatory:
        return (
            f"{fmt_root(ev[0].real)} ± {fmt(abs(ev[0].imag))}i (ω0 {fmt(mode.omega_n, 3)} rad/s, ζ {fmt(mode.zeta, 3)})"
        )
    if all(abs(z.real) < ON_AXIS for z in ev):
        return ", ".join(fmt_root(z.real) for z in ev)
    return ", ".join(fmt_root(z.real) for z in ev) + " (τ " + ", ".join(fmt(t, 3) for t in mode.time_constant_s) + " s)"


def _unstable(mode) -> bool:
    """A root to the right of the imaginary axis (beyond rounding: roots on the axis are neutral)."""
    return bool(any(z.real >= ON_AXIS for z in mode.eigenvalues))


def design_goals(ctx):
    """The step-1 design goals as the design result has them (its assigned closed-loop roots), or {}.

    The design section computes the same step-1 design (cached once per report); a vehicle whose
    design fails has no goal to draw.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.report.sections.design import step1_points
    >>> from spaceplane.vehicles import load_vehicle
    >>> ctx = ReportContext(vehicle=load_vehicle("navion"), out=Path(tempfile.mkdtemp()))
    >>> goals = design_goals(ctx)
    >>> sorted(goals)
    ['dutch_roll', 'roll', 'short_period', 'spiral']
    >>> goals["dutch_roll"] == step1_points(ctx)[0].lateral.modes["dutch_roll"][0]   # the design's assigned root
    True
    """
    from spaceplane.report.sections.design import step1_points

    try:
        step1 = step1_points(ctx)
    except SpaceplaneError:
        return {}
    if not step1:
        return {}
    p = step1[0]
    goals = {"short_period": p.longitudinal.modes["short_period"][0]}
    if p.lateral is not None:  # a longitudinal-only vehicle has no lateral goal
        goals.update({m: p.lateral.modes[m][0] for m in LATERAL_MODES})
    return goals


def answer(clean, mmap=None, lateral: bool = True) -> tuple:
    """The question 'stable at each Mach number, unaugmented?' answered from the computed modes
    (the longitudinal ones alone with ``lateral`` False: a vehicle without lateral derivatives).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")
    >>> ctx = ReportContext(vehicle=v, out=Path(tempfile.mkdtemp()))
    >>> clean = analyse_modes(v, [0.158], config="clean", reference=ctx.conditions)
    >>> all(z.real < 0 for p in clean for m in MODE_NAMES for z in p.modes[m].eigenvalues)   # every root stable
    True
    >>> question, body = answer(clean)
    >>> question, "<li>Mach 0.158: every mode stable</li>" in body
    ('Is the vehicle stable at each Mach number, unaugmented?', True)
    """
    names = [m for m in MODE_NAMES if lateral or m not in LATERAL_MODES]
    groups: dict[tuple[str, ...], list[float]] = {}
    for p in clean:
        bad = tuple(m for m in names if _unstable(p.modes[m]))
        groups.setdefault(bad, []).append(p.mach)
    lines = []
    for bad, machs in groups.items():
        where = "Mach " + ", ".join(f"{m:g}" for m in machs)
        if not bad:
            lines.append(f"<li>{where}: every mode stable</li>")
        else:
            lines.append(f"<li>{where}: " + ", ".join(f"{MODE_LABELS[m]} unstable" for m in bad) + "</li>")
    points = f"the {len(clean)} reference points" if len(clean) > 1 else "its one reference point"
    scope = (
        f"Without augmentation, at {points} ({esc(clean[0].config)} configuration, reference: "
        f"{esc(clean[0].reference)}):"
    )
    body = f"<p>{scope}</p><ul>{''.join(lines)}</ul>"
    if mmap is not None:
        summary = mmap.summary()
        spans = [
            f"{MODE_LABELS[m]} at Mach " + "; ".join(f"{a:.2f}–{b:.2f}" for a, b in summary[m]["unstable"])
            for m in names
            if summary[m]["unstable"]
        ]
        body += (
            f"<p>Along the flown ascent ({len(mmap.mach)} Mach numbers): "
            + ("; ".join(spans) + " unstable." if spans else "every mode stable.")
            + "</p>"
        )
    return ("Is the vehicle stable at each Mach number, unaugmented?", body)


def build(ctx):
    """The §4 section: the unaugmented modes at the reference points (Fig. 7) and along the ascent,
    with the paper's values beside them for the paper's vehicle.

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where the vehicle file has no derivative table.

    Examples
    --------
    >>> import dataclasses, tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")
    >>> s = build(ReportContext(vehicle=v, out=Path(tempfile.mkdtemp())))
    >>> s.skipped, s.html.count("<figure>"), "every mode stable" in s.answer[1]   # Fig. 7 (a) and (b)
    ('', 2, True)
    >>> build(ReportContext(vehicle=dataclasses.replace(v, derivatives={}), out=Path(tempfile.mkdtemp()))).skipped
    'the vehicle file has no derivative tables'
    """
    vehicle = ctx.vehicle
    configs = list(vehicle.derivatives)
    if not configs:
        return Section(id="modes", title=TITLE, skipped="the vehicle file has no derivative tables")
    main = "clean" if "clean" in configs else configs[0]
    clean = _points(ctx, main)
    canard = _points(ctx, "canard") if "canard" in configs and main != "canard" else []
    parts = [f"<p>{esc(NARRATIVE.format(gravity=GRAVITY_TEXT[vehicle.environment.gravity_components]))}</p>"]
    paper = ctx.has_paper  # the paper's regions and values belong beside the paper's vehicle only
    acceptable, desired = (paper_region(), mil_region(1)) if paper else (None, None)
    published = published_modes() if paper else None
    goals = design_goals(ctx)
    cap_a = ["Fig. 7 (a) short period and phugoid"]
    if canard:
        cap_a.append("open squares: with canards")
    if goals:
        cap_a.append("star: the step-1 design goal of the short period (as the design section assigns it)")
    if paper:
        cap_a += [
            "dashed: the 'acceptable' region (the paper's step-2 region, reconstructed from Tables 3 and 5)",
            "open circles: the paper's unaugmented values (Table 3, Mach 1.5 and 2, zero gains)",
        ]
    parts.append(
        figure(
            ctx.save_figure(
                "fig7a", plot_figure_7a(clean, canard, acceptable=acceptable, published=published, goals=goals)
            ),
            "; ".join(cap_a),
        )
    )
    absent = vehicle.absent_axes(main).get("lateral")  # a longitudinal-only file: no lateral modes to show
    if absent:
        parts.append(f"<p>No lateral modes (Fig. 7 (b) and the table's lateral columns): {esc(absent)}.</p>")
    else:
        parts.append(_figure_7b(ctx, clean, canard, paper, desired, acceptable, goals))

    # The unaugmented eigenvalue table.
    shown = [m for m in MODE_NAMES if not (absent and m in LATERAL_MODES)]
    rows = [[f"{p.mach:g}", p.config] + [_mode_text(p.modes[m]) for m in shown] for p in clean + canard]
    parts.append(
        "<h3>Unaugmented eigenvalues [1/s]</h3>"
        + table(["Mach", "config"] + [MODE_LABELS[m] for m in shown], rows, left_columns=len(shown) + 2)
    )
    ctx.write_json("data/modes_unaugmented.json", {"points": [p.to_dict() for p in clean + canard]})
    for p in clean:
        for part, model in (("longitudinal", p.model.longitudinal()), ("lateral", p.model.lateral())):
            if part == "lateral" and absent:
                continue
            ctx.write_text(f"data/matrices/M{p.mach:g}_{p.config}_{part}_A.csv", model.to_csv("A"))
            ctx.write_text(f"data/matrices/M{p.mach:g}_{p.config}_{part}_B.csv", model.to_csv("B"))
    return _rest(ctx, vehicle, main, clean, canard, parts)


def _figure_7b(ctx, clean, canard, paper, desired, acceptable, goals) -> str:
    """Fig. 7 (b): the lateral modes at the reference points, with its caption."""
    cap_b = ["Fig. 7 (b) dutch roll, roll and spiral"]
    if canard:
        cap_b.append("open squares: with canards")
    if goals:
        cap_b.append(
            "stars" + (" and dotted line" if len({p.mach for p in clean}) > 1 else "") + ": the step-1 design goals"
        )
    if paper:
        cap_b.append(
            f"dutch roll 'desired' (shaded, dash-dotted: {desired.source}) and 'acceptable' (dashed: the "
            "paper's step-2 region, reconstructed); roll acceptable T ≤ 3 s and spiral λ ≤ 0 as stated "
            "in §5.3"
        )
    return figure(
        ctx.save_figure(
            "fig7b",
            plot_figure_7b(
                clean,
                canard,
                desired=desired,
                acceptable=acceptable,
                desired_label="desired (MIL L1)",
                acceptable_label="acceptable",
                goals=goals,
            ),
        ),
        "; ".join(cap_b),
    )


def _rest(ctx, vehicle, main, clean, canard, parts):
    """The section after the eigenvalue table: the notes, the mode map along the ascent, the comparisons."""
    absent = vehicle.absent_axes(main).get("lateral")  # no lateral modes: the longitudinal ones alone
    geo_note = _vehicle_note(vehicle, main)
    if geo_note:
        parts.insert(1, f"<p>{esc(geo_note)}</p>")
    if vehicle.ascent is None or vehicle.polar is None or vehicle.engine is None:
        parts.append(
            "<p>The vehicle file has no constant-Q ascent ([ascent], [aerodynamics.polar], "
            "[propulsion]): the mode map along the ascent does not apply; the modes above are at the "
            "file's reference conditions.</p>"
        )
        return _finish(ctx, vehicle, clean, canard, parts, [], answer(clean, lateral=not absent))
    # Mode map along the computed ascent.
    _ascent(ctx)  # the flown ascent first (computed once, on the context), as the other sections
    n = 60 if ctx.quick else 211
    mmap = ctx.cached(
        f"mode_map:{main}:{n}", lambda: mode_map(vehicle, n_points=n, config=main, reference=ctx.conditions)
    )
    parts.append(
        figure(
            ctx.save_figure("mode_map", plot_mode_map(mmap, lateral=not absent)),
            f"Mode map: every {'' if not absent else 'longitudinal '}mode along the computed ascent at {n} Mach numbers",
        )
    )
    parts.append('<p>The map\'s numbers: <a href="data/mode_map.csv">mode_map.csv</a>.</p>')
    ctx.write_text("data/mode_map.csv", mmap.to_csv())
    summary = mmap.summary()
    ctx.write_json("data/mode_map_summary.json", summary)

    def spans(iv):
        return "; ".join(f"{a:.2f}–{b:.2f}" for a, b in iv) or "never"

    parts.append(
        "<h3>Where each mode changes character (mode map)</h3>"
        + table(
            ["mode", "unstable (Mach)", "two real roots (Mach)"],
            [
                [
                    MODE_LABELS[m],
                    spans(summary[m]["unstable"]),
                    spans(summary[m]["non_oscillatory"]) if m in ("short_period", "phugoid", "dutch_roll") else "–",
                ]
                for m in MODE_NAMES
                if not (absent and m in LATERAL_MODES)
            ],
            left_columns=3,
        )
    )
    coupled = [] if absent else summary.get("roll_spiral_coupled") or []
    if coupled:
        parts.append(
            '<div class="note"><p><b>Between the reference points.</b> Where C_nβ changes sign, '
            f"roll and spiral merge into one lateral oscillation "
            f"(Mach {spans(coupled)}), and the lateral roots exchange character before the dutch roll "
            "splits into two real roots; the labels there follow the eigenvectors and are "
            f"necessarily ambiguous. The {len(clean)} reference points step over this region. The "
            "derivatives between them are interpolated linearly, so the exact Mach numbers are only as "
            "good as that interpolation.</p></div>"
        )

    return _finish(ctx, vehicle, clean, canard, parts, [], answer(clean, mmap, lateral=not absent))


def _vehicle_note(vehicle, config) -> str:
    """One sentence on the vehicle-specific inputs of the equations (axes, inertia products, speed terms)."""
    table = vehicle.derivative_table(config)
    bits = []
    if table.meta.get("axes", "body") == "stability":
        bits.append("its derivatives are in stability axes and are rotated to body axes at each point's α0")
    if table.meta.get("CX_u_includes_thrust"):
        bits.append("its C_Xu includes the thrust term C_Tu, which is removed once (constant thrust)")
    ref = vehicle.reference_conditions
    if vehicle.mass.Ixz_kgm2 or (ref is not None and "Ixz_kgm2" in ref):
        bits.append("the inertia tensor has a product of inertia I_xz")
    if ref is not None and ref.meta.get("trim"):
        bits.append("the reference is trimmed (CL and thrust from a force balance)")
    bits.append(f"gravity components: {vehicle.environment.gravity_components}")
    return f"This vehicle ({vehicle.name}): " + "; ".join(bits) + "."


def _finish(ctx, vehicle, clean, canard, parts, comparisons, the_answer=()):
    import numpy as np

    if ctx.has_paper:
        comp = compare_unaugmented(clean)
        if comp is not None:
            comp = ctx.scoring.apply(comp)
            comparisons.append(comp)
            ctx.write_json("data/table_3_unaugmented_comparison.json", comp.to_dict())
            parts.append(
                "<h3>Table 3 at Mach 1.5 and 2 (step-2 gains are zero there: unaugmented)</h3>"
                + comparison_html(comp, ctx.scoring.paper_label)
            )
        comp = ctx.scoring.apply(compare_claims(clean, canard))
        comparisons.append(comp)
        parts.append("<h3>The paper's claims (§4.2, §7)</h3>" + comparison_html(comp, ctx.scoring.paper_label))
        parts.append(
            '<div class="note"><p><b>Phugoid.</b> Table 2 and Table 3 give the phugoid only with the '
            "short-period feedback; at Mach 1.5 and 2 the step-2 gains are zero, so those entries are "
            "the unaugmented phugoid and are compared above: the stated equations give it 5-12 % off the "
            "printed values, beyond the printing and the rounding of the inputs (about 0.2 %), and further off "
            "above Mach 3 (see the design section's note on the phugoid); the augmented comparison belongs "
            "to the stability-augmentation section.</p></div>"
        )
    lon_coupling = max(p.model.coupling() for p in clean)
    parts.append(
        f"<p>Largest longitudinal-lateral coupling entry of A and B at the reference points: "
        f"{lon_coupling:g} (β0 = 0). Reference drift f(x0) at Mach {clean[0].mach:g}: "
        f"u̇ = {clean[0].model.drift[2]:.3g} m/s², α̇ = {np.degrees(clean[0].model.drift[0]):.3g} deg/s.</p>"
    )
    return Section(id="modes", title=TITLE, html="\n".join(parts), comparisons=comparisons, answer=the_answer)
