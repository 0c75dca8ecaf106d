"""``spaceplane simulate``: the augmented ascent in clear-air turbulence (§6, Fig. 14)."""

import click

from spaceplane import config
from spaceplane.cli._common import json_option, out_option, seed_option, vehicle_option
from spaceplane.cli._envelope import conditions_for, echo_envelope, reference_option
from spaceplane.cli.options import RUNS_MAX, Number
from spaceplane.io.atomic import atomic_directory
from spaceplane.simulation.ascent import POINT_MASSES, prepare, simulate_ascent
from spaceplane.simulation.seeds import run_seed
from spaceplane.simulation.sixdof_ascent import EARTH, prepare_sixdof, simulate_sixdof
from spaceplane.vehicles import load_vehicle

__all__ = ["POINT_MASS_HELP", "EARTH_HELP", "launch_options", "command"]


def _severity(value):
    if value in ("light", "moderate", "severe"):
        return value
    try:
        p = float(value)
    except ValueError:
        raise click.BadParameter(
            "use light, moderate, severe or a probability of exceedance (e.g. 1e-3)", param_hint="--severity"
        ) from None
    if not 0 < p < 1:
        raise click.BadParameter("a probability of exceedance is between 0 and 1", param_hint="--severity")
    return p


#: --point-mass of simulate and montecarlo
POINT_MASS_HELP = (
    "--dof 3: 'reference' flies the point mass at alpha_c and the reference state, each gust counted "
    "once (as in the 6-DOF model); 'perturbed' is eqs (38)-(39) as printed (thrust at alpha, "
    "airloads at alpha*), whose gust lift and drag eqs (43)-(44) add a second time."
)
#: --earth of simulate and montecarlo
EARTH_HELP = (
    "--dof 6: constant g and no curvature, mu/r^2 and eq (39)'s V/R, §6's curvature with constant g, "
    "or the rotating WGS-84 Earth with J2 gravity, flown from a launch site."
)


def launch_options(*, campaign: bool):
    """``--launch-latitude``, ``--launch-longitude`` and ``--azimuth`` of ``simulate`` and ``montecarlo``
    (``campaign``: the defaults are the campaign file's), with one set of bounds.

    Examples
    --------
    >>> import click
    >>> from click.testing import CliRunner
    >>> @click.command()
    ... @launch_options(campaign=False)
    ... def start(launch_latitude, launch_longitude, azimuth):
    ...     click.echo(f"{launch_latitude} {launch_longitude} {azimuth}")
    >>> [p.name for p in start.params]
    ['launch_latitude', 'launch_longitude', 'azimuth']
    >>> CliRunner().invoke(start, ["--launch-latitude", "28.5", "--azimuth", "90"]).output
    '28.5 None 90.0\\n'
    >>> CliRunner().invoke(start, ["--launch-latitude", "90"]).exit_code   # a pole is outside the open bounds
    2
    """

    def default(value):
        return f"; default: the campaign's, else {value}]" if campaign else f", default {value}]"

    tail = (
        ""
        if campaign
        else "; the speed, flight-path angle and the dynamic-pressure controller's airspeed are "
        "relative to the rotating atmosphere"
    )
    options = (
        click.option(
            "--launch-latitude",
            "launch_latitude",
            type=Number(-90.0, 90.0, low_open=True, high_open=True, unit="deg"),
            default=None,
            help=f"--earth wgs84: geodetic latitude of the start [deg{default(0)}.",
        ),
        click.option(
            "--launch-longitude",
            "launch_longitude",
            type=Number(-360.0, 360.0, unit="deg"),
            default=None,
            help=f"--earth wgs84: longitude of the start [deg{default(0)}.",
        ),
        click.option(
            "--azimuth",
            type=Number(-360.0, 360.0, unit="deg"),
            default=None,
            help=f"--earth wgs84: heading of the initial flight path from north "
            f"[deg{default('90, east' if campaign else '90: east')}{tail}.",
        ),
    )

    def decorate(f):
        for option in reversed(options):
            f = option(f)
        return f

    return decorate


@click.command("simulate")
@vehicle_option
@seed_option(
    default=0,
    show_default=True,
    help="Seed the run's seed derives from (as a Monte Carlo campaign's and the report's).",
)
@click.option(
    "--run",
    "run_index",
    type=click.IntRange(0, RUNS_MAX - 1),
    default=0,
    show_default=True,
    metavar="I",
    help="Run index: run I of seed S flies the gusts of run I of a campaign (or the report) with seed S.",
)
@click.option(
    "--turbulence",
    type=click.Choice(["paper", "dryden", "von-karman", "none"]),
    default=None,
    help="Frozen vertical gust of eq (34), a continuous MIL-F-8785C model (all axes with --dof 6), or "
    f"none [default: {config.defaults['simulation.turbulence']} with --dof 3, "
    f"{config.defaults['sixdof.turbulence']} with --dof 6].",
)
@click.option(
    "--severity",
    default="light",
    show_default=True,
    metavar="light|moderate|severe|PROBABILITY",
    help="Turbulence intensity: probability of exceedance 1e-2, 1e-3, 1e-5, or any from 1e-6 to 0.2.",
)
@click.option(
    "--feedforward",
    type=click.Choice(["reference", "initial"]),
    default="reference",
    show_default=True,
    help="Angle-of-attack offset of the Q controller: the reference ascent's alpha(M), or eq (33)'s "
    "alpha at Mach 1.33.",
)
@click.option(
    "--point-mass",
    type=click.Choice(POINT_MASSES),
    default=config.defaults["simulation.point_mass"],
    show_default=True,
    help=POINT_MASS_HELP,
)
@click.option(
    "--dt",
    type=Number(1e-3, 1.0, unit="s"),
    default=config.defaults["simulation.dt_s"],
    show_default=True,
    help="Integration step [s] (RK4, fixed), 0.001 <= dt <= 1 and at most 2.5/|lambda| of the augmented "
    "vehicle's fastest mode (RK4 is stable for |lambda dt| <= 2.5 in the left half-plane; about "
    "0.6 s for the NAL Spaceplane).",
)
@click.option(
    "--dof",
    type=click.Choice(["3", "6"]),
    default="3",
    show_default=True,
    help="3: the paper's §6 simulation; 6: the nonlinear 6-DOF ascent with both loops, actuator "
    "limits and all-axis turbulence.",
)
@click.option(
    "--gains",
    type=click.Choice(["step1", "step2"]),
    default="step1",
    show_default=True,
    help="--dof 6: the step-1 (pole placement) or step-2 (minimum-norm) gains K1-K6.",
)
@click.option(
    "--earth", type=click.Choice(EARTH), default=config.defaults["sixdof.earth"], show_default=True, help=EARTH_HELP
)
@launch_options(campaign=False)
@click.option(
    "--lateral/--no-lateral",
    default=True,
    show_default=True,
    help="--dof 6: fly the lateral states and gusts, or hold v, p, r, Phi and the aileron and rudder at "
    "zero (with --turbulence paper --earth curved: the 6-DOF model in the conditions of the §6 simulation).",
)
@reference_option
@json_option
@out_option("the figures (PNG) and the time histories (CSV)")
def command(
    vehicle,
    seed,
    run_index,
    turbulence,
    severity,
    feedforward,
    point_mass,
    dt,
    dof,
    gains,
    earth,
    launch_latitude,
    launch_longitude,
    azimuth,
    lateral,
    reference,
    as_json,
    out_dir,
):
    """Simulate the stability-augmented ascent with the dynamic-pressure controller.

    Prints final time [s] and Mach number, the largest elevator perturbation [deg], dynamic-pressure
    deviation [% of Q0] and disturbing angle of attack [deg], and whether the ascent is stable.
    With --dof 6 also the largest aileron, rudder [deg], sideslip and bank [deg] and the fraction
    of the time each surface is at a position or rate limit.
    """
    launch = {"launch_latitude_deg": launch_latitude, "launch_longitude_deg": launch_longitude, "azimuth_deg": azimuth}
    for name, value in zip(("--launch-latitude", "--launch-longitude", "--azimuth"), launch.values()):
        if value is not None and (dof != "6" or earth != "wgs84"):
            raise click.BadParameter("applies to --dof 6 --earth wgs84 only", param_hint=name)
    v = load_vehicle(vehicle)
    conditions = conditions_for(v, reference)
    if dof == "6":
        _sixdof(
            v,
            conditions,
            int(run_seed(seed, run_index)[0]),
            config.get("sixdof.turbulence", turbulence),
            _severity(severity),
            feedforward,
            dt,
            gains,
            earth,
            lateral,
            as_json,
            out_dir,
            launch,
        )
        return
    turbulence = config.get("simulation.turbulence", turbulence)
    setup = prepare(
        v,
        turbulence=turbulence,
        severity=_severity(severity),
        dt=dt,
        feedforward=feedforward,
        reference=conditions,
        point_mass=point_mass,
    )
    result = simulate_ascent(v, seed=seed, run=run_index, setup=setup)
    if out_dir:
        # here, not at the top: matplotlib is slow to import; only --out draws
        from spaceplane.plots._style import save
        from spaceplane.plots.simulation import plot_figure_14

        with atomic_directory(out_dir) as tmp:
            (tmp / "simulation_history.csv").write_text(result.history_csv(), encoding="utf-8")
            for key, fig in plot_figure_14(result, setup.ascent).items():  # the ascent the simulation followed
                save(fig, tmp / f"fig{key}.png")
    if as_json:
        echo_envelope(
            v,
            result.summary(),
            conditions=conditions,
            options={"severity": _severity(severity), "point_mass": point_mass, "turbulence": turbulence},
        )
        return
    s = result.summary()
    click.echo(
        f"{v.name}: turbulence {turbulence} ({severity}), seed {seed}, feedforward {feedforward}, "
        f"point mass {point_mass}"
    )
    click.echo(f"  Mach {s['final_mach']:g} at t = {s['final_time_s']:.2f} s; stable: {'yes' if s['stable'] else 'NO'}")
    click.echo(
        f"  max |elevator| {s['max_abs_elevator_deg']:.3f} deg, max |Q - Q0| {s['max_abs_q_deviation_percent']:.3f} %, "
        f"max |alpha_turb| {s['max_abs_alpha_turb_deg']:.3f} deg"
    )
    if out_dir:
        click.echo(f"  wrote {out_dir}/simulation_history.csv and Fig. 14 (a)-(g)")


def _sixdof(
    v, conditions, seed, turbulence, severity, feedforward, dt, gains, earth, lateral, as_json, out_dir, launch
):
    """``simulate --dof 6``: compute, then write and print."""
    setup = prepare_sixdof(
        v,
        gains=gains,
        turbulence=turbulence,
        severity=severity,
        earth=earth,
        dt=dt,
        feedforward=feedforward,
        lateral=lateral,
        reference=conditions,
        **launch,
    )
    result = simulate_sixdof(v, seed=seed, setup=setup)
    if out_dir:
        # here, not at the top: matplotlib is slow to import; only --out draws
        from spaceplane.plots._style import save
        from spaceplane.plots.sixdof import plot_sixdof_run

        with atomic_directory(out_dir) as tmp:
            (tmp / "sixdof_history.csv").write_text(result.history_csv(), encoding="utf-8")
            for key, fig in plot_sixdof_run(result).items():
                save(fig, tmp / f"sixdof_{key}.png")
    s = result.summary()
    if as_json:
        echo_envelope(
            v, {**s, "run_seed": seed}, conditions=conditions, options={"severity": severity, **dict(result.options)}
        )
        return
    sat = s["saturated_fraction"]
    click.echo(
        f"{v.name}: 6-DOF, gains {gains}, turbulence {turbulence} ({severity}), earth {earth}, seed {seed}"
        + ("" if lateral else ", lateral states held")
    )
    lost = f" (lost on {s['lost_by']} at Mach {s['final_mach']:.3g})" if s["lost_by"] else ""
    click.echo(
        f"  Mach {s['final_mach']:.3g} at t = {s['final_time_s']:.2f} s; stable: {'yes' if s['stable'] else 'NO'}{lost}"
    )
    click.echo(
        f"  max |elevator - trim| {s['max_abs_elevator_deg']:.3f} deg, |aileron| {s['max_abs_aileron_deg']:.3f} "
        f"deg, |rudder| {s['max_abs_rudder_deg']:.3f} deg"
    )
    click.echo(
        f"  max |beta| {s['max_abs_beta_deg']:.3f} deg, |Phi| {s['max_abs_phi_deg']:.3f} deg, "
        f"|Q - Q0| {s['max_abs_q_deviation_percent']:.3f} %"
    )
    click.echo("  time at a limit: " + ", ".join(f"{k} {100 * f:.2f} %" for k, f in sat.items()))
    if setup.launch is not None:
        o = setup.options
        click.echo(
            f"  from {o['launch_latitude_deg']:g} deg, {o['launch_longitude_deg']:g} deg heading "
            f"{o['azimuth_deg']:g} deg: inertial speed {s['final_inertial_speed_mps']:.1f} m/s at "
            f"{s['final_latitude_deg']:.3f} deg, {s['final_longitude_deg']:.3f} deg"
        )
    if out_dir:
        click.echo(f"  wrote {out_dir}/sixdof_history.csv and the figures")
