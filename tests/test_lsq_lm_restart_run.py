"""LSQ-LM-jit's multi-attempt runs (attempt 0 and the seed library's attempts in one compiled
call, ``least_squares.restart_run``; the uniform draws after them) against the Python
composition of its attempt (``_restarts.restart_search``), bit for bit: answer, fitness, f_pose,
measures, curves, evaluations, attempts, stop reason and the caller's generator afterwards."""

from __future__ import annotations

import numpy as np
import pytest

from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robots import registry_robot
from ikbench.league import settings as spec
from ikbench.solvers import get_solver, seeding
from ikbench.solvers.peers import _restarts, library_pack, seed_library

SETTINGS = [  # (settings, how runs end: at a library seed, after uniform draws)
    ({}, {"library"}),  # the league's: most restarted runs end at a library seed
    ({"max_iterations": 3, "max_attempts": 40}, {"library", "drew"}),  # the seeds run out
    ({"max_iterations": 2, "library_seeds": 20, "max_attempts": 30}, {"drew"}),
    ({"max_iterations": 3, "max_attempts": 3}, {"library"}),  # ends among the library's
    ({"library_seeds": 0, "max_iterations": 5, "max_attempts": 12}, {"drew"}),
    ({"q0": "random", "max_iterations": 3, "max_attempts": 20}, {"library", "drew"}),
]


@pytest.fixture(scope="module")
def arms(config, ur3) -> list:
    """The UR3 and, where its description is installed, the league's 7-joint Panda."""
    panda = ["panda"] if "panda" in spec.league_robots(config) else []
    return [ur3, *(registry_robot(config, name) for name in panda)]


def _missed_first(robot, count: int, seed: int) -> list[PoseProblem]:
    """Targets FK(q) (q uniform) whose first attempt from the nominal start misses."""
    solver, rng = get_solver("LSQ-LM-jit"), np.random.default_rng(seed)
    start = _nominal(robot)
    found = []
    while len(found) < count:
        q = rng.uniform(robot.lower, robot.upper)
        pose = Pose.from_transform(f"t{len(found)}", robot.fk(q))
        problem = PoseProblem(robot, pose)
        if solver.solve(problem, {"max_attempts": 1}, None, 0,
                        initial_points=start).stop_reason != "tolerance":  # fmt: skip
            found.append(problem)
    return found


def _nominal(robot) -> np.ndarray:
    return (0.5 * (np.asarray(robot.lower) + np.asarray(robot.upper)))[None, :]


def _composition(solver, problem, hp, rng, initial_points):
    """The Python path: restart_search of the checked attempt, with the library's seeds."""
    step = _restarts.checked(problem, solver.attempt(problem, hp))
    return _restarts.restart_search(solver.name, problem, hp, None, rng, initial_points, step,
                                    seeds=solver.restart_seeds(problem, hp))  # fmt: skip


def _assert_same(got, want) -> None:
    assert got.q.tobytes() == want.q.tobytes()
    for name in ("fitness", "f_pose", "measures", "evaluations", "iterations", "stop_reason",
                 "info", "solver"):  # fmt: skip
        assert getattr(got, name) == getattr(want, name), name
    for name in ("best_fitness", "best_f_pose", "evaluations_curve"):
        assert getattr(got, name).tobytes() == getattr(want, name).tobytes(), name
        assert getattr(got, name).dtype == getattr(want, name).dtype, name


@pytest.mark.parametrize(("settings", "kinds"), SETTINGS)
def test_multi_attempt_runs_equal_the_python_composition(arms, settings, kinds):
    """On queries whose first attempt from the nominal start misses, the compiled run equals
    the composition bit for bit, and the run's generator is left in the composition's state
    (the same draws in the same order: a skipped or an extra draw changes it). The runs
    include restarts at library seeds and, where the settings make the seeds run out (capped
    LMs; 20 seeds: more attempts than the first curve buffers hold), uniform draws."""
    solver = get_solver("LSQ-LM-jit")
    hp = solver.resolve(settings)
    seen = set()
    for robot in arms:
        for i, problem in enumerate(_missed_first(robot, 6, seed=31)):
            start = None if hp["q0"] == "random" else _nominal(robot)
            mine = seeding.run_generator(7, problem.target.name, i)
            theirs = seeding.run_generator(7, problem.target.name, i)
            got = solver.solve(problem, hp, None, mine, initial_points=start)
            want = _composition(solver, problem, hp, theirs, start)
            _assert_same(got, want)
            assert mine.bit_generator.state == theirs.bit_generator.state
            assert mine.random() == theirs.random()
            seeds = solver.restart_seeds(problem, hp)
            library = 0 if seeds is None else len(seeds())
            attempts = got.info["attempts"]
            if attempts > 1:
                seen.add("drew" if attempts > 1 + library else "library")
    assert kinds <= seen, seen


def test_the_packed_library_is_the_librarys_lookup(ur3):
    """library_pack's views of SeedLibrary.packed are the eleven lookup arrays, value for value
    (dtype, shape), and the library's own arrays share its memory."""
    library = seed_library.library_for(ur3)
    floats, ints = library.packed
    configs, features, angles = library_pack.unpacked(floats, ints)
    for mine, theirs in zip((configs, features, angles), library.lookup_args[:3], strict=True):
        assert np.shares_memory(mine, floats) and np.shares_memory(theirs, floats)
        np.testing.assert_array_equal(mine, theirs)
    assert ints[:4].tolist() == [len(library.configs), ur3.n_joints, len(library.grid[3]) - 1, 1]
    A, b = library.frame
    np.testing.assert_array_equal(floats[:19], [library.weight, *A.ravel(), *b,
                                                *library.grid[0], *library.grid[1]])  # fmt: skip
    np.testing.assert_array_equal(ints[4:7], library.grid[2])
    np.testing.assert_array_equal(ints[7:], library.grid[3])
