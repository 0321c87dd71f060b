"""Table 15 and its companions: Friedman tests, mean ranks and Holm-corrected Wilcoxon pairs."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.paper.numbers import caption, load_paper, pose_label
from ikbench.rendering.formatting import format_value, numbers_in_text
from ikbench.rendering.table_model import Table
from ikbench.report.inputs import Inputs
from ikbench.report.tables.compare import POSE, Key, Metric, compare

__all__ = ["friedman_table", "mean_rank_table", "wilcoxon_table", "rank_order", "METRICS"]

METRICS = {"objective": "f_pose", "time": "time_s"}


def rank_order(ranks: pd.DataFrame) -> list[str]:
    """Solvers by increasing mean rank (NaN last; ties by name)."""
    finite = ranks.dropna(subset=["mean_rank"])
    return list(finite.sort_values(["mean_rank", "solver"], kind="stable")["solver"])


def _order_text(ranks: pd.DataFrame) -> str:
    ordered = ranks.dropna(subset=["mean_rank"]).sort_values(["mean_rank", "solver"])
    pairs = zip(ordered["solver"], ordered["mean_rank"], strict=True)
    return ", ".join(f"{s} ({format_value(r, 'n3')})" for s, r in pairs)


def _our_friedman(inputs: Inputs) -> pd.DataFrame:
    records = []
    for metric in METRICS:
        friedman = inputs.stat(f"friedman_{metric}")
        ranks = inputs.stat(f"ranks_{metric}")
        pairs = inputs.stat(f"wilcoxon_{metric}")
        for _, row in friedman.iterrows():
            pose_ranks = ranks[ranks["pose"] == row["pose"]] if not ranks.empty else ranks
            pose_pairs = pairs[pairs["pose"] == row["pose"]] if not pairs.empty else pairs
            order = rank_order(pose_ranks) if not pose_ranks.empty else []
            n_pairs = len(pose_pairs)
            significant = int(pose_pairs["significant"].sum()) if n_pairs else np.nan
            records.append(
                {"pose": row["pose"], "metric": metric, "chi2": row["chi2"], "df": row["df"],
                 "p": row["p"], "kendall_w": row["kendall_w"], "nemenyi_cd": row["nemenyi_cd"],
                 "n_blocks": row["n_blocks"], "best": order[0] if order else np.nan,
                 "order": _order_text(pose_ranks) if order else np.nan,
                 "order_names": " ".join(order) if order else np.nan,
                 "significant_pairs": significant, "pairs": n_pairs if n_pairs else np.nan}
            )  # fmt: skip
    return pd.DataFrame(records)


def _paper_friedman() -> pd.DataFrame:
    records = []
    pairs = load_paper()["report"]["wilcoxon_pairs_significant"]
    for pose, metrics in load_paper()["friedman"].items():
        if pose == "smallest_posthoc":
            continue
        for metric, values in metrics.items():
            ranks = pd.DataFrame(
                {"solver": list(values["ranks"]), "mean_rank": list(values["ranks"].values())}
            )
            order = rank_order(ranks)
            records.append(
                {"pose": pose, "metric": metric, "chi2": values["chi2"], "df": len(order) - 1,
                 "p": values["p"], "best": order[0], "order": _order_text(ranks),
                 "order_names": " ".join(order), "significant_pairs": pairs}
            )  # fmt: skip
    return pd.DataFrame(records)


def friedman_table(inputs: Inputs, number: str) -> Table:
    """Table 15: Friedman chi2, df, p, Kendall's W, Nemenyi CD, the mean-rank order and the
    number of Holm-significant Wilcoxon pairs, for the objective and for time, per pose."""
    ours = _our_friedman(inputs)
    if ours.empty:
        ours = pd.DataFrame(columns=["pose", "metric"])
    metrics = [
        Metric("n_blocks", "paired runs", "d", paper=False),
        Metric("chi2", "χ²", "n3"),
        Metric("df", "df", "d", diff=None),
        Metric("p", "p", "p", diff=None),
        Metric("kendall_w", "Kendall W", "n3", paper=False),
        Metric("nemenyi_cd", "Nemenyi CD", "n3", paper=False),
        Metric("best", "best rank", "s", diff="same"),
        Metric("order_names", "same order", "s", paper=True, diff="same"),
        Metric("significant_pairs", "significant pairs", "d"),
    ]
    keys = [POSE, Key("metric", "Metric")]
    orders = {"pose": inputs.pose_rows(), "metric": list(METRICS)}
    frame, columns = compare(ours, _paper_friedman(), keys, metrics, orders)
    # the order itself is shown by Table 15b; here only whether it agrees
    columns = [c for c in columns if c.key not in ("order_names", "order_names_paper")]
    alpha = (
        inputs.stat("friedman_objective")["alpha"].iloc[0]
        if len(inputs.stat("friedman_objective"))
        else np.nan
    )
    return Table(
        number,
        "Friedman tests per pose for the objective f_pose and for time (runs as blocks), with "
        "Kendall's W, the Nemenyi critical difference and the Holm-significant Wilcoxon pairs.",
        frame,
        columns,
        notes=[
            f"Significance at α = {format_value(alpha, 'g3')}. 'same order': whether our full "
            "mean-rank order "
            "equals the paper's (Table 15b lists both). 'significant pairs': pairwise Wilcoxon "
            "signed-rank tests with Holm correction within the pose and metric."
        ],
        paper_caption=caption("table", number),
        parts=[
            ("The Friedman test.", ["paired runs", "χ²", "df", "p", "Kendall W", "Nemenyi CD"]),
            ("Its verdicts.", ["best rank", "same order", "significant pairs"]),
        ],
    )


def _by_metric(inputs: Inputs, prefix: str) -> pd.DataFrame | None:
    """The statistics tables <prefix>_<metric> of every metric stacked, with a metric column
    (None when there are none)."""
    frames = [inputs.stat(f"{prefix}_{m}").assign(metric=m) for m in METRICS]
    frames = [f for f in frames if not f.empty]
    return pd.concat(frames, ignore_index=True) if frames else None


def mean_rank_table(inputs: Inputs, number: str) -> Table:
    """Table 15b: the mean rank of every solver, ours beside the paper's."""
    columns = ["pose", "metric", "solver", "mean_rank"]
    ranks = _by_metric(inputs, "ranks")
    ours = ranks[columns] if ranks is not None else pd.DataFrame(columns=columns)
    paper = pd.DataFrame(
        [{"pose": pose, "metric": metric, "solver": solver, "mean_rank": rank}
         for pose, metrics in load_paper()["friedman"].items() if pose != "smallest_posthoc"
         for metric, values in metrics.items() for solver, rank in values["ranks"].items()]
    )  # fmt: skip
    keys = [POSE, Key("metric", "Metric"), Key("solver", "Solver")]
    orders = {"pose": inputs.pose_rows(), "metric": list(METRICS), "solver": inputs.solver_rows()}
    frame, columns = compare(ours, paper, keys, [Metric("mean_rank", "Mean rank", "n3")], orders)
    return Table(
        number,
        "Mean Friedman rank of each solver (rank 1 = lowest value = best), per pose and metric.",
        frame,
        columns,
        paper_caption=caption("table", 15),
    )


def _smallest_posthoc(text: str) -> str:
    """The paper's "near_singular objective, JADE vs PSO, p_Holm = 2.07e-3" as the tables
    print it: the pose's label and the p-value in the report's number format."""
    pose, _, rest = text.partition(" ")
    return f"{pose_label(pose)} {numbers_in_text(rest)}" if text else ""


def wilcoxon_table(inputs: Inputs, number: str) -> Table:
    """Table 15c: every pairwise Wilcoxon signed-rank test, Holm-adjusted p and verdict."""
    columns = ["pose", "metric", "pair", "median_diff", "p_raw", "p_holm", "significant", "flag"]
    ours = _by_metric(inputs, "wilcoxon")
    if ours is not None:
        ours["pair"] = ours["solver_a"] + " vs " + ours["solver_b"]
        ours["significant"] = ours["significant"].map({True: "yes", False: "no"})
        ours = ours[columns]
    else:
        ours = pd.DataFrame(columns=columns)
    smallest = _smallest_posthoc(load_paper()["friedman"].get("smallest_posthoc", ""))
    metrics = [
        Metric("median_diff", "median difference", "n3", paper=False),
        Metric("p_raw", "p", "p", paper=False),
        Metric("p_holm", "Holm p", "p", paper=False),
        Metric("significant", "significant", "s", paper=False),
        Metric("flag", "flag", "s", paper=False),
    ]
    keys = [POSE, Key("metric", "Metric"), Key("pair", "Pair")]
    orders = {"pose": inputs.pose_rows(), "metric": list(METRICS)}
    frame, cols = compare(ours, None, keys, metrics, orders)
    zero = inputs.stat("wilcoxon_objective")
    zero_method = zero["zero_method"].iloc[0] if len(zero) and "zero_method" in zero else ""
    return Table(
        number,
        "Pairwise Wilcoxon signed-rank tests (paired by run), Holm-corrected within each pose "
        "and metric.",
        frame,
        cols,
        notes=[
            f"zero_method = '{zero_method}'. median difference: median of (first − second) over "
            f"the paired runs. The paper reports every pair significant; its smallest post-hoc "
            f"result: {smallest}."
        ],
        paper_caption=caption("table", 15),
    )
