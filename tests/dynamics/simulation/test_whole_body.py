"""The floating robot's control laws (`dynamics.simulation.whole_body`) on the bundled
quadruped, judged by what they are for and checked with the floating plant's forward
dynamics (another path: ABA or constrained dynamics): the gravity law keeps a falling
robot's joints still and lets a standing one stand, pd-gravity adds its feedback, and
computed torque makes the joints accelerate as commanded with a foot kept still."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.description.load import load_description
from robodyn.dynamics.contacts import Contact, jacobian
from robodyn.dynamics.simulation.controllers import Gains
from robodyn.dynamics.simulation.floating_plant import FloatingPlant
from robodyn.dynamics.simulation.references import Target
from robodyn.dynamics.simulation.whole_body import (
    WholeBodyComputedTorque,
    WholeBodyGravity,
    WholeBodyPD,
    _base_columns,
    require_contacts,
)
from robodyn.dynamics.wrench import Wrench
from robodyn.errors import InputError
from robodyn.model import build_model, symmetric

FEET = [Contact(f"{leg}_foot") for leg in ("FL", "FR", "HL", "HR")]
STANCE = np.array([0.3, -0.6] * 4)
UPRIGHT = np.r_[0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0]


@pytest.fixture(scope="module")
def quadruped():  # type: ignore[no-untyped-def]
    return build_model(load_description("quadruped"), base="floating")


def _tumbling(rng) -> np.ndarray:  # type: ignore[no-untyped-def]
    """A state's positions: a random base pose, then random joint angles."""
    turn = rng.normal(size=4)
    return np.r_[rng.normal(size=3), turn / np.linalg.norm(turn), rng.uniform(-1.5, 1.5, 8)]


def test_computed_torque_without_contacts_is_refused(quadruped):
    """computed-torque of a floating base with no contacts: an InputError saying it is
    underactuated, with the hint; other laws, or contacts, pass."""
    with pytest.raises(InputError) as caught:
        require_contacts("computed-torque", [])
    assert "a floating base without contacts is underactuated" in caught.value.message
    assert caught.value.hint == ("give --contact FRAME… (the feet it stands on), or use "
                                 "pd-gravity")
    require_contacts("pd-gravity", [])
    require_contacts("computed-torque", FEET[:1])
    gains = Gains(np.ones(8), np.ones(8))
    with pytest.raises(InputError, match="--controller computed-torque"):
        WholeBodyComputedTorque(FloatingPlant(quadruped), Target(STANCE), gains, None, False)


def test_base_columns_pick_the_symmetric_matrixs_first_six_columns():
    """Taken from an upper-triangle-only matrix, the indices give sym(M)[:, :6]."""
    upper = np.triu(np.random.default_rng(1).normal(size=(9, 9)))
    np.testing.assert_array_equal(upper.take(_base_columns(9)), symmetric(upper)[:, :6])


@pytest.mark.parametrize("direct", [True, False])
def test_a_falling_robot_needs_no_torque_to_keep_its_joints_still(quadruped, rng, direct):
    """No contacts, uniform gravity, any pose: the holding torques are 0 (a falling body
    has no internal forces), by the direct plant's arithmetic and by the general one."""
    plant = FloatingPlant(quadruped, friction=False)
    plant.direct = direct
    law = WholeBodyGravity(plant, STANCE, None)
    assert (law._columns is not None) == direct
    for _ in range(3):
        q = _tumbling(rng)
        assert np.abs(law.torques(0.0, q, np.zeros(14))).max() < 1e-10
    assert np.array_equal(law.desired(1.0), STANCE)


def test_a_pushed_falling_robot_keeps_its_joints_still(quadruped, rng):
    """With a 20 N push exerted at a foot, the holding torques are no longer 0, and under
    them the plant's joints do not accelerate from rest (the base does)."""
    push = Wrench("FL_foot", np.array([5.0, -20.0, 3.0]), np.zeros(3))
    plant = FloatingPlant(quadruped, friction=False, wrench=push)
    law = WholeBodyGravity(plant, STANCE, push)
    q = _tumbling(rng)
    tau = law.torques(0.0, q, np.zeros(14))
    assert np.abs(tau).max() > 0.1
    accelerations = plant.accelerations(q, np.zeros(14), tau)
    assert np.abs(accelerations[6:]).max() < 1e-9
    assert np.abs(accelerations[:3]).max() > 1.0


def test_a_robot_standing_on_its_feet_stands_still(quadruped):
    """On four point contacts at rest: the holding torques are g's joint rows less Jᵀ f of
    the minimum-norm forces (numpy's pseudo-inverse), and the plant under them does not
    move at all."""
    plant = FloatingPlant(quadruped, friction=False, contacts=FEET)
    law = WholeBodyGravity(plant, STANCE, None)
    q = np.r_[UPRIGHT, STANCE]
    tau = law.torques(0.0, q, np.zeros(14))
    config = quadruped.configuration(STANCE, UPRIGHT)
    g = np.array(pin.computeGeneralizedGravity(quadruped.model, quadruped.model.createData(),
                                               config))
    J = jacobian(quadruped, config, FEET)
    forces = np.linalg.pinv(J[:, :6].T) @ g[:6]
    np.testing.assert_allclose(tau, quadruped.reduce(g - J.T @ forces), atol=1e-9)
    assert np.abs(plant.accelerations(q, np.zeros(14), tau)).max() < 1e-8


def test_pd_gravity_adds_its_feedback_to_the_holding_torques(quadruped, rng):
    """Kp (q* − q) + Kd (0 − q̇) on the joints' entries of the state (after the 7 pose
    and 6 twist entries), plus the gravity law's torques."""
    plant = FloatingPlant(quadruped, friction=False, contacts=FEET)
    gains = Gains(np.linspace(10, 80, 8), np.linspace(1, 8, 8))
    target = Target(STANCE + 0.1)
    law = WholeBodyPD(plant, target, gains, None)
    q = np.r_[UPRIGHT, STANCE + rng.normal(0, 0.05, 8)]
    qd = np.r_[rng.normal(size=6), rng.normal(size=8)]
    expected = (gains.kp * (STANCE + 0.1 - q[7:]) - gains.kd * qd[6:]
                + WholeBodyGravity(plant, STANCE, None).torques(0.0, q, qd))
    np.testing.assert_allclose(law.torques(0.0, q, qd), expected, rtol=1e-12, atol=1e-12)
    assert np.array_equal(law.desired(2.0), STANCE + 0.1)


def test_computed_torque_at_its_target_at_rest_is_the_holding_torque(quadruped):
    """Standing at rest exactly at its target: no feedback and no motion commanded, so
    the torques are the gravity law's."""
    plant = FloatingPlant(quadruped, friction=False, contacts=FEET)
    gains = Gains(np.full(8, 100.0), np.full(8, 20.0))
    law = WholeBodyComputedTorque(plant, Target(STANCE), gains, None, False)
    q = np.r_[UPRIGHT, STANCE]
    np.testing.assert_allclose(law.torques(0.0, q, np.zeros(14)),
                               WholeBodyGravity(plant, STANCE, None).torques(0.0, q,
                                                                             np.zeros(14)),
                               atol=1e-9)


@pytest.mark.parametrize("friction", [False, True])
def test_computed_torque_makes_the_joints_accelerate_as_commanded(quadruped, friction):
    """One foot held as a 6d contact, the robot moving: under the law's torques the
    plant's joints accelerate at q̈* = Kd (0 − q̇) + Kp (q* − q), and the foot frame does
    not accelerate (Pinocchio's frame acceleration of the plant's motion is 0); with the
    URDF's friction (damping 0.01, friction 0.02) acting, the law cancels it."""
    robot = quadruped
    foot = [Contact("FL_foot", "6d")]
    plant = FloatingPlant(robot, friction=friction, contacts=foot)
    gains = Gains(np.linspace(20, 60, 8), np.linspace(2, 9, 8))
    law = WholeBodyComputedTorque(plant, Target(STANCE), gains, None, friction)
    rng = np.random.default_rng(11)
    q = np.r_[UPRIGHT, STANCE + rng.normal(0, 0.2, 8)]
    qd = np.r_[np.zeros(6), rng.normal(0, 0.5, 8)]
    config, v = plant.pinocchio_state(q, qd)
    J = jacobian(robot, config, foot)
    v[:6] = np.linalg.lstsq(J[:, :6], -J[:, 6:] @ v[6:], rcond=None)[0]  # the foot at rest
    qd[:3] = pin.Quaternion(UPRIGHT[3:]).matrix() @ v[:3]
    qd[3:6] = v[3:6]
    tau = law.torques(0.0, q, qd)
    accelerations = plant.accelerations(q, qd, tau)
    command = gains.kd * (0.0 - qd[6:]) + gains.kp * (STANCE - q[7:])
    np.testing.assert_allclose(accelerations[6:], command, rtol=1e-8, atol=1e-8)
    a = robot.expand(accelerations[6:])
    a[:3] = accelerations[:3] - np.cross(qd[3:6], qd[:3])  # p̈ → the free flyer's, upright
    a[3:6] = accelerations[3:6]
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, config, v, a)
    pin.updateFramePlacements(robot.model, data)
    foot_id = robot.frame_id("FL_foot")
    spatial = pin.getFrameAcceleration(robot.model, data, foot_id, pin.LOCAL_WORLD_ALIGNED)
    assert np.abs(spatial.vector).max() < 1e-8
