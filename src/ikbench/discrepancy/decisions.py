"""The decisions "Why the numbers differ" takes on a held-out table, in one place, so that the
calibration (:mod:`~ikbench.discrepancy.calibration`) runs exactly the decisions the
section prints.

On the families of :mod:`~ikbench.discrepancy.heldout` (one summary row each, from
:func:`~ikbench.discrepancy.heldout.family_row`):

* *kept*: a fitted family (k > 0) whose held-out std score is below both the protocol's and the
  per-cell mean-matched protocol's beyond sampling noise (both paired intervals below 0) and
  which explains at least as many cells as either;
* *lopo_better*: its means at a left-out pose are predicted better than by the protocol and by
  the per-solver mean-matched protocol (both paired intervals below 0);
* *chosen*: the lowest AICc (:mod:`~ikbench.discrepancy.likelihood`).

Per cell, "explained" (std inside, best consistent) is a column of the fitted cells already;
for run variants, "supported" is a column of :func:`~ikbench.discrepancy.paired.
paired_table`.
"""

from __future__ import annotations

import pandas as pd

from ikbench.discrepancy.likelihood import chosen

__all__ = ["family_decisions"]


def family_decisions(summary: pd.DataFrame) -> pd.DataFrame:
    """``summary`` (one row per family, with the protocol and matched_cell rows) with the
    columns kept, lopo_better and chosen added (module docstring)."""
    by = summary.set_index("family")
    floor = max(int(by.loc[name, "explained"]) for name in ("protocol", "matched_cell")
                if name in by.index)  # fmt: skip
    out = summary.copy()
    out["kept"] = ((out["k"] > 0) & (out["delta_std_high"] < 0)
                   & (out["delta_std_matched_high"] < 0)
                   & (out["explained"] >= floor))  # fmt: skip
    out["lopo_better"] = (
        (out["k"] > 0) & (out["delta_lopo_high"] < 0) & (out["delta_lopo_matched_high"] < 0)
    )
    best = chosen(dict(zip(out["family"], out["aicc"], strict=True)))
    out["chosen"] = out["family"] == best
    return out
