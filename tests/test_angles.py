"""ikbench.kinematics.angles.wrap_angles: [-pi, pi), the same angle, floats stay floats, and the one
copy every module uses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikbench.kinematics.angles import wrap_angles

EDGES = [
    (0.0, 0.0),
    (math.pi, -math.pi),
    (-math.pi, -math.pi),
    (3.0 * math.pi, -math.pi),
    (-3.0 * math.pi, -math.pi),
    (2.0 * math.pi, 0.0),
    (0.5 * math.pi + 4.0 * math.pi, 0.5 * math.pi),
    (-0.25 * math.pi - 2.0 * math.pi, -0.25 * math.pi),
]


@pytest.mark.parametrize("q, expected", EDGES)
def test_known_angles(q, expected):
    assert wrap_angles(q) == pytest.approx(expected, abs=1e-12)
    assert isinstance(wrap_angles(q), float)
    assert wrap_angles(np.array([q]))[0] == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize(
    "q", [np.nextafter(math.pi, 0.0), -np.nextafter(math.pi, 4.0), -np.nextafter(3 * math.pi, 10.0)]
)
def test_rounding_never_gives_plus_pi(q):
    """Next to +-pi, (q + pi) mod 2 pi can round to exactly 2 pi (for -pi - 1 ulp it does); the
    result is still in [-pi, pi) and the same angle to 1 ulp."""
    for w in (wrap_angles(float(q)), wrap_angles(np.array([q]))[0]):
        assert -math.pi <= w < math.pi
        assert abs(math.remainder(w - q, 2.0 * math.pi)) < 1e-15


def test_arrays_keep_shape_and_angle():
    q = np.random.default_rng(0).uniform(-50.0, 50.0, (4, 5, 6))
    w = wrap_angles(q)
    assert w.shape == q.shape and w.dtype == np.float64
    assert np.all(w >= -np.pi) and np.all(w < np.pi)
    turns = (q - w) / (2.0 * np.pi)
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)
    np.testing.assert_array_equal(wrap_angles(w), w)  # idempotent
    np.testing.assert_array_equal(wrap_angles(q.tolist()), w)  # lists too


def test_every_module_uses_the_one_helper():
    from ikbench.kinematics import analytic
    from ikbench.paper import trajectory
    from ikbench.solvers import hybrid
    from ikbench.solvers import levenberg_marquardt as lm

    # the compiled closed form (analytic_kernels, which the Analytic floor runs) wraps in numba:
    # its _wrap equals wrap_angles bit for bit (tests/test_analytic_kernels.py)
    for module in (analytic, lm, trajectory, hybrid):
        assert module.wrap_angles is wrap_angles, module.__name__
