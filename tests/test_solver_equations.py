"""Each solver's defining equations, one update step at a time, against a direct NumPy
transcription of the published scheme fed with the same random draws.

The metaheuristics draw every random number from one xoshiro256** stream
(:mod:`ikbench.solvers._random`). :class:`Draws` replays a copy of that stream in Python, so a
reference written from the published equations (as the solver docstrings state them, draw order
included) sees the very numbers the kernel saw; any change to a schedule, an update, a selection
or a rate changes the step and fails here. LM is checked against ``numpy.linalg.solve`` and a
NumPy loop over the robot's reference FK and Jacobian.
Steps are driven through the solvers' own hooks (``start``, ``propose``, ``accept``), so the
schedules computed from t and T_max are pinned too, not only the kernels.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikbench.kinematics.pose import Pose
from ikbench.solvers import _random
from ikbench.solvers.alo import ALO
from ikbench.solvers.base import Budget
from ikbench.solvers.ga import GA
from ikbench.solvers.gwo import GWO
from ikbench.solvers.jade import JADE
from ikbench.solvers.levenberg_marquardt import LMSettings, _damped_step, solve_lm
from ikbench.solvers.pso import PSO

RTOL = 1e-12  # the references reorder a few float operations; any real change is far larger


class Draws:
    """A copy of a solver's random stream, drawn from Python in the order the docstrings give."""

    def __init__(self, stream: np.ndarray) -> None:
        self.state = stream.copy()

    def u(self) -> float:
        return float(_random.uniform(self.state))

    def below(self, n: int) -> int:
        return int(_random.below(self.state, n))

    def normal(self) -> float:
        return float(_random.normal(self.state))

    def cauchy(self, loc: float, scale: float) -> float:
        return float(_random.cauchy(self.state, loc, scale))

    def word(self) -> int:
        return int(_random.next_u64(self.state))


def sphere(x: np.ndarray) -> np.ndarray:
    return np.sum(x * x, axis=1)


def started(solver, hp=None, n_pop=8, n_dims=3, t_max=40, seed=0, fitness=None):
    """``solver.start`` on a random population in [-pi, pi]^n (sphere fitness unless given)."""
    rng = np.random.default_rng(seed)
    lower, upper = np.full(n_dims, -np.pi), np.full(n_dims, np.pi)
    population = rng.uniform(lower, upper, (n_pop, n_dims))
    fitness = sphere(population) if fitness is None else np.asarray(fitness, dtype=float)
    stream = _random.new_stream(rng)
    budget = Budget(population=n_pop, max_iterations=t_max, stagnation=None)
    state = solver.start(
        solver.resolve(hp), budget, lower, upper, population, fitness, fitness.copy(), stream
    )
    return state, lower, upper


# ============================================================================ PSO
def pso_reference(x, v, pbest, gbest, w, c1, c2, v_max, lower, upper, draws):
    """Shi and Eberhart: v <- w v + c1 r1 (pbest - x) + c2 r2 (gbest - x), clamped; x <- x + v,
    clipped. r1, r2 drawn per particle and dimension (r1 first)."""
    r = np.array([[[draws.u(), draws.u()] for _ in range(x.shape[1])] for _ in range(x.shape[0])])
    r1, r2 = r[..., 0], r[..., 1]
    v_new = w * v + c1 * r1 * (pbest - x) + c2 * r2 * (gbest - x)
    v_new = np.clip(v_new, -v_max, v_max)
    return np.clip(x + v_new, lower, upper), v_new


def pso_state_with_distinct_bests(hp=None, t_max=40, seed=1):
    state, lower, upper = started(PSO(), hp, t_max=t_max, seed=seed)
    rng = np.random.default_rng(seed + 100)
    state.velocity[:] = rng.uniform(-1.0, 1.0, state.velocity.shape)
    state.pbest[:] = rng.uniform(lower, upper, state.pbest.shape)
    state.gbest[:] = rng.uniform(lower, upper)
    return state, lower, upper


@pytest.mark.parametrize("t", [1, 2, 20, 40])
def test_pso_step_is_the_ldw_velocity_equation(t):
    solver, t_max = PSO(), 40
    state, lower, upper = pso_state_with_distinct_bests(t_max=t_max)
    w = 0.9 - (0.9 - 0.4) * (t - 1) / t_max
    expected_x, expected_v = pso_reference(
        state.candidates.copy(), state.velocity.copy(), state.pbest, state.gbest,
        w, 1.8, 2.0, 0.5 * (upper - lower), lower, upper, Draws(state.stream),
    )  # fmt: skip
    solver.propose(state, t)
    np.testing.assert_allclose(state.velocity, expected_v, rtol=RTOL, atol=1e-15)
    np.testing.assert_allclose(state.candidates, expected_x, rtol=RTOL, atol=1e-15)


def test_pso_inertia_falls_linearly_from_w_max_to_w_min():
    """With x = pbest = gbest the step is v <- w_t v: w_t = w_max - (w_max - w_min)(t-1)/T."""
    solver, t_max = PSO(), 50
    state, _, _ = started(solver, t_max=t_max)
    point = np.array([0.3, -0.2, 0.1])
    v0 = np.array([0.01, -0.02, 0.03])
    measured = []
    for t in range(1, t_max + 1):
        state.candidates[:], state.pbest[:], state.gbest[:] = point, point, point
        state.velocity[:] = v0
        solver.propose(state, t)
        measured.append(state.velocity[0] / v0)
    measured = np.array(measured)  # (T, n): every dimension scaled by the same w_t
    expected = 0.9 - 0.5 * np.arange(t_max) / t_max
    np.testing.assert_allclose(measured, np.repeat(expected[:, None], 3, axis=1), rtol=1e-12)
    assert measured[0, 0] == pytest.approx(0.9) and measured[-1, 0] == pytest.approx(0.41)


@pytest.mark.parametrize("pulled_by", ["c1", "c2"])
def test_pso_c1_pulls_to_the_personal_best_and_c2_to_the_global_best(pulled_by):
    """From rest with only one coefficient non-zero, every particle moves towards (and not past)
    its personal best (c1) or the swarm's best (c2), by the documented r draw."""
    hp = {"c1": 1.0, "c2": 0.0} if pulled_by == "c1" else {"c1": 0.0, "c2": 1.0}
    hp["v_max_fraction"] = 1.0  # no clamping: |step| <= |target - x| <= upper - lower
    solver = PSO()
    state, _, _ = pso_state_with_distinct_bests(hp)
    state.velocity[:] = 0.0
    x0 = state.candidates.copy()
    target = state.pbest.copy() if pulled_by == "c1" else np.broadcast_to(state.gbest, x0.shape)
    draws = Draws(state.stream)
    r = np.array([[[draws.u(), draws.u()] for _ in range(3)] for _ in range(x0.shape[0])])
    solver.propose(state, 1)
    step = state.candidates - x0
    np.testing.assert_allclose(step, r[..., 0 if pulled_by == "c1" else 1] * (target - x0))
    assert np.all(np.abs(step) <= np.abs(target - x0))


def test_pso_bests_update_strictly_and_synchronously():
    solver = PSO()
    state, _, _ = started(solver, fitness=[5.0, 4.0, 3.0, 6.0, 7.0, 8.0, 9.0, 2.0])
    x = state.candidates
    x[:] = np.arange(24.0).reshape(8, 3) / 10.0
    new = np.array([4.0, 1.5, 3.0, 5.0, 1.0, 8.5, 9.0, 2.0])  # ties (3.0, 9.0, 2.0) keep the old
    before = state.pbest.copy()
    solver.accept(state, 1, new, new)
    improved = new < np.array([5.0, 4.0, 3.0, 6.0, 7.0, 8.0, 9.0, 2.0])
    np.testing.assert_array_equal(state.pbest[improved], x[improved])
    np.testing.assert_array_equal(state.pbest[~improved], before[~improved])
    np.testing.assert_array_equal(state.gbest, x[4])
    assert state.gbest_value[0] == 1.0


# ============================================================================ GWO
def gwo_reference(x, leaders, a, lower, upper, draws):
    """Mirjalili 2014: per wolf, dimension and leader (alpha, beta, delta) fresh r1, r2;
    A = 2 a r1 - a, C = 2 r2, D = |C L - X|, X_L = L - A D; X = mean of the three, clipped."""
    out = np.empty_like(x)
    for i in range(x.shape[0]):
        for j in range(x.shape[1]):
            moves = []
            for k in range(3):
                r1, r2 = draws.u(), draws.u()
                big_a, big_c = 2.0 * a * r1 - a, 2.0 * r2
                moves.append(leaders[k, j] - big_a * abs(big_c * leaders[k, j] - x[i, j]))
            out[i, j] = np.clip(np.mean(moves), lower[j], upper[j])
    return out


@pytest.mark.parametrize("t", [1, 2, 10, 21, 39, 40])
def test_gwo_step_and_a_falling_linearly_from_2_to_0(t):
    solver, t_max = GWO(), 40
    state, lower, upper = started(solver, t_max=t_max, seed=2)
    a = 2.0 - 2.0 * (t - 1) / t_max
    expected = gwo_reference(
        state.candidates.copy(), state.leaders.copy(), a, lower, upper, Draws(state.stream)
    )
    solver.propose(state, t)
    np.testing.assert_allclose(state.candidates, expected, rtol=RTOL, atol=1e-15)


def test_gwo_a_schedule_follows_its_hyperparameters():
    solver, t_max = GWO(), 10
    state, lower, upper = started(solver, {"a_initial": 1.5, "a_final": 0.5}, t_max=t_max)
    for t in (1, 6, 10):
        a = 1.5 - 1.0 * (t - 1) / t_max
        expected = gwo_reference(
            state.candidates.copy(), state.leaders.copy(), a, lower, upper, Draws(state.stream)
        )
        solver.propose(state, t)
        np.testing.assert_allclose(state.candidates, expected, rtol=RTOL, atol=1e-15)


@pytest.mark.parametrize(
    "cascade, fitness, expected",
    [
        # no cascade (GWO.m): 5 -> a; 3 -> a; 4 -> b; 1 -> a; 2 -> b; 3.5 -> d
        (False, [5, 3, 4, 1, 2, 3.5], {"alpha": (3, 1.0), "beta": (4, 2.0), "delta": (5, 3.5)}),
        # cascade (EvoloPy): a new alpha pushes alpha -> beta -> delta; 3.5 > delta = 3 is dropped
        (True, [5, 3, 4, 1, 2, 3.5], {"alpha": (3, 1.0), "beta": (4, 2.0), "delta": (1, 3.0)}),
        # strict comparisons: a tie with alpha or beta replaces nothing
        (False, [5, 3, 3, 4, 4, 6], {"alpha": (1, 3.0), "beta": (3, 4.0), "delta": (5, 6.0)}),
    ],
)
def test_gwo_alpha_beta_delta_update(cascade, fitness, expected):
    state, _, _ = started(GWO(), {"cascade": cascade}, n_pop=6, fitness=fitness)
    for row, (name, (wolf, score)) in enumerate(expected.items()):
        assert state.scores[row] == score, name
        np.testing.assert_array_equal(state.leaders[row], state.candidates[wolf], err_msg=name)


def test_gwo_leaders_survive_a_worse_generation_and_wolves_are_not_greedy():
    solver = GWO()
    state, _, _ = started(solver, n_pop=6, fitness=[5.0, 3.0, 4.0, 1.0, 2.0, 3.5])
    leaders = state.leaders.copy()
    solver.propose(state, 1)
    moved = state.candidates.copy()
    solver.accept(state, 1, np.full(6, 10.0), np.full(6, 10.0))
    np.testing.assert_array_equal(state.leaders, leaders)
    np.testing.assert_array_equal(solver.members(state)[0], moved)


# ============================================================================ GA
def ga_reference(pop, fitness, m, hp, sigma, lower, upper, draws):
    """Binary (k-ary) tournament, BLX-alpha with probability pc per pair, per-gene Gaussian
    mutation with probability pm, clip; draws in the order of the GA docstring."""

    def tournament():
        best = draws.below(len(fitness))
        for _ in range(hp["tournament_size"] - 1):
            k = draws.below(len(fitness))
            if fitness[k] < fitness[best]:
                best = k
        return best

    alpha, n_dims = hp["blx_alpha"], pop.shape[1]
    children, crossed = np.empty((m, n_dims)), []
    for c in range(0, m, 2):
        parents = (tournament(), tournament())
        cross = draws.u() < hp["pc"]
        crossed.append(cross)
        low, high = np.minimum(pop[parents[0]], pop[parents[1]]), np.maximum(*pop[list(parents)])
        span = high - low
        for k in range(min(2, m - c)):
            if cross:
                u = np.array([draws.u() for _ in range(n_dims)])
                left, right = low - alpha * span, high + alpha * span  # U[left, right]
                children[c + k] = left + u * (right - left)
            else:
                children[c + k] = pop[parents[k]]
    for c in range(m):
        for j in range(n_dims):
            if draws.u() < hp["pm"]:
                children[c, j] += sigma[j] * draws.normal()
    return np.clip(children, lower, upper), crossed


@pytest.mark.parametrize(
    "hp",
    [
        {},
        {"pc": 0.5, "pm": 0.4},
        {"pc": 1.0, "pm": 0.0, "tournament_size": 3, "elites": 1},
        {"pc": 0.0, "pm": 1.0, "elites": 0},
    ],
)
def test_ga_generation_is_tournament_blx_and_gaussian_mutation(hp):
    solver = GA()
    state, lower, upper = started(solver, hp, n_pop=11, n_dims=4, seed=3)  # odd m for elites 2
    full = solver.resolve(hp)
    m = 11 - full["elites"]
    sigma = full["mutation_scale"] * (upper - lower)
    expected, _ = ga_reference(
        state.population.copy(), state.fitness.copy(), m, full, sigma, lower, upper,
        Draws(state.stream),
    )  # fmt: skip
    children = solver.propose(state, 1)
    assert children.shape == (m, 4)
    np.testing.assert_allclose(children, expected, rtol=RTOL, atol=1e-15)


def ga_children(hp, n_pop=4001, n_dims=6, seed=4):
    solver = GA()
    state, _, _ = started(solver, {"elites": 1, **hp}, n_pop=n_pop, n_dims=n_dims, seed=seed)
    return state.population.copy(), solver.propose(state, 1).copy()


@pytest.mark.parametrize("pc", [0.0, 0.3, 0.85, 1.0])
def test_ga_crosses_a_fraction_pc_of_the_pairs(pc):
    """pm = 0: an uncrossed child is a copy of a parent (a row of the population); a crossed one
    is not. A pair whose tournaments picked the same parent twice (identical children, crossed
    or not) says nothing and is left out. About 2000 pairs, so the crossed fraction is pc within
    5 standard deviations (<= 0.06)."""
    population, children = ga_children({"pc": pc, "pm": 0.0})
    is_copy = (children[:, None, :] == population[None, :, :]).all(axis=2).any(axis=1)
    pair_copy = is_copy.reshape(-1, 2)
    assert np.all(pair_copy[:, 0] == pair_copy[:, 1])  # both children of a pair alike
    pairs = children.reshape(-1, 2, children.shape[1])
    informative = ~(pairs[:, 0] == pairs[:, 1]).all(axis=1)
    assert informative.sum() > 1990
    crossed = 1.0 - pair_copy[informative, 0].mean()
    assert crossed == pytest.approx(pc, abs=5 * math.sqrt(pc * (1 - pc) / 2000) + 1e-12)


@pytest.mark.parametrize("pm", [0.0, 0.05, 0.3, 1.0])
def test_ga_mutates_a_fraction_pm_of_the_genes(pm):
    """pc = 0: children start as parent copies; a gene differs from every parent's gene at that
    position only if it was mutated. 24,000 genes: the fraction is pm within 5 sd (<= 0.015)."""
    population, children = ga_children({"pc": 0.0, "pm": pm})
    changed = ~(children[:, None, :] == population[None, :, :]).any(axis=1)  # (m, n)
    assert changed.mean() == pytest.approx(
        pm, abs=5 * math.sqrt(pm * (1 - pm) / changed.size) + 1e-12
    )


def test_ga_elites_pass_unchanged_and_children_replace_the_rest():
    solver = GA()
    fitness = [4.0, 1.0, 3.0, 1.0, 0.5, 2.0, 6.0, 5.0]  # best: row 4, then row 1 (tie with 3)
    state, _, _ = started(solver, {"elites": 2}, n_pop=8, fitness=fitness)
    old = state.population.copy()
    children = solver.propose(state, 1).copy()
    child_fitness = np.arange(6.0) + 10.0
    solver.accept(state, 1, child_fitness, child_fitness)
    np.testing.assert_array_equal(state.population[:2], old[[4, 1]])
    np.testing.assert_array_equal(state.fitness[:2], [0.5, 1.0])
    np.testing.assert_array_equal(state.population[2:], children)
    np.testing.assert_array_equal(state.fitness[2:], child_fitness)


def test_ga_tournament_picks_the_best_of_its_draws():
    """A huge tournament always finds the best individual; without crossover and mutation
    every child is then a copy of it. A tournament of 1 is uniform selection: all copies of
    drawn rows, several different ones."""
    population, children = ga_children({"pc": 0.0, "pm": 0.0, "tournament_size": 400}, n_pop=9)
    best = population[np.argmin(sphere(population))]
    np.testing.assert_array_equal(children, np.broadcast_to(best, children.shape))
    population, children = ga_children({"pc": 0.0, "pm": 0.0, "tournament_size": 1}, n_pop=41)
    assert len(np.unique(children, axis=0)) > 10


# ============================================================================ JADE
def jade_reference(pop, fitness, archive, mu_cr, mu_f, n_best, lower, upper, draws):
    """DE/current-to-pbest/1/bin (Zhang and Sanderson 2009). Returns trial, CR, F."""
    n_pop, n_dims = pop.shape
    union = np.vstack([pop, archive])
    order = np.argsort(fitness, kind="stable")
    trial, crs, fs = np.empty_like(pop), np.empty(n_pop), np.empty(n_pop)
    for i in range(n_pop):
        cr = min(max(mu_cr + 0.1 * draws.normal(), 0.0), 1.0)
        f = draws.cauchy(mu_f, 0.1)
        while f <= 0.0:
            f = draws.cauchy(mu_f, 0.1)
        f = min(f, 1.0)
        pbest = order[draws.below(n_best)]  # uniform among the n_best best
        r1 = draws.below(n_pop)
        while r1 == i:
            r1 = draws.below(n_pop)
        r2 = draws.below(len(union))
        while r2 in (i, r1):
            r2 = draws.below(len(union))
        j_rand = draws.below(n_dims)
        x = pop[i]
        v = x + f * (pop[pbest] - x) + f * (pop[r1] - union[r2])
        v = np.where(v < lower, 0.5 * (lower + x), np.where(v > upper, 0.5 * (upper + x), v))
        for j in range(n_dims):
            take = True if j == j_rand else draws.u() <= cr  # no draw for the forced gene
            trial[i, j] = v[j] if take else x[j]
        crs[i], fs[i] = cr, f
    return trial, crs, fs


def jade_state(hp=None, n_pop=12, n_dims=5, archive_rows=4, seed=5):
    state, lower, upper = started(JADE(), hp, n_pop=n_pop, n_dims=n_dims, seed=seed)
    rng = np.random.default_rng(seed + 100)
    state.archive[:archive_rows] = rng.uniform(lower, upper, (archive_rows, n_dims))
    state.n_archive[0] = archive_rows
    state.mu[:] = [0.6, 0.7]
    return state, lower, upper


@pytest.mark.parametrize(
    "hp, archive_rows, mu",
    [
        ({}, 4, (0.6, 0.7)),
        ({"p": 0.25}, 0, (0.6, 0.7)),
        ({"p": 0.5}, 12, (0.6, 0.7)),
        ({}, 4, (0.5, 0.05)),  # F <= 0 redrawn (P ~ 0.35 per draw)
        ({}, 4, (0.95, 0.95)),  # F > 1 cut to 1, CR > 1 cut to 1
    ],
)
def test_jade_trial_vectors_are_current_to_pbest_1_bin(hp, archive_rows, mu):
    solver = JADE()
    state, lower, upper = jade_state(hp, archive_rows=archive_rows)
    state.mu[:] = mu
    n_best = max(math.floor(solver.resolve(hp)["p"] * 12 + 0.5), 2)
    trial, cr, f = jade_reference(
        state.population.copy(), state.fitness.copy(), state.archive[:archive_rows].copy(),
        *mu, n_best, lower, upper, Draws(state.stream),
    )  # fmt: skip
    solver.propose(state, 1)
    assert np.all(f > 0.0) and np.all(f <= 1.0) and np.all((cr >= 0.0) & (cr <= 1.0))
    np.testing.assert_allclose(state.cr, cr, rtol=RTOL)
    np.testing.assert_allclose(state.f, f, rtol=RTOL)
    np.testing.assert_allclose(state.candidates, trial, rtol=RTOL, atol=1e-15)


@pytest.mark.parametrize("mu_cr, changed", [(-100.0, 1), (100.0, 6)])
def test_jade_binomial_crossover_forces_one_mutant_gene(mu_cr, changed):
    """CR = 0 still takes exactly one gene (j_rand) from the mutant; CR = 1 takes all of them."""
    solver = JADE()
    state, _, _ = jade_state(n_dims=6)
    state.mu[0] = mu_cr
    solver.propose(state, 1)
    differs = (state.candidates != state.population).sum(axis=1)
    np.testing.assert_array_equal(differs, np.full(12, changed))


def test_jade_means_adapt_arithmetic_for_cr_and_lehmer_for_f():
    solver = JADE()
    state, _, _ = jade_state()
    solver.propose(state, 1)
    state.cr[:] = np.linspace(0.1, 0.9, 12)
    state.f[:] = np.linspace(0.2, 1.0, 12)
    win = np.zeros(12, dtype=bool)
    win[[0, 3, 4, 10]] = True
    trial_fitness = np.where(win, state.fitness - 1.0, state.fitness + 1.0)
    solver.accept(state, 1, trial_fitness, trial_fitness)
    s_cr, s_f = np.linspace(0.1, 0.9, 12)[win], np.linspace(0.2, 1.0, 12)[win]
    assert state.mu[0] == pytest.approx(0.9 * 0.6 + 0.1 * np.mean(s_cr), rel=1e-14)
    assert state.mu[1] == pytest.approx(0.9 * 0.7 + 0.1 * np.sum(s_f**2) / np.sum(s_f), rel=1e-14)
    assert np.sum(s_f**2) / np.sum(s_f) != pytest.approx(np.mean(s_f), rel=1e-3)


def test_jade_means_stay_without_a_success():
    solver = JADE()
    state, _, _ = jade_state()
    solver.propose(state, 1)
    worse = state.fitness + 1.0
    solver.accept(state, 1, worse, worse)
    np.testing.assert_array_equal(state.mu, [0.6, 0.7])
    assert state.n_archive[0] == 4


@pytest.mark.parametrize("use_archive", [True, False])
def test_jade_selection_and_archive(use_archive):
    """Strictly better trials replace their targets, the replaced targets join the archive,
    which is cut back to N by uniformly random removals (swap with the last row)."""
    solver = JADE()
    state, _, _ = jade_state({"archive": use_archive}, archive_rows=10)
    if not use_archive:
        state.n_archive[0] = 0
    solver.propose(state, 1)
    old_pop, old_archive = state.population.copy(), state.archive[: state.n_archive[0]].copy()
    trial = state.candidates.copy()
    win = np.array([1, 0, 1, 1, 0, 1, 0, 0, 1, 1, 0, 0], dtype=bool)
    trial_fitness = state.fitness + np.where(win, -1.0, 0.0)  # ties are not successes
    solver.accept(state, 1, trial_fitness, trial_fitness)
    np.testing.assert_array_equal(state.population[win], trial[win])
    np.testing.assert_array_equal(state.population[~win], old_pop[~win])
    if not use_archive:
        assert state.n_archive[0] == 0
        return
    grown = np.vstack([old_archive, old_pop[win]])  # 16 rows -> cut to 12
    assert state.n_archive[0] == 12
    kept = state.archive[:12]
    assert all((grown == row).all(axis=1).any() for row in kept)
    assert len(np.unique(kept, axis=0)) == 12


def test_jade_archive_cut_is_uniformly_random_removal():
    """Replay the cut: while |A| > N, a uniform index k takes the last row's place."""
    solver = JADE()
    state, _, _ = jade_state(archive_rows=10)
    solver.propose(state, 1)
    old_archive = state.archive[:10].copy()
    win = np.zeros(12, dtype=bool)
    win[[1, 2, 5, 7, 8, 11]] = True
    replaced = state.population[win].copy()
    draws = Draws(state.stream)
    trial_fitness = state.fitness + np.where(win, -1.0, 0.0)
    solver.accept(state, 1, trial_fitness, trial_fitness)
    grown = list(np.vstack([old_archive, replaced]))
    while len(grown) > 12:
        k = draws.below(len(grown))
        grown[k] = grown[-1]
        grown.pop()
    np.testing.assert_array_equal(state.archive[:12], np.array(grown))


def test_jade_next_generation_is_drawn_from_the_selected_population():
    """accept also draws generation t + 1 (one kernel call per generation): its trial vectors,
    CR and F are the reference step from the population, archive and means after the
    selection, and generation t's candidates, which the loop reads after accept, stay intact."""
    solver = JADE()
    state, lower, upper = jade_state(archive_rows=4)
    first = solver.propose(state, 1)
    evaluated = first.copy()
    win = np.zeros(12, dtype=bool)
    win[[0, 2, 5, 7, 9]] = True
    draws = Draws(state.stream)  # 4 + 5 archive rows <= N: the selection itself draws nothing
    trial_fitness = np.where(win, state.fitness - 1.0, state.fitness + 1.0)
    solver.accept(state, 1, trial_fitness, trial_fitness)
    np.testing.assert_array_equal(first, evaluated)
    assert state.n_archive[0] == 9 and tuple(state.mu) != (0.6, 0.7)
    trial, cr, f = jade_reference(
        state.population.copy(), state.fitness.copy(), state.archive[:9].copy(), *state.mu,
        2, lower, upper, draws,
    )  # fmt: skip
    second = solver.propose(state, 2)
    np.testing.assert_allclose(state.cr, cr, rtol=RTOL)
    np.testing.assert_allclose(state.f, f, rtol=RTOL)
    np.testing.assert_allclose(second, trial, rtol=RTOL, atol=1e-15)


# ============================================================================ ALO
def alo_ratio(current_iter, t_max):
    """Mirjalili 2015: I = 1 + 10^w current_iter / T, w = 2, 3, 4, 5, 6 beyond 10, 50, 75, 90
    and 95 % of T (I = 1 before)."""
    fraction = current_iter / t_max
    for w, threshold in ((6, 0.95), (5, 0.9), (4, 0.75), (3, 0.5), (2, 0.1)):
        if fraction > threshold:
            return 1.0 + 10.0**w * fraction
    return 1.0


def alo_walk(draws, n_steps, t):
    """A +-1 walk of n_steps steps from ceil(n_steps / 64) words (bit 1 = +1, LSB first):
    (min, max over X_0..X_T, X_t)."""
    words = [draws.word() for _ in range(-(-n_steps // 64))]
    bits = np.array([(w >> b) & 1 for w in words for b in range(64)])[:n_steps]
    x = np.concatenate([[0], np.cumsum(2 * bits - 1)])
    return x.min(), x.max(), x[t]


def alo_reference(antlions, fitness, t, t_max, n_elite, lower, upper, draws, fix=False):
    """One ALO iteration: each ant is the mean of a walk around a roulette-chosen antlion and
    one around an elite (uniform among the n_elite best), clipped."""
    weights = 1.0 / (fitness - min(fitness[0], 0.0) + 1e-12)
    cumulative = np.cumsum(weights)
    ratio = alo_ratio(t + 1, t_max)
    ants = np.empty_like(antlions)
    for i in range(antlions.shape[0]):
        p = draws.u() * cumulative[-1]
        j = int(np.argmax(cumulative > p))
        e = draws.below(n_elite) if n_elite > 1 else 0
        walks = []
        for centre in (antlions[j], antlions[e]):
            flip_c = not draws.u() < 0.5  # ALO.m: c = c + A if U < 0.5 else -c + A
            # ALO.m: d = d + A if U >= 0.5 else -d + A; fix_sign_quirk: one coin for both
            flip_d = flip_c if fix else draws.u() < 0.5
            value = np.empty(antlions.shape[1])
            for k in range(antlions.shape[1]):
                c = (-1.0 if flip_c else 1.0) * lower[k] / ratio + centre[k]
                d = (-1.0 if flip_d else 1.0) * upper[k] / ratio + centre[k]
                lo, hi, xt = alo_walk(draws, t_max, t)
                value[k] = (xt - lo) * (d - c) / (hi - lo) + c
            walks.append(value)
        ants[i] = np.clip(0.5 * (walks[0] + walks[1]), lower, upper)
    return ants


@pytest.mark.parametrize("t", [1, 8, 9, 10, 48, 49, 50, 73, 74, 88, 89, 93, 94, 99, 100])
def test_alo_ants_walk_around_a_roulette_antlion_and_an_elite(t):
    """t spans every band of the shrinking ratio I (thresholds at 10, 50, 75, 90 and 95 % of
    T = 100, with ALO.m's counter Current_iter = t + 1)."""
    solver, t_max = ALO(), 100
    state, lower, upper = started(solver, n_pop=10, t_max=t_max, seed=6)
    expected = alo_reference(
        state.antlions.copy(), state.fitness.copy(), t, t_max, 1, lower, upper, Draws(state.stream)
    )
    solver.propose(state, t)
    np.testing.assert_allclose(state.candidates, expected, rtol=RTOL, atol=1e-14)


@pytest.mark.parametrize("fix", [False, True])
def test_alo_elite_pool_of_elite_ratio_n_and_the_sign_coins(fix):
    solver, t_max = ALO(), 30
    hp = {"elite_ratio": 0.3, "fix_sign_quirk": fix}
    state, lower, upper = started(solver, hp, n_pop=10, t_max=t_max, seed=7)
    expected = alo_reference(
        state.antlions.copy(), state.fitness.copy(), 5, t_max, 3, lower, upper,
        Draws(state.stream), fix,
    )  # fmt: skip
    solver.propose(state, 5)
    np.testing.assert_allclose(state.candidates, expected, rtol=RTOL, atol=1e-14)


def test_alo_antlions_become_the_best_n_of_antlions_and_ants():
    solver = ALO()
    state, _, _ = started(solver, n_pop=5, fitness=[1.0, 2.0, 3.0, 4.0, 5.0])
    antlions = state.antlions.copy()
    ants = solver.propose(state, 1).copy()
    ant_fitness = np.array([2.0, 6.0, 0.5, 4.0, 9.0])  # ties (2.0, 4.0): the antlion first
    solver.accept(state, 1, ant_fitness, ant_fitness)
    np.testing.assert_array_equal(state.fitness, [0.5, 1.0, 2.0, 2.0, 3.0])
    expected = np.vstack([ants[2], antlions[0], antlions[1], ants[0], antlions[2]])
    np.testing.assert_array_equal(state.antlions, expected)


def test_alo_late_ants_are_midpoints_of_a_roulette_antlion_and_the_elite():
    """At t = T the trap has shrunk by I = 1 + 10^6: each ant is, within 2 pi / 10^6, halfway
    between the elite (best antlion) and the antlion the roulette picked; the roulette picks
    in proportion to 1 / f."""
    solver, t_max, n_pop = ALO(), 60, 6
    fitness = np.array([0.5, 1.0, 2.0, 4.0, 8.0, 16.0])
    rng = np.random.default_rng(8)
    antlions = rng.uniform(-2.0, 2.0, (n_pop, 3))
    stream = _random.new_stream(rng)
    budget = Budget(population=n_pop, max_iterations=t_max, stagnation=None)
    lower, upper = np.full(3, -np.pi), np.full(3, np.pi)
    picks = []
    for _ in range(100):
        state = solver.start(
            solver.resolve(None), budget, lower, upper, antlions, fitness, fitness, stream
        )
        solver.propose(state, t_max)
        partner = 2.0 * state.candidates - antlions[0]  # (N, 3): should be an antlion
        dist = np.abs(partner[:, None, :] - antlions[None, :, :]).max(axis=2)
        assert np.all(dist.min(axis=1) < 2.0 * 2.0 * np.pi / 1e6)
        picks.extend(dist.argmin(axis=1))
    share = np.bincount(picks, minlength=n_pop) / len(picks)
    expected = (1.0 / fitness) / np.sum(1.0 / fitness)
    np.testing.assert_allclose(share, expected, atol=0.04)  # 600 picks: sd <= 0.02


# ============================================================================ LM
@pytest.mark.parametrize("n, mu", [(6, 1e-3), (6, 0.5), (4, 10.0), (7, 1e-2)])
def test_lm_step_solves_the_damped_normal_equations(n, mu):
    rng = np.random.default_rng(n)
    J, e, q = rng.normal(size=(6, n)), rng.normal(size=6), rng.normal(size=n)
    J[:, 0] *= 30.0  # a badly scaled column: mu diag(J^T J) and mu I differ a lot
    out = np.empty(n)
    _damped_step(q, J, e, mu, np.empty((n, n)), np.empty(n), out)
    expected = q + np.linalg.solve(J.T @ J + mu * np.eye(n), J.T @ e)
    np.testing.assert_allclose(out, expected, rtol=1e-10, atol=1e-14)


def eq14_error(robot, q, target):
    T = robot.fk(q)
    e_p = target.position - T[:3, 3]
    R, R_d = T[:3, :3], target.rotation
    e_o = 0.5 * sum(np.cross(R[:, k], R_d[:, k]) for k in range(3))
    return np.concatenate([e_p, e_o])


def lm_reference(robot, target, q0, steps, mu=1e-3):
    """The paper's scheme in NumPy: dq = solve(J^T J + mu I, J^T e); accept iff
    ||e_p|| + ||e_o|| + 1000 [sigma_min(J) < 1e-4] drops, then mu /= 10, else mu *= 10."""

    def cost(q):
        e = eq14_error(robot, q, target)
        singular = robot.sigma_min(q) < 1e-4
        return np.linalg.norm(e[:3]) + np.linalg.norm(e[3:]) + 1000.0 * singular

    q, accepted = np.array(q0, dtype=float), []
    for _ in range(steps):
        J, e = robot.jacobian(q), eq14_error(robot, q, target)
        candidate = q + np.linalg.solve(J.T @ J + mu * np.eye(len(q)), J.T @ e)
        if cost(candidate) < cost(q):
            q, mu = candidate, mu * 0.1
            accepted.append(True)
        else:
            mu *= 10.0
            accepted.append(False)
    return q, mu, accepted


def test_lm_iterates_and_mu_schedule_follow_the_reference(ur3):
    """A far target reached through accepted and rejected steps: after every step k the solver's
    q and mu are the reference's (mu /= 10 on an accepted step, *= 10 on a rejected one)."""
    target = Pose.from_transform(
        "far", ur3.fk(np.radians([100.0, -120.0, 80.0, 40.0, 170.0, 30.0]))
    )
    q0 = np.radians([-20.0, -40.0, 30.0, -60.0, 20.0, 10.0])
    _, _, accepted = lm_reference(ur3, target, q0, 12)
    assert any(accepted) and not all(accepted)
    for k in range(1, 13):
        res = solve_lm(ur3, target, q0, LMSettings(max_iterations=k, tolerance=1e-300))
        q_ref, mu_ref, _ = lm_reference(ur3, target, q0, k)
        assert res.iterations == k
        assert res.mu == pytest.approx(mu_ref, rel=1e-12)
        wrapped = np.mod(q_ref + np.pi, 2 * np.pi) - np.pi
        np.testing.assert_allclose(res.q, wrapped, atol=1e-9)
