"""A URDF description of a DH robot (the chain other IK libraries, e.g. TRAC-IK, read).

Standard DH ``A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`` becomes a chain of revolute joints
about their local z axis: joint i's origin is the fixed part ``Tz(d_{i-1}) Tx(a_{i-1})
Rx(alpha_{i-1})`` of the previous link (identity for the first joint), i.e. URDF
``<origin xyz="a 0 d" rpy="alpha 0 0"/>``, and a fixed joint carries the last link's fixed part
to the flange. So FK of the URDF chain from ``BASE_LINK`` to ``TIP_LINK`` is ``DHRobot.fk``.
Numbers are written with ``repr`` (shortest exact float64 round trip); joint limits are the
robot's (rad).
"""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

__all__ = ["BASE_LINK", "TIP_LINK", "robot_urdf"]

BASE_LINK = "base_link"
TIP_LINK = "flange"


def _origin(a: float, alpha: float, d: float) -> str:
    return f'<origin xyz="{float(a)!r} 0.0 {float(d)!r}" rpy="{float(alpha)!r} 0.0 0.0"/>'


def robot_urdf(robot) -> str:
    """The URDF document (str) of ``robot`` (a :class:`ikbench.kinematics.robot.DHRobot`: its
    name, n_joints, DH columns a, alpha, d and limits lower, upper): links base_link,
    link_1..link_n, flange."""
    n = robot.n_joints
    links = [BASE_LINK, *(f"link_{i}" for i in range(1, n + 1)), TIP_LINK]
    parts = [f"<robot name={quoteattr(robot.name)}>"]
    parts += [f'  <link name="{link}"/>' for link in links]
    identity = '<origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>'
    for i in range(n):
        origin = identity if i == 0 else _origin(robot.a[i - 1], robot.alpha[i - 1], robot.d[i - 1])
        parts += [
            f'  <joint name="joint_{i + 1}" type="revolute">',
            f'    <parent link="{links[i]}"/>',
            f'    <child link="{links[i + 1]}"/>',
            f"    {origin}",
            '    <axis xyz="0 0 1"/>',
            f'    <limit lower="{float(robot.lower[i])!r}" upper="{float(robot.upper[i])!r}"'
            ' effort="1.0" velocity="1.0"/>',
            "  </joint>",
        ]
    parts += [
        '  <joint name="flange_fixed" type="fixed">',
        f'    <parent link="{links[n]}"/>',
        f'    <child link="{TIP_LINK}"/>',
        f"    {_origin(robot.a[n - 1], robot.alpha[n - 1], robot.d[n - 1])}",
        "  </joint>",
        "</robot>",
    ]
    return "\n".join(parts) + "\n"
