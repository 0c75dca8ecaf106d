"""Report section: Monte Carlo campaigns of the turbulent ascent (§6): statistics, histograms, worst run."""

from __future__ import annotations

from spaceplane.plots.montecarlo import PAPER_LINES, plot_histograms, plot_worst_run
from spaceplane.report.builder import Section
from spaceplane.report.html import esc, figure, table
from spaceplane.report.sections.simulation import N_SEEDS, N_SEEDS_QUICK
from spaceplane.simulation.ascent import prepare, simulate_ascent
from spaceplane.simulation.campaign import Campaign, load_campaign
from spaceplane.simulation.montecarlo import run_campaign

__all__ = ["TITLE", "N_RUNS", "N_RUNS_QUICK", "build"]

TITLE = "Monte Carlo campaigns of the turbulent ascent (§6)"
N_RUNS = 100
N_RUNS_QUICK = 20

_ROWS = (
    ("max_abs_elevator_deg", "max |Δδe| [deg]"),
    ("max_abs_q_deviation_percent", "max |Q−Q0| [% of Q0]"),
    ("max_abs_alpha_turb_deg", "max |α_turb| [deg]"),
    ("max_abs_d_alpha_deg", "max |Δα| [deg]"),
    ("final_time_s", "time to the final Mach number [s]"),
)


def _stats_table(result) -> str:
    rows = []
    for col, label in _ROWS:
        s = result.statistics(col)
        rows.append([label, s["mean"], s["p50"], s["p95"], s["p99"], s["max"], s["worst_run"], str(s["worst_seed"])])
    return table(["quantity", "mean", "p50", "p95", "p99", "max", "worst run", "its seed"], rows)


def build(ctx):
    """The §6 Monte Carlo section: campaigns of the turbulent ascent and their statistics.

    Parameters
    ----------
    ctx : ReportContext
        The report's vehicle, reference points and output folder.

    Returns
    -------
    Section
        With ``skipped`` saying why it is left out where the vehicle file lacks the Q controller's gains
        or the clean derivative table.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from spaceplane.report.builder import ReportContext
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("navion")                              # a textbook aircraft: no Q controller to fly the ascent
    >>> s = build(ReportContext(vehicle=v, out=Path(tempfile.mkdtemp())))
    >>> s.id, v.q_controller is None, s.html
    ('montecarlo', True, '')
    >>> s.skipped
    'the vehicle file lacks the [q_controller] gains or the clean derivative table that the §6 simulation needs'
    """
    vehicle = ctx.vehicle
    if vehicle.q_controller is None or "clean" not in vehicle.derivatives:
        return Section(
            id="montecarlo",
            title=TITLE,
            skipped="the vehicle file lacks the [q_controller] gains or the clean derivative table that "
            "the §6 simulation needs",
        )
    setup = ctx.cache.get("simulation_setup")
    if setup is None:
        setup = prepare(vehicle, turbulence="paper", severity="light", reference=ctx.conditions)
        ctx.cache["simulation_setup"] = setup
    n = N_RUNS_QUICK if ctx.quick else N_RUNS
    n_dispersed = n // 2
    seed = int(ctx.seed)
    n6 = N_SEEDS_QUICK if ctx.quick else N_SEEDS  # the §6 section's runs
    nominal = run_campaign(
        Campaign(name="nominal", vehicle=vehicle.id), runs=n, seed=seed, setup=setup, vehicle=vehicle
    )
    dispersed = run_campaign(load_campaign("dispersed"), runs=n_dispersed, seed=seed, setup=setup, vehicle=vehicle)

    parts = [
        f"<p>{n} ascents (Mach {setup.initial.mach:.2f} to {setup.mach_final:g}) in the paper's frozen gust "
        "(eq 34), MIL-F-8785C light turbulence (probability of exceedance 1e-2), step-1 gains, campaign seed "
        f"{seed}. Run <i>i</i> has its own seed, derived from (campaign seed, <i>i</i>) with NumPy's "
        "<code>SeedSequence</code> (the one derivation the §6 section and <code>spaceplane simulate</code> use), "
        "so the results do not depend on the batch size or on the number of Dask workers; run <i>i</i> alone is "
        f"<code>spaceplane simulate --seed {seed} --run <i>i</i></code>, and runs 0-{min(n, n6) - 1} are "
        "the §6 section's. "
        f"Same campaign: <code>spaceplane montecarlo --runs {n} --seed {seed}</code>. The report keeps the "
        "campaigns in memory, so the plain install has this section; the <code>montecarlo</code> extra "
        "(pyarrow, pandas, Dask) is needed only to write a campaign's Parquet folder "
        "(<code>--out</code>) or to fly it on a Dask cluster.</p>"
    ]
    lines = PAPER_LINES if ctx.has_paper else None
    parts.append(
        f"<h3>Nominal vehicle: runs 0-{n - 1} of seed {seed}</h3>"
        f"<p>Stable runs: {nominal.stable_fraction * 100:.0f} %.</p>" + _stats_table(nominal)
    )
    figs = plot_histograms(nominal, ["max_abs_elevator_deg", "max_abs_q_deviation_percent"], paper_lines=lines)
    parts.append(
        "".join(
            figure(ctx.save_figure(f"{k}_nominal", f), f"Nominal campaign: histogram of {k[3:]}")
            for k, f in figs.items()
        )
    )
    run, run_seed = nominal.worst("max_abs_elevator_deg")
    worst = simulate_ascent(vehicle, seed=seed, run=int(run), setup=setup)
    parts.append(
        figure(
            ctx.save_figure(
                "mc_worst_run",
                plot_worst_run(
                    worst,
                    title=f"Worst run {run} (seed {seed}, run seed {run_seed}): max |Δδe| "
                    f"{worst.max_abs_elevator_deg:.2f}°",
                ),
            ),
            f"Time histories of the worst run (largest elevator deflection), run {run}, re-flown from its seed",
        )
    )
    ctx.write_text("data/montecarlo_worst_run.csv", worst.history_csv())

    names = ", ".join(esc(d.name) for d in dispersed.campaign.dispersions)
    parts.append(
        f"<h3>Dispersed vehicle, engine and controller: {n_dispersed} runs</h3>"
        f"<p>The embedded campaign <code>dispersed</code> ({names}; "
        f"<code>spaceplane montecarlo --campaign dispersed --runs {n_dispersed} --seed {seed}</code>): the first "
        f"{n_dispersed} seeds of the nominal campaign, hence the same gusts; "
        f"stable runs: {dispersed.stable_fraction * 100:.0f} %.</p>" + _stats_table(dispersed)
    )
    figs = plot_histograms(dispersed, ["max_abs_elevator_deg", "max_abs_q_deviation_percent"], paper_lines=lines)
    parts.append(
        "".join(
            figure(ctx.save_figure(f"{k}_dispersed", f), f"Dispersed campaign: histogram of {k[3:]}")
            for k, f in figs.items()
        )
    )

    el = nominal.statistics("max_abs_elevator_deg")
    q = nominal.statistics("max_abs_q_deviation_percent")
    claims = [
        [
            "ascent stable in every run",
            ("yes", "pass") if nominal.stable_fraction == 1.0 else ("NO", "fail"),
            f"{nominal.stable_fraction * 100:.0f} %",
        ],
        [
            "max |Q − Q0| within 2 % (paper: about 1 %)",
            ("yes", "pass") if q["max"] <= 2.0 else ("NO", "fail"),
            f"{q['max']:.2f} %",
        ],
        [
            "max |Δδe| below 0.3°",
            ("yes", "pass") if el["max"] < 0.3 else ("NO", "fail"),
            f"{el['max']:.2f}° (p50 {el['p50']:.2f}°)",
        ],
    ]
    if ctx.has_paper:  # the paper's claims, beside the paper's vehicle only
        parts.append(
            "<h3>The §6 claims over the campaign</h3>" + table(["claim", "holds", "computed"], claims, left_columns=3)
        )
        parts.append(
            '<div class="note"><p>The elevator claim does not hold with light turbulence: over '
            f"runs 0-{n - 1} of seed {seed} the largest deflection is {el['max']:.2f}° (median of the per-run maxima "
            f"{el['p50']:.2f}°), all of it below Mach 2, where the vehicle is low, slow and the gusts strong. "
            "The paper's 0.3° corresponds to about the intensity of the 0.1 exceedance curve of Fig. 13 (see "
            "the §6 section). These claims are scored once, in the §6 section; this table is not counted in "
            "the scoreboard.</p></div>"
        )
    ctx.write_json(
        "data/montecarlo_summary.json",
        {
            "nominal": nominal.summary(),
            "dispersed": dispersed.summary(),
            "dispersed_campaign": dispersed.campaign.spec(),
            "statistics": {
                name: {c: r.statistics(c) for c, _ in _ROWS}
                for name, r in (("nominal", nominal), ("dispersed", dispersed))
            },
        },
    )
    ctx.write_text("data/montecarlo_runs.csv", nominal.to_csv())  # in memory: no pyarrow or pandas needed
    parts.append(
        '<p>Per-run results: <a href="data/montecarlo_runs.csv">montecarlo_runs.csv</a>, statistics: '
        '<a href="data/montecarlo_summary.json">montecarlo_summary.json</a>, worst run: '
        '<a href="data/montecarlo_worst_run.csv">montecarlo_worst_run.csv</a>.</p>'
    )
    return Section(id="montecarlo", title=TITLE, html="\n".join(parts))
