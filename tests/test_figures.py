"""Figures: every PNG and PDF exists; the CD diagram's groups, the box statistics and the
runtime-to-target ECDF on hand-worked cases; degenerate data renders."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from ikbench.rendering.figure_style import plt
from ikbench.report.figures.build_figures import build_figures
from ikbench.report.figures.cd_diagram import draw_cd, nemenyi_significance
from ikbench.report.figures.convergence import evaluations_to_target, padded_traces
from ikbench.report.figures.distributions import box_stats
from ikbench.report.figures.figure_catalog import figure_stems
from ikbench.report.figures.figure_registry import FIGURES
from ikbench.report.inputs import load_inputs
from ikbench.statistics.study_tables import compute_all, write_all
from ikbench.storage.atomic import write_frame
from synthetic_results import shared_bundle, write_synthetic_results


@pytest.fixture(scope="module")
def figures_dir(repo_root):
    return shared_bundle(str(repo_root / "config" / "config.yaml"))["figures"]


def test_every_figure_as_png_and_pdf(figures_dir):
    assert {s.number for s in FIGURES if s.number} == {"3", "4", "5", "6", "7", "8"}
    for stem in figure_stems():
        png, pdf = figures_dir / f"{stem}.png", figures_dir / f"{stem}.pdf"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", stem
        assert pdf.read_bytes()[:5] == b"%PDF-", stem


@pytest.mark.parametrize(("cd", "groups"), [
    (1.0, [["A", "B"], ["C", "D"]]),
    (2.1, [["A", "B", "C"], ["B", "C", "D"], ["C", "D", "E"]]),
    (0.1, []),  # every pair significantly different
    (10.0, [["A", "B", "C", "D", "E"]]),
])  # fmt: skip
def test_cd_bars_join_solvers_within_the_critical_difference(cd, groups):
    """The crossbars scikit-posthocs draws from the Nemenyi decision join the maximal runs of
    solvers whose mean-rank range is below CD (worked by hand)."""
    ranks = {"A": 1.0, "B": 1.5, "C": 3.0, "D": 3.2, "E": 5.0}
    by_rank = {v: k for k, v in ranks.items()}
    significance = nemenyi_significance(ranks, cd)
    assert significance.loc["A", "B"] == (0.0 if cd <= 0.5 else 1.0)
    fig, ax = plt.subplots()
    artists = draw_cd(ax, ranks, cd)
    drawn = sorted(sorted((by_rank[x] for x in line.get_xdata()), key=ranks.get)
                   for lines in artists["crossbars"] for line in lines)  # fmt: skip
    assert drawn == groups
    assert sorted(t.get_text() for t in artists["labels"])[0] == "(3.20) D"
    plt.close(fig)


def test_box_whiskers_are_min_and_max_and_mean_is_marked():
    stats = box_stats(np.array([1.0, 2.0, 3.0, 4.0, 100.0]), "X")
    assert (stats["whislo"], stats["whishi"]) == (1.0, 100.0)
    assert stats["mean"] == pytest.approx(22.0) and stats["med"] == 3.0
    assert stats["fliers"] == []


def test_runtime_to_target_and_padding():
    rows = pd.DataFrame({
        "best_f_pose": [[1.0, 0.5, 0.05], [1.0, 0.8], [0.01, 0.01, 0.01]],
        "evaluations": [[10, 20, 30], [10, 20], [10, 20, 30]],
    })  # fmt: skip
    assert evaluations_to_target(rows, 0.1).tolist() == [30.0, np.inf, 10.0]
    assert evaluations_to_target(rows, 0.9).tolist() == [20.0, 20.0, 10.0]
    padded = padded_traces(rows)
    assert padded.shape == (3, 3) and padded[1].tolist() == [1.0, 0.8, 0.8]


def test_degenerate_inputs_draw_without_error(tmp_path, config):
    paths = write_synthetic_results(tmp_path, config, n_runs=2)
    runs = pd.read_parquet(paths["runs"])
    runs = runs[runs.solver != "GA"].copy()
    runs.loc[runs.solver == "PSO", "f_pose"] = 0.3  # zero variance
    stats = compute_all(runs)
    stats_paths = [p for p in write_all(stats, tmp_path / "stats") if p.suffix == ".parquet"]
    write_frame(runs, paths["runs"])
    inputs = load_inputs(config, paths["runs"], curves=None, lm=None, trajectory=None,
                         stats=stats_paths)  # fmt: skip
    figures = build_figures(inputs)
    assert set(figures) == set(figure_stems())
    for fig in figures.values():
        plt.close(fig)
    empty = build_figures(load_inputs(config, None))
    assert set(empty) == set(figure_stems())
    for fig in empty.values():
        plt.close(fig)


@pytest.mark.parametrize(("mm", "deg"), [(10.0, 1.0), (1.0, 0.1), (0.001, 1e-4), (3.0, 170.0)])
def test_ecdf_target_is_the_f_pose_of_that_pose_error(ur3, mm, deg):
    """f_pose_of_error equals f_pose of a pose displaced by mm and rotated by deg about an
    arbitrary axis (computed independently: scipy rotation,
    ikbench.kinematics.pose_error.f_pose)."""
    from scipy.spatial.transform import Rotation

    from ikbench.kinematics.pose_error import f_pose
    from ikbench.report.figures.ecdf_targets import f_pose_of_error

    T_d = ur3.fk(np.radians([10.0, -80.0, -95.0, -60.0, 85.0, 20.0]))
    rng = np.random.default_rng(7)
    axis, direction = rng.normal(size=3), rng.normal(size=3)
    T = T_d.copy()
    T[:3, :3] = (
        Rotation.from_rotvec(np.radians(deg) * axis / np.linalg.norm(axis)).as_matrix()
        @ (T_d[:3, :3])
    )
    T[:3, 3] += mm / 1000.0 * direction / np.linalg.norm(direction)
    assert f_pose_of_error(mm, deg) == pytest.approx(float(f_pose(T_d, T)), rel=1e-9)


def test_ecdf_targets_from_the_config_and_the_schema_default():
    from ikbench.report.figures.ecdf_targets import ecdf_targets

    targets = ecdf_targets(None)  # the schema's default
    assert [(t.position_mm, t.rotation_deg) for t in targets] == [
        (10.0, 1.0), (1.0, 0.1), (0.001, 1e-4)
    ]  # fmt: skip
    # 10 mm & 1 deg: sqrt(0.01^2 + 8 sin^2(0.5 deg)) by hand
    assert targets[0].f_pose == pytest.approx(0.0266312, abs=1e-7)
    assert targets[0].label == "10 mm & 1°"
    assert [t.f_pose for t in targets] == sorted((t.f_pose for t in targets), reverse=True)
    with pytest.raises(ValueError, match=r"report.ecdf_targets\[1\].rotation_deg must be"):
        ecdf_targets([{"position_mm": 1, "rotation_deg": 1}, {"position_mm": 1, "rotation_deg": 0}])
    with pytest.raises(ValueError, match=r"report.ecdf_targets\[0\] must be a mapping"):
        ecdf_targets([1e-3])
    with pytest.raises(ValueError, match="at least one target"):
        ecdf_targets([])


def test_figures_print_at_the_column_width_with_readable_fonts(figures_dir, config):
    """Every figure is made at the text-column width (so it prints at scale 1) and no text
    in it is smaller than MIN_FONT_PT."""
    from ikbench.rendering.figure_style import MIN_FONT_PT, TEXT_WIDTH_IN

    inputs = load_inputs(config, None)
    for stem, fig in build_figures(inputs).items():
        assert fig.get_size_inches()[0] == pytest.approx(TEXT_WIDTH_IN), stem
        sizes = [t.get_fontsize() for t in fig.findobj(plt.Text) if t.get_text().strip()]
        assert min(sizes) >= MIN_FONT_PT, (stem, min(sizes))
        plt.close(fig)


def test_log_axis_when_f_pose_spans_decades():
    from ikbench.report.figures.distributions import spans_decades

    assert spans_decades(np.array([1e-16, 2e-16, 0.3, 0.5]))
    assert not spans_decades(np.array([0.01, 0.2, 0.5]))
    assert not spans_decades(np.array([0.0, 1e-16, 0.5]))  # a zero cannot go on a log axis
    runs = pd.DataFrame({"pose": "home", "solver": "JADE", "f_pose": [1e-16] * 9 + [0.4] * 3})
    from ikbench.report.figures.distributions import histograms

    fig = histograms(runs, ["JADE"], ["home"])
    assert fig.axes[0].get_xscale() == "log"
    plt.close(fig)


def test_saving_a_figure_twice_gives_the_same_bytes(tmp_path):
    """No creation date in the PDF: figures regenerated from the same runs are identical."""
    import time

    from ikbench.rendering.figure_style import save_figure

    def draw():
        fig, ax = plt.subplots()
        ax.plot([0, 1, 2], [1, 0, 2])
        return fig

    first = [p.read_bytes() for p in save_figure(draw(), tmp_path / "a", "f")]
    time.sleep(1.1)  # a date in the file would now differ by a second
    second = [p.read_bytes() for p in save_figure(draw(), tmp_path / "b", "f")]
    assert first == second and b"CreationDate" not in first[1]


def test_decade_axis_spans_whole_decades_and_labels_only_them():
    """Data within one decade: the axis runs from the decade below to the one above, labelled
    at those two only (matplotlib would label 3x10^-1, 4x10^-1 ... on top of each other);
    more than 6 decades: every ceil(span / 5) decades (16 decades: every fourth)."""
    from ikbench.rendering.figure_style import decade_axis
    from ikbench.rendering.legibility import drawn_texts

    fig, ax = plt.subplots(figsize=(2.0, 1.2))
    ax.plot([0, 1], [0.3, 0.45])
    ax.set_xticks([])
    decade_axis(ax)
    assert ax.get_ylim() == pytest.approx((0.1, 1.0))
    assert [t.text for t in drawn_texts(fig)] == ["$\\mathdefault{10^{-1}}$",
                                                  "$\\mathdefault{10^{0}}$"]  # fmt: skip
    decade_axis(ax, [1e-16, 0.2])
    assert ax.get_ylim() == pytest.approx((1e-16, 1.0))
    assert [t.text for t in drawn_texts(fig)] == [f"$\\mathdefault{{10^{{{e}}}}}$"
                                                  for e in range(-16, 1, 4)]  # fmt: skip
    plt.close(fig)


def test_a_histogram_row_has_one_kind_of_x_axis():
    """Figure 3's rule, one per solver row: log x in every panel when f_pose is positive in every
    pose and spans more than three decades in one (A: only in "home", so "far" is log too); B
    spans no decades: linear; C spans them in "home" but has a zero in "far": linear."""
    from ikbench.report.figures.distributions import histograms, log_x_solvers

    values = {("A", "home"): [1e-16, 1e-9, 0.3], ("A", "far"): [0.1, 0.2, 0.4],
              ("B", "home"): [0.1, 0.2, 0.3], ("B", "far"): [0.2, 0.3, 0.5],
              ("C", "home"): [1e-16, 1e-9, 0.3], ("C", "far"): [0.0, 0.2, 0.4]}  # fmt: skip
    runs = pd.DataFrame([{"solver": s, "pose": p, "f_pose": v}
                         for (s, p), vs in values.items() for v in vs])  # fmt: skip
    assert log_x_solvers(runs, ["A", "B", "C"], ["home", "far"]) == {"A"}
    fig = histograms(runs, ["A", "B", "C"], ["home", "far"])
    scales = [[ax.get_xscale() for ax in fig.axes[2 * i : 2 * i + 2]] for i in range(3)]
    assert scales == [["log", "log"], ["linear", "linear"], ["linear", "linear"]]
    plt.close(fig)


@pytest.mark.parametrize(("ranks", "gap", "expected"), [
    ([1.0, 3.0], 0.5, [1.0, 3.0]),  # already apart: unmoved
    ([2.0, 2.0], 0.4, [1.8, 2.2]),  # a tie: spread evenly about it
    ([1.2, 1.0, 1.1], 0.5, [1.6, 0.6, 1.1]),  # about their mean, in rank order
    ([1.0, 3.0, 3.1], 0.3, [1.0, 2.9, 3.2]),  # only the close pair moves
])  # fmt: skip
def test_fanned_positions_are_a_gap_apart_and_nearest_the_ranks(ranks, gap, expected):
    from ikbench.report.figures.cd_diagram import fanned_positions

    assert fanned_positions(np.array(ranks), gap) == pytest.approx(expected)


# The mean ranks and CD of the full paper run's Figure S3 (3 poses x objective, time).
S3_PANELS = [
    ("Home configuration, objective",
     {"ALO": 3.759, "GA": 3.457, "GWO": 3.425, "JADE": 1.42, "PSO": 2.939}),
    ("Industrial painting, objective",
     {"ALO": 3.951, "GA": 3.426, "GWO": 3.513, "JADE": 1.276, "PSO": 2.834}),
    ("Near-singularity, objective",
     {"ALO": 3.79, "GA": 3.269, "GWO": 3.238, "JADE": 1.5355, "PSO": 3.1675}),
    ("Home configuration, time",
     {"ALO": 4.963, "GA": 1.706, "GWO": 2.302, "JADE": 3.334, "PSO": 2.695}),
    ("Industrial painting, time",
     {"ALO": 4.695, "GA": 1.576, "GWO": 2.417, "JADE": 3.582, "PSO": 2.73}),
    ("Near-singularity, time",
     {"ALO": 4.828, "GA": 1.459, "GWO": 2.648, "JADE": 3.213, "PSO": 2.852}),
]  # fmt: skip


def test_cd_panels_keep_their_labels_apart_and_close_ranks_apart():
    """Figure S3 on the full run's ranks: no text of one panel within PANEL_GAP_PT of another
    panel's (legibility.problems with the boxes grown by that gap; the labels "(3.33) JADE" and
    "GWO (2.42)" used to touch); in every panel the markers are at least FAN_GAP_PT apart (GWO
    3.425 and GA 3.457 used to cover each other) and each line still meets the axis at its
    solver's exact mean rank."""
    from ikbench.rendering.legibility import problems
    from ikbench.report.figures.cd_diagram import FAN_GAP_PT, PANEL_GAP_PT, cd_figure

    fig = cd_figure([(title, ranks, 0.1929) for title, ranks in S3_PANELS], 3)
    crowded = [str(p) for p in problems(fig, tolerance_pt=-PANEL_GAP_PT)
               if p.other is not None and p.first.owner != p.other.owner]  # fmt: skip
    assert crowded == []
    for ax, (_, ranks) in zip(fig.axes, S3_PANELS, strict=True):
        centres = np.vstack([ax.transData.transform(c.get_offsets()) for c in ax.collections])
        centres = centres * 72.0 / fig.dpi
        apart = np.linalg.norm(centres[:, None] - centres[None, :], axis=-1)
        np.fill_diagonal(apart, np.inf)
        assert apart.min() >= FAN_GAP_PT - 1e-6, ax.get_title()
        elbows = [line for line in ax.lines if len(line.get_xdata()) == 4]  # label to axis
        meets = sorted(line.get_xdata()[-1] for line in elbows if line.get_ydata()[-1] == 0)
        assert meets == pytest.approx(sorted(ranks.values()))
    plt.close(fig)


def test_a_crossbar_over_tied_ranks_joins_every_fanned_line():
    """Two solvers tied at 2.0 and a third at 2.05 (CD 1): the three lines fan out and the one
    crossbar runs from the leftmost line to the rightmost."""
    from ikbench.report.figures.cd_diagram import cd_figure

    fig = cd_figure([("tie", {"A": 2.0, "B": 2.0, "C": 2.05, "D": 4.0}, 1.0)], 1)
    ax = fig.axes[0]
    lines = {float(line.get_xdata()[1]) for line in ax.lines if len(line.get_xdata()) == 4}
    (bar,) = [line for line in ax.lines if line.get_ydata()[0] == -1]
    fanned = sorted(lines)[:3]
    assert len(lines) == 4 and fanned[0] < 2.0 < fanned[2]
    assert (min(bar.get_xdata()), max(bar.get_xdata())) == pytest.approx((fanned[0], fanned[2]))
    plt.close(fig)


def test_convergence_zoom_row_separates_the_bunched_medians():
    """Figure S1's middle row: log y from ZOOM_FLOOR, the per-iteration medians alone (no
    bands), equal to numpy's median of the runs' traces; each solver has its own dash
    pattern, the same in every row."""
    from ikbench.rendering.figure_style import solver_linestyle
    from ikbench.report.figures.convergence import ZOOM_FLOOR, convergence_curves

    solvers = ["GWO", "GA", "JADE", "ALO", "PSO"]
    rng = np.random.default_rng(4)
    traces = {s: np.minimum.accumulate(rng.uniform(0.05, 1.0, (5, 30)), axis=1) for s in solvers}
    curves = pd.DataFrame([{"pose": "home", "solver": s, "run": r, "best_f_pose": t[r],
                            "evaluations": np.arange(1, 31) * 10}
                           for s, t in traces.items() for r in range(5)])  # fmt: skip
    fig = convergence_curves(curves, solvers, ["home"])
    top, zoom, bottom = fig.axes
    assert zoom.get_yscale() == "log" and zoom.get_ylim()[0] == ZOOM_FLOOR
    assert not zoom.collections and len(top.collections) == len(bottom.collections) == 5
    for line, solver in zip(zoom.lines, solvers, strict=True):
        assert line.get_ydata() == pytest.approx(np.median(traces[solver], axis=0))
    # get_linestyle() says '--' for every dash pattern; the (offset, dashes) pattern drawn:
    styles = [[str(line._unscaled_dash_pattern) for line in ax.lines] for ax in fig.axes]
    assert styles[0] == styles[1] == styles[2] and len(set(styles[0])) == 4  # GWO, JADE solid
    assert [solver_linestyle(s) == "-" for s in solvers] == [True, False, True, False, False]
    plt.close(fig)
