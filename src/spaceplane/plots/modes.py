"""Fig. 7 (a), (b): unaugmented eigenvalues in the complex plane; the mode map along the ascent.

Functions take results (lists of :class:`~spaceplane.dynamics.modes.ModeSet`, a
:class:`~spaceplane.dynamics.modes.ModeMap`) and return Figures; nothing is computed here.
"""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import MaxNLocator

from spaceplane.plots._labels import PointLabels
from spaceplane.plots._style import (
    FULL_WIDTH_IN,
    HALF_WIDTH_IN,
    PAPER_MARKER,
    RC,
    SMALL_FONT_PT,
    legend_below,
    new_figure,
    wrap_title,
)

__all__ = ["plot_figure_7a", "plot_figure_7b", "plot_mode_map"]

_COLOURS = {"short_period": "C0", "phugoid": "C2", "dutch_roll": "C3", "roll": "C1", "spiral": "C4"}
_LABELS = {
    "short_period": "short period",
    "phugoid": "phugoid",
    "dutch_roll": "dutch roll",
    "roll": "roll",
    "spiral": "spiral",
}


def _scatter_mode(ax, sets, mode, *, filled=True, label=None, labels=None):
    """Plot a mode's roots of every set; with ``labels`` (a list) append (x, y, Mach, colour) for
    the roots in the upper half plane (their Mach labels are placed later, without overlaps)."""
    xs, ys = [], []
    for s in sets:
        for ev in s.modes[mode].eigenvalues:
            xs.append(ev.real)
            ys.append(ev.imag)
            if labels is not None and ev.imag >= 0:
                labels.append((ev.real, ev.imag, f"{s.mach:g}", _COLOURS[mode] if filled else "0.3"))
    style = {"marker": "o" if filled else "s", "ls": "none", "ms": 5, "color": _COLOURS[mode]}
    if not filled:
        style.update(mfc="none", mew=1.0, ms=7.5)  # larger: a clean point on the same spot stays visible
    ax.plot(xs, ys, label=label, **style)
    return xs, ys


def _label_points(ax, labels):
    """Mach labels beside their points, moved (with a leader line) where they would overlap."""
    if labels:
        x, y, text, colour = zip(*labels)
        lines = [ln for ln in ax.get_lines() if ln.get_linestyle() in ("None", "none", "")]
        others = [(a, b) for ln in lines for a, b in zip(*ln.get_data())]
        PointLabels(ax, x, y, text, colour, fontsize=SMALL_FONT_PT, obstacles=others)


def _goal(ax, goals, mode, label=True):
    """The design goal of ``mode`` (both roots of a pair) as a black star; nothing without a goal."""
    z = (goals or {}).get(mode)
    if z is None:
        return []
    z = complex(z)
    ax.plot(
        [z.real] * (2 if z.imag else 1),
        [z.imag, -z.imag][: 2 if z.imag else 1],
        marker="*",
        ms=10,
        ls="none",
        color="k",
        label="design goal" if label else None,
    )
    return [z]


def _compact_ticks(ax):
    """At most four x ticks, in scientific notation where the numbers are small or large: the tick
    labels of a slow mode (Re ~ -0.003 1/s) must not run into each other."""
    ax.xaxis.set_major_locator(MaxNLocator(4))
    ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 3), useMathText=True)


def _axes_style(ax, title):
    ax.axhline(0, color="0.5", lw=0.6)
    ax.axvline(0, color="0.5", lw=0.6)
    ax.set_xlabel("Re [1/s]")
    ax.set_ylabel("Im [1/s]")
    ax.set_title(title)


def _draw_region(ax, region, *, ls="--", color="k", label=None, fill=None):
    """The boundary of a mode's region (a :class:`~spaceplane.control.regions.ModeRegion` of a
    conjugate pair) over the axes' current view, dashed, and its inside lightly shaded."""
    from matplotlib.lines import Line2D

    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    re, im = np.meshgrid(np.linspace(x0, x1, 500), np.linspace(y0, y1, 500))
    inside = region.contains_pairs(re, np.abs(im)).astype(float)
    if inside.min() == inside.max():
        return None
    ax.contour(re, im, inside, levels=[0.5], colors=color, linestyles=ls, linewidths=1.1)
    if fill:
        ax.contourf(re, im, inside, levels=[0.5, 1.5], colors=[fill], alpha=0.5, zorder=0)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    return Line2D([], [], color=color, ls=ls, lw=1.1, label=label)


def _published(ax, published, mode, label):
    """Published eigenvalues of ``mode`` (Mach -> {mode: (re, im)}) as black open circles (both roots)."""
    pts = [(m, v[mode]) for m, v in sorted(published.items()) if mode in v]
    if not pts:
        return
    x = [z[0] for _, z in pts for _ in (0, 1)]
    y = [s * z[1] for _, z in pts for s in (1, -1)]
    ax.plot(x, y, color="k", label=label, **PAPER_MARKER)


def _view(ax, xs, ys, pad=0.08, symmetric=True):
    """Limits around the plotted points (a margin of ``pad`` of the span; symmetric in Im)."""
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    xs, ys = xs[np.isfinite(xs)], ys[np.isfinite(ys)]
    lo, hi = min(xs.min(), 0.0), max(xs.max(), 0.0)
    span = hi - lo or 1.0
    ax.set_xlim(lo - pad * span, hi + pad * span)
    top = max(np.abs(ys).max(), 0.1) * (1 + 2 * pad)
    ax.set_ylim(-top if symmetric else 0, top)


def plot_figure_7a(
    clean, canard=(), *, acceptable=None, published=None, published_label="Table 3 (unaugmented)", goals=None
):
    """Fig. 7 (a): phugoid and short-period eigenvalues, clean (filled) and with canards (open).

    Parameters
    ----------
    clean, canard : sequence of ModeSet
        Mode sets of the two configurations (Mach numbers annotated).
    acceptable : Region, optional
        The 'acceptable' region (its short period drawn dashed, as the paper's text says).
    published : dict, optional
        Published unaugmented eigenvalues, Mach -> {mode: (re, im)} (open black circles).
    published_label : str
        Their legend entry.
    goals : dict, optional
        Mode -> design goal (a root with Im >= 0), e.g. the step-1 design's assigned roots; the
        short period's is drawn as a star.

    Returns
    -------
    Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from spaceplane.dynamics.modes import analyse_modes
    >>> from spaceplane.vehicles import load_vehicle
    >>> fig = plot_figure_7a(analyse_modes(load_vehicle(), [2.0, 3.0]))
    >>> len(fig.axes)                                            # short period and phugoid
    2
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt

    fig = new_figure(FULL_WIDTH_IN, 4.6)
    with plt.rc_context(RC):
        ax1, ax2 = fig.subplots(1, 2)
        for ax, mode in ((ax1, "short_period"), (ax2, "phugoid")):
            labels = []
            xs, ys = _scatter_mode(ax, clean, mode, label=_LABELS[mode], labels=labels)
            if canard:
                xc, yc = _scatter_mode(ax, canard, mode, filled=False, label=_LABELS[mode] + ", canards", labels=labels)
                xs, ys = xs + xc, ys + yc
            if mode == "short_period":
                for z in _goal(ax, goals, mode):
                    xs, ys = xs + [z.real], ys + [z.imag]
            if published:
                _published(ax, published, mode, published_label)
            _axes_style(ax, _LABELS[mode])
            _view(ax, xs, ys)
            _compact_ticks(ax)
            handles, names = ax.get_legend_handles_labels()
            region = acceptable.modes.get(mode) if acceptable is not None else None
            if region is not None:
                proxy = _draw_region(ax, region, label="acceptable (dashed)")
                if proxy is not None:
                    handles.append(proxy)
                    names.append(proxy.get_label())
            _label_points(ax, labels)
            legend_below(ax, handles, names, ncols=2)
        fig.suptitle("Fig. 7 (a) Unaugmented stability: short period, phugoid (labels: Mach number)")
    return fig


def plot_figure_7b(
    clean,
    canard=(),
    *,
    desired=None,
    acceptable=None,
    desired_label="desired",
    acceptable_label="acceptable",
    goals=None,
):
    """Fig. 7 (b): dutch-roll and roll eigenvalues in the complex plane; the spiral root against Mach.

    Parameters
    ----------
    clean, canard : sequence of ModeSet
        Mode sets of the two configurations (canard points open, if given).
    desired, acceptable : Region, optional
        The dutch roll's 'desired' (dash-dotted, shaded) and 'acceptable' (dashed) regions; the
        roll's and spiral's acceptable limits are drawn on the real axis.
    desired_label, acceptable_label : str
        Their legend entries.
    goals : dict, optional
        Mode -> design goal (dutch roll, roll, spiral), e.g. the step-1 design's assigned roots.

    With a single Mach number (a vehicle analysed at one flight condition) the spiral root is drawn
    on the real axis of the complex plane beside the roll root, not against a Mach axis.

    Returns
    -------
    Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from spaceplane.dynamics.modes import analyse_modes
    >>> from spaceplane.vehicles import load_vehicle
    >>> fig = plot_figure_7b(analyse_modes(load_vehicle(), [2.0, 3.0]))
    >>> len(fig.axes)
    2
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt

    one_point = len({s.mach for s in list(clean) + list(canard)}) <= 1
    fig = new_figure(FULL_WIDTH_IN if not one_point else FULL_WIDTH_IN * 0.62, 4.6)
    with plt.rc_context(RC):
        if one_point:
            ax1, ax2 = fig.subplots(1, 1), None
        else:
            ax1, ax2 = fig.subplots(1, 2, width_ratios=[1.6, 1.0])
        labels = []
        xs, ys = [], []
        lateral = ("dutch_roll", "roll", "spiral") if one_point else ("dutch_roll", "roll")
        for mode in lateral:
            x, y = _scatter_mode(ax1, clean, mode, label=_LABELS[mode], labels=labels)
            xs, ys = xs + x, ys + y
            if canard:
                _scatter_mode(ax1, canard, mode, filled=False, label=_LABELS[mode] + ", canards")
        labelled = False
        for mode in lateral:
            drawn = _goal(ax1, goals, mode, label=not labelled)
            labelled = labelled or bool(drawn)
            for z in drawn:
                xs, ys = xs + [z.real], ys + [z.imag]
        _axes_style(ax1, "" if one_point else "dutch roll, roll")  # one point: the figure's title says it
        _view(ax1, xs, ys)
        _compact_ticks(ax1)
        handles, names = ax1.get_legend_handles_labels()
        for region, ls, fill, name in (
            (desired, "-.", "#e3f1e3", desired_label),
            (acceptable, "--", None, acceptable_label),
        ):
            mode_region = region.modes.get("dutch_roll") if region is not None else None
            if mode_region is not None:
                proxy = _draw_region(ax1, mode_region, ls=ls, fill=fill, label=f"dutch roll {name}")
                if proxy is not None:
                    handles.append(proxy)
                    names.append(proxy.get_label())
        roll = acceptable.modes.get("roll") if acceptable is not None else None
        if roll is not None and np.isfinite(roll.re_max):
            lo = ax1.get_xlim()[0]
            (seg,) = ax1.plot(
                [lo, roll.re_max],
                [0, 0],
                color=_COLOURS["roll"],
                lw=5,
                alpha=0.25,
                solid_capstyle="butt",
                label=f"roll {acceptable_label} (T ≤ {-1 / roll.re_max:.3g} s)",
            )
            handles.append(seg)
            names.append(seg.get_label())
        _label_points(ax1, labels)
        legend_below(ax1, handles, names, ncols=2 if one_point else 3)
        if one_point:
            fig.suptitle(f"Fig. 7 (b) Unaugmented stability at Mach {clean[0].mach:g}: dutch roll, roll, spiral")
            return fig

        # spiral: one real root per Mach, drawn against Mach (the real axis is the x-axis)
        for sets, filled in ((clean, True), (canard, False)):
            if not sets:
                continue
            m = [s.mach for s in sets]
            re = [s.modes["spiral"].eigenvalues[0].real for s in sets]
            style = {
                "marker": "o" if filled else "s",
                "ls": "-" if filled else "none",
                "lw": 0.8,
                "ms": 5,
                "color": _COLOURS["spiral"],
            }
            if not filled:
                style.update(mfc="none", ms=7.5)
            ax2.plot(re, m, label="spiral" if filled else "spiral, canards", **style)
        z = (goals or {}).get("spiral")
        if z is not None:
            ax2.axvline(complex(z).real, color="k", ls=":", lw=1.0, label=f"design goal ({complex(z).real:.3g})")
        spiral = acceptable.modes.get("spiral") if acceptable is not None else None
        if spiral is not None and np.isfinite(spiral.re_max):
            ax2.axvline(spiral.re_max, color="k", ls="--", lw=1.1, label=f"{acceptable_label} (λ ≤ {spiral.re_max:g})")
            ax2.axvspan(ax2.get_xlim()[0], spiral.re_max, color="0.85", alpha=0.4, lw=0)
        ax2.xaxis.set_major_locator(MaxNLocator(5))
        ax2.ticklabel_format(axis="x", style="sci", scilimits=(-2, 2))
        ax2.set_xlabel("spiral root λ [1/s]")
        ax2.set_ylabel("Mach number")
        ax2.set_title("spiral (real root)")
        legend_below(ax2, *ax2.get_legend_handles_labels(), ncols=1)
        fig.suptitle("Fig. 7 (b) Unaugmented stability: dutch roll, roll, spiral (labels: Mach number)")
    return fig


def plot_mode_map(mode_map, points=(), lateral: bool = True):
    """The mode map: real parts (top) and imaginary parts (bottom) of every mode against Mach.

    Parameters
    ----------
    mode_map : ModeMap
    points : sequence of ModeSet, optional
        Reference points (e.g. the seven of Table A.1) drawn as markers on the curves.
    lateral : bool
        Draw the lateral modes beside the longitudinal ones (False: a vehicle without lateral
        derivatives, whose lateral roots are only kinematics).

    Returns
    -------
    Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from spaceplane.dynamics.modes import mode_map
    >>> from spaceplane.vehicles import load_vehicle
    >>> fig = plot_mode_map(mode_map(load_vehicle()))
    >>> len(fig.axes)
    4
    >>> plt.close(fig)
    >>> fig = plot_mode_map(mode_map(load_vehicle()), lateral=False)   # the longitudinal modes alone
    >>> len(fig.axes), fig.axes[0].get_title().startswith("longitudinal")
    (2, True)
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt

    M = mode_map.mach
    groups = [("longitudinal", ("short_period", "phugoid")), ("lateral", ("dutch_roll", "roll", "spiral"))]
    groups = groups if lateral else groups[:1]
    fig = new_figure(FULL_WIDTH_IN if lateral else HALF_WIDTH_IN, 6.4)
    with plt.rc_context(RC):
        axes = fig.subplots(2, len(groups), sharex=True, squeeze=False)
        for col, (title, modes) in enumerate(groups):
            ax_re, ax_im = axes[0, col], axes[1, col]
            for mode in modes:
                ev = mode_map.eigenvalues[mode]
                for j in range(ev.shape[1]):
                    ax_re.plot(
                        M,
                        ev[:, j].real,
                        color=_COLOURS[mode],
                        lw=1.2,
                        ls="-" if j == 0 else "--",
                        label=_LABELS[mode] if j == 0 else None,
                    )
                ax_im.plot(M, np.abs(ev[:, 0].imag), color=_COLOURS[mode], lw=1.2, label=_LABELS[mode])
                for s in points:
                    for z in s.modes[mode].eigenvalues:
                        ax_re.plot(s.mach, z.real, "o", ms=3.5, mfc="none", color=_COLOURS[mode])
                    ax_im.plot(
                        s.mach, abs(s.modes[mode].eigenvalues[0].imag), "o", ms=3.5, mfc="none", color=_COLOURS[mode]
                    )
                for a, b in mode_map.unstable_intervals(mode):
                    ax_re.axvspan(a, b, color=_COLOURS[mode], alpha=0.06, lw=0)
            if col == 1 and mode_map.coupled is not None:
                for a, b in mode_map.coupled_intervals():
                    for ax in (ax_re, ax_im):
                        ax.axvspan(a, b, color="0.5", alpha=0.15, lw=0)
                ax_im.text(
                    0.02,
                    0.95,
                    "grey: roll and spiral merged (lateral oscillation)",
                    transform=ax_im.transAxes,
                    fontsize=SMALL_FONT_PT,
                    va="top",
                )
            ax_re.axhline(0, color="k", lw=0.7)
            ax_re.set_yscale("symlog", linthresh=0.02)
            ax_re.set_ylabel("Re λ [1/s] (symlog)")
            ax_re.set_title(f"{title} modes ({mode_map.config}, {mode_map.reference})")
            ax_im.set_yscale("symlog", linthresh=0.02)
            ax_im.set_ylim(bottom=0)
            ax_im.set_ylabel("|Im λ| [1/s] (symlog; 0 = real roots)")
            ax_im.set_xlabel("Mach number")
            legend_below(ax_im, *ax_re.get_legend_handles_labels())  # below the axes: it covers no curve
        title = (
            f"Mode map: eigenvalues along the ascent at {len(M)} Mach numbers (second root dashed; shaded: unstable)"
        )
        fig.suptitle(title if lateral else wrap_title(title))
    return fig
