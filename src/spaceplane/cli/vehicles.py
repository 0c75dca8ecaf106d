"""``spaceplane vehicles``: list embedded vehicles, validate vehicle files, or export an embedded one."""

import click

from spaceplane.cli._envelope import echo_envelope, vehicle_block
from spaceplane.errors import SpaceplaneError
from spaceplane.io.atomic import write_text_atomic
from spaceplane.vehicles import list_vehicles, load_vehicle
from spaceplane.vehicles.loader import EMBEDDED, resolve_vehicle_path
from spaceplane.vehicles.schema import SCHEMA_VERSION, markdown_ranges, markdown_tables, schema_dict

__all__ = ["command"]


@click.command("vehicles")
@click.argument("files", nargs=-1, type=click.Path(dir_okay=False))
@click.option(
    "--export",
    "export",
    default=None,
    metavar="NAME",
    help="Write the embedded vehicle NAME's TOML file to FILE (the first argument; standard output "
    "without one or with '-'), as a starting point for a vehicle of your own.",
)
@click.option(
    "--schema",
    "show_schema",
    is_flag=True,
    help="Print the vehicle file format instead: every table and key with its type, unit, default, range "
    "and meaning, and the plausible ranges (Markdown; with --json as data).",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def command(files, export, show_schema, as_json):
    """List the embedded vehicles; with FILES, load and validate each vehicle file.

    A malformed file gets one line naming the file, the key path and the problem (exit status 2).
    ``spaceplane vehicles --export NAME [FILE]`` writes an embedded vehicle's file (never overwriting
    an existing FILE); ``spaceplane vehicles --schema`` prints the file format.
    """
    if show_schema:
        if files or export is not None:
            raise click.UsageError("--schema takes no FILES and no --export")
        if as_json:
            echo_envelope(None, {"schema": schema_dict()})
        else:
            title = f"# Vehicle file format (schema version {SCHEMA_VERSION})"
            click.echo(f"{title}\n\n{markdown_tables(level=2)}\n## Plausible ranges\n\n{markdown_ranges()}", nl=False)
        return
    if export is not None:
        _export(export, files)
        return
    if not files:
        listed = [(name, load_vehicle(name)) for name in list_vehicles()]
        if as_json:
            echo_envelope(None, {"vehicles": [{"file": name, **vehicle_block(v)} for name, v in listed]})
        else:
            for name, v in listed:
                click.echo(f"{name}\t{v.name}\t{v.source}")
        return
    results = []
    for f in files:
        v = load_vehicle(f)
        results.append({"file": f, **vehicle_block(v)})
        if not as_json:
            click.echo(f"{f}: ok ({v.id}, {v.name})")
    if as_json:
        echo_envelope(None, {"vehicles": results})


def _export(name, files):
    import os

    if name not in EMBEDDED:
        import difflib

        close = difflib.get_close_matches(name, list_vehicles(), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise click.BadParameter(
            f"{name!r} is not an embedded vehicle{hint}; one of: {', '.join(list_vehicles())}", param_hint="--export"
        )
    if len(files) > 1:
        raise click.BadParameter("give at most one FILE to write", param_hint="FILE")
    text = resolve_vehicle_path(name).read_text(encoding="utf-8")
    target = files[0] if files else "-"
    if target == "-":
        click.echo(text, nl=False)
        return
    if os.path.lexists(target):
        raise SpaceplaneError(f"{target}: already exists; not overwritten (remove it or choose another FILE)")
    write_text_atomic(target, text)
    click.echo(f"wrote {target} ({name}); check it with: spaceplane vehicles {target}")
