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

    # the compiled closed form (analytic_kernels, which the Analytic floor runs) wraps in numba:
    # its _wrap equals wrap_angles bit for bit (tests/test_analytic_kernels.py)
    from ikbench.kinematics.angles import wrap_revolute
    from ikbench.paper import trajectory
    from ikbench.solvers import hybrid
    from ikbench.solvers import levenberg_marquardt as lm

    assert analytic.wrap_angles is wrap_angles
    for module in (lm, trajectory, hybrid):  # their chains may have slides (never wrapped)
        assert module.wrap_revolute is wrap_revolute, module.__name__


def test_wrap_revolute_keeps_a_slides_value_and_wraps_the_rest():
    from ikbench.kinematics.angles import prismatic_mask, wrap_revolute

    q = np.array([4.0, 4.0, -7.0])  # rad, m, rad
    slides = np.array([False, True, False])
    np.testing.assert_array_equal(
        wrap_revolute(q, slides), [4.0 - 2 * np.pi, 4.0, -7.0 + 2 * np.pi]
    )
    np.testing.assert_array_equal(wrap_revolute(q, None), wrap_angles(q))

    class Chain:
        prismatic = (False, True, False)

    class Robot:
        chain = Chain()

    np.testing.assert_array_equal(prismatic_mask(Robot()), slides)
    Chain.prismatic = (False, False, False)
    assert prismatic_mask(Robot()) is None and prismatic_mask(None) is None
