"""The Monte Carlo's branch columns, compiled against the Python reference, on real runs.

    python benchmarks/analytic_labels.py            # 100 runs per solver and pose
    python benchmarks/analytic_labels.py --runs 1000   # the paper's whole Monte Carlo

Runs the paper study's Monte Carlo shards (config/config.yaml: its budget, hyperparameters and
seeds, so run i is the workflow's run i) of PSO, GWO, GA, JADE and ALO on every pose for runs
[0, RUNS), and compares each row's (branch, ik_distance_rad), written by runs.montecarlo with
the compiled closed form (kinematics.analytic_kernels), with the Python reference's
(kinematics.analytic.branch_columns) of the same q. Prints the counts; exits 1 on a mismatch.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from ikbench.config import load_config  # noqa: E402
from ikbench.kinematics import analytic  # noqa: E402
from ikbench.kinematics.pose import poses_from_config  # noqa: E402
from ikbench.kinematics.robots import load_robot  # noqa: E402
from ikbench.paper import specs as jobspecs  # noqa: E402
from ikbench.paper.montecarlo import run_shard  # noqa: E402
from ikbench.pipeline.rule_specs import any_study  # noqa: E402

SOLVERS = ("PSO", "GWO", "GA", "JADE", "ALO")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=100, help="runs per solver and pose")
    parser.add_argument("--config", type=Path, default=REPO / "config" / "config.yaml")
    args = parser.parse_args(argv)
    cfg = load_config(str(args.config))
    study = any_study(cfg, "paper")
    poses = poses_from_config(cfg["poses"])
    rows = same = 0
    for solver in SOLVERS:
        for block in study.blocks():
            spec = jobspecs.montecarlo_spec(cfg, study, solver, block, study.shards()[0])
            spec["runs"] = [0, args.runs]
            robot = load_robot(spec["robot"])
            runs, _ = run_shard(spec, poses)
            for row in runs.itertuples():
                branch, distance = analytic.branch_columns(robot, poses[row.pose].matrix,
                                                           np.asarray(row.q))  # fmt: skip
                rows += 1
                equal = branch == row.branch and (
                    distance == row.ik_distance_rad
                    or (math.isnan(distance) and math.isnan(row.ik_distance_rad))
                )
                same += equal
                if not equal:
                    found = f"{row.branch!r} {row.ik_distance_rad!r}"
                    print(f"{solver} {row.pose} run {row.run}: {found}, reference {branch!r} "
                          f"{distance!r}")  # fmt: skip
        print(f"{solver}: done", flush=True)
    print(f"{rows} rows, {same} with the reference's (branch, ik_distance_rad) bit for bit")
    return 0 if same == rows else 1


if __name__ == "__main__":
    sys.exit(main())
