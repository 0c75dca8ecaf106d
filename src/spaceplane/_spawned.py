"""What a spawned worker process runs first (standard library only).

A "spawn" child unpickles its initialiser before anything else: kept in this module, the
initialiser runs before the child imports the library, so that a Ctrl-C sent to the process group
while the child is still starting finds SIGINT already ignored (a KeyboardInterrupt in the child's
imports printed a traceback beside the build's "aborted").
"""

from __future__ import annotations

import os
import signal
import threading
import time


def exit_with_parent(parent: int) -> None:
    """Worker initialiser: ignore SIGINT and end this process as soon as ``parent`` is gone.

    A build killed by SIGKILL cannot shut its pool down; without this its workers (and through
    them multiprocessing's resource tracker, whose pipe they hold) lived on for minutes. Ctrl-C,
    which the terminal sends to the whole process group, is left to the parent (it shuts the pool
    down and says ``aborted``) instead of printing a traceback from every worker.

    Parameters
    ----------
    parent : int
        Process id of the process that started the pool.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(0)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()
