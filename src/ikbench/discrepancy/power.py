"""Power check: can the held-out test tell a right target from a wrong one?

Every cell's curves get one budget fitted on the means (as the ``per_cell`` family) to every
paper row in turn: its own (right), another solver's on the same pose (wrong solver), its
solver's on another pose (wrong pose), or another solver's on another pose. A wrong target
that comes out explained (std and best held out) is a false positive; if wrong targets are
explained about as often as right ones, "explained" says nothing and the report says so.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from ikbench.discrepancy.heldout import Family, Key, Prepared, fit_family

__all__ = ["KINDS", "power_check", "power_rates"]

KINDS = ("right", "wrong solver", "wrong pose", "wrong solver and pose")


def _kind(cell: Key, target: Key) -> str:
    same_solver, same_pose = cell[0] == target[0], cell[1] == target[1]
    return KINDS[(not same_solver) + 2 * (not same_pose)]


def power_check(family: Family, prepared: Mapping[Key, Prepared],
                targets: Mapping[Key, Mapping[str, float]], n_paper: int,
                alpha: float) -> pd.DataFrame:  # fmt: skip
    """One row per (cell, paper row): solver, pose, target_solver, target_pose, kind, explained,
    std_explained, best_consistent, evaluations (the budget fitted to that target)."""
    frames = []
    for target in sorted(targets):
        fitted = fit_family(family, prepared, dict.fromkeys(prepared, targets[target]), n_paper,
                            alpha)  # fmt: skip
        fitted = fitted[["solver", "pose", "evaluations", "explained", "std_explained",
                         "best_consistent"]].copy()  # fmt: skip
        fitted.attrs = {}  # concat compares attrs; the replicate arrays are not needed here
        fitted["target_solver"], fitted["target_pose"] = target
        fitted["kind"] = [_kind((s, p), target) for s, p in zip(fitted["solver"], fitted["pose"],
                                                                strict=True)]  # fmt: skip
        frames.append(fitted)
    return pd.concat(frames, ignore_index=True)


def power_rates(check: pd.DataFrame) -> pd.DataFrame:
    """Per kind: targets, explained, rate (explained / targets), in KINDS order."""
    grouped = check.groupby("kind")["explained"].agg(targets="size", explained="sum")
    grouped = grouped.reindex([k for k in KINDS if k in grouped.index]).reset_index()
    grouped["rate"] = grouped["explained"] / grouped["targets"]
    return grouped
