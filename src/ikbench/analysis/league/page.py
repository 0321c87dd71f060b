"""The league page report/league.html (self-contained) and its tables and figure.

Writes, into ``out_dir``: league_table.csv, goal.csv, friedman.csv, ranks.csv, wilcoxon.csv and
league_ecdf.png (success-versus-time ECDFs of the random queries, log time axis, the time limit
marked); then the HTML page (jinja2 template ``league.html.j2``) with the protocol, the caveat
that times depend on the machine, the goal check against TRAC-IK, the tables and the figure
(rule league_page: :mod:`ikbench.jobs.league_page`).
"""

from __future__ import annotations

import base64
import os
from collections.abc import Mapping
from pathlib import Path

import jinja2
import numpy as np
import pandas as pd

from ikbench.analysis.formatting import format_value
from ikbench.analysis.league import summary
from ikbench.runs.atomic import atomic_output, write_csv, write_text_atomic

# The template this module renders (its includes follow; ikbench.setup.code_inputs).
TEMPLATES = ("league.html.j2",)

__all__ = ["REFERENCE", "GOAL_RATE", "ecdf_figure", "league_ecdf", "write_league"]

REFERENCE = "TRAC-IK"
FLOOR = "Analytic"  # the closed form: the floor, not a contender for the goal
GOAL_RATE = 0.999

_METAHEURISTICS = ("PSO", "GWO", "GA", "JADE", "ALO")
_TABLE_FORMATS = {
    "queries": "d", "success_rate": "pct", "queries_per_s": "g3", "time_mean_ms": "g3",
    "time_median_ms": "g3", "time_p99_ms": "g3", "search_median_ms": "g3",
    "evaluations_mean": "g4", "position_error_median_m": "e2",
    "orientation_error_median_rad": "e2", "success_rate_random": "pct", "median_ms": "g3",
    "reference_median_ms": "g3", "meets_goal": "bool", "misses": "d", "chi2": "g4", "p": "p",
    "p_raw": "p", "p_holm": "p", "kendall_w": "f3", "mean_rank": "f2", "significant": "bool",
    "median_diff": "e2", "n_blocks": "d", "k": "d", "statistic": "g4",
}  # fmt: skip


def league_ecdf(runs: pd.DataFrame, solvers: list[str], time_limit: float):
    """The figure (matplotlib Figure): fraction of random queries solved within t, one line
    per solver, the time limit marked."""
    from ikbench.analysis.figures.style import plt, solver_color

    times = np.geomspace(1e-5, 4.0 * time_limit, 400)
    fig, ax = plt.subplots(figsize=(9.0, 5.2))
    for solver in solvers:
        fraction = summary.success_ecdf(runs, solver, times)
        if np.all(np.isnan(fraction)):
            continue
        style = "--" if solver.endswith("+LM") else ":" if solver in _METAHEURISTICS else "-"
        ax.step(times * 1e3, fraction, where="post", color=solver_color(solver),
                linestyle=style, label=solver, linewidth=1.6)  # fmt: skip
    ax.axvline(time_limit * 1e3, color="0.4", linewidth=0.8)
    ax.text(time_limit * 1e3, 0.02, " time limit", color="0.3", fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel("time per query t (ms)")
    ax.set_ylabel("fraction of random queries solved within t")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8, frameon=False)
    fig.tight_layout()  # the legend right of the axes inside the figure, not cut by its edge
    return fig


def ecdf_figure(runs: pd.DataFrame, solvers: list[str], time_limit: float, path: Path) -> None:
    """:func:`league_ecdf` to a PNG at path."""
    from ikbench.analysis.figures.style import plt

    fig = league_ecdf(runs, solvers, time_limit)
    with atomic_output(path) as tmp:
        fig.savefig(tmp, dpi=130, bbox_inches="tight", format="png")
    plt.close(fig)


def _format(column: str, value) -> str:
    if column in _TABLE_FORMATS:
        return _TABLE_FORMATS[column]
    if column.startswith("success"):
        return "pct"
    return "g4" if isinstance(value, float | np.floating) else "s"


def _html_table(frame: pd.DataFrame, caption: str, labels: Mapping[str, str], name: str) -> str:
    """An HTML table of ``frame`` with the project's cell formats, id ``table-league-<name>``."""
    head = "".join(f"<th>{labels.get(c, c)}</th>" for c in frame.columns)
    body = []
    for row in frame.itertuples(index=False):
        cells = [format_value(v, _format(c, v), "html")
                 for c, v in zip(frame.columns, row, strict=True)]  # fmt: skip
        body.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    return (f'<table class="report-table" id="table-league-{name}"><caption>{caption}</caption>'
            f"<thead><tr>{head}</tr>"
            f"</thead><tbody>{''.join(body)}</tbody></table>")  # fmt: skip


LABELS = {
    "solver": "solver", "queries": "queries", "success_rate": "success",
    "time_mean_ms": "mean call ms", "time_median_ms": "median call ms",
    "time_p99_ms": "p99 call ms", "search_median_ms": "median search ms",
    "queries_per_s": "queries/s (one core)",
    "evaluations_mean": "mean evaluations", "position_error_median_m": "median pos. error (m)",
    "orientation_error_median_rad": "median orient. error (rad)", "stops": "stop reasons",
    "success_paper": "success paper poses", "success_workspace": "success workspace",
    "success_random": "success random", "median_ms": "median call ms",
    "reference_median_ms": f"{REFERENCE} median call ms", "meets_goal": "meets the goal",
    "misses": "misses",
    "pose": "query family", "solver_a": "solver", "solver_b": "against",
}  # fmt: skip


def _machine(runs: pd.DataFrame) -> str:
    load = runs["load_1min"].to_numpy(dtype=float) if "load_1min" in runs else np.array([])
    text = f"{os.cpu_count()} logical CPUs"
    if load.size and np.isfinite(load).any():
        low, high = np.nanmin(load), np.nanmax(load)
        text += (f"; 1-min load average {format_value(low, 'n2')}-{format_value(high, 'n2')} "
                 "when the shards started")  # fmt: skip
    return text


def _throughput(table: pd.DataFrame) -> dict | None:
    """The reference solver's throughput in this run: queries / s one call at a time on one
    core, and with one process per logical CPU (that times the CPU count); None without it."""
    rows = table[table["solver"] == REFERENCE]
    if rows.empty:
        return None
    per_core = float(rows["queries_per_s"].iloc[0])
    cores = os.cpu_count() or 1
    return {"per_core": format_value(per_core, "g3"), "cores": cores,
            "all_cores": format_value(per_core * cores, "g3")}  # fmt: skip


def write_league(spec: Mapping, runs: pd.DataFrame, out_dir: str, html: str) -> None:
    """Every table, the figure and the page (module docstring)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    solvers = [s for s in spec["solvers"] if s in set(runs["solver"])]
    table = summary.league_table(runs, solvers)
    goal = summary.goal(runs, REFERENCE, GOAL_RATE)
    goal = goal.set_index("solver").reindex([s for s in solvers if s in set(goal["solver"])])
    goal = goal.reset_index()
    tests = summary.paired_tests(runs, spec["alpha"], spec["zero_method"])
    for name, frame in {"league_table": table, "goal": goal, **tests}.items():
        write_csv(frame, out / f"{name}.csv")
    figure = out / "league_ecdf.png"
    ecdf_figure(runs, solvers, spec["time_limit_s"], figure)
    ranks = tests["ranks"].pivot(index="solver", columns="pose", values="mean_rank")
    ranks = ranks.reindex([s for s in solvers if s in ranks.index]).reset_index()
    wilcoxon = tests["wilcoxon"]
    versus = wilcoxon[(wilcoxon["solver_a"] == REFERENCE) | (wilcoxon["solver_b"] == REFERENCE)]
    columns = ["pose", "solver_a", "solver_b", "n_blocks", "median_diff", "p_holm", "significant"]
    friedman_columns = ["pose", "k", "n_blocks", "chi2", "p", "kendall_w", "significant"]
    context = {
        "spec": spec,
        "machine": _machine(runs),
        "reference": REFERENCE,
        "goal_rate": GOAL_RATE,
        "throughput": _throughput(table),
        "met": [
            r.solver
            for r in goal.itertuples()
            if r.meets_goal and r.solver not in (REFERENCE, FLOOR)
        ],  # fmt: skip
        "floor": FLOOR,
        "counts": {s: spec["random_counts"][s] for s in spec["solvers"]},
        "tables": [
            _html_table(
                table.drop(columns="stops"),
                "League table: every query of each solver "
                "(call = wall time of the whole solve call, what a caller waits for; "
                "search = the search alone; ms; a miss counts with the time it used; the stop "
                "reasons are in league_table.csv).",
                LABELS,
                "table",
            ),
            _html_table(
                goal,
                f"The goal on the random queries: success >= "
                f"{format_value(GOAL_RATE, 'pct')} and median call time <= {REFERENCE}'s "
                "median call time (both the whole solve call).",
                LABELS,
                "goal",
            ),
        ],  # fmt: skip
        "figure": base64.b64encode(figure.read_bytes()).decode("ascii"),
        "stats": [
            _html_table(
                tests["friedman"][friedman_columns],
                "Friedman test of the time to "
                "success, blocked by query (a miss ranks below every success).",
                LABELS,
                "friedman",
            ),
            _html_table(
                ranks,
                "Mean rank of the time to success per query family (1 = "
                "fastest solved; a dash: the solver is not in that family).",
                LABELS,
                "ranks",
            ),
            _html_table(
                versus[columns],
                f"Wilcoxon signed-rank tests against {REFERENCE}, "
                "Holm-corrected within each family (median_diff = a - b, s).",
                LABELS,
                "wilcoxon",
            ),
        ],  # fmt: skip
    }
    env = jinja2.Environment(loader=jinja2.PackageLoader("ikbench.analysis.report", "templates"),
                             autoescape=jinja2.select_autoescape(["html"]))  # fmt: skip
    write_text_atomic(env.get_template("league.html.j2").render(**context), html)
