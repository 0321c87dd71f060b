"""Tables 2-20: files, rows and columns, paper columns, differences, degenerate data.

Built from a synthetic results set (tests/synthetic_results.py) in the pipeline's formats.
"""

from __future__ import annotations

import dataclasses
import math
from html import unescape

import numpy as np
import pandas as pd
import pytest

from ikbench.paper.numbers import load_paper, paper_poses, paper_solvers, pose_label
from ikbench.rendering.formatting import (
    exponent_chars,
    format_number,
    format_value,
    fraction_chars,
    is_scientific,
    latex_escape,
    numbers_in_text,
)
from ikbench.rendering.table_model import Column, Table
from ikbench.rendering.table_output import to_html, to_latex
from ikbench.report.inputs import load_inputs
from ikbench.report.paper_report import OUTLINE, check_outline
from ikbench.report.tables.build_tables import build_tables, write_tables
from ikbench.report.tables.compare import Key, Metric, compare, wrap_deg
from ikbench.report.tables.fk_check import poe_fk
from ikbench.report.tables.table_registry import TABLES, summary_numbers, table_spec, table_stems
from ikbench.statistics.study_tables import compute_all, write_all
from ikbench.storage.atomic import write_frame
from synthetic_results import write_synthetic_results

SOLVERS = ("GWO", "GA", "JADE", "ALO", "PSO")
N_RUNS = 6


def _build(root, config, runs: pd.DataFrame | None = None):
    """Results, statistics and tables under root; returns (tables dir, inputs)."""
    paths = write_synthetic_results(root / "results", config, n_runs=N_RUNS)
    if runs is not None:
        write_frame(runs, paths["runs"])
    frame = pd.read_parquet(paths["runs"])
    stats = [p for p in write_all(compute_all(frame), root / "stats") if p.suffix == ".parquet"]
    tuning = sorted((root / "results" / "tuning").glob("*.yaml"))
    write_tables(config, root / "tables", paths["runs"], paths["lm"], paths["trajectory"], stats,
                 tuning)  # fmt: skip
    inputs = load_inputs(config, paths["runs"], lm=paths["lm"], trajectory=paths["trajectory"],
                         stats=stats, tuning=tuning)  # fmt: skip
    return root / "tables", inputs


@pytest.fixture(scope="module")
def built(tmp_path_factory, config):
    return _build(tmp_path_factory.mktemp("tables"), config)


@pytest.fixture(scope="module")
def tables_dir(built):
    return built[0]


def _csv(tables_dir, stem) -> pd.DataFrame:
    return pd.read_csv(tables_dir / f"{stem}.csv")


EXPECTED_ROWS = {
    "table-02": 6, "table-04": 3, "table-05": 15, "table-06": 3, "table-07": 3, "table-08": 5,
    "table-09": 5, "table-14": 5, "table-15": 6, "table-15b": 30, "table-15c": 60,
    "table-16": 15, "table-17": 3, "table-18": 4, "table-19": 4, "table-20": 4,
}  # fmt: skip
EXPECTED_COLUMNS = {
    "table-02": ["joint", "a", "a_paper", "a_diff", "alpha", "alpha_paper", "d", "d_diff"],
    "table-05": ["pose", "solver", "shapiro_p", "shapiro_p_paper", "ad_p", "ad_p_paper",
                 "verdict", "verdict_paper", "verdict_diff"],
    "table-06": ["pose", "statistic", "statistic_paper", "statistic_diff", "p", "p_paper"],
    "table-07": ["pose"] + [f"q{i}{s}" for i in range(1, 7) for s in ("", "_paper", "_diff")]
                + ["iterations", "iterations_paper", "residual", "time_s", "branch"],
    "table-08": ["solver", "best", "best_paper", "best_diff", "mean", "mean_paper", "mean_diff",
                 "std", "std_paper", "time_mean", "time_mean_paper", "time_std_paper", "median",
                 "evaluations_mean", "success_rate"],
    "table-09": ["solver", "q1", "q1_paper", "q1_diff", "branch", "branch_paper", "f_pose"],
    "table-14": ["solver", "home", "home_paper", "home_diff", "near_singular_paper"],
    "table-15": ["pose", "metric", "chi2", "chi2_paper", "chi2_diff", "df", "p", "p_paper",
                 "kendall_w", "nemenyi_cd", "best", "best_paper", "significant_pairs"],
    "table-15b": ["pose", "metric", "solver", "mean_rank", "mean_rank_paper", "mean_rank_diff"],
    "table-15c": ["pose", "metric", "pair", "p_raw", "p_holm", "significant"],
    "table-16": ["pose", "solver", "position_mm", "position_mm_paper", "rotation_deg_diff"],
    "table-17": ["pose", "p_first", "p_first_paper", "p_second", "gap_mm", "gap_mm_paper"],
    "table-19": ["index", "mse", "mse_paper", "mse_diff"],
    "table-20": ["index", "q1", "q1_paper", "q6_diff"],
}  # fmt: skip


def test_every_table_has_its_three_files(tables_dir):
    assert len(table_stems()) == 21  # Tables 2-20 and the companions 15b, 15c
    for stem in table_stems():
        for suffix in (".csv", ".tex", ".html"):
            path = tables_dir / f"{stem}{suffix}"
            assert path.exists() and path.stat().st_size > 0, path


@pytest.mark.parametrize("stem", sorted(EXPECTED_ROWS))
def test_rows_and_columns(tables_dir, stem):
    frame = _csv(tables_dir, stem)
    assert len(frame) == EXPECTED_ROWS[stem]
    assert set(EXPECTED_COLUMNS.get(stem, [])) <= set(frame.columns)


def test_summary_paper_columns_and_differences(tables_dir):
    paper = load_paper()
    keys = paper["report"]["summary_columns"]
    for pose, number in zip(paper_poses(), ("08", "10", "12"), strict=True):
        frame = _csv(tables_dir, f"table-{number}").set_index("solver")
        assert list(frame.index) == paper_solvers()
        for solver, values in paper["summary"][pose].items():
            for key, value in zip(keys, values, strict=True):
                assert frame.loc[solver, f"{key}_paper"] == pytest.approx(value)
                ours = frame.loc[solver, key]
                assert frame.loc[solver, f"{key}_diff"] == pytest.approx(ours - value)


def test_normality_and_levene_paper_values(tables_dir):
    paper = load_paper()
    frame = _csv(tables_dir, "table-05")
    for row in frame.itertuples():
        sw, ad, verdict = paper["normality"][row.pose][row.solver]
        assert row.shapiro_p_paper == pytest.approx(float(sw))
        assert row.ad_p_paper == pytest.approx(0.0 if str(ad).startswith("<") else float(ad))
        assert row.verdict_paper == verdict
        assert row.verdict_diff == ("yes" if row.verdict == verdict else "no")
    levene = _csv(tables_dir, "table-06").set_index("pose")
    for pose, (statistic, _) in paper["levene_median"].items():
        assert levene.loc[pose, "statistic_paper"] == pytest.approx(statistic)


def test_joint_tables_wrap_differences(tables_dir):
    paper = load_paper()
    lm = _csv(tables_dir, "table-07").set_index("pose")
    for pose, result in paper["lm"]["results"].items():
        for i, value in enumerate(result["q_deg"], start=1):
            assert lm.loc[pose, f"q{i}_paper"] == pytest.approx(value)
            expected = wrap_deg(lm.loc[pose, f"q{i}"] - value)
            assert lm.loc[pose, f"q{i}_diff"] == pytest.approx(expected)
            assert -180.0 < lm.loc[pose, f"q{i}_diff"] <= 180.0
        assert lm.loc[pose, "iterations_paper"] == result["iterations"]
    joints = _csv(tables_dir, "table-09").set_index("solver")
    for solver, q in paper["best_q_deg"]["home"].items():
        assert [joints.loc[solver, f"q{i}_paper"] for i in range(1, 7)] == pytest.approx(q)
    # the paper's Table 7 home solution is on the branch the analytic IK labels for it
    assert lm.loc["home", "branch_paper"] == "left/up/noflip"


def test_ranking_table_matches_the_paper_and_our_stats(built):
    tables_dir, inputs = built
    frame = _csv(tables_dir, "table-15").set_index(["pose", "metric"])
    friedman = inputs.stat("friedman_objective").set_index("pose")
    for pose, metrics in load_paper()["friedman"].items():
        if pose == "smallest_posthoc":
            continue
        for metric, values in metrics.items():
            assert frame.loc[(pose, metric), "chi2_paper"] == pytest.approx(values["chi2"])
            best = min(values["ranks"], key=values["ranks"].get)
            assert frame.loc[(pose, metric), "best_paper"] == best
        chi2 = frame.loc[(pose, "objective"), "chi2"]
        assert chi2 == pytest.approx(friedman.loc[pose, "chi2"])
        assert frame.loc[(pose, "objective"), "chi2_diff"] == pytest.approx(
            chi2 - metrics["objective"]["chi2"]
        )
    ranks = _csv(tables_dir, "table-15b")
    row = ranks[(ranks.pose == "home") & (ranks.metric == "time") & (ranks.solver == "JADE")]
    assert row["mean_rank_paper"].item() == pytest.approx(1.0)


def test_mse_and_execution_error(built):
    tables_dir, inputs = built
    mse = _csv(tables_dir, "table-14").set_index("solver")
    runs = inputs.runs
    for pose, values in load_paper()["mse"].items():
        for solver, value in values.items():
            assert mse.loc[solver, f"{pose}_paper"] == pytest.approx(value)
            rows = runs[(runs.pose == pose) & (runs.solver == solver)]
            ours = rows.loc[rows.f_pose.idxmin(), "mse"]
            assert mse.loc[solver, pose] == pytest.approx(ours)
    execution = _csv(tables_dir, "table-16")
    gwo = execution[(execution.pose == "home") & (execution.solver == "GWO")].iloc[0]
    assert gwo.position_mm_paper == pytest.approx(41.17)
    assert math.isnan(execution[execution.solver == "GA"].position_mm_paper.iloc[0])


def test_setup_tables(tables_dir):
    dh = _csv(tables_dir, "table-02")
    assert np.allclose(dh["a_diff"], 0.0) and np.allclose(dh["d_diff"], 0.0)
    poses = _csv(tables_dir, "table-04").set_index("pose")
    assert poses["position_diff"].max() == pytest.approx(0.0, abs=1e-9)  # mm
    assert (poses["rotvec_diff"] < 0.01).all()  # deg: same rotations (half-turn sign aside)
    assert (poses["R_diff"] == "yes").all()
    hyper = _csv(tables_dir, "table-03")
    pso = hyper[(hyper.solver == "PSO") & (hyper.parameter == "c1")].iloc[0]
    assert pso.used_paper == pytest.approx(1.8) and pso.used_diff == pytest.approx(0.0)


def test_hyperparameter_cells_show_flags_words_and_powers_as_printed(built):
    """Table 3 mixes parameters: a flag prints True/False (as its CSV), a word and a number
    stand flush right in one column (no decimal-point padding that words would stick out
    past), and 1e-12 prints as one piece, 1×10⁻¹²."""
    from ikbench.report.tables.setup_tables import hyperparameter_table

    tuning = {"GA": {"boundary": "clip", "pc": 0.922}, "JADE": {"archive": True},
              "ALO": {"fix_sign_quirk": False, "roulette_eps": 1e-12}}  # fmt: skip
    table = hyperparameter_table(dataclasses.replace(built[1], tuning=tuning), "3")
    latex, html = to_latex(table), to_html(table)
    for row in (r"GA & boundary & clip & ", r"GA & pc & 0.922 & 0.85 & 0.85 & 0 \\",
                r"JADE & archive & True & ", r"ALO & fix\_sign\_quirk & False & ",
                r"ALO & roulette\_eps & 1$\times10^{-12}$ & "):  # fmt: skip
        assert row in latex
    assert "makebox" not in latex and "phantom" not in latex
    assert '<td class="key">archive</td><td>True</td>' in html
    assert '<td class="key">roulette_eps</td><td>1×10<sup>−12</sup></td>' in html
    assert '<td class="key">boundary</td><td>clip</td>' in html
    assert format_value(np.bool_(False), "n3") == "False" and format_value(True, "bool") == "yes"
    assert "GWO: a linear 2 → 0;" in table.notes[0]  # the paper's "2 -> 0", as the text writes it


POSE_KEYED = ("table-04", "table-05", "table-06", "table-07", "table-15", "table-15b",
              "table-15c", "table-16", "table-17")  # fmt: skip


@pytest.mark.parametrize("stem", POSE_KEYED)
def test_pose_keys_show_their_display_labels(tables_dir, stem):
    """Tables keyed by pose show the labels of the text, figures and Tables 8-14's titles
    (pose_label); the CSV keeps the config's keys."""
    assert set(_csv(tables_dir, stem)["pose"]) >= {"home", "industrial_painting", "near_singular"}
    html = (tables_dir / f"{stem}.html").read_text()
    tex = (tables_dir / f"{stem}.tex").read_text()
    for key in ("home", "industrial_painting", "near_singular"):
        label = pose_label(key)
        assert f'<td class="key">{label}</td>' in html
        assert f"\n{latex_escape(label)} & " in tex
    assert "industrial_painting" not in html and "industrial\\_painting" not in tex
    assert "near_singular" not in html and "near\\_singular" not in tex


def test_wilcoxon_note_names_the_pose_and_prints_p_as_the_tables_do(tables_dir):
    """The paper's smallest post-hoc result ("near_singular objective, ... p_Holm = 2.07e-3")
    in the note of Table 15c: the pose's label and p in the report's number format."""
    html = (tables_dir / "table-15c.html").read_text()
    assert "its smallest post-hoc result: Near-singularity objective, JADE vs PSO, " in html
    assert "p_Holm = 0.00207." in html and "2.07e-3" not in html


def test_trajectory_notes_hold_for_both_columns(tables_dir):
    """Table 19's note on the first MSE is the paper column's (ours comes from other runs than
    Table 14's), Table 18's says what its yes/no means; both read as capitalised sentences with
    the report's numbers."""
    notes19 = unescape((tables_dir / "table-19.html").read_text()).split('class="notes"><div>')[1]
    assert notes19.startswith(
        "Paper column: Table 19's first MSE equals Table 14's GWO home value; FK of Table 20's "
        "first joint vector gives 5.0×10⁻⁴ instead. The other three rows agree with FK of "
        "Table 20 to within rounding. Ours: the representative run's MSE at each waypoint; its "
        "first row comes from the trajectory runs, not from the home-pose runs of Table 14, so "
        "it need not equal Table 14's GWO home value.<"
    )
    notes18 = unescape((tables_dir / "table-18.html").read_text()).split('class="notes"><div>')[1]
    assert notes18.startswith(
        "Δ of p_d: distance in mm. Δ of R_d: yes when the two matrices agree at the printed "
        "precision (ours are the printed matrices projected onto the nearest rotation). The "
        "paper prints the (3,2) entry of waypoint 3 as 1; -0.9959 makes the matrix a rotation.<"
    )
    assert "gives 5.0$\\times$10$^{-4}$ instead" in (tables_dir / "table-19.tex").read_text()


def test_numbers_in_text_write_e_notation_as_the_tables_do():
    assert numbers_in_text("gives 5.0e-4 instead; p = 2.07e-3.") == (
        "gives 5.0×10⁻⁴ instead; p = 0.00207."
    )
    assert numbers_in_text("tol 1e-08 (1.5E+6), not v2.0e-3 or 1e-3.5") == (
        "tol 1×10⁻⁸ (1.5×10⁶), not v2.0e-3 or 1e-3.5"
    )
    assert numbers_in_text("3e-4", "latex") == r"3$\times10^{-4}$"


def test_second_forward_kinematics_is_independent_and_agrees(ur3, config):
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        assert np.abs(poe_fk(config["robot"]["dh"], q) - ur3.fk(q)).max() < 1e-12


def test_html_and_latex_fragments(tables_dir):
    for stem in table_stems():
        number = stem.removeprefix("table-").lstrip("0")
        html = (tables_dir / f"{stem}.html").read_text()
        tex = (tables_dir / f"{stem}.tex").read_text()
        assert f'id="table-{number}"' in html
        assert all(rule in tex for rule in (r"\toprule", r"\midrule", r"\bottomrule"))
        assert f"\\label{{table-{number}}}" in tex
        assert not any(ord(ch) > 127 for ch in tex), stem  # pdflatex-safe
        assert "?" not in tex, stem  # no symbol folded away (10⁻³⁰⁰ once set as 10?300)


def test_missing_solver_two_runs_and_zero_variance_render(tmp_path, config):
    paths = write_synthetic_results(tmp_path / "seed", config, n_runs=2)
    runs = pd.read_parquet(paths["runs"])
    runs = runs[runs.solver != "ALO"].copy()  # a solver missing
    runs.loc[runs.solver == "GA", "f_pose"] = 0.25  # zero variance
    runs.loc[runs.solver == "GA", "time_s"] = 1.0
    tables_dir, inputs = _build(tmp_path, config, runs)
    summary = _csv(tables_dir, "table-08").set_index("solver")
    assert "ALO" in summary.index and math.isnan(summary.loc["ALO", "mean"])
    assert summary.loc["ALO", "mean_paper"] == pytest.approx(0.652)
    html = (tables_dir / "table-08.html").read_text()
    assert "—" in html and "no value" in html  # the dash and its footnote
    normality = _csv(tables_dir, "table-05")
    assert normality[normality.solver == "GA"]["flag"].isin(["too_few", "constant"]).all()
    for table in build_tables(inputs):
        to_html(table)
        to_latex(table)


def test_registry_numbers_stems_and_summary_tables():
    numbers = [spec.number for spec in TABLES]
    assert numbers == [str(n) for n in range(2, 15)] + ["15", "15b", "15c", "16", "17", "18",
                                                        "19", "20"]  # fmt: skip
    assert table_spec("8").stem == "table-08" and table_spec("15b").stem == "table-15b"
    assert summary_numbers() == {"home": "8", "industrial_painting": "10", "near_singular": "12"}
    assert [table_spec(n).pose for n in ("8", "9", "12", "13", "14")] == [
        "home",
        "home",
        "near_singular",
        "near_singular",
        None,
    ]
    with pytest.raises(KeyError, match="'21'"):
        table_spec("21")


def test_report_outline_shows_every_table_and_figure_once():
    check_outline(OUTLINE)
    broken = [(title, [e for e in entries if e != "t:15b"]) for title, entries in OUTLINE]
    broken.append(("Extra", ["t:99", "f:fig-cd"]))
    match = r"missing \['t:15b'\], unknown \['t:99'\], twice \['f:fig-cd'\]"
    with pytest.raises(ValueError, match=match):
        check_outline(broken)


def test_empty_inputs_still_render(config):
    inputs = load_inputs(config, None)
    tables = build_tables(inputs)
    assert [t.stem for t in tables] == table_stems()
    for table in tables:
        assert table.id in to_html(table)


def test_compare_keeps_one_sided_rows():
    ours = pd.DataFrame({"solver": ["A", "B"], "x": [1.0, 2.0]})
    paper = pd.DataFrame({"solver": ["B", "C"], "x": [1.5, 3.0]})
    frame, columns = compare(ours, paper, [Key("solver", "S")], [Metric("x", "x")],
                             {"solver": ["C", "B", "A"]})  # fmt: skip
    assert list(frame.solver) == ["C", "B", "A"]
    assert frame.set_index("solver").loc["B", "x_diff"] == pytest.approx(0.5)
    assert math.isnan(frame.set_index("solver").loc["A", "x_paper"])
    assert [c.role for c in columns] == ["key", "ours", "paper", "diff"]


def test_number_formats():
    assert format_value(float("nan"), "n3") == "—"
    assert format_value(None, "n3", "latex") == "---"
    assert format_value(0.0, "p") == "< 10⁻³⁰⁰"
    assert format_value(2.19e-7, "e2") == "2.19×10⁻⁷"
    assert format_value(2.19e-7, "n3", "latex") == r"2.19$\times10^{-7}$"
    assert format_value(-0.25, "n3") == "−0.250"
    assert format_value(0.125, "pct") == "12.5%"
    assert format_value(1.0, "pct") == "100%"
    assert format_value(0.51, "pct") == "51.0%"
    assert format_value(0.05, "g3") == "0.05"
    assert format_value(3.0, "d", "latex") == "3"


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (1.2e-16, "1.20×10⁻¹⁶"),  # an f_pose at the floating-point floor is not 0.000
        (-3.456e-33, "−3.46×10⁻³³"),
        (9.9949e-4, "9.99×10⁻⁴"),  # below 1e-3: scientific
        (9.9996e-4, "0.00100"),  # rounds up to 1e-3: fixed
        (0.0234567, "0.0235"),
        (0.5, "0.500"),
        (1234.56, "1235"),  # no digits dropped left of the point
        (15000.3, "15000"),
        (999999.7, "1.00×10⁶"),
        (0.0, "0"),
        (float("inf"), "∞"),
        (-12.34567e-13, "−1.23×10⁻¹²"),
    ],
)
def test_format_number_significant_digits_by_magnitude(value, text):
    assert format_number(value, 3) == text


def test_format_number_targets_and_exponent_slot():
    assert format_number(1.2e-16, 2, "html") == "1.2×10<sup>−16</sup>"
    assert format_number(1.2e-16, 2, "mpl") == r"$1.2\times10^{-16}$"
    assert format_number(-1.2e-16, 2, "latex") == r"$-$1.2$\times10^{-16}$"
    # a column aligned on the exponent: every cell carries a power-of-ten box of one width,
    # room for '×10' and an exponent of 3 characters
    html_em, latex_em = 2.2 + 3 * 0.5, 1.8 + 3 * 0.42
    assert format_number(1.2e-16, 2, "html", exp_slot=3) == (
        f'1.2<span class="x10" style="min-width:{html_em:.2f}em">×10<sup>−16</sup></span>'
    )
    assert format_number(0.25, 2, "html", exp_slot=3) == (
        f'0.25<span class="x10" style="min-width:{html_em:.2f}em"></span>'
    )
    assert format_number(0.25, 2, "latex", exp_slot=3) == f"0.25\\makebox[{latex_em:.2f}em][l]{{}}"
    assert exponent_chars([1e-16, 0.5, 2e-300]) == 4  # '-300'
    assert exponent_chars([0.5, float("nan"), "x"]) == 0
    assert format_number(1e-4, 1, strip=True) == "1×10⁻⁴"
    assert format_number(1.29767e-12, 6) == "1.30×10⁻¹²"  # a power of ten keeps 3 digits
    assert format_number(-89.07451, 6) == "−89.0745"
    with pytest.raises(ValueError, match="unknown format target 'rtf'"):
        format_number(1.0, 3, "rtf")
    with pytest.raises(ValueError, match="unknown format code 'x3'"):
        format_value(1.0, "x3")


def test_fraction_slot_pads_to_one_decimal_point():
    """With frac_slot k a number has k characters after its decimal point (invisible digits
    added: figure spaces in HTML, \\phantom in LaTeX; a punctuation space or phantom point for
    a number without one), set after the power-of-ten box so that a mantissa keeps its ×10ᵏ."""
    assert fraction_chars([1.4e-3, 0.796, 12.3, float("nan"), "x"], "n3") == 5  # '0.00140'
    assert fraction_chars([2.5e-7, 12.3], "n3") == 2  # the mantissa '2.50'
    assert fraction_chars([100.0, 0.0, 1e6], "n3") == 2  # '1.00×10⁶': its mantissa
    box = '<span class="x10" style="min-width:3.20em">'
    assert format_number(12.0, 3, "html", exp_slot=2, frac_slot=4) == (
        f"12.0{box}</span>\u2007\u2007\u2007"
    )
    assert format_number(3e-5, 3, "html", exp_slot=2, frac_slot=4) == (
        f"3.00{box}×10<sup>−5</sup></span>\u2007\u2007"
    )
    assert format_number(0.0, 3, "html", frac_slot=2) == "0\u2008\u2007\u2007"
    assert format_number(100.0, 3, "latex", frac_slot=2) == r"100\phantom{.00}"
    assert format_number(-2.48e-4, 3, "latex", exp_slot=1, frac_slot=5) == (
        r"$-$2.48\makebox[2.22em][l]{$\times10^{-4}$}\phantom{000}"
    )
    assert format_number(0.0625, 3, "latex", frac_slot=4) == "0.0625"  # nothing missing
    assert format_number(0.25, 3, "text", frac_slot=4) == "0.250"  # text is never padded


def test_a_column_with_a_power_of_ten_lines_up_on_the_decimal_point():
    """Plain and scientific cells of one column: the same number of characters after the
    point (digits, the same-width power-of-ten box, then invisible digits): the power of ten
    follows its mantissa; a column without a power of ten is left as it was."""
    frame = pd.DataFrame({"s": ["A", "B", "C", "D"], "x": [8.83e-4, 0.796, 32.3, 0.00140],
                          "y": [0.796, 32.3, 0.0014, 1.0]})  # fmt: skip
    table = Table("99", "t", frame, [Column("s", "S", "key"), Column("x", "x", "ours", "n3"),
                                     Column("y", "y", "ours", "n3")])  # fmt: skip
    html = to_html(table)
    box = '<span class="x10" style="min-width:3.20em">'
    assert f"<td>8.83{box}×10<sup>−4</sup></span>\u2007\u2007\u2007</td>" in html
    assert f"<td>0.796{box}</span>\u2007\u2007</td>" in html
    assert f"<td>32.3{box}</span>\u2007\u2007\u2007\u2007</td>" in html
    assert f"<td>0.00140{box}</span></td>" in html
    assert "<td>0.796</td>" in html and "<td>32.3</td>" in html  # column y: no power of ten
    latex = to_latex(table)
    assert r"& 8.83\makebox[2.64em][l]{$\times10^{-4}$}\phantom{000} &" in latex
    assert r"& 32.3\makebox[2.64em][l]{}\phantom{0000} &" in latex


def test_vector_and_scientific_detection():
    vector = format_value([0.2954, -1e-17, -0.11, 0.0], "vec4")
    assert vector == "(0.2954, −1.00×10⁻¹⁷, −0.1100, 0.0000)"
    assert is_scientific(1e-16) and is_scientific(2e6)
    assert not is_scientific(0.0) and not is_scientific(0.5) and not is_scientific("1e-16")
    assert not is_scientific(float("nan"))


def test_exponent_aligned_column_in_html_and_latex():
    table = Table("99", "t", pd.DataFrame({"s": ["A", "B"], "x": [1e-16, 0.25], "y": [1.0, 2.0]}),
                  [Column("s", "S", "key"), Column("x", "x", "ours", "n2"),
                   Column("y", "y", "ours", "n2")])  # fmt: skip
    html = to_html(table)
    box = f'<span class="x10" style="min-width:{2.2 + 3 * 0.5:.2f}em">'
    assert f"<td>1.0{box}×10<sup>−16</sup></span>\u2007</td>" in html  # on 0.25's point
    assert f"<td>0.25{box}</span></td>" in html
    assert "<td>1.0</td>" in html  # a column without powers of ten has no slot
    assert f"0.25\\makebox[{1.8 + 3 * 0.42:.2f}em][l]{{}}" in to_latex(table)  # '−16'
    assert latex_escape("f_pose ≤ 1 & 50%") == r"f\_pose $\le$ 1 \& 50\%"
    assert (
        latex_escape("p < 10⁻³⁰⁰, χ² 2·10³") == r"p $<$ 10$^{-300}$, $\chi$$^{2}$ 2$\cdot$10$^{3}$"
    )


def test_latex_escape_sets_straight_quotes_as_opening_and_closing():
    """pdflatex sets a straight " or ' as a closing quote on both sides (”paper”): an opening
    one (after a space, a bracket or at the start) becomes `` or `, an apostrophe stays '."""
    assert latex_escape('the "paper" ("wilcox")') == "the ``paper'' (``wilcox'')"
    assert latex_escape("'yes' or 'ok'; it's") == "`yes' or `ok'; it's"
    assert latex_escape('10⁻³ "x"') == "10$^{-3}$ ``x''"


def test_interval_and_wrapped_columns_render_exactly():
    """The discrepancy section's kinds of column: a wrapped label with a detail line under it
    and an estimate with its interval, as HTML and LaTeX cells; a wrapped column counts its set
    width, and a table of few rows can be made a longtable."""
    from ikbench.rendering.table_output import TABCOLSEP_EM, estimated_width_em

    frame = pd.DataFrame({"name": ["A long label", "B"], "where": ["Eq. 20", None],
                          "v": [-0.0491, float("nan")], "lo": [-0.0704, 0.1],
                          "hi": [2.5e-4, 0.9]})  # fmt: skip
    columns = [Column("name", "variant", "key", wrap_em=10, detail="where"),
               Column("v", "Δ", fmt="n3", interval=("lo", "hi"))]  # fmt: skip
    table = Table("D9", "t", frame, columns)
    html = to_html(table)
    wrap = '<td class="key wrap" style="min-width:10em">'
    assert (f"{wrap}A long label<br><small>Eq. 20</small></td>"
            "<td>−0.0491 [−0.0704, 2.50×10<sup>−4</sup>]</td>") in html  # fmt: skip
    assert f"{wrap}B</td><td>—</td>" in html  # no detail, no value: the dash, no interval
    assert '<tr><th class="key wrap">variant</th><th>Δ</th></tr>' in html
    latex = to_latex(table)
    assert r"\begin{tabular}{>{\raggedright\arraybackslash}p{10em}r}" in latex
    assert (r"A long label\newline{\footnotesize Eq. 20} & "
            r"$-$0.0491 [$-$0.0704, 2.50$\times10^{-4}$] \\") in latex  # fmt: skip
    assert "\nB & --- \\\\\n" in latex and "longtable" not in latex
    text = "-0.0491 [-0.0704, 2.5010-4]"  # the widest LaTeX cell without its markup
    assert estimated_width_em(table) == pytest.approx(
        10 + 0.5 * len(text) + 2 * 2 * TABCOLSEP_EM)  # fmt: skip
    long = to_latex(Table("D9", "t", frame, columns, long_table=True))
    assert r"\begin{longtable}{>{\raggedright\arraybackslash}p{10em}r}" in long
    with pytest.raises(ValueError, match="'name': a detail line needs a wrapped column"):
        Column("name", "variant", "key", detail="where")


def test_every_builder_serves_a_catalog_entry_and_every_entry_has_one():
    """The registry's builders are keyed by the catalog's numbers (per-pose tables by kind):
    none left over, none missing, and the per-pose tables count from 8 and 9 by two."""
    from ikbench.report.tables.table_catalog import CATALOG
    from ikbench.report.tables.table_registry import BUILDERS

    assert {e.kind or e.number for e in CATALOG} == set(BUILDERS)
    assert [(s.number, s.pose, s.builder) for s in TABLES] == [
        (e.number, e.pose, BUILDERS[e.kind or e.number]) for e in CATALOG
    ]
    per_pose = [(e.number, e.kind) for e in CATALOG if e.pose]
    assert per_pose == [("8", "summary"), ("9", "best_joints"), ("10", "summary"),
                        ("11", "best_joints"), ("12", "summary"),
                        ("13", "best_joints")]  # fmt: skip
