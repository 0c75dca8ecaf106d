"""Physical ranges of the vehicle format: a value outside its documented range is refused in one
line naming the key and the range; the embedded vehicles lie inside every range."""

import math
import re
import tomllib
from importlib import resources

import pytest

from spaceplane.errors import VehicleFileError
from spaceplane.vehicles import list_vehicles, load_vehicle
from spaceplane.vehicles.loader import RANGES, vehicle_from_dict

NAL = tomllib.loads(resources.files("spaceplane.vehicles").joinpath("nal_spaceplane.toml").read_text())


def _with(section, key, value, row=None):
    import copy

    d = copy.deepcopy(NAL)
    if row is None:
        d[section][key] = value
    else:
        d[section][key][row] = value
    return d


@pytest.mark.parametrize(
    "section, key, value, row",
    [
        ("environment", "gravity_mps2", 1e30, None),
        ("environment", "gravity_mps2", 1e-30, None),
        ("mass", "takeoff_mass_kg", 1e-29, None),
        ("geometry", "reference_area_m2", 1e-29, None),
        ("reference_conditions", "V_mps", 1e-30, 0),
        ("reference_conditions", "CD", 1e29, 0),
        ("reference_conditions", "alpha_deg", 90.0, 0),
        ("reference_conditions", "h_m", -1e6, 0),
        ("reference_conditions", "mass_kg", 1e20, 0),
        ("reference_conditions", "thrust_N", 1e15, 0),
    ],
)
def test_values_outside_their_range_are_refused_with_key_and_range(section, key, value, row):
    with pytest.raises(VehicleFileError) as exc:
        vehicle_from_dict(_with(section, key, value, row), file="v.toml")
    msg = str(exc.value)
    assert "\n" not in msg and f"{section}.{key}" in msg, msg
    rng = RANGES.get(key.replace("takeoff_", ""), None)
    if rng is not None and not (value <= 0):
        assert re.search(r"range .* to ", msg) or "too small" in msg, msg


@pytest.mark.parametrize("vid", list_vehicles())
def test_every_embedded_vehicle_is_inside_the_ranges(vid):
    load_vehicle(vid)


def test_the_ranges_are_documented():
    from tests.unit.test_vehicle_format_doc import expanded_page  # the page as the docs build writes it

    doc = expanded_page()
    for key in RANGES:
        assert f"`{key}`" in doc, key


@pytest.mark.parametrize("vid", ["boeing-747-cruise", "navion"])
def test_unknown_times_are_absent_not_nan(vid):
    from spaceplane.reference import flight_conditions

    fc = flight_conditions(load_vehicle(vid))
    assert "time_s" not in fc.columns() and all("time_s" not in p.to_dict() for p in fc.points)


def test_a_table_without_heights_or_times_leaves_them_out():
    import copy

    from spaceplane.reference import flight_conditions

    d = copy.deepcopy(NAL)
    rc = d["reference_conditions"]
    del rc["time_s"]
    h = rc.pop("h_m")
    from spaceplane.environment.atmosphere import get_atmosphere

    rc["density_kgpm3"] = [float(get_atmosphere("paper").density(x)) for x in h]
    fc = flight_conditions(vehicle_from_dict(d, file="v.toml"), "table")
    cols = fc.columns()
    assert "time_s" not in cols and "h_m" not in cols
    assert all(math.isfinite(x) for c in cols.values() for x in c)
