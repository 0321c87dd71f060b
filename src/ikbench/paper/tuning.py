"""The paper's "wrapper PSO" (Table 3): tune one solver's hyperparameters on validation poses.

For solver S with the box ``solvers.S.tuning`` = {key: [lo, hi]} (numeric keys only), our own
registered PSO (with its built-in defaults, the paper's Table 3 values) minimises

    J(h) = mean over validation poses v and inner runs j of f_pose(S(h) on v, run j)

over the box, where the other hyperparameters of S keep their configured values. Integer
hyperparameters are rounded. The validation poses are a generated pose set (names val000,
val001, ...; :mod:`ikbench.paper.pose_sets`, drawn from the master seed with the key
"tuning"), never the test poses. Inner run j on pose v uses
``seeding.run_generator(master_seed, v, j)`` for every candidate: common random numbers, so
candidates differ by their hyperparameters only and J is a deterministic function of h. The
wrapper's own generator derives from (master seed, "tuning", S). The wrapper runs ``particles`` x
``iterations`` (no early stop); every candidate it evaluates is one row of the trace. The configured
(paper) values are scored with the same runs for comparison (``objective_paper``); the result is the
wrapper's best candidate.
"""

from __future__ import annotations

import json
import logging
import math
import time
import zlib
from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd
import yaml

from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.robots import load_robot
from ikbench.paper.pose_sets import build_pose_set
from ikbench.solvers import Budget, FunctionProblem, get_solver, seeding
from ikbench.solvers.pso import PSO
from ikbench.solvers.warmup import warm_up_solver
from ikbench.storage.atomic import write_text_atomic

__all__ = ["tune", "write_tuning", "candidate_hyperparameters", "wrapper_generator", "run"]

log = logging.getLogger(__name__)


def wrapper_generator(master_seed: int, solver: str) -> np.random.Generator:
    seq = np.random.SeedSequence(
        entropy=int(master_seed),
        spawn_key=(zlib.crc32(b"tuning"), zlib.crc32(solver.encode("utf-8"))),
    )
    return np.random.Generator(np.random.PCG64(seq))


def candidate_hyperparameters(
    keys: list[str], x: np.ndarray, base: Mapping, defaults: Mapping
) -> dict:
    """The hyperparameters of candidate x (one value per key of the box); integer keys
    (integer defaults) are rounded, the other keys keep ``base`` (config) values."""
    hp = dict(base)
    for key, value in zip(keys, x, strict=True):
        default = defaults.get(key)
        if isinstance(default, int) and not isinstance(default, bool):
            hp[key] = int(round(float(value)))
        else:
            hp[key] = float(value)
    return hp


def tune(spec: Mapping, progress: Callable[[str], None] | None = None) -> tuple[dict, pd.DataFrame]:
    """Run the wrapper PSO of spec["solver"] (a spec from ikbench.paper.specs.tune_spec).

    Returns (result, trace): result is a JSON-able dict with the solver, the full
    hyperparameters (tuned values in), the tuned values alone, the box, the best and the paper
    objectives, the validation poses and the budget; trace has one row per candidate evaluated.
    """
    say = progress or (lambda text: None)
    name = spec["solver"]
    solver = get_solver(name)
    robot = load_robot(spec["robot"])
    box = dict(spec["box"])
    keys = list(box)
    base_hp = dict(spec.get("hyperparameters") or {})
    master_seed = int(spec["master_seed"])
    inner_budget = Budget.from_mapping(spec["budget"])
    runs_per_pose = int(spec["runs_per_pose"])
    records = build_pose_set(spec["validation"])
    problems = [
        (r.name, PoseProblem.from_config(robot, r.pose, spec["objective"])) for r in records
    ]
    warm_up_solver(solver, problems[0][1])
    warm_up_solver(PSO(), problems[0][1])

    memo: dict[str, float] = {}

    def score(hp: Mapping) -> float:
        """Mean f_pose of hp (memoised: with common random numbers it is a function of hp)."""
        key = json.dumps(dict(hp), sort_keys=True, default=float)
        if key in memo:
            return memo[key]
        values = []
        for pose_name, problem in problems:
            for j in range(runs_per_pose):
                rng = seeding.run_generator(master_seed, pose_name, j)
                values.append(solver.solve(problem, hp, inner_budget, rng).f_pose)
        memo[key] = float(np.mean(values))
        return memo[key]

    trace_rows: list[dict] = []
    state = {"batch": 0, "best": math.inf}
    started = time.perf_counter()

    def trace_row(i: int, hp: Mapping, value: float, note: str) -> dict:
        return {"iteration": state["batch"], "candidate": i, **{k: hp[k] for k in keys},
                "objective": float(value), "note": note}  # fmt: skip

    def objective(population: np.ndarray) -> np.ndarray:
        out = np.empty(population.shape[0])
        for i, x in enumerate(population):
            hp = candidate_hyperparameters(keys, x, base_hp, solver.defaults)
            try:
                solver.resolve(hp)
            except ValueError as exc:  # e.g. PSO with w_max < w_min: infeasible candidate
                out[i] = math.inf
                trace_rows.append(trace_row(i, hp, math.inf, str(exc)))
                continue
            out[i] = score(hp)
            state["best"] = min(state["best"], out[i])
            trace_rows.append(trace_row(i, hp, out[i], ""))
        say(
            f"{name}: wrapper iteration {state['batch']} done, best mean f_pose "
            f"{state['best']:.6g} ({time.perf_counter() - started:.1f} s)"
        )
        state["batch"] += 1
        return out

    objective_paper = score(base_hp)
    say(f"{name}: configured (paper) hyperparameters score {objective_paper:.6g}")
    if keys:
        lower = np.array([box[k][0] for k in keys], dtype=np.float64)
        upper = np.array([box[k][1] for k in keys], dtype=np.float64)
        # a degenerate box [v, v] is widened by a hair so the problem is valid; x is clipped
        upper = np.where(upper > lower, upper, lower + 1e-12)
        wrapper = PSO()
        budget = Budget.from_mapping(
            {"population": spec["particles"], "max_iterations": spec["iterations"]},
            stagnation=None,
        )
        result = wrapper.solve(
            FunctionProblem(objective, lower, upper), None, budget,
            wrapper_generator(master_seed, name),
        )  # fmt: skip
        best_x = np.clip(result.q, lower, np.array([box[k][1] for k in keys], dtype=np.float64))
        tuned = candidate_hyperparameters(keys, best_x, base_hp, solver.defaults)
        objective_best = float(result.fitness)
        if not math.isfinite(objective_best):  # no feasible candidate: keep the paper values
            say(f"{name}: no feasible candidate in the box; keeping the configured values")
            tuned, objective_best = dict(base_hp), objective_paper
    else:
        tuned, objective_best = dict(base_hp), objective_paper
    resolved = solver.resolve(tuned)
    document = {
        "solver": name,
        "hyperparameters": json.loads(json.dumps(resolved, default=float)),
        "tuned": {k: resolved[k] for k in keys},
        "paper": {k: solver.resolve(base_hp)[k] for k in keys},
        "box": {k: [float(v) for v in box[k]] for k in keys},
        "objective_tuned": objective_best,
        "objective_paper": objective_paper,
        "validation_poses": [r.name for r in records],
        "runs_per_pose": runs_per_pose,
        "particles": int(spec["particles"]),
        "iterations": int(spec["iterations"]),
        "candidates_evaluated": len(trace_rows),
        "inner_budget": dict(spec["budget"]),
        "master_seed": master_seed,
    }
    trace = pd.DataFrame(trace_rows, columns=["iteration", "candidate", *keys, "objective", "note"])
    return document, trace


def write_tuning(document: dict, trace: pd.DataFrame, out_yaml, out_trace) -> None:
    """Write the tuning result (YAML) and trace (CSV) atomically."""
    write_text_atomic(trace.to_csv(index=False), out_trace)
    write_text_atomic(yaml.safe_dump(document, sort_keys=False), out_yaml)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule tune: the wrapper PSO (Table 3) of one solver -> tuned hyperparameters and the
    trace. spec: ikbench.paper.specs.tune_spec; outputs: yaml (tuned hyperparameters), trace
    (every candidate evaluated, CSV)."""
    document, trace = tune(spec, progress=log.info)
    write_tuning(document, trace, outputs["yaml"], outputs["trace"])
    log.info("tuned %s: %s (mean f_pose %.6g, paper values %.6g)", document["solver"],
             document["tuned"], document["objective_tuned"],
             document["objective_paper"])  # fmt: skip
