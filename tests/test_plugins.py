"""Solvers from other packages (ikbench.solvers.plugins, .checked, .hyperparameters): the example
plugin DE (examples/ikbench-de, installed by `make setup`) found by name and run like a built-in
solver, and a malformed plugin for each way a stranger's solver can go wrong, each stopped with
a message naming the plugin, its entry point and the problem (the workflow's runs of DE are in
test_plugin_workflow.py)."""

from __future__ import annotations

import copy
import importlib
import json
import re
import subprocess
import sys
import textwrap
import uuid
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from ikbench import config as ikc
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import poses_from_config
from ikbench.kinematics.robots import load_robot
from ikbench.paper import montecarlo as montecarlo_job
from ikbench.paper import montecarlo as runner
from ikbench.paper import pose_sets
from ikbench.paper import specs as ikspec
from ikbench.pipeline import checks as cc
from ikbench.pipeline import code_fingerprints, code_inputs
from ikbench.pipeline.rule_specs import any_study
from ikbench.solvers import Budget, PluginError, Solver, get_solver, plugins, registry, seeding
from ikbench.solvers.hybrid import Hybrid
from ikbench.solvers.hyperparameters import DeclarationError, Hyperparameter
from ikbench.solvers.solver_schema import validate

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "ikbench-de" / "src" / "ikbench_de" / "__init__.py"
WALL = ["time_s", "search_s"]


def _clear_caches() -> None:
    importlib.invalidate_caches()
    plugins.entries.cache_clear()
    plugins.load.cache_clear()
    code_fingerprints.forget_digests()


@pytest.fixture(scope="module")
def cfg() -> dict:
    cfg = validate(ikc.load_yaml(REPO / "config" / "test.yaml"))
    return cfg


@pytest.fixture(scope="module")
def problem(cfg):
    pose = poses_from_config(cfg["poses"])["home"]
    return PoseProblem.from_config(load_robot(cfg["robot"]), pose, cfg["objective"])


@pytest.fixture(scope="module")
def paper_poses(cfg, tmp_path_factory):
    path = tmp_path_factory.mktemp("poses") / "poses.yaml"
    records = pose_sets.build_pose_set(ikspec.poses_spec(cfg, any_study(cfg, "paper")))
    pose_sets.write_pose_set(records, path, "paper")
    return path


# ---------------------------------------------------------------------------- fake plugins
@pytest.fixture()
def install(tmp_path, monkeypatch):
    """install(name, source, attribute="Solver", package=None): a distribution with one entry
    point ``name = <module>:<attribute>`` of group ikbench.solvers, its module written from
    ``source``, on sys.path for this test (package: its name, default a fresh one)."""
    site = tmp_path / "site"
    site.mkdir()
    monkeypatch.syspath_prepend(str(site))

    def install(name: str, source: str, attribute: str = "Solver", package: str | None = None):
        module = f"ikbench_fake_{uuid.uuid4().hex[:12]}"
        package = package or f"fake-{module[-6:]}"
        (site / f"{module}.py").write_text(textwrap.dedent(source), encoding="utf-8")
        info = site / f"{package.replace('-', '_')}-1.0.dist-info"
        info.mkdir()
        (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {package}\nVersion: 1.0\n")
        entry = f"{name} = {module}:{attribute}"
        (info / "entry_points.txt").write_text(f"[ikbench.solvers]\n{entry}\n")
        _clear_caches()
        return f"{entry} of package {package} 1.0"

    yield install
    _clear_caches()


# A complete plain solver: the point `scale` of the way from lower to upper; ANSWER is what it
# returns as q (each bad case replaces it).
SOLVER = """
    import numpy as np
    from ikbench.solvers import Hyperparameter, Solver, SolverResult
    from ikbench.solvers.base import problem_bounds

    class Solver(Solver):
        HYPERPARAMETERS = (Hyperparameter("scale", 0.5, "Where the answer lies in the box.",
                                          minimum=0.0, maximum=1.0),)

        def solve(self, problem, hyperparameters=None, budget=None, rng=None, *,
                  initial_points=None):
            hp = self.resolve(hyperparameters)
            lower, upper = problem_bounds(problem)
            q = lower + hp["scale"] * (upper - lower)
            fitness, f_pose = np.empty(1), np.empty(1)
            problem.evaluate(q[None, :], fitness, f_pose)
            FITNESS
            return SolverResult(q=ANSWER, fitness=float(fitness[0]), f_pose=float(f_pose[0]),
                                measures=None, best_fitness=fitness.copy(),
                                best_f_pose=f_pose.copy(), evaluations_curve=np.array([1]),
                                evaluations=1, iterations=0, stop_reason="max_iterations",
                                search_s=0.0, solver=self.name)
"""


def _solver(answer: str = "q", fitness: str = "pass") -> str:
    return SOLVER.replace("ANSWER", answer).replace("FITNESS", fitness)


def _raises(call, *fragments: str) -> PluginError:
    with pytest.raises(PluginError) as info:
        call()
    for fragment in fragments:
        assert fragment in str(info.value), str(info.value)
    return info.value


def test_a_complete_plain_solver_plugin_solves_and_gets_its_measures(install, problem):
    where = install("HALF", _solver())
    solver = get_solver("HALF")
    result = solver.solve(problem, None, Budget(), seeding.run_generator(1, "home", 0))
    np.testing.assert_array_equal(result.q, np.zeros(6))  # the middle of [-pi, pi]
    assert result.measures.position_mm == pytest.approx(problem.measures(result.q).position_mm)
    assert (
        registry.plugin_for("HALF").describe().endswith(f"(entry point {where.split(' of ')[0]})")
    )
    assert "HALF" in registry.solver_names() and not registry.is_metaheuristic("HALF")
    with pytest.raises(ValueError, match="unknown solver 'HALF\\+LM'"):
        get_solver("HALF+LM")  # no hybrid of a solver that is no metaheuristic


# ---------------------------------------------------------------------------- bad plugins
def test_a_plugin_that_fails_to_import(install):
    where = install("BROKEN", "import ikbench_no_such_module\n")
    _raises(lambda: get_solver("BROKEN"), f"solver plugin 'BROKEN' (entry point {where})",
            "cannot be imported: ModuleNotFoundError: No module named "
            "'ikbench_no_such_module'")  # fmt: skip


def test_a_plugin_that_lacks_the_protocol(install):
    install("NOTSOLVER", "class Solver:\n    def solve(self):\n        pass\n")
    _raises(lambda: get_solver("NOTSOLVER"), "is not a class derived from ikbench.solvers.Solver")
    install(
        "NOSOLVE", "from ikbench.solvers import Solver as Base\nclass Solver(Base):\n    pass\n"
    )
    _raises(lambda: get_solver("NOSOLVE"), "lacks the protocol's method(s) solve")
    install("HALFMH", """
        from ikbench.solvers import Metaheuristic
        class Solver(Metaheuristic):
            def start(self, *args):
                return None
    """)  # fmt: skip
    _raises(lambda: get_solver("HALFMH"), "lacks the protocol's method(s) propose, accept")
    install("NOATTR", "x = 1\n")
    _raises(lambda: get_solver("NOATTR"), "has no attribute 'Solver'")


@pytest.mark.parametrize(
    "declaration, problem",
    [
        ('Hyperparameter("F", "high", "Weight.", minimum=0.0)', "bounds ['minimum'] need a number"),
        ('Hyperparameter("F", 5.0, "Weight.", maximum=2.0)', "its default fails its own check"),
        ('Hyperparameter("F", 0.5, "")', "its meaning must be one line of text"),
        ('Hyperparameter("2F", 0.5, "Weight.")', "name '2F' is not an identifier"),
        ('Hyperparameter("F", "a", "Mode.", choices=("b", "c"))', "must be one of ['b', 'c']"),
    ],
)
def test_a_plugin_that_declares_a_hyperparameter_badly(install, declaration, problem):
    where = install("BADHP", f"""
        from ikbench.solvers import Hyperparameter, Solver as Base
        class Solver(Base):
            HYPERPARAMETERS = ({declaration},)
            def solve(self, *args, **kwargs):
                pass
    """)  # fmt: skip
    _raises(lambda: get_solver("BADHP"), f"(entry point {where})",
            "declares a hyperparameter badly", problem)  # fmt: skip


def test_a_plugin_that_does_not_declare_its_hyperparameters(install):
    install("PLAIN", """
        from ikbench.solvers import Solver as Base
        class Solver(Base):
            defaults = {"F": 0.5}
            def solve(self, *args, **kwargs):
                pass
    """)  # fmt: skip
    _raises(lambda: get_solver("PLAIN"), "declares its hyperparameters as a plain `defaults` dict")


@pytest.mark.parametrize(
    "answer, fitness, problem",
    [
        ("np.append(q, 0.0)", "pass", "solve returned q of shape (7,); the problem has 6 joints"),
        ("q * np.nan", "pass", "solve returned q with joint 1 = nan"),
        ("upper + 1.0", "pass", "q outside the limits: joint 1 = 4.14159 not in [-3.14159,"),
        ("q", "fitness[0] = np.nan", "solve returned fitness = nan, not a finite number"),
        ("q", "1 / 0", "solve raised ZeroDivisionError: division by zero"),
    ],
)
def test_a_plugin_that_returns_or_raises_badly_stops_its_job_writing_nothing(
    install, cfg, paper_poses, tmp_path, answer, fitness, problem
):
    """Checked when the job runs it (the config cannot tell): the Monte Carlo job stops with
    the plugin named and writes neither of its tables."""
    where = install("BADRUN", _solver(answer, fitness))
    spec = ikspec.montecarlo_spec(
        cfg, any_study(cfg, "paper"), "BADRUN", "home-near_singular", "0000"
    )
    out = tmp_path / "out"
    out.mkdir()
    outputs = {"runs": out / "s.parquet", "curves": out / "s.curves.parquet"}
    error = _raises(lambda: montecarlo_job.run(spec, {"poses": paper_poses}, outputs),
                    f"solver plugin 'BADRUN' (entry point {where})", problem)  # fmt: skip
    if "raised" in problem:
        assert isinstance(error.__cause__, ZeroDivisionError)  # the traceback reaches the log
    assert not any(out.iterdir())


def test_a_plugin_with_a_builtin_name_is_refused(install, cfg):
    where = install("PSO", _solver())
    _raises(lambda: get_solver("PSO"), f"solver plugin 'PSO' (entry point {where})",
            "refused: PSO is the name of a built-in solver; rename the entry point")  # fmt: skip
    with pytest.raises(ikc.ConfigError, match=r"^config key solvers: solver plugin 'PSO'"):
        cc.check_workflow_config(ikc.load_yaml(REPO / "config" / "test.yaml"))
    assert registry.solver_names().count("PSO") == 1


def test_a_name_two_packages_offer_or_that_is_no_solver_name_is_refused(install):
    install("TWICE", _solver(), package="one")
    install("TWICE", _solver(), package="two")
    _raises(lambda: get_solver("TWICE"), "refused: package(s) two offer a solver 'TWICE' too")
    install("My Solver", _solver())
    assert "My Solver" not in registry.solver_names()
    _raises(lambda: get_solver("My Solver"), "refused: its name is not a solver name")


def test_the_config_check_names_the_key_and_ignores_plugins_it_does_not_use(install):
    install("BROKEN", "raise RuntimeError('no licence')\n")
    raw = ikc.load_yaml(REPO / "config" / "test.yaml")
    cc.check_workflow_config(copy.deepcopy(raw))  # not named: not imported, no error
    raw["league"]["solvers"]["BROKEN"] = {}
    with pytest.raises(ikc.ConfigError) as info:
        cc.check_workflow_config(raw)
    message = str(info.value)
    assert message.startswith("config key league.solvers: solver plugin 'BROKEN' (entry point")
    assert message.endswith("cannot be imported: RuntimeError: no licence") and "\n" not in message


def test_the_compile_job_imports_no_plugin(install):
    """The compile job (every built-in kernel, no code inputs) never imports another package's
    code: a broken plugin installed beside ikbench leaves it working."""
    from ikbench.solvers.warmup import warm_up_all

    install("BROKEN", "raise RuntimeError('imported')\n")
    warm_up_all()
    assert "BROKEN" in registry.solver_names() and "BROKEN" not in registry.builtin_names()


def test_ikbench_solvers_lists_a_plugin_that_cannot_be_used(install, capsys):
    from ikbench.cli import main

    install("BROKEN", "import ikbench_no_such_module\n")
    assert main(["solvers"]) == 1
    out = capsys.readouterr().out
    assert "not usable: solver plugin 'BROKEN'" in out and "cannot be imported" in out
    assert any(line.split()[:1] == ["DE"] and "ikbench-de 0.1.0" in line
               for line in out.splitlines())  # fmt: skip


# ---------------------------------------------------------------------------- the example
def test_the_example_plugin_is_found_by_name():
    (plugin,) = plugins.plugins_named("DE")
    assert plugin == plugins.Plugin("DE", "ikbench_de:DifferentialEvolution", "ikbench-de", "0.1.0")
    solver = get_solver("DE")
    assert solver.name == "DE" and registry.plugin_for("DE") == plugin
    assert solver.defaults == {"F": 0.5, "CR": 0.9} and registry.is_metaheuristic("DE")
    hybrid = get_solver("DE+LM")
    assert isinstance(hybrid, Hybrid) and hybrid.name == "DE+LM"
    assert registry.plugin_for("DE+LM") == plugin
    assert set(hybrid.defaults) == {"F", "CR", *(h.name for h in Hybrid.POLISH)}


def _de_state(seed: int = 3, n_pop: int = 8, n_dims: int = 3):
    rng = np.random.default_rng(seed)
    lower, upper = -np.ones(n_dims), np.ones(n_dims)
    x = rng.uniform(-1, 1, (n_pop, n_dims))
    fitness = np.sum(x * x, axis=1)
    stream = np.array([1, 2, 3, 4], dtype=np.uint64)
    solver = get_solver("DE")
    hp = {"F": 0.7, "CR": 0.6}
    state = solver.start(hp, Budget(population=n_pop), lower, upper, x.copy(), fitness.copy(),
                         fitness.copy(), stream)  # fmt: skip
    return solver, state, x, fitness, stream, hp


def test_the_example_plugin_is_de_rand_1_bin():
    """One generation against a transcription of Storn and Price's DE/rand/1/bin fed the same
    draws (a NumPy Generator seeded from the run's stream): partners r1, r2, r3 distinct and
    not i, v = x_r1 + F (x_r2 - x_r3), binomial crossover with one forced coordinate, the
    trial clipped into the box, greedy selection (ties to the trial)."""
    solver, state, x, fitness, stream, hp = _de_state()
    n_pop, n_dims = x.shape
    trial = solver.propose(state, 1).copy()
    draws = np.random.default_rng(stream)
    keys = draws.random((n_pop, n_pop - 1))
    cross = draws.random((n_pop, n_dims)) < hp["CR"]
    forced = draws.integers(0, n_dims, size=n_pop)
    expected = np.empty_like(x)
    for i in range(n_pop):
        others = [j for j in range(n_pop) if j != i]
        r1, r2, r3 = (others[k] for k in np.argsort(keys[i])[:3])
        assert len({r1, r2, r3, i}) == 4
        v = x[r1] + hp["F"] * (x[r2] - x[r3])
        for j in range(n_dims):
            expected[i, j] = v[j] if (cross[i, j] or j == forced[i]) else x[i, j]
    np.testing.assert_array_equal(trial, np.clip(expected, -1.0, 1.0))
    trial_fitness = np.sum(trial * trial, axis=1)
    trial_fitness[0] = fitness[0]  # a tie goes to the trial
    solver.accept(state, 1, trial_fitness, trial_fitness)
    keep = trial_fitness <= fitness
    np.testing.assert_array_equal(state.population, np.where(keep[:, None], trial, x))
    np.testing.assert_array_equal(state.fitness, np.minimum(trial_fitness, fitness))


def test_the_example_plugin_draws_the_common_initial_population(problem):
    """Run i of DE starts from the population every solver draws first from the run's
    generator (common random numbers): with no update step its answer is GWO's."""
    budget = Budget(population=10, max_iterations=0, stagnation=None)
    answers = [get_solver(n).solve(problem, None, budget, seeding.run_generator(7, "home", 3)).q
               for n in ("DE", "GWO")]  # fmt: skip
    np.testing.assert_array_equal(*answers)


def _de_shard(cfg, paper_poses, runs) -> pd.DataFrame:
    spec = ikspec.montecarlo_spec(cfg, any_study(cfg, "paper"), "DE", "home-near_singular", "0000")
    spec["runs"] = list(runs)
    frame, _ = runner.run_shard(spec, pose_sets.read_pose_set(paper_poses, spec["poses"]))
    return frame.drop(columns=WALL)


def test_the_example_plugins_shards_do_not_depend_on_shard_size_or_cores(cfg, paper_poses):
    """Runs 0-3 of DE on the three poses in one shard, in two shards one after the other, and
    in two shards on two processes at once: the same rows (times aside)."""
    whole = _de_shard(cfg, paper_poses, (0, 4))
    split = pd.concat([_de_shard(cfg, paper_poses, r) for r in ((0, 1), (1, 4))])
    with ProcessPoolExecutor(2) as pool:
        parts = list(pool.map(_de_shard, [cfg] * 2, [paper_poses] * 2, [(0, 2), (2, 4)]))
    order = ["pose", "run"]
    for other in (split, pd.concat(parts)):
        pd.testing.assert_frame_equal(
            whole.sort_values(order).reset_index(drop=True),
            other.sort_values(order).reset_index(drop=True),
        )
    assert len(whole) == 12 and set(whole["solver"]) == {"DE"}
    assert json.loads(whole["hyperparameters"].iloc[0]) == {"F": 0.5, "CR": 0.9}


def test_the_example_plugins_hyperparameters_are_checked_by_the_schema(cfg):
    raw = ikc.load_yaml(REPO / "config" / "test.yaml")
    raw["protocol"]["solvers"].append("DE")
    assert validate(copy.deepcopy(raw))["solvers"]["DE"]["hyperparameters"] == {"F": 0.5, "CR": 0.9}
    raw["solvers"]["DE"] = {"hyperparameters": {"F": 3.0}}
    with pytest.raises(ikc.ConfigError, match=r"solvers.DE.hyperparameters.F: 3.0 is greater than"):
        validate(raw)


def test_a_plugins_code_and_version_are_the_code_inputs_of_its_jobs_alone():
    de = {Path(p).resolve() for p in code_inputs.job_sources("montecarlo", ["DE"])}
    gwo = {Path(p).resolve() for p in code_inputs.job_sources("montecarlo", ["GWO"])}
    named = dict(code_inputs.plugin_files(["DE+LM"]))
    assert set(named) == {"plugins/ikbench_de/__init__.py",
                          "plugins/ikbench_de-0.1.0.dist-info/METADATA"}  # fmt: skip
    assert named["plugins/ikbench_de/__init__.py"] == EXAMPLE.resolve()
    package = code_inputs.package_dir().resolve()
    assert de - gwo == {*named.values(), package / "solvers" / "checked.py"}
    assert gwo - de == {package / "solvers" / "gwo.py"}
    assert not code_inputs.plugin_files(["GWO", "JADE+LM"])


def test_every_module_a_plugin_job_loads_is_in_its_sources():
    """Independently of the static analysis: the files of the ikbench and ikbench_de modules a
    fresh interpreter holds after importing the Monte Carlo job and solving with DE+LM."""
    code = (
        "import importlib, json, sys\n"
        "import ikbench.paper.montecarlo\n"
        "from ikbench.solvers import Budget, FunctionProblem, get_solver\n"
        "get_solver('DE+LM').base.warm_up()\n"
        "print(json.dumps(sorted(getattr(m, '__file__', None) or '' for n, m in\n"
        "      list(sys.modules.items()) if n.split('.')[0] in ('ikbench', 'ikbench_de'))))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=300).stdout  # fmt: skip
    loaded = {Path(f).resolve() for f in json.loads(out) if f}
    sources = {Path(p).resolve() for p in code_inputs.job_sources("montecarlo", ["DE+LM"])}
    assert EXAMPLE.resolve() in loaded and loaded <= sources, loaded - sources


def test_the_report_names_the_plugin_with_its_version_and_documents_it(cfg):
    from ikbench.report.methods import methods_context
    from ikbench.report.provenance import plugin_versions

    raw = ikc.load_yaml(REPO / "config" / "test.yaml")
    raw["protocol"]["solvers"].append("DE")
    config = validate(raw)
    assert plugin_versions(config) == [{
        "package": "ikbench-de (solver plugin DE, entry point ikbench_de:DifferentialEvolution)",
        "version": "0.1.0",
    }]  # fmt: skip
    (de,) = [s for s in methods_context(config)["solvers"] if s["name"] == "DE"]
    assert de["origin"] == "ikbench-de 0.1.0 (entry point DE = ikbench_de:DifferentialEvolution)"
    assert de["choices"][:2] == [
        ("F, CR", "0.5, 0.9", "Storn and Price's recommended start: F = 0.5, CR = 0.9."),
        ("boundary", "clip", "A trial coordinate outside the box is projected onto it."),
    ]
    assert plugin_versions(validate(ikc.load_yaml(REPO / "config" / "test.yaml"))) == []


def test_the_example_plugin_runs_in_the_league(cfg, problem):
    from ikbench.league import settings as league_spec
    from ikbench.league.queries import build_queries
    from ikbench.league.query_shard import solve_queries

    league = copy.deepcopy(cfg)
    league["league"]["solvers"] = {"DE+LM": {"queries": 3}}
    league["league"].update(robots=["UR3"], workspace_study=None)
    queries = build_queries(league_spec.queries_spec(league, "UR3"))
    spec = league_spec.shard_spec(league, "UR3", "DE+LM", "0000")
    rows = solve_queries(spec, queries)
    assert len(rows) == 4 and set(rows["solver"]) == {"DE+LM"}  # the home pose + 3 random
    # success and times depend on the machine's load (a 5 ms limit); the answers' errors do not
    assert np.isfinite(rows[["position_error_m", "orientation_error_rad"]].to_numpy()).all()
    assert set(rows["stop_reason"]) <= {"tolerance", "time_limit", "max_iterations", "stagnation"}


def test_ikbench_solve_and_solvers_take_the_plugin_by_name(capsys):
    from ikbench.cli import main

    assert main(["solve", "--pose", "home", "--solver", "de+lm", "--config",
                 str(REPO / "config" / "test.yaml"), "--json"]) == 0  # fmt: skip
    record = json.loads(capsys.readouterr().out.splitlines()[0])
    assert record["solver"] == "DE+LM" and record["converged"]
    assert main(["solvers", "DE"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("DE (ikbench-de 0.1.0 (entry point DE = ikbench_de:Differential")
    assert "  F     number in [0, 2]  0.5      Differential weight of x_r2 - x_r3." in out


# ---------------------------------------------------------------------------- declarations
def test_every_builtin_solver_declares_its_hyperparameters():
    """The built-in solvers use the protocol a plugin must: every hyperparameter declared with
    a meaning (none left to a plain `defaults` dict), the class's defaults derived from it."""
    from ikbench.solvers.hyperparameters import UNDECLARED

    for name in registry.builtin_names():
        solver = get_solver(name)
        undeclared = [h.name for h in solver.HYPERPARAMETERS if h.meaning == UNDECLARED]
        assert not undeclared, f"{name}: declare {undeclared} in HYPERPARAMETERS"
        assert solver.defaults == {h.name: h.default for h in solver.HYPERPARAMETERS}, name


def test_the_lm_section_of_the_schema_is_written_from_lms_declarations():
    """LM's settings are declared once (LM_HYPERPARAMETERS): the packaged schema file names
    none of them; the workflow's completed schema has each with its default, bounds and
    meaning, refuses other keys, and LMSettings' defaults are the declared ones."""
    from ikbench.solvers.levenberg_marquardt import LM_HYPERPARAMETERS, LMSettings
    from ikbench.solvers.solver_schema import complete

    bare = ikc.load_schema()["properties"]["lm"]
    assert set(bare["properties"]) == {"timing_repeats"}
    section = complete(ikc.load_schema(), {})["properties"]["lm"]
    assert section["additionalProperties"] is False
    for h in LM_HYPERPARAMETERS:
        assert section["properties"][h.name] == h.schema(), h.name
        assert getattr(LMSettings(), h.name) == h.default, h.name
    assert section["properties"]["mu_decrease"]["exclusiveMaximum"] == 1
    cfg = ikc.load_yaml(REPO / "config" / "test.yaml")
    cfg["lm"] = {"mu_decrease": 1.5}
    with pytest.raises(ikc.ConfigError, match=r"lm.*mu_decrease"):
        validate(cfg)
    cfg["lm"] = {"mu_0": 1.0}
    with pytest.raises(ikc.ConfigError, match="mu_0"):
        validate(cfg)


def test_a_class_written_with_defaults_inherits_its_parents_declarations():
    from ikbench.solvers.peers._restarts import RESTART_DEFAULTS, RestartSolver

    legacy = type("Legacy", (RestartSolver,), {"defaults": {**RESTART_DEFAULTS, "epsilon": 1e-6,
                                                            "steps": 3}})  # fmt: skip
    epsilon, steps = legacy.HYPERPARAMETERS[1], legacy.HYPERPARAMETERS[3]
    assert epsilon.default == 1e-6 and epsilon.exclusive_minimum == 0.0 and epsilon.meaning
    assert steps.kind == "integer" and steps.meaning == "(not declared)"
    with pytest.raises(ValueError, match="'epsilon' must be > 0, got -1.0"):
        legacy().resolve({"epsilon": -1.0})


def test_a_declaration_checks_type_and_range_with_the_solver_named():
    weight = Hyperparameter("F", 0.5, "Weight.", exclusive_minimum=0.0, maximum=2.0)
    assert weight.check("DE", 1) == 1.0 and isinstance(weight.check("DE", 1), float)
    for value, text in ((0.0, "must be in (0, 2], got 0.0"), (True, "must be a number"),
                        (float("inf"), "must be finite")):  # fmt: skip
        with pytest.raises(ValueError, match=rf"^DE hyperparameter 'F' {re.escape(text)}"):
            weight.check("DE", value)
    count = Hyperparameter("k", 2, "Count.", minimum=1)
    assert count.check("X", 3.0) == 3 and count.range_text() == ">= 1"
    with pytest.raises(ValueError, match="'k' must be an integer, got 2.5"):
        count.check("X", 2.5)
    assert count.schema() == {"description": "Count.", "type": "integer", "minimum": 1,
                              "default": 2}  # fmt: skip
    with pytest.raises(DeclarationError, match="declared twice"):
        type("Twice", (Solver,), {
            "HYPERPARAMETERS": (count, Hyperparameter("k", 3, "Again.")),
        })  # fmt: skip


def test_the_plugin_test_config_adds_de_to_the_test_config():
    """config/plugin-test.yaml changes only the keys it names (given after test.yaml)."""
    overlay = yaml.safe_load((REPO / "config" / "plugin-test.yaml").read_text(encoding="utf-8"))
    merged = ikc.merged(ikc.load_yaml(REPO / "config" / "test.yaml"), overlay)
    config = cc.check_workflow_config(merged)
    assert config["protocol"]["solvers"][-1] == "DE" and "DE+LM" in config["league"]["solvers"]
    assert config["solvers"]["DE"]["hyperparameters"] == {"F": 0.5, "CR": 0.9}
