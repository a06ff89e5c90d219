"""The excitation family and its optimisation (identification/excitation.py)."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.identification.excitation import (
    Bounds,
    Fourier,
    Regressor,
    condition_number,
    optimise,
    random_coefficients,
)

from support import DATA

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


@pytest.mark.parametrize("robot_name", ["two_link_arm", "ir6", "scara", "mimic_chain"])
def test_the_gradient_is_the_derivative_of_log_kappa(robot_name, rng):
    """`log_condition_gradient` carried through the basis (what SLSQP is given) equals
    central differences of log κ in the coefficients, the columns' norms moving with them,
    on fixed base columns (a revolute and prismatic arm; a mimic joint follows its
    driver), to 1e-6 of its largest entry."""
    from scipy.optimize._numdiff import approx_derivative

    path = str(DATA / "mimic_chain.urdf") if robot_name == "mimic_chain" else robot_name
    model = robodyn.load(path).model
    n = len(model.joints)
    bounds = Bounds(np.full(n, -0.8), np.full(n, 0.8), np.full(n, 1.5), np.full(n, np.inf))
    samples = np.arange(60) * FAMILY.duration / 60
    x = random_coefficients(FAMILY, bounds, rng, samples)
    regressor = Regressor(model)
    regressor.choose_columns(regressor.stacked(*FAMILY.states(x, samples)))
    P, V, A = FAMILY.basis(samples)

    def log_kappa(flat: np.ndarray) -> float:
        return float(np.log(regressor.condition(*FAMILY.states(flat.reshape(x.shape),
                                                                samples))))

    gq, gv, ga = regressor.log_condition_gradient(*FAMILY.states(x, samples))
    analytic = (gq.T @ P + gv.T @ V + ga.T @ A).ravel()
    numeric = approx_derivative(log_kappa, x.ravel(), method="3-point", rel_step=1e-5)
    assert np.abs(analytic - numeric).max() <= 1e-6 * np.abs(numeric).max()
    assert np.abs(numeric).max() > 0.01  # a gradient that could be wrong


def test_a_singular_regressor_has_no_slope():
    """Where κ is infinite (a joint that never moves: its columns are 0), the objective
    is flat and the gradient zero rather than NaN."""
    model = robodyn.load("two_link_arm").model
    samples = np.arange(40) * FAMILY.duration / 40
    x = np.zeros((2, FAMILY.size))
    x[0, 1:] = 0.3
    regressor = Regressor(model)
    regressor.columns = np.arange(regressor.stacked(*FAMILY.states(x, samples)).shape[1])
    slopes = regressor.log_condition_gradient(*FAMILY.states(x, samples))
    assert all(np.array_equal(s, np.zeros((40, 2))) for s in slopes)
