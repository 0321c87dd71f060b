"""Tables 5 and 6: normality per solver and pose, Levene's test per pose."""

from __future__ import annotations

import pandas as pd

from ikbench.paper.numbers import caption, load_paper, paper_number
from ikbench.rendering.formatting import format_value
from ikbench.rendering.table_model import Table
from ikbench.report.inputs import Inputs
from ikbench.report.tables.compare import POSE, Key, Metric, compare

__all__ = ["normality_table", "levene_table"]

ALPHA_NOTE = "Verdicts at α = {alpha}: normality is rejected if either p-value is below α."


def _alpha(inputs: Inputs) -> float:
    """The significance level of the verdicts: config statistics.alpha (the stats job's)."""
    return float(inputs.config["statistics"]["alpha"])


def normality_table(inputs: Inputs, number: str) -> Table:
    """Table 5: Shapiro-Wilk and Anderson-Darling p-values of f_pose, and the verdict."""
    ours = inputs.stat("normality")
    columns = ["pose", "solver", "n", "shapiro_p", "ad_p", "verdict", "flag"]
    ours = ours[columns] if not ours.empty else pd.DataFrame(columns=columns)
    paper = pd.DataFrame(
        [{"pose": pose, "solver": solver, "shapiro_p": paper_number(v[0]),
          "ad_p": paper_number(v[1]), "verdict": v[2]}
         for pose, rows in load_paper()["normality"].items() for solver, v in rows.items()]
    )  # fmt: skip
    metrics = [
        Metric("n", "n", "d", paper=False),
        Metric("shapiro_p", "Shapiro-Wilk p", "p", diff=None),
        Metric("ad_p", "Anderson-Darling p", "p", diff=None),
        Metric("verdict", "Normality", "s", diff="same"),
        Metric("flag", "flag", "s", paper=False),
    ]
    keys = [POSE, Key("solver", "Solver")]
    orders = {"pose": inputs.pose_rows(), "solver": inputs.solver_rows()}
    frame, cols = compare(ours, paper, keys, metrics, orders)
    notes = [
        ALPHA_NOTE.format(alpha=format_value(_alpha(inputs), "g3")),
        "Δ of the verdict: 'yes' if ours equals the paper's. A p-value that underflows to zero "
        f"shows as {format_value(0.0, 'p', 'text')}, as the paper prints its own. flag: 'ok', "
        "or why a test could not run (too_few, constant).",
    ]
    return Table(
        number,
        "Normality of the objective f_pose per solver and pose (Shapiro-Wilk, Anderson-Darling "
        f"with Stephens' p-value) over {_runs_text(inputs)}.",
        frame,
        cols,
        notes=notes,
        paper_caption=caption("table", number),
    )


def _runs_text(inputs: Inputs) -> str:
    """'N runs per solver and pose' from the runs (min-max if they differ)."""
    if inputs.runs.empty:
        return "the runs"
    counts = inputs.runs.groupby(["pose", "solver"]).size()
    low, high = int(counts.min()), int(counts.max())
    return f"{low} runs per solver and pose" if low == high else f"{low}-{high} runs per solver"


def levene_table(inputs: Inputs, number: str) -> Table:
    """Table 6: Levene's test (median centre) of equal variances across solvers, per pose."""
    ours = inputs.stat("levene")
    columns = ["pose", "k", "statistic", "p", "verdict", "flag"]
    ours = ours[columns] if not ours.empty else pd.DataFrame(columns=columns)
    alpha = _alpha(inputs)
    paper = pd.DataFrame(
        [{"pose": pose, "statistic": paper_number(v[0]), "p": paper_number(v[1]),
          "verdict": "rejected" if paper_number(v[1]) < alpha else "not rejected"}
         for pose, v in load_paper()["levene_median"].items()]
    )  # fmt: skip
    metrics = [
        Metric("k", "solvers", "d", paper=False),
        Metric("statistic", "Levene statistic", "n3"),
        Metric("p", "p", "p", diff=None),
        Metric("verdict", "Equal variances", "s", diff="same"),
        Metric("flag", "flag", "s", paper=False),
    ]
    frame, cols = compare(ours, paper, [POSE], metrics, {"pose": inputs.pose_rows()})
    return Table(
        number,
        "Levene's test (median centre, Brown-Forsythe) of equal variances of f_pose across "
        "solvers, per pose.",
        frame,
        cols,
        notes=[
            f"Verdict at α = {format_value(alpha, 'g3')} (the paper's verdict is read off "
            "its p-value)."
        ],  # fmt: skip
        paper_caption=caption("table", number),
    )
