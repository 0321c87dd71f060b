"""The Levenberg-Marquardt baseline: the paper's three poses, its damping schedule, the singular
guard, the stop rules and settings validation."""

from __future__ import annotations

import numpy as np
import pytest

from ikbench.kinematics.pose import Pose
from ikbench.solvers.levenberg_marquardt import LMSettings, LMSettingsError, solve_lm, warm_up
from paper_data import TABLE7_ITERATIONS, TABLE7_Q_DEG, TABLE7_RESIDUAL

# Paper Section 6 / Table 7 (tests/paper_data.py).
PAPER_LM = {
    pose: {"iterations": TABLE7_ITERATIONS[pose], "residual": TABLE7_RESIDUAL[pose], "q_deg": q}
    for pose, q in TABLE7_Q_DEG.items()
}
POSES = sorted(PAPER_LM)


@pytest.fixture(scope="module")
def settings(config) -> LMSettings:
    return LMSettings.from_config(config["lm"])


@pytest.fixture(scope="module")
def lm_results(ur3, paper_poses, settings):
    warm_up()
    return {name: solve_lm(ur3, paper_poses[name], settings=settings) for name in POSES}


def flange_rotated(robot, q, angle):
    """Target = FK(q) turned by ``angle`` (rad) about the flange z axis (joint 6), position kept."""
    q = np.array(q, dtype=float)
    q[5] += angle
    return Pose.from_transform("rotated", robot.fk(q))


# ---------------------------------------------------------------------------- paper poses
def test_config_lm_section_is_the_paper_scheme(settings):
    assert settings == LMSettings()
    assert (settings.mu0, settings.mu_decrease, settings.mu_increase) == (1e-3, 0.1, 10.0)
    assert (settings.tolerance, settings.singular_penalty, settings.singular_eps) == (
        1e-8,
        1000.0,
        1e-4,
    )


@pytest.mark.parametrize("name", POSES)
def test_converges_on_paper_poses_from_home(name, ur3, paper_poses, lm_results):
    res, target = lm_results[name], paper_poses[name]
    assert res.converged and res.stop_reason == "tolerance"
    assert res.iterations <= 20
    assert res.residual < 1e-8 and res.f_pose < 1e-8
    assert res.history.shape == (res.iterations + 1,)
    assert res.history[-1] == res.residual and np.all(np.diff(res.history) <= 0)
    assert res.evaluations == res.iterations + 1  # every step accepted on these poses
    assert np.all(res.q >= -np.pi) and np.all(res.q < np.pi)
    T = ur3.fk(res.q)
    np.testing.assert_allclose(T[:3, 3], target.position, atol=1e-8)
    np.testing.assert_allclose(T[:3, :3], target.rotation, atol=1e-8)
    assert res.sigma_min == pytest.approx(ur3.sigma_min(res.q), rel=1e-9)


@pytest.mark.parametrize("name", POSES)
def test_no_more_iterations_than_the_paper(name, lm_results):
    # From home_deg we need 3 / 5 / 7 steps (paper: 8 / 6 / 7); we stop at the first iterate
    # below 1e-8, so our final residuals (~1e-9) are larger than the paper's (1e-13..1e-11).
    assert lm_results[name].iterations <= PAPER_LM[name]["iterations"]


@pytest.mark.parametrize(
    ("name", "atol_deg"),
    [("home", 0.02), ("industrial_painting", 0.02), ("near_singular", 1e-3)],
)
def test_reaches_the_paper_table7_solution(name, atol_deg, ur3, paper_poses, lm_results):
    """Same IK branch as Table 7 on all three poses. near_singular agrees to the printed 4
    decimals; home and industrial_painting differ by ~0.014 deg in q3/q4 because Table 7's
    values themselves miss the target by ~5e-5 m under the config's DH table, while ours are
    exact (FK residual < 1e-8 m)."""
    ours = np.degrees(lm_results[name].q)
    paper = np.array(PAPER_LM[name]["q_deg"])
    np.testing.assert_allclose(ours, paper, atol=atol_deg)
    paper_miss = np.linalg.norm(ur3.fk(np.radians(paper))[:3, 3] - paper_poses[name].position)
    ours_miss = np.linalg.norm(ur3.fk(lm_results[name].q)[:3, 3] - paper_poses[name].position)
    assert ours_miss < 1e-8
    if atol_deg > 1e-3:
        assert np.abs(ours - paper).max() > 1e-3  # the gap is real, not a rounding of ours
        assert paper_miss > 1e-5


# ---------------------------------------------------------------------------- error vector
@pytest.mark.parametrize("name", POSES)
def test_seed_residual_is_the_eq14_error_norm(name, ur3, paper_poses):
    """history[0] = ||[p_d - p; 0.5 sum_k R[:, k] x R_d[:, k]]|| at the seed (numpy check of
    the compiled path, including the row-major target rotation)."""
    target = paper_poses[name]
    q0 = np.radians([20.0, -70.0, -100.0, -80.0, 60.0, 15.0])
    T = ur3.fk(q0)
    R, R_d = T[:3, :3], target.rotation
    e_o = 0.5 * sum(np.cross(R[:, k], R_d[:, k]) for k in range(3))
    e = np.concatenate([target.position - T[:3, 3], e_o])
    res = solve_lm(ur3, target, q0, LMSettings(max_iterations=0))
    assert res.history[0] == pytest.approx(np.linalg.norm(e), rel=1e-12)
    assert res.f_pose == pytest.approx(
        np.sqrt(np.sum((target.position - T[:3, 3]) ** 2) + np.sum((R_d - R) ** 2)), rel=1e-12
    )
    assert res.sigma_min == pytest.approx(ur3.sigma_min(q0), rel=1e-9)


# ---------------------------------------------------------------------------- damping schedule
def test_accepted_step_divides_mu_by_ten(ur3, paper_poses):
    res = solve_lm(ur3, paper_poses["home"], settings=LMSettings(max_iterations=1))
    assert res.iterations == 1 and res.evaluations == 2
    assert res.mu == pytest.approx(1e-4)
    assert res.history[1] < res.history[0]


def test_rejected_step_multiplies_mu_by_ten_and_keeps_q(ur3):
    """170 deg about the flange axis: e_o = sin(170 deg) z points the short way round, but
    turning towards the target *raises* ||e_o|| = sin(angle) while the angle exceeds 90 deg,
    so every step fails the cost test."""
    target = flange_rotated(ur3, ur3.home, np.radians(170.0))
    one = solve_lm(ur3, target, settings=LMSettings(max_iterations=1))
    assert one.mu == pytest.approx(1e-2)
    np.testing.assert_array_equal(one.q, ur3.home)
    assert one.history[1] == one.history[0]
    many = solve_lm(ur3, target, settings=LMSettings(max_iterations=25))
    assert many.mu == pytest.approx(1e-3 * 10.0**25, rel=1e-9)


def test_non_convergence_respects_the_iteration_cap(ur3):
    target = flange_rotated(ur3, ur3.home, np.radians(170.0))
    res = solve_lm(ur3, target, settings=LMSettings(max_iterations=25))
    assert not res.converged and res.stop_reason == "max_iterations"
    assert res.iterations == 25 and res.evaluations == 26
    assert res.history.shape == (26,)
    assert res.f_pose > 1.0


def test_a_step_too_small_to_move_q_stops_the_run(ur3):
    """All steps rejected: mu grows tenfold per step until q + dq == q in float64."""
    q0 = ur3.home + 0.1  # no joint at 0, so a tiny step cannot move q
    target = flange_rotated(ur3, q0, np.radians(170.0))
    res = solve_lm(ur3, target, q0, LMSettings(max_iterations=1000))
    assert res.stop_reason == "stalled" and not res.converged
    assert 10 < res.iterations < 1000 and res.evaluations == res.iterations
    np.testing.assert_allclose(res.q, q0, atol=1e-15)


def test_iteration_cap_cuts_a_converging_run(ur3, paper_poses):
    res = solve_lm(ur3, paper_poses["near_singular"], settings=LMSettings(max_iterations=3))
    assert not res.converged and res.iterations == 3 and res.residual > 1e-8


def test_zero_iterations_only_evaluates_the_seed(ur3, paper_poses):
    res = solve_lm(ur3, paper_poses["home"], settings=LMSettings(max_iterations=0))
    assert res.iterations == 0 and res.evaluations == 1 and not res.converged
    np.testing.assert_allclose(res.q, ur3.home)


def test_seed_at_the_target_stops_immediately(ur3, paper_poses, lm_results):
    res = solve_lm(ur3, paper_poses["near_singular"], q0=lm_results["near_singular"].q)
    assert res.converged and res.iterations == 0 and res.evaluations == 1


def test_half_turn_orientation_error_is_not_converged(ur3):
    """e_o vanishes at a 180 deg error too: ||e|| ~ 1e-16 there but the pose is wrong."""
    target = flange_rotated(ur3, ur3.home, np.pi)
    res = solve_lm(ur3, target)
    assert res.residual < 1e-8
    assert not res.converged and res.stop_reason == "orientation_flip"
    assert res.f_pose == pytest.approx(np.sqrt(8.0), rel=1e-9)


# ---------------------------------------------------------------------------- singular guard
def test_singular_guard_rejects_steps_into_the_wrist_singularity(ur3):
    """Target whose only nearby solutions have q5 = 0 (sigma_min(J) = 0): with Omega = 1000 the
    run never accepts a point with sigma_min < 1e-4; without it LM walks into the singularity."""
    q_singular = np.radians([10.0, -80.0, -100.0, -60.0, 0.0, 30.0])
    assert ur3.sigma_min(q_singular) < 1e-12
    target = Pose.from_transform("wrist_singular", ur3.fk(q_singular))
    q0 = q_singular + 0.01
    guarded = solve_lm(ur3, target, q0)
    assert not guarded.converged and guarded.stop_reason == "max_iterations"
    assert guarded.sigma_min >= 1e-4 and ur3.sigma_min(guarded.q) >= 1e-4
    assert guarded.evaluations == guarded.iterations + 1
    unguarded = solve_lm(ur3, target, q0, LMSettings(singular_penalty=0.0))
    assert unguarded.converged and unguarded.sigma_min < 1e-4


# ---------------------------------------------------------------------------- settings
@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("mu0", 0.0),
        ("mu0", -1e-3),
        ("mu_decrease", 1.0),
        ("mu_decrease", 0.0),
        ("mu_increase", 1.0),
        ("tolerance", 0.0),
        ("tolerance", float("nan")),
        ("max_iterations", -1),
        ("max_iterations", 2.5),
        ("max_iterations", True),
        ("max_iterations", "100"),
        ("singular_penalty", -1.0),
        ("singular_eps", float("inf")),
        ("mu_increase", "ten"),
    ],
)
def test_bad_settings_name_the_key(key, value):
    with pytest.raises(LMSettingsError, match=rf"lm\.{key} must"):
        LMSettings.from_config({key: value})


def test_unknown_settings_key_is_named():
    with pytest.raises(LMSettingsError, match="mu_0"):
        LMSettings.from_config({"mu_0": 1e-3})
    with pytest.raises(LMSettingsError, match="mapping"):
        LMSettings.from_config([1e-3])


def test_workflow_keys_of_the_lm_section_are_skipped():
    assert LMSettings.from_config({"timing_repeats": 25, "mu0": 1e-2}) == LMSettings(mu0=1e-2)


def test_settings_accept_integral_numbers():
    s = LMSettings.from_config({"max_iterations": 50.0, "mu_increase": 10})
    assert s.max_iterations == 50 and isinstance(s.max_iterations, int)
    assert s.mu_increase == 10.0 and isinstance(s.mu_increase, float)
    assert LMSettings.from_config(None) == LMSettings()


def test_bad_seed_is_rejected(ur3, paper_poses):
    with pytest.raises(ValueError, match="shape"):
        solve_lm(ur3, paper_poses["home"], q0=[0.0, 1.0])
    with pytest.raises(ValueError, match="NaN"):
        solve_lm(ur3, paper_poses["home"], q0=[np.nan] * 6)


def test_lm_hands_the_chain_kernel_writable_targets(ur3, paper_poses, settings):
    """A Pose's position and rotation are read-only, a distinct numba type: LM passes writable
    copies, so pose_error_jacobian keeps the one signature the compile job warms (a read-only
    variant would compile again, ~3 s, in every job that solved a pose)."""
    import numba

    from ikbench.kinematics import chain_kernels

    pose = paper_poses["home"]
    assert not pose.position.flags.writeable
    solve_lm(ur3, pose, np.asarray(ur3.home), settings)
    signatures = chain_kernels.pose_error_jacobian.signatures
    assert signatures
    for signature in signatures:
        assert all(isinstance(t, numba.types.Array) and t.mutable for t in signature), signature
