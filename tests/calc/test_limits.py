"""User joint values to Pinocchio configurations, and joint-limit warnings."""

from __future__ import annotations

import numpy as np

from robodyn.calc.limits import outside_limits
from robodyn.description.load import load_description
from robodyn.model import build_model


def test_configurations_equal_pinocchio_integrate_from_neutral(rng):
    """Per-joint mapping equals pin.integrate(neutral, θ), continuous joints included."""
    import pinocchio as pin

    robot = build_model(load_description("ir6"))
    angles = rng.uniform(-6, 6, (20, 6))
    batch = robot.configurations(angles)
    for i in range(20):
        expected = pin.integrate(robot.model, pin.neutral(robot.model), angles[i])
        np.testing.assert_allclose(batch[:, i], expected, atol=1e-15)
        np.testing.assert_allclose(robot.configuration(angles[i]), expected, atol=1e-15)


def test_state_outside_limits_is_warned_not_refused():
    """A position past the URDF limit yields one warning naming joint, value and limits."""
    robot = build_model(load_description("scara"))
    messages = outside_limits(robot, np.array([0.0, 0.0, 0.25, 0.0]))
    assert messages == ["joint 'quill' at 0.25 m is outside its limits [0, 0.2] m; "
                        "computed anyway"]


def test_trajectory_limit_warning_counts_samples():
    """Over a batch, the warning says in how many samples the joint leaves its limits."""
    robot = build_model(load_description("scara"))
    positions = np.zeros((10, 4))
    positions[3:5, 0] = 3.0
    assert outside_limits(robot, positions) == [
        "joint 'j1' leaves its limits [-2.53, 2.53] rad in 2 of 10 samples; computed anyway"]


def test_continuous_joint_has_no_limit_warning():
    """A continuous joint turns freely: any angle is fine."""
    robot = build_model(load_description("ir6"))
    assert outside_limits(robot, np.array([0, 0, 0, 0, 0, 100.0])) == []
