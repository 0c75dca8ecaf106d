"""Report section: the reference ascent (paper §3, Fig. 4, Table A.1)."""

from __future__ import annotations

from spaceplane.plots.trajectory import FIGURE_4, plot_figure_4
from spaceplane.report.builder import Section
from spaceplane.report.html import comparison_html, esc, figure, table
from spaceplane.trajectory import ramp_end_transient
from spaceplane.verification.paper import paper_vehicle, published_values
from spaceplane.verification.trajectory import (
    INITIAL_ANCHOR,
    MACH_1_5_ANCHOR,
    MACH_1_5_NOTE,
    compare_initial_condition,
    compare_reference_conditions,
    compare_table_1,
    initial_note,
)

__all__ = ["TITLE", "TITLE_OTHER", "ascent", "build"]

TITLE = "Reference ascent trajectory (§3, Fig. 4, Table A.1)"
#: The title for a vehicle that is not the paper's (Table A.1 holds the NAL Spaceplane's numbers).
TITLE_OTHER = "Reference ascent trajectory (§3, Fig. 4)"


def ascent(ctx):
    """The report's flown ascent: the one its reference points carry.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> flown = ascent(ReportContext(vehicle=v, out=Path(tempfile.mkdtemp())))
    >>> flown.final.mach == v.ascent.final_mach, flown.options["dynamic_pressure_Pa"] == v.ascent.dynamic_pressure_Pa
    (True, True)
    >>> ascent(ReportContext(vehicle=load_vehicle("navion"), out=Path(tempfile.mkdtemp()))) is None   # nothing to fly
    True
    """
    return ctx.ascent


def build(ctx):
    """The §3 section: the constant-dynamic-pressure reference ascent (Fig. 4, Table A.1).

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where the vehicle file has no ascent, polar or engine.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> s = build(ReportContext(vehicle=load_vehicle("navion"), out=Path(tempfile.mkdtemp())))
    >>> s.title == TITLE_OTHER, s.skipped.endswith("so there is no constant-dynamic-pressure ascent to fly")
    (True, True)
    >>> s.skipped.split(",")[0]                                 # a textbook aircraft has none of the three
    'the vehicle file has no [ascent] or [aerodynamics.polar] or [propulsion] table'
    """
    vehicle = ctx.vehicle
    missing = [
        t
        for t, v in (
            ("[ascent]", vehicle.ascent),
            ("[aerodynamics.polar]", vehicle.polar),
            ("[propulsion]", vehicle.engine),
        )
        if v is None
    ]
    if missing:  # a conventional aircraft: no constant-Q ascent to fly
        return Section(
            id="trajectory",
            title=TITLE if ctx.has_paper else TITLE_OTHER,
            skipped=f"the vehicle file has no {' or '.join(missing)} table, so there is no "
            "constant-dynamic-pressure ascent to fly",
        )
    result = ascent(ctx)
    scoring = ctx.scoring
    # the paper's Table A.1, for the paper's vehicle only (from the embedded NAL file)
    reference = paper_vehicle().reference_conditions if ctx.has_paper else None
    ctx.write_text("data/ascent_history.csv", result.history_csv())
    ctx.write_json("data/ascent.json", result.to_dict())
    figs = plot_figure_4(result, reference)
    parts = [
        f"<p>Constant dynamic pressure Q = {vehicle.ascent.dynamic_pressure_Pa / 1e3:g} kPa from Mach "
        f"{vehicle.ascent.initial_mach:g} to Mach {result.final.mach:g}, reached at t = "
        f"{result.final.time_s:.1f} s. Atmosphere: {esc(result.options['atmosphere'])}. "
        f'Time histories: <a href="data/ascent_history.csv">ascent_history.csv</a>.</p>'
    ]
    parts.append("".join(figure(ctx.save_figure(f"fig{k}", fig), FIGURE_4[k][0]) for k, fig in figs.items()))
    if vehicle.ascent.thrust_ramp_s > 0 and result.final.time_s > vehicle.ascent.thrust_ramp_s + 6.0:
        rt = ramp_end_transient(vehicle, result)
        parts.append(
            f'<div class="note" id="ramp-end-step"><p><b>The step in α and CL at t = {rt.ramp_s:g} s</b> '
            f"(Fig. 4 b, f) is the model's response to the end of the thrust ramp (eq 14), not an artefact. "
            f"Eq (15') makes α an algebraic function of the thrust and the flight-path angle γ, and γ has a "
            f"fast mode (λ = {rt.fast_root_per_s:.2f} 1/s). While the thrust ramps up, γ lags its quasi-steady "
            f"value and α sits above its own; at the ramp's end dT/dt jumps by "
            f"{rt.thrust_rate_jump_Nps / 1e3:.1f} kN/s, the lag goes, and by t = {rt.time_min_s:.1f} s α has "
            f"fallen from {rt.alpha_deg:.3f}° to {rt.alpha_min_deg:.3f}° ({rt.alpha_drop_percent:.1f} %), "
            f"CL by {rt.CL_drop_percent:.1f} %. The first-order estimate (∂α/∂γ)(∂γ̇/∂T)Δ(dT/dt)/λ² gives "
            f"{rt.predicted_drop_deg:.3f}°; the drop scales with the jump of dT/dt (a 120 s ramp gives a "
            f"third of it), and an independent integrator (DOP853, rtol 1e-12) flies the same values.</p></div>"
        )
    comparisons = []
    init = result.initial
    published = published_values("ascent_initial") if ctx.has_paper else None
    if published:
        comp = scoring.apply(compare_initial_condition(result, published))
        comparisons.append(comp)
        note = initial_note(result, published, first_mach=float(vehicle.polar.mach[0]))
        parts.append(
            "<h3>Initial condition (§3.3)</h3>"
            + comparison_html(comp, scoring.paper_label)
            + f'<div class="note" id="{INITIAL_ANCHOR}"><p><b>Below Table 1.</b> {esc(note)}</p></div>'
        )
    else:
        parts.append(
            "<h3>Initial condition</h3>"
            + table(
                ["h_I [m]", "V_I [m/s]", "α_I [deg]", "T_I [kN]"],
                [[init.h_m, init.V_mps, init.alpha_deg, init.thrust_N / 1e3]],
                left_columns=0,
            )
        )
    rows = [
        [p.mach, p.time_s, p.mass_kg / 1e3, p.alpha_deg, p.gamma_deg, p.V_mps, p.h_m, p.thrust_N / 1e3, p.CL, p.CD]
        for p in result.reference_points
    ]
    parts.append(
        "<h3>Computed reference points</h3>"
        + table(
            ["Mach", "time [s]", "m [t]", "α0 [deg]", "γ0 [deg]", "V0 [m/s]", "h0 [m]", "T0 [kN]", "CL,0", "CD,0"],
            rows,
            left_columns=0,
        )
    )
    ctx.write_json("data/reference_points.json", [p.to_dict() for p in result.reference_points])
    if reference is not None:
        comp = scoring.apply(compare_reference_conditions(result, reference))
        comparisons.append(comp)
        ctx.write_json("data/table_A1_comparison.json", comp.to_dict())
        parts.append(
            f"<h3>Table A.1 beside the computed ascent</h3><p>{esc(reference.source)}.</p>"
            + comparison_html(comp, scoring.paper_label)
        )
        parts.append(
            f'<div class="note" id="{MACH_1_5_ANCHOR}"><p><b>Table A.1, Mach 1.5 row.</b> '
            f"{esc(MACH_1_5_NOTE)}</p></div>"
        )
        comp1 = scoring.apply(compare_table_1(vehicle, reference))
        comparisons.insert(0, comp1)
        ctx.write_json("data/table_1_consistency.json", comp1.to_dict())
        parts.append(
            "<h3>Table 1 at Table A.1's angles of attack</h3><p>The lift and drag polynomials of "
            "Table 1 (drag × 1.1) evaluated at each row's α0 and Mach number, beside Table A.1's CL0, "
            "CD0: a check that the paper's two tables, and our transcription, agree.</p>"
            + comparison_html(comp1, scoring.paper_label)
        )
        dt = [abs(c.difference) for c in comp.cells if c.column == "time"]
        parts.append(
            f'<div class="note" id="table-a1-times"><p><b>Why times differ by {min(dt):.1f}–{max(dt):.1f} s.'
            "</b> The paper prints each row at an integrator output step near the Mach number; we locate "
            "the exact crossing by event detection.</p></div>"
        )
    return Section(
        id="trajectory", title=TITLE if ctx.has_paper else TITLE_OTHER, html="\n".join(parts), comparisons=comparisons
    )
