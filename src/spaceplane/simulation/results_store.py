"""The results store of a Monte Carlo campaign: a folder of Parquet parts, written incrementally.

::

    OUT/manifest.json                     the campaign, its seeds and provenance (also in every part)
    OUT/summary/part-FIRST-COUNT.parquet  one row per run (SUMMARY_UNITS, or SIXDOF_SUMMARY_UNITS)
    OUT/histories/part-....parquet        with histories: one row per recorded step and run
    OUT/summary.json                      the statistics (CampaignResult.summary), at the end

Each part is written to a temporary name, then renamed; its schema carries the units (field
metadata ``unit``) and the provenance (schema metadata ``spaceplane``: package version, campaign
file content and SHA-256, campaign seed, vehicle, the simulation's degrees of freedom and options).
One writer per folder (``.lock``). A campaign stopped, even by SIGKILL, resumes: the runs already in
``summary/`` are kept, damaged parts removed, and a folder of a different campaign (other file,
seed, vehicle or options) is refused (:class:`~spaceplane.errors.CampaignFileError`).
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import importlib.metadata
import json
import os
import platform
import sys
import time
from pathlib import Path

__all__ = [
    "FORMAT",
    "SUMMARY_UNITS",
    "SUMMARY_DESCRIPTIONS",
    "SIXDOF_SUMMARY_UNITS",
    "SIXDOF_SUMMARY_DESCRIPTIONS",
    "summary_columns",
    "provenance",
    "being_written",
    "CampaignLock",
    "Dataset",
    "read_summary",
    "read_histories",
]

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: the pid decides whether a lock is stale
    fcntl = None  # type: ignore[assignment]

import numba
import numpy as np

from spaceplane import __version__
from spaceplane.errors import CampaignFileError, SpaceplaneError, one_line
from spaceplane.io.atomic import pid_alive, write_text_atomic
from spaceplane.kernels.closedloop import LOST_CAUSES
from spaceplane.simulation.ascent import HISTORY_UNITS
from spaceplane.simulation.sixdof_ascent import HISTORY_UNITS as SIXDOF_HISTORY_UNITS


def _arrow():
    """pyarrow and its compute, dataset and parquet modules, imported when a folder is written or
    read (not with this module: the in-memory campaigns of the report need none of them, and
    importing them costs about half a second). pyarrow is the optional ``spaceplane[montecarlo]``
    dependency; :func:`spaceplane.simulation.montecarlo.check_resources` refuses ``--out`` without it."""
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.dataset as ds
    import pyarrow.parquet as pq

    return pa, pc, ds, pq


FORMAT = "spaceplane-montecarlo/1"
#: columns of the per-run summary -> unit
SUMMARY_UNITS = {
    "run": "1",
    "seed": "1",
    "final_time_s": "s",
    "final_mach": "1",
    "max_abs_elevator_deg": "deg",
    "max_abs_q_deviation_percent": "% of Q0",
    "max_abs_alpha_turb_deg": "deg",
    "max_abs_d_alpha_deg": "deg",
    "completed": "bool",
    "stable": "bool",
}
SUMMARY_DESCRIPTIONS = {
    "run": "run index in the campaign",
    "seed": "the run's seed: numpy.random.default_rng(seed) draws its gusts (spaceplane simulate --seed)",
    "final_time_s": "time at which the final Mach number is reached (or the run stopped)",
    "final_mach": "Mach number at the end of the run",
    "max_abs_elevator_deg": "largest elevator perturbation |d_delta_e| (eq 22)",
    "max_abs_q_deviation_percent": "largest dynamic-pressure deviation |Q - Q0| / Q0",
    "max_abs_alpha_turb_deg": "largest disturbing angle of attack |alpha_turb| (eq 34)",
    "max_abs_d_alpha_deg": "largest angle-of-attack perturbation |d_alpha|",
    "completed": "reached the final Mach number with bounded perturbations",
    "stable": "completed, and the run's (dispersed) closed loop is stable at every design point",
}
#: columns of the per-run summary of a 6-DOF campaign (``dof = 6``) -> unit
SIXDOF_SUMMARY_UNITS = {  # in the order of the kernel's summary (spaceplane.kernels.closedloop.SUM_NAMES)
    "run": "1",
    "seed": "1",
    "final_time_s": "s",
    "final_mach": "1",
    "completed": "bool",
    "max_abs_elevator_deg": "deg",
    "max_abs_aileron_deg": "deg",
    "max_abs_rudder_deg": "deg",
    "max_abs_beta_deg": "deg",
    "max_abs_phi_deg": "deg",
    "max_abs_q_deviation_percent": "% of Q0",
    "saturated_elevator": "1",
    "saturated_aileron": "1",
    "saturated_rudder": "1",
    "lost_cause": "1",
    "stable": "bool",
}
SIXDOF_SUMMARY_DESCRIPTIONS = {
    **{
        k: SUMMARY_DESCRIPTIONS[k] for k in ("run", "seed", "final_time_s", "final_mach", "max_abs_q_deviation_percent")
    },
    "seed": "the run's seed: numpy.random.default_rng(seed) draws its gusts (spaceplane simulate --dof 6 --seed)",
    "max_abs_elevator_deg": "largest elevator deflection about its trim |delta_e - delta_e,trim|",
    "max_abs_aileron_deg": "largest aileron deflection |delta_a|",
    "max_abs_rudder_deg": "largest rudder deflection |delta_r|",
    "max_abs_beta_deg": "largest sideslip angle |beta|",
    "max_abs_phi_deg": "largest bank angle |Phi|",
    "saturated_elevator": "fraction of the time the elevator is at its position or rate limit",
    "saturated_aileron": "fraction of the time the aileron is at its position or rate limit",
    "saturated_rudder": "fraction of the time the rudder is at its position or rate limit",
    "completed": "reached the final Mach number with bounded angles and rates",
    "lost_cause": "why the run stopped short of the final Mach number (then lost at final_mach): "
    + ", ".join(f"{k} {name or 'not lost'}" for k, name in enumerate(LOST_CAUSES))
    + " (spaceplane.kernels.closedloop.LOST_CAUSES)",
    "stable": "completed (the 6-DOF run's stability verdict, as spaceplane simulate --dof 6)",
}


def summary_columns(dof: int) -> tuple[dict, dict]:
    """(units, descriptions) of the per-run summary of a campaign of ``dof`` degrees of freedom.

    Parameters
    ----------
    dof : {3, 6}

    Examples
    --------
    >>> units, descriptions = summary_columns(3)
    >>> list(units)[:4]
    ['run', 'seed', 'final_time_s', 'final_mach']
    >>> set(units) == set(descriptions)
    True
    """
    return (
        (SIXDOF_SUMMARY_UNITS, SIXDOF_SUMMARY_DESCRIPTIONS) if int(dof) == 6 else (SUMMARY_UNITS, SUMMARY_DESCRIPTIONS)
    )


def provenance(campaign, seed: int, runs: int, spec, histories: bool) -> dict:
    """The manifest of a campaign: what it flies, how its seeds derive, the versions (plain JSON data).

    Parameters
    ----------
    campaign : Campaign
    seed, runs : int
        The campaign seed and run count.
    spec : RunSpec
        The vehicle and the simulation options (dof, turbulence, severity, gains, earth, steps).
    histories : bool
        Whether time histories are written.

    Examples
    --------
    >>> from spaceplane.simulation.campaign import load_campaign
    >>> from spaceplane.simulation.montecarlo import run_spec
    >>> from spaceplane.vehicles import load_vehicle
    >>> campaign = load_campaign("dispersed")
    >>> prov = provenance(campaign, 0, 2, run_spec(campaign, load_vehicle()), False)
    >>> prov["campaign_name"], prov["campaign_seed"], prov["dof"]
    ('dispersed', 0, 3)
    """
    versions = {"numpy": np.__version__, "numba": numba.__version__, "python": platform.python_version()}
    with contextlib.suppress(importlib.metadata.PackageNotFoundError):  # the optional extra not installed
        versions["pyarrow"] = importlib.metadata.version("pyarrow")
    return {
        "format": FORMAT,
        "package": "spaceplane",
        "version": __version__,
        "campaign_name": campaign.name,
        "campaign_file": campaign.file,
        "campaign_sha256": campaign.sha256,
        "campaign_text": campaign.text,
        "campaign_spec": campaign.spec(),
        "campaign_seed": int(seed),
        "runs": int(runs),
        "histories": bool(histories),
        "run_seed": "seed of run i = SeedSequence(campaign_seed, spawn_key=(i,)).generate_state(1, uint64)[0] >> 1; "
        "its gusts from numpy.random.default_rng(seed), dispersion NAME from "
        "default_rng(SeedSequence(seed, spawn_key=(crc32(NAME),)))",
        "vehicle_file": spec.vehicle_file,
        "vehicle_sha256": spec.vehicle_sha256,
        "turbulence": spec.turbulence,
        "severity": spec.severity,
        "feedforward": spec.feedforward,
        "dt_s": spec.dt_s,
        "record_dt_s": spec.record_dt_s,
        "dof": int(spec.dof),
        "gains": spec.gains,
        "earth": spec.earth,
        "point_mass": spec.point_mass,
        "versions": versions,
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
    }


def _identity(prov: dict) -> dict:
    """What must match for a resume: everything but the run count and the dates."""
    keep = (
        "format",
        "campaign_sha256",
        "campaign_spec",
        "campaign_seed",
        "histories",
        "vehicle_sha256",
        "turbulence",
        "severity",
        "feedforward",
        "dt_s",
        "record_dt_s",
        "dof",
        "gains",
        "earth",
        "point_mass",
    )
    # a manifest written before 6-DOF campaigns: the §6 simulation, no gains or earth; before the
    # point mass was named: the point mass of eqs (38)-(39) as printed
    missing = {"dof": 3, "point_mass": "perturbed" if int(prov.get("dof", 3)) == 3 else None}
    return {k: prov.get(k, missing.get(k)) for k in keep}


def _arrow_table(columns: dict, units: dict, descriptions: dict, prov: dict):
    pa = _arrow()[0]
    fields, arrays = [], []
    for name, values in columns.items():
        arr = pa.array(np.asarray(values))
        unit = units.get(name, "1" if name.startswith("factor_") else "")
        desc = descriptions.get(
            name, f"dispersion factor of {name[7:]} (nominal 1)" if name.startswith("factor_") else ""
        )
        fields.append(pa.field(name, arr.type, metadata={"unit": unit, "description": desc}))
        arrays.append(arr)
    schema = pa.schema(fields, metadata={"spaceplane": json.dumps(prov)})
    return pa.Table.from_arrays(arrays, schema=schema)


def _write_parquet_atomic(table, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        _arrow()[3].write_table(table, tmp, compression="zstd")
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def being_written(out, pid) -> str:
    """The one-line refusal of a folder another live process is writing.

    Parameters
    ----------
    out : Path
        The campaign folder.
    pid : int
        The writer's pid (0: unknown).

    Examples
    --------
    >>> being_written("/tmp/campaign", 123)
    '/tmp/campaign: is being written by another process (pid 123); wait for it to end, or use another --out folder'
    """
    who = f"another process (pid {pid})" if pid else "another process"
    return f"{out}: is being written by {who}; wait for it to end, or use another --out folder"


class CampaignLock:
    """The lock of a campaign folder: a file holding its writer's pid, never without it.

    Taken in one step: the pid is written to a private temporary file, which is then hard-linked
    to the lock's name (``os.link`` fails if the name exists), so that no reader ever sees a lock
    without its pid. Where the operating system has ``fcntl``, the writer also holds an exclusive
    ``flock`` on it while it runs. A lock is stale when nobody holds its flock and its pid no
    longer runs (a writer killed, even by SIGKILL: the kernel drops its flock); it is taken over
    under its own flock by an atomic ``os.replace``, so that two processes finding the same stale
    lock cannot both win. Without ``fcntl`` the pid alone decides.

    Parameters
    ----------
    path : Path
        The lock file (``OUT/.lock``).

    Examples
    --------
    >>> import os, pathlib, tempfile
    >>> lock = CampaignLock(pathlib.Path(tempfile.mkdtemp()) / ".lock")
    >>> lock.acquire()
    >>> lock.holder() == os.getpid()                            # the lock names its writer
    True
    >>> lock.release()
    >>> lock.holder() is None
    True
    """

    def __init__(self, path):
        self.path = Path(path)
        self._fd = None

    def _read_pid(self, fd=None) -> int:
        try:
            if fd is None:
                text = self.path.read_text(encoding="ascii")
            else:
                text = os.pread(fd, 32, 0).decode("ascii")
            return int(text.strip() or 0)
        except (OSError, ValueError, UnicodeDecodeError):
            return 0

    def holder(self):
        """The pid of the live process holding the lock (0 if it cannot be read), or None if free."""
        if not self.path.exists():
            return None
        if fcntl is not None:
            try:
                fd = os.open(self.path, os.O_RDONLY)
            except FileNotFoundError:
                return None
            try:
                try:
                    fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
                except BlockingIOError:
                    return self._read_pid(fd)
                pid = self._read_pid(fd)
            finally:
                os.close(fd)
        else:
            pid = self._read_pid()
        return pid if self._alive(pid) else None

    @staticmethod
    def _alive(pid) -> bool:
        return bool(pid) and pid != os.getpid() and pid_alive(pid)

    def acquire(self):
        """Take the lock.

        Returns
        -------
        int or None
            The pid of a process that ended holding it (its lock was taken over), else None.

        Raises
        ------
        CampaignFileError
            Another live process holds it (:func:`being_written`).
        """
        me = os.getpid()
        tmp = self.path.with_name(f"{self.path.name}.{me}.{os.urandom(4).hex()}.tmp")
        fd = os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_RDWR, 0o644)
        try:
            os.write(fd, str(me).encode("ascii"))
            os.fsync(fd)
            if fcntl is not None:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # a private file: never blocks
            deadline, pause = time.monotonic() + 10.0, 1e-4
            while True:
                try:
                    os.link(tmp, self.path)
                    self._fd, fd = fd, None
                    return None
                except FileExistsError:
                    pass
                except OSError:  # a file system without hard links: exclusive creation, pid then written
                    return self._acquire_exclusive(fd)
                stale = self._stale(tmp)
                if stale is not None:
                    self._fd, fd = fd, None
                    return stale
                # a racer is between taking a stale lock's flock and replacing it: give it the CPU
                if time.monotonic() > deadline:
                    raise CampaignFileError(f"{self.path}: cannot take the lock (it kept changing for 10 s)")
                time.sleep(pause)
                pause = min(2 * pause, 0.05)
        finally:
            if fd is not None:
                os.close(fd)
            with contextlib.suppress(OSError):
                os.unlink(tmp)

    def _stale(self, tmp):
        """Take over the lock at ``self.path`` if its writer ended: its pid, or None to try again."""
        if fcntl is None:
            pid = self._read_pid()
            if self._alive(pid):
                raise CampaignFileError(being_written(self.path.parent, pid))
            os.replace(tmp, self.path)
            return pid
        try:
            old = os.open(self.path, os.O_RDONLY)
        except FileNotFoundError:
            return None  # released meanwhile: link again
        try:
            try:
                fcntl.flock(old, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                pid = self._read_pid(old)
                if not self._alive(pid):
                    return None  # a racer is taking this stale lock over under its flock: look again
                raise CampaignFileError(being_written(self.path.parent, pid)) from None
            try:
                same = os.fstat(old).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if not same:
                return None  # replaced or released meanwhile: look again
            pid = self._read_pid(old)
            if self._alive(pid):  # written by a process that holds no flock, still running
                raise CampaignFileError(being_written(self.path.parent, pid))
            os.replace(tmp, self.path)  # under the old lock's flock: one taker only
            return pid
        finally:
            os.close(old)

    def _acquire_exclusive(self, fd):
        os.close(fd)
        try:
            new = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            raise CampaignFileError(being_written(self.path.parent, self._read_pid())) from None
        os.write(new, str(os.getpid()).encode("ascii"))
        self._fd = new
        return None

    def release(self) -> None:
        """Remove the lock if this process holds it (its pid is in it), and drop the flock."""
        if self._fd is None:
            return
        with contextlib.suppress(OSError):
            if os.fstat(self._fd).st_ino == os.stat(self.path).st_ino and self._read_pid() == os.getpid():
                os.unlink(self.path)
        os.close(self._fd)
        self._fd = None


class Dataset:
    """The output folder: manifest, summary parts, history parts (single writer: the client).

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("pyarrow")      # the pyarrow extra
    >>> import numpy as np, pathlib, tempfile
    >>> from spaceplane.simulation.campaign import load_campaign
    >>> from spaceplane.simulation.campaign_batch import setup_for, simulate_runs
    >>> from spaceplane.simulation.dispersions import draw_factors
    >>> from spaceplane.simulation.montecarlo import run_spec
    >>> from spaceplane.simulation.seeds import run_seed
    >>> from spaceplane.vehicles import load_vehicle
    >>> campaign = load_campaign("dispersed")
    >>> spec = run_spec(campaign, load_vehicle())
    >>> seeds = run_seed(0, [0, 1])
    >>> summary, _ = simulate_runs(setup_for(spec), np.array([0, 1]), seeds, draw_factors(campaign.dispersions, seeds))
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "campaign"
    >>> ds = Dataset(out, provenance(campaign, 0, 2, spec, False), resume=False)
    >>> ds.write(summary, None)
    >>> ds.done().tolist()
    [0, 1]
    >>> ds.close()
    >>> read_summary(out).column("final_mach").to_pylist()      # read back (read_summary)
    [12.0, 12.0]
    """

    def __init__(self, out, prov: dict, *, resume: bool):
        self.out = Path(out)
        self.prov = prov
        dof = int(prov.get("dof", 3))
        self.units, self.descriptions = summary_columns(dof)
        self.history_units = SIXDOF_HISTORY_UNITS if dof == 6 else HISTORY_UNITS
        manifest = self.out / "manifest.json"
        self.summary_dir = self.out / "summary"
        self.hist_dir = self.out / "histories"
        holder = CampaignLock(self.out / ".lock").holder()
        if holder is not None:  # before "already holds a campaign": that campaign is not finished
            raise CampaignFileError(being_written(self.out, holder))
        if manifest.exists():
            if not resume:
                raise CampaignFileError(
                    f"{self.out}: already holds a campaign; use --resume to continue it or another --out folder"
                )
            try:
                old = json.loads(manifest.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise CampaignFileError(f"{manifest}: unreadable manifest: {exc}") from None
            if _identity(old) != _identity(prov):
                diff = sorted(k for k, v in _identity(prov).items() if _identity(old).get(k) != v)
                raise CampaignFileError(
                    f"{self.out}: holds a different campaign (differs in {', '.join(diff)}); "
                    "resume with the same campaign file, seed and options"
                )
            prov["runs"] = max(int(old.get("runs", 0)), prov["runs"])
            if "created" in old:  # the campaign's creation time survives a resume
                prov["created"] = old["created"]
        elif self.summary_dir.exists() and any(self.summary_dir.glob("part-*.parquet")):
            raise CampaignFileError(f"{self.out}: has result parts but no manifest.json; use another --out folder")
        # Every check before the first write: a damaged part is found here, not half-way.
        self.damaged = self._damaged_parts()
        self.out.mkdir(parents=True, exist_ok=True)
        self._lock()
        for part, _ in self.damaged:  # its runs are flown again (each run's seed reproduces it exactly)
            part.unlink(missing_ok=True)
            (self.hist_dir / part.name).unlink(missing_ok=True)
        write_text_atomic(manifest, json.dumps(prov, indent=2) + "\n")
        self._clean()

    def _damaged_parts(self) -> list[tuple[Path, str]]:
        """Summary parts that cannot be read back whole (truncated, not Parquet, wrong columns), with why."""
        damaged = []
        for part in self.parts():
            try:
                _arrow()[3].read_table(part, columns=list(self.units))
            except Exception as exc:  # noqa: BLE001 - pyarrow raises ArrowInvalid, OSError, KeyError, ...
                text = str(exc).strip()
                damaged.append((part, one_line(text.splitlines()[0]) if text else type(exc).__name__))
        return damaged

    def _lock(self) -> None:
        """One writer per folder: take ``.lock`` (:class:`CampaignLock`), or say who holds it."""
        self._lock_handle: CampaignLock | None = CampaignLock(self.out / ".lock")
        stale = self._lock_handle.acquire()
        if stale:
            print(
                f"warning: {self.out}: took over the lock of pid {stale}, which no longer runs (a campaign "
                "that was killed); resuming from its parts",
                file=sys.stderr,
            )

    def close(self) -> None:
        """Release the folder's lock (if this process holds it)."""
        handle = getattr(self, "_lock_handle", None)
        if handle is not None:
            handle.release()
            self._lock_handle = None

    def _clean(self) -> None:
        """Remove temporaries of a killed writer and history parts whose summary part is missing."""
        for d in (self.summary_dir, self.hist_dir):
            if d.exists():
                for tmp in d.glob(".part-*.tmp"):
                    tmp.unlink(missing_ok=True)
        if self.hist_dir.exists():
            for part in self.hist_dir.glob("part-*.parquet"):
                if not (self.summary_dir / part.name).exists():
                    part.unlink()

    def done(self) -> np.ndarray:
        """Run indices already on disk (checked unique)."""
        pq = _arrow()[3]
        runs = [pq.read_table(p, columns=["run"]).column("run").to_numpy() for p in self.parts()]
        done = np.concatenate(runs) if runs else np.zeros(0, dtype=np.int64)
        if np.unique(done).size != done.size:
            raise CampaignFileError(f"{self.summary_dir}: a run appears in two part files")
        return done

    def parts(self) -> list[Path]:
        """The summary part files, sorted."""
        return sorted(self.summary_dir.glob("part-*.parquet")) if self.summary_dir.exists() else []

    def write(self, summary: dict, hist: dict | None) -> None:
        """Write one batch: its history part (if any), then its summary part, each atomically.

        Parameters
        ----------
        summary : dict
            Column -> (R,) array of the batch's runs.
        hist : dict or None
            Column -> array of the time histories (long format).
        """
        runs = summary["run"]
        name = f"part-{int(runs[0]):09d}-{runs.size:06d}.parquet"
        prov = dict(self.prov, part_first_run=int(runs[0]), part_runs=int(runs.size))
        if hist is not None:  # histories first: a summary part is the proof that its runs are complete
            hist_units = dict(self.history_units, run="1")
            _write_parquet_atomic(
                _arrow_table(hist, hist_units, {"run": "run index in the campaign"}, prov), self.hist_dir / name
            )
        _write_parquet_atomic(_arrow_table(summary, self.units, self.descriptions, prov), self.summary_dir / name)


def read_summary(out):
    """The per-run summary of a campaign folder as a ``pyarrow.Table`` sorted by run.

    Parameters
    ----------
    out : path
        The campaign folder (or its ``summary`` subfolder).

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("pyarrow")      # the pyarrow extra
    >>> import pathlib, tempfile
    >>> import pyarrow as pa, pyarrow.parquet as pq
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> (out / "summary").mkdir()
    >>> pq.write_table(pa.table({"run": [3, 1], "final_mach": [12.0, 11.5]}), out / "summary" / "part-000001.parquet")
    >>> pq.write_table(pa.table({"run": [0, 2], "final_mach": [12.0, 9.0]}), out / "summary" / "part-000002.parquet")
    >>> t = read_summary(out)                                    # the parts in the order they were written, sorted by run
    >>> t.column("run").to_pylist(), t.column("final_mach").to_pylist()
    ([0, 1, 2, 3], [12.0, 11.5, 9.0, 12.0])
    >>> from spaceplane.errors import SpaceplaneError
    >>> try:
    ...     read_summary(out / "summary" / "elsewhere")
    ... except SpaceplaneError as exc:
    ...     str(exc).endswith("no campaign results (summary/part-*.parquet)")
    True
    """
    out = Path(out)
    folder = out / "summary" if (out / "summary").is_dir() else out
    parts = sorted(folder.glob("part-*.parquet"))
    if not parts:
        raise SpaceplaneError(f"{out}: no campaign results (summary/part-*.parquet)")
    pa, _, _, pq = _arrow()
    tables = [pq.read_table(p) for p in parts]
    table = pa.concat_tables(tables, promote_options="default")
    table = table.replace_schema_metadata(tables[0].schema.metadata)
    return table.sort_by("run")


def read_histories(out, runs=None):
    """Time histories of a campaign folder (``pyarrow.Table``, long format), sorted by run and time.

    Parameters
    ----------
    out : path
        The campaign folder (flown with ``histories=True``).
    runs : int or sequence of int, optional
        Only these runs.

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("pyarrow")      # the pyarrow extra
    >>> import pathlib, tempfile
    >>> import pyarrow as pa, pyarrow.parquet as pq
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> (out / "histories").mkdir()
    >>> rows = {"run": [1, 0, 1, 0], "time_s": [0.04, 0.04, 0.0, 0.0], "mach": [1.34, 1.35, 1.33, 1.33]}
    >>> pq.write_table(pa.table(rows), out / "histories" / "part-000001.parquet")
    >>> t = read_histories(out)                                  # by run, then by time
    >>> t.column("run").to_pylist(), t.column("time_s").to_pylist()
    ([0, 0, 1, 1], [0.0, 0.04, 0.0, 0.04])
    >>> read_histories(out, runs=1).column("mach").to_pylist()   # one run only
    [1.33, 1.34]
    """
    folder = Path(out) / "histories"
    if not folder.is_dir():
        raise SpaceplaneError(f"{out}: no time histories (the campaign ran without histories)")
    _, pc, ds, _ = _arrow()
    data = ds.dataset(folder, format="parquet")
    flt = None if runs is None else pc.field("run").isin(list(np.atleast_1d(runs).tolist()))
    return data.to_table(filter=flt).sort_by([("run", "ascending"), ("time_s", "ascending")])
