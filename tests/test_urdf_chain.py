"""Robots from URDF: the chain model, its compiled kernels against Pinocchio, DH = URDF bit for
bit, the shipped registry, 7-joint arms solved by every local peer, and bad input."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from conftest import config_error
from ikbench.kinematics import chain_kernels, dh_kernels, linalg_kernels
from ikbench.kinematics.chain import ChainError
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robots import load_robot, registry_robot
from ikbench.kinematics.urdf_load import INSTALL_HINTS, load_urdf_chain
from ikbench.kinematics.urdf_write import robot_urdf
from ikbench.pipeline.checks import check_league, check_robots, check_workflow_config
from ikbench.solvers.base import Budget
from ikbench.solvers.peers._restarts import _Checker
from ikbench.solvers.registry import get_solver

pin = pytest.importorskip("pinocchio")  # the test extra installs it (pyproject: test)
pytest.importorskip("rtbdata")  # the robots extra (CI installs it)


@pytest.fixture(scope="module")
def robots(config) -> dict:
    return {name: registry_robot(config, name) for name in config["robots"]}


def _pinocchio(robot):
    """(model, data, frame ids of base and tip) of the robot's URDF read by Pinocchio."""
    model = pin.buildModelFromXML(robot.urdf_text)
    return (
        model,
        model.createData(),
        model.getFrameId(robot.base_link, pin.BODY),  # a link (so100: a joint has its name)
        model.getFrameId(robot.tip_link, pin.BODY),
    )


def _pinocchio_q(model, robot, q):
    """Pinocchio's configuration vector with the chain's joints at q (continuous: cos, sin)."""
    qp = pin.neutral(model)
    for k, name in enumerate(robot.chain.joint_names):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:
            qp[joint.idx_q : joint.idx_q + 2] = np.cos(q[k]), np.sin(q[k])
        else:
            qp[joint.idx_q] = q[k]
    return qp


def _pinocchio_fk_jacobian(robot, q):
    """Tip pose in the base frame (4, 4) and the base-frame geometric Jacobian (6, n)."""
    model, data, base, tip = _pinocchio(robot)
    qp = _pinocchio_q(model, robot, q)
    pin.computeJointJacobians(model, data, qp)
    pin.updateFramePlacements(model, data)
    base_pose = data.oMf[base]
    T = (base_pose.inverse() * data.oMf[tip]).homogeneous
    J = pin.getFrameJacobian(model, data, tip, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    R = base_pose.rotation.T
    columns = [model.joints[model.getJointId(n)].idx_v for n in robot.chain.joint_names]
    J = J[:, columns]
    return T, np.vstack([R @ J[:3], R @ J[3:]])


def test_every_shipped_robot_has_the_files_joints_and_limits(robots):
    """Joint names, count and limits of every registry robot are those Pinocchio reads from the
    same document along the path from the tip's joint up to the base."""
    assert sorted(robots) == sorted(
        ["UR3", "UR5", "UR10", "iiwa14", "panda", "irb140", "kr16", "kr120", "kr210", "puma560",
         "kinova", "tiago", "so100", "baxter_left", "z1"]
    )  # fmt: skip
    for name, robot in robots.items():
        model, _, base, tip = _pinocchio(robot)
        path, joint = [], model.frames[tip].parentJoint
        while joint != model.frames[base].parentJoint:
            path.append(model.names[joint])
            joint = model.parents[joint]
        assert tuple(path[::-1]) == robot.chain.joint_names, name
        joints = [model.joints[model.getJointId(j)] for j in robot.chain.joint_names]
        bounded = np.array([j.nq == 1 for j in joints])  # continuous: (cos, sin), no limits
        ids = [j.idx_q for j, b in zip(joints, bounded, strict=True) if b]
        np.testing.assert_array_equal(model.lowerPositionLimit[ids], robot.lower[bounded],
                                      err_msg=name)  # fmt: skip
        np.testing.assert_array_equal(model.upperPositionLimit[ids], robot.upper[bounded],
                                      err_msg=name)  # fmt: skip
        np.testing.assert_array_equal(robot.lower[~bounded], -np.pi)  # continuous_limits
        np.testing.assert_array_equal(robot.upper[~bounded], np.pi)
    assert robots["iiwa14"].n_joints == robots["panda"].n_joints == 7
    assert robots["iiwa14"].upper[6] == pytest.approx(3.0541)  # joint_a7 in the file
    # the arms of the second collection: what each was chosen for
    kinova = pin.buildModelFromXML(robots["kinova"].urdf_text)
    continuous = [kinova.joints[kinova.getJointId(j)].nq == 2
                  for j in robots["kinova"].chain.joint_names]  # fmt: skip
    assert continuous == [True, False, False, True, False, True]
    assert robots["tiago"].chain.prismatic == (True,) + (False,) * 7
    assert robots["tiago"].upper[0] == pytest.approx(0.35)  # m: the torso lift
    assert robots["so100"].n_joints == 5
    assert robots["baxter_left"].chain.joint_names[0] == "left_s0"  # one arm of the tree
    assert robots["z1"].n_joints == 6


def test_fk_and_jacobian_match_pinocchio_on_every_shipped_robot(robots):
    rng = np.random.default_rng(18)
    for name, robot in robots.items():
        for q in rng.uniform(robot.lower, robot.upper, (10, robot.n_joints)):
            T_ref, J_ref = _pinocchio_fk_jacobian(robot, q)
            chain = robot.chain
            compiled, reference = (
                (robot.fk(q), robot.jacobian(q)),
                (
                    chain.reference_fk(q),
                    chain.reference_jacobian(q),
                ),
            )
            for T, J in (compiled, reference):
                np.testing.assert_allclose(T, T_ref, rtol=0, atol=1e-12, err_msg=name)
                np.testing.assert_allclose(J, J_ref, rtol=0, atol=1e-12, err_msg=name)


def test_ikpy_reads_every_shipped_robot_to_our_fk(robots):
    """ikpy parses the same URDF on its own (an independent check of the import): its FK of
    the chain cut at the tip link equals ours."""
    pytest.importorskip("ikpy")
    from ikbench.solvers.peers.ikpy_peer import ikpy_chain

    rng = np.random.default_rng(5)
    for name, robot in robots.items():
        chain, mask = ikpy_chain(robot)
        assert int(mask.sum()) == robot.n_joints, name
        for q in rng.uniform(robot.lower, robot.upper, (5, robot.n_joints)):
            full = np.zeros(mask.shape[0])
            full[mask] = q
            np.testing.assert_allclose(chain.forward_kinematics(full), robot.fk(q), atol=1e-12)


def test_solution_distances_of_the_league_rows():
    """start_distance is the Euclidean norm from the start; centre_distance the largest
    |q - c| / h: 0 at the joint-limit centre, 1 on a limit."""
    from ikbench.paper.redundancy import solution_distances

    lower, upper = np.array([-1.0, 0.0, -2.0]), np.array([1.0, 2.0, 0.0])
    start, centre = solution_distances([0.5, 2.0, -1.0], [0.5, 1.0, 0.0], lower, upper)
    assert start == pytest.approx(np.sqrt(2.0)) and centre == 1.0
    assert solution_distances([0.0, 1.0, -1.0], [0.0, 1.0, -1.0], lower, upper) == (0.0, 0.0)
    assert solution_distances([0.25, 1.0, -1.0], [0.0, 1.0, -1.0], lower, upper)[1] == 0.25


SYNTHETIC = """<robot name="synthetic">
  <link name="world"/><link name="base"/><link name="a"/><link name="a_fixed"/><link name="b"/>
  <link name="c"/><link name="d"/><link name="e"/><link name="tool"/><link name="side"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.2 0.1"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.4"/><axis xyz="0 0 -1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="spacer" type="fixed"><parent link="a"/><child link="a_fixed"/>
    <origin xyz="0.05 0.01 0" rpy="1.2 0 0"/></joint>
  <joint name="j2" type="prismatic"><parent link="a_fixed"/><child link="b"/>
    <origin xyz="0.1 0 0" rpy="0 0.5 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.4" effort="1" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="0 0.2 0.1" rpy="-0.7 0.2 1.1"/><axis xyz="0.6 0 0.8"/></joint>
  <joint name="j4" type="revolute"><parent link="c"/><child link="d"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="d"/><child link="e"/>
    <origin xyz="0 0 0.15" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="flange" type="fixed"><parent link="e"/><child link="tool"/>
    <origin xyz="0 0 0.08" rpy="0 1.5707963267948966 0"/></joint>
  <joint name="branch" type="fixed"><parent link="base"/><child link="side"/></joint>
</robot>
"""


@pytest.fixture
def synthetic(tmp_path):
    path = tmp_path / "synthetic.urdf"
    path.write_text(SYNTHETIC)
    return path


def test_every_joint_kind_folds_and_moves_as_pinocchio_says(synthetic):
    """Fixed joints before, between and after movable ones; -z, x, y and general axes;
    prismatic and continuous joints; a side branch off the path."""
    chain = load_urdf_chain(str(synthetic), "world", "tool", continuous_range=(-3.0, 3.0))
    assert chain.joint_names == ("j1", "j2", "j3", "j4", "j5")
    assert chain.prismatic == (False, True, False, False, False)
    np.testing.assert_array_equal(chain.codes, [3.0, 4.0, 3.0, 1.0, 2.0])
    np.testing.assert_array_equal(chain.lower, [-2.0, -0.1, -3.0, -1.0, -3.0])
    np.testing.assert_array_equal(chain.upper, [2.0, 0.4, 3.0, 1.5, 3.0])
    rng = np.random.default_rng(3)
    for q in rng.uniform(chain.lower, chain.upper, (20, 5)):
        T_ref, J_ref = _pinocchio_fk_jacobian(chain, q)
        np.testing.assert_allclose(chain.fk(q), T_ref, rtol=0, atol=1e-12)
        np.testing.assert_allclose(chain.jacobian(q), J_ref, rtol=0, atol=1e-12)
        np.testing.assert_allclose(chain.reference_fk(q), T_ref, rtol=0, atol=1e-12)
    sub = load_urdf_chain(str(synthetic), "a_fixed", "d")  # a chain from a middle link
    assert sub.joint_names == ("j2", "j3", "j4")


def _ur3_pair(ur3, tmp_path):
    path = tmp_path / "ur3.urdf"
    path.write_text(robot_urdf(ur3))
    urdf = load_robot(
        {"urdf": str(path), "base_link": "base_link", "tip_link": "flange", "name": "UR3",
         "home_deg": np.degrees(ur3.home).tolist()}
    )  # fmt: skip
    return ur3, urdf


def test_dh_chain_kernels_equal_the_dh_kernels_bit_for_bit(ur3):
    """On a DH table's chain, every product with an exact 0 or 1 adds nothing: the general
    population kernel gives the DH fast path's bits, so the paper's numbers do not move."""
    dh, chain = dh_kernels.dh_arrays(ur3), chain_kernels.chain_arrays(ur3)
    rng = np.random.default_rng(0)
    p, R = rng.uniform(-0.3, 0.3, 3), np.eye(3).ravel().copy()
    pop = rng.uniform(-np.pi, np.pi, (64, 6))
    work = np.empty(linalg_kernels.workspace_size(6))
    for penalty in (
        linalg_kernels.PENALTY_NONE,
        linalg_kernels.PENALTY_BARRIER,
        linalg_kernels.PENALTY_SMOOTH,
    ):
        for residual in (linalg_kernels.RESIDUAL_MATRIX, linalg_kernels.RESIDUAL_PHYSICAL):
            out = [np.empty(64) for _ in range(4)]
            args = (p, R, penalty, 1e3, 0.05, residual, 0.25)
            dh_kernels.evaluate_population(pop, *dh, *args, out[0], out[1], work)
            chain_kernels.evaluate_population(pop, *chain, *args, out[2], out[3], work)
            assert out[0].tobytes() == out[2].tobytes() and out[1].tobytes() == out[3].tobytes()


@pytest.mark.parametrize("solver", ["PSO", "GWO+LM", "LM", "LSQ-LM-jit", "LM-restarts"])
def test_ur3_from_dh_and_from_its_urdf_give_the_same_runs_bit_for_bit(
    ur3, paper_poses, tmp_path, solver
):
    dh, urdf = _ur3_pair(ur3, tmp_path)
    for name in ("chain_arrays",):
        for a, b in zip(getattr(chain_kernels, name)(dh), getattr(chain_kernels, name)(urdf),
                        strict=True):  # fmt: skip
            assert a.tobytes() == b.tobytes()
    budget = Budget(population=12, max_iterations=30, stagnation=None)
    for pose in paper_poses.values():
        results = [
            get_solver(solver).solve(PoseProblem(robot, pose), None, budget, 7)
            for robot in (dh, urdf)
        ]
        a, b = results
        assert a.q.tobytes() == b.q.tobytes(), pose.name
        assert a.best_f_pose.tobytes() == b.best_f_pose.tobytes()
        assert (a.fitness, a.evaluations, a.stop_reason) == (
            b.fitness,
            b.evaluations,
            b.stop_reason,
        )


def _iiwa_target(robot, seed: int) -> tuple[np.ndarray, Pose]:
    q_star = np.random.default_rng(seed).uniform(robot.lower, robot.upper)
    T = robot.fk(q_star)
    return q_star, Pose(name="q_star", position=T[:3, 3], rotation=T[:3, :3])


@pytest.mark.parametrize("solver", ["LM-restarts", "LSQ-LM", "LSQ-LM-jit", "TRAC-IK", "ikpy"])
def test_each_peer_solves_a_known_pose_on_a_7_joint_arm(robots, solver):
    """Target FK(q*) of a random q* in the iiwa's limits, nominal start, TRAC-IK's 1e-5 per
    axis: each peer ends within the limits and within the tolerance (the compiled per-axis
    check, against an FK independent of the solver's own bookkeeping)."""
    pytest.importorskip({"TRAC-IK": "pytracik", "ikpy": "ikpy"}.get(solver, "numpy"))
    robot = robots["iiwa14"]
    for seed in range(3):
        _, target = _iiwa_target(robot, seed)
        problem = PoseProblem(robot, target)
        result = get_solver(solver).solve(problem, None, Budget(time_limit=0.5), seed)
        assert np.all(result.q >= robot.lower) and np.all(result.q <= robot.upper)
        # TRAC-IK bounds each component of KDL's twist error, whose rotation part is expressed
        # in another frame than our per-axis check's: the same error can read up to sqrt(3)
        # times larger per axis here (seen: 1.06e-5 for one of its "found" answers).
        limit = 1e-5 * (np.sqrt(3.0) if solver == "TRAC-IK" else 1.0)
        assert _Checker(problem)(result.q) <= limit, (solver, seed)
        T_ref, _ = _pinocchio_fk_jacobian(robot, result.q)
        np.testing.assert_allclose(T_ref[:3, 3], target.position, atol=2e-5)


# ---------------------------------------------------------------------------- bad input
def _joint(name, kind, parent, child, extra=""):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f"{extra}</joint>")  # fmt: skip


LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
MIMIC = '<mimic joint="j1"/>'
LINKS = '<link name="base"/><link name="l1"/><link name="tip"/>'
BAD_URDFS = {
    "does not parse": ("<robot name='r'><link name='base'></robot>", "does not parse as XML"),
    "tip not below base": (
        f"<robot name='r'>{LINKS}{_joint('j1', 'revolute', 'base', 'l1', LIMIT)}"
        f"{_joint('j2', 'revolute', 'base', 'tip', LIMIT)}</robot>",
        "tip_link 'tip' is not below base_link 'l1'",
    ),
    "unsupported joint": (
        f"<robot name='r'>{LINKS}{_joint('j1', 'floating', 'base', 'l1')}"
        f"{_joint('j2', 'revolute', 'l1', 'tip', LIMIT)}</robot>",
        "<joint name='j1' type='floating'>: unsupported joint type",
    ),
    "no movable joint": (
        f"<robot name='r'>{LINKS}{_joint('j1', 'fixed', 'base', 'l1')}"
        f"{_joint('j2', 'fixed', 'l1', 'tip')}</robot>",
        "has no movable joint",
    ),
    "missing limits": (
        f"<robot name='r'>{LINKS}{_joint('j1', 'revolute', 'base', 'l1', LIMIT)}"
        f"{_joint('j2', 'revolute', 'l1', 'tip')}</robot>",
        "<joint name='j2' type='revolute'>: <limit> needs lower and upper",
    ),
    "mimic": (
        f"<robot name='r'>{LINKS}{_joint('j1', 'revolute', 'base', 'l1', LIMIT)}"
        f"{_joint('j2', 'revolute', 'l1', 'tip', LIMIT + MIMIC)}</robot>",
        "<joint name='j2' type='revolute'>: mimics joint 'j1'",
    ),
    "closed chain": (
        f"<robot name='r'>{LINKS}{_joint('j1', 'revolute', 'base', 'l1', LIMIT)}"
        f"{_joint('j2', 'revolute', 'l1', 'tip', LIMIT)}"
        f"{_joint('j3', 'revolute', 'base', 'tip', LIMIT)}</robot>",
        "is already the child of joint 'j2' (a closed chain",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_URDFS))
def test_a_bad_urdf_stops_the_config_check_in_one_line(config, tmp_path, case):
    """Before any job: the workflow's config check names the key, the file, the element and
    the problem, on one line."""
    text, problem = BAD_URDFS[case]
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    base = "l1" if case == "tip not below base" else "base"
    cfg = copy.deepcopy(config)
    cfg["robot"] = {"name": "bad", "urdf": str(path), "base_link": base, "tip_link": "tip"}
    message = config_error(check_workflow_config, cfg, "config key robot:", str(path), problem)
    assert "\n" not in message


def test_the_analytic_floor_is_refused_for_a_robot_without_a_closed_form(config):
    from ikbench.league.settings import robot_solvers

    cfg = copy.deepcopy(config)
    cfg["league"]["robots"] = ["iiwa14"]
    assert "Analytic" in cfg["league"]["solvers"]
    config_error(check_league, cfg, "config key league.solvers.Analytic:", "no league robot")
    cfg["league"]["robots"] = ["iiwa14", "UR3"]
    check_league(cfg)  # the floor runs where a closed form exists, the rest everywhere
    assert "Analytic" not in robot_solvers(cfg, "iiwa14")
    assert "Analytic" in robot_solvers(cfg, "UR3")


def test_a_bad_registry_robot_is_named_by_its_key(config, synthetic):
    cfg = copy.deepcopy(config)
    cfg["robots"]["broken"] = {"urdf": str(synthetic), "base_link": "tool", "tip_link": "world"}
    config_error(check_workflow_config, cfg, "config key robots.broken:", "is not below")


def test_a_registry_robot_that_loaded_is_not_loaded_again_until_it_changes(
    config, synthetic, tmp_path, monkeypatch
):
    """check_robots with a markers folder loads a URDF entry once: again only when its
    settings or its file change; a URDF that fails leaves no marker and fails every time."""
    import ikbench.kinematics.robots as robots
    from ikbench.pipeline import code_fingerprints

    loaded = []
    real = robots.load_robot

    def counted(entry):
        loaded.extend([entry] if entry.get("name") == "arm" else [])
        return real(entry)

    monkeypatch.setattr(robots, "load_robot", counted)
    checked = tmp_path / "checked"
    cfg = {"robots": {"arm": {"urdf": str(synthetic), "base_link": "world", "tip_link": "tool"}}}
    for _ in range(2):
        check_robots(cfg, checked)
    assert len(loaded) == 1 and len(list(checked.iterdir())) == 1
    cfg["robots"]["arm"]["tip_link"] = "e"  # another setting: another key
    check_robots(cfg, checked)
    assert len(loaded) == 2
    synthetic.write_text(SYNTHETIC + "\n<!-- edited -->\n")  # the file's bytes changed
    code_fingerprints.forget_digests()  # digests are read once per process (a run)
    check_robots(cfg, checked)
    assert len(loaded) == 3 and len(list(checked.iterdir())) == 3
    cfg["robots"]["arm"]["tip_link"] = "nope"
    for _ in range(2):
        config_error(check_workflow_config, {**copy.deepcopy(config), **cfg}, "robots.arm")
    assert len(loaded) == 5 and len(list(checked.iterdir())) == 3


def test_a_missing_robot_package_names_the_extra_to_install(monkeypatch):
    monkeypatch.setitem(INSTALL_HINTS, "no_such_robots_module", "pip install 'ikbench[robots]'")
    with pytest.raises(ChainError, match=r"not installed; pip install 'ikbench\[robots\]'"):
        load_urdf_chain("no_such_robots_module:arm.urdf", "base", "tip")


def test_unknown_links_and_files_are_named(synthetic, tmp_path):
    with pytest.raises(ChainError, match="tip_link 'nope' is not a <link> of robot 'synthetic'"):
        load_urdf_chain(str(synthetic), "world", "nope")
    with pytest.raises(ChainError, match="no such file"):
        load_urdf_chain(str(tmp_path / "absent.urdf"), "a", "b")


def test_chain_arrays_are_fresh_copies_of_the_built_ones(ur3):
    """chain_arrays hands out copies of the arrays the chain computed when built: the same
    bits as computing them again from its transforms, and writing into one changes nothing
    else."""
    from ikbench.kinematics.chain import Chain

    chain = ur3.chain
    again = [chain.codes, chain.axes, [chain_kernels.fixed_row(O) for O in chain.origins],
             chain_kernels.fixed_row(chain.tip)]  # fmt: skip
    first, second = chain_kernels.chain_arrays(ur3), chain_kernels.chain_arrays(ur3)
    for a, b, c in zip(first, second, again, strict=True):
        assert a.tobytes() == b.tobytes() == linalg_kernels.kernel_array(c).tobytes()
        assert a.flags.writeable and a.flags.c_contiguous and a is not b
    first[2][0, 3] += 1.0
    assert chain_kernels.chain_arrays(ur3)[2].tobytes() == second[2].tobytes()
    assert isinstance(chain, Chain)
