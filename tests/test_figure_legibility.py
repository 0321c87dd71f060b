"""No text printed over text and none cut by the figure edge, in every figure the workflow makes
(paper report, studies report, league page, discrepancy section), at its print size; and the
geometry of ikbench.rendering.legibility on hand-placed texts."""

from __future__ import annotations

import pytest

from figure_catalog import REPO, every_figure
from ikbench.rendering.figure_style import plt
from ikbench.rendering.legibility import drawn_texts, overlong_axis_labels, problems
from ikbench.report.figures.figure_catalog import figure_stems


@pytest.fixture(scope="module")
def found(tmp_path_factory) -> dict[str, list[str]]:
    """{figure name: its problems as sentences} of every figure made for config/config.yaml."""
    out = {}
    for name, fig in every_figure(REPO / "config" / "config.yaml", tmp_path_factory.mktemp("f")):
        out[name] = [str(p) for p in problems(fig)] + [
            f"{label} is longer than its panel" for label in overlong_axis_labels(fig)
        ]
        plt.close(fig)
    return out


def test_every_figure_is_checked(found):
    assert set(figure_stems()) <= set(found)
    assert {"studies:penalty_ablation-distributions", "studies:workspace-success",
            "studies:workspace-ecdf", "studies:workspace-cd", "league:league_ecdf",
            "discrepancy:budget"} <= set(found)  # fmt: skip


def test_no_text_overlaps_another_or_the_figure_edge(found):
    bad = {name: problems[:5] for name, problems in found.items() if problems}
    assert not bad, "\n".join(f"{name}: {'; '.join(p)}" for name, p in bad.items())


def test_an_axis_label_longer_than_its_panel_is_named():
    """A 0.8-inch-high panel (57.6 pt) with a 9-pt y label 71 pt long: named; on two lines
    (36 pt) it fits. The x label of the 2.4-inch-wide panel fits."""
    fig = _figure(4.0, 2.0)
    ax = fig.add_axes((0.3, 0.3, 0.6, 0.4))
    ax.set_ylabel("fraction of runs", fontsize=9)
    ax.set_xlabel("evaluations", fontsize=9)
    assert overlong_axis_labels(fig) == ["'fraction of runs' (axes 0)"]
    ax.set_ylabel("fraction\nof runs", fontsize=9)
    assert overlong_axis_labels(fig) == []
    plt.close(fig)


def _figure(width=4.0, height=3.0):
    fig = plt.figure(figsize=(width, height), dpi=100)
    return fig


def test_two_texts_at_one_place_are_one_overlap_naming_both():
    fig = _figure()
    fig.text(0.5, 0.5, "alpha", fontsize=10)
    fig.text(0.52, 0.5, "beta", fontsize=10)
    fig.text(0.1, 0.1, "apart", fontsize=10)
    found = problems(fig)
    assert [str(p) for p in found] == ["'alpha' (figure) overlaps 'beta' (figure)"]
    plt.close(fig)


def test_a_negative_tolerance_is_a_gap_required_between_texts():
    """Two texts 3 pt apart: no overlap; with a 6-pt gap required they are too close, with a
    2-pt gap not."""
    fig = _figure()
    first = fig.text(0.3, 0.5, "alpha", fontsize=10)
    right = drawn_texts(fig)[0].corners[:, 0].max() / 72.0 / 4.0  # figure fraction
    fig.text(right + 3.0 / 72.0 / 4.0, 0.5, "beta", fontsize=10)
    assert first is fig.texts[0] and problems(fig) == []
    assert [str(p) for p in problems(fig, tolerance_pt=-6.0)] == [
        "'alpha' (figure) overlaps 'beta' (figure)"
    ]
    assert problems(fig, tolerance_pt=-2.0) == []
    plt.close(fig)


def test_rotated_texts_are_their_rotated_rectangles():
    """Two 45-degree labels side by side: their axis-aligned boxes overlap, the rotated
    rectangles (what the reader sees) do not; moved closer, they do."""
    fig = _figure()
    for x in (0.4, 0.5):
        fig.text(x, 0.5, "JADE+LM", rotation=45, fontsize=8, ha="center", va="center")
    texts = drawn_texts(fig)
    lo = [t.corners.min(axis=0) for t in texts]
    hi = [t.corners.max(axis=0) for t in texts]
    assert hi[0][0] > lo[1][0] and hi[0][1] > lo[1][1]  # the axis-aligned boxes intersect
    assert problems(fig) == []
    fig.texts[1].set_x(0.43)
    assert len(problems(fig)) == 1
    plt.close(fig)


def test_a_rotated_rectangle_keeps_the_unrotated_size():
    fig = _figure()
    flat = fig.text(0.3, 0.5, "label", fontsize=10)
    turned = fig.text(0.6, 0.5, "label", fontsize=10, rotation=30)
    a, b = drawn_texts(fig)
    assert flat is fig.texts[0] and turned is fig.texts[1]
    for i in (1, 3):  # the two sides from corner 0: width and height, in points
        side_a = ((a.corners[i] - a.corners[0]) ** 2).sum() ** 0.5
        side_b = ((b.corners[i] - b.corners[0]) ** 2).sum() ** 0.5
        assert side_b == pytest.approx(side_a, rel=1e-6)
    plt.close(fig)


def test_text_past_the_edge_is_cut_and_undrawn_ticks_do_not_count():
    fig = _figure()
    fig.text(0.97, 0.5, "outside", fontsize=10)
    ax = fig.add_axes((0.2, 0.2, 0.5, 0.5))
    ax.set_xticks([0.0, 0.5, 1.0, 5.0])  # 5.0 lies outside the view: not drawn
    ax.set_yticks([])
    ax.set_xlim(0.0, 1.0)
    found = problems(fig)
    assert [str(p) for p in found] == ["'outside' (figure) is cut by the figure edge"]
    assert [t.text for t in drawn_texts(fig) if t.owner == "axes 0"] == ["0.0", "0.5", "1.0"]
    plt.close(fig)


@pytest.mark.parametrize("decades", [3, 8, 16])
def test_a_short_log_panel_over_many_decades_keeps_its_labels_apart(decades):
    """decade_axis on a convergence-sized panel (a sixth of the text width, 1.3 in high): the
    labelled decades thin out with the span (JADE's curves reach 1e-16 in a full run) and
    no two labels overlap; at most six are drawn."""
    import numpy as np

    from ikbench.rendering.figure_style import TEXT_WIDTH_IN, decade_axis

    fig, ax = plt.subplots(figsize=(TEXT_WIDTH_IN / 3, 1.3))
    ax.plot(np.arange(10), np.logspace(0, -decades, 10))
    decade_axis(ax)
    fig.tight_layout()
    labels = [t for t in drawn_texts(fig) if "10^" in t.text]
    assert 2 <= len(labels) <= 6 and problems(fig) == [], problems(fig)
    plt.close(fig)
