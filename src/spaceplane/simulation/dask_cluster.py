"""The Dask side of a Monte Carlo campaign: the client, and the batches submitted to it.

A campaign runs on a given client, on an existing scheduler (``tcp://HOST:PORT``), or on a local
cluster of worker processes listening on 127.0.0.1 only (no dashboard). Each task is one batch
(:func:`spaceplane.simulation.campaign_batch.batch_task`) described by plain data; the client alone
writes the results, in the order the batches finish (a run's result does not depend on it).

``distributed`` is imported where a cluster is used, not at the top: its import takes seconds, which
every in-process campaign and the report would pay.
"""

from __future__ import annotations

import contextlib
import logging
import os
import time

from spaceplane.errors import SpaceplaneError, one_line
from spaceplane.simulation.campaign_batch import batch_task

__all__ = ["SCHEDULER_TIMEOUT", "SCHEDULER_SCHEMES", "check_scheduler_address", "dask_client", "run_on_dask"]

SCHEDULER_TIMEOUT = "10s"  # connecting to an existing Dask scheduler
#: Schemes of a Dask scheduler address that spaceplane can connect with (TLS needs a security
#: configuration and UCX a UCX build, neither of which is passed through).
SCHEDULER_SCHEMES = ("tcp",)


def check_scheduler_address(address: str) -> None:
    """Refuse a scheduler address spaceplane cannot connect with, before anything is created.

    Parameters
    ----------
    address : str
        ``tcp://host:port`` or ``host:port``.

    Examples
    --------
    >>> check_scheduler_address("tcp://127.0.0.1:8786"), check_scheduler_address("localhost:8786")   # both accepted
    (None, None)
    >>> check_scheduler_address("ws://host:8786")
    Traceback (most recent call last):
    ...
    spaceplane.errors.SpaceplaneError: scheduler ws://host:8786: the ws:// protocol is not supported (TLS and UCX need settings spaceplane does not pass); use tcp://HOST:PORT
    """
    scheme, sep, rest = str(address).partition("://")
    if not sep:
        scheme, rest = "tcp", str(address)
    if scheme not in SCHEDULER_SCHEMES:
        raise SpaceplaneError(
            f"scheduler {address}: the {scheme}:// protocol is not supported (TLS and UCX need "
            f"settings spaceplane does not pass); use tcp://HOST:PORT"
        )
    host, _, port = rest.rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise SpaceplaneError(f"scheduler {address}: expected tcp://HOST:PORT")


@contextlib.contextmanager
def dask_client(workers, scheduler, client):
    """A Dask client: the given one, one to ``scheduler``, or a new local cluster on loopback.

    Parameters
    ----------
    workers : int or None
        Worker processes of a new local cluster.
    scheduler : str or None
        Address of an existing scheduler.
    client : distributed.Client or None
        An existing client, used as is.

    Yields
    ------
    (client, threads)
        The client and the numba threads per worker (None: the workers' own setting).

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("distributed")  # the montecarlo extra
    >>> given = object()                                        # any client: used as is, no cluster started
    >>> with dask_client(2, None, given) as (client, threads):
    ...     client is given, threads
    (True, None)
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - optional dependency
        raise SpaceplaneError("Dask campaigns need dask[distributed]: pip install 'spaceplane[montecarlo]'") from None
    if client is not None:
        yield client, None
        return
    if scheduler is not None:
        try:
            cl = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            raise SpaceplaneError(f"cannot reach the Dask scheduler at {scheduler}: {one_line(exc)}") from None
        with cl:
            yield cl, None
        return
    threads = max(1, (os.cpu_count() or 1) // workers)
    with contextlib.ExitStack() as stack:
        before = {p.pid for p in _children()}  # the caller's own processes: never touched
        started = []  # the cluster's processes, seen at its start (a worker outlives its nanny)
        stack.callback(_reap_children, started, before)  # last out: after the client and the cluster are closed
        stack.enter_context(_quiet_asyncio_on_error())
        with _workers_stderr_apart():
            # Processes on loopback only: scheduler, nannies and workers listen on 127.0.0.1, no dashboard.
            cluster = stack.enter_context(
                LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    scheduler_port=0,
                    silence_logs=logging.ERROR,
                    worker_dashboard_address=None,
                )
            )
            cl = stack.enter_context(Client(cluster))
        started.extend(p for p in _children() if p.pid not in before)
        stack.enter_context(_quiet_asyncio_on_error())  # again, first out: before the cluster closes
        yield cl, threads


@contextlib.contextmanager
def _quiet_asyncio_on_error():
    """After an interrupt or an error, the event loop's tasks of workers that were starting end in
    "Task exception was never retrieved ... Nanny failed to start" tracebacks, printed when they
    are collected, and the scheduler logs its broken connections to the workers: the ``asyncio``
    and ``distributed`` loggers are then left at CRITICAL (the error itself is reported)."""
    try:
        yield
    except BaseException:
        for name in ("asyncio", "distributed"):
            logging.getLogger(name).setLevel(logging.CRITICAL)
        raise


def _children() -> list:
    """This process's descendants, less multiprocessing's resource tracker (it ends with this process)."""
    import psutil  # a dependency of distributed

    out = []
    for p in psutil.Process().children(recursive=True):
        with contextlib.suppress(psutil.Error):
            if "resource_tracker" not in " ".join(p.cmdline()):
                out.append(p)
    return out


def _reap_children(started, before, timeout: float = 5.0) -> None:
    """Wait for the local cluster's processes to end, and kill what is left after ``timeout`` s.

    Closing the cluster asks its nannies to stop; after an interrupt they were still running for
    seconds after the command had returned. ``started``: those seen at the cluster's start, with
    the descendants running now that were not there before it (``before``: pids left alone).
    """
    import psutil

    procs = {p.pid: p for p in [*started, *_children()] if p.pid not in before}.values()
    _, alive = psutil.wait_procs(list(procs), timeout=timeout)
    for p in alive:
        with contextlib.suppress(psutil.Error):
            p.kill()
    psutil.wait_procs(alive, timeout=timeout)


@contextlib.contextmanager
def _workers_stderr_apart():
    """Start the local cluster's processes with their standard error in a file of their own.

    A terminal's Ctrl-C reaches the whole process group: the workers, at any moment of their start
    (importing, unpickling, running their event loop), printed their own ``KeyboardInterrupt`` and
    ``CancelledError`` tracebacks beside this process's one ``aborted`` line. The processes started
    here inherit standard error as it is now, so for the start it is an unnamed temporary file
    (nothing is left on disk, even after SIGKILL); this process's own is restored before anything
    else is printed. Failures of a batch still reach the user, through the client.
    """
    import sys
    import tempfile

    with tempfile.TemporaryFile() as log:
        sys.stderr.flush()
        saved = os.dup(2)
        os.dup2(log.fileno(), 2)
        try:
            yield
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)


def run_on_dask(client, spec, todo, seeds, factors, batches, histories, threads, finish, n_done) -> tuple[int, float]:
    """Submit the batches, hand each finished one to ``finish``; return (runs done, busy seconds).

    Parameters
    ----------
    client : distributed.Client
    spec : RunSpec
    todo, seeds : array of int
        The runs to fly and their seeds.
    factors : dict
        Dispersion name -> factors of the runs ``todo``.
    batches : list of slice
        Into ``todo``.
    histories : bool
    threads : int or None
        Numba threads per worker.
    finish : callable
        ``finish(summary, histories, n_done)`` after each batch.
    n_done : int
        Runs already done.

    Examples
    --------
    >>> import pytest; _ = pytest.importorskip("distributed")  # the montecarlo extra
    >>> import numpy as np
    >>> from distributed import Client
    >>> from spaceplane.simulation.campaign import load_campaign
    >>> from spaceplane.simulation.campaign_batch import setup_for, simulate_runs
    >>> from spaceplane.simulation.dispersions import draw_factors
    >>> from spaceplane.simulation.montecarlo import run_spec
    >>> from spaceplane.simulation.seeds import run_seed
    >>> from spaceplane.vehicles import load_vehicle
    >>> campaign = load_campaign("dispersed")
    >>> spec = run_spec(campaign, load_vehicle())
    >>> todo = np.array([0, 1]); seeds = run_seed(0, todo); factors = draw_factors(campaign.dispersions, seeds)
    >>> done = {}
    >>> def finish(summary, histories, n_done):
    ...     done.update(zip(summary["run"].tolist(), summary["final_time_s"].tolist()))
    >>> with Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as client:
    ...     n, busy = run_on_dask(client, spec, todo, seeds, factors, [slice(0, 1), slice(1, 2)], False, None, finish, 0)
    >>> here, _ = simulate_runs(setup_for(spec), todo, seeds, factors)   # the same runs in this process
    >>> n, [done[i] for i in (0, 1)] == here["final_time_s"].tolist(), busy > 0
    (2, True, True)
    """
    from distributed import as_completed

    token = f"{spec.vehicle_sha256[:8]}-{os.getpid()}-{time.monotonic_ns()}"
    futures = []
    for sl in batches:
        fut = client.submit(
            batch_task,
            spec,
            todo[sl],
            seeds[sl],
            {k: v[sl] for k, v in factors.items()},
            histories,
            threads,
            key=f"spaceplane-montecarlo-{token}-{int(todo[sl.start])}",
            pure=False,
            retries=2,
        )
        futures.append(fut)
    busy = 0.0
    for fut in as_completed(futures):
        s, h, dt = fut.result()
        busy += dt
        n_done += s["run"].size
        finish(s, h, n_done)
        fut.release()
    return n_done, busy
