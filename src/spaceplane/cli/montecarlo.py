"""``spaceplane montecarlo``: Monte Carlo campaigns of the turbulent ascent (§6, or 6-DOF), local or on Dask."""

import contextlib
import dataclasses
import time
from pathlib import Path

import click
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from spaceplane.cli._common import json_option, out_option, seed_option
from spaceplane.cli._envelope import conditions_for, echo_envelope, reference_option
from spaceplane.cli.options import RUNS_MAX
from spaceplane.cli.simulate import EARTH_HELP, POINT_MASS_HELP, _severity, launch_options
from spaceplane.errors import CampaignFileError, SpaceplaneError
from spaceplane.plots._style import save
from spaceplane.plots.montecarlo import plot_histograms
from spaceplane.simulation.ascent import DEFAULT_POINT_MASS, POINT_MASSES
from spaceplane.simulation.campaign import Campaign, load_campaign
from spaceplane.simulation.montecarlo import SIXDOF_JSON_COLUMNS, run_campaign
from spaceplane.simulation.sixdof_ascent import EARTH
from spaceplane.vehicles import load_vehicle

__all__ = ["LINES", "command", "rich_progress", "severity_label"]

#: the lines printed per statistic: summary column -> label
LINES = {
    3: (("max_abs_elevator_deg", "max |elevator| [deg]"), ("max_abs_q_deviation_percent", "max |Q - Q0| [% of Q0]")),
    6: (
        ("max_abs_elevator_deg", "max |elevator - trim| [deg]"),
        ("max_abs_aileron_deg", "max |aileron| [deg]"),
        ("max_abs_rudder_deg", "max |rudder| [deg]"),
        ("max_abs_beta_deg", "max |beta| [deg]"),
        ("max_abs_phi_deg", "max |Phi| [deg]"),
        ("max_abs_q_deviation_percent", "max |Q - Q0| [% of Q0]"),
    ),
}


@click.command("montecarlo")
@click.option(
    "--runs",
    "-n",
    type=click.IntRange(1, RUNS_MAX),
    default=None,
    metavar="N",
    help="Number of ascents [default: the campaign's, else 100].",
)
@seed_option(
    default=None,
    help="Campaign seed: run i has its own seed derived from (S, i), the same whatever the "
    "batch size or the workers, so `spaceplane simulate --seed S --run i` flies run i "
    "alone [default: the campaign's, else 0].",
)
@click.option(
    "--campaign",
    "campaign_file",
    default=None,
    metavar="FILE|NAME",
    help="Campaign TOML file (vehicle, turbulence model and severity, named dispersions), or an "
    "embedded one: dispersed.",
)
@click.option(
    "--vehicle",
    "-v",
    default=None,
    metavar="NAME|PATH",
    help="Vehicle, overriding the campaign's [default: nal-spaceplane].",
)
@click.option(
    "--dof",
    type=click.Choice(["3", "6"]),
    default=None,
    help="3: the paper's §6 simulation; 6: the nonlinear 6-DOF ascent with both loops, actuator limits "
    "and all-axis turbulence (as simulate --dof 6) [default: the campaign's, else 3].",
)
@click.option(
    "--gains",
    type=click.Choice(["step1", "step2"]),
    default=None,
    help="--dof 6: the step-1 (pole placement) or step-2 (minimum-norm) gains K1-K6 "
    "[default: the campaign's, else step1].",
)
@click.option(
    "--turbulence",
    type=click.Choice(["paper", "dryden", "von-karman", "none"]),
    default=None,
    help="Frozen gust of eq (34), a continuous MIL-F-8785C model, or none [default: the campaign's, else paper].",
)
@click.option(
    "--severity",
    default=None,
    metavar="light|moderate|severe|PROBABILITY",
    help="Turbulence intensity: probability of exceedance 1e-2, 1e-3, 1e-5, or any from 1e-6 to 0.2 "
    "[default: the campaign's, else light].",
)
@click.option(
    "--earth",
    type=click.Choice(EARTH),
    default=None,
    help=EARTH_HELP.removesuffix(".") + " [default: the campaign's, else spherical].",
)
@launch_options(campaign=True)
@click.option(
    "--point-mass",
    type=click.Choice(POINT_MASSES),
    default=None,
    help=POINT_MASS_HELP.removesuffix(".") + f" [default: the campaign's, else {DEFAULT_POINT_MASS}].",
)
@click.option(
    "--workers",
    type=click.IntRange(1, 1024),
    default=None,
    metavar="W",
    help="Run on a local Dask cluster of W worker processes (127.0.0.1 only).",
)
@click.option("--scheduler", default=None, metavar="ADDRESS", help="Run on an existing Dask scheduler.")
@out_option("", help="Write the results into DIR as they come: Parquet parts, manifest, summary, histograms.")
@click.option("--resume", is_flag=True, help="Continue the campaign in --out DIR, skipping the runs already there.")
@click.option("--histories", is_flag=True, help="Also write every run's time histories (needs --out).")
@click.option(
    "--batch-size",
    type=click.IntRange(1, 100000),
    default=None,
    metavar="B",
    help="Runs per batch [default in-process: 64, 16 with --histories; on Dask: about 4 per worker thread]; results do not depend on it.",
)
@reference_option
@json_option
def command(
    runs,
    seed,
    campaign_file,
    vehicle,
    dof,
    gains,
    turbulence,
    severity,
    earth,
    launch_latitude,
    launch_longitude,
    azimuth,
    point_mass,
    workers,
    scheduler,
    out_dir,
    resume,
    histories,
    batch_size,
    reference,
    as_json,
):
    """Fly N ascents in turbulence with independent seeds and optional dispersions.

    Prints the fraction of stable runs and statistics (mean, p50, p95, p99, max, worst run and its
    seed) of the largest elevator perturbation [deg] and dynamic-pressure deviation [% of Q0]; with
    --dof 6 also of the largest aileron, rudder, sideslip and bank [deg], and per surface the
    fraction of the time at a position or rate limit. A run's seed reproduces it alone:
    ``spaceplane simulate [--dof 6] --seed SEED`` (without dispersions).
    """
    if runs is not None and runs < 1:
        raise click.BadParameter("must be at least 1", param_hint="--runs")
    if seed is not None and seed < 0:
        raise click.BadParameter("must not be negative", param_hint="--seed")
    if workers is not None and scheduler is not None:
        raise click.BadParameter("give --workers or --scheduler, not both", param_hint="--workers")
    if workers is not None and workers < 1:
        raise click.BadParameter("must be at least 1", param_hint="--workers")
    if batch_size is not None and batch_size < 1:
        raise click.BadParameter("must be at least 1", param_hint="--batch-size")
    if (resume or histories) and not out_dir:
        raise click.BadParameter("needs --out DIR", param_hint="--resume" if resume else "--histories")
    given = {
        "vehicle": vehicle,
        "dof": None if dof is None else int(dof),
        "gains": gains,
        "turbulence": turbulence,
        "severity": None if severity is None else _severity(severity),
        "earth": earth,
        "launch_latitude_deg": launch_latitude,
        "launch_longitude_deg": launch_longitude,
        "azimuth_deg": azimuth,
        "point_mass": point_mass,
    }
    overrides = {k: v for k, v in given.items() if v is not None}
    # without a file, the campaign is built from the options at once, so that its default turbulence is that of
    # the simulation flown (--dof)
    campaign = (
        dataclasses.replace(load_campaign(campaign_file), **overrides)
        if campaign_file is not None
        else Campaign(**overrides)
    )
    if campaign.dof != 6:
        for name in ("gains", "earth"):
            if given[name] is not None:
                raise click.BadParameter("applies to --dof 6 only", param_hint=f"--{name}")
    elif given["point_mass"] is not None:
        raise click.BadParameter("applies to --dof 3 only", param_hint="--point-mass")
    for key, name in zip(
        ("launch_latitude_deg", "launch_longitude_deg", "azimuth_deg"),
        ("--launch-latitude", "--launch-longitude", "--azimuth"),
    ):
        if given[key] is not None and (campaign.dof != 6 or campaign.earth != "wgs84"):
            raise click.BadParameter("applies to --dof 6 --earth wgs84 only", param_hint=name)
    # the reference points are decided here, once: every worker builds the same source's points
    try:
        v = load_vehicle(campaign.vehicle)
    except SpaceplaneError as exc:  # a vehicle named by the campaign file: say which file and key
        if campaign_file is None or vehicle is not None:
            raise
        raise CampaignFileError(f"{Path(str(campaign_file)).name}: campaign.vehicle: {exc}") from None
    conditions = conditions_for(v, reference)
    with rich_progress(runs or campaign.runs) as progress:
        result = run_campaign(
            campaign,
            runs=runs,
            seed=seed,
            out=out_dir,
            resume=resume,
            histories=histories,
            batch_size=batch_size,
            workers=workers,
            scheduler=scheduler,
            progress=progress,
            reference=conditions.source,
        )
    if out_dir:
        columns = SIXDOF_JSON_COLUMNS if campaign.dof == 6 else None
        for key, fig in plot_histograms(result, columns).items():
            save(fig, f"{out_dir}/figures/{key}.png")
    for part, why in result.repaired:
        click.echo(f"warning: damaged part {part} ({why}) was removed and its runs flown again", err=True)
    s = result.summary()
    if as_json:
        six = (
            {"dof": 6, "gains": campaign.gains, "earth": campaign.earth}
            if campaign.dof == 6
            else {"dof": 3, "point_mass": campaign.point_mass}
        )
        if campaign.dof == 6 and campaign.earth == "wgs84":
            six.update(
                {k: getattr(campaign, k) for k in ("launch_latitude_deg", "launch_longitude_deg", "azimuth_deg")}
            )
        echo_envelope(
            v,
            s,
            conditions=conditions,
            options={
                "runs": s["runs"],
                "seed": s["seed"],
                "vehicle": campaign.vehicle,
                "campaign": campaign.name,
                "turbulence": campaign.turbulence,
                "severity": campaign.severity,
                "feedforward": campaign.feedforward,
                "dt_s": campaign.dt_s,
                **six,
                "dispersions": [getattr(d, "name", str(d)) for d in campaign.dispersions],
            },
        )
        return
    where = (
        f"{workers} local Dask workers" if workers else (f"Dask scheduler {scheduler}" if scheduler else "in-process")
    )
    model = f"6-DOF (gains {campaign.gains}, earth {campaign.earth}), " if campaign.dof == 6 else ""
    click.echo(
        f"{campaign.name}: {s['runs']} runs, seed {s['seed']}, {model}turbulence {campaign.turbulence} "
        f"({severity_label(campaign.severity)}), {len(campaign.dispersions)} dispersion(s), {where}"
    )
    click.echo(f"  stable: {s['stable_fraction'] * 100:.1f} % of the runs")
    for key, label in LINES[campaign.dof]:
        st = s[key]
        width = 24 if campaign.dof == 3 else 28
        click.echo(
            f"  {label:{width}s} mean {st['mean']:.4g}  p50 {st['p50']:.4g}  p95 {st['p95']:.4g}  "
            f"p99 {st['p99']:.4g}  max {st['max']:.4g} (run {st['worst_run']}, seed {st['worst_seed']})"
        )
    if campaign.dof == 6:
        sat = s["saturated_fraction"]
        click.echo(
            "  time at a limit (mean over the runs; runs that reach it): "
            + ", ".join(f"{k} {100 * f['mean']:.2f} % ({100 * f['runs_saturated']:.0f} %)" for k, f in sat.items())
        )
        lost = s["lost"]
        if lost["runs"]:
            m = lost["mach"]
            click.echo(
                f"  lost: {lost['runs']} of {lost['of']} runs ("
                + ", ".join(f"{k} {n}" for k, n in lost["by"].items() if n)
                + f") at Mach min {m['min']:.3g}, p5 {m['p5']:.3g}, median {m['median']:.3g}, "
                f"p95 {m['p95']:.3g}"
            )
    rate = s["runs_per_second"]
    click.echo(f"  {result.runs_simulated} runs flown now" + (f", {rate:.1f} runs/s" if rate else ""))
    if out_dir:
        click.echo(f"  results in {out_dir}/ (summary/*.parquet, manifest.json, summary.json, figures/)")


def rich_progress(total_hint: int | None = None):
    """A context manager yielding a ``progress(done, total)`` callback that draws a rich bar on stderr.

    Parameters
    ----------
    total_hint : int, optional
        The expected number of runs, until the first callback says.

    Examples
    --------
    >>> import io
    >>> from unittest import mock
    >>> with rich_progress(10) as progress:                     # stderr is no terminal here: no bar
    ...     progress(5, 10) is None
    True
    >>> screen = io.StringIO()
    >>> terminal = lambda stderr: Console(file=screen, force_terminal=True, width=80)
    >>> with mock.patch("spaceplane.cli.montecarlo.Console", terminal), rich_progress(10) as progress:
    ...     progress(4, 10)
    ...     progress(10, 10)
    >>> "10/10" in screen.getvalue()                            # the bar, done
    True
    """

    @contextlib.contextmanager
    def manager():
        console = Console(stderr=True)
        if not console.is_terminal:  # no bar in a log or a pipe: stderr keeps only warnings and errors
            yield lambda done, total: None
            return
        bar = Progress(
            TextColumn("runs"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[rate]}"),
            TimeElapsedColumn(),
            TimeRemainingColumn(),
            console=console,
            transient=False,
        )
        task = bar.add_task("runs", total=total_hint, rate="")
        start = {"t": None, "n0": 0}

        def update(done, total):
            now = time.perf_counter()
            if start["t"] is None:  # the bar appears with the first batch, not while the setup is built
                start["t"], start["n0"] = now, done
                bar.start()
            dt = now - start["t"]
            rate = f"{(done - start['n0']) / dt:.1f} runs/s" if dt > 0 and done > start["n0"] else ""
            bar.update(task, completed=done, total=total, rate=rate)

        try:
            yield update
        finally:
            if start["t"] is not None:
                bar.stop()

    return manager()


def severity_label(severity) -> str:
    """'light' or '0.1' for the report and messages.

    Parameters
    ----------
    severity : str or float

    Examples
    --------
    >>> severity_label("light"), severity_label(0.1), severity_label(1e-5)   # a name, or a probability of exceedance
    ('light', '0.1', '1e-05')
    """
    return severity if isinstance(severity, str) else f"{severity:g}"
