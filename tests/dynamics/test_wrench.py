"""dynamics.wrench: Jᵀ F by virtual work (finite differences of the frame's placement on a
model built straight from the URDF), and one physical wrench in each reference."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.description.load import load_description
from robodyn.description.samples import samples_dir
from robodyn.dynamics.wrench import Wrench, frame_jacobian, reference_frame
from robodyn.errors import InputError
from robodyn.model import build_model

FORCE, MOMENT = np.array([3.0, -2.0, 5.0]), np.array([0.4, 0.1, -0.7])


def placement(model, data, q, frame):  # type: ignore[no-untyped-def]
    pin.framesForwardKinematics(model, data, q)
    return pin.SE3(data.oMf[model.getFrameId(frame)])  # a copy: data changes on the next call


def test_the_torques_do_the_wrenchs_virtual_work(rng):
    """τ_j = F·∂p/∂q_j + M·ω_j (world axes, at the frame): the power the wrench takes from
    each joint's unit speed, by central differences of the tool0 placement."""
    robot = build_model(load_description("scara"))
    model = pin.buildModelFromUrdf(str(samples_dir() / "scara.urdf"))
    data = model.createData()
    q = rng.uniform(-0.1, 0.1, model.nq)
    wrench = Wrench("tool0", FORCE, MOMENT)
    h = 1e-6
    expected = []
    for e in np.eye(model.nv):
        plus, minus = (placement(model, data, q + s * h * e, "tool0") for s in (1, -1))
        velocity = (plus.translation - minus.translation) / (2 * h)
        omega = pin.log3(plus.rotation @ minus.rotation.T) / (2 * h)
        expected.append(FORCE @ velocity + MOMENT @ omega)
    np.testing.assert_allclose(wrench.torques(robot, q), expected, rtol=1e-6, atol=1e-7)


def test_one_wrench_in_three_references_costs_the_same(rng):
    """At the frame in world axes, about the world origin (M + p × F), and in the frame's
    own axes (Rᵀ F, Rᵀ M): the same joint torques."""
    robot = build_model(load_description("scara"))
    q = rng.uniform(-0.1, 0.1, len(robot.joints))
    model, data = robot.model, robot.data
    at = placement(model, data, robot.configuration(q), "tool0")
    p, rotation = at.translation, at.rotation
    aligned = Wrench("tool0", FORCE, MOMENT).torques(robot, q)
    world = Wrench("tool0", FORCE, MOMENT + np.cross(p, FORCE), "world").torques(robot, q)
    local = Wrench("tool0", rotation.T @ FORCE, rotation.T @ MOMENT, "local").torques(robot, q)
    np.testing.assert_allclose(world, aligned, atol=1e-12)
    np.testing.assert_allclose(local, aligned, atol=1e-12)
    J = frame_jacobian(robot, q, "tool0", "local-world-aligned")
    np.testing.assert_allclose(np.concatenate([FORCE, MOMENT]) @ J, aligned, atol=1e-12)


def test_an_unknown_reference_is_named():
    with pytest.raises(InputError, match="unknown reference 'body'"):
        reference_frame("body")
