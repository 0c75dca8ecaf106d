"""Shared figure conventions (paper-like: serif, thin lines, ticks inward) and figure sizes.

Every figure is drawn for the width the report shows it at: ``DISPLAY_DPI`` CSS pixels per figure
inch, so a figure ``HALF_WIDTH_IN`` wide fills half the page (two side by side) and one
``FULL_WIDTH_IN`` wide spans it. At that scale a font of ``pt`` points is ``pt * DISPLAY_DPI / 72``
CSS pixels: the smallest font used here (``SMALL_FONT_PT``) is then as large as the report's captions.
The PNG is saved at ``SAVE_DPI`` (sharp on high-density screens) and shown at its display size.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo") and not matplotlib.is_interactive():
    matplotlib.use("Agg")

from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt
from matplotlib.layout_engine import ConstrainedLayoutEngine
from matplotlib.text import Text
from matplotlib.transforms import ScaledTranslation

from spaceplane.io.atomic import temporary_file

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

#: CSS pixels per figure inch in the report (the figure's ``dpi``: what the figure is laid out for).
DISPLAY_DPI = 110
#: Resolution of the saved PNG (twice the display density).
SAVE_DPI = 2 * DISPLAY_DPI
#: Width [in] of a figure shown at half the page width (two per row) and of one spanning the page.
HALF_WIDTH_IN = 512 / DISPLAY_DPI
FULL_WIDTH_IN = 1040 / DISPLAY_DPI
#: Font sizes [pt]: axis labels and ticks, legends and annotations (the smallest text of any figure).
FONT_PT = 10.5
SMALL_FONT_PT = 10

RC: dict[RcKeyType, Any] = {
    "font.family": "serif",
    "font.size": FONT_PT,
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.3,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": SMALL_FONT_PT,
    "axes.titlesize": FONT_PT,
    "figure.titlesize": FONT_PT,
    "figure.dpi": DISPLAY_DPI,
    "savefig.dpi": SAVE_DPI,
    "legend.handlelength": 1.6,
}
PAPER_MARKER: dict[str, Any] = {"marker": "o", "ms": 5, "mfc": "none", "ls": "none", "mew": 1.0}


def new_figure(width=HALF_WIDTH_IN, height=3.3):
    with plt.rc_context(RC):
        # constrained layout: the layout is computed when the figure is drawn (in the report's
        # renderer processes), not when it is built
        fig = plt.figure(figsize=(width, height), layout="constrained")
    return fig


def twin_axes(fig, xlabel, left_label, right_label):
    with plt.rc_context(RC):
        ax = fig.add_subplot(111)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(left_label, color="C0")
        ax2 = ax.twinx()
        ax2.set_ylabel(right_label, color="C3")
        ax2.grid(False)
    return ax, ax2


def wrap_title(text: str, width: int = 56) -> str:
    """A title broken into lines of at most ``width`` characters (a half-page figure holds ~56)."""
    import textwrap

    return "\n".join(textwrap.wrap(text, width)) or text


def legend_below(ax, handles=None, labels=None, ncols=None):
    """A legend under the axes (the constrained layout makes room for it): it covers no curve of
    either of twin axes, which ``loc="best"`` (blind to the other axes' lines) cannot promise.

    ``ncols=None`` puts as many entries in a row as fit the axes' width (estimated from the label
    lengths: a legend wider than the figure would be clipped, the layout cannot shrink it).
    """
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    if ncols is None:
        width_pt = ax.get_position().width * ax.figure.get_figwidth() * 72.0
        entry_pt = (0.55 * max((len(str(t)) for t in labels), default=1) + 4.0) * SMALL_FONT_PT
        ncols = int(max(1, min(len(labels), width_pt // entry_pt)))
    below_labels = ax.transAxes + ScaledTranslation(0, -(2.6 * FONT_PT + 10) / 72, ax.figure.dpi_scale_trans)
    return ax.legend(
        handles,
        labels,
        loc="upper center",
        bbox_to_anchor=(0.5, 0.0),
        bbox_transform=below_labels,
        ncols=ncols,
        frameon=False,
        columnspacing=1.2,
        handletextpad=0.5,
        borderaxespad=0.0,
    )


def smallest_font_pt(fig) -> float:
    """The smallest font size [pt] of the visible, non-empty text of a drawn figure.

    Parameters
    ----------
    fig : matplotlib Figure
        A figure that has been drawn (tick labels exist only after drawing).
    """
    sizes = [t.get_fontsize() for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip() and _shown(t)]
    return float(min(sizes)) if sizes else float("nan")


def _shown(text) -> bool:
    return text.axes is None or text.axes.get_visible()  # text of a hidden axes is not drawn


def figure_data_csv(fig) -> str:
    """What a figure draws, as CSV: one row per point of every line and marker set.

    Columns: ``panel`` (the axes' title), ``x_label``, ``y_label`` (with their units), ``series``
    (the legend label, or ``line N``), ``x``, ``y``. Shaded regions, contours and text are not data
    and are left out. Nothing is computed: the numbers are those handed to the figure.

    Parameters
    ----------
    fig : matplotlib Figure
    """
    import csv
    import io

    import numpy as np
    from matplotlib.collections import PathCollection

    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["panel", "x_label", "y_label", "series", "x", "y"])
    for k, ax in enumerate(fig.axes):
        if not ax.get_visible():
            continue
        panel = ax.get_title() or ax.get_title(loc="left") or f"axes {k + 1}"
        xl, yl = ax.get_xlabel(), ax.get_ylabel()
        series = []
        for j, line in enumerate(ax.get_lines()):
            label = line.get_label()
            x, y = (np.asarray(d, dtype=float).ravel() for d in line.get_data())
            if x.size == y.size and x.size:
                series.append((label if label and not label.startswith("_") else f"line {j + 1}", x, y))
        for j, coll in enumerate(c for c in ax.collections if isinstance(c, PathCollection)):
            xy = np.asarray(coll.get_offsets(), dtype=float).reshape(-1, 2)
            label = coll.get_label()
            if xy.size:
                series.append(
                    (
                        label if isinstance(label, str) and label and not label.startswith("_") else f"points {j + 1}",
                        xy[:, 0],
                        xy[:, 1],
                    )
                )
        for label, x, y in series:
            for a, b in zip(x, y):
                if np.isfinite(a) or np.isfinite(b):
                    w.writerow([panel, xl, yl, label, f"{a:.10g}", f"{b:.10g}"])
    return out.getvalue()


def save_pickled(blob: bytes, path) -> dict:
    """:func:`save` a pickled figure with its data: the job of the report's renderer processes.

    It is kept here, beside :func:`save`, so that a renderer process imports matplotlib and this
    module alone, not the analyses.

    Parameters
    ----------
    blob : bytes
        A matplotlib Figure pickled by this package's own build (never an input file).
    path : path
        Target file, as :func:`save`.

    Examples
    --------
    >>> import pickle, tempfile
    >>> from pathlib import Path
    >>> fig = new_figure()
    >>> _ = fig.add_subplot(111).plot([0, 1], [0, 1], label="line")
    >>> out = Path(tempfile.mkdtemp()) / "f.png"
    >>> save_pickled(pickle.dumps(fig), out)["dpi"] == SAVE_DPI, out.with_suffix(".csv").exists()
    (True, True)
    """
    import pickle

    return save(pickle.loads(blob), path, data=True)  # noqa: S301 - pickled by this package's build, never an input file


def _freeze_layout(fig, dpi: float) -> None:
    """Compute a constrained layout at the saving resolution, then keep it fixed.

    With a layout engine, ``savefig`` draws the figure twice, once without rendering to lay it out and
    once to render it. Laid out here, it draws once. The pixels are the same, and the figure takes
    about 10 % less time to save.
    """
    engine = fig.get_layout_engine()
    if isinstance(engine, ConstrainedLayoutEngine):
        fig.set_dpi(dpi)
        engine.execute(fig)
        fig.set_layout_engine("none")


def save(fig, path, data: bool = False) -> dict:
    """Save atomically (temporary file, then rename) and describe the image for the page.

    Parameters
    ----------
    fig : matplotlib Figure
    path : path
        Target file; its suffix gives the format.
    data : bool
        Also write what the figure draws beside it, as ``path`` with the suffix ``.csv``
        (:func:`figure_data_csv`).

    Returns
    -------
    dict
        ``width_px``, ``height_px`` (the saved image), ``dpi`` (its resolution), ``display_width_px``,
        ``display_height_px`` (the CSS size it is drawn for) and ``min_font_pt`` (its smallest text):
        at the display size the smallest text is ``min_font_pt / 72 * dpi * display / width`` pixels.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = temporary_file(path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:
        with plt.rc_context(RC):
            _freeze_layout(fig, SAVE_DPI)
            fig.savefig(tmp, format=path.suffix.lstrip("."), dpi=SAVE_DPI)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    if data:
        from spaceplane.io.atomic import write_text_atomic

        write_text_atomic(path.with_suffix(".csv"), figure_data_csv(fig))
    w_in, h_in = fig.get_size_inches()
    meta = {
        "width_px": int(round(w_in * SAVE_DPI)),
        "height_px": int(round(h_in * SAVE_DPI)),
        "dpi": SAVE_DPI,
        "display_width_px": int(round(w_in * DISPLAY_DPI)),
        "display_height_px": int(round(h_in * DISPLAY_DPI)),
        "min_font_pt": smallest_font_pt(fig),
    }
    plt.close(fig)
    return meta
