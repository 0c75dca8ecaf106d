"""``spaceplane report``: the main job, every analysis beside the paper, as a static HTML site."""

import click

from spaceplane.cli._common import json_option, out_option, seed_option, vehicle_option
from spaceplane.cli._envelope import conditions_for, echo_envelope, reference_option
from spaceplane.report import build_report
from spaceplane.report.sections.sixdof import RUNS
from spaceplane.vehicles import load_vehicle

__all__ = ["command"]


@click.command("report")
@vehicle_option
@out_option("", default="report", show_default=True, help="Folder of the report (replaced atomically at the end).")
@seed_option(default=0, show_default=True, help="Seed of every random process (a non-negative integer).")
@reference_option
@click.option(
    "--runs",
    type=click.IntRange(1, 10_000),
    default=RUNS,
    show_default=True,
    metavar="N",
    help="Monte Carlo runs per case of the 6-DOF section (6 cases; a percentage's standard error is at most "
    "50/sqrt(N) points, the time grows with N).",
)
@json_option
def command(vehicle, out_dir, seed, reference, runs, as_json):
    """Run every analysis on the vehicle and write DIR/index.html with figures and CSV/JSON data.

    For the paper's vehicle (data equal to the embedded NAL Spaceplane's), each paper table is shown in
    the paper's layout, paper beside ours, and a scoreboard counts every paper cell once: reproduced,
    not reproduced (explained) or not reproduced (unexplained); --json prints it. A modified copy
    gets the paper's values for comparison, unscored. The first run compiles the numba kernels
    once (it says so, with the time to expect); later runs load them from the cache.
    """
    from rich.console import Console

    from spaceplane.report.builder import compile_estimate_s, start_section_process

    v = load_vehicle(vehicle)
    estimate = compile_estimate_s()
    if estimate is not None:  # said before the first kernel compiles (the reference ascent's), terminal or not
        click.echo(
            f"compiling the numba kernels, once: about {estimate:.0f} s (later runs load them from the cache)", err=True
        )
    pool = start_section_process(v)  # its 6-DOF kernel compiles while the reference ascent flies here
    try:
        conditions = conditions_for(v, reference)
    except BaseException:
        if pool is not None:
            pool.terminate()
            pool.join()
        raise
    con = Console(stderr=True)
    if not con.is_terminal:  # a log or a pipe: one plain line per step, no bar
        summary = build_report(
            v, out_dir, reference=conditions, seed=seed, runs=runs, progress=_plain_progress(), section_pool=pool
        )
    else:
        summary = _with_bar(con, v, out_dir, seed, runs, conditions, pool)
    if as_json:
        echo_envelope(
            v,
            {
                key: summary[key]
                for key in ("path", "scoring", "cells", "cells_passed", "cells_failed", "scoreboard", "seconds")
            },
            conditions=conditions,
        )
        return
    click.echo(f"report written to {summary['path']}")
    cells = summary["cells"]
    scored = "" if summary["scoring"]["scored"] else " (not scored: the vehicle's data are not the paper's)"
    click.echo(
        f"paper cells: {cells['reproduced']} reproduced / {cells['explained']} explained / "
        f"{cells['unexplained']} unexplained{scored}, in {summary['seconds']:.1f} s"
    )


def _plain_progress():
    """``progress(title, i, n)`` that prints ``report [i/n] title (elapsed)`` on stderr."""
    import time

    start = time.perf_counter()

    def progress(title, i, n):
        click.echo(f"report [{i + 1}/{n}] {title} ({time.perf_counter() - start:.0f} s)", err=True)

    return progress


def _with_bar(con, v, out_dir, seed, runs, conditions, pool):
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(
        TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(), console=con, transient=True
    ) as bar:
        task = bar.add_task("report", total=None)

        def progress(title, i, n):
            bar.update(task, description=title, total=n, completed=i)

        return build_report(
            v, out_dir, reference=conditions, seed=seed, runs=runs, progress=progress, section_pool=pool
        )
