"""Unusual values of a vehicle file: inside the plausible range, outside the usual one, analysed as
given with one warning naming the key; none for the embedded vehicles; none beside an error."""

import re
import subprocess
import sys
import warnings

import pytest

from spaceplane.errors import UnusualValueWarning
from spaceplane.vehicles import list_vehicles, load_vehicle
from spaceplane.vehicles.loader import RANGES, USUAL, resolve_vehicle_path


def _copy(tmp_path, old, new):
    text = resolve_vehicle_path("nal-spaceplane").read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "unusual.toml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


ALPHA = (
    "alpha_deg = [1.667, 1.69, 2.37, 2.85, 3.933, 4.56, 4.40]",
    "alpha_deg = [1.667, 1.69, 2.37, 2.85, 3.933, 4.56, 31.0]",
)


def test_usual_ranges_lie_inside_the_plausible_ones():
    for key, (lo, hi) in USUAL.items():
        plo, phi = RANGES[key]
        assert plo <= lo < hi <= phi, key


@pytest.mark.parametrize("name", list_vehicles())
def test_embedded_vehicles_have_no_unusual_value(name):
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnusualValueWarning)
        load_vehicle(name)


def test_unusual_value_is_analysed_as_given_with_one_warning(tmp_path):
    path = _copy(tmp_path, *ALPHA)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        v = load_vehicle(path)
    odd = [w for w in caught if issubclass(w.category, UnusualValueWarning)]
    assert len(odd) == 1
    text = str(odd[0].message)
    assert "unusual.toml: reference_conditions.alpha_deg: 31 is unusual (usual range -30 to 30)" in text
    assert v.reference_conditions["alpha_deg"][-1] == 31.0


def test_cli_says_it_once_after_success_and_not_beside_an_error(tmp_path):
    path = _copy(tmp_path, "gravity_mps2 = 9.80665", "gravity_mps2 = 0.9")
    text = path.read_text(encoding="utf-8").replace(*ALPHA)
    path.write_text(text, encoding="utf-8")
    ok = subprocess.run([sys.executable, "-m", "spaceplane", "vehicles", str(path)], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    lines = ok.stderr.splitlines()
    assert lines == [
        f"warning: {path.name}: environment.gravity_mps2: 0.9 is unusual (usual range 1 to 30); analysed as given",
        f"warning: {path.name}: reference_conditions.alpha_deg: 31 is unusual (usual range -30 to 30); analysed as "
        "given",
    ], lines
    # the ascent of a 0.9 m/s^2 planet asks for more thrust than there is: the error alone
    bad = subprocess.run(
        [sys.executable, "-m", "spaceplane", "trajectory", "--vehicle", str(path)], capture_output=True, text=True
    )
    assert bad.returncode == 2
    assert len(bad.stderr.splitlines()) == 1 and bad.stderr.startswith("error: "), bad.stderr


def _numbers(cell):
    return [float(x.replace("−", "-")) for x in re.findall(r"[−-]?[\d.]+(?:e[−-]?\d+)?", cell)]


def test_the_format_page_lists_the_usual_ranges():
    from tests.unit.test_vehicle_format_doc import expanded_page  # the page as the docs build writes it

    section = expanded_page().split("## Plausible ranges and limits", 1)[1].split("\n## ", 1)[0]
    seen = set()
    for row in section.splitlines():
        if not row.startswith("| `"):
            continue
        first, _, usual = row.split("|")[1:4]
        keys = [k for k in re.findall(r"`(\w+)`", first) if k in RANGES]
        named = re.match(r"\s*([A-Za-z_]+)\s", usual)
        if named and named.group(1) in keys:  # "CL -3 - 3": the cell names the one key it is for
            keys = [named.group(1)]
        nums = _numbers(usual)
        for key in keys:
            if key in USUAL:
                assert tuple(nums[-2:]) == USUAL[key], (key, usual)
                seen.add(key)
            else:
                assert not nums, (key, usual)
    assert seen == set(USUAL), set(USUAL) - seen
