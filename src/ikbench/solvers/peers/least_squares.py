"""Least-squares Levenberg-Marquardt peers on an exact Jacobian, with random restarts: "LSQ-LM"
(scipy.optimize.least_squares) and "LSQ-LM-jit" (the same residual, a compiled LM loop).

Residual (12,): ``r(q) = [p(q) - p_d; vec(R(q) - R_d)]`` (m and dimensionless, R row-major), a
smooth function whose Jacobian is exact: the position rows are the geometric Jacobian's linear
rows, and ``d R / d q_k = [w_k]x R`` with w_k the k-th angular column (joint k's axis in the base
frame). Each attempt is one ``least_squares(method=method, jac=...)`` solve from a start point
with ``xtol = ftol = gtol = solver_tolerance`` and ``max_nfev``; ``method`` "lm" is MINPACK's LM
(unbounded, the answer is then wrapped into the joint limits), "trf" the bounded trust-region
reflective method. Evaluations = FK + Jacobian calls (residual and Jacobian at one q share one).
"LSQ-LM-jit" runs the textbook LM of Madsen, Nielsen & Tingleff (2004, Alg. 3.16) on the same
r and Jacobian, compiled: ``(J^T J + mu I) h = -J^T r`` by Cholesky, gain ratio
``rho = (F(q) - F(q + h)) / (0.5 h^T (mu h - J^T r))`` with F = 0.5 ||r||^2, accept iff rho > 0,
then ``mu *= max(1/3, 1 - (2 rho - 1)^3)``, ``nu = 2``, else ``mu *= nu``, ``nu *= 2``; ``mu0 =
tau * max diag(J^T J)`` (tau 1e-3), the pose rows' diagonal. The joint limits enter as n more
residual rows, ``limit_weight * d_i`` (:func:`limit_residual`: d_i the signed distance in rad
from q_i to the nearest angle that moving into the limits by whole turns keeps unclipped; zero
inside the limits and on joints with a range of a turn or more), so on a redundant arm the LM
slides along the self-motion of a pose into the limits instead of converging beyond them
(clipping every iterate onto the limits instead, as TRAC-IK's KDL solver does, was tried and
lengthened the tail: the clipped LM stalls on a limit that its solution lies beyond). On
the league's Panda queries 88 % of the failed attempts had converged to a solution beyond a
limit (clipped into it, a miss); with the rows (weight 3) the 99.9th percentile of evaluations
to success falls from ~1,730 to ~620. Inside the limits the rows are zero and the steps are
the 12-row LM's bit for bit. An attempt stops when ``max |r_i| <= solver_tolerance`` (the limit
rows included), when a step no longer changes q, after ``max_iterations`` steps (default 50),
or when it *stalls*: the cost F has not halved over the last ``stall_steps`` accepted steps
(default 5; 0 = never), or over the last ``limit_stall_steps`` (default 2; 0 = the same
``stall_steps``) while a joint is beyond its limits (a limit row active), while F > 1e-6
(||r|| > ~1.4e-3: a slowly converging attempt near its solution is let run). A stalled attempt
is heading for a local minimum or a compromise between pose and limits (a non-redundant arm
whose nearest solution is beyond a limit: most missed first attempts end so, against a
limit), and a fresh start is cheaper, the more so from the seed library (below). With the
limit rows and the stall stop, on the league's 10,000 queries per arm, the 99.9th percentile of
evaluations to success was 361 on the Panda (from 1,731) and 203-510 on the other shipped arms
(from 328-858; no time limit, nominal start, uniform restarts); evaluations = the FK +
Jacobian calls. Restarts: after a missed first attempt, attempts 1..``library_seeds`` (default
8; 0 = none) start at the robot's seed library's configurations nearest the target
(:mod:`ikbench.solvers.peers.seed_library`, built once per robot from its model), the later
ones at uniform draws from the run's generator.
Python's per-call cost is what separates it from "LSQ-LM": same model, same restarts (LSQ-LM's
are uniform draws only). The
restarts, the success test (per-axis error <= ``epsilon``) and the time limit of both are those
of :mod:`ikbench.solvers.peers._restarts`; on a PoseProblem LSQ-LM-jit runs that loop compiled:
each attempt with its check, the best-so-far, the curves, the clock and the answer's measures
is :func:`restart_attempt`, and one call (:func:`restart_run`) runs attempt 0, the seed
library's lookup and the library's attempts; only the uniform restarts after those (drawn from
the run's generator in Python, one compiled call each) leave it (the numbers are the Python
loop's, bit for bit). What a call adds to its search is the
floor of a Python call (the timed call itself, one result record, the answer's sigma_min by a
Jacobi SVD) and a few memoised lookups: about 10 us around a ~25 us search on the league
protocol on an idle machine (``benchmarks/bench.py --only call_floor`` itemises it), 18-20 us at
a load average of ~4 on two cores (``benchmarks/call_overhead.py``). An evaluation inside the
search (FK + Jacobian, residual, damped step) costs 1.0-1.3 us on the league's 6- and 7-joint
arms at that load.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from ikbench.kinematics import chain_kernels, linalg_kernels, measure_kernels
from ikbench.kinematics.objective import PoseMeasures, PoseProblem
from ikbench.solvers._clock import monotonic_ns
from ikbench.solvers.base import (
    Budget,
    SolverResult,
    as_generator,
    check_initial_points,
    problem_bounds,
)
from ikbench.solvers.hyperparameters import Hyperparameter
from ikbench.solvers.levenberg_marquardt import normal_equations, solve_from_sums
from ikbench.solvers.peers import _restarts, library_pack, seed_library
from ikbench.solvers.peers._restarts import RESTART_HYPERPARAMETERS, RestartSolver
from ikbench.solvers.peers.seed_library import DIVERSITY, LIBRARY_SEEDS, library_for
from ikbench.solvers.seeding import initial_population

__all__ = [
    "LeastSquaresLM", "CompiledLeastSquaresLM", "residual_jacobian", "compiled_lm",
    "restart_attempt", "restart_run", "limit_residual", "LIMIT_WEIGHT", "STALL_STEPS",
    "LIMIT_STALL_STEPS",
]  # fmt: skip

LIMIT_WEIGHT = 3.0  # weight of the joint-limit rows (1/rad, against the pose rows)
STALL_STEPS = 5  # an attempt whose cost has not halved over this many accepted steps stops
LIMIT_STALL_STEPS = 2  # the same window while a joint is beyond its limits (a limit row active)
_STALL_FACTOR = 0.5
_STALL_FLOOR = 1e-6  # cost F below which an attempt is never stopped as stalled
_TURN = 2.0 * math.pi
_NEVER = 2**63 - 1  # ns: the deadline of a run without a time limit
_CURVE_CAPACITY = 16  # attempts the curve buffers hold before they grow
_STOP_REASONS = {1: "tolerance", 2: "time_limit", 3: "max_iterations"}  # restart_attempt's state


@njit(cache=True, inline="always")
def _residual_rows(T, J, p_target, R_target, r, Jr):
    """r (12,) and its Jacobian Jr (12, n) from q's flange pose T (4, 4) and geometric
    Jacobian J (6, n) (module docstring)."""
    n = J.shape[1]
    for i in range(3):
        r[i] = T[i, 3] - p_target[i]
        for j in range(3):
            r[3 + 3 * i + j] = T[i, j] - R_target[3 * i + j]
    for k in range(n):
        w0, w1, w2 = J[3, k], J[4, k], J[5, k]
        for i in range(3):
            Jr[i, k] = J[i, k]
        for j in range(3):  # column j of [w]x R is w x R[:, j]
            c0, c1, c2 = T[0, j], T[1, j], T[2, j]
            Jr[3 + j, k] = w1 * c2 - w2 * c1
            Jr[6 + j, k] = w2 * c0 - w0 * c2
            Jr[9 + j, k] = w0 * c1 - w1 * c0


@njit(cache=True)
def _residual_jacobian(q, codes, axes, origins, tip, p_target, R_target, T, J, r, Jr):
    """r (12,) and its Jacobian Jr (12, n) at q (n,) (module docstring); T, J are scratch."""
    chain_kernels.fk_jacobian(q, codes, axes, origins, tip, T, J)
    _residual_rows(T, J, p_target, R_target, r, Jr)


@njit(cache=True, inline="always")
def _lm_evaluation(q, codes, axes, origins, tip, p_target, R_target, T, J, r, Jr):
    """:func:`_residual_jacobian` inlined into :func:`compiled_lm`'s loop, without the shape
    checks (run once per attempt there): the same bits."""
    chain_kernels.fk_jacobian_unchecked(q, codes, axes, origins, tip, T, J)
    _residual_rows(T, J, p_target, R_target, r, Jr)


@njit(cache=True)
def _max_abs(r):
    m = 0.0
    for v in r:
        m = max(m, abs(v))
    return m


@njit(cache=True)
def limit_residual(q, lower, upper, weight, r):
    """The joint-limit rows of the residual, in place: r[12 + i] = weight * d_i, d_i the signed
    distance (rad) from q_i to the nearest angle that :func:`into_limits_inplace` keeps
    unclipped (0 inside, q_i - upper_i past the upper limit, q_i - lower_i - 2 pi (< 0) when the
    lower limit is nearer by whole turns; its derivative is 1 wherever d_i != 0); only joints
    whose range is shorter than a turn can miss (d_i = 0 otherwise, and for weight 0). Returns
    0.5 * sum of the rows squared (their share of the cost F)."""
    half_square = 0.0
    for i in range(q.shape[0]):
        d = 0.0
        if weight > 0.0 and upper[i] - lower[i] < _TURN:
            shifted = lower[i] + (q[i] - lower[i]) % _TURN
            if shifted > upper[i]:
                over, under = shifted - upper[i], lower[i] + _TURN - shifted
                d = over if over <= under else -under
        r[12 + i] = weight * d
        half_square += 0.5 * r[12 + i] * r[12 + i]
    return half_square


@njit(cache=True)
def _limit_jacobian(r, weight, Jr):
    """The diagonal of the joint-limit rows of Jr (12 + n, n): weight where r[12 + i] != 0."""
    n = Jr.shape[1]
    for i in range(n):
        Jr[12 + i, i] = weight if r[12 + i] != 0.0 else 0.0


@njit(cache=True)
def compiled_lm(
    q, codes, axes, origins, tip, p_target, R_target, tolerance, max_iterations, lower, upper,
    limit_weight, stall_steps, limit_stall_steps,
):  # fmt: skip
    """One LSQ-LM-jit attempt from q (n,), in place (module docstring; ``lower``, ``upper``
    (n,) rad the joint limits; the stall window is ``limit_stall_steps`` while a joint-limit
    row is active, if > 0, else ``stall_steps``); returns the number of FK + Jacobian
    evaluations. An accepted step swaps the current and candidate buffers (q, r, Jr) instead of
    copying them (the candidate's limit rows of Jr are rewritten at once, its pose rows were
    written by the evaluation); q ends in the caller's array. The normal equations' sums
    (Jr^T Jr, Jr^T r) are kept while steps are rejected (18-25 % of the solves on the league's
    UR5 and Panda queries): only the damped factorisation is redone for the new mu."""
    n = q.shape[0]
    T, J = np.empty((4, 4)), np.empty((6, n))
    r, Jr = np.zeros(12 + n), np.zeros((12 + n, n))  # pose rows, then joint-limit rows
    r_new, Jr_new = np.zeros(12 + n), np.zeros((12 + n, n))
    L, h, q_new = np.empty((n, n)), np.empty(n), np.empty(n)
    G, b, summed = np.empty((n, n)), np.empty(n), False  # the normal equations' sums
    accepted_costs = np.empty(max_iterations + 1)
    answer, in_answer = q, True  # the caller's array; q and q_new swap on every accepted step
    chain_kernels.check_fk_jacobian(q, codes, axes, origins, tip, T, J)
    _lm_evaluation(q, codes, axes, origins, tip, p_target, R_target, T, J, r[:12], Jr[:12])
    evaluations = 1
    cost = 0.5 * np.dot(r[:12], r[:12]) + limit_residual(q, lower, upper, limit_weight, r)
    _limit_jacobian(r, limit_weight, Jr)
    mu = 0.0
    for i in range(n):
        s = 0.0
        for k in range(12):
            s += Jr[k, i] * Jr[k, i]
        mu = max(mu, s)
    mu = 1e-3 * max(mu, 1e-12)
    nu = 2.0
    accepted_costs[0] = cost
    accepted = 0
    for _ in range(max_iterations):
        if _max_abs(r) <= tolerance:
            break
        limited = _max_abs(r[12:]) > 0.0  # the limit rows take part only when one is active
        window = limit_stall_steps if limited and limit_stall_steps > 0 else stall_steps
        if (window > 0 and accepted >= window and cost > _STALL_FLOOR
                and cost > _STALL_FACTOR * accepted_costs[accepted - window]):  # fmt: skip
            break
        if not summed:  # Jr^T Jr and Jr^T r of this point, kept while the steps are rejected
            if limited:
                normal_equations(Jr, r, G, b)
            else:
                normal_equations(Jr[:12], r[:12], G, b)
            summed = True
        if not solve_from_sums(G, b, mu, L, h):  # h = (Jr^T Jr + mu I)^-1 Jr^T r: step -h
            mu *= nu
            nu *= 2.0
            continue
        moved = False
        for i in range(n):
            q_new[i] = q[i] - h[i]
            moved = moved or q_new[i] != q[i]
        if not moved:
            break
        _lm_evaluation(
            q_new, codes, axes, origins, tip, p_target, R_target, T, J, r_new[:12], Jr_new[:12]
        )
        evaluations += 1
        cost_new = 0.5 * np.dot(r_new[:12], r_new[:12])
        cost_new += limit_residual(q_new, lower, upper, limit_weight, r_new)
        predicted = 0.0
        for i in range(n):  # 0.5 s^T (mu s - g) of the step s = -h, g = J^T r
            g_i = 0.0
            for k in range(12):
                g_i += Jr[k, i] * r[k]
            g_i += Jr[12 + i, i] * r[12 + i]
            predicted += 0.5 * h[i] * (mu * h[i] + g_i)
        rho = (cost - cost_new) / predicted if predicted > 0.0 else -1.0
        if rho > 0.0 and math.isfinite(cost_new):
            q, q_new = q_new, q
            r, r_new = r_new, r
            Jr, Jr_new = Jr_new, Jr
            in_answer, summed = not in_answer, False
            _limit_jacobian(r, limit_weight, Jr)
            cost = cost_new
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            nu = 2.0
            accepted += 1
            accepted_costs[accepted] = cost
        else:
            mu *= nu
            nu *= 2.0
    if not in_answer:
        answer[:] = q
    return evaluations


@njit(cache=True)
def into_limits_inplace(q, lower, upper):
    """q (n,) rad shifted by whole turns into [lower, upper] where possible, else clipped, in
    place: the compiled :func:`ikbench.solvers.peers._restarts.into_limits` (same arithmetic:
    Python's float modulo is numpy's, clip = min(max(x, lower), upper))."""
    for i in range(q.shape[0]):
        shifted = lower[i] + (q[i] - lower[i]) % (2.0 * math.pi)
        x = shifted if shifted <= upper[i] else q[i]
        q[i] = min(max(x, lower[i]), upper[i])


@njit(cache=True)
def restart_attempt(
    starts, lower, upper, codes, axes, origins, tip, p_target, R_target, penalty_code, eta, eps,
    residual_code, length_scale, root_form, tolerance, max_iterations, limit_weight, stall_steps,
    limit_stall_steps,
    epsilon, max_attempts, deadline_ns, k, seeded, population, work_size, best_q, state, curves,
    evaluations_curve,
):  # fmt: skip
    """Attempt k (0-based) of an LSQ-LM-jit run, folded into the run's state, in one call.

    LM from starts[0] (starts (m, n) rad; attempt 0 with ``seeded``: the caller's initial
    points, checked as :func:`ikbench.solvers.base.check_initial_points` checks them, at most
    ``population`` finite rows, row 0 clipped into the box), the answer q (n,) moved into the
    limits, evaluated by the problem's kernel
    (fitness and f_pose, the root form included, as ``PoseProblem.evaluate``) and checked (largest
    per-axis error): the same numbers as :func:`ikbench.solvers.peers._restarts.checked` of the
    Python attempt. The best-so-far (smallest error; ties keep the older) is best_q (n,) and
    state[:4] (state (10,)) = [error, fitness, f_pose, evaluations so far]; ``curves[:, k]``
    (2, > k) gets its fitness and f_pose, ``evaluations_curve[k]`` the run's evaluations.
    Returns (run, search end in CLOCK_MONOTONIC ns): run 0 = draw the next start, 1 = solved
    (every per-axis error <= epsilon), 2 = ``deadline_ns`` passed, 3 = attempts used up, -1 =
    the box [lower, upper] is not finite with lower < upper, -2 = the seed points are not (m <=
    population, n) finite rows (k = 0 only; nothing done, the caller raises). When the
    run ends (1-3), state[4:] gets best_q's six measures
    (:func:`ikbench.kinematics.measure_kernels.pose_measures`, ``PoseProblem.measures``;
    state[4] NaN if they are undefined), after the search's end is read."""
    n = lower.shape[0]
    best, measures = state[:4], state[4:]
    if k == 0:
        for i in range(n):
            if not (math.isfinite(lower[i]) and math.isfinite(upper[i]) and lower[i] < upper[i]):
                return -1, monotonic_ns()
        if not _restarts.seed_rows_ok(starts, population if seeded else 1, n):
            return -2, monotonic_ns()
    q, work = starts[0].copy(), np.empty(work_size)  # linalg_kernels.workspace_size(n)
    if k == 0:
        if seeded:  # numpy's clip: min(max(x, lower), upper)
            for i in range(n):
                q[i] = min(max(q[i], lower[i]), upper[i])
        best_q[:] = q
        best[0], best[1], best[2], best[3] = np.inf, np.inf, np.inf, 0.0
    used = compiled_lm(q, codes, axes, origins, tip, p_target, R_target, tolerance,
                       max_iterations, lower, upper, limit_weight, stall_steps,
                       limit_stall_steps)  # fmt: skip
    into_limits_inplace(q, lower, upper)
    fitness, f_pose = np.empty(1), np.empty(1)
    chain_kernels.evaluate_population(q.reshape((1, n)), codes, axes, origins, tip, p_target,
                                      R_target, penalty_code, eta, eps, residual_code,
                                      length_scale, fitness, f_pose, work)  # fmt: skip
    if root_form:  # as PoseProblem.evaluate: the matrix residual f_pose^2 swapped for f_pose
        fitness[0] += f_pose[0] - f_pose[0] * f_pose[0]
    T_d, T, J = _restarts.target_frame(p_target, R_target), np.empty((4, 4)), np.empty((6, n))
    position, orientation = _restarts._axis_errors(q, codes, axes, origins, tip, T_d, T, J)
    error = max(position, orientation)
    best[3] += used + 1  # the LM's FK + Jacobian calls and the problem's evaluation
    improved = error < best[0]
    if improved:
        best_q[:] = q
        best[0], best[1], best[2] = error, fitness[0], f_pose[0]
    curves[0, k] = best[1]
    curves[1, k] = best[2]
    evaluations_curve[k] = np.int64(best[3])
    run = 0
    if error <= epsilon:
        run = 1
    elif monotonic_ns() >= deadline_ns:
        run = 2
    elif k + 1 >= max_attempts:
        run = 3
    ended = monotonic_ns()
    if run == 0:
        return run, ended
    if improved:  # T, J are best_q's (fk_jacobian in _axis_errors)
        measure_kernels.frame_measures(T, J, p_target, R_target, penalty_code, eta, eps,
                                       residual_code, length_scale, root_form,
                                       measures)  # fmt: skip
    elif not measure_kernels.pose_measures(
        best_q, codes, axes, origins, tip, p_target, R_target, penalty_code, eta, eps,
        residual_code, length_scale, root_form, measures,
    ):  # fmt: skip
        measures[0] = np.nan
    return run, ended


@njit(cache=True)
def restart_run(
    starts, lower, upper, codes, axes, origins, tip, p_target, R_target, penalty_code, eta, eps,
    residual_code, length_scale, root_form, tolerance, max_iterations, limit_weight, stall_steps,
    limit_stall_steps,
    epsilon, max_attempts, deadline_ns, seeded, population, work_size, best_q, state, curves,
    evaluations_curve, library_floats, library_ints, m, diversity,
):  # fmt: skip
    """Attempt 0 of an LSQ-LM-jit run and, if it missed, its library attempts, in one call.

    The arguments up to ``evaluations_curve`` are :func:`restart_attempt`'s (without k and
    with curves (2, > m) wide enough); then the robot's packed seed library
    (``SeedLibrary.packed``), m >= 0 (the ``library_seeds`` setting) and the lookup's
    ``diversity``. Runs :func:`restart_attempt` for attempt 0; while the run goes on (run 0)
    and m > 0, looks up the library's k <= m seeds of the target once
    (:func:`seed_library.library_seeds`) and runs attempts 1..k from them in order, the calls
    that :meth:`CompiledLeastSquaresLM.solve` made from Python one at a time before (so the same
    bits). Returns (run, search end ns, the next attempt's index): when run is 0 the caller goes
    on with uniform draws from that attempt on (nothing here draws from a generator).

    The constants passed to :func:`restart_attempt` are typed values (np.int64, np.bool_):
    numba compiles a callee once per literal argument (Literal[int](0) is a type of its own),
    and three such copies of the attempt (each inlining the LM) took 5-7 s of compile each."""
    run, ended = restart_attempt(
        starts, lower, upper, codes, axes, origins, tip, p_target, R_target, penalty_code, eta,
        eps, residual_code, length_scale, root_form, tolerance, max_iterations, limit_weight,
        stall_steps, limit_stall_steps, epsilon, max_attempts, deadline_ns, np.int64(0), seeded,
        population, work_size, best_q, state, curves, evaluations_curve,
    )  # fmt: skip
    k = np.int64(1)
    if run != 0 or m == 0:
        return run, ended, k
    seeds = np.empty((m, lower.shape[0]))
    found = seed_library.library_seeds(p_target, R_target,
                                       *library_pack.lookup_args(library_floats, library_ints),
                                       lower, upper, diversity, seeds)  # fmt: skip
    while run == 0 and k <= found:
        run, ended = restart_attempt(
            seeds[k - 1 : k], lower, upper, codes, axes, origins, tip, p_target, R_target,
            penalty_code, eta, eps, residual_code, length_scale, root_form, tolerance,
            max_iterations, limit_weight, stall_steps, limit_stall_steps, epsilon, max_attempts,
            deadline_ns, k, np.bool_(False), np.int64(1), work_size, best_q, state, curves,
            evaluations_curve,
        )  # fmt: skip
        k += 1
    return run, ended, k


def _curve_buffers(capacity: int) -> tuple[np.ndarray, np.ndarray]:
    """Empty curve buffers of a compiled LSQ-LM-jit run for ``capacity`` attempts: (best fitness and
    f_pose (2, capacity), evaluations (capacity,) int64)."""
    return np.empty((2, capacity)), np.empty(capacity, dtype=np.int64)


def _grown(curves: np.ndarray, evaluations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_curve_buffers` of twice the capacity holding the given buffers' entries."""
    bigger, more = _curve_buffers(2 * evaluations.shape[0])
    bigger[:, : curves.shape[1]] = curves
    more[: evaluations.shape[0]] = evaluations
    return bigger, more


def _target_args(robot, target) -> tuple:
    """The kernels' arguments after q: the chain arrays (chain_kernels.chain_arrays) of
    ``robot``, then the target's position p_d (3,) m and row-major rotation R_d (9,)."""
    return (*chain_kernels.chain_arrays(robot), linalg_kernels.kernel_array(target.position),
            linalg_kernels.kernel_array(target.rotation, (9,)))  # fmt: skip


def _tiny_args(n: int = 2) -> list:
    """Kernel arguments of an n-joint toy arm and target, to compile the kernels."""
    return [*chain_kernels.tiny_chain(n), np.zeros(3), np.eye(3).ravel()]


class _Model:
    """Residual and Jacobian of one target, computed once per q (scipy asks for them apart)."""

    def __init__(self, robot, target) -> None:
        n = robot.n_joints
        self.args = _target_args(robot, target)
        self.T, self.J = np.empty((4, 4)), np.empty((6, n))
        self.r, self.Jr = np.empty(12), np.empty((12, n))
        self.q = np.full(n, np.nan)
        self.calls = 0

    def _at(self, q) -> None:
        if not np.array_equal(q, self.q):
            self.q = np.array(q, dtype=np.float64, order="C")
            _residual_jacobian(self.q, *self.args, self.T, self.J, self.r, self.Jr)
            self.calls += 1

    def residual(self, q) -> np.ndarray:
        self._at(q)
        return self.r.copy()

    def jacobian(self, q) -> np.ndarray:
        self._at(q)
        return self.Jr.copy()


def residual_jacobian(robot, target, q) -> tuple[np.ndarray, np.ndarray]:
    """(r (12,), dr/dq (12, n)) of ``target`` at q (n,) rad (module docstring)."""
    model = _Model(robot, target)
    return model.residual(np.asarray(q, dtype=np.float64)), model.jacobian(q)


_POPULATION = Budget().population  # the bound on initial points' rows without a budget
_NO_LIBRARY = (np.empty(0), np.zeros(7, dtype=np.int64))  # packed arrays of a run without one
_FLOAT64 = np.dtype(np.float64)


def _is_seed_array(points) -> bool:
    """Whether initial points can go to :func:`restart_attempt` as they are: a C-contiguous
    float64 ndarray of k >= 1 rows (its shape and values are checked there)."""
    return (type(points) is np.ndarray and points.ndim == 2 and points.dtype is _FLOAT64
            and points.shape[0] > 0 and points.flags.c_contiguous)  # fmt: skip


def _raise_bad_start(problem, initial_points, population: int) -> None:
    """Raise the ValueError of a run whose first compiled call refused its box or seed
    points: the one :func:`check_initial_points` or :func:`problem_bounds` gives."""
    check_initial_points(initial_points, population, problem.lower, problem.upper)  # the points
    problem_bounds(problem)  # the box
    raise ValueError("LSQ-LM-jit: the start point is not n finite joint values (rad)")


def _tolerance(default: float) -> Hyperparameter:
    return Hyperparameter("solver_tolerance", default, "The local solver's stop tolerance.",
                          exclusive_minimum=0.0)  # fmt: skip


class LeastSquaresLM(RestartSolver):
    name = "LSQ-LM"
    HYPERPARAMETERS = (
        *RESTART_HYPERPARAMETERS,
        Hyperparameter("method", "lm", "scipy.optimize.least_squares method: lm (MINPACK, no "
                       "bounds) or trf (within the joint limits).", choices=("lm", "trf")),
        _tolerance(1e-12),
        Hyperparameter("max_nfev", 100, "Residual evaluations per attempt at most.", minimum=1),
    )  # fmt: skip

    def attempt(self, problem, hp):
        # imported here: the workflow's config check imports this module in Snakemake's own
        # process (to resolve the peers' hyperparameters), which never solves
        from scipy.optimize import least_squares

        model = _Model(problem.robot, problem.target)
        lower, upper = problem_bounds(problem)
        tol = hp["solver_tolerance"]
        bounds = (lower, upper) if hp["method"] == "trf" else (-np.inf, np.inf)

        def attempt(q0):
            calls = model.calls
            res = least_squares(
                model.residual, q0, jac=model.jacobian, method=hp["method"], bounds=bounds,
                xtol=tol, ftol=tol, gtol=tol, max_nfev=hp["max_nfev"],
            )  # fmt: skip
            return res.x, model.calls - calls

        return attempt

    @staticmethod
    def warm_up() -> None:
        """Compile (or load) the residual and error kernels outside any timing."""
        _restarts.warm_up()
        n = 2
        _residual_jacobian(np.zeros(n), *_tiny_args(n), np.empty((4, 4)), np.empty((6, n)),
                           np.empty(12), np.empty((12, n)))  # fmt: skip


class CompiledLeastSquaresLM(RestartSolver):
    name = "LSQ-LM-jit"
    HYPERPARAMETERS = (
        *RESTART_HYPERPARAMETERS,
        _tolerance(1e-10),
        Hyperparameter("max_iterations", 50, "LM steps per attempt at most.", minimum=1),
        Hyperparameter("limit_weight", LIMIT_WEIGHT, "Weight of the joint-limit residual rows "
                       "(0: none).", minimum=0.0),
        Hyperparameter("stall_steps", STALL_STEPS, "An attempt stops once its cost has not "
                       "halved over this many accepted steps (0: never).", minimum=0),
        Hyperparameter("limit_stall_steps", LIMIT_STALL_STEPS, "The stall window while a joint "
                       "is beyond its limits, in accepted steps (0: never).", minimum=0),
        Hyperparameter("library_seeds", LIBRARY_SEEDS, "Restarts 1..m start at the seed "
                       "library's configurations nearest the target (0: uniform draws only).",
                       minimum=0),
    )  # fmt: skip

    def _library(self, robot):
        """The seed library of ``robot`` (:func:`library_for`), remembered for its chain."""
        chain = robot.chain
        known = self.__dict__.get("_seed_library")
        if known is None or known[0] is not chain:
            known = self._seed_library = (chain, library_for(chain))
        return known[1]

    def prepare(self, problem) -> None:
        """Build the seed library of ``problem``'s robot (kept per chain) outside any timing;
        a solve builds it on its first call otherwise."""
        self._library(problem.robot)

    def restart_seeds(self, problem, hp):
        """Attempts 1..``library_seeds`` start at the seed library's configurations nearest
        the target (:mod:`ikbench.solvers.peers.seed_library`); 0 = uniform draws only."""
        m = int(hp["library_seeds"])
        if m == 0:
            return None
        library = self._library(problem.robot)
        lower, upper = problem_bounds(problem)
        target = problem.target
        return lambda: library.seeds(target.position, target.rotation.ravel(), lower, upper, m)

    @staticmethod
    def method_args(hp: dict) -> tuple:
        """An attempt's settings after the limits, as :func:`compiled_lm` takes them."""
        return float(hp["limit_weight"]), int(hp["stall_steps"]), int(hp["limit_stall_steps"])

    def attempt(self, problem, hp):
        args = _target_args(problem.robot, problem.target)
        lower, upper = problem_bounds(problem)
        tol, cap = float(hp["solver_tolerance"]), int(hp["max_iterations"])
        method = (lower, upper, *self.method_args(hp))

        def attempt(q0):
            q = np.array(q0, dtype=np.float64, order="C")
            return q, compiled_lm(q, *args, tol, cap, *method)

        return attempt

    def _settings(self, hyperparameters) -> tuple[dict, tuple]:
        """(hp, the settings :func:`restart_attempt` takes after the problem's arguments) of
        ``hyperparameters``; the last call's pair again when given the same mapping unchanged
        (a league or shard passes one dict to every call: no resolve work per call)."""
        last = self.__dict__.get("_last_settings")
        if last is not None and last[0] is hyperparameters and last[1] == hyperparameters:
            return last[2]
        hp = self.resolve(hyperparameters)
        settings = (float(hp["solver_tolerance"]), int(hp["max_iterations"]),
                    *self.method_args(hp), float(hp["epsilon"]), hp["max_attempts"])  # fmt: skip
        found = (hp, settings)
        copy = None if hyperparameters is None else dict(hyperparameters)
        self._last_settings = (hyperparameters, copy, found)
        return found

    def solve(self, problem, hyperparameters=None, budget=None, rng=None, *, initial_points=None):
        """A PoseProblem's run in compiled calls: attempt 0 and the seed library's attempts in
        one (:func:`restart_run`), then one :func:`restart_attempt` per uniform restart, its
        start drawn here from ``rng`` as :func:`_restarts.restart_search` draws it; any other
        problem takes the Python composition of :meth:`attempt`. The search
        (``search_s``) runs from the first attempt's call to the end of the last attempt's
        check; the answer's measures, computed after it in the same call, are not search.
        Initial points given as a C-contiguous float64 (k >= 1, n) array are checked and
        clipped by the first compiled call; anything else as :func:`check_initial_points`."""
        if not isinstance(problem, PoseProblem):
            return super().solve(problem, hyperparameters, budget, rng,
                                 initial_points=initial_points)  # fmt: skip
        hp, settings = self._settings(hyperparameters)
        rng = as_generator(rng)
        m = int(hp["library_seeds"])
        library = self._library(problem.robot) if m else None  # built before any search
        population = _POPULATION if budget is None else budget.population
        seeded = _is_seed_array(initial_points)
        starts = initial_points if seeded else _restarts.start_point(
            hp["q0"], problem, rng, initial_points, budget, (problem.lower, problem.upper)
        )[None]  # fmt: skip
        n, attempts = problem.n_dims, settings[-1]
        best_q, state = np.empty(n), np.empty(10)
        curves, evaluations_curve = _curve_buffers(min(attempts, max(_CURVE_CAPACITY, m + 1)))
        args = (*problem.run_args, *settings)
        floats, ints = _NO_LIBRARY if library is None else library.packed
        work_size = linalg_kernels.workspace_size(n)
        limit = None if budget is None else budget.time_limit
        started = time.perf_counter_ns()  # CLOCK_MONOTONIC, the kernel's clock
        deadline = _NEVER if limit is None else min(_NEVER, started + round(limit * 1e9))
        run, ended, k = restart_run(starts, *args, deadline, seeded, population, work_size,
                                    best_q, state, curves, evaluations_curve, floats, ints, m,
                                    DIVERSITY)  # fmt: skip
        while run == 0:  # the library's seeds are used up: uniform draws, one call each
            if k == curves.shape[1]:
                curves, evaluations_curve = _grown(curves, evaluations_curve)
            starts = initial_population(rng, 1, problem.lower, problem.upper)
            run, ended = restart_attempt(starts, *args, deadline, k, False, 1, work_size, best_q,
                                         state, curves, evaluations_curve)  # fmt: skip
            k += 1
        if run < 0:
            _raise_bad_start(problem, initial_points, population)
        _, fitness, f_pose, evaluations, *values = state.tolist()
        measures = PoseMeasures(*values) if math.isfinite(values[0]) else problem.measures(best_q)
        return SolverResult(
            q=best_q,
            fitness=fitness,
            f_pose=f_pose,
            measures=measures,
            best_fitness=curves[0, :k],
            best_f_pose=curves[1, :k],
            evaluations_curve=evaluations_curve[:k],
            evaluations=int(evaluations),
            iterations=k - 1,
            stop_reason=_STOP_REASONS[run],
            search_s=1e-9 * (ended - started),
            solver=self.name,
            info={"attempts": k},
        )

    @staticmethod
    def warm_up() -> None:
        LeastSquaresLM.warm_up()
        seed_library.warm_up()
        n = 2
        tiny, lower, upper = _tiny_args(n), -np.ones(n), np.ones(n)
        compiled_lm(
            np.zeros(n), *tiny, 1e-10, 3, lower, upper, LIMIT_WEIGHT, STALL_STEPS, LIMIT_STALL_STEPS
        )
        curves, evaluations_curve = _curve_buffers(1)
        settings = (1, 1000.0, 1e-4, 0, 0.25, False, 1e-10, 3, LIMIT_WEIGHT, STALL_STEPS,
                    LIMIT_STALL_STEPS, 1e-5, 1, _NEVER)  # fmt: skip
        work = (linalg_kernels.workspace_size(n), np.empty(n), np.empty(10), curves,
                evaluations_curve)  # fmt: skip
        restart_attempt(np.zeros((1, n)), lower, upper, *tiny, *settings, 0, True, 30, *work)
        restart_run(np.zeros((1, n)), lower, upper, *tiny, *settings, True, 30, *work,
                    *_NO_LIBRARY, 0, DIVERSITY)  # fmt: skip
