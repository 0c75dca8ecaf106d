"""Build the report folder: run each section, then write index.html, all atomically."""

from __future__ import annotations

import datetime as _dt
import importlib
import platform
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from spaceplane import __version__
from spaceplane._spawned import exit_with_parent
from spaceplane.io.atomic import atomic_directory, write_text_atomic
from spaceplane.io.serialize import dumps
from spaceplane.plots._style import save, save_pickled
from spaceplane.reference import as_conditions
from spaceplane.report.html import esc, size_images
from spaceplane.report.page import index_html as _index_html
from spaceplane.report.sections import SECTIONS
from spaceplane.verification.paper import PaperScoring, paper_scoring
from spaceplane.verification.tolerance import STATUSES

if TYPE_CHECKING:
    from concurrent.futures import Executor

    from spaceplane.reference import FlightConditions
    from spaceplane.vehicles.model import Vehicle

__all__ = [
    "Section",
    "ReportContext",
    "PARALLEL_SECTIONS",
    "FIRST_RUN_COMPILE_S",
    "compile_estimate_s",
    "start_section_process",
    "build_report",
    "consistency_banner",
]


@dataclass
class Section:
    """What a section module's ``build(ctx)`` returns.

    Examples
    --------
    >>> s = Section("rotary", "Rotary derivatives", skipped="the vehicle file has no [ascent]")
    >>> s.html, s.comparisons, s.answer                         # a skipped section carries nothing else
    ('', [], ())
    >>> Section("a", "A").comparisons is not Section("b", "B").comparisons   # each its own list
    True
    """

    id: str
    title: str
    html: str = ""
    comparisons: list = field(default_factory=list)  # ComparisonTable, counted in the scoreboard
    #: Why the section is left out (the data its vehicle file lacks); "" when it is shown.
    skipped: str = ""
    #: (question, html): its answer in a few lines, shown under the report's title.
    answer: tuple = ()


@dataclass
class ReportContext:
    """Shared state of one report build: the vehicle, options, output folder and a result cache.

    Examples
    --------
    >>> import json, tempfile
    >>> import numpy as np
    >>> from pathlib import Path
    >>> from spaceplane.vehicles import load_vehicle
    >>> ctx = ReportContext(vehicle=load_vehicle("navion"), out=Path(tempfile.mkdtemp()))
    >>> calls = []
    >>> [ctx.cached("roots", lambda: calls.append(1) or 42) for _ in range(2)], len(calls)   # computed once
    ([42, 42], 1)
    >>> ctx.write_json("data/x.json", {"g": np.float64(9.80665)}), ctx.files
    ('data/x.json', ['data/x.json'])
    >>> json.loads((ctx.out / "data/x.json").read_text()), ctx.has_paper   # NumPy values converted; no paper values
    ({'g': 9.80665}, False)
    """

    vehicle: Vehicle
    out: Path
    reference: FlightConditions | str = "auto"  # FlightConditions built by the entry point, or a source name
    seed: int = 0
    quick: bool = False
    runs: int | None = None  # Monte Carlo runs per case of the 6-DOF section (None: its default)
    cache: dict = field(default_factory=dict)
    files: list = field(default_factory=list)
    renderer: Executor | None = None  # a concurrent.futures executor that renders figures, or None
    pending: list = field(default_factory=list)
    figures: dict = field(default_factory=dict)  # relative path -> what plots._style.save says of the image
    _scoring: PaperScoring | None = None

    @property
    def scoring(self) -> PaperScoring:
        """Whether this vehicle is the paper's (scored), a copy shown beside the paper (unscored), or
        unrelated (no paper values at all): :func:`spaceplane.verification.paper.paper_scoring`."""
        if self._scoring is None:
            self._scoring = paper_scoring(self.vehicle)
        return self._scoring

    @property
    def has_paper(self) -> bool:
        """Whether the paper's values are shown beside this vehicle's results (scored or not).

        Sections put paper columns only where this is true, so a vehicle unrelated to the paper
        gets a report of computed results alone.
        """
        return self.scoring.shown

    @property
    def conditions(self):
        """The report's reference points (:mod:`spaceplane.reference`): those the entry point built
        and passed as ``reference``, or built once here from a source name; every section takes its
        points, and its flown ascent, from them."""
        return self.cached("conditions", lambda: as_conditions(self.vehicle, self.reference))

    @property
    def ascent(self):
        """The vehicle's flown ascent, the one the reference points carry (None if it cannot fly)."""
        return self.conditions.ascent

    def cached(self, key, compute):
        """Compute a result once per report (e.g. the ascent, used by several sections).

        Parameters
        ----------
        key : str
            Cache key.
        compute : callable
            Called without arguments when the key is missing.
        """
        if key not in self.cache:
            self.cache[key] = compute()
        return self.cache[key]

    def save_figure(self, name: str, fig) -> str:
        """Write ``fig`` as ``figures/NAME.png`` and return that relative path.

        With a renderer (see :func:`build_report`) the figure is pickled and drawn by another
        process while the sections go on computing; :meth:`wait` collects the results.

        Parameters
        ----------
        name : str
            File stem.
        fig : matplotlib Figure
            The figure (closed once handed over).
        """
        rel = f"figures/{name}.png"
        if self.renderer is None:
            self.figures[rel] = save(fig, self.out / rel, data=True)
        else:
            import pickle

            import matplotlib.pyplot as plt

            blob = pickle.dumps(fig)
            plt.close(fig)
            path = str(self.out / rel)
            self.pending.append((rel, self.renderer.submit(save_pickled, blob, path), blob, path))
        self.files += [rel, rel.removesuffix(".png") + ".csv"]
        return rel

    def wait(self) -> None:
        """Wait for every figure handed to the renderer; re-raise the first failure.

        Meanwhile this process draws the figures the renderer has not started, from the last one
        back while the renderer goes on from the first: the figures of the last sections do not
        wait behind the others on one core while this one is idle. Either way a figure is drawn by
        ``plots._style.save_pickled``, so its file and description are the same.
        """
        drawn_here = {
            rel: save_pickled(blob, path)
            for rel, future, blob, path in reversed(self.pending)
            if future.cancel()  # not started by the renderer
        }
        for rel, future, _, _ in self.pending:  # in the order the sections made them
            self.figures[rel] = drawn_here[rel] if rel in drawn_here else future.result()
        self.pending.clear()

    def write_text(self, rel: str, text: str) -> str:
        """Write a text file into the report (atomically) and return its relative path.

        Parameters
        ----------
        rel : str
            Path relative to the report folder.
        text : str
            Content.
        """
        write_text_atomic(self.out / rel, text)
        self.files.append(rel)
        return rel

    def write_json(self, rel: str, obj) -> str:
        """Write ``obj`` as JSON into the report and return its relative path.

        Parameters
        ----------
        rel : str
            Path relative to the report folder.
        obj : object
            JSON-serialisable data (NumPy values are converted).
        """
        return self.write_text(rel, dumps(obj, strict=False, indent=2) + "\n")


#: Sections built in a process of their own while this one builds the others: the 6-DOF campaign,
#: the longest to compute and, on a first run, to compile. The process starts with the report and
#: first compiles the section's own kernel (its module's ``compile_kernels()``) while this one flies
#: the ascent; the section itself starts once the first section (the ascent, whose kernel both
#: processes need) is done, so that the ascent's kernel is compiled only once.
PARALLEL_SECTIONS = ("sixdof",)
#: Wall time [s] of the first report's numba compiles on 2 cores: the cold report minus the warm one,
#: as ``benchmarks/bench_report.py`` measures it (scaled to the idle machine by its load factor) and
#: checks against this figure on each run.
FIRST_RUN_COMPILE_S = 70.0


def compile_estimate_s() -> float | None:
    """Seconds the report's numba compiles will take, or None when every kernel is cached.

    See :mod:`spaceplane.kernels.cache`; the figure is :data:`FIRST_RUN_COMPILE_S` scaled to the
    cores this process may use (the compiles run in two processes at once).

    Examples
    --------
    >>> from spaceplane.kernels.cache import uncached
    >>> estimate = compile_estimate_s()
    >>> (estimate is None) == (not uncached())                  # None exactly when every report kernel is cached
    True
    >>> estimate in (None, FIRST_RUN_COMPILE_S, 1.6 * FIRST_RUN_COMPILE_S)
    True
    """
    from spaceplane.kernels.cache import uncached

    if not uncached():
        return None
    return FIRST_RUN_COMPILE_S * (1.0 if _cores() >= 2 else 1.6)


def _cores() -> int:
    import os

    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _mappingproxy(d):
    """Unpickle a read-only mapping (the vehicle's tables are ``MappingProxyType``)."""
    from types import MappingProxyType

    return MappingProxyType(d)


def _vehicle_blob(vehicle, conditions) -> bytes | None:
    """The vehicle and its reference points pickled for a section process of this build (never written,
    never read from a file), or None for an object built in code that does not pickle."""
    import copyreg
    import io
    import pickle
    from types import MappingProxyType

    buf = io.BytesIO()
    pickler = pickle.Pickler(buf, protocol=pickle.HIGHEST_PROTOCOL)
    pickler.dispatch_table = copyreg.dispatch_table.copy()
    pickler.dispatch_table[MappingProxyType] = lambda m: (_mappingproxy, (dict(m),))
    try:
        pickler.dump((vehicle, conditions))
    except Exception:  # noqa: BLE001 - whatever fails to pickle: the sections are built in this process
        return None
    return buf.getvalue()


def _compile_kernels(names) -> None:
    """Section process, first job: compile (or load) the kernels of the sections ``names`` that say
    how (a module-level ``compile_kernels()``), before their data are ready."""
    for name in names:
        module = importlib.import_module(f"spaceplane.report.sections.{name}")
        warm = getattr(module, "compile_kernels", None)
        if warm is not None:
            warm()


def _section_process(name: str, blob: bytes, out: str, seed: int, quick: bool, runs: int | None):
    """Section process: build one section into the report's temporary folder, drawing its own figures.

    Returns (Section, files written, figure descriptions, seconds).
    """
    import pickle

    vehicle, conditions = pickle.loads(blob)  # noqa: S301 - pickled by the parent build (_vehicle_blob), never an input file
    ctx = ReportContext(vehicle=vehicle, out=Path(out), reference=conditions, seed=seed, quick=quick, runs=runs)
    module = importlib.import_module(f"spaceplane.report.sections.{name}")
    t0 = time.perf_counter()
    section = module.build(ctx)
    return section, ctx.files, ctx.figures, time.perf_counter() - t0


def start_section_process(vehicle=None):
    """Start the process that builds :data:`PARALLEL_SECTIONS` and have it compile their kernels.

    A one-process pool (its jobs run in the order given), or None on one core. Its first job
    compiles (or loads) the kernels of those sections (their modules' ``compile_kernels()``), so a
    caller that starts it before preparing the report (the ``report`` command, before it flies the
    reference ascent) has the 6-DOF kernel compiled meanwhile; :func:`build_report` takes it over
    (``section_pool``) and closes it. A caller that does not hand it over terminates it.

    Parameters
    ----------
    vehicle : Vehicle, optional
        The report's vehicle: a section whose module says it has nothing to fly for it (its
        ``flies(vehicle)`` is false) compiles nothing, and the report does not wait for it.

    Examples
    --------
    >>> pool = start_section_process()                           # a process of its own (none on one core)
    >>> pool is None or len(pool._pool) == 1                     # one worker: its jobs in the order given
    True
    >>> if pool is not None:                                     # not handed over: terminated
    ...     pool.terminate(); pool.join()
    """
    import multiprocessing
    import os

    if _cores() < 2 or not PARALLEL_SECTIONS:
        return None
    pool = multiprocessing.get_context("spawn").Pool(1, initializer=exit_with_parent, initargs=(os.getpid(),))
    names = tuple(n for n in PARALLEL_SECTIONS if vehicle is None or _flies(n, vehicle))
    if names:
        pool.apply_async(_compile_kernels, (names,))
    return pool


def _flies(name: str, vehicle) -> bool:
    """Whether section ``name`` has work for ``vehicle`` (its module's ``flies``; True without one)."""
    flies = getattr(importlib.import_module(f"spaceplane.report.sections.{name}"), "flies", None)
    return True if flies is None else bool(flies(vehicle))


def _renderer(workers: int):
    import multiprocessing
    import os
    from concurrent.futures import ProcessPoolExecutor

    # "spawn": a fresh interpreter, safe beside numba's threads in this process
    return ProcessPoolExecutor(
        max_workers=workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=exit_with_parent,
        initargs=(os.getpid(),),
    )


def build_report(
    vehicle,
    out_dir="report",
    *,
    reference="auto",
    seed: int = 0,
    quick: bool = False,
    runs: int | None = None,
    progress=None,
    render_workers=None,
    section_pool=None,
) -> dict:
    """Run every report section on ``vehicle`` and write the report folder ``out_dir``.

    The folder is built beside ``out_dir`` and moved into place at the end: an interrupted build
    leaves the previous report intact.

    Parameters
    ----------
    vehicle : Vehicle
    out_dir : path
    reference : FlightConditions or {"auto", "table", "trajectory"}
        The reference points of every section (:mod:`spaceplane.reference`): built by the caller and
        used as they are, or a source name resolved once here.
    seed : int
        Seed of every random process in the report.
    quick : bool
        Fewer points where a section allows it (Mach grids, seeds, Monte Carlo runs). For the
        test suite: it saves only about 10 % (most of the time is drawing the figures), so the
        ``report`` command does not offer it.
    runs : int, optional
        Monte Carlo runs per case of the 6-DOF section (default
        :data:`spaceplane.report.sections.sixdof.RUNS`).
    progress : callable, optional
        ``progress(step_title, index, total)`` before each section and before the figures are
        collected (``total`` steps).
    render_workers : int, optional
        Processes that draw the figures while the analyses run (default: one per core beyond
        the first, at most 2; 0 draws them in this process and builds every section here too).
        With two cores or more the sections of :data:`PARALLEL_SECTIONS` are built in a process
        of their own meanwhile.
    section_pool : multiprocessing pool, optional
        That process, started by the caller with :func:`start_section_process` before its own
        preparations (the reference ascent), so that its kernels compile meanwhile; the build closes
        it (None: the build starts its own, unless ``render_workers`` is 0).

    Returns
    -------
    dict
        Summary: path, the vehicle's scoring, the scoreboard (reproduced / explained / unexplained per
        table), the totals (``cells``), every compared cell, seconds taken.

    Examples
    --------
    >>> import dataclasses, json, tempfile
    >>> from pathlib import Path
    >>> from spaceplane.vehicles import load_vehicle
    >>> bare = dataclasses.replace(load_vehicle("navion"), derivatives={})   # a file with no data to analyse
    >>> out = Path(tempfile.mkdtemp()) / "report"
    >>> summary = build_report(bare, out, quick=True, render_workers=0)
    >>> summary["cells"], summary["scoring"]["scored"]         # no paper values: nothing scored
    ({'reproduced': 0, 'explained': 0, 'unexplained': 0}, False)
    >>> json.loads((out / "report.json").read_text())["cells"] == summary["cells"]
    True
    >>> (out / "index.html").read_text().count("</b>: ") == len(SECTIONS)   # each section named once, with why
    True
    """
    start = time.perf_counter()
    out_dir = Path(out_dir)
    with atomic_directory(out_dir) as tmp:
        for stale in ("index.html", "report.json"):
            (tmp / stale).unlink(missing_ok=True)
        n_render = min(2, max(0, _cores() - 1)) if render_workers is None else render_workers
        renderer = _renderer(n_render) if n_render > 0 else None
        ctx = ReportContext(
            vehicle=vehicle, out=tmp, reference=reference, seed=seed, quick=quick, runs=runs, renderer=renderer
        )
        built = {}
        timings = {}
        n_steps = len(SECTIONS) + 1
        # the section process starts first and compiles its kernels while this one flies the ascent
        pool = section_pool if section_pool is not None or render_workers == 0 else start_section_process(vehicle)
        apart: dict[str, Any] = {}  # section name -> AsyncResult of its process
        failed = True
        try:
            conditions = ctx.conditions
            blob = _vehicle_blob(vehicle, conditions) if pool is not None else None
            if pool is not None and blob is None:  # cannot be handed over: every section is built here
                pool.terminate()
                pool.join()
                pool = None
            for i, name in enumerate(SECTIONS):
                module = importlib.import_module(f"spaceplane.report.sections.{name}")
                if pool is not None and name in PARALLEL_SECTIONS:
                    if progress:
                        progress(f"{module.TITLE} (in a second process)", i, n_steps)
                    continue
                if progress:
                    progress(module.TITLE, i, n_steps)
                t0 = time.perf_counter()
                built[name] = module.build(ctx)
                timings[name] = time.perf_counter() - t0
                if pool is not None and not apart:  # the first section done: its kernels are compiled
                    apart = {
                        n: pool.apply_async(_section_process, (n, blob, str(tmp), seed, quick, runs))
                        for n in SECTIONS
                        if n in PARALLEL_SECTIONS
                    }
            if progress:
                progress("drawing the figures", len(SECTIONS), n_steps)
            t0 = time.perf_counter()
            ctx.wait()  # this process draws figures too while the section process finishes
            timings["figures (waiting for the renderers)"] = time.perf_counter() - t0
            for name, job in apart.items():
                if progress and not job.ready():
                    progress(
                        f"waiting for {importlib.import_module(f'spaceplane.report.sections.{name}').TITLE}",
                        len(SECTIONS),
                        n_steps,
                    )
                section, files, figures, seconds = job.get()
                built[name] = section
                ctx.files.extend(files)
                ctx.figures.update(figures)
                timings[name] = seconds
            failed = False
        finally:
            if pool is not None:
                if failed:  # an error or an interrupt: the section process is stopped, not waited for
                    pool.terminate()
                else:
                    pool.close()
                pool.join()
            if renderer is not None:
                renderer.shutdown(wait=True, cancel_futures=True)
        sections = [built[name] for name in SECTIONS]
        scoreboard = [
            {
                "label": c.label,
                "title": c.title,
                "section": s.id,
                "scored": c.scored,
                **c.counts(),
                "passed": c.n_passed,
                "failed": c.n_failed,
                "explanations": dict(c.explanations),
            }
            for s in sections
            for c in s.comparisons
        ]
        totals = {status: sum(r[status] for r in scoreboard if r["scored"]) for status in STATUSES}
        provenance = {
            "vehicle": vehicle.id,
            "vehicle_name": vehicle.name,
            "vehicle_file": str(vehicle.path) if vehicle.path else None,
            "vehicle_sha256": vehicle.sha256,
            "spaceplane_version": __version__,
            "python": platform.python_version(),
            "seed": seed,
            "quick": quick,
            "runs": runs or importlib.import_module("spaceplane.report.sections.sixdof").RUNS,
            "date": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        }
        elapsed = time.perf_counter() - start
        summary = {
            "provenance": provenance,
            "scoring": ctx.scoring.to_dict(),
            "scoreboard": scoreboard,
            "cells": totals,
            "comparisons": [dict(c.to_dict(), section=s.id) for s in sections for c in s.comparisons],
            "cells_passed": totals["reproduced"],
            "cells_failed": totals["explained"] + totals["unexplained"],
            "section_seconds": timings,
            "seconds": elapsed,
            "reference": conditions.describe(),
        }
        ctx.write_json("report.json", summary)
        page = size_images(_index_html(vehicle, sections, scoreboard, provenance, ctx.scoring, conditions), ctx.figures)
        (tmp / "index.html").write_text(page, encoding="utf-8")
    summary["path"] = str(out_dir.resolve() / "index.html")
    return summary


def consistency_banner(conditions) -> str:
    """A banner for the top of the report where the vehicle's ascent and its [reference_conditions]
    disagree (:func:`spaceplane.reference.check_consistency`): which source the analyses use and why,
    and, where a source was asked for, one line per quantity, as on stderr.

    Parameters
    ----------
    conditions : FlightConditions
        The report's reference points; empty string when it has no warnings.

    Examples
    --------
    >>> import dataclasses
    >>> from spaceplane.reference import check_consistency, flight_conditions
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> conditions = flight_conditions(v, "table")
    >>> consistency_banner(conditions)                          # the paper's table and its ascent agree within 3 %
    ''
    >>> strict = dataclasses.replace(conditions, warnings=check_consistency(v, tolerance=0.001))   # within 0.1 %
    >>> banner = consistency_banner(strict)
    >>> banner.count("<li>") == len(strict.warnings) > 0, "<code>table</code>" in banner
    (True, True)
    """
    if not conditions.warnings:
        return ""
    items = "".join(
        f"<li>{esc(w.message(conditions.vehicle_id, conditions.source).removeprefix('warning: '))}</li>"
        for w in conditions.warnings
    )
    return (
        f'<div class="note banner" id="consistency-banner"><p><b>This vehicle file is not consistent '
        f"with itself.</b> The analyses use the reference source <code>{esc(conditions.source)}</code>: "
        f"{esc(conditions.reason)}. The flown ascent and <code>[reference_conditions]</code> differ:</p>"
        f"<ul>{items}</ul></div>"
    )
