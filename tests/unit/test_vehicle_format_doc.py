"""The schema is the loader's and the format page's: one description of every key.

The loader reads every key through :mod:`spaceplane.vehicles.schema`; these tests hold the two
together from outside: they record every key the loader asks a table for while loading the embedded
vehicles (and the NAL vehicle with every actuator surface, which no embedded file has) and require
the set to be the schema's, both ways. The format page (docs/vehicle-format.md) is prose around
markers where the build writes the schema's tables (docs/_ext/vehicle_schema.py); the tests expand
the markers as the build does, build the page with Sphinx, and require every schema table and key
in the HTML, and the plausible ranges printed there to be the schema's numbers.
"""

import copy
import html
import importlib.util
import io
import re
import tomllib
from pathlib import Path

import pytest

from spaceplane.io import toml
from spaceplane.vehicles import list_vehicles, load_vehicle, resolve_vehicle_path, vehicle_from_dict
from spaceplane.vehicles.model import SURFACES
from spaceplane.vehicles.schema import RANGES, SCHEMA, USUAL, iter_keys, table_spec

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGE = DOCS / "vehicle-format.md"


def _extension():
    spec = importlib.util.spec_from_file_location("vehicle_schema", DOCS / "_ext" / "vehicle_schema.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def expanded_page() -> str:
    """The page's source as the documentation build parses it (the schema's tables written in)."""
    return _extension().expand(PAGE.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def read_keys():
    """(table path, key) of every key the loader asked for, over the embedded vehicles."""
    seen = set()

    class Recorder(set):
        def __init__(self, path):
            super().__init__()
            self.path = path

        def add(self, key):
            seen.add((self.path, key))
            super().add(key)

    original = toml.Table.__init__

    def recording_init(self, *args, **kwargs):
        original(self, *args, **kwargs)
        self._known = Recorder(self._path)

    data = tomllib.loads(resolve_vehicle_path("nal-spaceplane").read_text(encoding="utf-8"))
    data = copy.deepcopy(data)
    data["actuators"] = {surface: {} for surface in SURFACES}  # every surface, each key at its default
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(toml.Table, "__init__", recording_init)
        for name in list_vehicles():
            load_vehicle(name)
        vehicle_from_dict(data, file="all-surfaces.toml")
    return seen


def _schema_path(path: str, key: str) -> tuple[str, str]:
    """A key the loader read, as the schema names it (a placeholder for a name the file chose)."""
    spec = table_spec(path)
    if key in spec.names:
        return spec.path, key
    if spec.placeholder is not None:
        return spec.path, spec.placeholder.name
    assert spec.free_form is not None, (path, key)
    return spec.path, spec.free_form.name


def test_the_loader_reads_keys_of_every_section(read_keys):
    tables = {key for path, key in read_keys if path == ""}
    assert {"vehicle", "geometry", "mass", "environment", "reference_conditions", "derivatives"} <= tables
    assert len(read_keys) > 150


def test_every_key_the_loader_reads_is_in_the_schema_and_back(read_keys):
    read = set()
    for path, key in read_keys:
        try:
            read.add(_schema_path(path, key))
        except KeyError:
            pytest.fail(f"the loader reads [{path}] {key}, which the schema does not have")
    schema = {(spec.path, key.name) for spec, key in iter_keys()}
    schema |= {(spec.path, spec.free_form.name) for spec in SCHEMA if spec.free_form is not None}
    assert read - schema == set(), "keys the loader reads that the schema lacks"
    assert schema - read == set(), "schema keys the loader never reads (a file's value would be ignored)"


def test_the_expanded_page_has_a_table_for_every_schema_table():
    page = expanded_page()
    assert "<!-- vehicle-schema" not in page
    sections = re.split(r"\n### ", page.split("## Tables and keys", 1)[1].split("\n## ", 1)[0])[1:]
    titles = [s.split("\n", 1)[0] for s in sections]
    assert titles == ["The top level"] + [f"`{spec.title}`" for spec in SCHEMA[1:]]
    for spec, section in zip(SCHEMA, sections, strict=True):
        rows = [r for r in section.splitlines() if r.startswith("| `")]
        assert len(rows) == len(spec.keys), spec.path
        for key, row in zip(spec.keys, rows, strict=True):
            assert f"`{key.name}`" in row or f".{key.name}]`" in row or f"`[{key.name}]`" in row, (spec.path, row)
            assert key.description.replace("|", "\\|") in row, (spec.path, key.name)


@pytest.mark.filterwarnings("ignore:.*deprecated")  # MyST's use of Sphinx API
def test_the_built_page_lists_every_schema_key(tmp_path):
    """The page as Sphinx builds it (MyST and the extension alone): each table and key in the HTML."""
    pytest.importorskip("myst_parser")
    from sphinx.application import Sphinx

    src = tmp_path / "src"
    src.mkdir()
    (src / "vehicle-format.md").write_text(PAGE.read_text(encoding="utf-8"), encoding="utf-8")
    (src / "conf.py").write_text(
        "import sys\n"
        f"sys.path.insert(0, {str(DOCS / '_ext')!r})\n"
        "extensions = ['myst_parser', 'vehicle_schema']\n"
        "myst_enable_extensions = ['dollarmath', 'colon_fence', 'deflist']\n"
        "myst_heading_anchors = 3\n"
        "root_doc = 'vehicle-format'\n",
        encoding="utf-8",
    )
    app = Sphinx(
        str(src),
        str(src),
        str(tmp_path / "html"),
        str(tmp_path / "doctrees"),
        "html",
        status=None,
        warning=io.StringIO(),
    )
    app.build()
    text = html.unescape((tmp_path / "html" / "vehicle-format.html").read_text(encoding="utf-8"))
    code = set(re.findall(r'<code class="docutils literal notranslate"><span class="pre">([^<]*)</span>', text))
    for spec, key in iter_keys():
        literal = f"[{spec.path}.{key.name}]" if key.type == "table" and spec.path else key.name
        if key.type == "table" and not spec.path:
            literal = f"[{key.name}]"
        assert literal in code, f"{spec.title} {key.name} is not on the built page"
    assert text.count("<table") >= len(SCHEMA) + 1  # a table per schema table, and the ranges


def _number(text: str) -> float:
    """A number as the page writes it: '−1000', '1e-12', '0.1 kg'."""
    m = re.match(r"\s*([-−]?[\d\u202f ]*\d(?:\.\d+)?(?:e[-−]?\d+)?)", text)
    assert m, text
    return float(m.group(1).replace("−", "-").replace(" ", "").replace("\u202f", ""))


def test_the_ranges_on_the_page_are_the_schemas():
    # the numbers as printed (rounded for the page) read back to the schema's exactly
    section = expanded_page().split("## Plausible ranges and limits", 1)[1].split("\n## ", 1)[0]
    checked = set()
    for row in section.splitlines():
        if not row.startswith("| `"):
            continue
        first, rng, usual = row.split("|")[1:4]
        key = re.match(r"\s*`(\w+)`", first).group(1)
        lo, hi = rng.split(" – ")
        assert (_number(lo), _number(hi)) == RANGES[key], (key, rng)
        if key in USUAL:
            ulo, uhi = usual.split(" – ")
            assert (_number(ulo), _number(uhi)) == USUAL[key], (key, usual)
        else:
            assert not usual.strip(), (key, usual)
        checked.add(key)
    assert checked == set(RANGES), set(RANGES) - checked
