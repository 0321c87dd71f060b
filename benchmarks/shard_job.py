"""A Monte Carlo shard job end to end: its wall and CPU against the sum of its runs' search_s,
and where the rest goes.

    python benchmarks/shard_job.py                          # PSO, pose home, 500 runs, 3 rounds
    python benchmarks/shard_job.py --solver ALO --poses home industrial_painting near_singular \\
        --runs 1000
    python benchmarks/bench.py --only shard_job             # the same, as a bench section

The job. In a temporary copy of the workflow (Snakefile, workflow/, profiles/, config/ with
config/config.yaml's protocol shards made ``--poses`` in one block and ``--runs`` runs in one
shard), one unmeasured ``snakemake -c1 <shard>`` builds the shard of ``--solver`` and its inputs
(pose set, compile), then ``--rounds`` times ``snakemake -c1 <shard> --forcerun montecarlo``
runs the shard job alone. Per round: the job's wall (its ``benchmark:`` file, ``s``: what
Snakemake waits for, script preamble and interpreter included), its CPU (the CPU of the
Snakemake process tree minus Snakemake's own process, process_cpu.py: the job's process alone),
and the sum over its runs of ``search_s`` and ``time_s`` (the shard table). The jobs import this
checkout's package (``PYTHONPATH=src``; its numba cache is used, warm after the first run).

The phases. One fresh process runs the job's steps one by one with the same functions
(paper/montecarlo.py's order) and times each (wall and process CPU): the Snakemake script
preamble's imports, ``import ikbench.paper.montecarlo``, the pose set, robot and problem, the numba
cache load (``warm_up_solver``), the runs (``shard_rows``: sum of ``search_s``, sum of ``time_s``
minus ``search_s`` = the solve calls around their search, and the rest = seeds, analytic labels,
rows), the two tables written; then the analytic labels alone (``branch_columns`` on the
shard's 500 solutions, which the runs include). The interpreter's start is timed apart
(``python -c pass``). The fixed cost of a job is what does not grow with its runs: everything but
the runs.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))

from process_cpu import run_measured  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CONFIG = "config/bench_shard.yaml"

_PHASES_CHILD = r"""
import json, sys, time
T, C = time.perf_counter(), time.process_time()
marks = {}
def mark(name):
    global T, C
    marks[name] = [time.perf_counter() - T, time.process_time() - C]
    T, C = time.perf_counter(), time.process_time()
import pickle
from snakemake.logging import logger
from snakemake.iocontainers import Snakemake
mark("Snakemake script preamble (imports)")
import ikbench.paper.montecarlo
mark("import ikbench.paper.montecarlo")
spec, poses_file, out = json.loads(sys.argv[1]), sys.argv[2], sys.argv[3]
from ikbench.kinematics.analytic_kernels import branch_columns
from ikbench.kinematics.robots import load_robot
from ikbench.storage import records
from ikbench.kinematics.objective import PoseProblem
from ikbench.paper.montecarlo import resolve_hyperparameters, shard_rows
from ikbench.paper.pose_sets import read_pose_set
from ikbench.solvers.warmup import warm_up_solver
from ikbench.solvers import get_solver
T, C = time.perf_counter(), time.process_time()
poses = read_pose_set(poses_file, spec["poses"])
hp = resolve_hyperparameters(spec)
robot, solver = load_robot(spec["robot"]), get_solver(spec["solver"])
problems = [PoseProblem.from_config(robot, poses[p], spec["objective"]) for p in spec["poses"]]
mark("pose set, robot, problems")
for problem in problems:
    warm_up_solver(solver, problem)
mark("numba cache load (warm_up_solver)")
runs, curves = shard_rows(spec, poses, hp)
mark("runs (shard_rows)")
records.write_rows(curves, out + ".curves.parquet", records.CURVES_SCHEMA)
records.write_rows(runs, out + ".parquet", records.RUNS_SCHEMA)
mark("write the two tables")
pandas = "pandas" in sys.modules
t = time.perf_counter()
for row in runs:
    branch_columns(robot, poses[row["pose"]].matrix, row["q"])
labels = time.perf_counter() - t
print(json.dumps({"marks": marks, "search_s": sum(r["search_s"] for r in runs),
                  "time_s": sum(r["time_s"] for r in runs), "labels_s": labels,
                  "rows": len(runs), "pandas_imported": pandas}))
"""


def bench_config(poses: list[str], runs: int) -> dict:
    """config/config.yaml with the protocol's shards made one block ``poses`` of ``runs`` runs
    per solver."""
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text(encoding="utf-8"))
    cfg["protocol"].update(poses=list(poses), runs=runs, runs_per_shard=runs,
                           poses_per_shard=len(poses))  # fmt: skip
    return cfg


def workflow_copy(into: Path, cfg: dict) -> Path:
    """A copy of the workflow files in ``into`` with ``cfg`` as :data:`CONFIG`."""
    shutil.copy(REPO / "Snakefile", into / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(REPO / folder, into / folder)
    (into / CONFIG).write_text(yaml.safe_dump(cfg, sort_keys=False), encoding="utf-8")
    return into


def shard_paths(cfg: dict, solver: str) -> tuple[str, str, str]:
    """(run table, benchmark file, pose set) of ``solver``'s one shard of the paper study."""
    sys.path.insert(0, str(REPO / "src"))
    from ikbench.config import validate_config
    from ikbench.paper import studies
    from ikbench.paper.shards import shards_of

    study = studies.study(validate_config(cfg), studies.PAPER)
    (shard,) = [s for s in shards_of(study) if Path(s.runs).parts[-3] == solver]
    relative = Path(shard.runs).relative_to(f"{study.root}/shards").with_suffix(".tsv")
    return shard.runs, f"{study.root}/benchmarks/montecarlo/{relative}", f"{study.root}/poses.yaml"


def _job_round(workdir: Path, target: str, benchmark: str, env: dict) -> dict:
    """One forced run of the shard job: its wall (benchmark file), CPU and the shard's sums."""
    import pandas as pd

    snakemake = str(Path(sys.executable).parent / "snakemake")
    # the target first: --forcerun and --configfile take every word after them
    cmd = [snakemake, "-c1", target, "--forcerun", "montecarlo", "--configfile", CONFIG]
    m = run_measured(cmd, cwd=workdir, env=env, stdout=subprocess.DEVNULL,
                     stderr=subprocess.DEVNULL)  # fmt: skip
    if m.returncode != 0:
        raise RuntimeError(f"snakemake {target} failed in {workdir}")
    table = pd.read_csv(workdir / benchmark, sep="\t")
    runs = pd.read_parquet(workdir / target)
    return {"wall_s": float(table["s"].iloc[-1]), "cpu_s": m.cpu_s - (m.main_cpu_s or 0.0),
            "search_s": float(runs["search_s"].sum()), "time_s": float(runs["time_s"].sum()),
            "rows": len(runs), "load": os.getloadavg()[0]}  # fmt: skip


def _interpreter_s(repeats: int = 5) -> float:
    samples = []
    for _ in range(repeats):
        started = time.perf_counter()
        subprocess.run([sys.executable, "-c", "pass"], check=True)
        samples.append(time.perf_counter() - started)
    return statistics.median(samples)


def _phases(workdir: Path, cfg: dict, solver: str, poses_file: str, env: dict) -> dict:
    """The phases of one job in one fresh process (module docstring)."""
    from ikbench.config import validate_config
    from ikbench.pipeline.rule_specs import job_spec

    validated = validate_config(cfg)
    target = shard_paths(cfg, solver)[0]
    parts = Path(target).parts
    wildcards = {"root": "results", "solver": parts[-3], "block": parts[-2],
                 "shard": Path(target).name.split(".")[0]}  # fmt: skip
    spec = job_spec(validated, "montecarlo", wildcards)
    out = str(workdir / "phases")
    proc = subprocess.run([sys.executable, "-c", _PHASES_CHILD, json.dumps(spec),
                           str(workdir / poses_file), out], env=env, check=True,
                          capture_output=True, text=True)  # fmt: skip
    return json.loads(proc.stdout.strip().splitlines()[-1])


def measure(solver: str = "PSO", poses=("home",), runs: int = 500, rounds: int = 3) -> dict:
    """Rounds of the shard job through Snakemake and one phase breakdown (module docstring):
    {"rounds": [...], "median": {...}, "phases": {...}, "interpreter_s": s, "config": ...}."""
    cfg = bench_config(list(poses), runs)
    target, benchmark, poses_file = shard_paths(cfg, solver)
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    with tempfile.TemporaryDirectory(prefix="ikbench-shard-") as tmp:
        workdir = workflow_copy(Path(tmp), cfg)
        snakemake = str(Path(sys.executable).parent / "snakemake")
        setup = subprocess.run([snakemake, "-c1", target, "--configfile", CONFIG], cwd=workdir,
                               env=env, capture_output=True, text=True)  # fmt: skip
        if setup.returncode != 0:
            raise RuntimeError(f"building {target} failed:\n{setup.stderr[-3000:]}")
        found = [_job_round(workdir, target, benchmark, env) for _ in range(rounds)]
        phases = _phases(workdir, cfg, solver, poses_file, env)
    median = {key: statistics.median(r[key] for r in found)
              for key in ("wall_s", "cpu_s", "search_s", "time_s", "load")}  # fmt: skip
    return {"rounds": found, "median": median, "phases": phases,
            "interpreter_s": _interpreter_s(), "solver": solver, "poses": list(poses),
            "runs": runs}  # fmt: skip


def report(result: dict) -> str:
    """The measurement as text: the job against its search, then the phases."""
    m, ph = result["median"], result["phases"]
    marks = ph["marks"]
    runs_wall = marks["runs (shard_rows)"][0]
    fixed = sum(w for name, (w, _) in marks.items() if name != "runs (shard_rows)")
    lines = [
        f"shard job: {result['solver']} on {', '.join(result['poses'])}, {result['runs']} runs "
        f"per pose ({len(result['rounds'])} rounds through Snakemake, medians; load "
        f"{m['load']:.2f})",
        f"  job wall {m['wall_s']:.2f} s, job CPU {m['cpu_s']:.2f} s; sum search_s "
        f"{m['search_s']:.2f} s, sum time_s {m['time_s']:.2f} s",
        f"  wall / search {m['wall_s'] / m['search_s']:.3f}, CPU / search "
        f"{m['cpu_s'] / m['search_s']:.3f}, wall / time_s {m['wall_s'] / m['time_s']:.3f}",
        "phases (one fresh process; wall s, CPU s):",
        f"  {'interpreter start (python -c pass)':44} {result['interpreter_s']:7.3f}",
    ]
    for name, (wall, cpu) in marks.items():
        lines.append(f"  {name:44} {wall:7.3f} {cpu:7.3f}")
    inside = ph["time_s"] - ph["search_s"]
    rest = runs_wall - ph["time_s"]
    lines += [
        f"    of the runs: search {ph['search_s']:.3f}, solve call around it {inside:.3f}, "
        f"the rest of shard_rows {rest:.3f} (analytic labels alone {ph['labels_s']:.3f})",
        f"  fixed cost (all but the runs, interpreter included): "
        f"{fixed + result['interpreter_s']:.2f} s wall",
    ]
    return "\n".join(lines)


def parse_args(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solver", default="PSO")
    parser.add_argument("--poses", nargs="+", default=["home"])
    parser.add_argument("--runs", type=int, default=500)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    return parser.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    result = measure(args.solver, args.poses, args.runs, args.rounds)
    print(report(result))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
