"""Every sentence of a report from the vehicle's own results: a modified copy of the NAL file (mass and
thrust +10 %, the ascent at 70 kPa), the Boeing 747 and the Navion. No number, goal, region or caption
of the NAL paper appears in their reports; sections whose data a file lacks are named once."""

import csv
import json
import re
import tomllib

import pytest

from spaceplane.report import build_report
from spaceplane.trajectory import fly_ascent
from spaceplane.vehicles import load_vehicle, vehicle_from_dict

#: Wording of the NAL paper's figures and tables: its regions, canards, open circles, table names.
PAPER_WORDING = (
    "canard",
    "open circle",
    "MIL L1",
    "Table A.1",
    "Table 3 at",
    "Table 2 and",
    "§3.3",
    "NAL paper, for comparison",
    "±0.3° (paper)",
    "Q0 ± 1 % (paper)",
)
#: What Fig. 7 must not draw or name for another vehicle: the paper's regions and published roots.
FIG7_WORDING = ("acceptable", "desired", "Table 3", "canard", "paper")


def _modified_copy(nal_toml_text):
    data = tomllib.loads(nal_toml_text)
    data["vehicle"]["id"] = "nal-copy"
    data["mass"]["takeoff_mass_kg"] *= 1.1
    data["ascent"]["initial_mass_kg"] *= 1.1
    data["propulsion"]["thrust_max"]["scale_N"] *= 1.1
    data["ascent"]["dynamic_pressure_Pa"] = 70e3
    return vehicle_from_dict(data, file="copy.toml")


@pytest.fixture(scope="module")
def copy_report(tmp_path_factory, nal_toml_text):
    v = _modified_copy(nal_toml_text)
    out = tmp_path_factory.mktemp("copy") / "r"
    build_report(v, out, quick=True)
    return v, out, (out / "index.html").read_text()


@pytest.fixture(scope="module", params=["boeing-747-cruise", "navion"])
def aircraft_report(request, tmp_path_factory):
    v = load_vehicle(request.param)
    out = tmp_path_factory.mktemp(request.param) / "r"
    summary = build_report(v, out, quick=True)
    return v, out, (out / "index.html").read_text(), summary


def _text(html):
    """The page's visible text (tags removed)."""
    return re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", html))


def test_the_copy_shows_its_own_initial_condition_and_none_of_the_nal(copy_report, nal_ascent, nal):
    v, out, html = copy_report
    own = fly_ascent(v).initial
    text = _text(html)
    # its own alpha_I [deg] and T_I [kN], as the initial-condition table prints them (4 significant figures)
    assert f"{own.alpha_deg:.3f}" in text and f"{own.thrust_N / 1e3:,.0f}".replace(",", "") in text.replace(",", "")
    assert abs(own.alpha_deg - nal_ascent.initial.alpha_deg) > 0.1  # the copy flies another ascent
    # none of the NAL's: neither our computed initial condition of the NAL nor the paper's §3.3 numbers
    paper = nal.published["ascent_initial"]
    for value in (
        f"{nal_ascent.initial.alpha_deg:.3f}",
        f"{nal_ascent.initial.thrust_N / 1e3:.0f} kN",
        f"{paper['alpha_deg']:g} deg",
        f"{paper['thrust_N'] / 1e3:g} kN",
        "1-2 s",
        "1–2 s",
    ):
        assert value not in text, value
    # the copy keeps the NAL file's canard configuration: its canard points and tables are its own data
    for words in (w for w in PAPER_WORDING if not (w == "canard" and "canard" in v.derivatives)):
        assert words not in text, words
    assert text.count("Not scored") == 1  # the one notice, with what differs
    assert "dynamic_pressure_Pa" in text


def test_the_copy_has_no_paper_scoreboard(copy_report):
    _, out, html = copy_report
    data = json.loads((out / "report.json").read_text())
    assert data["scoreboard"] == [] and not data["scoring"]["scored"]
    assert 'id="scoreboard"' not in html


def test_aircraft_reports_carry_no_nal_wording_and_name_skipped_sections_once(aircraft_report):
    v, out, html, summary = aircraft_report
    text = _text(html)
    for words in PAPER_WORDING:
        assert words not in text, (v.id, words)
    # skipped sections: out of the contents and the page, named once in the "not analysed" list
    nav = html.split('<nav id="contents">')[1].split("</nav>")[0]
    listed = html.split('<div id="not-analysed">')[1].split("</div>")[0]
    for title in re.findall(r"<li><b>([^<]+)</b>", listed):
        assert title not in nav and text.count(title) == 1, title
    assert "file lacks" not in nav
    assert "constant-dynamic-pressure ascent" in listed  # no [ascent]: no trajectory, named with why


def test_aircraft_fig7_goal_is_the_designs_own(aircraft_report):
    """Fig. 7 (a) draws as the design goal the short period the report's own step-1 design assigns;
    neither figure nor caption draws or names the paper's regions or values."""
    v, out, html, _ = aircraft_report
    captions = re.findall(r"<figcaption[^>]*>(Fig\. 7 [^<]*)", html)
    assert len(captions) == 2
    for name in ("fig7a", "fig7b"):
        with open(out / "figures" / f"{name}.csv", newline="") as f:
            series = {r["series"] for r in csv.DictReader(f)}
        for words in FIG7_WORDING:
            assert not any(words in t for t in captions), (name, words)
            assert not any(words in t for t in series), (name, words, series)
    design = json.loads((out / "data" / "design_step1.json").read_text())["points"][0]
    goal = complex(*design["longitudinal"]["short_period"][0])
    with open(out / "figures" / "fig7a.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["series"] == "design goal"]
    assert rows, "no design goal drawn"
    drawn = {(round(float(r["x"]), 9), round(abs(float(r["y"])), 9)) for r in rows}
    assert drawn == {(round(goal.real, 9), round(abs(goal.imag), 9))}


def test_one_point_aircraft_have_no_mach_curves(aircraft_report):
    """The 747 and the Navion are analysed at one flight condition: no figure against Mach."""
    v, out, html, _ = aircraft_report
    for name in ("fig8", "fig9", "fig11", "fig12"):
        assert f"figures/{name}.png" not in html
    assert not (out / "figures" / "fig8.png").exists()


def test_every_figure_has_its_data_beside_it(aircraft_report):
    _, out, html, _ = aircraft_report
    images = re.findall(r'<img src="(figures/[^"]+\.png)"', html)
    assert images
    for src in images:
        csv_path = src.removesuffix(".png") + ".csv"
        assert f'href="{csv_path}"' in html and (out / csv_path).stat().st_size > 30, src


def test_a_longitudinal_only_vehicle_gets_its_report_without_lateral_results(tmp_path):
    """The winged cone (Wang & Stengel 2000) has no lateral derivatives: its report names the lateral
    axis absent once in the modes and design sections instead of drawing kinematic zeros or failing."""
    v = load_vehicle("winged-cone")
    assert "lateral" in v.absent_axes("clean")
    summary = build_report(v, tmp_path / "r", quick=True)
    html = (tmp_path / "r" / "index.html").read_text()
    text = _text(html)
    assert 'id="modes"' in html and 'id="design"' in html
    assert "No lateral modes" in text and "no lateral axis" in text
    assert not (tmp_path / "r" / "figures" / "fig7b.png").exists() and "Fig. 10" not in text
    assert "LCDP (1)" not in text and "K3 (2)" not in text  # no lateral columns
    assert "'acceptable' contours" not in text  # its step-2 region is its own, not the paper's
    assert "No lateral loops" in text and "aileron and rudder together" not in text  # robustness: pitch loops
    assert summary["cells"]["reproduced"] == 0 and not any(w in text for w in PAPER_WORDING)
