"""The report page: title, the answers, contents, what was not analysed, scoreboard, sections.

Every section returns a :class:`~spaceplane.report.builder.Section`; one whose vehicle file lacks
the data it needs says why in ``skipped`` and is left out of the page and of the contents, named
once in the "not analysed" list. A section with an ``answer`` (question, html) puts a short box
under the title, linked to the section. Nothing here computes: it arranges what the sections made.
"""

from __future__ import annotations

from spaceplane.report.html import CSS, esc, table
from spaceplane.verification.tolerance import STATUSES

__all__ = ["BACK", "answers_html", "not_analysed_html", "scoreboard_html", "index_html"]

#: The link after each section back to the contents.
BACK = '<p class="back"><a href="#contents">back to contents</a></p>'


def answers_html(sections) -> str:
    """The answer boxes, one per section that answers a question, in the report's order.

    Parameters
    ----------
    sections : sequence of Section
        Built sections (skipped ones are ignored).

    Examples
    --------
    >>> from spaceplane.report.builder import Section
    >>> shown = Section("modes", "Dynamic stability", answer=("Is it stable?", "<p>No: the phugoid diverges.</p>"))
    >>> left_out = Section("rotary", "Rotary derivatives", skipped="no geometry", answer=("?", "<p>-</p>"))
    >>> page = answers_html([shown, left_out, Section("design", "Design")])   # one box: the section shown that answers
    >>> page.count('<div class="answer">'), '<a href="#modes">the section: Dynamic stability</a>' in page
    (1, True)
    >>> answers_html([Section("design", "Design")])             # nothing answered: no box at all
    ''
    """
    boxes = []
    for s in sections:
        if s.skipped or not s.answer:
            continue
        question, body = s.answer
        boxes.append(
            f'<div class="answer"><h3>{esc(question)}</h3>{body}'
            f'<p class="more"><a href="#{esc(s.id)}">the section: {esc(s.title)}</a></p></div>'
        )
    if not boxes:
        return ""
    return '<div id="answers"><h2>The answers</h2>' + "".join(boxes) + "</div>"


def not_analysed_html(sections) -> str:
    """One short list of the sections left out, each with why (the data its vehicle file lacks).

    Parameters
    ----------
    sections : sequence of Section

    Examples
    --------
    >>> from spaceplane.report.builder import Section
    >>> sections = [Section("modes", "Modes"), Section("rotary", "Rotary", skipped="no <geometry>")]
    >>> not_analysed_html(sections).count("<li>"), "<b>Rotary</b>: no &lt;geometry&gt;" in not_analysed_html(sections)
    (1, True)
    >>> not_analysed_html(sections[:1])                         # every section shown: no list
    ''
    """
    items = [f"<li><b>{esc(s.title)}</b>: {esc(s.skipped)}</li>" for s in sections if s.skipped]
    if not items:
        return ""
    return '<div id="not-analysed"><h2>Not analysed, and why</h2><ul>' + "".join(items) + "</ul></div>"


def scoreboard_html(scoreboard, scoring) -> str:
    """The scoreboard of the paper's vehicle, or the one notice saying why nothing is scored.

    Parameters
    ----------
    scoreboard : list of dict
        One row per compared table (label, title, section, scored, counts, explanations).
    scoring : PaperScoring

    Examples
    --------
    >>> import re
    >>> from spaceplane.vehicles import load_vehicle
    >>> from spaceplane.verification.paper import paper_scoring
    >>> rows = [
    ...     {"label": "Table 2", "title": "modes", "section": "modes", "scored": True, "reproduced": 10,
    ...      "explained": 2, "unexplained": 1, "explanations": {"why-spiral": "the spiral"}},
    ...     {"label": "Fig. 8", "title": "gains", "section": "design", "scored": True, "reproduced": 5,
    ...      "explained": 0, "unexplained": 0, "explanations": {}},
    ... ]
    >>> board = scoreboard_html(rows, paper_scoring(load_vehicle()))
    >>> re.findall(r'id="cells-([a-z]+)">([0-9]+)<', board)           # the totals: sums of the rows, 3 not reproduced
    [('passed', '15'), ('explained', '2'), ('unexplained', '1'), ('failed', '3')]
    >>> scoreboard_html([], paper_scoring(load_vehicle("navion")))   # no paper values, no differences: nothing
    ''
    """
    if not scoreboard:
        reason = scoring.reason if scoring.differences else ""
        return f'<p class="note" id="scoreboard-scoring">{esc(reason)}</p>' if reason else ""
    rows = []
    for r in scoreboard:
        why = ", ".join(f'<a href="#{esc(a)}">{esc(t)}</a>' for a, t in r["explanations"].items())

        def n(status, css, r=r):
            return (str(r[status]), (css if r[status] else "") if r["scored"] else "unscored")

        rows.append(
            [
                (f'<a href="#{esc(r["section"])}">{esc(r["label"])}</a>', ""),
                r["title"],
                n("reproduced", "reproduced"),
                n("explained", "explained"),
                n("unexplained", "unexplained"),
                (why or "–", "l"),
            ]
        )
    total = {s: sum(r[s] for r in scoreboard if r["scored"]) for s in STATUSES}
    intro = (
        "Cells of the paper's tables: reproduced within the tolerance its reason states, not reproduced "
        "for a reason the report explains, or not reproduced without one. Each paper cell counts once."
        if scoring.scored
        else scoring.reason
    )
    return (
        '<h2 id="scoreboard">Scoreboard</h2>'
        + f'<p id="scoreboard-scoring">{esc(intro)}</p>'
        + table(
            [
                "table",
                "content",
                "reproduced",
                "not reproduced (explained)",
                "not reproduced (unexplained)",
                "explanations",
            ],
            rows,
            left_columns=2,
        )
        + f'<p id="scoreboard-total">Total: <span id="cells-passed">{total["reproduced"]}</span> reproduced / '
        f'<span id="cells-explained">{total["explained"]}</span> explained / '
        f'<span id="cells-unexplained">{total["unexplained"]}</span> unexplained ('
        f'<span id="cells-failed">{total["explained"] + total["unexplained"]}</span> not reproduced).</p>'
    )


def index_html(vehicle, sections, scoreboard, provenance, scoring, conditions) -> str:
    """The whole page.

    Parameters
    ----------
    vehicle : Vehicle
    sections : sequence of Section
    scoreboard : list of dict
    provenance : dict
    scoring : PaperScoring
    conditions : FlightConditions
        The report's reference points (their consistency warnings make the banner).

    Examples
    --------
    >>> from spaceplane.reference import flight_conditions
    >>> from spaceplane.report.builder import Section
    >>> from spaceplane.vehicles import load_vehicle
    >>> from spaceplane.verification.paper import paper_scoring
    >>> v = load_vehicle("navion")
    >>> sections = [Section("modes", "Modes", html="<p>roots</p>"), Section("rotary", "Rotary", skipped="no geometry")]
    >>> page = index_html(v, sections, [], {"seed": 0}, paper_scoring(v), flight_conditions(v, "table"))
    >>> page.count("<section "), '<li><a href="#modes">Modes</a></li>' in page, '<li><a href="#rotary">' in page
    (1, True, False)
    >>> '<a href="#not-analysed">' in page, page.count(BACK)    # the skipped one only in the "not analysed" list
    (True, 1)
    """
    from spaceplane.report.builder import consistency_banner

    shown = [s for s in sections if not s.skipped]
    answers = answers_html(shown)
    skipped = not_analysed_html(sections)
    board = scoreboard_html(scoreboard, scoring)
    links = ([("answers", "The answers")] if answers else []) + [(s.id, s.title) for s in shown]
    if skipped:
        links.append(("not-analysed", "Not analysed, and why"))
    if scoreboard:
        links.append(("scoreboard", "Scoreboard"))
    nav = "".join(f'<li><a href="#{esc(i)}">{esc(t)}</a></li>' for i, t in links)
    prov_rows = [[k, "" if v is None else str(v)] for k, v in provenance.items()]
    body = "\n".join(f'<section id="{esc(s.id)}"><h2>{esc(s.title)}</h2>\n{s.html}\n{BACK}</section>' for s in shown)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>spaceplane report: {esc(vehicle.name)}</title>
<style>{CSS}</style></head><body>
<h1>spaceplane report: {esc(vehicle.name)}</h1>
<p>{esc(vehicle.description)}</p>
{consistency_banner(conditions)}
{answers}
<nav id="contents"><h2>Contents</h2><ol>{nav}</ol></nav>
{skipped}
{board}
<details><summary>Provenance</summary>{table(["item", "value"], prov_rows)}</details>
{body}
<footer><p>Numbers behind every table and figure: <a href="report.json">report.json</a>, and a CSV file
linked under each figure.</p></footer>
</body></html>
"""
