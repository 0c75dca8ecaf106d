"""``spaceplane modes``: eigenvalues of the unaugmented vehicle and their modes (paper §4, Fig. 7)."""

import click

from spaceplane.cli._common import json_option, mach_option, out_option, print_line, print_table, vehicle_option
from spaceplane.cli._envelope import conditions_for, echo_envelope, reference_option
from spaceplane.cli.options import flatten
from spaceplane.dynamics.modes import LATERAL_MODES, analyse_modes, default_machs, mode_map
from spaceplane.formatting import format_number as fmt
from spaceplane.io.atomic import atomic_directory
from spaceplane.io.serialize import dumps
from spaceplane.vehicles import load_vehicle

__all__ = ["command"]


@click.command("modes")
@vehicle_option
@click.option(
    "--config",
    default="clean",
    show_default=True,
    metavar="NAME",
    help="Derivative table: 'clean' (Table A.2) or 'canard' (Table A.3), or any the vehicle file has.",
)
@reference_option
@mach_option("Mach number(s) (default: the seven reference points).")
@click.option(
    "--gravity",
    type=click.Choice(["paper", "exact"]),
    default=None,
    help="Side-force gravity: eq (17) as printed (m g sin Phi) or m g cos(theta) sin(Phi) "
    "[default: the vehicle file's gravity_components, 'paper' for the NAL Spaceplane].",
)
@click.option(
    "--thrust",
    "thrust_speed",
    type=click.Choice(["file", "engine"]),
    default="file",
    show_default=True,
    help="Thrust change with speed: the file's dthrust_dV_N_per_mps (0: constant thrust) or the "
    "engine model's slope at fixed throttle and the reference altitude.",
)
@click.option(
    "--states",
    type=click.Choice(["paper", "full"]),
    default="paper",
    show_default=True,
    help="The paper's 4 + 4 states, or 'full': those and the altitude (density, speed of sound, thrust "
    "and gravity gradients), which adds the height mode.",
)
@click.option(
    "--earth",
    type=click.Choice(["flat", "spherical"]),
    default="flat",
    show_default=True,
    help="Flat Earth, constant g (the paper's), or spherical: g = mu/r^2 and the horizon turning at V/r.",
)
@json_option
@out_option("Fig. 7 (a), (b) and the mode map (PNG), A and B matrices (CSV) and modes.json")
def command(vehicle, config, reference, machs, gravity, thrust_speed, states, earth, as_json, out_dir):
    """Linearise eq (16) at each reference point and classify the modes (Fig. 7).

    Eigenvalues in 1/s; omega_n [rad/s] and zeta for a complex pair; for a real root lambda the
    time constant tau = -1/lambda [s] (positive = convergent; the paper's T = 1/Re of §4.2 is -tau)
    and the time to half ln2/-lambda or to double ln2/lambda [s].
    Matrices in SI units with angles in rad (states alpha, beta, u, p, q, r, theta, phi, and h [m]
    with --states full; inputs elevator, aileron, rudder [rad], thrust [N]).
    """
    v = load_vehicle(vehicle)
    v.derivative_table(config)  # a clear error for an unknown configuration
    mach_list = flatten(machs) if machs else default_machs(v, config)
    gravity = gravity or v.environment.gravity_components
    conditions = conditions_for(v, reference, machs=mach_list)
    points = analyse_modes(
        v,
        mach_list,
        config=config,
        reference=conditions,
        gravity=gravity,
        thrust_speed=thrust_speed,
        states=states,
        earth=earth,
    )
    absent = _absent_modes(v, config)
    if out_dir:
        _write(v, points, config, conditions, gravity, out_dir, states=states, earth=earth)
    if as_json:
        echo_envelope(
            v,
            {"points": [_point_dict(p, absent) for p in points]},
            conditions=conditions,
            options={"machs": mach_list, "gravity": gravity},
        )
        return
    _print(v, points, absent)
    if out_dir:
        lo, hi = conditions.mach_range
        maps = "mode_map.png, mode_map.csv, " if hi > lo else ""
        click.echo(f"wrote {out_dir}/: fig7a.png, fig7b.png, {maps}modes.json, matrices/*.csv")


def _write(vehicle, points, config, reference, gravity, out_dir, states="paper", earth="flat"):
    # here, not at the top: matplotlib is slow to import; only --out draws
    from spaceplane.plots._style import save
    from spaceplane.plots.modes import plot_figure_7a, plot_figure_7b, plot_mode_map

    machs = [p.mach for p in points]
    # Fig. 7: the clean configuration at the chosen points, canard points where the canard table reaches.
    sets = {name: [] for name in ("clean", "canard")}
    for name in sets:
        if name == config:
            sets[name] = points
        elif name in vehicle.derivatives:
            lo, hi = vehicle.derivatives[name].mach_range
            inside = [m for m in machs if lo - 1e-12 <= m <= hi + 1e-12]
            if inside:
                sets[name] = analyse_modes(
                    vehicle, inside, config=name, reference=reference, gravity=gravity, states=states, earth=earth
                )
    main = sets["clean"] or points
    other = sets["canard"] if sets["clean"] else []
    # The mode map, between the run's reference points (along the flown ascent, or between the file's
    # table rows): only where they span a Mach range.
    lo, hi = reference.mach_range
    mmap = mode_map(vehicle, config=config, reference=reference, gravity=gravity) if hi > lo else None
    with atomic_directory(out_dir) as tmp:
        save(plot_figure_7a(main, other), tmp / "fig7a.png")
        save(plot_figure_7b(main, other), tmp / "fig7b.png")
        doc = {"points": [p.to_dict() for p in points]}
        if mmap is not None:
            save(plot_mode_map(mmap, points), tmp / "mode_map.png")
            (tmp / "mode_map.csv").write_text(mmap.to_csv(), encoding="utf-8")
            doc["mode_map_summary"] = mmap.summary()
        (tmp / "modes.json").write_text(dumps(doc, indent=2) + "\n", encoding="utf-8")
        mdir = tmp / "matrices"
        mdir.mkdir(exist_ok=True)
        for p in points:
            stem = f"M{p.mach:g}_{p.config}"
            for part, model in (
                ("full", p.model),
                ("longitudinal", p.model.longitudinal()),
                ("lateral", p.model.lateral()),
            ):
                (mdir / f"{stem}_{part}_A.csv").write_text(model.to_csv("A"), encoding="utf-8")
                (mdir / f"{stem}_{part}_B.csv").write_text(model.to_csv("B"), encoding="utf-8")


def _absent_modes(vehicle, config) -> dict:
    """Modes the vehicle file cannot describe, with the reason: the lateral ones of a longitudinal-only
    vehicle (:meth:`~spaceplane.vehicles.model.Vehicle.absent_axes`), whose lateral roots are only kinematics."""
    why = vehicle.absent_axes(config).get("lateral")
    return dict.fromkeys(LATERAL_MODES, why) if why else {}


def _point_dict(point, absent) -> dict:
    d = point.to_dict()
    for m, why in absent.items():
        d["modes"][m] = {"absent": why}
    return d


def _fmt_mode(mode, tol=0.0):
    """A mode's roots; a root with ``|Re| <= tol`` is neutral (on the axis to within rounding)."""
    ev = mode.eigenvalues
    if mode.oscillatory:
        z = ev[0]
        if abs(z.real) <= tol:
            return f"± {fmt(abs(z.imag))}i  (neutral, ω0 {fmt(mode.omega_n, '.3g')})"
        return f"{fmt(z.real)} ± {fmt(abs(z.imag))}i  (ω0 {fmt(mode.omega_n, '.3g')}, ζ {fmt(mode.zeta, '.3g')})"
    if all(abs(z.real) <= tol for z in ev):
        return ", ".join("0" for _ in ev) + "  (neutral)"
    roots = ", ".join("0" if abs(z.real) <= tol else fmt(z.real, "+.4g") for z in ev)
    tau = ", ".join("neutral" if abs(z.real) <= tol else fmt(t, ".3g") for z, t in zip(ev, mode.time_constant_s))
    return f"{roots}  (τ {tau} s)"


def _neutral_tol(point) -> float:
    """The neutral tolerance of the point's roots (:func:`~spaceplane.control.design.neutral_modes`:
    :data:`~spaceplane.control.margins.NEUTRAL_RTOL` times its fastest root) [1/s]."""
    from spaceplane.control.design import neutral_modes

    return neutral_modes({k: m.eigenvalues for k, m in point.modes.items()})["tolerance_per_s"]


def _print(vehicle, points, absent):
    names = ["short_period", "phugoid", "dutch_roll", "roll", "spiral"]
    if points and "height" in points[0].modes:
        names.append("height")
    title = (
        (f"{vehicle.name}: unaugmented modes, configuration {points[0].config}, reference {points[0].reference} [1/s]")
        if points
        else "no points"
    )
    rows = [
        [f"{p.mach:g}", *["absent" if m in absent else _fmt_mode(p.modes[m], _neutral_tol(p)) for m in names]]
        for p in points
    ]
    print_table(title, ["Mach", *[m.replace("_", " ") for m in names]], rows, justify=["right"] + ["left"] * len(names))
    if absent:
        print_line(f"lateral modes absent: {next(iter(absent.values()))}")
