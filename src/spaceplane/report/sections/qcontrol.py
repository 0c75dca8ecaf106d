"""Report section: the dynamic-pressure controller, App. 3 (root loci, Fig. A-6, §6 gains)."""

from __future__ import annotations

import numpy as np

from spaceplane.control.qcontrol import analyse_schedule, point_mass_model, reference_from_condition
from spaceplane.formatting import format_poles
from spaceplane.plots.qcontrol import plot_figure_a6
from spaceplane.report.builder import Section
from spaceplane.report.html import comparison_html, esc, figure, table
from spaceplane.verification.qcontrol import compare_appendix_3

__all__ = ["TITLE", "build"]

TITLE = "Trajectory control: dynamic-pressure loop (App. 3, Fig. A-6)"


def build(ctx):
    """The App. 3 section: the dynamic-pressure loop's closed-loop poles along the schedule (Fig. A-6).

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where the vehicle file has no Q controller gains.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")
    >>> s = build(ReportContext(vehicle=v, out=Path(tempfile.mkdtemp())))
    >>> s.id, v.q_controller is None, s.skipped                 # no gains of App. 3 to analyse
    ('qcontrol', True, 'the vehicle file has no [q_controller] gains')
    """
    vehicle = ctx.vehicle
    if vehicle.q_controller is None:
        return Section(id="qcontrol", title=TITLE, skipped="the vehicle file has no [q_controller] gains")
    conditions = ctx.conditions
    paper = analyse_schedule(vehicle, reference=conditions, model="paper")
    consistent = analyse_schedule(vehicle, reference=conditions, model="consistent")
    machs = [p.mach for p in paper]
    M_fig = 7.1 if 7.1 in machs else machs[len(machs) // 2]
    ref = reference_from_condition(vehicle, conditions.at([M_fig])[0])
    gains = np.concatenate([[0.0], np.geomspace(1e-3, 1e3, 400)])
    loc_p = point_mass_model(vehicle, ref, "paper").root_locus(gains)
    loc_c = point_mass_model(vehicle, ref, "consistent").root_locus(gains)
    scheduled = vehicle.q_controller.at("K_deg_per_kPa", M_fig)
    marked = (0.125, scheduled) if ctx.has_paper else (scheduled,)  # 0.125 deg/kPa: the paper's example
    fig = ctx.save_figure("figA6", plot_figure_a6(loc_p, loc_c, marked_gains=marked, mach=M_fig))
    ctx.write_json(
        "data/qcontrol.json",
        {
            "paper": [p.to_dict() for p in paper],
            "consistent": [p.to_dict() for p in consistent],
            "root_locus_paper": loc_p.to_dict(),
            "root_locus_consistent": loc_c.to_dict(),
        },
    )
    rows = []
    for p, c in zip(paper, consistent):
        rows.append(
            [
                f"{p.mach:g}",
                f"{p.K_deg_per_kPa:g}",
                format_poles(p.open_loop),
                format_poles(p.closed_loop),
                ("stable", "pass") if p.stable else ("unstable", "fail"),
                format_poles(c.closed_loop),
                ("stable", "pass") if c.stable else ("unstable", "fail"),
            ]
        )
    html = [
        f"<p>α<sub>c</sub> = K (Q − Q<sub>0</sub>) + α(M = {vehicle.ascent.initial_mach:g}) (eq A3-1; eq (33) "
        "prints the opposite sign, which with the positive K(M) of §6 destabilises every point). State "
        "(ΔV, Δν, ΔQ), eqs (A3-2)–(A3-8) with the eq (3) erratum. Two linearisations: the paper's matrices "
        "(A3-6)–(A3-7), and the consistent Jacobian of eqs (1)–(3) in the same coordinates.</p>",
        figure(
            fig,
            f"Fig. A-6 Root loci at Mach {M_fig:g} (x open-loop poles, o zeros; "
            + (
                "dots: K = 0.125 deg/kPa and the scheduled K"
                if ctx.has_paper
                else f"dot: the scheduled K = {scheduled:g} deg/kPa"
            )
            + "); the inset zooms on the origin, where the slow "
            "real root moves towards its zero: into the left half-plane with the paper's matrices, "
            "not with the consistent Jacobian",
        ),
        table(
            ["Mach", "K [deg/kPa]", "open loop (paper)", "closed loop (paper)", "", "closed loop (consistent)", ""],
            rows,
            left_columns=1,
        ),
    ]
    if M_fig == 7.1 and ctx.has_paper:  # the paper's example: K = 0.125 deg/kPa at its Fig. A-6 point
        pm = point_mass_model(vehicle, ref, "paper")
        real_open = max(z.real for z in pm.poles(0.0) if abs(z.imag) < 1e-12)
        real_closed = max(z.real for z in pm.poles(0.125) if abs(z.imag) < 1e-12)
        html.append(
            f"<p>Mach 7.1, K = 0.125 deg/kPa: the non-oscillatory root moves from {real_open:+.5f} to "
            f"{real_closed:+.5f} 1/s (paper: to negative real part).</p>"
        )
    zc = loc_c.zeros[np.abs(loc_c.zeros.imag) < 1e-12].real
    html.append(
        '<div class="note"><p><b>The consistent linearisation.</b> The printed eq (A3-6) differentiates '
        "lift and drag in V at fixed density (as ½ρV²) while also carrying them in the Q column. With the "
        "forces depending on Q alone (ρ = 2Q/V²), the transfer function ΔQ/Δα has a zero at "
        f"{esc(', '.join(f'{z:+.5f}' for z in zc))} 1/s at Mach {M_fig:g}: the slow real root cannot be "
        "moved into the left half-plane by proportional Q feedback. Its time to double (thousands of "
        "seconds) is far longer than the ascent, so the practical effect is small; the nonlinear "
        "simulation decides.</p></div>"
    )
    comparisons = []
    if ctx.has_paper:
        comp = ctx.scoring.apply(compare_appendix_3(paper, real_closed if M_fig == 7.1 else None))
        comparisons.append(comp)
        html.append("<h3>The paper's claims (App. 3)</h3>" + comparison_html(comp, ctx.scoring.paper_label))
    return Section(id="qcontrol", title=TITLE, html="\n".join(html), comparisons=comparisons)
