"""The excitation family and its optimisation (identification/excitation.py)."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.identification.excitation import Bounds, Fourier, condition_number, optimise

FAMILY = Fourier(harmonics=4, base_frequency=0.2, duration=5.0)


def _bounds(robot, share: float = 0.1) -> Bounds:
    """The robot's URDF limits with `share` kept free."""
    joints = robot.model.joints
    lower = np.array([j.lower for j in joints])
    upper = np.array([j.upper for j in joints])
    middle, half = (lower + upper) / 2, (upper - lower) / 2
    return Bounds(middle - (1 - share) * half, middle + (1 - share) * half,
                  (1 - share) * np.array([j.velocity for j in joints]),
                  np.full(len(joints), np.inf))


def test_every_member_starts_and_ends_at_rest(rng):
    """q̇ and q̈ vanish at t = 0 and t = T for any coefficients (to 1e-9)."""
    x = rng.standard_normal((3, FAMILY.size))
    q, qd, qdd = FAMILY.states(x, np.array([0.0, FAMILY.duration]))
    assert np.abs(qd).max() < 1e-9 and np.abs(qdd).max() < 1e-9
    assert np.allclose(q[0], q[1], atol=1e-9)


def test_the_basis_is_the_derivative_of_the_series(rng):
    """V and A are the time derivatives of P (central differences of the closed form)."""
    t, h = np.linspace(0.3, 4.7, 9), 1e-5
    x = rng.standard_normal((1, FAMILY.size))
    q = lambda s: FAMILY.states(x, s)[0]  # noqa: E731
    _, qd, qdd = FAMILY.states(x, t)
    assert np.allclose((q(t + h) - q(t - h)) / (2 * h), qd, atol=1e-6)
    assert np.allclose((q(t + h) - 2 * q(t) + q(t - h)) / h**2, qdd, atol=1e-3)


def test_condition_number_is_scale_free(rng):
    """Scaling a column changes nothing; a repeated column is singular."""
    W = rng.standard_normal((40, 4))
    assert condition_number(W * [1, 1e3, 1e-3, 7]) == pytest.approx(condition_number(W))
    assert condition_number(np.column_stack([W, W[:, 0]])) > 1e12


@pytest.fixture(scope="module")
def arm_excitation():
    """The two-link arm's optimised trajectory (seed 3) and its bounds."""
    robot = robodyn.load("two_link_arm")
    bounds = _bounds(robot)
    samples = np.arange(80) * FAMILY.duration / 80
    return robot, bounds, optimise(robot.model, FAMILY, bounds, samples, seed=3)


def test_optimised_beats_the_random_median(arm_excitation):
    """The optimised κ is below the median (and the best) of the seeded random sets."""
    _, _, found = arm_excitation
    assert found.condition <= min(found.random_conditions)
    assert found.condition < np.median(found.random_conditions)


def test_the_optimum_keeps_its_limits_on_its_samples(arm_excitation):
    """On the optimisation samples every limit with its margin holds."""
    _, bounds, found = arm_excitation
    used = bounds.used(*FAMILY.states(found.coefficients, found.samples))
    assert np.nanmax(used) <= 1 + 1e-6


def test_the_same_seed_gives_the_same_trajectory(arm_excitation):
    """Deterministic for a seed: the coefficients are equal bit for bit."""
    robot, bounds, found = arm_excitation
    again = optimise(robot.model, FAMILY, bounds, found.samples, seed=3)
    assert np.array_equal(again.coefficients, found.coefficients)
