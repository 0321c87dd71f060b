"""The league's peers from other libraries (the Robotics Toolbox's RTB-LM/GN/NR, Pinocchio-CLIK):
known poses on the UR3 and 7-joint arms, each library's model against the chain, the settings
the protocol maps to, "cannot load" rows, a missing package, and the "who is fastest" table."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest

from ikbench.kinematics.analytic import analytic_solutions
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robots import registry_robot
from ikbench.league import fastest as who
from ikbench.league import page, queries
from ikbench.league import query_shard as league_shard
from ikbench.league import settings as spec
from ikbench.league.unloaded import mark_unloaded, split_unloaded
from ikbench.solvers import Budget, get_solver
from ikbench.solvers.peers import _loading
from ikbench.solvers.peers._restarts import _Checker
from ikbench.solvers.peers.tracik import OptionalDependencyError

RTB = ["RTB-LM", "RTB-GN", "RTB-NR"]
NEW_PEERS = [*RTB, "Pinocchio-CLIK"]
EPS = 1e-5


def _needs(solver: str) -> None:
    pytest.importorskip("roboticstoolbox" if solver in RTB else "pinocchio")


@pytest.fixture(scope="module")
def robots(config) -> dict:
    at_hand = spec.league_robots(config)  # the registry entries whose files are installed
    return {name: registry_robot(config, name) for name in at_hand}


def _target(robot, seed: int) -> Pose:
    q_star = np.random.default_rng(seed).uniform(robot.lower, robot.upper)
    T = robot.fk(q_star)
    return Pose(name=f"q{seed}", position=T[:3, 3], rotation=T[:3, :3])


def _solved_within_limits(robot, problem, q) -> bool:
    inside = np.all(q >= robot.lower) and np.all(q <= robot.upper)
    return bool(inside and _Checker(problem)(q) <= EPS)


# ---------------------------------------------------------------------------- known poses
@pytest.mark.parametrize("pose", ["home", "industrial_painting", "near_singular"])
@pytest.mark.parametrize("solver", NEW_PEERS)
def test_new_peers_solve_the_paper_poses_on_the_ur3(ur3, paper_poses, pose, solver):
    """The paper's three UR3 poses: within 1e-5 per axis on our FK, inside the limits, and one
    of the closed form's exact solutions."""
    _needs(solver)
    target = paper_poses[pose]
    problem = PoseProblem(ur3, target)
    result = get_solver(solver).solve(problem, None, Budget(time_limit=2.0), 3)
    assert result.stop_reason == "tolerance" and _solved_within_limits(ur3, problem, result.q)
    exact = min(np.abs(np.mod(s.q - result.q + np.pi, 2 * np.pi) - np.pi).max()
                for s in analytic_solutions(ur3, target.matrix))  # fmt: skip
    assert exact < 1e-3


@pytest.mark.parametrize("arm", ["panda", "baxter_left"])
@pytest.mark.parametrize("solver", NEW_PEERS)
def test_new_peers_solve_known_poses_on_7_joint_arms(robots, arm, solver):
    """Targets FK(q*) of random q* on the Panda and on Baxter's left arm (a branch of a dual-arm
    tree), nominal start: each answer is within the limits and 1e-5 per axis of the target, by
    our compiled check and by Pinocchio's FK of the file (independent of the solver)."""
    _needs(solver)
    pin = pytest.importorskip("pinocchio")
    if arm not in robots:
        pytest.skip(f"{arm}'s robot description is not installed (the robots extra)")
    robot = robots[arm]
    model = pin.buildModelFromXML(robot.urdf_text)
    data = model.createData()
    base = model.getFrameId(robot.base_link, pin.BODY)
    tip = model.getFrameId(robot.tip_link, pin.BODY)
    start = 0.5 * (robot.lower + robot.upper)
    for seed in range(3):
        target = _target(robot, seed)
        problem = PoseProblem(robot, target)
        result = get_solver(solver).solve(problem, None, Budget(time_limit=2.0), seed,
                                          initial_points=start[None])  # fmt: skip
        assert _solved_within_limits(robot, problem, result.q), (solver, seed)
        qp = pin.neutral(model)
        for k, name in enumerate(robot.chain.joint_names):
            qp[model.joints[model.getJointId(name)].idx_q] = result.q[k]
        pin.framesForwardKinematics(model, data, qp)
        T = (data.oMf[base].inverse() * data.oMf[tip]).homogeneous
        np.testing.assert_allclose(T[:3, 3], target.position, atol=2e-5)


# ---------------------------------------------------------------------------- the toolbox
def test_the_toolbox_loads_what_it_can_and_names_why_not(robots):
    """Through its own URDF loader, the toolbox's model of every arm it loads is the chain (FK
    checked on load); the rtb-data KUKA and ABB files name mesh packages (*_support) that lie
    nowhere beside them, so its xacro step refuses them, and says which package."""
    pytest.importorskip("roboticstoolbox")
    from ikbench.solvers.peers.rtb import toolbox_chain

    refused = {}
    for name, robot in robots.items():
        try:
            chain = toolbox_chain("RTB-LM", robot)
        except _loading.CannotLoadError as exc:
            refused[name] = str(exc)
            continue
        assert chain.n == robot.n_joints
        for q in np.random.default_rng(4).uniform(robot.lower, robot.upper, (3, robot.n_joints)):
            np.testing.assert_allclose(chain.fkine(q).A, robot.fk(q), rtol=0, atol=1e-9)
        np.testing.assert_array_equal(chain.qlim, np.vstack([robot.lower, robot.upper]))
    expected = {"iiwa14": "kuka_lbr_iiwa_support", "irb140": "abb_irb140_support",
                "kr16": "kuka_kr16_support", "kr120": "kuka_kr120_support",
                "kr210": "kuka_kr210_support"}  # fmt: skip
    assert set(refused) == set(expected) & set(robots)
    for name, reason in refused.items():
        assert expected[name] in reason and "\n" not in reason and "/" not in reason


def test_the_toolbox_stops_at_our_epsilon_and_counts_its_iterations(ur3, paper_poses):
    """tol = eps^2 / 2 on its E = 0.5 ||e||^2: an answer it accepts is within eps on every axis
    (a looser tol, e.g. eps, stops it early: caught by the error bound below); slimit 1, its
    iterations are the evaluations, less the one check of the shared loop."""
    pytest.importorskip("roboticstoolbox")
    solver = get_solver("RTB-LM")
    hp = solver.resolve({"epsilon": 1e-7})
    settings = solver.settings(hp)
    assert settings["tol"] == pytest.approx(0.5e-14) and settings["slimit"] == 1
    assert settings["k"] == 1.0 and settings["method"] == "chan" and settings["ilimit"] == 30
    assert solver.settings(solver.resolve({"method": "sugihara"}))["k"] == 1e-4
    assert solver.settings(solver.resolve({"method": "wampler", "k": 0.01}))["k"] == 0.01
    problem = PoseProblem(ur3, paper_poses["industrial_painting"])
    q, iterations = solver.attempt(problem, hp)(np.array(ur3.home))
    assert _Checker(problem)(q) <= 1e-7 and 2 <= iterations <= 30
    result = solver.solve(problem, hp, None, 0, initial_points=np.array(ur3.home)[None])
    assert result.evaluations == iterations + 1 and result.info["attempts"] == 1


@pytest.mark.parametrize("solver, bad", [("RTB-LM", {"k": -1.0}), ("RTB-LM", {"ilimit": 0}),
                                         ("RTB-LM", {"method": "levenberg"}),
                                         ("RTB-GN", {"pinv_damping": -0.1}),
                                         ("Pinocchio-CLIK", {"dt": 1.5}),
                                         ("Pinocchio-CLIK", {"tolerance": 0.0})])  # fmt: skip
def test_new_peers_name_a_bad_hyperparameter(solver, bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        get_solver(solver).resolve(bad)


# ---------------------------------------------------------------------------- Pinocchio-CLIK
def test_clik_model_maps_continuous_joints_and_is_the_chain(robots):
    """Kinova's continuous joints are Pinocchio's (cos, sin) pairs: the map there and back is
    the identity on angles within [-pi, pi], and Pinocchio's tip pose is our FK."""
    pytest.importorskip("pinocchio")
    from ikbench.solvers.peers.pinocchio_clik import clik_model

    if "kinova" not in robots:
        pytest.skip("example-robot-data is not installed (the robots extra)")
    robot = robots["kinova"]
    model = clik_model("Pinocchio-CLIK", robot)
    assert model.nq == 9 and model.pairs.tolist() == [True, False, False, True, False, True]
    for q in np.random.default_rng(2).uniform(robot.lower, robot.upper, (5, 6)):
        np.testing.assert_allclose(model.angles(model.configuration(q)), q, rtol=0, atol=1e-15)
        np.testing.assert_allclose(model.tip_pose(q), robot.fk(q), rtol=0, atol=1e-12)


@pytest.mark.parametrize("arm", ["UR3", "kinova", "so100"])
def test_clik_step_is_gauss_newton_on_the_log_error(robots, arm):
    """With dt = 1 and damp -> 0 the documented step solves J v = -err: from 1e-3 rad off a
    solution the error after one step is of the order of its square (a sign or damping error in
    the step leaves it linear or growing); so100 (5 joints) takes the least-squares step. The
    error is that of the tip against our FK (the check every peer is judged by)."""
    pytest.importorskip("pinocchio")
    if arm not in robots:
        pytest.skip(f"{arm}'s robot description is not installed (the robots extra)")
    robot = robots[arm]
    solver = get_solver("Pinocchio-CLIK")
    rng = np.random.default_rng(11)
    for _ in range(3):
        q_star = rng.uniform(robot.lower + 0.1, robot.upper - 0.1)
        T = robot.fk(q_star)
        problem = PoseProblem(robot, Pose.from_matrix("q", T[:3, 3], T[:3, :3]))
        start = q_star + 1e-3 * rng.standard_normal(robot.n_joints)
        before = _Checker(problem)(start)
        step = solver.attempt(problem, solver.resolve({"max_iterations": 2}))  # one step
        after = _Checker(problem)(step(start)[0])
        assert 1e-5 < before < 1e-2 and after < 50.0 * before**2, (before, after)


# ---------------------------------------------------------------------------- cannot load
def test_a_peer_that_cannot_load_a_robot_writes_the_reason_and_no_rate(config, tmp_path):
    """The toolbox refuses kr16's file: its shard rows carry 'cannot load: <reason>' and nothing
    measured; the page sets them apart (no success rate, no time) and writes the reason in the
    robots x solvers cells while the other solvers' numbers stand."""
    pytest.importorskip("roboticstoolbox")
    cfg = copy.deepcopy(config)
    if "kr16" not in spec.league_robots(cfg):
        pytest.skip("rtb-data is not installed (the robots extra)")
    cfg["league"].update({"robots": ["kr16"], "random_queries": 3, "queries_per_shard": 3,
                          "solvers": {"RTB-LM": {}, "LSQ-LM-jit": {}}})  # fmt: skip
    table = queries.build_queries(spec.queries_spec(cfg, "kr16"))
    frames = [league_shard.solve_queries(spec.shard_spec(cfg, "kr16", s, "0000"), table)
              for s in ("RTB-LM", "LSQ-LM-jit")]  # fmt: skip
    refused, solved = frames
    assert list(refused.columns) == league_shard.RUN_COLUMNS and len(refused) == 3
    assert refused["stop_reason"].str.startswith("cannot load: ").all()
    assert "kuka_kr16_support" in refused["stop_reason"][0]
    assert not refused["success"].any() and refused["time_s"].isna().all()
    assert solved["success"].all()
    runs = pd.concat(frames, ignore_index=True)
    kept, reasons = split_unloaded(runs)
    assert set(kept["solver"]) == {"LSQ-LM-jit"} and list(reasons) == [("kr16", "RTB-LM")]
    page_spec = {**spec.summary_spec(cfg), "robots": ["kr16"]}
    html = tmp_path / "league.html"
    page.write_league(page_spec, runs, str(tmp_path), str(html))
    text = html.read_text()
    assert text.count("cannot load: URDFError") == 3  # the success, median and p99 tables
    robots_table = pd.read_csv(tmp_path / "robots_table.csv")
    assert list(robots_table["solver"]) == ["LSQ-LM-jit"]  # no rate for RTB-LM
    fastest = pd.read_csv(tmp_path / "fastest.csv")
    assert fastest["unloaded_peers"][0] == "RTB-LM" and pd.isna(fastest["peer"][0])


def test_mark_unloaded_puts_the_reason_in_the_cell():
    wide = pd.DataFrame({"robot": ["UR3", "kr16"], "A": [1.0, 2.0]})
    marked = mark_unloaded(wide, {("kr16", "A"): "why", ("UR3", "B"): "other"})
    assert marked.to_dict("list") == {"robot": ["UR3", "kr16"], "A": [1.0, "cannot load: why"],
                                      "B": ["cannot load: other", None]}  # fmt: skip


# ---------------------------------------------------------------------------- missing package
def test_a_solver_whose_package_is_missing_is_left_out_with_the_hint(config, monkeypatch):
    from ikbench.solvers.peers.rtb import RtbGN

    monkeypatch.setattr(RtbGN, "requires", ("no_such_toolbox_module",))
    cfg = copy.deepcopy(config)
    cfg["league"]["solvers"] = {"LSQ-LM-jit": {}, "RTB-GN": {}, "RTB-LM": {}}
    left_out = spec.left_out_solvers(cfg)
    assert list(left_out) == ["RTB-GN"]
    assert "no_such_toolbox_module" in left_out["RTB-GN"]
    assert "pip install 'ikbench[peers]'" in left_out["RTB-GN"]
    assert spec.league_solvers(cfg) == ["LSQ-LM-jit", "RTB-LM"]
    assert spec.summary_spec(cfg)["left_out"] == left_out


@pytest.mark.parametrize("solver, module", [("RTB-NR", "roboticstoolbox"),
                                            ("Pinocchio-CLIK", "pinocchio")])  # fmt: skip
def test_a_missing_package_is_a_clear_error(ur3, paper_poses, monkeypatch, solver, module):
    from ikbench.solvers.peers import pinocchio_clik, rtb

    monkeypatch.setitem(__import__("sys").modules, module, None)  # import -> ImportError
    for cache in (rtb.toolbox_chain, pinocchio_clik.clik_model):  # nothing built yet
        monkeypatch.setattr(cache, "models", {})
        monkeypatch.setattr(cache, "by_robot", {})
    with pytest.raises(OptionalDependencyError, match=r"pip install 'ikbench\["):
        get_solver(solver).solve(PoseProblem(ur3, paper_poses["home"]), None, None, 0)


# ---------------------------------------------------------------------------- who is fastest
def _table(rows) -> pd.DataFrame:
    columns = ["robot", "solver", "success_rate", "time_median_ms", "time_p99_ms"]
    return pd.DataFrame.from_records(rows, columns=columns).assign(queries=100)


def test_fastest_peer_beside_ikbench_best_and_the_goal():
    """The fastest peer is the smallest median among the peers (whatever its success); ours the
    fastest at >= 99.9 % success; the goal needs all three of success, median <= 0.5x and p99
    <= the peer's median, each checked failing alone."""
    table = _table([
        ("A", "TRAC-IK", 1.0, 0.40, 2.0), ("A", "RTB-LM", 0.98, 0.20, 3.0),
        ("A", "LSQ-LM-jit", 1.0, 0.08, 0.15), ("A", "LSQ-LM", 1.0, 0.05, 0.5),
        ("A", "PSO", 0.5, 0.01, 0.02),
        ("B", "TRAC-IK", 1.0, 0.40, 2.0), ("B", "LSQ-LM-jit", 1.0, 0.21, 0.3),  # median 0.525x
        ("C", "TRAC-IK", 1.0, 0.40, 2.0), ("C", "LSQ-LM-jit", 1.0, 0.10, 0.41),  # p99 > median
        ("D", "TRAC-IK", 1.0, 0.40, 2.0), ("D", "LSQ-LM-jit", 0.998, 0.10, 0.2),  # 99.8 %
    ])  # fmt: skip
    peers, ours = ["TRAC-IK", "RTB-LM"], ["LSQ-LM-jit", "LSQ-LM", "PSO"]
    frame = who.fastest_table(table, ["A", "B", "C", "D", "E"], peers, ours, 0.999,
                              {("D", "RTB-LM"): "no package"}).set_index("robot")  # fmt: skip
    assert list(frame.index) == ["A", "B", "C", "D"]  # E has no rows
    a = frame.loc["A"]
    assert (a["peer"], a["peer_success"], a["peer_median_ms"]) == ("RTB-LM", 0.98, 0.20)
    assert (a["ours"], a["ours_median_ms"]) == ("LSQ-LM", 0.05)  # PSO is fast but 50 %
    assert a["median_ratio"] == pytest.approx(0.25) and a["p99_to_peer_median"] == 2.5
    assert not a["meets_goal"]  # its p99 (0.5 ms) is above RTB-LM's median
    assert frame.loc["B", "median_ratio"] == pytest.approx(0.525)
    assert not frame.loc["B", "meets_goal"]
    assert not frame.loc["C", "meets_goal"]
    d = frame.loc["D"]
    assert d["ours_success"] == 0.998 and not d["meets_goal"] and d["unloaded_peers"] == "RTB-LM"
    table.loc[(table["robot"] == "C") & (table["solver"] == "LSQ-LM-jit"), "time_p99_ms"] = 0.4
    assert who.fastest_table(table, ["C"], peers, ours, 0.999, {})["meets_goal"][0]


def test_the_new_peers_are_peers_not_contenders():
    assert page.contenders(["LSQ-LM-jit", *NEW_PEERS, "TRAC-IK", "ikpy", "Analytic"]) == [
        "LSQ-LM-jit"
    ]
