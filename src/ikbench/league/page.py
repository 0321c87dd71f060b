"""The league page report/league.html (self-contained) and its tables and figure.

Writes, into ``out_dir``, every table with a ``robot`` column (each robot's numbers computed on
its own runs): league_table.csv (every query of each solver), robots_table.csv (the random
queries: success, mean / median / p99 call time), goal.csv, published.csv (TRAC-IK's published
numbers beside ours, :mod:`ikbench.league.per_robot`), friedman.csv, ranks.csv,
wilcoxon.csv; and league_ecdf.png (one panel per robot: success-versus-time ECDFs of the random
queries, log time axis, the time limit marked). Then the HTML page (jinja2 template
``league.html.j2``) with the protocol, the caveat that times depend on the machine, the goal
check against TRAC-IK per robot, the tables and the figure (rule league_page: :func:`run`).
"""

from __future__ import annotations

import base64
import os
from collections.abc import Mapping
from pathlib import Path

import jinja2
import numpy as np
import pandas as pd

from ikbench.league import league_stats as summary
from ikbench.league import per_robot as by_robot
from ikbench.league.fastest import GOAL_MEDIAN_RATIO, fastest_table
from ikbench.league.query_shard import CANNOT_LOAD
from ikbench.league.throughput import BATCH
from ikbench.league.unloaded import mark_unloaded, split_unloaded
from ikbench.rendering.formatting import format_value
from ikbench.storage.atomic import atomic_output, write_csv, write_text_atomic
from ikbench.storage.parquet_read import read_parquet

# The template this module renders (its includes follow; ikbench.pipeline.code_inputs).
TEMPLATES = ("league.html.j2",)

__all__ = [
    "REFERENCE", "GOAL_RATE", "EXTERNAL", "contenders", "ecdf_figure", "league_ecdf",
    "league_ecdf_grid", "write_league", "run"]  # fmt: skip

REFERENCE = "TRAC-IK"
FLOOR = "Analytic"  # the closed form: the floor, not a contender for the goal
# other libraries' solvers (the peers of the "who is fastest" table): not ikbench's contenders
EXTERNAL = (REFERENCE, "ikpy", "RTB-LM", "RTB-GN", "RTB-NR", "Pinocchio-CLIK")
GOAL_RATE = 0.999
LEGEND_COLUMNS = 6  # of the ECDF figure's shared legend

_METAHEURISTICS = ("PSO", "GWO", "GA", "JADE", "ALO")
_TABLE_FORMATS = {
    "queries": "d", "success_rate": "pct", "queries_per_s": "g3", "time_mean_ms": "g3",
    "time_median_ms": "g3", "time_p99_ms": "g3", "search_median_ms": "g3",
    "evaluations_mean": "g4", "position_error_median_m": "e2",
    "orientation_error_median_rad": "e2", "success_rate_random": "pct", "median_ms": "g3",
    "reference_median_ms": "g3", "meets_goal": "bool", "misses": "d", "chi2": "g4", "p": "p",
    "p_raw": "p", "p_holm": "p", "kendall_w": "f3", "mean_rank": "f2", "significant": "bool",
    "median_diff": "e2", "n_blocks": "d", "k": "d", "statistic": "g4", "chain": "s",
    "published_success": "pct", "reference_success": "pct", "best_success": "pct",
    "published_mean_ms": "g3", "reference_mean_ms": "g3", "best_mean_ms": "g3",
    "machine_ratio": "g3", "best_to_reference": "g3", "best": "s", "goal_met_by": "s",
    "tracik_per_s": "g3", "tracik_all_per_s": "g3", "tracik_success": "pct",
    "batch_per_s": "g3", "batch_success": "pct", "batch_to_tracik": "g3", "workers": "d",
    "peer": "s", "peer_success": "pct", "peer_median_ms": "g3", "peer_p99_ms": "g3", "ours": "s",
    "ours_success": "pct", "ours_median_ms": "g3", "ours_p99_ms": "g3", "median_ratio": "g3",
    "p99_to_peer_median": "g3", "unloaded_peers": "s",
}  # fmt: skip


def contenders(solvers) -> list[str]:
    """ikbench's own solvers among ``solvers``: not another library's, not the floor."""
    return [s for s in solvers if s not in EXTERNAL and s != FLOOR]


def _ecdf_axes(ax, runs: pd.DataFrame, solvers: list[str], time_limit: float) -> list:
    """Draw each solver's ECDF of its random queries on ``ax``; returns the lines drawn."""
    from ikbench.rendering.figure_style import solver_color

    times = np.geomspace(1e-5, 4.0 * time_limit, 400)
    lines = []
    for solver in solvers:
        fraction = summary.success_ecdf(runs, solver, times)
        if np.all(np.isnan(fraction)):
            continue
        style = "--" if solver.endswith("+LM") else ":" if solver in _METAHEURISTICS else "-"
        (line,) = ax.step(times * 1e3, fraction, where="post", color=solver_color(solver),
                          linestyle=style, label=solver, linewidth=1.6)  # fmt: skip
        lines.append(line)
    ax.axvline(time_limit * 1e3, color="0.4", linewidth=0.8)
    ax.text(time_limit * 1e3, 0.02, " time limit", color="0.3", fontsize=8)
    ax.set_xscale("log")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, which="both", alpha=0.25)
    return lines


def league_ecdf(runs: pd.DataFrame, solvers: list[str], time_limit: float):
    """The figure of one robot's runs (matplotlib Figure): fraction of random queries solved
    within t, one line per solver, the time limit marked."""
    from ikbench.rendering.figure_style import plt

    fig, ax = plt.subplots(figsize=(9.0, 5.2))
    _ecdf_axes(ax, runs, solvers, time_limit)
    ax.set_xlabel("time per query t (ms)")
    ax.set_ylabel("fraction of random queries solved within t")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8, frameon=False)
    fig.tight_layout()  # the legend right of the axes inside the figure, not cut by its edge
    return fig


def league_ecdf_grid(runs: pd.DataFrame, robots: list[str], solvers: list[str],
                     time_limit: float):  # fmt: skip
    """One panel per robot (two columns, shared axes) of :func:`league_ecdf`, one legend of
    every solver drawn below the panels."""
    from ikbench.rendering.figure_style import plt

    columns = 1 if len(robots) == 1 else 2
    rows = -(-len(robots) // columns)
    shown = [s for s in solvers if s in set(runs["solver"])]
    legend_in = 0.25 * -(-len(shown) // LEGEND_COLUMNS) + 0.15  # the legend's band (inch)
    height = 3.1 * rows + legend_in
    fig, axes = plt.subplots(rows, columns, figsize=(5.2 * columns, height), sharex=True,
                             sharey=True, squeeze=False)  # fmt: skip
    handles = {}
    for ax, robot in zip(axes.flat, robots, strict=False):
        for line in _ecdf_axes(ax, runs[runs["robot"] == robot], solvers, time_limit):
            handles.setdefault(line.get_label(), line)
        ax.set_title(robot, fontsize=10)
    flat = list(axes.flat)
    for ax in flat[len(robots) :]:
        ax.set_visible(False)
    for ax in flat[max(0, len(robots) - columns) : len(robots)]:  # each column's lowest panel
        ax.set_xlabel("time per query t (ms)")
        ax.xaxis.set_tick_params(labelbottom=True)
    for ax in axes[:, 0]:
        ax.set_ylabel("solved within t")
    fig.tight_layout(rect=(0.0, legend_in / height, 1.0, 1.0))
    ordered = [handles[s] for s in solvers if s in handles]
    fig.legend(ordered, [h.get_label() for h in ordered], loc="lower center",
               ncol=min(LEGEND_COLUMNS, len(ordered)), fontsize=8, frameon=False)  # fmt: skip
    return fig


def ecdf_figure(runs: pd.DataFrame, robots: list[str], solvers: list[str], time_limit: float,
                path: Path) -> None:  # fmt: skip
    """:func:`league_ecdf_grid` to a PNG at path."""
    from ikbench.rendering.figure_style import plt

    fig = league_ecdf_grid(runs, robots, solvers, time_limit)
    with atomic_output(path) as tmp:
        fig.savefig(tmp, dpi=130, bbox_inches="tight", format="png")
    plt.close(fig)


def _format(column: str, value) -> str:
    if column in _TABLE_FORMATS:
        return _TABLE_FORMATS[column]
    if column.startswith("success"):
        return "pct"
    return "g4" if isinstance(value, float | np.floating) else "s"


def _html_table(frame: pd.DataFrame, caption: str, labels: Mapping[str, str], name: str,
                values: str | None = None) -> str:  # fmt: skip
    """An HTML table of ``frame`` with the project's cell formats (``values``: one format for
    every column but ``robot``, e.g. of a robots x solvers pivot), id ``table-league-<name>``."""
    head = "".join(f"<th>{labels.get(c, c)}</th>" for c in frame.columns)
    body = []
    for row in frame.itertuples(index=False):
        cells = [format_value(v, values if values and c != "robot" else _format(c, v), "html")
                 for c, v in zip(frame.columns, row, strict=True)]  # fmt: skip
        kinds = [' class="cannot-load"' if isinstance(v, str) and v.startswith(CANNOT_LOAD)
                 else "" for v in row]  # fmt: skip
        body.append("<tr>" + "".join(f"<td{k}>{c}</td>" for k, c in zip(kinds, cells, strict=True))
                    + "</tr>")  # fmt: skip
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
    "misses": "misses", "robot": "robot", "chain": "published chain",
    "published_success": f"{REFERENCE} published success",
    "published_mean_ms": f"{REFERENCE} published mean ms",
    "reference_success": f"{REFERENCE} success here",
    "reference_mean_ms": f"{REFERENCE} mean ms here",
    "machine_ratio": "here / published", "best": "best ikbench solver here",
    "best_success": "its success", "best_mean_ms": "its mean ms",
    "best_to_reference": f"its mean / {REFERENCE}'s", "goal_met_by": "goal met by",
    "tracik_per_s": f"{REFERENCE} queries/s, 1 process",
    "tracik_all_per_s": f"{REFERENCE} queries/s, 1 process per core",
    "tracik_success": f"{REFERENCE} success", "batch_per_s": "solve_batch queries/s",
    "batch_success": "solve_batch success", "batch_to_tracik": f"solve_batch / {REFERENCE}",
    "workers": "cores",
    "pose": "query family", "solver_a": "solver", "solver_b": "against",
    "peer": "fastest peer", "peer_success": "its success", "peer_median_ms": "its median ms",
    "peer_p99_ms": "its p99 ms", "ours": "ikbench's best", "ours_success": "its success",
    "ours_median_ms": "its median ms", "ours_p99_ms": "its p99 ms",
    "median_ratio": "median / peer's", "p99_to_peer_median": "p99 / peer's median",
    "unloaded_peers": "peers that cannot load it",
}  # fmt: skip


def _machine(runs: pd.DataFrame) -> str:
    load = runs["load_1min"].to_numpy(dtype=float) if "load_1min" in runs else np.array([])
    text = f"{os.cpu_count()} logical CPUs"
    if load.size and np.isfinite(load).any():
        low, high = np.nanmin(load), np.nanmax(load)
        text += (f"; 1-min load average {format_value(low, 'n2')}-{format_value(high, 'n2')} "
                 "when the shards started")  # fmt: skip
    return text


def _goal_summary(goal: pd.DataFrame, robots: list[str], solvers: list[str]) -> pd.DataFrame:
    """Per robot: the reference's success and median call time and ikbench's solvers that meet
    the goal there (a dash: none)."""
    records = []
    ours = contenders(solvers)
    for robot in robots:
        rows = goal[goal["robot"] == robot]
        reference = rows[rows["solver"] == REFERENCE]
        met = rows[rows["meets_goal"].astype(bool) & rows["solver"].isin(ours)]
        records.append({
            "robot": robot,
            "reference_success": (float(reference["success_rate"].iloc[0])
                                  if len(reference) else np.nan),
            "reference_median_ms": (float(reference["median_ms"].iloc[0])
                                    if len(reference) else np.nan),
            "goal_met_by": ", ".join(met["solver"]) if len(met) else None,
        })  # fmt: skip
    return pd.DataFrame.from_records(records)


def _floor_note(spec: Mapping, runs: pd.DataFrame, robots: list[str]) -> str | None:
    """Which robots have no closed form (their Analytic cells are dashes)."""
    if FLOOR not in spec["solvers"]:
        return None
    without = [r for r in robots if not ((runs["robot"] == r) & (runs["solver"] == FLOOR)).any()]
    return ", ".join(without) if without else None


def throughput_table(throughput: pd.DataFrame, robots: list[str]) -> pd.DataFrame:
    """Per robot (rows of :mod:`ikbench.league.throughput`): queries/s of TRAC-IK one call
    at a time, of TRAC-IK with one process per core and of solve_batch on those cores, their
    success rates, and solve_batch's queries/s as a multiple of TRAC-IK's on all cores."""
    records = []
    for robot in robots:
        rows = throughput[throughput["robot"] == robot]
        if rows.empty:
            continue
        single = rows[(rows["method"] == REFERENCE) & (rows["workers"] == 1)].iloc[0]
        parallel = rows[(rows["method"] == REFERENCE) & (rows["workers"] > 1)]
        parallel = single if parallel.empty else parallel.iloc[0]
        batch = rows[rows["method"] == BATCH].iloc[0]
        records.append({
            "robot": robot, "queries": int(single["queries"]),
            "tracik_per_s": float(single["queries_per_s"]),
            "tracik_all_per_s": float(parallel["queries_per_s"]),
            "tracik_success": float(parallel["success_rate"]),
            "batch_per_s": float(batch["queries_per_s"]),
            "batch_success": float(batch["success_rate"]),
            "batch_to_tracik": float(batch["queries_per_s"]) / float(parallel["queries_per_s"]),
            "workers": int(batch["workers"]),
        })  # fmt: skip
    return pd.DataFrame.from_records(records)


def write_league(spec: Mapping, runs: pd.DataFrame, out_dir: str, html: str,
                 throughput: pd.DataFrame | None = None) -> None:  # fmt: skip
    """Every table, the figure and the page (module docstring); ``throughput``: the rows of
    every robot's throughput job, or None (not measured)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    robots = [r for r in spec["robots"] if r in set(runs["robot"])]
    runs, unloaded = split_unloaded(runs)
    present = set(runs["solver"])
    solvers = [s for s in spec["solvers"] if s in present]
    table = by_robot.per_robot(runs, robots, lambda r: summary.league_table(r, solvers))
    random = by_robot.random_table(runs, robots, solvers)
    peers = [s for s in spec["solvers"] if s in EXTERNAL]
    fastest = fastest_table(random, robots, peers, contenders(solvers), GOAL_RATE, unloaded)

    def robot_goal(r):
        frame = summary.goal(r, REFERENCE, GOAL_RATE).set_index("solver")
        return frame.reindex([s for s in solvers if s in frame.index]).reset_index()

    goal = by_robot.per_robot(runs, robots, robot_goal)
    tests = by_robot.per_robot(
        runs, robots, lambda r: summary.paired_tests(r, spec["alpha"], spec["zero_method"])
    )
    published_data = by_robot.load_published()
    published = by_robot.published_comparison(
        random, published_data["robots"], REFERENCE, contenders(solvers), GOAL_RATE
    )
    frames = {"fastest": fastest, "league_table": table, "robots_table": random, "goal": goal,
              "published": published, **tests}  # fmt: skip
    rates = None if throughput is None else throughput_table(throughput, robots)
    if rates is not None:
        frames["throughput"] = rates
    for name, frame in frames.items():
        write_csv(frame, out / f"{name}.csv")
    figure = out / "league_ecdf.png"
    ecdf_figure(runs, robots, solvers, spec["time_limit_s"], figure)
    wilcoxon = tests["wilcoxon"]
    versus = wilcoxon[(wilcoxon["solver_a"] == REFERENCE) | (wilcoxon["solver_b"] == REFERENCE)]
    columns = ["robot", "pose", "solver_a", "solver_b", "n_blocks", "median_diff", "p_holm",
               "significant"]  # fmt: skip
    friedman_columns = ["robot", "pose", "k", "n_blocks", "chi2", "p", "kendall_w", "significant"]
    success = random.assign(success_pct=100.0 * random["success_rate"])
    goal_summary = _goal_summary(goal, robots, solvers)

    def wide(frame, value):  # robots x solvers, a "cannot load" reason where one stands
        marked = mark_unloaded(by_robot.pivot(frame, value, robots, solvers), unloaded)
        return marked[["robot", *(s for s in spec["solvers"] if s in marked)]]

    throughput_html = None
    if rates is not None:
        throughput_html = _html_table(
            rates,
            f"Throughput measured in this run on each robot's first random queries: {REFERENCE} "
            "one call at a time (one process), with one process per core, and "
            "ikbench.solve_batch (LSQ-LM-jit's method compiled across queries, restarts until "
            "success, no time limit) on the same cores; queries/s of the whole set's wall time.",
            LABELS,
            "throughput",
        )
    context = {
        "spec": spec,
        "machine": _machine(runs),
        "reference": REFERENCE,
        "goal_rate": GOAL_RATE,
        "robots": robots,
        "met": fastest.loc[fastest["meets_goal"], "robot"].tolist(),
        "median_ratio": GOAL_MEDIAN_RATIO,
        "left_out": spec.get("left_out") or {},
        "unloaded": bool(unloaded),
        "floor": FLOOR,
        "no_floor": _floor_note(spec, runs, robots),
        "external": [s for s in EXTERNAL if s in solvers and s != REFERENCE],
        "counts": {s: spec["random_counts"][s] for s in spec["solvers"]},
        "published_source": published_data["source"],
        "robot_tables": [
            _html_table(
                wide(success, "success_pct"),
                "Success (%) on the random queries, robots x solvers (a dash: the "
                "solver does not run on that robot).",
                LABELS,
                "success",
                "f2",
            ),
            _html_table(
                wide(random, "time_median_ms"),
                "Median call time (ms; time_s, the wall time of the whole solve call, a "
                "miss at the time it used) on the random queries.",
                LABELS,
                "median",
                "g3",
            ),
            _html_table(
                wide(random, "time_p99_ms"),
                "99th percentile of the call time (ms) on the random queries.",
                LABELS,
                "p99",
                "g3",
            ),
        ],  # fmt: skip
        "fastest": _html_table(
            fastest,
            "Who is fastest, per robot on the random queries: the peer of another library with "
            "the smallest median call time (whatever its success) beside ikbench's best solver "
            f"(the fastest with success >= {format_value(GOAL_RATE, 'pct')}, else the most "
            "successful); 'median / peer's' is the ratio of their median call times. The goal: "
            f"success >= {format_value(GOAL_RATE, 'pct')}, median <= "
            f"{format_value(GOAL_MEDIAN_RATIO, 'g3')} x the peer's median and p99 <= the "
            "peer's median (fastest.csv).",
            LABELS,
            "fastest",
        ),
        "goal": _html_table(
            goal_summary,
            f"Against {REFERENCE} per robot on the random queries: the ikbench solvers with "
            f"success >= {format_value(GOAL_RATE, 'pct')} and median call time <= {REFERENCE}'s "
            "median call time in this run (every solver's row: goal.csv).",
            LABELS,
            "goal",
        ),
        "published": _html_table(
            published,
            f"{REFERENCE}'s published success and mean time beside this run, for the robots its "
            "evaluation covers. Their machine differs: 'here / published' is the machine ratio "
            f"of {REFERENCE}'s mean time; compare ikbench's best solver through its ratio to "
            f"{REFERENCE} measured here (mean call times).",
            LABELS,
            "published",
        ),
        "tables": [
            _html_table(
                table.drop(columns="stops"),
                "League table per robot: every query of each solver "
                "(call = wall time of the whole solve call, what a caller waits for; "
                "search = the search alone; ms; a miss counts with the time it used; the stop "
                "reasons are in league_table.csv).",
                LABELS,
                "table",
            ),
        ],  # fmt: skip
        "throughput": throughput_html,
        "figure": base64.b64encode(figure.read_bytes()).decode("ascii"),
        "stats": [
            _html_table(
                tests["friedman"][friedman_columns],
                "Friedman test of the time to success per robot, blocked by query (a miss "
                "ranks below every success).",
                LABELS,
                "friedman",
            ),
            _html_table(
                versus[columns],
                f"Wilcoxon signed-rank tests against {REFERENCE} per robot, Holm-corrected "
                "within each robot and family (median_diff = a - b, s; mean ranks: ranks.csv).",
                LABELS,
                "wilcoxon",
            ),
        ],  # fmt: skip
    }
    env = jinja2.Environment(loader=jinja2.PackageLoader("ikbench.rendering", "templates"),
                             autoescape=jinja2.select_autoescape(["html"]))  # fmt: skip
    write_text_atomic(env.get_template("league.html.j2").render(**context), html)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule league_page: the league tables, goal check, paired tests, ECDF figure and
    report/league.html. spec: ikbench.league.settings.summary_spec; inputs["runs"]:
    results/league/runs.parquet, inputs["throughput"]: each robot's throughput.parquet (None:
    not measured); outputs: html, table (its folder receives every table and the figure),
    figure."""
    out_dir = str(Path(outputs["table"]).parent)
    paths = inputs.get("throughput") or []
    paths = [paths] if isinstance(paths, str) else paths
    throughput = pd.concat([read_parquet(p) for p in paths], ignore_index=True) if paths else None
    write_league(spec, read_parquet(inputs["runs"]), out_dir, outputs["html"], throughput)
