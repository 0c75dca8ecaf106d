"""Report section: rotary derivatives by piston and Newtonian theory (Appendix 2, Fig. A-4, A-5, Table A.2)."""

from __future__ import annotations

import dataclasses

import numpy as np

from spaceplane.aerodynamics import newtonian, piston
from spaceplane.aerodynamics.delta_wing import compare_delta_wing
from spaceplane.aerodynamics.nal_geometry import CALIBRATION, planform
from spaceplane.aerodynamics.rotary import PAPER_DERIVATIVES, face_pressure, table_column
from spaceplane.aerodynamics.study import at_reference_alpha, grid_convergence, nal_mesh_for, sensitivity
from spaceplane.plots.rotary import FIGURE_A5, plot_figure_a3, plot_figure_a5, plot_panel_grid
from spaceplane.report.builder import Section
from spaceplane.report.html import comparison_html, esc, figure, table
from spaceplane.verification.paper import paper_vehicle
from spaceplane.verification.rotary import SCORED, compare_table_a2, geometry_spread, trend_agreement

__all__ = ["TITLE", "ERRATA", "build"]

TITLE = "Rotary derivatives by piston theory (Appendix 2, Fig. A-4, A-5, Table A.2)"

ERRATA = [
    "Eq (A2-1) prints (w/a∞)² inside the bracket; the simple-wave law, and eqs (A2-2) and (A2-9) derived "
    "from it, have w/a∞ to the first power. We use the first power.",
    "Eqs (A2-10) and (A2-11) have opposite signs: with the outward normal, the force on a panel is −C_p n A, "
    "which (A2-11) matches and (A2-10) does not. We use −C_p n in both.",
    "Table A.2's identical rows C_lr and C_np are not a misprint: for any local pressure law, with p and r both "
    "normalised by b/2V and l, n by b, the moment-rate derivative matrix is symmetric, so C_lr = C_np exactly "
    "(our results show it to machine precision).",
    "§2's planform is not self-consistent: for any wing MAC = (2/S)∫c² dy ≥ S/b (Cauchy–Schwarz), and "
    "S/b = 532.5/29.8 = 17.87 m exceeds the stated mean chord 17.6 m. We match S and b exactly and normalise "
    "with c = 17.6 m as the paper does.",
    "The caption of Fig. A-5 (c) reads 'C_Yr, C_Yv, C_Yα' in the text; the panel holds the yaw-rate "
    "derivatives C_Yr, C_lr, C_nr.",
]


def _study(ctx):
    return ctx.cached("rotary_mesh", lambda: nal_mesh_for(ctx.vehicle))


def build(ctx):
    """The Appendix 2 section: rotary derivatives by piston theory along the ascent (Figs. A-4, A-5).

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where the vehicle file lacks the ascent, polar or
        geometry it needs.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")                              # piston theory needs the ascent, the polar and the geometry
    >>> s = build(ReportContext(vehicle=v, out=Path(tempfile.mkdtemp())))
    >>> s.id, v.ascent is None, v.polar is None, s.skipped.startswith("the vehicle file has no [ascent], [aerodynamics.polar]")
    ('rotary', True, True, True)
    """
    vehicle = ctx.vehicle
    missing = [
        t
        for t, v in (
            ("[ascent]", vehicle.ascent),
            ("[aerodynamics.polar]", vehicle.polar),
            ("geometry.length_m", vehicle.geometry.length_m),
            ("geometry.cg_from_nose_fraction", vehicle.geometry.cg_from_nose_fraction),
        )
        if v is None
    ]
    if missing:  # the panel model is the parametric NAL geometry: not for other vehicles
        return Section(
            id="rotary",
            title=TITLE,
            skipped=f"the vehicle file has no {', '.join(missing)}: the rotary-derivative study (the "
            "parametric NAL panel geometry, piston theory matched to the polar along the "
            "ascent's reference points) does not apply to it",
        )
    mesh, ref, params = _study(ctx)
    pf = planform(mesh)
    g = vehicle.geometry
    parts = []
    counts = ", ".join(f"{esc(k)} {v}" for k, v in mesh.part_counts().items())
    parts.append(
        f"<p>Panel model: the parametric NAL-like geometry scaled to the vehicle's §2 data, {mesh.n_panels} panels "
        f"({counts}); tails and winglets wetted from both sides. Reference S = {ref.area_m2:g} m², "
        f"b = {ref.span_m:g} m, c = {ref.chord_m:g} m, moment reference point at the centre of gravity "
        f"({g.cg_from_nose_fraction * 100:g} % of the length). Piston theory uses the exact simple-wave pressure "
        f"and the factor F of eq (A2-13), matched once per Mach number at α = 5° to the normal force "
        f"C_L cos α + C_D sin α of Table 1 (drag without the +10 % allowance, which is not part of the "
        f"measured force; it changes F by about 0.2 %). Newtonian theory is the modified form "
        f"(C_p,max behind a normal shock), without F.</p>"
    )
    delta = compare_delta_wing(np.array([1.4, 1.6, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0]))
    ctx.write_json("data/delta_wing.json", delta.to_dict())
    parts.append(
        "<h3>Fig. A-3: piston theory on a delta wing</h3><p>The paper compares piston theory (F = 2) "
        "on a delta wing with two more laborious methods (its refs. 9 and 24) and finds it usable down "
        "to Mach 1.4. The text gives neither the wing nor those methods' curves, so that comparison "
        "cannot be redrawn. What it lets us check is our implementation: the panel sums of eqs "
        "(A2-9)–(A2-12) on a flat delta plate (apex forward, both sides wetted) against the closed "
        "forms of the same theories, C_Nq = 4k(1/3 − h/2) and C_mq = −4k(1/4 − 2h/3 + h²/2) with k "
        "the slope of the pressure difference (first-order piston 4/M; the simple-wave law at α; "
        "modified Newtonian 2 C_p,max sin α, zero at α = 0). Data: "
        '<a href="data/delta_wing.json">delta_wing.json</a>.</p>'
    )
    parts.append(
        figure(
            ctx.save_figure("figA3", plot_figure_a3(delta)),
            f"Fig. A-3 (ours) Pitch damping of a delta plate: panel sums (circles) against closed "
            f"forms (lines), largest difference {delta.max_relative_error():.2%} "
            "(one-point panel quadrature); not the paper's comparison, whose data the text lacks",
        )
    )
    parts.append(figure(ctx.save_figure("figA4", plot_panel_grid(mesh)), "Fig. A-4 Panel grid (ours)"))
    # planform
    parts.append(
        "<h3>Planform against §2</h3>"
        + table(
            ["quantity", "§2", "panel model", "difference"],
            [
                [
                    "wing reference area S [m²]",
                    g.reference_area_m2,
                    pf["area_m2"],
                    f"{(pf['area_m2'] / g.reference_area_m2 - 1) * 100:+.2f} %",
                ],
                ["span b [m]", g.span_m, pf["span_m"], f"{(pf['span_m'] / g.span_m - 1) * 100:+.2f} %"],
                [
                    "mean aerodynamic chord [m]",
                    g.mean_chord_m,
                    pf["mac_m"],
                    f"{(pf['mac_m'] / g.mean_chord_m - 1) * 100:+.2f} %",
                ],
                [
                    "S / b, the smallest MAC any planform with this S and b can have [m]",
                    "",
                    g.reference_area_m2 / g.span_m,
                    f"{(g.reference_area_m2 / g.span_m / g.mean_chord_m - 1) * 100:+.2f} %",
                ],
            ],
        )
    )
    parts.append(
        f'<div class="note"><p><b>Calibration.</b> The paper does not give the panel grid of Fig. A-4. '
        f"The generator's defaults were calibrated on the NAL Spaceplane: three undocumented dimensions ({esc(', '.join(CALIBRATION['parameters']))}) were calibrated at "
        f"<b>Mach {CALIBRATION['mach']:g} only</b>, against {esc(', '.join(CALIBRATION['targets']))} of "
        f"Table A.2 at α0 (piston theory with F): width {params.fuselage_width_m:.3g} m, height "
        f"{params.fuselage_height_m:.3g} m, taper ratio {params.wing_taper_ratio:.3g}. Every other Mach "
        f"number below is a prediction. The wing taper sets the trapezoid's MAC "
        f"({pf['mac_m']:.2f} m); no planform could reach 17.6 m (see errata).</p></div>"
    )
    # Fig. A-5 over a Mach grid at alpha = 0
    table_a2 = vehicle.derivatives.get("clean")
    grid = (
        np.array(vehicle.ascent.reference_mach, float)
        if ctx.quick
        else np.unique(np.concatenate([np.linspace(1.5, 12.0, 43), vehicle.ascent.reference_mach]))
    )
    pr = piston.rotary_derivatives(mesh, ref, grid, [0.0], polar=vehicle.polar)
    nr = newtonian.rotary_derivatives(mesh, ref, grid, [0.0])
    paper = ctx.has_paper
    figs = plot_figure_a5(pr, nr, paper_vehicle().derivatives["clean"] if paper else None)  # the paper's markers
    parts.append(
        "<h3>Fig. A-5: derivatives at α = 0 against Mach number</h3>"
        + (
            "<p>Table A.2 markers are at α0 of Table A.1 (0 – 4.6°), the lines at α = 0 as in the paper's figure. "
            "The paper's curves are not printed in the text, so Fig. A-5 itself cannot be compared number by "
            "number.</p>"
            if paper
            else "<p>Lines at α = 0.</p>"
        )
    )
    parts.append(
        "".join(figure(ctx.save_figure(f"fig{k}", fig), FIGURE_A5[k][0] + " (ours, α = 0)") for k, fig in figs.items())
    )
    ctx.write_json("data/rotary_alpha0.json", {"piston": pr.to_dict(), "newtonian": nr.to_dict()})
    comparisons = []
    if table_a2 is not None:
        mach, alpha, ours, factor = at_reference_alpha(vehicle, mesh, ref)
        _, _, newt, _ = at_reference_alpha(vehicle, mesh, ref, method="newtonian")
        cal = CALIBRATION["mach"] if params is not None else None
        paper_table = paper_vehicle().derivative_table("clean") if ctx.has_paper else None
        sens = ctx.cached("rotary_sensitivity", lambda: sensitivity(vehicle, params=params))
        comp = compare_table_a2(
            vehicle,
            mesh,
            ref,
            calibration_mach=cal,
            paper_table=paper_table,
            spread=geometry_spread(sens),
            change=sens["change"],
        )
        if ctx.has_paper:
            # the paper's Table A.2, scored only for the paper's vehicle
            comp = ctx.scoring.apply(
                dataclasses.replace(comp, explanations={"rotary-not-reproduced": "the six derivatives not scored"})
            )
            comparisons.append(comp)
            parts.append(
                f"<h3>Table A.2 beside piston theory at α0 (scored: {', '.join(SCORED)}, "
                "tolerance: what the dimensions the paper does not give allow, per derivative)</h3>"
                + comparison_html(comp, ctx.scoring.paper_label)
            )
        else:
            parts.append(f"<h3>The vehicle's derivative table ({esc(table_a2.source)}) beside piston theory</h3>")
        ctx.write_json("data/table_A2_rotary_comparison.json", comp.to_dict())
        trend_rows = []
        for name in SCORED:
            col = table_column(name)
            agree, steps = trend_agreement(ours[name], table_a2[col])
            trend_rows.append(
                [
                    col,
                    f"{sum(agree)} of {len(agree)}",
                    ", ".join(f"{mach[i]:g}→{mach[i + 1]:g}" for i, a in zip(steps, agree) if not a) or "none",
                ]
            )
        parts.append(
            "<p>Mach trend: signs of the change between consecutive Mach numbers, counted where the table "
            "changes by more than 5 %.</p>" + table(["derivative", "steps agreeing", "disagreeing"], trend_rows)
        )
        rows = []
        for name in PAPER_DERIVATIVES:
            col = table_column(name)
            for i, m in enumerate(mach):
                tabulated = float(table_a2[col][i])
                rows.append(
                    [
                        col,
                        f"{m:g}",
                        f"{alpha[i]:.3g}",
                        tabulated,
                        float(ours[name][i]),
                        f"{ours[name][i] / tabulated:.2f}" if tabulated else "–",
                        float(newt[name][i]),
                        "calibrated" if cal is not None and abs(m - cal) < 1e-9 and name in SCORED else "",
                    ]
                )
        parts.append(
            "<h3>The whole comparison (all nine derivatives; F per Mach: "
            + ", ".join(f"{m:g}: {f:.3f}" for m, f in zip(mach, factor))
            + ")</h3>"
            + table(
                [
                    "derivative",
                    "Mach",
                    "α0 [deg]",
                    "Table A.2" if ctx.scoring.scored else "vehicle table",
                    "piston",
                    "piston / table",
                    "Newtonian",
                    "",
                ],
                rows,
                left_columns=1,
            )
        )
        parts.append(
            (
                '<div class="note" id="rotary-not-reproduced"><p><b>What does not reproduce, and why.</b> C_Xq has the wrong sign '
                "(ours small and positive at α0, the table negative below Mach 10): at β = 0 it comes only from "
                "the up–down asymmetry of the inclined surfaces (nose shape, wing height, camber), none of which "
                "the paper gives. C_Zq is too large at low Mach (the table changes sign near Mach 1.7), and "
                "C_Yr, C_Yp and C_lr = C_np depend on tail and winglet size and position, also undocumented. These "
                "are shown, not scored; the three damping derivatives, which depend mainly on the distribution "
                "of area along x and y, are scored.</p></div>"
            )
            if paper
            else ""
        )
    m0, a0, f0 = float(pr.mach[0]), 0.0, float(pr.factor[0])
    cp = face_pressure(mesh, piston.make_law(), m0, a0, factor=f0)
    mesh.write(ctx.out / "data" / "nal_panels.vtu", cell_data={"Cp_piston": cp})
    ctx.files.append("data/nal_panels.vtu")
    parts.append(
        f"<p>The panel mesh with per-panel C_p (piston with F, Mach {m0:g}, α = {a0:g}°) for "
        f'ParaView: <a href="data/nal_panels.vtu">nal_panels.vtu</a>.</p>'
    )
    conv = grid_convergence(vehicle, refinements=(1, 2) if ctx.quick else (1, 2, 4), params=params)
    rows = [
        [n, panels] + [f"{100 * x:+.2f} %" for x in conv["relative_to_finest"][n][i]]
        for n in SCORED
        for i, panels in enumerate(conv["panels"][:-1])
    ]
    parts.append(
        f"<h3>Grid convergence</h3><p>Derivatives at α0 on the 918-panel grid and refinements, relative "
        f"to the finest ({conv['panels'][-1]} panels).</p>"
        + table(["derivative", "panels"] + [f"Mach {m:g}" for m in conv["mach"]], rows, left_columns=1)
    )
    sens = ctx.cached("rotary_sensitivity", lambda: sensitivity(vehicle, params=params))
    rows = [
        [k, f"{sens[k]['value']:.4g}"] + [f"{100 * x:+.1f} %" for n in SCORED for x in sens[k][n]]
        for k in sens
        if k not in ("mach", "change")
    ]
    parts.append(
        f"<h3>How much the uncalibrated guesses matter</h3><p>Relative change of the piston derivatives at "
        f"α0 when one guessed dimension grows by {100 * sens['change']:g} % (others fixed).</p>"
        + table(["dimension", "new value"] + [f"{n} M{m:g}" for n in SCORED for m in sens["mach"]], rows)
    )
    ctx.write_json("data/rotary_grid_convergence.json", conv)
    ctx.write_json("data/rotary_sensitivity.json", sens)
    parts.append(
        "<h3>Errata found in Appendix 2 and §2</h3><ul>" + "".join(f"<li>{esc(e)}</li>" for e in ERRATA) + "</ul>"
    )
    ctx.write_json(
        "data/rotary_geometry.json",
        {
            "geometry": params.to_dict() if params else None,
            "calibration": dict(CALIBRATION),
            "planform": pf,
            "mesh": mesh.summary(),
        },
    )
    return Section(id="rotary", title=TITLE, html="\n".join(parts), comparisons=comparisons)
