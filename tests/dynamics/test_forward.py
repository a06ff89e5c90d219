"""dynamics.forward: q̈ from τ against Pinocchio's ABA on the raw URDF, inverse dynamics
undone, and a singular mass matrix named by its joints."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.description.load import load_description
from robodyn.description.samples import samples_dir
from robodyn.dynamics import terms
from robodyn.dynamics.forward import cholesky, forward_dynamics, singular_joints, solve_forward
from robodyn.errors import ModelError
from robodyn.model import build_model


def test_forward_is_abas_and_undoes_inverse(rng):
    """Without friction q̈ is ABA's on a model straight from the URDF; with it, forward
    then inverse gives the torques back."""
    robot = build_model(load_description("scara"))
    model = pin.buildModelFromUrdf(str(samples_dir() / "scara.urdf"))
    data = model.createData()
    for _ in range(4):
        q, v, tau = (rng.uniform(-0.3, 0.3, model.nv) for _ in range(3))
        qdd = forward_dynamics(robot, q, v, tau, friction=False)
        np.testing.assert_allclose(qdd, pin.aba(model, data, q, v, tau), rtol=1e-9,
                                   atol=1e-9)
        with_friction = forward_dynamics(robot, q, v, tau)
        np.testing.assert_allclose(terms.required_torques(robot, q, v, with_friction), tau,
                                   rtol=1e-9, atol=1e-9)


def test_numbers_by_hand_solve_the_equation():
    M = np.array([[2.0, 0.5], [0.5, 1.0]])
    bias, gravity, tau = np.array([0.1, -0.2]), np.array([1.0, 0.5]), np.array([3.0, 1.0])
    qdd = solve_forward(M, bias, gravity, tau)
    np.testing.assert_allclose(M @ qdd, tau - bias - gravity, atol=1e-14)


def test_a_floating_base_without_mass_is_named_once():
    """A point mass at the base origin (no rotational inertia): the base's three rotation
    rows of M are zero; the message names "base" once, not once per row."""
    M = np.diag([3.0, 3.0, 3.0, 0.0, 0.0, 0.0, 0.0])
    names = ["base"] * 6 + ["hinge"]
    assert singular_joints(M, names) == ["base", "hinge"]
    with pytest.raises(ModelError, match="joints base, hinge move no mass"):
        cholesky(M, names, "point.urdf")


def test_a_singular_mass_matrix_names_the_joints_without_mass():
    M = np.diag([2.0, 0.0, 1.0])
    assert singular_joints(M, ["a", "b", "c"]) == ["b"]
    with pytest.raises(ModelError, match="joint b moves no mass or inertia"):
        cholesky(M, ["a", "b", "c"], "arm.urdf")
    coupled = np.array([[1.0, 1.0], [1.0, 1.0]])  # no zero diagonal: the null direction
    assert singular_joints(coupled, ["a", "b"]) == ["a", "b"]
    with pytest.raises(ModelError, match="not finite"):
        cholesky(np.array([[np.inf]]), ["a"], "arm.urdf")


@pytest.mark.parametrize(("matrix", "message"), [
    (np.array([4.0, 1.0]), "expected a square matrix, got 2"),
    (np.zeros((0, 0)), "expected a square matrix, got 0×0"),
    (np.zeros((2, 2, 2)), "expected a square matrix, got 2×2×2"),
    (np.array(3.0), "expected a square matrix, got one number"),
    (np.array([[np.nan, 1.0], [1.0, 2.0]]), "values must be finite"),
])
def test_hand_mass_matrix_of_a_wrong_shape_or_not_finite(matrix, message):
    """A 1-D, empty, 3-D or scalar M, or one holding NaN, is an InputError saying so
    (not an IndexError, NumPy's ValueError, or "not symmetric" for a NaN)."""
    from robodyn.errors import InputError

    zeros = np.zeros(2)
    with pytest.raises(InputError, match=f"^--mass-matrix: {message}"):
        solve_forward(matrix, zeros, zeros, zeros)
