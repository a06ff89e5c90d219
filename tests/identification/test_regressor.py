"""identification.regressor: τ = Y x against Pinocchio's own dynamics, and the row weights."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.description.load import load_description
from robodyn.description.samples import samples_dir
from robodyn.identification import regressor as R
from robodyn.model import build_model

ARMATURE = {"shoulder_pan": 0.3, "shoulder_lift": 0.2, "elbow": 0.1, "wrist_1": 0.02,
            "wrist_2": 0.01, "wrist_3": 0.005}


def test_the_prior_parameters_give_pinocchios_torques_with_friction_and_armature(rng):
    """ir6 with rotor inertia: Y(q, q̇, q̈) x_prior = rnea (Pinocchio straight from the
    URDF, armature set) + damping q̇ + friction sign q̇, at random states, to 1e-10; the
    offsets' columns are ones and their prior zero."""
    robot = build_model(load_description("ir6"), armature=ARMATURE)
    where = R.layout(robot)
    x = R.prior_parameters(robot, where)
    q, qd, qdd = (rng.uniform(-2, 2, (5, 6)) for _ in range(3))
    Y = R.regressor(robot, where, q, qd, qdd)
    assert Y.shape == (5, 6, where.size)
    model = pin.buildModelFromUrdf(str(samples_dir() / "ir6.urdf"))
    data = model.createData()
    model.armature = np.array([ARMATURE[str(model.names[i])] for i in range(1, model.njoints)])
    assert model.nv == 6 and [str(n) for n in model.names[1:]] == list(ARMATURE)
    for i in range(5):  # the configuration by robodyn: a continuous joint is (cos, sin)
        config = robot.configuration(q[i])
        expected = pin.rnea(model, data, config, qd[i], qdd[i]) + model.damping * qd[i] + \
            model.friction * np.sign(qd[i])
        np.testing.assert_allclose(Y[i] @ x, expected, rtol=1e-10, atol=1e-10)
    offsets = [where.offset_column(j) for j in range(6)]
    np.testing.assert_array_equal(Y[:, :, offsets], np.broadcast_to(np.eye(6), (5, 6, 6)))
    assert not x[offsets].any()
    assert where.names[:2] == ("m:shoulder_link", "mx:shoulder_link")


def test_without_offsets_there_are_no_offset_columns():
    robot = build_model(load_description("ir6"))
    assert R.layout(robot).size == R.layout(robot, offsets=False).size + 6
    assert not any(n.startswith("offset:") for n in R.layout(robot, offsets=False).names)


def test_slow_rows_count_a_tenth_and_each_joints_noise_once():
    qd = np.array([[0.0, 1.0], [0.5, -1.0], [1.0, 0.001]])
    slow = R.slow_speeds(qd)
    assert slow == pytest.approx([max(0.05 * np.sqrt(1.25 / 3), 1e-3),
                                  max(0.05 * np.sqrt((2 + 1e-6) / 3), 1e-3)])
    weights = R.row_weights(qd, np.array([0.5, 2.0]), slow)
    np.testing.assert_allclose(weights, [[0.1 / 0.5, 1 / 2], [1 / 0.5, 1 / 2],
                                         [1 / 0.5, 0.1 / 2]])
