"""Can the arm reach a pose? A bound on the flange's distance from the shoulder, and, for a
UR-type arm, the closed form's answer (which needs no forward kinematics, so the workflow's
config check, which asks this of every configured pose, loads no compiled kernel)."""

from __future__ import annotations

from ikbench.kinematics.analytic import NotAnalyticError, is_reachable

__all__ = ["unreachable_reason"]


def unreachable_reason(robot, pose) -> str | None:
    """Why the flange of ``robot`` (a DHRobot or Chain) cannot reach ``pose`` (a
    :class:`~ikbench.kinematics.pose.Pose`), or None if it may: farther from the shoulder than
    ``robot.reach()`` (m), or (UR-type arm) no exact IK solution within the joint limits."""
    distance, reach = robot.shoulder_distance(pose.position), robot.reach()
    if distance > reach:
        return f"is {distance:.4g} m from the shoulder; the arm reaches at most {reach:.4g} m"
    try:
        reachable = is_reachable(robot, pose.matrix)
    except NotAnalyticError:
        return None
    if not reachable:
        return (
            f"has no exact IK solution within the joint limits (analytic IK; {distance:.4g} m "
            f"from the shoulder, reach {reach:.4g} m)"
        )
    return None
