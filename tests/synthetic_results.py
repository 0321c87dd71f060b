"""A small synthetic results set in the pipeline's formats, for tests and report previews.

It writes runs.parquet and curves.parquet (RUNS_SCHEMA / CURVES_SCHEMA), lm.parquet,
trajectory.parquet and tuning/<solver>.yaml under one directory, with realistic shapes: each
solver's joint vectors scatter around an exact analytic solution of the pose with a
solver-specific spread, every measure is computed by forward kinematics of that q, and each
curve is a non-increasing best-so-far trace ending at the run's f_pose. Nothing here is a
result: it only exercises the report.
"""

from __future__ import annotations

import atexit
import hashlib
import json
import os
import shutil
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from ikbench.kinematics import pose_error
from ikbench.kinematics.pose import poses_from_config
from ikbench.kinematics.robot import DHRobot
from ikbench.paper.redundancy import solution_distances
from ikbench.storage.records import CURVES_SCHEMA, RUNS_SCHEMA, write_table

__all__ = ["write_synthetic_results", "build_bundle", "shared_bundle", "copy_bundle", "SPREAD_DEG"]

SPREAD_DEG = {"GWO": 1.5, "GA": 1.0, "JADE": 2.5, "ALO": 3.0, "PSO": 2.0}
TIME_S = {"GWO": 0.8, "GA": 30.0, "JADE": 0.08, "ALO": 28.0, "PSO": 0.6}
HYPERPARAMETERS = {
    "PSO": {"w_max": 0.9, "w_min": 0.4, "c1": 1.8, "c2": 2.0},
    "GWO": {"a_start": 2.0, "a_end": 0.0},
    "GA": {"pc": 0.85, "pm": 0.05},
    "JADE": {"F": 0.5, "Cr": 0.9, "p": 0.05},
    "ALO": {"random_walk_length": 500, "elite_ratio": 0.1},
}


def _exact_solutions(robot: DHRobot, T: np.ndarray) -> list[np.ndarray]:
    try:
        from ikbench.kinematics.analytic import analytic_solutions

        return [np.asarray(s.q, dtype=float) for s in analytic_solutions(robot, T)]
    except ValueError:  # no UR closed form for this arm: start from home
        return [np.asarray(robot.home, dtype=float)]


def _measures(robot: DHRobot, T_d: np.ndarray, q: np.ndarray) -> dict:
    T = robot.fk(q)
    return {
        "f_pose": float(pose_error.f_pose(T_d, T)),
        "position_mm": float(pose_error.translation_mm(T_d[:3, 3], T[:3, 3])),
        "rotation_deg": float(pose_error.rotation_deg(T_d[:3, :3], T[:3, :3])),
        "mse": float(pose_error.mse(T_d, T)),
        "sigma_min": float(robot.sigma_min(q)),
    }


def _curve(rng: np.random.Generator, final: float, iterations: int, population: int) -> dict:
    start = final * (5.0 + 10.0 * rng.random())
    decay = np.exp(-np.linspace(0.0, 6.0 + 4.0 * rng.random(), iterations + 1))
    trace = final + (start - final) * decay
    trace = np.minimum.accumulate(trace)
    trace[-1] = final
    evaluations = population + population * np.arange(iterations + 1, dtype=np.int64)
    return {"best_f_pose": trace, "best_fitness": trace**2, "evaluations": evaluations}


def write_synthetic_results(
    outdir: str | Path,
    config: dict,
    n_runs: int = 8,
    solvers: tuple[str, ...] = ("GWO", "GA", "JADE", "ALO", "PSO"),
    study: str = "paper",
    seed: int = 7,
    iterations: int = 60,
) -> dict[str, Path]:
    """Write a synthetic results set under outdir; return {name: path}."""
    outdir = Path(outdir)
    rng = np.random.default_rng(seed)
    robot = DHRobot.from_config(config["robot"])
    poses = poses_from_config(config["poses"])
    run_rows, curve_rows, lm_rows = [], [], []
    for pose in poses.values() if isinstance(poses, dict) else poses:
        T_d = pose.matrix
        exact = _exact_solutions(robot, T_d)
        lm_q = exact[0] + np.radians(rng.normal(0.0, 1e-6, 6))
        lm_rows.append(
            {"study": study, "pose": pose.name, "q": lm_q, "iterations": int(rng.integers(5, 9)),
             "residual": float(10.0 ** rng.uniform(-13, -11)), "time_s": 0.01 + 0.04 * rng.random(),
             "converged": True, "f_pose": _measures(robot, T_d, lm_q)["f_pose"],
             "branch": "shoulder=left,elbow=up,wrist=noflip"}
        )  # fmt: skip
        for solver in solvers:
            spread = np.radians(SPREAD_DEG.get(solver, 2.0))
            for run in range(n_runs):
                base = exact[int(rng.integers(len(exact)))]
                q = np.clip(base + rng.normal(0.0, spread, 6), robot.lower, robot.upper)
                measures = _measures(robot, T_d, q)
                iters = int(rng.integers(iterations // 2, iterations + 1))
                hyper = HYPERPARAMETERS.get(solver, {})
                run_rows.append(
                    {"study": study, "solver": solver, "pose": pose.name, "run": run,
                     "seed": int(rng.integers(0, 2**63)), "hyperparameters": json.dumps(hyper),
                     "fitness": measures["f_pose"] ** 2, "q": q.tolist(),
                     "evaluations": 30 * (iters + 1), "iterations": iters,
                     "stop_reason": "stagnation" if iters < iterations else "max_iterations",
                     "time_s": (call := TIME_S.get(solver, 1.0) * (0.7 + 0.6 * rng.random())),
                     "search_s": 0.9 * call,
                     "branch": "", "ik_distance_rad": float(np.linalg.norm(q - base)),
                     **dict(zip(("start_distance", "centre_distance"),
                                solution_distances(q, robot.home, robot.lower, robot.upper),
                                strict=True)), **measures}
                )  # fmt: skip
                curve = _curve(rng, measures["f_pose"], iters, 30)
                curve_rows.append(
                    {"study": study, "solver": solver, "pose": pose.name, "run": run,
                     **{k: v.tolist() for k, v in curve.items()}}
                )  # fmt: skip
    paths = {
        "runs": outdir / "runs.parquet",
        "curves": outdir / "curves.parquet",
        "lm": outdir / "lm.parquet",
        "trajectory": outdir / "trajectory.parquet",
    }
    write_table(pd.DataFrame(run_rows), paths["runs"], RUNS_SCHEMA)
    write_table(pd.DataFrame(curve_rows), paths["curves"], CURVES_SCHEMA)
    pd.DataFrame(lm_rows).to_parquet(paths["lm"], index=False)
    _write_trajectory(paths["trajectory"], robot, config, solvers, n_runs, rng, study)
    for solver in solvers:
        path = outdir / "tuning" / f"{solver}.yaml"
        path.parent.mkdir(parents=True, exist_ok=True)
        tuned = {k: v for k, v in HYPERPARAMETERS.get(solver, {}).items()}
        path.write_text(yaml.safe_dump({"solver": solver, "hyperparameters": tuned}))
        paths[f"tuning/{solver}"] = path
    return paths


def _write_trajectory(path, robot, config, solvers, n_runs, rng, study) -> None:
    waypoints = (config.get("trajectory") or {}).get("waypoints", [])
    tolerance = (config.get("trajectory") or {}).get("rotation_tolerance", 1e-3)
    mapping = {w["name"]: {"position": w["position"], "rotation": w["rotation"]} for w in waypoints}
    poses = poses_from_config(mapping, tolerance) if mapping else {}
    rows = []
    for solver in solvers:
        spread = np.radians(SPREAD_DEG.get(solver, 2.0))
        for run in range(n_runs):
            for index, pose in enumerate(poses.values()):
                exact = _exact_solutions(robot, pose.matrix)
                q = exact[0] + rng.normal(0.0, spread, 6)
                measures = _measures(robot, pose.matrix, q)
                rows.append(
                    {"study": study, "solver": solver, "run": run, "waypoint": pose.name,
                     "waypoint_index": index, "q": q.tolist(), **measures}
                )  # fmt: skip
    pd.DataFrame(rows).to_parquet(path, index=False)


def build_bundle(root: str | Path, config: dict, n_runs: int = 8, figures: bool = True,
                 pdf: bool = False, runs_frame: pd.DataFrame | None = None) -> dict:  # fmt: skip
    """Synthetic results plus everything the report side makes from them, under root:
    results/{runs,curves,lm,trajectory}.parquet, results/stats, results/tables,
    results/figures (if figures), report/report.{html,tex} (and .pdf if pdf and pdflatex).

    runs_frame replaces the synthetic run table (to test degenerate data). Returns the paths.
    """
    from ikbench.statistics.study_tables import compute_all, write_all

    root = Path(root)
    results = root / "results"
    paths = write_synthetic_results(results, config, n_runs=n_runs)
    if runs_frame is not None:
        write_table(runs_frame, paths["runs"], RUNS_SCHEMA)
    runs = pd.read_parquet(paths["runs"])
    stats_paths = write_all(compute_all(runs), results / "stats")
    stats_parquet = [p for p in stats_paths if p.suffix == ".parquet"]
    tuning = sorted((results / "tuning").glob("*.yaml"))
    from ikbench.report.tables.build_tables import write_tables

    write_tables(config, results / "tables", paths["runs"], paths["lm"], paths["trajectory"],
                 stats_parquet, tuning)  # fmt: skip
    if figures:
        from ikbench.report.figures.build_figures import write_figures

        write_figures(config, results / "figures", paths["runs"], paths["curves"], paths["lm"],
                      paths["trajectory"], stats_parquet)  # fmt: skip
    from ikbench.report.paper_report import write_report

    bench = results / "benchmarks"
    report = write_report(
        config, root / "report" / "report.html", root / "report" / "report.tex",
        results / "tables", results / "figures", paths["runs"], paths["lm"],
        paths["trajectory"], stats_parquet, benchmarks=sorted(bench.glob("**/*.tsv")),
        benchmark_root=bench, pdf=pdf,
    )  # fmt: skip
    out = {k: Path(v) for k, v in paths.items()}
    out.update(stats=stats_parquet, root=root, tables=results / "tables",
               figures=results / "figures", report=report)  # fmt: skip
    return out


# The folder where one test session's processes share their bundles (tests/conftest.py sets it
# for the session; unset, each process builds its own).
SHARED_BUNDLES = "IKBENCH_TEST_BUNDLES"


@lru_cache(maxsize=4)
def shared_bundle(config_path: str, n_runs: int = 6) -> dict:
    """build_bundle of the config at config_path, read-only by contract (a test that writes
    beside its files works in a copy: :func:`copy_bundle`). Built once per test session in the
    folder $IKBENCH_TEST_BUNDLES names, by the first process that asks (every pytest-xdist
    worker then reads that one; shared_checkout.built_once), or, with the variable unset, once
    per process in a temporary directory removed at exit."""
    text = Path(config_path).read_text(encoding="utf-8")
    config = yaml.safe_load(text)
    shared = os.environ.get(SHARED_BUNDLES)
    if not shared:
        root = Path(tempfile.mkdtemp(prefix="ikbench-synthetic-"))
        atexit.register(shutil.rmtree, root, True)
        return build_bundle(root, config, n_runs=n_runs)
    from shared_checkout import built_once

    key = hashlib.sha256(f"{n_runs}\n{text}".encode()).hexdigest()[:16]
    folder = built_once(
        Path(shared) / f"bundle-{key}",
        lambda into: _write_manifest(build_bundle(into, config, n_runs=n_runs)),
    )
    return _read_manifest(folder)


MANIFEST = "bundle.json"


def _relative(built: dict) -> dict:
    """The bundle's paths (a path or a list of paths per key) relative to its root, as str."""
    root = built["root"]
    return {key: [str(p.relative_to(root)) for p in value] if isinstance(value, list)
            else str(value.relative_to(root)) for key, value in built.items()}  # fmt: skip


def _under(root: Path, relative: dict) -> dict:
    """The bundle dict of :func:`_relative`'s paths placed under ``root``."""
    return {key: [root / p for p in value] if isinstance(value, list) else root / value
            for key, value in relative.items()}  # fmt: skip


def _write_manifest(built: dict) -> None:
    (built["root"] / MANIFEST).write_text(json.dumps(_relative(built), indent=1), encoding="utf-8")


def _read_manifest(root: Path) -> dict:
    return _under(root, json.loads((root / MANIFEST).read_text(encoding="utf-8")))


def copy_bundle(built: dict, dest: Path) -> dict:
    """A writable copy of the bundle ``built`` in the new folder ``dest``: the same dict, its
    paths under dest."""
    shutil.copytree(built["root"], dest)
    return _under(dest, _relative(built))
