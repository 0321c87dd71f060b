"""Joint values as ``ikbench solve`` prints them: each in its unit, the unit in the key.

A revolute joint's value is printed in degrees, a prismatic joint's in millimetres (a 0.1 m
slide used to appear as ``q_deg 5.7296``). JSON: ``q_deg`` lists the joints in chain order;
on a chain with a prismatic joint ``q_deg`` holds null at the prismatic joints and ``q_mm``
the millimetres there (null at the revolute joints), so a key's unit is true of every value
under it. Text: ``q_deg [...]`` on an all-revolute chain, else ``q [12.0000 deg, 100.0000
mm, ...]``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

__all__ = ["joint_fields", "joint_text"]


def joint_fields(prismatic: Sequence[bool], q: Sequence[float]) -> dict:
    """The record fields of the joint values ``q`` (rad or m, chain order; ``prismatic`` the
    chain's flags): ``{"q_deg": [...]}``, plus ``"q_mm"`` when a joint is prismatic."""
    degrees = [None if p else math.degrees(float(v)) for p, v in zip(prismatic, q, strict=True)]
    if not any(prismatic):
        return {"q_deg": degrees}
    millimetres = [1e3 * float(v) if p else None for p, v in zip(prismatic, q, strict=True)]
    return {"q_deg": degrees, "q_mm": millimetres}


def joint_text(record: Mapping) -> tuple[str, str]:
    """(label, values) of a record's joints for the text block: ("q_deg", "[a, b]") or, with a
    prismatic joint, ("q", "[a deg, b mm, ...]")."""
    degrees = record["q_deg"]
    if "q_mm" not in record:
        return "q_deg", "[" + ", ".join(f"{v:.4f}" for v in degrees) + "]"
    values = [f"{d:.4f} deg" if d is not None else f"{m:.4f} mm"
              for d, m in zip(degrees, record["q_mm"], strict=True)]  # fmt: skip
    return "q", "[" + ", ".join(values) + "]"
