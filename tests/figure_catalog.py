"""Every figure the workflow makes, built from synthetic results: the paper report's figures
(ikbench.report.figures.figure_registry), the studies report's (captured as the report saves them),
the league page's ECDF and the discrepancy section's budget figure.

:func:`every_figure` yields (name, matplotlib Figure); the caller closes each. Used by
tests/test_figure_legibility.py and by benchmarks (python tests/figure_catalog.py prints the
overlap counts per figure).
"""

from __future__ import annotations

import copy
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from ikbench.config import load_config
from synthetic_results import shared_bundle, write_synthetic_results

REPO = Path(__file__).resolve().parents[1]
# The held-out job's spec (discrepancy.hypotheses.heldout_spec), with few bootstrap replicates.
DISCREPANCY = {"best_of": 1000, "replicates": 20, "seed": 5, "alpha": 0.05,
               "zero_method": "wilcox"}  # fmt: skip


def paper_figures(config_path: Path) -> Iterator[tuple[str, object]]:
    from ikbench.report.figures.build_figures import build_figures
    from ikbench.report.inputs import load_inputs

    built = shared_bundle(str(config_path))
    config = load_config(config_path)
    inputs = load_inputs(config, built["runs"], curves=built["curves"], lm=built["lm"],
                         trajectory=built["trajectory"], stats=built["stats"])  # fmt: skip
    yield from build_figures(inputs).items()


def studies_figures(config: dict, folder: Path) -> Iterator[tuple[str, object]]:
    """The studies report of every study in config (synthetic runs, 4 per cell), its figures
    captured where the report saves them."""
    from ikbench.studies import studies_report as studies

    roots = {}
    for seed, (name, study) in enumerate(config["studies"].items()):
        solvers = tuple(study.get("solvers") or ("GWO", "GA", "JADE", "ALO", "PSO"))
        write_synthetic_results(folder / name, config, n_runs=4, study=name, seed=seed,
                                solvers=solvers)  # fmt: skip
        roots[name] = str(folder / name)
        if (study.get("poses") or {}).get("generate"):
            sigma = dict(zip(config["poses"], (0.12, 0.11, 0.004), strict=True))
            poses = {p: {**entry, "sigma_min_best": sigma[p], "ill_conditioned": sigma[p] < 0.01}
                     for p, entry in config["poses"].items()}  # fmt: skip
            record = {"study": name, "poses": poses}
            (folder / name / "poses.yaml").write_text(yaml.safe_dump(record))
        if study.get("batch_ik"):
            write_batch_ik(config, name, study["batch_ik"], folder / name / "batch_ik.parquet")
    captured: list[tuple[str, object]] = []
    original = studies.save_figure

    def capture(fig, outdir, stem):
        captured.append((f"studies:{stem}", fig))
        return original(fig, outdir, stem)

    studies.save_figure = capture
    try:
        report = folder / "report"
        studies.write_studies_report(config, report / "studies.html", report / "studies.tex",
                                     roots, pdf=False)  # fmt: skip
    finally:
        studies.save_figure = original
    yield from captured


def write_batch_ik(config: dict, name: str, settings: dict, path: Path) -> None:
    """A study's batch-IK table (studies.batch_ik), solved for real on the configured poses."""
    from ikbench.kinematics.pose import poses_from_config
    from ikbench.storage.atomic import write_frame
    from ikbench.studies.batch_ik import batch_ik_runs

    spec = {"study": name, "robot": config["robot"], "poses": list(config["poses"]),
            "batch_ik": settings, "master_seed": config["protocol"]["master_seed"]}  # fmt: skip
    write_frame(batch_ik_runs(spec, poses_from_config(config["poses"])), path)


def league_runs(solvers: list[str], queries: int = 40, seed: int = 3,
                robots: tuple[str, ...] = ("UR3",)) -> pd.DataFrame:  # fmt: skip
    """The league's query sets (paper poses, workspace poses, random queries) for every robot
    and solver: call times log-uniform in 0.05-8 ms (the search 80 % of the call), 10 %
    misses."""
    rng = np.random.default_rng(seed)
    rows = []
    plan = [("paper", "home"), ("workspace", "ws000")] + [("random", f"r{q:05d}")
                                                           for q in range(queries)]  # fmt: skip
    for robot in robots:
        for solver in solvers:
            for q, (kind, pose) in enumerate(plan):
                ok = bool(rng.random() > 0.1)
                call_s = 10 ** rng.uniform(-4.3, -2.1)
                rows.append({"robot": robot, "solver": solver, "set": kind, "pose": pose,
                             "run": 0, "query": q, "success": ok, "time_s": call_s,
                             "search_s": 0.8 * call_s, "evaluations": 100.0,
                             "stop_reason": "tolerance" if ok else "time_limit",
                             "position_error_m": 1e-9, "orientation_error_rad": 1e-8,
                             "f_pose": 0.0})  # fmt: skip
    return pd.DataFrame(rows)


def league_figure(config: dict) -> Iterator[tuple[str, object]]:
    """The page's figure: one ECDF panel per robot of the configured registry."""
    from ikbench.league.page import league_ecdf_grid

    league = config["league"]
    solvers = list(league["solvers"])
    robots = tuple(league["robots"] or config["robots"])
    runs = league_runs(solvers, robots=robots)
    yield "league:league_ecdf", league_ecdf_grid(runs, list(robots), solvers,
                                                 league["time_limit_s"])  # fmt: skip


def _band_figure(curves: pd.DataFrame, runs: pd.DataFrame):
    """The discrepancy section's figure as its jobs build it (held-out fit, bands, per-solver
    budgets) from a study's curves and runs."""
    from ikbench.discrepancy.budget_figure import band_figure
    from ikbench.discrepancy.verdict_tables import band_table, heldout_tables, paper_frame

    _, cells, prepared, _ = heldout_tables(curves, runs, DISCREPANCY)
    bands = band_table(prepared, DISCREPANCY["alpha"])
    paper = paper_frame(sorted(curves["pose"].unique()))
    return band_figure(bands, cells[cells["family"] == "per_solver"], paper)


def discrepancy_figure(config_path: Path) -> Iterator[tuple[str, object]]:
    built = shared_bundle(str(config_path))
    curves, runs = pd.read_parquet(built["curves"]), pd.read_parquet(built["runs"])
    yield "discrepancy:budget", _band_figure(curves, runs)


def workflow_figures(config_path: Path, results: Path) -> Iterator[tuple[str, object]]:
    """The paper report's and the discrepancy section's figures rebuilt from a workflow's
    results directory (what the figures and discrepancy_figure rules drew)."""
    from ikbench.report.figures.build_figures import build_figures
    from ikbench.report.inputs import load_inputs

    config = load_config(config_path)
    inputs = load_inputs(config, results / "runs.parquet", curves=results / "curves.parquet",
                         lm=results / "lm.parquet", trajectory=results / "trajectory.parquet",
                         stats=sorted((results / "stats").glob("*.parquet")))  # fmt: skip
    yield from build_figures(inputs).items()
    if (results / "discrepancy").is_dir():
        yield "discrepancy:budget", _band_figure(inputs.curves, inputs.runs)


def every_figure(config_path: Path, folder: Path) -> Iterator[tuple[str, object]]:
    """(name, Figure) of every figure the workflow makes for the config at config_path."""
    config = load_config(config_path)
    yield from paper_figures(config_path)
    yield from studies_figures(copy.deepcopy(config), folder)
    yield from league_figure(config)
    yield from discrepancy_figure(config_path)


def main(argv: list[str]) -> int:
    """Print the overlapping and cut texts of every figure: argv [config [results]] (default
    config/config.yaml on synthetic results; with a results directory, the figures rebuilt
    from that workflow run's results)."""
    from ikbench.rendering.figure_style import plt
    from ikbench.rendering.legibility import problems

    config_path = Path(argv[0]) if argv else REPO / "config" / "config.yaml"
    total = 0
    with tempfile.TemporaryDirectory() as tmp:
        figures = (workflow_figures(config_path, Path(argv[1])) if len(argv) > 1
                   else every_figure(config_path, Path(tmp)))  # fmt: skip
        for name, fig in figures:
            found = problems(fig)
            plt.close(fig)
            pairs = sum(p.other is not None for p in found)
            total += len(found)
            print(f"{name}\t{pairs} overlapping pairs\t{len(found) - pairs} cut by the edge")
            for problem in found[: 8 if "-v" in sys.argv else 0]:
                print(f"    {problem}")
    print(f"total\t{total}")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).parent))
    raise SystemExit(main([a for a in sys.argv[1:] if a != "-v"]))
