"""Every solver's exact outputs at fixed seeds, pinned bit for bit (tests/data/solver_pins.json).

A regression pin for speed work on the solvers, the objective and the kernels: a change that
only makes a run faster must leave every number of it unchanged (issue 20, item 4). The pinned
values are not claims of correctness (those are tests/test_solver_equations.py and
tests/test_solvers.py); they are what the code computed when the file was written, so any
change of a solver's numbers shows here, named by case and field. A change that is *meant* to
change numbers rewrites the file, documented in its commit:

    PYTHONPATH=src python tests/test_solver_pins.py --write

Per case: the best q, fitness, f_pose, the measures, the three curves, evaluations,
iterations, stop reason and info, and for the metaheuristics the final population with its
fitness (what the hybrids polish from). Floats are compared as their IEEE bit patterns: arrays
as the SHA-256 of their bytes, scalars as ``float.hex``.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
PINS = REPO / "tests" / "data" / "solver_pins.json"
MASTER_SEED = 20260420

FULL = {"population": 30, "max_iterations": 500, "stagnation": None}
PAPER = {"population": 30, "max_iterations": 500, "stagnation": 300}
SHORT_EVALS = {"population": 12, "max_iterations": 80, "stagnation": 60,
               "stagnation_unit": "evaluations", "tolerance": 1e-3}  # fmt: skip

# (case, solver, hyperparameters, budget keywords, pose, warm start)
CASES = [
    ("PSO full", "PSO", {}, FULL, "home", False),
    ("GWO full", "GWO", {}, FULL, "home", False),
    ("GA full", "GA", {}, FULL, "home", False),
    ("JADE full", "JADE", {}, FULL, "home", False),
    ("ALO full", "ALO", {}, FULL, "home", False),
    ("PSO paper near_singular", "PSO", {}, PAPER, "near_singular", False),
    ("GWO paper near_singular", "GWO", {}, PAPER, "near_singular", False),
    ("GA paper near_singular", "GA", {}, PAPER, "near_singular", False),
    ("JADE paper near_singular", "JADE", {}, PAPER, "near_singular", False),
    ("ALO paper near_singular", "ALO", {}, PAPER, "near_singular", False),
    ("PSO wrap uniform", "PSO", {"boundary": "wrap", "v_init": "uniform"}, PAPER,
     "industrial_painting", False),
    ("PSO redraw", "PSO", {"boundary": "redraw"}, PAPER, "industrial_painting", False),
    ("GWO cascade", "GWO", {"cascade": True}, PAPER, "industrial_painting", False),
    ("GA matlab", "GA", {"scheme": "matlab"}, PAPER, "industrial_painting", False),
    ("GA redraw", "GA", {"boundary": "redraw", "elites": 0}, PAPER, "industrial_painting",
     False),
    ("JADE no archive", "JADE", {"archive": False}, PAPER, "industrial_painting", False),
    ("ALO fixed quirk", "ALO", {"fix_sign_quirk": True, "elite_ratio": 0.0}, PAPER,
     "industrial_painting", False),
    ("PSO evaluations tolerance", "PSO", {}, SHORT_EVALS, "home", False),
    ("ALO evaluations tolerance", "ALO", {}, SHORT_EVALS, "home", False),
    ("JADE warm start", "JADE", {}, PAPER, "near_singular", True),
    ("ALO warm start", "ALO", {}, PAPER, "near_singular", True),
    ("PSO+LM", "PSO+LM", {}, PAPER, "near_singular", False),
    ("JADE+LM", "JADE+LM", {}, PAPER, "industrial_painting", False),
    ("LM", "LM", {}, PAPER, "near_singular", False),
    ("LSQ-LM-jit", "LSQ-LM-jit", {"q0": "nominal"}, PAPER, "near_singular", False),
    ("LSQ-LM", "LSQ-LM", {"q0": "nominal"}, PAPER, "near_singular", False),
    ("LM-restarts", "LM-restarts", {"q0": "nominal"}, PAPER, "near_singular", False),
]  # fmt: skip


def _bits(array) -> str:
    """SHA-256 (first 16 hex digits) of an array's dtype, shape and bytes."""
    array = np.ascontiguousarray(array)
    digest = hashlib.sha256(f"{array.dtype.str}{array.shape}".encode())
    digest.update(array.tobytes())
    return digest.hexdigest()[:16]


def _scalar(value):
    return float(value).hex() if isinstance(value, float | np.floating) else value


def _problem(name: str):
    from ikbench.config import load_config
    from ikbench.kinematics.objective import PoseProblem
    from ikbench.kinematics.pose import poses_from_config
    from ikbench.kinematics.robot import DHRobot

    config = load_config(REPO / "config" / "config.yaml")
    robot = DHRobot.from_config(config["robot"])
    pose = poses_from_config(config["poses"])[name]
    return PoseProblem.from_config(robot, pose, config["objective"])


def outputs(case: tuple) -> dict:
    """The pinned fields of one case's run (module docstring)."""
    from ikbench.solvers import Budget, get_solver
    from ikbench.solvers.base import Metaheuristic
    from ikbench.solvers.seeding import run_generator

    label, name, hp, budget, pose, warm = case
    problem = _problem(pose)
    solver = get_solver(name)
    rng = run_generator(MASTER_SEED, pose, 7)
    start = 0.5 * (problem.lower + problem.upper) + 0.1 if warm else None
    start = None if start is None else np.vstack([start, start - 0.3])
    call = solver.search if isinstance(solver, Metaheuristic) else solver.solve
    found = call(problem, hp, Budget(**budget), rng, initial_points=start)
    result, members = (found[0], found[1:]) if isinstance(found, tuple) else (found, None)
    pinned = {
        "q": _bits(result.q),
        "fitness": _scalar(result.fitness),
        "f_pose": _scalar(result.f_pose),
        "measures": {k: _scalar(v) for k, v in result.measures.as_dict().items()},
        "best_fitness": _bits(result.best_fitness),
        "best_f_pose": _bits(result.best_f_pose),
        "evaluations_curve": _bits(result.evaluations_curve),
        "evaluations": int(result.evaluations),
        "iterations": int(result.iterations),
        "stop_reason": result.stop_reason,
        "info": {k: _scalar(v) for k, v in sorted(result.info.items())},
    }
    if members is not None:
        pinned["members"] = _bits(members[0])
        pinned["members_fitness"] = _bits(members[1])
    return pinned


def _pins() -> dict:
    return json.loads(PINS.read_text())


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_solver_outputs_are_pinned_bit_for_bit(case):
    expected = _pins()[case[0]]
    got = outputs(case)
    assert got.keys() == expected.keys()
    for field in expected:
        assert got[field] == expected[field], f"{case[0]}: {field} changed"


def test_every_case_is_pinned():
    assert sorted(_pins()) == sorted(c[0] for c in CASES)


def test_the_pin_digest_sees_one_bit():
    """One flipped mantissa bit of one curve entry changes the digest."""
    curve = np.linspace(1.0, 0.0, 501)
    flipped = curve.copy()
    flipped.view(np.uint64)[250] ^= np.uint64(1)
    assert _bits(curve) != _bits(flipped)
    assert _bits(curve) == _bits(curve.copy())


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python tests/test_solver_pins.py --write")
    PINS.write_text(json.dumps({c[0]: outputs(c) for c in CASES}, indent=1) + "\n")
    print(f"wrote {len(CASES)} cases to {PINS.relative_to(REPO)}")
