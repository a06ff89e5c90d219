"""dynamics.terms: the equation of motion term by term, against Pinocchio's own calls on
a model built straight from the URDF (no robodyn mapping), and its identities."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.description.load import load_description
from robodyn.description.samples import samples_dir
from robodyn.dynamics import terms as T
from robodyn.model import build_model


@pytest.fixture(scope="module")
def scara():
    """The bundled SCARA: revolute and prismatic joints, damping and Coulomb friction,
    no continuous joint (Pinocchio's q is the user's)."""
    return build_model(load_description("scara"))


def test_each_term_is_pinocchios_and_they_add_up(scara, rng):
    model = pin.buildModelFromUrdf(str(samples_dir() / "scara.urdf"))
    data = model.createData()
    assert model.nq == model.nv == len(scara.joints)
    for _ in range(4):
        q, v, a = (rng.uniform(-0.2, 0.2, model.nv) for _ in range(3))
        terms = T.inverse_dynamics(scara, q, v, a)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(terms.mass_matrix, M, atol=1e-12)
        np.testing.assert_allclose(terms.mass_matrix, terms.mass_matrix.T, atol=0)
        np.testing.assert_allclose(terms.gravity, pin.computeGeneralizedGravity(
            model, data, q), atol=1e-12)
        np.testing.assert_allclose(terms.coriolis + terms.gravity, pin.nonLinearEffects(
            model, data, q, v), atol=1e-12)
        friction = model.damping * v + model.friction * np.sign(v)
        np.testing.assert_allclose(terms.friction, friction, atol=1e-15)
        np.testing.assert_allclose(terms.tau, pin.rnea(model, data, q, v, a) + friction,
                                   atol=1e-12)
        total = terms.inertial + terms.coriolis + terms.gravity + terms.external + \
            terms.friction
        np.testing.assert_allclose(total, terms.tau, atol=1e-12)
        np.testing.assert_allclose(T.required_torques(scara, q, v, a), terms.tau,
                                   atol=1e-12)
        np.testing.assert_allclose(T.mass_matrix(scara, q), M, atol=1e-12)
        np.testing.assert_allclose(T.gravity_torques(scara, q), terms.gravity, atol=1e-12)


def test_a_joint_at_rest_feels_no_coulomb_friction(scara):
    """sign(0) = 0: only the moving joint's friction, damping times speed plus Coulomb."""
    v = np.zeros(len(scara.joints))
    v[0] = 0.5
    damping, coulomb = scara.joint_friction()
    expected = np.zeros_like(v)
    expected[0] = damping[0] * 0.5 + coulomb[0]
    np.testing.assert_allclose(T.friction_torques(scara, v), expected, atol=1e-15)
    assert not T.joint_offsets(scara).any()


def test_symmetric_mirrors_the_upper_triangle():
    upper = np.array([[1.0, 2.0, 3.0], [9.0, 4.0, 5.0], [9.0, 9.0, 6.0]])
    np.testing.assert_array_equal(T.symmetric(upper), [[1, 2, 3], [2, 4, 5], [3, 5, 6]])
