"""Dynamics against closed forms: the pendulum and the two-link arm from the Lagrangian."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.description.load import load_description
from robodyn.dynamics import (
    Wrench,
    forward_dynamics,
    frame_jacobian,
    friction_torques,
    gravity_torques,
    inverse_dynamics,
    inverse_dynamics_batch,
    mass_matrix,
    solve_forward,
    wrench_torques,
)
from robodyn.errors import InputError
from robodyn.model import Payload, build_model

G = 9.81
# two_link_arm.urdf: tip masses and their small-sphere inertias about the joint axis.
M1, M2, L1, L2, I1, I2 = 1.0, 0.5, 1.0, 0.8, 0.001, 0.0005
# pendulum.urdf
MB, LB, IB, DAMPING, COULOMB = 1.0, 0.5, 0.001, 0.05, 0.1


def two_link_terms(q, v):
    """M, C (Christoffel), g of the two-link arm, angles from the horizontal."""
    c1, c2, s2 = np.cos(q[0]), np.cos(q[1]), np.sin(q[1])
    c12 = np.cos(q[0] + q[1])
    M = np.array([
        [I1 + I2 + M1 * L1**2 + M2 * (L1**2 + L2**2 + 2 * L1 * L2 * c2),
         I2 + M2 * (L2**2 + L1 * L2 * c2)],
        [I2 + M2 * (L2**2 + L1 * L2 * c2), I2 + M2 * L2**2],
    ])
    h = M2 * L1 * L2 * s2
    C = np.array([[-h * v[1], -h * (v[0] + v[1])], [h * v[0], 0.0]])
    g = np.array([(M1 + M2) * G * L1 * c1 + M2 * G * L2 * c12, M2 * G * L2 * c12])
    return M, C, g


@pytest.fixture(scope="module")
def arm():
    return build_model(load_description("two_link_arm"))


@pytest.fixture(scope="module")
def pendulum():
    return build_model(load_description("pendulum"))


def test_pendulum_inverse_matches_closed_form(pendulum, rng):
    """τ = (I + m l²) q̈ + m g l sin q + b q̇ + f sign q̇ for the pendulum, friction on."""
    for _ in range(20):
        q, v, a = rng.uniform(-3, 3, 3)
        expected = ((IB + MB * LB**2) * a + MB * G * LB * np.sin(q)
                    + DAMPING * v + COULOMB * np.sign(v))
        tau = inverse_dynamics(pendulum, [q], [v], [a]).tau
        assert tau[0] == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_pendulum_forward_inverts_closed_form(pendulum, rng):
    """ABA with friction recovers q̈ from the closed-form τ."""
    q, v, a = rng.uniform(-3, 3, 3)
    tau = ((IB + MB * LB**2) * a + MB * G * LB * np.sin(q) + DAMPING * v
           + COULOMB * np.sign(v))
    assert forward_dynamics(pendulum, [q], [v], [tau])[0] == pytest.approx(a, rel=1e-12)


def test_two_link_mass_coriolis_gravity_match_lagrangian(arm, rng):
    """M, C q̇, C and g of Pinocchio equal the Lagrangian derivation to 1e-12."""
    for _ in range(20):
        q, v, a = rng.uniform(-2, 2, (3, 2))
        M, C, g = two_link_terms(q, v)
        terms = inverse_dynamics(arm, q, v, a)
        np.testing.assert_allclose(terms.mass_matrix, M, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(terms.coriolis, C @ v, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(terms.coriolis_matrix, C, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(terms.gravity, g, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(terms.tau, M @ a + C @ v + g, rtol=1e-10, atol=1e-12)


def test_two_link_mass_matrix_derivative_minus_twice_coriolis_is_skew(arm, rng):
    """Ṁ − 2C is skew-symmetric, with Ṁ by central differences along q̇."""
    q, v = rng.uniform(-2, 2, (2, 2))
    step = 1e-6
    dM = (mass_matrix(arm, q + step * v) - mass_matrix(arm, q - step * v)) / (2 * step)
    C = inverse_dynamics(arm, q, v, np.zeros(2)).coriolis_matrix
    N = dM - 2 * C
    np.testing.assert_allclose(N, -N.T, atol=1e-8)


def test_terms_sum_to_rnea_with_every_load(rng):
    """M q̈ + C q̇ + g + Jᵀ F + τ_f equals the total from rnea on the 6-axis arm."""
    robot = build_model(load_description("ir6"), payload=Payload(3.0, "tool0", (0, 0, 0.05)))
    wrench = Wrench("tool0", rng.normal(size=3), rng.normal(size=3), "local")
    q, v, a = rng.uniform(-2, 2, (3, 6))
    terms = inverse_dynamics(robot, q, v, a, wrench=wrench)
    total = terms.inertial + terms.coriolis + terms.gravity + terms.external + terms.friction
    np.testing.assert_allclose(terms.tau, total, rtol=1e-11, atol=1e-11)
    assert np.abs(terms.external).max() > 0.1 and np.abs(terms.friction).max() > 0.1


def test_forward_agrees_with_cholesky_solve(rng):
    """ABA's q̈ equals a Cholesky solve of M q̈ = τ − C q̇ − g on the 6-axis arm."""
    robot = build_model(load_description("ir6"))
    for _ in range(10):
        q, v, tau = rng.uniform(-2, 2, (3, 6))
        terms = inverse_dynamics(robot, q, v, np.zeros(6))
        expected = solve_forward(terms.mass_matrix, terms.coriolis, terms.gravity, tau)
        actual = forward_dynamics(robot, q, v, tau, friction=False)
        np.testing.assert_allclose(actual, expected, rtol=1e-9, atol=1e-9)


def test_textbook_example():
    """M = [[4,1],[1,2]], c = [0.5,−0.2], g = [12,3], τ = [30,10] give q̈ = [27.8/7, 11.3/7]."""
    qdd = solve_forward(np.array([[4.0, 1.0], [1.0, 2.0]]), np.array([0.5, -0.2]),
                        np.array([12.0, 3.0]), np.array([30.0, 10.0]))
    np.testing.assert_allclose(qdd, [27.8 / 7, 11.3 / 7], rtol=1e-14)


def test_textbook_external_torque_is_subtracted():
    """An external joint torque enters as the Jᵀ F_ext term: M q̈ = τ − c − g − τ_ext."""
    qdd = solve_forward(np.eye(2), np.zeros(2), np.zeros(2), np.array([3.0, 2.0]),
                        np.array([1.0, -1.0]))
    np.testing.assert_allclose(qdd, [2.0, 3.0])


@pytest.mark.parametrize("matrix, message", [
    ([[1.0, 2.0], [0.0, 1.0]], "not symmetric"),
    ([[1.0, 2.0], [2.0, 1.0]], "not positive definite"),
])
def test_textbook_rejects_invalid_mass_matrix(matrix, message):
    """An asymmetric or indefinite M is an input error, not a wrong answer."""
    with pytest.raises(InputError, match=message):
        solve_forward(np.array(matrix), np.zeros(2), np.zeros(2), np.ones(2))


def test_prismatic_quill_holds_its_weight():
    """The SCARA quill (axis −z) holds −(m_quill + m_flange) g; revolute z joints hold 0."""
    robot = build_model(load_description("scara"))
    g = gravity_torques(robot, np.array([0.3, -0.5, 0.1, 1.0]))
    np.testing.assert_allclose(g, [0.0, 0.0, -(0.6 + 0.2) * G, 0.0], atol=1e-12)


def test_payload_adds_point_mass_closed_form(rng):
    """A 0.5 kg payload at the bob adds 0.5 l² to the inertia and 0.5 g l sin q to g."""
    robot = build_model(load_description("pendulum"),
                        payload=Payload(0.5, "bob", (0.0, 0.0, -LB)))
    q, v, a = rng.uniform(-3, 3, 3)
    expected = (IB + (MB + 0.5) * LB**2) * a + (MB + 0.5) * G * LB * np.sin(q)
    tau = inverse_dynamics(robot, [q], [v], [a], friction=False).tau
    assert tau[0] == pytest.approx(expected, rel=1e-12)


def test_payload_inertia_about_its_com_adds_directly(rng):
    """A payload's own inertia about y adds to the pendulum's inertia, nothing to g."""
    inertia = ((0.0, 0.0, 0.0), (0.0, 0.02, 0.0), (0.0, 0.0, 0.0))
    robot = build_model(load_description("pendulum"),
                        payload=Payload(1e-9, "bob", (0.0, 0.0, 0.0), inertia))
    q, a = rng.uniform(-3, 3, 2)
    expected = (IB + MB * LB**2 + 0.02) * a + MB * G * LB * np.sin(q)
    tau = inverse_dynamics(robot, [q], [0.0], [a], friction=False).tau
    assert tau[0] == pytest.approx(expected, rel=1e-8)


def test_armature_adds_reflected_rotor_inertia(rng):
    """armature = J_rotor G² adds armature·q̈ to τ and to M's diagonal."""
    robot = build_model(load_description("pendulum"), armature={"pivot": 1e-4 * 10**2})
    q, a = rng.uniform(-3, 3, 2)
    expected = (IB + MB * LB**2 + 0.01) * a + MB * G * LB * np.sin(q)
    tau = inverse_dynamics(robot, [q], [0.0], [a], friction=False).tau
    assert tau[0] == pytest.approx(expected, rel=1e-12)
    assert forward_dynamics(robot, [q], [0.0], tau, friction=False)[0] == pytest.approx(a)


def test_custom_gravity_vector(rng):
    """Gravity along +x on the pendulum: V = m g l sin q ... so g(q) = −m g l cos q."""
    robot = build_model(load_description("pendulum"), gravity=(G, 0.0, 0.0))
    q = rng.uniform(-3, 3)
    # bob at (−l sin q, 0, −l cos q); V = −m g·p = m G l sin q; dV/dq = m G l cos q
    assert gravity_torques(robot, np.array([q]))[0] == pytest.approx(MB * G * LB * np.cos(q))


def test_friction_is_viscous_plus_coulomb():
    """τ_f = damping·q̇ + friction·sign(q̇), zero at rest."""
    robot = build_model(load_description("pendulum"))
    np.testing.assert_allclose(friction_torques(robot, np.array([2.0])), [0.05 * 2 + 0.1])
    np.testing.assert_allclose(friction_torques(robot, np.array([-2.0])), [-0.05 * 2 - 0.1])
    np.testing.assert_allclose(friction_torques(robot, np.array([0.0])), [0.0])


def test_wrench_at_tip_matches_planar_jacobian(arm, rng):
    """Jᵀ F at the tip (world-aligned) equals the hand-derived planar Jacobian's."""
    q = rng.uniform(-2, 2, 2)
    force, moment = rng.normal(size=3), rng.normal(size=3)
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s12, c12 = np.sin(q.sum()), np.cos(q.sum())
    jp = np.array([[-L1 * s1 - L2 * s12, -L2 * s12], [0.0, 0.0], [L1 * c1 + L2 * c12, L2 * c12]])
    jr = np.array([[0.0, 0.0], [-1.0, -1.0], [0.0, 0.0]])  # both axes are −y
    expected = jp.T @ force + jr.T @ moment
    tau = wrench_torques(arm, q, Wrench("tip", force, moment, "local-world-aligned"))
    np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-12)


def test_wrench_references_agree_when_transformed(rng):
    """A local wrench rotated to world axes gives the same torques as the aligned one."""
    import pinocchio as pin

    robot = build_model(load_description("ir6"))
    q = rng.uniform(-2, 2, 6)
    force, moment = rng.normal(size=3), rng.normal(size=3)
    local = wrench_torques(robot, q, Wrench("tool0", force, moment, "local"))
    frame = robot.frame_id("tool0")
    pin.framesForwardKinematics(robot.model, robot.data, robot.configuration(q))
    rotation = robot.data.oMf[frame].rotation
    aligned = wrench_torques(robot, q, Wrench("tool0", rotation @ force, rotation @ moment,
                                              "local-world-aligned"))
    np.testing.assert_allclose(local, aligned, rtol=1e-10, atol=1e-10)
    position = robot.data.oMf[frame].translation
    world = wrench_torques(robot, q, Wrench("tool0", rotation @ force,
                                            rotation @ moment + np.cross(position,
                                                                         rotation @ force),
                                            "world"))
    np.testing.assert_allclose(world, aligned, rtol=1e-10, atol=1e-10)
    assert np.abs(local - wrench_torques(robot, q, Wrench("tool0", force, moment,
                                                          "local-world-aligned"))).max() > 1e-3


def test_jacobian_of_unknown_frame_lists_frames(arm):
    """An unknown frame is an input error that names the frames: links, then joints."""
    with pytest.raises(InputError, match=r"no frame named 'hand'.*the names are base, link1, "
                                         r"link2, tip, shoulder, elbow, tip_joint"):
        frame_jacobian(arm, np.zeros(2), "hand", "local")


def test_batch_equals_single_state_calls(rng):
    """rneaInParallel over a batch equals one inverse_dynamics call per state (friction on)."""
    robot = build_model(load_description("ir6"))
    q, v, a = rng.uniform(-2, 2, (3, 50, 6))
    batch = inverse_dynamics_batch(robot, q, v, a, threads=2)
    for i in range(0, 50, 7):
        np.testing.assert_allclose(batch[i], inverse_dynamics(robot, q[i], v[i], a[i]).tau,
                                   rtol=1e-13, atol=1e-12)


@pytest.mark.parametrize("name, count", [("pendulum", 201), ("pendulum", 1), ("ir6", 1)])
def test_batch_of_one_joint_or_one_row(name, count, rng):
    """Batches with nv = 1 or N = 1 keep their shape (Pinocchio squeezes them)."""
    robot = build_model(load_description(name))
    n = len(robot.joints)
    q, v, a = rng.uniform(-2, 2, (3, count, n))
    batch = inverse_dynamics_batch(robot, q, v, a)
    assert batch.shape == (count, n)
    np.testing.assert_allclose(batch[-1], inverse_dynamics(robot, q[-1], v[-1], a[-1]).tau,
                               rtol=1e-13, atol=1e-12)
