"""Where numba keeps the compiled kernels, decided once before the first kernel is decorated.

Every kernel of the package is compiled with ``cache=True`` through :func:`njit` of this module.
numba writes its cache beside the source (``__pycache__``) when it can; an install the user cannot
write to (a system site-packages, a container image, a shared virtual environment) with no
writable home makes numba fail at the decoration (``cannot cache function ...: no locator
available``). The folder is chosen in this order:

1. ``NUMBA_CACHE_DIR``, when set and writable (numba's own setting, honoured as is);
2. the package's own ``__pycache__`` folders, when writable (numba's default);
3. ``$XDG_CACHE_HOME/spaceplane/numba``, else ``~/.cache/spaceplane/numba``
   (``%LOCALAPPDATA%\\spaceplane\\numba`` on Windows), the first that can be written to;
4. none: the kernels are compiled without a cache, and one line on standard error says that the
   compilation repeats in every run.

For 3, ``NUMBA_CACHE_DIR`` is put in ``os.environ`` (read again by numba's compiler, and inherited
by worker processes) and in ``numba.config``.

**Stale kernels.** numba stamps a cached kernel with its own source file only, but a kernel
inlines the kernels it calls from other modules (the 6-DOF closed loop compiles the rigid body's
right-hand side into itself): after an edit, a ``git pull`` or a partial upgrade that changes
``rigidbody.py`` alone, numba would load the closed loop compiled with the old rigid body. Every
kernel decorated here is therefore stamped with the content hashes of all the package's kernel
modules (the files that decorate through this module, :func:`kernel_sources`): a change to any of
them recompiles every kernel once.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from pathlib import Path

__all__ = [
    "NO_CACHE_MESSAGE",
    "writable",
    "user_cache_candidates",
    "choose",
    "choice",
    "kernel_sources",
    "kernel_stamp",
    "njit",
]

#: The decision, once per process: ``(kind, folder)`` with kind one of "numba_cache_dir",
#: "in_tree", "user", "none".
_CHOICE: tuple | None = None

#: The line printed when no folder can be written to.
NO_CACHE_MESSAGE = (
    "warning: no writable folder for the compiled-kernel cache (the package folder, "
    "NUMBA_CACHE_DIR, XDG_CACHE_HOME, ~/.cache): the kernels are compiled again in every run"
)


def writable(path) -> bool:
    """Whether a folder exists or can be made, and a file can be created in it.

    Parameters
    ----------
    path : str or Path

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> (folder / "file").write_text("x")
    1
    >>> writable(folder / "new" / "sub"), writable(folder / "file" / "sub")   # made on the way; a file is no folder
    (True, False)
    """
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except (OSError, ValueError):
        return False
    return True


def user_cache_candidates() -> list[Path]:
    """The per-user folders tried for the cache, in order (those that can be named at all).

    Examples
    --------
    >>> import os
    >>> from unittest import mock
    >>> with mock.patch.dict(os.environ, {"XDG_CACHE_HOME": "/srv/cache"}):
    ...     first = user_cache_candidates()[0]
    >>> first.as_posix()                                        # XDG_CACHE_HOME first, then ~/.cache
    '/srv/cache/spaceplane/numba'
    >>> with mock.patch.dict(os.environ, {"XDG_CACHE_HOME": "relative/cache"}):   # a relative one is ignored
    ...     "relative" in str(user_cache_candidates()[0])
    False
    """
    out = []
    xdg = os.environ.get("XDG_CACHE_HOME", "")
    if xdg and os.path.isabs(xdg):
        out.append(Path(xdg) / "spaceplane" / "numba")
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        out.append(Path(os.environ["LOCALAPPDATA"]) / "spaceplane" / "numba")
    home = os.path.expanduser("~")
    if home != "~" and os.path.isabs(home):
        out.append(Path(home) / ".cache" / "spaceplane" / "numba")
    return out


def choose(package_dir=None, *, quiet: bool = False) -> tuple:
    """Decide where the kernels are cached (see the module docstring) and set numba up for it.

    Parameters
    ----------
    package_dir : str or Path, optional
        The folder whose ``__pycache__`` numba would write (default: this package's).
    quiet : bool
        Do not print the line of case 4.

    Returns
    -------
    tuple
        ``(kind, folder)``: kind ``"numba_cache_dir"``, ``"in_tree"``, ``"user"`` or ``"none"``;
        folder a str, or None for ``"in_tree"`` and ``"none"``.

    Examples
    --------
    >>> import os, tempfile
    >>> from unittest import mock
    >>> given = tempfile.mkdtemp()
    >>> with mock.patch.dict(os.environ, {"NUMBA_CACHE_DIR": given}):
    ...     choose() == ("numba_cache_dir", given)               # 1. numba's own setting, as is
    True
    >>> package = tempfile.mkdtemp()
    >>> with mock.patch.dict(os.environ, {"NUMBA_CACHE_DIR": ""}):
    ...     choose(package)                                     # 2. beside the sources
    ('in_tree', None)
    >>> os.path.isdir(os.path.join(package, "kernels", "__pycache__"))
    True
    """
    given = os.environ.get("NUMBA_CACHE_DIR", "")
    if given and writable(given):
        return "numba_cache_dir", given
    pkg = Path(package_dir) if package_dir is not None else Path(__file__).resolve().parent.parent
    if writable(pkg / "kernels" / "__pycache__"):  # numba falls back here from an unwritable given folder
        return "in_tree", None
    for folder in user_cache_candidates():
        if writable(folder):
            _point_numba_at(str(folder))
            return "user", str(folder)
    if not quiet:
        print(NO_CACHE_MESSAGE, file=sys.stderr)
    return "none", None


def _point_numba_at(folder: str) -> None:
    os.environ["NUMBA_CACHE_DIR"] = folder
    numba = sys.modules.get("numba")
    if numba is not None:
        numba.config.CACHE_DIR = folder


def choice() -> tuple:
    """:func:`choose`, made once per process.

    Examples
    --------
    >>> choice() is choice()                                    # decided once per process
    True
    >>> choice()[0] in ("numba_cache_dir", "in_tree", "user", "none")
    True
    """
    global _CHOICE
    if _CHOICE is None:
        _CHOICE = choose()
    return _CHOICE


#: The text by which a module is known to decorate kernels through this module.
_MARK = "kernels.cachedir import njit"

#: package folder -> the stamp of its kernel modules, and -> its kernel modules (once per process).
_STAMPS: dict = {}
_SOURCES: dict = {}


def kernel_sources(package_dir) -> list[Path]:
    """The modules under ``package_dir`` that decorate kernels through :func:`njit`, sorted.

    Parameters
    ----------
    package_dir : str or Path
        A top-level package's folder.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> package = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (package / "fast.py").write_text("from spaceplane.kernels.cachedir import njit")
    >>> _ = (package / "plain.py").write_text("import numba")
    >>> [p.name for p in kernel_sources(package)]               # only the module that decorates through njit
    ['fast.py']
    """
    key = str(Path(package_dir).resolve())
    if key not in _SOURCES:
        out = []
        for path in sorted(Path(key).rglob("*.py")):
            try:
                if _MARK in path.read_text(encoding="utf-8", errors="replace"):
                    out.append(path)
            except OSError:
                continue
        _SOURCES[key] = out
    return list(_SOURCES[key])


def kernel_stamp(package_dir) -> tuple:
    """``((relative path, sha256), ...)`` of :func:`kernel_sources`: what every kernel's cache is
    stamped with besides its own file.

    Parameters
    ----------
    package_dir : str or Path

    Examples
    --------
    >>> import hashlib, pathlib, tempfile
    >>> package = pathlib.Path(tempfile.mkdtemp())
    >>> (package / "sub").mkdir()
    >>> text = b"from spaceplane.kernels.cachedir import njit"
    >>> _ = (package / "sub" / "fast.py").write_bytes(text)
    >>> kernel_stamp(package) == (("sub/fast.py", hashlib.sha256(text).hexdigest()),)
    True
    """
    key = str(Path(package_dir).resolve())
    if key not in _STAMPS:
        root = Path(key)
        _STAMPS[key] = tuple(
            (p.relative_to(root).as_posix(), hashlib.sha256(p.read_bytes()).hexdigest()) for p in kernel_sources(root)
        )
    return _STAMPS[key]


def _package_dir(py_file) -> Path | None:
    """The top-level package folder holding ``py_file`` (None outside a package)."""
    folder = Path(py_file).resolve().parent
    top = None
    while (folder / "__init__.py").is_file():
        top = folder
        folder = folder.parent
    return top


def _install_locators() -> None:
    """Put locators that stamp a kernel with every kernel module's hash before numba's own (once).

    The cache folders are numba's own (``NUMBA_CACHE_DIR``, then ``__pycache__``); only the stamp
    an index is checked against differs. A numba without the locator classes named here keeps its
    own stamps.
    """
    from numba.core import caching

    impl = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl", None)
    found = [
        getattr(caching, name, None)
        for name in (
            "UserProvidedCacheLocator",
            "_UserProvidedCacheLocator",
            "InTreeCacheLocator",
            "_InTreeCacheLocator",
        )
    ]
    bases = [b for b in found if b is not None]
    if impl is None or not bases or any(getattr(c, "_spaceplane", False) for c in impl._locator_classes):
        return

    class _KernelStamp:
        _spaceplane = True

        @classmethod
        def from_function(cls, py_func, py_file):
            top = _package_dir(py_file)
            if top is None or Path(py_file).resolve() not in kernel_sources(top):
                return None
            self = super().from_function(py_func, py_file)
            if self is not None:
                self._kernel_package = top
            return self

        def get_source_stamp(self):
            return (super().get_source_stamp(), kernel_stamp(self._kernel_package))

    ours = [type(f"KernelStamped{b.__name__.lstrip('_')}", (_KernelStamp, b), {}) for b in bases]
    impl._locator_classes = ours + list(impl._locator_classes)


def njit(*args, **kwargs):
    """``numba.njit`` with ``cache=True`` kept only when a cache folder can be written to.

    Parameters
    ----------
    args : tuple
        As for ``numba.njit``.
    kwargs : dict
        As for ``numba.njit``.

    Examples
    --------
    >>> import numpy as np
    >>> horner_sum = njit(lambda c, x: c[0] + x * (c[1] + x * c[2]))   # no cache: numba.njit as is
    >>> horner_sum(np.array([1.0, 2.0, 3.0]), 2.0)             # 1 + 2 x + 3 x^2 at x = 2
    17.0
    >>> from spaceplane.kernels.pointmass import horner        # the package's kernels: cached where a folder is writable
    >>> type(horner._cache).__name__ == ("NullCache" if choice()[0] == "none" else "FunctionCache")
    True
    """
    if kwargs.get("cache"):
        kwargs["cache"] = choice()[0] != "none"
        if kwargs["cache"]:
            _install_locators()
    import numba

    return numba.njit(*args, **kwargs)
