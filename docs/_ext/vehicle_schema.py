"""Sphinx extension: the vehicle file format page's key and range tables, generated from the schema.

``docs/vehicle-format.md`` holds the prose; where it says ``<!-- vehicle-schema: tables -->`` or
``<!-- vehicle-schema: ranges -->`` the build writes the Markdown tables of
:mod:`spaceplane.vehicles.schema` (the description the loader validates with) into the page's
source before MyST parses it. Nothing generated is committed.
"""

from __future__ import annotations

MARKERS = {
    "<!-- vehicle-schema: tables -->": "markdown_tables",
    "<!-- vehicle-schema: ranges -->": "markdown_ranges",
}
DOCNAME = "vehicle-format"


def expand(text: str) -> str:
    """The page's text with each marker replaced by the schema's table (a marker missing is an error).

    Parameters
    ----------
    text : str
        The page's source.

    Examples
    --------
    >>> "| `span_m` |" in expand("<!-- vehicle-schema: tables -->\\n<!-- vehicle-schema: ranges -->")
    True
    """
    from spaceplane.vehicles import schema

    for marker, render in MARKERS.items():
        if marker not in text:
            raise ValueError(f"{DOCNAME}.md: no {marker} (where the schema's table goes)")
        text = text.replace(marker, getattr(schema, render)())
    return text


def _source_read(app, docname, source):
    if docname == DOCNAME:
        source[0] = expand(source[0])


def setup(app):
    app.connect("source-read", _source_read)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
