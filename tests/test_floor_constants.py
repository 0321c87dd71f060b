"""The Analytic floor's per-robot constants (solvers/peers/floor_constants.py): the packed
array gives back exactly the closed form's and the chain's arrays, it is built once per robot
and never confused between robots, and the floor's result records are fresh per run."""

from __future__ import annotations

import numpy as np
import pytest

import test_analytic_kernels
from ikbench.kinematics.analytic import NotAnalyticError
from ikbench.kinematics.analytic_kernels import ur_arrays
from ikbench.kinematics.chain_kernels import chain_arrays
from ikbench.kinematics.objective import PoseMeasures, PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robot import DHRobot
from ikbench.solvers import get_solver
from ikbench.solvers.peers.floor_constants import (
    CONSTANTS_SIZE,
    floor_constants,
    pack_constants,
    robot_arrays,
)
from test_analytic_kernels import nearest_reference

ur_arms = test_analytic_kernels.arms  # the UR3, the UR5, the UR3 on [0, 2 pi] and a narrow wrist


def test_packed_constants_unpack_to_the_closed_forms_and_the_chains_arrays(ur_arms):
    for robot in ur_arms.values():
        constants = floor_constants(robot)
        assert constants.shape == (CONSTANTS_SIZE,) == (133,) and constants.dtype == np.float64
        assert constants.flags.c_contiguous
        unpacked = robot_arrays(constants)
        expected = (*ur_arrays(robot), *chain_arrays(robot))
        assert [a.shape for a in unpacked] == [(6,), (6,), (6,), (6,), (6, 3), (6, 13), (13,)]
        for got, want in zip(unpacked, expected, strict=True):
            np.testing.assert_array_equal(got, want)
        np.testing.assert_array_equal(unpacked[1], robot.lower)
        np.testing.assert_array_equal(unpacked[2], robot.upper)
        assert floor_constants(robot) is constants  # built once per robot


def test_pack_constants_refuses_pieces_of_the_wrong_size(ur3):
    pieces = [*ur_arrays(ur3), *chain_arrays(ur3)]
    pieces[4] = pieces[4][:5]  # five joint axes
    with pytest.raises(ValueError, match=r"sizes \(6, 6, 6, 6, 18, 78, 13\), got .*15, 78"):
        pack_constants(*pieces)


def test_floor_constants_refuse_an_arm_without_the_ur_structure(ur3):
    offset = DHRobot(a=ur3.a, alpha=ur3.alpha, d=[*ur3.d[:2], 0.05, *ur3.d[3:]],
                     lower=ur3.lower, upper=ur3.upper, home=ur3.home, name="offset")  # fmt: skip
    with pytest.raises(NotAnalyticError, match="d3 = 0.05"):
        floor_constants(offset)


def test_one_solver_alternating_between_arms_answers_each_arms_nearest_solution(ur_arms):
    """The constants are looked up per call's robot: a run on one arm after another gets its
    own arm's answer, measures and solution count (a cache keyed on anything less than the
    robot would hand one arm's limits or lengths to the other)."""
    solver = get_solver("Analytic")
    rng = np.random.default_rng(3)
    arms = list(ur_arms.values())
    for k in range(24):
        robot = arms[k % len(arms)]
        T = robot.fk(rng.uniform(robot.lower, robot.upper))
        problem = PoseProblem(robot, Pose.from_transform(f"t{k}", T))
        seed = rng.uniform(robot.lower, robot.upper)[None]
        result = solver.solve(problem, None, None, 0, initial_points=seed)
        np.testing.assert_array_equal(result.q, nearest_reference(robot, T, seed[0]))
        assert result.measures == problem.measures(result.q)
        assert robot.lower.min() <= result.q.min() and result.q.max() <= robot.upper.max()


def test_each_result_owns_its_arrays(ur3):
    """The prebuilt count arrays are copied: changing one result's arrays changes no other."""
    solver = get_solver("Analytic")
    q = np.array([0.3, -1.2, 1.0, -0.5, 0.7, 0.2])
    problem = PoseProblem(ur3, Pose.from_transform("t", ur3.fk(q)))
    first = solver.solve(problem, None, None, 0)
    first.evaluations_curve[0] = 99
    first.q[:] = 0.0
    second = solver.solve(problem, None, None, 0)
    assert second.evaluations_curve[0] == second.evaluations == 8
    assert second.evaluations_curve.dtype == np.int64 and second.q.any()
    assert type(second.measures) is PoseMeasures
