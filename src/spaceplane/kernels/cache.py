"""Whether the compiled kernels are in numba's on-disk cache, so that a first run can say it compiles.

numba compiles a kernel on its first call and keeps the machine code on disk (``cache=True``; in
the package's ``__pycache__`` folders, or in ``NUMBA_CACHE_DIR``); later processes load it. A
kernel is taken to be cached when its index file exists and is newer than its source file and every
other kernel module (whose kernels it may inline) (numba
stamps an index with the source's modification time and size, and recompiles when they change).
Nothing is read from the cache files here: the check looks at their names and times only.
"""

from __future__ import annotations

import importlib
import inspect
import os

from spaceplane.kernels import cachedir

__all__ = ["REPORT_KERNELS", "uncached"]

#: The kernels a full report calls from Python (module, function), each compiled into a cache entry of
#: its own: the ascent, the §6 batch, the 6-DOF closed loop and the Q loop's Jacobian. (Kernels that
#: only these call are compiled into them; the rigid body's right-hand side and the gust filters are
#: called by other commands, not by the report, so after a full report they are still uncached.)
REPORT_KERNELS = (
    ("spaceplane.kernels.ascent", "fly"),
    ("spaceplane.simulation._kernel", "simulate_batch"),
    ("spaceplane.kernels.closedloop", "simulate_serial"),
    ("spaceplane.kernels.qloop", "q_loop_jacobian"),
)


def _index_path(dispatcher) -> str | None:
    cache = getattr(dispatcher, "_cache", None)
    index = getattr(getattr(cache, "_cache_file", None), "_index_path", None)
    return index if isinstance(index, str) else None


def uncached(kernels=REPORT_KERNELS) -> list[str]:
    """The kernels of ``kernels`` that the next call would compile (``module.function`` names).

    Parameters
    ----------
    kernels : sequence of (str, str)
        (module, function) pairs of numba dispatchers compiled with ``cache=True``.

    Returns
    -------
    list of str
        Those without a fresh on-disk cache index; a kernel whose cache cannot be located counts
        as uncached.

    Examples
    --------
    >>> uncached([])                                            # nothing asked, nothing to compile
    []
    >>> set(uncached()) <= {f"{module}.{name}" for module, name in REPORT_KERNELS}
    True
    """
    missing = []
    for module, name in kernels:
        disp = getattr(importlib.import_module(module), name)
        index = _index_path(disp)
        fresh = False
        try:
            source = inspect.getsourcefile(disp.py_func)
            if index is not None and source is not None:
                # a kernel inlines the kernels it calls: its index must be newer than every kernel
                # module (spaceplane.kernels.cachedir stamps it with all of them)
                top = cachedir._package_dir(source)
                sources = [source, *(cachedir.kernel_sources(top) if top is not None else ())]
                fresh = os.stat(index).st_mtime >= max(os.stat(f).st_mtime for f in sources)
        except (OSError, TypeError):
            fresh = False
        if not fresh:
            missing.append(f"{module}.{name}")
    return missing
