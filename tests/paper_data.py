"""The paper's numbers the tests check against, transcribed once (signs restored; the project's
copy of the full transcription is src/ikbench/data/paper.yaml)."""

from __future__ import annotations

import numpy as np

# Table 2: the UR3 standard DH table (m, rad).
UR3_DH = {
    "a": [0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0],
    "alpha": [np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0],
    "d": [0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819],
}
# Table 4: target position (m) and rotation (row by row).
TABLE4 = {
    "home": ([0.2954, -0.1104, 0.3131], [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]),
    "industrial_painting": ([0.2954, -0.1104, 0.4789], [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]),
    "near_singular": ([0.2954, -0.1104, 0.6380], [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]),
}
# Table 7 / Section 6: the LM baseline's joint vectors (deg), iterations and residuals.
TABLE7_Q_DEG = {
    "home": [0.3788, -89.0745, -91.0512, -89.8745, 89.9998, 0.3788],
    "industrial_painting": [0.5246, -89.8211, -90.7025, 0.5236, 89.4754, 0.0000],
    "near_singular": [0.5245, -111.4839, -13.8220, -54.6941, 89.4755, 0.0000],
}
TABLE7_ITERATIONS = {"home": 8, "industrial_painting": 6, "near_singular": 7}
TABLE7_RESIDUAL = {"home": 2.73e-13, "industrial_painting": 9.02e-13, "near_singular": 1.90e-11}
