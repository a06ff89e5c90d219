"""The fixed-base control laws and their helpers against closed forms: the pendulum
(τ = (I_yy + m l²) q̈ + m g l sin q + b q̇ + c sign(q̇)), the two-link arm's gravity and a
tip force's Jᵀ F by hand, and a mimic pair with a negative multiplier for the coupled
friction terms."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.description.load import load_description, parse_description
from robodyn.dynamics.simulation.controllers import (
    ComputedTorque,
    Gains,
    GravityCompensation,
    NoTorque,
    PDGravity,
    break_away,
    coulomb_direction,
    critical_damping,
    holding_torques,
    linearised,
    viscous_damping,
)
from robodyn.dynamics.simulation.references import Target
from robodyn.dynamics.wrench import Wrench
from robodyn.model import build_model

INERTIA = 0.001 + 1.0 * 0.5**2  # the pendulum's I_yy + m l² [kg·m²]
DAMPING, FRICTION = 0.05, 0.1  # its pivot's <dynamics>

MIMIC = """<robot name="pair"><link name="base"/>
<link name="a"><inertial><origin xyz="0.3 0 0"/><mass value="1"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="b"><inertial><origin xyz="0.2 0 0"/><mass value="0.5"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="drive" type="revolute"><parent link="base"/><child link="a"/>
<axis xyz="0 0 1"/><limit effort="5" velocity="2" lower="-1" upper="1"/>
<dynamics damping="0.2" friction="0.3"/></joint>
<joint name="follow" type="revolute"><parent link="a"/><child link="b"/>
<origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit effort="5" velocity="4" lower="-2" upper="2"/>
<dynamics damping="0.1" friction="0.4"/><mimic joint="drive" multiplier="-2"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def pendulum():  # type: ignore[no-untyped-def]
    return build_model(load_description("pendulum"))


@pytest.fixture(scope="module")
def arm():  # type: ignore[no-untyped-def]
    return build_model(load_description("two_link_arm"))


@pytest.fixture(scope="module")
def pair():  # type: ignore[no-untyped-def]
    """`follow` mimics `drive` with multiplier −2: one user joint."""
    return build_model(parse_description(MIMIC.encode(), "pair.urdf"))


def _g(robot) -> float:  # type: ignore[no-untyped-def]
    return float(np.linalg.norm(robot.model.gravity.linear))


def _arm_gravity(arm, q: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    """g(q) of point masses 1 kg at 1 m and 0.5 kg 0.8 m further, angles from horizontal."""
    g = _g(arm)
    outer = 0.5 * 0.8 * g * np.cos(q[0] + q[1])
    return np.array([(1.0 + 0.5) * 1.0 * g * np.cos(q[0]) + outer, outer])


def test_no_torque_is_zero_and_aims_at_nothing(pendulum):
    """"none": τ = 0 at any state, and no desired positions."""
    law = NoTorque(1)
    assert np.array_equal(law.torques(0.3, np.array([1.0]), np.array([2.0])), [0.0])
    assert law.desired(0.3) is None and law.name == "none"


def test_gravity_compensation_holds_the_arm_and_the_tip_force(arm):
    """τ = g(q) + Jᵀ F: the arm's gravity by hand, and a 2 N downward push on the world at
    the tip (the robot exerting it) adds (1.8, 0.8)·(−2) N·m at q = 0; it aims at the
    pose it holds."""
    q = np.array([0.4, -0.9])
    law = GravityCompensation(arm, np.array([0.1, 0.2]), None)
    np.testing.assert_allclose(law.torques(0.0, q, np.zeros(2)), _arm_gravity(arm, q),
                               rtol=1e-12)
    assert np.array_equal(law.desired(5.0), [0.1, 0.2])
    push = Wrench("tip", np.array([0.0, 0.0, -2.0]), np.zeros(3))
    np.testing.assert_allclose(holding_torques(arm, np.zeros(2), push),
                               _arm_gravity(arm, np.zeros(2)) + np.array([1.8, 0.8]) * -2.0,
                               rtol=1e-12)


def test_pd_gravity_adds_the_feedback_to_the_holding_torques(arm):
    """τ = Kp (q* − q) + Kd (0 − q̇) + g(q) about a fixed target."""
    gains = Gains(np.array([30.0, 20.0]), np.array([3.0, 1.0]))
    law = PDGravity(arm, Target(np.array([0.5, 0.5])), gains, None)
    q, qd = np.array([0.2, 0.7]), np.array([0.4, -1.0])
    expected = gains.kp * (0.5 - q) - gains.kd * qd + _arm_gravity(arm, q)
    np.testing.assert_allclose(law.torques(1.0, q, qd), expected, rtol=1e-12)
    assert np.array_equal(law.desired(1.0), [0.5, 0.5])


def test_computed_torque_is_the_inverse_dynamics_of_the_commanded_acceleration(pendulum):
    """τ = I (Kp e − Kd q̇) + m g l sin q + b q̇ + c sign(q̇) while the pendulum moves;
    without friction the b, c terms go."""
    gains = Gains(np.array([25.0]), np.array([10.0]))
    q, qd = np.array([0.3]), np.array([-0.5])
    command = 25.0 * (1.0 - 0.3) + 10.0 * (0.0 - -0.5)
    rigid = INERTIA * command + 1.0 * _g(pendulum) * 0.5 * np.sin(0.3)
    with_friction = ComputedTorque(pendulum, Target(np.array([1.0])), gains, None, True)
    np.testing.assert_allclose(with_friction.torques(0.0, q, qd),
                               [rigid + DAMPING * -0.5 - FRICTION], rtol=1e-12)
    without = ComputedTorque(pendulum, Target(np.array([1.0])), gains, None, False)
    np.testing.assert_allclose(without.torques(0.0, q, qd), [rigid], rtol=1e-12)


class _Moving:
    """A reference at one instant: (q, q̇, q̈) at any time."""

    def __init__(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> None:
        self.state = q, qd, qdd

    def at(self, t: float):  # type: ignore[no-untyped-def]
        return self.state


def test_computed_torque_breaks_a_joint_at_rest_away_towards_its_aim(pendulum):
    """At rest at q = 0 (no gravity torque there): a fixed target is at rest too, so
    only I·Kp·e is commanded; a reference passing through 0 at ±0.2 rad/s adds its
    Coulomb friction ±c, the way it moves."""
    gains = Gains(np.array([4.0]), np.array([0.0]))
    rest = np.zeros(1)
    for target in (1.0, -1.0):
        law = ComputedTorque(pendulum, Target(np.array([target])), gains, None, True)
        assert law.torques(0.0, rest, rest)[0] == pytest.approx(INERTIA * 4.0 * target,
                                                                rel=1e-12)
    for sign in (1.0, -1.0):
        moving = _Moving(np.zeros(1), np.array([sign * 0.2]), np.zeros(1))
        law = ComputedTorque(pendulum, moving, gains, None, True)
        assert law.torques(0.0, rest, rest)[0] == pytest.approx(sign * FRICTION, abs=1e-12)
    without = ComputedTorque(pendulum, moving, gains, None, False)
    assert without.torques(0.0, rest, rest)[0] == pytest.approx(0.0, abs=1e-12)


def test_coulomb_direction_is_the_motion_else_the_reference_else_its_acceleration():
    """Sliding joints keep sign(q̇); at rest, sign(q̇_ref), or sign(q̈_ref) where the
    reference is at rest too, or 0 when it is still."""
    qd = np.array([0.5, -0.5, 0.0, 0.0, 0.0, 0.0])
    qd_ref = np.array([-1.0, 1.0, -2.0, 0.0, 0.0, 3.0])
    qdd_ref = np.array([1.0, 1.0, 5.0, -4.0, 0.0, -1.0])
    np.testing.assert_array_equal(coulomb_direction(qd, qd_ref, qdd_ref),
                                  [1, -1, -1, -1, 0, 1])


def test_break_away_through_a_mimic_with_a_negative_multiplier(pair):
    """drive at rest, to move +: its 0.3 plus follow's 0.4 seen through G = −2 (it moves
    −, its friction opposes −, Gᵀ·(−0.4)·(−2) = +0.8); nothing while drive slides."""
    coulomb = pair.joint_friction()[1]
    assert break_away(pair, coulomb, np.zeros(1), np.ones(1))[0] == pytest.approx(1.1)
    assert break_away(pair, coulomb, np.array([0.5]), np.ones(1))[0] == 0.0
    assert break_away(pair, coulomb, np.zeros(1), -np.ones(1))[0] == pytest.approx(-1.1)


def test_viscous_damping_is_seen_through_the_coupling(pair, pendulum):
    """diag(Gᵀ B G): the pendulum's 0.05; the pair's 0.2 + (−2)²·0.1 = 0.6."""
    assert viscous_damping(pendulum) == pytest.approx([DAMPING])
    assert viscous_damping(pair) == pytest.approx([0.6])


def test_critical_damping_makes_the_linearised_loop_critically_damped(pendulum, arm):
    """pd-gravity: Kd = 2 √(Kp I) for the pendulum, and ζ = 1 with it (no friction), ζ
    = 1 + b / (2 √(Kp I)) with; ω_n = √(Kp / I). computed-torque: Kd = 2 √Kp, ω_n = √Kp."""
    kp = np.array([16.0])
    kd = critical_damping(pendulum, "pd-gravity", np.zeros(1), kp)
    assert kd[0] == pytest.approx(2 * np.sqrt(16.0 * INERTIA), rel=1e-12)
    omega, zeta = linearised(pendulum, "pd-gravity", np.zeros(1), Gains(kp, kd), False)
    assert omega[0] == pytest.approx(np.sqrt(16.0 / INERTIA), rel=1e-12)
    assert zeta[0] == pytest.approx(1.0, rel=1e-12)
    _, rubbing = linearised(pendulum, "pd-gravity", np.zeros(1), Gains(kp, kd), True)
    assert rubbing[0] == pytest.approx(1 + DAMPING / (2 * np.sqrt(16.0 * INERTIA)), rel=1e-12)
    kp2 = np.array([9.0, 49.0])
    kd2 = critical_damping(arm, "computed-torque", np.zeros(2), kp2)
    assert kd2 == pytest.approx([6.0, 14.0])
    omega2, zeta2 = linearised(arm, "computed-torque", np.zeros(2), Gains(kp2, kd2), True)
    assert omega2 == pytest.approx([3.0, 7.0]) and zeta2 == pytest.approx([1.0, 1.0])


def test_linearised_pd_gravity_uses_the_diagonal_of_the_arms_inertia(arm):
    """The arm at q = (0, 0): M_11 = 1·1² + 0.5·1.8² plus the spheres' 0.001 + 0.0005,
    M_22 = 0.5·0.8² + 0.0005 by hand; ω_n = √(Kp/M_ii), ζ = Kd / (2 √(Kp M_ii)); Kp = 0
    gives ω_n = 0 and an infinite ζ."""
    m = np.array([1.0 * 1.0**2 + 0.001 + 0.5 * 1.8**2 + 0.0005, 0.5 * 0.8**2 + 0.0005])
    kp, kd = np.array([4.0, 9.0]), np.array([1.0, 0.5])
    omega, zeta = linearised(arm, "pd-gravity", np.zeros(2), Gains(kp, kd), False)
    np.testing.assert_allclose(omega, np.sqrt(kp / m), rtol=1e-12)
    np.testing.assert_allclose(zeta, kd / (2 * np.sqrt(kp * m)), rtol=1e-12)
    omega, zeta = linearised(arm, "pd-gravity", np.zeros(2),
                             Gains(np.zeros(2), kd), False)
    assert np.array_equal(omega, [0.0, 0.0]) and np.isinf(zeta).all()
