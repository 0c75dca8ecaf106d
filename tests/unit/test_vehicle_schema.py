"""The vehicle file schema agrees with the model's own defaults and names, and prints from the CLI."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from spaceplane.vehicles.model import (
    DEFAULT_ACTUATORS,
    DERIVATIVE_NAMES,
    GOAL_MODES,
    OSCILLATORY_GOALS,
    SURFACES,
    Environment,
)
from spaceplane.vehicles.schema import RANGES, SCHEMA, USUAL, Key, iter_keys, schema_dict, table_spec

SRC = str(Path(__file__).resolve().parents[2] / "src")


def test_the_environment_defaults_are_the_models():
    spec = table_spec("environment")
    assert Environment(**{k.name: k.default for k in spec.keys}) == Environment()


def test_the_actuator_defaults_are_the_models():
    spec = table_spec("actuators.SURFACE")
    for surface in SURFACES:
        d = DEFAULT_ACTUATORS[surface]
        got = [spec[k].default_for(surface) for k in ("time_constant_s", "position_limit_deg", "rate_limit_deg_per_s")]
        assert got == [d.time_constant_s, d.position_limit_deg, d.rate_limit_deg_per_s], surface
    assert table_spec("actuators").placeholder.choices == SURFACES


def test_the_derivatives_and_goals_are_the_models():
    assert tuple(k.name for k in table_spec("derivatives.CONFIG").columns) == DERIVATIVE_NAMES
    goals = table_spec("design.goals")
    assert tuple(k.name for k in goals.keys if k.type in ("root", "root pair")) == GOAL_MODES
    assert tuple(k.name for k in goals.keys if k.type == "root pair") == OSCILLATORY_GOALS


def test_every_range_is_the_quantitys_and_the_usual_lies_inside():
    for spec, key in iter_keys():
        if key.quantity:
            lo, hi = RANGES[key.quantity]
            # a key may narrow its quantity's range, never widen it
            assert lo <= key.minimum and key.maximum <= hi, (spec.path, key.name)
            assert key.usual == USUAL.get(key.quantity), (spec.path, key.name)
        if key.usual is not None:
            assert key.minimum <= key.usual[0] < key.usual[1] <= key.maximum, (spec.path, key.name)
        assert key.required is False or key.default is None, (spec.path, key.name)  # no default if required
    used = {key.quantity for _, key in iter_keys() if key.quantity}
    assert used == set(RANGES), set(RANGES) - used


def test_paths_resolve_to_their_tables_and_others_do_not():
    assert [table_spec(p).path for p in ("derivatives.canard", "trim.clean", "published.x", "design.goals")] == [
        "derivatives.CONFIG",
        "trim.CONFIG",
        "published.NAME",
        "design.goals",
    ]
    for path in ("actuators.flap", "geometry.span_m", "nosuch", "derivatives.clean.more"):
        with pytest.raises(KeyError):
            table_spec(path)
    assert len({spec.path for spec in SCHEMA}) == len(SCHEMA)
    with pytest.raises(ValueError, match="unknown key type"):
        Key("x", "float", "a typo of a type")


def _cli(*args):
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.run(
        [sys.executable, "-m", "spaceplane", "vehicles", *args], capture_output=True, text=True, env=env
    )


def test_cli_prints_the_schema():
    doc = json.loads(_cli("--schema", "--json").stdout)
    assert doc["schema"] == json.loads(json.dumps(schema_dict()))
    text = _cli("--schema").stdout
    assert text.startswith("# Vehicle file format (schema version 1)\n")
    assert all(f"## `{spec.title}`" in text for spec in SCHEMA[1:]) and "## Plausible ranges" in text
    bad = _cli("--schema", "navion")
    assert bad.returncode == 2 and len(bad.stderr.splitlines()) == 1, bad.stderr


def test_a_sub_table_named_like_a_path_is_read_by_its_placeholders_schema():
    import tomllib

    from spaceplane.errors import VehicleFileError
    from spaceplane.vehicles import resolve_vehicle_path, vehicle_from_dict

    data = tomllib.loads(resolve_vehicle_path("navion").read_text(encoding="utf-8"))
    clean = next(iter(data["derivatives"].values()))
    data["derivatives"] = {"mach.5": clean}  # a quoted name with a dot: [derivatives."mach.5"]
    data["published"] = {"x.y": {"h_m": 1.0}}
    v = vehicle_from_dict(data, file="n.toml")
    assert list(v.derivatives) == ["mach.5"] and v.published["x.y"] == {"source": "", "h_m": 1.0}
    data["derivatives"]["mach.5"] = {**clean, "Cm_qq": [1.0]}
    with pytest.raises(VehicleFileError, match=r"^n\.toml: derivatives\.mach\.5\.Cm_qq: unknown key \(did you mean"):
        vehicle_from_dict(data, file="n.toml")
