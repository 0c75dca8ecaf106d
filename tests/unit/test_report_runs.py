"""The 6-DOF section's Monte Carlo size: ``report --runs N`` reaches the section, whose campaign, launch
sites and JSON use it, and whose runs are those of ``run_seed`` (``simulate --dof 6 --run i``)."""

import json

from click.testing import CliRunner

from spaceplane.report.builder import ReportContext
from spaceplane.report.sections import sixdof
from spaceplane.vehicles import load_vehicle


def test_the_section_flies_the_runs_asked_for(tmp_path):
    ctx = ReportContext(vehicle=load_vehicle(), out=tmp_path, runs=3)
    sixdof.build(ctx)
    data = json.loads((tmp_path / "data" / "sixdof.json").read_text())
    assert data["runs_per_case"] == 3 and all(c["lost"]["of"] == 3 for c in data["cases"])
    sites = json.loads((tmp_path / "data" / "sixdof_launch_sites.json").read_text())
    assert sites["runs_per_site"] == 3 and all(r["runs"] == 3 for r in sites["sites"].values())


def test_report_runs_reaches_the_build(monkeypatch, tmp_path):
    from spaceplane.cli import report as cli

    seen = {}

    def fake_build(vehicle, out_dir, **kw):
        seen.update(kw)
        return {
            "path": str(tmp_path / "index.html"),
            "cells": dict.fromkeys(("reproduced", "explained", "unexplained"), 0),
            "scoring": {"scored": False},
            "seconds": 0.0,
        }

    monkeypatch.setattr(cli, "build_report", fake_build)
    monkeypatch.setattr("spaceplane.report.builder.start_section_process", lambda vehicle=None: None)
    r = CliRunner().invoke(cli.command, ["--runs", "7", "--out", str(tmp_path / "r"), "--vehicle", "navion"])
    assert r.exit_code == 0, r.output
    assert seen["runs"] == 7
    r = CliRunner().invoke(cli.command, ["--out", str(tmp_path / "r"), "--vehicle", "navion"])
    assert seen["runs"] == sixdof.RUNS == 50
