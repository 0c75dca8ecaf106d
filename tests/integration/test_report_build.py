"""The report's build machinery: a section built in a process of its own gives the page it gives
here; the first-run notice and the progress lines without a terminal."""

import json
import re

import pytest

from spaceplane.report import builder


@pytest.fixture
def two_sections(monkeypatch):
    """A report of two quick sections, the second built apart (as the 6-DOF section is)."""
    monkeypatch.setattr(builder, "SECTIONS", ["trajectory", "qcontrol"])
    monkeypatch.setattr(builder, "PARALLEL_SECTIONS", ("qcontrol",))
    monkeypatch.setattr(builder, "_cores", lambda: 2)


def _page(out):
    html = (out / "index.html").read_text()
    return re.sub(r"<details><summary>Provenance</summary>.*?</details>", "", html, flags=re.S)


def test_a_section_built_apart_gives_the_same_page(tmp_path, nal, two_sections):
    steps = []
    apart = builder.build_report(nal, tmp_path / "apart", progress=lambda *a: steps.append(a))
    here = builder.build_report(nal, tmp_path / "here", render_workers=0)
    assert _page(tmp_path / "apart") == _page(tmp_path / "here")
    files = sorted(p.relative_to(tmp_path / "here").as_posix() for p in (tmp_path / "here").rglob("*") if p.is_file())
    assert files == sorted(
        p.relative_to(tmp_path / "apart").as_posix() for p in (tmp_path / "apart").rglob("*") if p.is_file()
    )
    assert any((f.startswith("figures/") and "root_locus" in f) or "figA6" in f for f in files) or len(files) > 5
    assert set(apart["section_seconds"]) == set(here["section_seconds"])
    # progress: every step once, numbered against one total
    assert [s[1] for s in steps][:2] == [0, 1] and {s[2] for s in steps} == {3}
    # this process draws figures before it waits for the section built apart (if that is not done yet)
    titles = [s[0] for s in steps]
    assert "in a second process" in titles[1] and titles[2] == "drawing the figures"
    assert all(t.startswith("waiting for ") and s[1] == 2 for t, s in zip(titles[3:], steps[3:]))


def test_a_vehicle_that_cannot_be_handed_over_is_built_here(tmp_path, nal, two_sections, monkeypatch):
    monkeypatch.setattr(builder, "_vehicle_blob", lambda vehicle, conditions: None)  # as for an unpicklable one
    steps = []
    summary = builder.build_report(nal, tmp_path / "r", progress=lambda *a: steps.append(a))
    assert set(summary["section_seconds"]) >= {"trajectory", "qcontrol"}
    assert not any("second process" in s[0] for s in steps)
    assert 'id="qcontrol"' in (tmp_path / "r" / "index.html").read_text()


def test_an_error_in_the_section_process_reaches_the_build_and_leaves_nothing(tmp_path, nal, two_sections, monkeypatch):
    from spaceplane.vehicles import vehicle_from_dict  # noqa: F401  (the vehicle is rebuilt in the child)

    monkeypatch.setattr(builder, "PARALLEL_SECTIONS", ("no_such_section",))
    monkeypatch.setattr(builder, "SECTIONS", ["trajectory", "no_such_section"])
    with pytest.raises(ModuleNotFoundError):
        builder.build_report(nal, tmp_path / "r")
    assert not (tmp_path / "r").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".r.")]


def test_first_run_notice_and_plain_progress(tmp_path, monkeypatch, two_sections, capsys):
    """Without a terminal: one line before compiling (when a kernel is not cached), then one plain
    line per step on stderr; nothing about compiling when every kernel is cached."""
    from spaceplane.cli import main

    monkeypatch.setattr("spaceplane.kernels.cache.uncached", lambda kernels=None: ["spaceplane.kernels.ascent.fly"])
    assert main(["report", "--out", str(tmp_path / "r"), "--json"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert re.fullmatch(
        r"compiling the numba kernels, once: about \d+ s \(later runs load them from the cache\)", err[0]
    )
    steps = [line for line in err[1:] if line.startswith("report [")]
    # a "waiting for" line (when the section built apart is not done yet) comes after the figures' step,
    # with its number
    waits = [re.match(r"report \[(\d)/3\] waiting for ", s) for s in steps]
    assert all(m.group(1) == "3" for m in waits if m)
    assert [re.match(r"report \[(\d)/3\]", s).group(1) for s, m in zip(steps, waits) if not m] == ["1", "2", "3"]
    monkeypatch.setattr("spaceplane.kernels.cache.uncached", lambda kernels=None: [])
    assert main(["report", "--out", str(tmp_path / "r"), "--json"]) == 0
    out = capsys.readouterr()
    assert "compiling" not in out.err and json.loads(out.out)["command"] == "report"


def test_every_report_kernel_is_known_to_the_cache_check():
    """The notice's list names compiled, cached kernels (a renamed kernel would silence it)."""
    import importlib

    from spaceplane.kernels.cache import REPORT_KERNELS

    for module, name in REPORT_KERNELS:
        disp = getattr(importlib.import_module(module), name)
        assert disp._cache is not None and disp.targetoptions.get("cache", True), (module, name)


def test_the_section_process_compiles_only_for_a_vehicle_it_will_fly(nal):
    """A vehicle the 6-DOF section skips (no Q controller: the Navion) compiles no 6-DOF kernel on a
    first run, so its report does not wait a minute for a section it leaves out."""
    from spaceplane.vehicles import load_vehicle

    navion = load_vehicle("navion")
    assert builder._flies("sixdof", nal) and not builder._flies("sixdof", navion)
    assert builder._flies("qcontrol", navion)  # a section without a say: compiled as before
