"""How usable a solution is on a redundant arm, where a pose has infinitely many solutions.

Two distances of a joint vector q (n,) (rad; m for prismatic joints), the run tables' columns
``start_distance`` and ``centre_distance``: the Euclidean norm of q - q_start (how far the arm
moves from the configuration it starts at), and the largest |q_i - c_i| / h_i over the joints,
c the joint-limit centre and h the half range (0 at the centre, 1 on a limit: how close the
solution comes to a joint limit).
"""

from __future__ import annotations

import numpy as np

__all__ = ["solution_distances"]


def solution_distances(q, q_start, lower, upper) -> tuple[float, float]:
    """(start_distance, centre_distance) of q (n,) (module docstring); every input (n,)."""
    q, lower, upper = (np.asarray(x, dtype=np.float64) for x in (q, lower, upper))
    centre, half = 0.5 * (lower + upper), 0.5 * (upper - lower)
    start = float(np.linalg.norm(q - np.asarray(q_start, dtype=np.float64).reshape(q.shape)))
    return start, float(np.max(np.abs(q - centre) / half))
