"""The criterion that fits and compares the budget families: the likelihood of the paper's means
under our own sampling variance at the cut, with an estimated overdispersion.

For cell c cut at candidate j, r_c = ln(our mean) - ln(the paper's mean) and

    v_c = cv_c^2 (1 / n_ours + 1 / n_paper) + (h / our mean)^2 / 3,

cv_c = our std / our mean *at that cut* (from our runs: the paper's std never enters), the
sampling variance of the log-ratio of two means of n_ours and n_paper runs of one distribution
(delta method) plus the variance of the paper's printing (uniform rounding of half-width h).
Cells that share a budget disagree by more than that when the model is wrong, so the model
adds one variance tau^2 shared by all cells of a family (a random effect on the log scale) and

    -2 ln L = sum_c [ r_c^2 / (v_c + tau^2) + ln(2 pi (v_c + tau^2)) ]

is minimised over the budgets and tau^2 jointly (the ln term matters: v_c changes with the
cut). tau^2 is the maximum-likelihood value on :data:`TAU2_GRID` (0 and log-spaced values;
neighbours differ by 26 % in tau^2), found on the sample; the bootstrap replicates refit the
budgets with it held fixed. The families are compared by AICc = -2 ln L + 2K +
2K(K + 1) / (n - K - 1), K = budgets + 1 (tau^2), n = cells; a family with K >= n - 1 (one
budget per cell) has no AICc: the criterion does not rank it.

Shapes: residuals and variances of one cell are (B, J) (replicates x candidates) or (J,).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from ikbench.discrepancy.cell_stats import HALF_UNIT

__all__ = ["TAU2_GRID", "log_mean_variance", "neg2_terms", "fit_dispersion", "aicc", "chosen"]

TAU2_GRID = np.concatenate([[0.0], np.geomspace(1e-6, 10.0, 71)])


def log_mean_variance(cv2: np.ndarray, inverse_mean2: np.ndarray, n_ours: int,
                      n_paper: int) -> np.ndarray:  # fmt: skip
    """v (module docstring) from our squared coefficient of variation and 1 / mean^2 at the cut
    (same shapes)."""
    return cv2 * np.float32(1.0 / n_ours + 1.0 / n_paper) + inverse_mean2 * np.float32(
        HALF_UNIT**2 / 3.0
    )


def neg2_terms(residual: np.ndarray, variance: np.ndarray, tau2: float) -> np.ndarray:
    """A cell's terms of -2 ln L (module docstring), elementwise."""
    total = variance + np.float32(tau2)
    return residual * residual / total + np.log(np.float32(2.0 * math.pi) * total)


def fit_dispersion(groups: Sequence[Sequence[tuple[np.ndarray, np.ndarray]]]) -> float:
    """The maximum-likelihood tau^2 on TAU2_GRID: ``groups`` is, per group of cells sharing
    one budget, the (residual (J,), variance (J,)) of each cell at the sample; each group
    takes its best candidate at every tau^2."""
    total = np.zeros(len(TAU2_GRID))
    for cells in groups:
        loss = sum(neg2_terms(r[None, :], v[None, :], TAU2_GRID[:, None]) for r, v in cells)
        total += np.min(loss, axis=1)
    return float(TAU2_GRID[int(np.argmin(total))])


def aicc(neg2ll: float, parameters: int, n: int) -> float:
    """AICc of a fit with ``parameters`` free parameters on n observations; NaN when
    n - parameters - 1 < 1 (not defined)."""
    if n - parameters - 1 < 1:
        return math.nan
    return neg2ll + 2 * parameters + 2 * parameters * (parameters + 1) / (n - parameters - 1)


def chosen(scores: Mapping[str, float]) -> str | None:
    """The name of the lowest defined score (None if none is defined)."""
    defined = {k: v for k, v in scores.items() if not math.isnan(v)}
    return min(defined, key=defined.get) if defined else None
