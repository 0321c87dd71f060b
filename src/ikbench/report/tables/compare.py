"""One builder for every "ours beside the paper's" table: outer join, differences, columns.

`compare` joins our values and the paper's on key columns, adds `<metric>_paper` and
`<metric>_diff` columns and returns the frame with its display columns. A row present on one
side only keeps NaN on the other, so a missing solver or pose still renders.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ikbench.paper.numbers import pose_label
from ikbench.rendering.table_model import DIFF, KEY, OURS, PAPER, Column

__all__ = ["Key", "Metric", "POSE", "compare", "wrap_deg", "order_frame"]


@dataclass(frozen=True)
class Key:
    """A key column: name in the frames, header, format, and the labels it is shown with
    (see :class:`~ikbench.rendering.table_model.Column`)."""

    key: str
    header: str
    fmt: str = "s"
    labels: Callable[[str], str] | None = None


# the pose key of every table: shown with the display label the text, figures and the per-pose
# tables' titles use ("Industrial painting"), stored as the config's key (the CSV's)
POSE = Key("pose", "Pose", labels=pose_label)


@dataclass(frozen=True)
class Metric:
    """A compared quantity.

    diff: "sub" (ours - paper), "angle" (wrapped to (-180, 180] deg), "norm" (Euclidean norm of
    the vector difference, times `scale`), "same" ('yes'/'no': equal strings or orders), "auto"
    ("sub" for two numbers, "same" otherwise), a callable f(ours, paper), or None (no difference
    column). paper=False: no paper column (a quantity the paper does not give).
    """

    key: str
    header: str
    fmt: str = "n3"
    paper: bool = True
    diff: str | Callable | None = "sub"
    diff_fmt: str | None = None
    scale: float = 1.0


def wrap_deg(x):
    """Angle difference(s) in degrees wrapped to (-180, 180]."""
    wrapped = -((-(np.asarray(x, dtype=float) + 180.0)) % 360.0) + 180.0
    return wrapped if np.ndim(wrapped) else float(wrapped)


def _is_number(value) -> bool:
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)


def _difference(ours, paper, metric: Metric):
    kind = metric.diff
    if kind == "auto":
        kind = "sub" if _is_number(ours) and _is_number(paper) else "same"
    if callable(kind):
        return np.nan if _missing(ours) or _missing(paper) else kind(ours, paper)
    if kind == "same":
        if _missing(ours) or _missing(paper):
            return np.nan
        return "yes" if _normalise(ours) == _normalise(paper) else "no"
    if _missing(ours) or _missing(paper):
        return np.nan
    if kind == "norm":
        a = np.asarray(ours, dtype=float)
        b = np.asarray(paper, dtype=float)
        return float(np.linalg.norm(a - b)) * metric.scale
    delta = float(ours) - float(paper)
    if kind == "angle":
        delta = wrap_deg(delta)
    return delta * metric.scale


def _normalise(value):
    if isinstance(value, str):
        return value.strip().lower()
    if isinstance(value, list | tuple | np.ndarray):
        return tuple(_normalise(v) for v in value)
    return value


def _missing(value) -> bool:
    if value is None:
        return True
    if isinstance(value, list | tuple | np.ndarray):
        return len(value) == 0
    try:
        return bool(pd.isna(value))
    except (TypeError, ValueError):
        return False


def order_frame(frame: pd.DataFrame, orders: Mapping[str, Sequence]) -> pd.DataFrame:
    """Sort rows by the given orders of key values (unknown values after, by first appearance)."""
    if frame.empty:
        return frame.reset_index(drop=True)
    sort_keys = []
    for key, order in orders.items():
        if key not in frame.columns:
            continue
        position = {value: i for i, value in enumerate(order)}
        seen = list(dict.fromkeys(frame[key]))
        extra = {value: len(position) + i for i, value in enumerate(seen) if value not in position}
        sort_keys.append(frame[key].map(lambda v, p=position, e=extra: p.get(v, e.get(v))))
    if not sort_keys:
        return frame.reset_index(drop=True)
    ranks = pd.concat(sort_keys, axis=1, keys=range(len(sort_keys)))
    index = ranks.sort_values(list(ranks.columns), kind="stable").index
    return frame.loc[index].reset_index(drop=True)


def compare(
    ours: pd.DataFrame,
    paper: pd.DataFrame | None,
    keys: Sequence[Key],
    metrics: Sequence[Metric],
    orders: Mapping[str, Sequence] | None = None,
) -> tuple[pd.DataFrame, list[Column]]:
    """Join `ours` and `paper` on the keys; add paper and difference columns.

    ours has the key columns and every metric's key; paper has the key columns and the keys of
    the metrics with paper=True (under the same names). Returns (frame, display columns).
    """
    key_names = [k.key for k in keys]
    ours = ours[key_names + [m.key for m in metrics if m.key in ours.columns]].copy()
    for metric in metrics:
        if metric.key not in ours.columns:
            ours[metric.key] = np.nan
    paper_metrics = [m for m in metrics if m.paper]
    if paper is None:
        paper = pd.DataFrame(columns=key_names + [m.key for m in paper_metrics])
    paper = paper[key_names + [m.key for m in paper_metrics if m.key in paper.columns]]
    paper = paper.rename(columns={m.key: f"{m.key}_paper" for m in paper_metrics})
    frame = _outer_join(ours, paper, key_names)
    columns = [Column(k.key, k.header, KEY, k.fmt, labels=k.labels) for k in keys]
    for metric in metrics:
        columns.append(Column(metric.key, metric.header, OURS, metric.fmt))
        if not metric.paper:
            continue
        paper_key = f"{metric.key}_paper"
        if paper_key not in frame.columns:
            frame[paper_key] = np.nan
        columns.append(Column(paper_key, metric.header, PAPER, metric.fmt))
        if metric.diff:
            frame[f"{metric.key}_diff"] = [
                _difference(a, b, metric)
                for a, b in zip(frame[metric.key], frame[paper_key], strict=True)
            ]
            diff_fmt = metric.diff_fmt or ("s" if metric.diff == "same" else metric.fmt)
            if metric.diff == "auto":
                diff_fmt = metric.diff_fmt or metric.fmt
            columns.append(Column(f"{metric.key}_diff", metric.header, DIFF, diff_fmt))
    return order_frame(frame, orders or {}), columns


def _outer_join(ours: pd.DataFrame, paper: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """Outer join on keys that keeps object cells (lists) intact and ours' row order first."""
    ours = ours.astype({k: object for k in keys})
    paper = paper.astype({k: object for k in keys})
    merged = ours.merge(paper, on=keys, how="outer", sort=False, indicator=False)
    return merged.reset_index(drop=True)
