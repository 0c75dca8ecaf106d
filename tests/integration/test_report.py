"""The report: files, scoreboard, provenance, escaping, atomic replacement."""

import json
import math
import shutil
import tomllib
from collections import Counter

import pytest

from spaceplane.report import build_report
from spaceplane.vehicles import vehicle_from_dict
from spaceplane.verification.paper import FOR_COMPARISON, published_keys
from spaceplane.verification.tolerance import STATUSES
from spaceplane.verification.trajectory import COLUMNS


@pytest.fixture(scope="module")
def report(nal_report):
    return nal_report


def test_report_files(report):
    out, summary = report
    assert (out / "index.html").is_file() and (out / "report.json").is_file()
    html = (out / "index.html").read_text()
    for key in "abcdefg":
        assert (out / "figures" / f"fig4{key}.png").stat().st_size > 1000
        assert f"figures/fig4{key}.png" in html
    assert (out / "data" / "ascent_history.csv").is_file()
    assert "Table A.1" in html and "Fig. 4 (b)" in html


def test_scoreboard_matches_json(report):
    out, summary = report
    data = json.loads((out / "report.json").read_text())
    html = (out / "index.html").read_text()
    assert f'<span id="cells-passed">{data["cells_passed"]}</span>' in html
    assert f'<span id="cells-failed">{data["cells_failed"]}</span>' in html
    labels = {row["label"]: row for row in data["scoreboard"]}
    assert labels["Table A.1"]["reproduced"] == 55 and labels["Table A.1"]["unexplained"] == 5  # see test_table_a1
    assert labels["Table A.1"]["explained"] == 3  # alpha0, gamma0, CD,0 of the unreachable Mach 1.5 row
    assert data["provenance"]["seed"] == 3 and len(data["provenance"]["vehicle_sha256"]) == 64


def test_report_replaces_atomically(tmp_path, nal, monkeypatch, report):
    out = tmp_path / "r"
    shutil.copytree(report[0], out)  # a built report (the shared one, not built again)
    before = (out / "index.html").read_text()
    import spaceplane.report.sections.trajectory as sec

    def boom(ctx):
        raise RuntimeError("interrupted")

    monkeypatch.setattr(sec, "build", boom)
    with pytest.raises(RuntimeError):
        build_report(nal, out)
    assert (out / "index.html").read_text() == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_other_vehicle_has_no_paper_columns_and_is_escaped(tmp_path, nal_toml_text):
    data = tomllib.loads(nal_toml_text)
    data["vehicle"]["name"] = "<script>alert(1)</script> & co"
    data["vehicle"]["id"] = "copy"
    data["mass"]["takeoff_mass_kg"] = 340000.0
    del data["reference_conditions"]
    del data["published"]
    v = vehicle_from_dict(data, file="copy.toml")
    summary = build_report(v, tmp_path / "r", quick=True)
    html = (tmp_path / "r" / "index.html").read_text()
    assert "<script>alert" not in html and "&lt;script&gt;alert(1)&lt;/script&gt; &amp; co" in html
    assert summary["scoreboard"] == [] and "paper" not in html.split('<nav id="contents">')[1].split("</nav>")[0]
    assert "Table A.1 (" not in html


def test_no_scoreboard_tolerance_exceeds_the_bound_its_reason_states(report):
    out, _ = report
    data = json.loads((out / "report.json").read_text())
    cells = [c for comp in data["comparisons"] for c in comp["cells"]]
    assert len(cells) > 300
    for c in cells:
        paper = abs(c["paper"]) if math.isfinite(c["paper"]) else 0.0
        allowed = max(c["tolerance_rel"] * paper, c["tolerance_abs"])
        bound = max(c["reason_rel"] * paper, c["reason_abs"])
        assert allowed <= bound * (1 + 1e-12), (c["row"], c["column"], c["tolerance"], c["reason"])
    # and no tolerance is so wide that it passes everything (the old ±100 % of Table 2)
    assert max(c["tolerance_rel"] for c in cells) <= 0.35


def test_every_paper_cell_is_counted_once_as_reproduced_explained_or_unexplained(report, nal):
    out, _ = report
    data = json.loads((out / "report.json").read_text())
    html = (out / "index.html").read_text()
    for comp in data["comparisons"]:
        statuses = Counter(c["status"] for c in comp["cells"])
        assert set(statuses) <= set(STATUSES)
        assert {s: statuses.get(s, 0) for s in STATUSES} == {s: comp[s] for s in STATUSES}
        for c in comp["cells"]:
            if c["status"] == "explained":
                assert c["explanation"] and f'id="{c["explanation"]}"' in html, c
    totals = {s: sum(r[s] for r in data["scoreboard"]) for s in STATUSES}
    assert totals == data["cells"] and sum(totals.values()) == sum(len(c["cells"]) for c in data["comparisons"])
    for s, span in (
        ("reproduced", "cells-passed"),
        ("explained", "cells-explained"),
        ("unexplained", "cells-unexplained"),
    ):
        assert f'<span id="{span}">{totals[s]}</span>' in html
    # each published number of the paper (and each Table A.1 entry) is one cell, none twice, none left out
    keys = Counter(c["key"] for comp in data["comparisons"] for c in comp["cells"] if c["key"])
    assert [k for k, n in keys.items() if n > 1] == []
    rows = {
        f"reference_conditions/{col}_mach_{f'{m:g}'.replace('.', '_')}"
        for col in COLUMNS
        for m in nal.reference_conditions.mach
    }
    assert set(keys) == published_keys() | rows
    # 5 Table A.1 cells (test_table_a1.py) and 7 step-1 sensitivities off by 0.002-0.01 (test_design_report.py)
    assert totals["unexplained"] == 12


def test_a_modified_copy_gets_its_own_numbers_and_one_notice(tmp_path, nal_toml_text, monkeypatch):
    import spaceplane.report.builder as builder

    data = tomllib.loads(nal_toml_text)
    data["mass"]["Iyy_kgm2"] *= 1.2
    v = vehicle_from_dict(data, file="copy.toml")
    monkeypatch.setattr(builder, "SECTIONS", ["trajectory"])  # the notice, not every analysis
    summary = build_report(v, tmp_path / "r", quick=True)
    html = (tmp_path / "r" / "index.html").read_text()
    assert summary["scoreboard"] == [] and summary["cells"] == {"reproduced": 0, "explained": 0, "unexplained": 0}
    assert not summary["scoring"]["scored"] and "mass.Iyy_kgm2" in summary["scoring"]["reason"]
    # the reason once, no paper column, no table of the paper
    assert html.count("Not scored") == 1 and "mass.Iyy_kgm2" in html
    assert FOR_COMPARISON not in html and "paper-layout" not in html and "Table A.1 beside" not in html


def test_report_files_honour_the_umask(report):
    """Folders 0777 and files 0666 less the umask (0755 / 0644 under 022): a report can be served or
    shared. The report was built by this process, under its umask."""
    import stat

    from spaceplane.io.atomic import current_umask

    out, _ = report
    mask = current_umask()
    wrong = [
        f"{p.relative_to(out.parent)} {stat.S_IMODE(p.stat().st_mode):o}"
        for p in [out, *out.rglob("*")]
        if stat.S_IMODE(p.stat().st_mode) != ((0o777 if p.is_dir() else 0o666) & ~mask)
    ]
    assert not wrong, f"umask {mask:03o}: {wrong[:10]}"


def test_after_a_full_report_no_report_kernel_is_uncached(report):
    """The first-run notice names kernels a full report compiles: after one, none is left to compile,
    so the next report does not announce a compile."""
    from spaceplane.kernels.cache import uncached

    assert uncached() == []


def test_section_7_is_decided_again_from_each_launch_site(report):
    out, _ = report
    data = json.loads((out / "data" / "sixdof_launch_sites.json").read_text())
    assert len(data["sites"]) == 3 and set(data["verdicts"]) == set(data["sites"])
    assert data["verdict_cases"] == [["step2", "severe"]]
    for v in data["verdicts"].values():
        assert isinstance(v["sufficient"], bool) and 0.0 <= v["p_lost"] <= 1.0
    html = (out / "index.html").read_text()
    answers = html[html.index('id="answers"') : html.index("<section")]
    assert "launch site" in answers  # the §7 box says whether the answer changes over the rotating Earth
