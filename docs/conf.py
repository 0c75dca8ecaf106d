"""Sphinx configuration of the spaceplane documentation site.

Build: ``pip install '.[docs]' && sphinx-build -W -b html docs docs/_build/html``.
The gallery (``examples/``) is executed at build time; the numba kernels are compiled once and then
loaded from their cache.
"""

from __future__ import annotations

import inspect
import os
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

HERE = Path(__file__).resolve().parent
# A source checkout documents itself, installed or not; SPACEPLANE_DOCS_INSTALLED=1 documents (and
# runs the gallery with) the installed package instead, as CI does right after installing it from
# this checkout and running the tests: the kernels the tests compiled are then in its cache, where
# the checkout's own copy would compile them all again.
if os.environ.get("SPACEPLANE_DOCS_INSTALLED") != "1":
    sys.path.insert(0, str(HERE.parent / "src"))

import spaceplane  # noqa: E402

sys.path.insert(0, str(HERE / "_ext"))  # the project's own extensions (vehicle_schema)

project = "spaceplane"
author = "spaceplane developers"
copyright = "2026, the spaceplane developers"
release = version = spaceplane.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_click",
    "sphinx_gallery.gen_gallery",
    "vehicle_schema",  # the vehicle file format page's tables, written from the vehicle schema
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "**/README.md", "sg_execution_times.rst"]

# MyST: the Markdown pages carry over as they are; $...$ and $$...$$ are MathJax.
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# the API reference: one page per public function and class (autosummary), numpydoc docstrings
autosummary_generate = True
autosummary_imported_members = False
autosummary_ignore_module_all = False  # a module's page documents its __all__
# (no autodoc_default_options: a "members" default there would override the class template's :members:)
autodoc_inherit_docstrings = False  # a method click or NumPy documents is not ours to document
autodoc_typehints = "none"  # the numpydoc Parameters sections state the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False


def _documented_elsewhere() -> dict[str, dict[str, str]]:
    """For each public module, the names of its ``__all__`` that another page documents, with where.

    A name is documented once: by the package that re-exports it (``spaceplane.vehicles.Vehicle``,
    the path a user imports), else by the module that defines it; every other module that lists it
    in its ``__all__`` (the top-level namespace, ``spaceplane.simulation.montecarlo``) links there.
    """
    import importlib
    import pkgutil

    modules = {"spaceplane": spaceplane}
    for info in pkgutil.walk_packages(spaceplane.__path__, "spaceplane."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            modules[info.name] = importlib.import_module(info.name)
    exported = {name: list(getattr(module, "__all__", [])) for name, module in modules.items()}

    def exports(modname: str, name: str, value) -> bool:
        return name in exported.get(modname, ()) and getattr(modules[modname], name, None) is value

    def home(modname: str, name: str) -> str:
        value = getattr(modules[modname], name)
        defined = getattr(value, "__module__", None)
        if defined != modname and defined in modules and exports(defined, name, value):
            return home(defined, name)
        parts = modname.split(".")
        for depth in range(2, len(parts)):  # the shortest enclosing package (not the top level)
            if exports(".".join(parts[:depth]), name, value):
                return ".".join(parts[:depth]) + "." + name
        return f"{modname}.{name}"

    elsewhere: dict[str, dict[str, str]] = {}
    for modname, names in exported.items():
        for name in names:
            if name.startswith("_") or inspect.ismodule(getattr(modules[modname], name)):
                continue
            where = home(modname, name)
            if where != f"{modname}.{name}":
                elsewhere.setdefault(modname, {})[name] = where
    return elsewhere


autosummary_context = {"api_elsewhere": _documented_elsewhere()}

# A re-exported name is importable from two places and documented at one of them: a reference written
# with the other path (``spaceplane.reference.conditions.FlightConditions.at``, or ``FlightConditions.at``
# inside the module that defines it) resolves to the documented one.
_ALIASES = sorted(
    (
        (f"{module}.{name}", home)
        for module, names in autosummary_context["api_elsewhere"].items()
        for name, home in names.items()
    ),
    key=lambda pair: -len(pair[0]),
)
_SOURCES: dict[str, set[str]] = {}
for _old, _new in _ALIASES:  # package -> the modules whose names it documents
    _package, _source = _new.rsplit(".", 1)[0], _old.rsplit(".", 1)[0]
    if _source.startswith(_package + "."):
        _SOURCES.setdefault(_package, set()).add(_source)


def _resolve_reexported(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"].lstrip("~.")
    module, cls = node.get("py:module"), node.get("py:class")
    candidates = [target]
    if module:
        candidates.insert(0, f"{module}.{target}")
        if cls:
            candidates.insert(0, f"{module}.{cls}.{target}")
    if module in _SOURCES:  # a docstring documented with its package: its module's own names
        candidates += [f"{source}.{target}" for source in _SOURCES[module]]
    domain = env.get_domain("py")
    for candidate in candidates:
        documented = [candidate] if candidate != target else []
        documented += [
            new + candidate[len(old) :] for old, new in _ALIASES if candidate == old or candidate.startswith(old + ".")
        ]
        for name in documented:
            if name in domain.objects:
                found = domain.resolve_xref(env, node["refdoc"], app.builder, node["reftype"], name, node, contnode)
                if found is not None:
                    return found
    return None


# The --help texts are plain text, which sphinx-click hands to reStructuredText: a bar that opens
# ``|K| <= 100`` or ``2.5/|lambda|`` would be read as a substitution reference.
_BAR = re.compile(r"(?<![\\`])\|(?=[^\s|`])")


def _escape_help_bars(app, ctx, lines):
    for i, line in enumerate(lines):
        if not line.lstrip().startswith((".. ", ":")):  # not a directive or a field (:default:)
            parts = line.split("``")  # the odd parts are literals, left as they are
            lines[i] = "``".join(_BAR.sub(r"\\|", part) if k % 2 == 0 else part for k, part in enumerate(parts))


# Broken references to the project's own API fail the build (-W). Python's, NumPy's, SciPy's,
# Matplotlib's and python-control's names are not cross-linked: the build must pass without network
# (the machine this was set up on cannot reach their objects.inv, and intersphinx warns when it
# cannot), so sphinx.ext.intersphinx is off and those external names only are let through here.
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(numpy|np|scipy|matplotlib|click|control|dask|distributed|pyarrow|pandas|meshio|jsbsim)\..*"),
    (r"py:.*", r"(int|float|str|bool|dict|list|tuple|bytes|object|None|Path|pathlib\..*|os\..*|typing\..*)"),
    (r"py:.*", r"(json|math|multiprocessing|concurrent|dataclasses|collections|warnings)\..*"),  # the stdlib's
]

# the example gallery, executed at build time (each example draws at least one figure)
sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "show_memory": False,
    "image_scrapers": ("matplotlib",),
    "abort_on_example_error": True,
    "reset_modules": ("matplotlib",),
    # SPACEPLANE_DOCS_NO_GALLERY=1 builds the gallery pages without running the examples (a quick
    # build while writing the docs; the real build runs them)
    "plot_gallery": "False" if os.environ.get("SPACEPLANE_DOCS_NO_GALLERY") == "1" else "True",
}

html_theme = "pydata_sphinx_theme"
html_title = f"spaceplane {release}"
html_theme_options = {
    "navigation_depth": 2,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
# The API pages (one per public function, class and module, about 660) have no left-hand navigation:
# the theme resolves the whole toctree for each page's sidebar, 224 of the build's 343 s (cProfile);
# they are reached from the API reference's index, the module pages and the breadcrumbs instead.
html_sidebars = {"api/generated/*": []}
html_static_path: list[str] = []
templates_path = ["_templates"]
html_show_sourcelink = False


def setup(app):
    app.connect("missing-reference", _resolve_reexported)
    for event in ("description", "options", "arguments", "epilog"):
        app.connect(f"sphinx-click-process-{event}", _escape_help_bars)
