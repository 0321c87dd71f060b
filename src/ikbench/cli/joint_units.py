"""Joint values as ``ikbench solve`` prints them: each in its unit, the unit in the key.

A revolute joint's value is printed in degrees, a prismatic joint's in millimetres (a 0.1 m
slide used to appear as ``q_deg 5.7296``). JSON: ``q_deg`` lists the joints in chain order;
on a chain with a prismatic joint ``q_deg`` holds null at the prismatic joints and ``q_mm``
the millimetres there (null at the revolute joints), so a key's unit is true of every value
under it. Text: ``q_deg [...]`` on an all-revolute chain, else ``q [12.0000 deg, 100.0000
mm, ...]``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ikbench.kinematics.units import DISPLAY_UNITS, to_display

__all__ = ["joint_fields", "joint_text"]

DEG_KEY, MM_KEY = f"q_{DISPLAY_UNITS[False]}", f"q_{DISPLAY_UNITS[True]}"  # q_deg, q_mm


def joint_fields(prismatic: Sequence[bool], q: Sequence[float]) -> dict:
    """The record fields of the joint values ``q`` (rad or m, chain order; ``prismatic`` the
    chain's flags; units from :mod:`ikbench.kinematics.units`): ``{"q_deg": [...]}``, plus
    ``"q_mm"`` when a joint is prismatic."""
    values = to_display(prismatic, q).tolist()
    if not any(prismatic):
        return {DEG_KEY: values}
    return {
        DEG_KEY: [None if p else v for p, v in zip(prismatic, values, strict=True)],
        MM_KEY: [v if p else None for p, v in zip(prismatic, values, strict=True)],
    }


def joint_text(record: Mapping) -> tuple[str, str]:
    """(label, values) of a record's joints for the text block: ("q_deg", "[a, b]") or, with a
    prismatic joint, ("q", "[a deg, b mm, ...]")."""
    degrees = record[DEG_KEY]
    if MM_KEY not in record:
        return DEG_KEY, "[" + ", ".join(f"{v:.4f}" for v in degrees) + "]"
    deg, mm = DISPLAY_UNITS[False], DISPLAY_UNITS[True]
    values = [f"{d:.4f} {deg}" if d is not None else f"{m:.4f} {mm}"
              for d, m in zip(degrees, record[MM_KEY], strict=True)]  # fmt: skip
    return "q", "[" + ", ".join(values) + "]"
