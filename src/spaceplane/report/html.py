"""Small HTML helpers; every string from a vehicle file goes through :func:`~spaceplane.report.html.esc`."""

from __future__ import annotations

import html
import math
import numbers
import re

import numpy as np

__all__ = [
    "CSS",
    "esc",
    "fmt",
    "ON_AXIS",
    "fmt_root",
    "column_formatter",
    "table",
    "STATUS_TEXT",
    "DISPLAY_UNITS",
    "display_unit",
    "cell_value",
    "comparison_html",
    "comparison_table",
    "figure",
    "size_images",
]

CSS = """
body{font-family:Georgia,'Times New Roman',serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{font-size:1.6em}h2{border-bottom:1px solid #999;margin-top:2em}h3{margin-top:1.5em}
table{border-collapse:collapse;margin:.8em 0;font-size:.85em}
th,td{border:1px solid #bbb;padding:.2em .5em;text-align:right}th{background:#eee}
td.l,th.l{text-align:left}.pass{color:#176317}.fail{color:#b00020;font-weight:bold}.na{color:#777}
figure{display:inline-block;margin:.5em .25em;vertical-align:top;max-width:100%}
figure img{max-width:100%;height:auto;border:1px solid #ddd;box-sizing:content-box}
figcaption{font-size:.85em;text-align:center;max-width:100%}.note{background:#f7f3e3;border-left:4px solid #d9b84a;padding:.5em 1em}
code{font-size:.9em}nav a{margin-right:1em}
td.reproduced{background:#dcefdc}td.explained{background:#fbeac4}td.unexplained{background:#f6d0d0;font-weight:bold}
td.unscored{background:#eeeeee}.legend span{padding:0 .4em;margin-right:.6em}
.scroll{max-width:100%;overflow-x:auto;margin:.8em 0}.scroll>table{margin:0}
#answers{border:1px solid #bbb;background:#f4f7fb;padding:.2em 1em 1em;margin:1em 0}
#answers h2{margin-top:.4em;border:none}.answer{margin:.6em 0 0}.answer h3{margin:.6em 0 .2em;font-size:1.05em}
.answer p,.answer ul{margin:.2em 0}.answer .more{font-size:.85em}
nav ol{columns:2;column-gap:2em;padding-left:1.5em}nav li{margin:.15em 0}.back{font-size:.85em;text-align:right}
figcaption .data{white-space:nowrap}
"""


def esc(value) -> str:
    """HTML-escape ``value`` (quotes included): every string from a vehicle file goes through here.

    Parameters
    ----------
    value : object
        Anything; its ``str()`` is escaped.

    Examples
    --------
    >>> esc('<a & "b">')                                          # quotes too
    '&lt;a &amp; &quot;b&quot;&gt;'
    """
    return html.escape(str(value), quote=True)


def fmt(value, digits=4) -> str:
    """A number for a table cell: ``digits`` significant figures, integers as integers.

    Parameters
    ----------
    value : float, int, str or None
        The value (strings are escaped, None and non-finite values print as a dash).
    digits : int
        Significant figures.

    Examples
    --------
    >>> fmt(12345.678), fmt(0.000123456), fmt(3), fmt(None), fmt(float("nan"))   # a dash for no value
    ('12,346', '1.235e-04', '3', '–', '–')
    """
    if value is None:
        return "–"
    if isinstance(value, str):
        return esc(value)
    if isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_)):
        value = int(value)  # NumPy integers (counts of NumPy booleans) print as integers too
        return f"{value:,}" if abs(value) >= 10000 else str(value)
    if not math.isfinite(value):
        return "–"
    if value == 0:
        return "0"
    mag = abs(value)
    if 1e-3 <= mag < 1e9:
        if mag < 1:
            return f"{value:.{digits}g}"
        text = f"{value:.{max(digits - int(math.floor(math.log10(mag))) - 1, 0)}f}"
        return f"{float(text):,.{len(text.partition('.')[2])}f}" if mag >= 9999.5 else text
    return f"{value:.{digits - 1}e}"


#: Roots closer to the imaginary axis than this [1/s] are shown as 0 ("on the axis"): rounding of a
#: root that is zero by structure (a neutral spiral under feedback, the heading), not a stability answer.
ON_AXIS = 1e-9


def fmt_root(value, digits=4) -> str:
    """A real part of a root [1/s]: as :func:`fmt`, but within :data:`ON_AXIS` of the axis '0 (on the axis)'.

    Parameters
    ----------
    value : float
    digits : int

    Examples
    --------
    >>> fmt_root(1e-16), fmt_root(-0.5)                           # step 2's neutral spiral reads as on the axis
    ('0 (on the axis)', '-0.5')
    """
    if value is not None and math.isfinite(value) and abs(value) < ON_AXIS:
        return "0 (on the axis)"
    return fmt(value, digits)


def column_formatter(values, digits=4):
    """One number format for a column: fixed decimals so that its largest value has ``digits`` significant
    figures; a value that rounds to zero at those decimals prints as 0 (a gain of -2e-5 beside gains of
    order 1 is zero for every purpose of the table).

    Parameters
    ----------
    values : iterable of float
        The column.
    digits : int

    Returns
    -------
    callable
        float -> str.

    Examples
    --------
    >>> f = column_formatter([12.3456, 2.25, -2e-5])            # 4 figures for the largest: 2 decimals for all
    >>> f(12.3456), f(2.25), f(-2e-5), f(None)                  # -2e-5 is 0 beside 12.35
    ('12.35', '2.25', '0', '–')
    """
    finite = [abs(float(v)) for v in values if v is not None and math.isfinite(float(v)) and v != 0]
    if not finite:
        return fmt
    top = max(finite)
    if not 1e-3 <= top < 1e9:
        return lambda v: fmt(v, digits)
    decimals = min(max(digits - int(math.floor(math.log10(top))) - 1, 0), 6)

    def f(v):
        if v is None or not math.isfinite(float(v)):
            return "–"
        text = f"{float(v):{',' if top >= 9999.5 else ''}.{decimals}f}"
        return "0" if float(text.replace(",", "")) == 0 else text

    return f


def table(headers, rows, *, left_columns=1, caption=None) -> str:
    """An HTML table.

    Parameters
    ----------
    headers : sequence of str
        Column titles (escaped).
    rows : sequence of sequences
        Cells: numbers (formatted by :func:`fmt`), strings (escaped), or ``(html, css_class)``
        pairs for pre-built HTML.
    left_columns : int
        How many leading columns are left-aligned.
    caption : str, optional
        Table caption (escaped).

    Examples
    --------
    >>> import re
    >>> page = table(["Mach", "K1 [deg/deg]"], [["2", 1.04712], ["<3>", 5.29]], caption="gains")
    >>> re.findall(r"<td[^>]*>([^<]*)</td>", page)               # numbers by fmt, strings escaped
    ['2', '1.047', '&lt;3&gt;', '5.290']
    >>> page.count('<th class="l">'), page.count("<caption>gains</caption>")   # one left-aligned column
    (1, 1)
    """
    out = ['<div class="scroll"><table>']
    if caption:
        out.append(f"<caption>{esc(caption)}</caption>")
    out.append(
        "<tr>"
        + "".join(f'<th class="{"l" if i < left_columns else ""}">{esc(h)}</th>' for i, h in enumerate(headers))
        + "</tr>"
    )
    for row in rows:
        cells = []
        for i, cell in enumerate(row):
            cls = "l" if i < left_columns else ""
            if isinstance(cell, tuple):  # (html, css class)
                cells.append(f'<td class="{cls} {cell[1]}">{cell[0]}</td>')
            else:
                cells.append(f'<td class="{cls}">{fmt(cell) if not isinstance(cell, str) else esc(cell)}</td>')
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table></div>")
    return "\n".join(out)


#: What each cell colour means.
STATUS_TEXT = {
    "reproduced": "reproduced (within the tolerance)",
    "explained": "not reproduced (explained)",
    "unexplained": "not reproduced (unexplained)",
}


#: Units shown in another unit than the comparison's (one unit per quantity in the whole report).
DISPLAY_UNITS = {"N": ("kN", 1e-3)}


def display_unit(cell) -> tuple[str, float]:
    """The unit a cell's numbers are shown in and the factor from its own unit (thrust in kN).

    Parameters
    ----------
    cell : Cell

    Examples
    --------
    >>> from spaceplane.verification.tolerance import Cell, Reason, Tolerance
    >>> t = Tolerance(rel=0.01, reason=Reason("1 %", rel=0.01))
    >>> display_unit(Cell("Mach 2", "thrust", 1.2e6, 1.21e6, t, unit="N")), display_unit(Cell("Mach 2", "V", 600.0, 601.0, t, unit="m/s"))
    (('kN', 0.001), ('m/s', 1.0))
    """
    return DISPLAY_UNITS.get(cell.unit, (cell.unit, 1.0))


def cell_value(cell, value, as_printed: bool = False) -> str:
    """A paper or computed value of a cell as text: yes/no for a claim, an integer for a count.

    Parameters
    ----------
    cell : Cell
        The comparison cell (its ``kind``).
    value : float
        ``cell.paper`` or ``cell.computed``.
    as_printed : bool
        A published value: its own digits (2.2, not 2.200).

    Examples
    --------
    >>> from spaceplane.verification.tolerance import Cell, Reason, Tolerance, claim, count
    >>> t = Tolerance(rel=0.01, reason=Reason("1 %", rel=0.01))
    >>> thrust = Cell("Mach 2", "thrust", 1.2e6, 1.2034e6, t, unit="N")
    >>> cell_value(thrust, thrust.paper, as_printed=True), cell_value(thrust, thrust.computed)   # shown in kN
    ('1200', '1203')
    >>> c = claim("Mach 2", "stable", True)
    >>> cell_value(c, c.paper), cell_value(count("all", "unstable points", 2, 2), 2.0)
    ('yes', '2')
    """
    if cell.kind == "claim":
        return "yes" if value >= 0.5 else "no"
    if cell.kind == "count":
        return str(int(round(value)))
    value = value * display_unit(cell)[1]
    if as_printed and math.isfinite(value):
        if value == int(value) and abs(value) < 1e15:
            return f"{int(value):,}" if abs(value) >= 9999.5 else str(int(value))
        return f"{value:.6g}"
    return fmt(value)


def _tolerance_text(cell) -> str:
    """The cell's tolerance in the unit its numbers are shown in."""
    t = cell.tolerance
    unit, scale = display_unit(cell)
    parts = ([f"±{t.rel * 100:g} %"] if t.rel else []) + ([f"±{t.abs * scale:g} {unit}".rstrip()] if t.abs else [])
    if not parts:
        return "exact"
    return " or ".join(parts) + (" (the larger)" if t.rel and t.abs else "")


def _status_class(comp, cell) -> str:
    return cell.status if comp.scored else "unscored"


def _cell_title(cell) -> str:
    return esc(f"{STATUS_TEXT[cell.status]}; tolerance {cell.tolerance.describe()}: {cell.tolerance.reason}")


def _pair(comp, cell) -> str:
    """The paper's value and ours in adjacent cells, ours coloured by the verdict."""
    return (
        f'<td>{cell_value(cell, cell.paper, as_printed=True)}</td><td class="{_status_class(comp, cell)}" '
        f'title="{_cell_title(cell)}">{cell_value(cell, cell.computed)}</td>'
    )


def comparison_html(comp, paper_label: str = "paper") -> str:
    """A ComparisonTable in the paper's layout, with the per-cell list behind a ``<details>``.

    Cells with a Mach number form a grid as the paper prints it (Mach across, quantities down, paper
    and ours in adjacent cells, the verdict as the colour of ours); claims and counts form a yes/no
    list; every cell, with its difference, tolerance and reason, is in the details.

    Parameters
    ----------
    comp : ComparisonTable
        Published and computed cells with their tolerances.
    paper_label : str
        Heading of the paper's values ('paper', or 'NAL paper, for comparison').

    Examples
    --------
    >>> from spaceplane.verification.tolerance import Cell, ComparisonTable, Tolerance, printed_decimals
    >>> t = Tolerance(abs=0.0005, reason=printed_decimals(3))
    >>> comp = ComparisonTable("Fig. 8", "gains", (Cell("Mach 2", "K1", 1.047, 1.0475, t, mach=2.0),
    ...                                            Cell("Mach 3", "K1", 5.29, 5.30, t, mach=3.0)))
    >>> page = comparison_html(comp)
    >>> page.count('<th colspan="2">Mach'), page.count('<td class="reproduced"'), page.count('<td class="unexplained"')
    (2, 1, 1)
    >>> "Every cell of Fig. 8 (2)" in page                       # the per-cell list behind a <details>
    True
    """
    out = []
    grid = [c for c in comp.cells if c.mach is not None and c.kind == "value"]
    rest = [c for c in comp.cells if not (c.mach is not None and c.kind == "value")]
    if grid:
        machs = sorted({c.mach for c in grid})
        quantities = list(dict.fromkeys(c.label for c in grid))
        at = {(c.label, c.mach): c for c in grid}
        head1 = (
            '<tr><th class="l" rowspan="2">quantity</th>'
            + "".join(f'<th colspan="2">Mach {m:g}</th>' for m in machs)
            + "</tr>"
        )
        head2 = "<tr>" + "".join(f"<th>{esc(paper_label)}</th><th>ours</th>" for _ in machs) + "</tr>"
        units = {c.label: display_unit(c)[0] for c in grid}
        rows = []
        for q in quantities:
            tds = [f'<td class="l">{esc(q)}' + (f" [{esc(units[q])}]" if units[q] else "") + "</td>"]
            for m in machs:
                c = at.get((q, m))
                if c is None:
                    tds.append('<td class="na">–</td><td class="na">–</td>')
                else:
                    tds.append(_pair(comp, c))
            rows.append("<tr>" + "".join(tds) + "</tr>")
        out.append(
            '<div class="scroll"><table class="paper-layout">' + head1 + head2 + "\n".join(rows) + "</table></div>"
        )
    if rest:
        rows = [
            f'<tr><td class="l">{esc(c.row)}</td><td class="l">{esc(c.column)}</td>{_pair(comp, c)}'
            f'<td class="l">{esc(c.note)}</td></tr>'
            for c in rest
        ]
        out.append(
            '<div class="scroll"><table class="claims"><tr><th class="l">where</th><th class="l">claim</th>'
            f'<th>{esc(paper_label)}</th><th>ours</th><th class="l">computed</th></tr>'
            + "\n".join(rows)
            + "</table></div>"
        )
    counts = comp.counts()
    out.append(
        '<p class="legend">'
        + " ".join(
            f'<span class="{s if comp.scored else "unscored"}">{esc(STATUS_TEXT[s])}: {n}</span>'
            for s, n in counts.items()
        )
        + ("" if comp.scored else " (not counted)")
        + "</p>"
    )
    out.append(
        f"<details><summary>Every cell of {esc(comp.label)} ({len(comp.cells)}): difference, tolerance, "
        "reason</summary>" + comparison_table(comp, paper_label) + "</details>"
    )
    return "\n".join(out)


def comparison_table(comp, paper_label: str = "paper") -> str:
    """A ComparisonTable as a per-cell list: paper, computed, difference, tolerance, verdict, reason.

    Cells are listed by Mach number (numerically), then in the table's order.

    Parameters
    ----------
    comp : ComparisonTable
        Published and computed cells with their tolerances.
    paper_label : str
        Heading of the paper's values.

    Examples
    --------
    >>> import re
    >>> from spaceplane.verification.tolerance import Cell, ComparisonTable, Tolerance, printed_decimals
    >>> t = Tolerance(abs=0.0005, reason=printed_decimals(3))
    >>> comp = ComparisonTable("Fig. 8", "gains", (Cell("Mach 3", "K1", 5.29, 5.30, t, mach=3.0),
    ...                                            Cell("Mach 2", "K1", 1.047, 1.0475, t, mach=2.0)))
    >>> page = comparison_table(comp)
    >>> re.findall(r'<td class="l">(Mach .)</td>', page)           # by Mach number
    ['Mach 2', 'Mach 3']
    >>> re.findall(r">(pass|FAIL)<", page), "+0.19 %" in page   # 5.30 - 5.29 = 0.01: 0.19 % of 5.29
    (['pass', 'FAIL'], True)
    """
    rows = []
    order = sorted(range(len(comp.cells)), key=lambda i: (comp.cells[i].mach is None, comp.cells[i].mach or 0.0, i))
    for i in order:
        c = comp.cells[i]
        verdict = {"reproduced": "pass", "explained": "explained", "unexplained": "FAIL"}[c.status]
        rel = f"{c.relative_difference * 100:+.2f} %" if c.paper and c.kind == "value" else "–"
        unit, scale = display_unit(c)
        diff = (fmt(c.difference * scale) + (f" {unit}" if unit else "")) if c.kind == "value" else "–"
        why = esc(str(c.tolerance.reason))
        if c.status == "explained":
            why += f' (<a href="#{esc(c.explanation)}">explained</a>)'
        quantity = c.column + (f" [{unit}]" if unit and c.kind == "value" else "")
        rows.append(
            [
                c.row,
                quantity,
                cell_value(c, c.paper, as_printed=True),
                cell_value(c, c.computed),
                diff,
                rel,
                _tolerance_text(c),
                (verdict, _status_class(comp, c)),
                (why, "l"),
            ]
        )
    return table(
        ["row", "quantity", paper_label, "computed", "difference", "rel.", "tolerance", "result", "reason"],
        rows,
        left_columns=2,
    )


def figure(src, caption) -> str:
    """An image with its caption (both escaped).

    The image carries ``data-figure``; :func:`size_images` gives it its display size once the
    figure is drawn.

    Parameters
    ----------
    src : str
        Relative path of the image.
    caption : str
        Caption, following the paper's numbering ('Fig. 4 (b) ...').

    Examples
    --------
    >>> page = figure("figures/fig4.png", "Fig. 4 <a>")
    >>> 'alt="Fig. 4 &lt;a&gt;"' in page, '<a class="data" href="figures/fig4.csv">data (CSV)</a>' in page
    (True, True)
    >>> "data (CSV)" in figure("photo.png", "a photograph")     # a CSV only beside a drawn figure
    False
    """
    data = src.removesuffix(".png") + ".csv" if src.startswith("figures/") and src.endswith(".png") else None
    link = f' <a class="data" href="{esc(data)}">data (CSV)</a>' if data else ""
    return (
        f'<figure><img src="{esc(src)}" data-figure="{esc(src)}" alt="{esc(caption)}">'
        f"<figcaption>{esc(caption)}{link}</figcaption></figure>"
    )


def size_images(page: str, figures: dict) -> str:
    """Give every ``data-figure`` image of ``page`` the size it was drawn for.

    Adds ``width``/``height`` (the display size in CSS pixels), ``data-dpi`` and ``data-min-font-pt``
    (the saved image's resolution and smallest font), from which a reader (or the browser test)
    gets the smallest text's size on screen: ``min_font_pt / 72 * dpi * rendered / natural width``.
    The caption is held to the image's width.

    Parameters
    ----------
    page : str
        HTML with images made by :func:`figure`.
    figures : dict
        Relative image path -> the description returned by ``spaceplane.plots._style.save``.

    Examples
    --------
    >>> page = figure("figures/fig4.png", "Fig. 4")
    >>> meta = {"display_width_px": 640, "display_height_px": 480, "dpi": 150, "min_font_pt": 7.0}
    >>> sized = size_images(page, {"figures/fig4.png": meta})
    >>> 'width="640" height="480" data-dpi="150" data-min-font-pt="7"' in sized, '<figcaption style="width:640px">' in sized
    (True, True)
    >>> size_images(page, {}) == page                           # a figure not drawn keeps no size
    True
    """

    def attrs(match):
        meta = figures.get(html.unescape(match.group(1)))
        if meta is None:
            return match.group(0)
        return (
            f'{match.group(0)} width="{meta["display_width_px"]}" height="{meta["display_height_px"]}" '
            f'data-dpi="{meta["dpi"]}" data-min-font-pt="{meta["min_font_pt"]:g}"'
        )

    page = re.sub(r'data-figure="([^"]*)"', attrs, page)

    def caption_width(match):
        width = re.search(r' width="(\d+)"', match.group(0))
        if width is None:
            return match.group(0)
        return match.group(0).replace("<figcaption>", f'<figcaption style="width:{width.group(1)}px">', 1)

    return re.sub(r"<figure><img [^>]*>\s*<figcaption>", caption_width, page)
