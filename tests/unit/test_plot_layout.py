"""Figure conventions: the size/font description the report writes on each image, and Mach labels
that do not overlap once drawn."""

import numpy as np
import pytest

from spaceplane.plots._labels import PointLabels
from spaceplane.plots._style import DISPLAY_DPI, HALF_WIDTH_IN, SAVE_DPI, new_figure, save
from spaceplane.report.html import figure, size_images


def test_save_describes_size_dpi_and_smallest_font(tmp_path):
    fig = new_figure(HALF_WIDTH_IN, 3.0)
    ax = fig.add_subplot(111)
    ax.plot([0, 1], [0, 1])
    ax.set_xlabel("x")
    ax.text(0.5, 0.5, "small", fontsize=7.5)
    ax.text(0.2, 0.2, "   ", fontsize=3)  # blank text is not drawn text
    hidden = ax.text(0.1, 0.1, "hidden", fontsize=4)
    hidden.set_visible(False)
    meta = save(fig, tmp_path / "f.png")
    assert meta["min_font_pt"] == 7.5
    assert meta["dpi"] == SAVE_DPI and meta["width_px"] == round(HALF_WIDTH_IN * SAVE_DPI)
    assert meta["display_width_px"] == round(HALF_WIDTH_IN * DISPLAY_DPI) == 512
    from PIL import Image

    with Image.open(tmp_path / "f.png") as im:
        assert im.size == (meta["width_px"], meta["height_px"])


def test_save_lays_the_figure_out_once_with_matplotlibs_own_pixels(tmp_path):
    """save() fixes the constrained layout before drawing (one draw instead of two): the PNG has the
    pixels of matplotlib's own savefig of the same figure, legend below the axes and twin axes included."""
    import pickle

    import matplotlib.pyplot as plt
    from matplotlib.image import imread

    from spaceplane.plots._style import RC, legend_below, twin_axes

    fig = new_figure(HALF_WIDTH_IN, 3.0)
    ax, ax2 = twin_axes(fig, "Mach number", "left [deg]", "right [kPa]")
    ax.plot([1, 2, 3], [0.1, 0.5, 0.2], label="a long label of the first curve")
    ax2.plot([1, 2, 3], [50, 52, 49], color="C3", label="second")
    legend_below(ax)
    blob = pickle.dumps(fig)
    save(fig, tmp_path / "ours.png")
    theirs = pickle.loads(blob)
    with plt.rc_context(RC):
        theirs.savefig(tmp_path / "theirs.png", dpi=SAVE_DPI)
    plt.close(theirs)
    assert np.array_equal(imread(tmp_path / "ours.png"), imread(tmp_path / "theirs.png"))


def test_size_images_writes_the_description_on_known_images_only():
    page = figure("figures/a.png", "Fig. 1") + figure("figures/b.png", "Fig. 2")
    meta = {"figures/a.png": {"display_width_px": 512, "display_height_px": 300, "dpi": 220, "min_font_pt": 9.0}}
    out = size_images(page, meta)
    assert 'width="512" height="300" data-dpi="220" data-min-font-pt="9"' in out
    assert '<figcaption style="width:512px">Fig. 1' in out
    assert out.count("data-dpi") == 1 and "<figcaption>Fig. 2" in out


def test_point_labels_do_not_overlap_once_drawn():
    fig = new_figure()
    ax = fig.add_subplot(111)
    x = np.array([0.0, 0.01, 0.02, 0.03, 0.5, 0.51, 1.0, 1.0, 1.0])
    y = np.array([0.0, 0.0, 0.01, 0.0, 0.5, 0.5, 1.0, 0.99, 0.98])
    ax.plot(x, y, "o")
    ax.set_xlim(-0.2, 1.2)
    ax.set_ylim(-0.2, 1.2)
    labels = PointLabels(ax, x, y, [f"{m:g}" for m in (1.5, 2, 3, 4, 7.1, 10, 12, 5, 6)], fontsize=9)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in labels.get_children()[: len(x)]]
    frame = ax.get_window_extent(renderer)
    for i, a in enumerate(boxes):
        assert frame.x0 - 1 <= a.x0 and a.x1 <= frame.x1 + 1 and frame.y0 - 1 <= a.y0 and a.y1 <= frame.y1 + 1
        for b in boxes[i + 1 :]:
            w = min(a.x1, b.x1) - max(a.x0, b.x0)
            h = min(a.y1, b.y1) - max(a.y0, b.y0)
            assert not (w > 0.5 and h > 0.5), (a, b)
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_point_labels_survive_pickling_for_the_renderer_processes(tmp_path):
    import pickle

    fig = new_figure()
    ax = fig.add_subplot(111)
    ax.plot([0, 1], [0, 1], "o")
    PointLabels(ax, [0, 1], [0, 1], ["a", "b"], fontsize=9)
    meta = save(pickle.loads(pickle.dumps(fig)), tmp_path / "p.png")
    assert meta["min_font_pt"] == pytest.approx(9.0)
