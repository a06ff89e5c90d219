"""model.rotations: rpy → quaternion, against Pinocchio's own rotation conversions."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from robodyn.model.rotations import quaternions_from_rpy


def test_quaternions_are_pinocchios_rpy_rotation(rng):
    """R = Rz(yaw) Ry(pitch) Rx(roll) by pin.rpy.rpyToMatrix, as a quaternion x y z w."""
    rpy = rng.uniform(-np.pi, np.pi, (50, 3))
    found = quaternions_from_rpy(rpy)
    assert found.shape == (50, 4)
    np.testing.assert_allclose(np.linalg.norm(found, axis=1), 1.0, atol=1e-15)
    for angles, quaternion in zip(rpy, found, strict=True):
        expected = pin.Quaternion(pin.rpy.rpyToMatrix(*angles))
        q = np.array([expected.x, expected.y, expected.z, expected.w])
        assert np.allclose(quaternion, q, atol=1e-14) or np.allclose(quaternion, -q,
                                                                       atol=1e-14)


def test_zero_angles_are_the_identity():
    np.testing.assert_array_equal(quaternions_from_rpy(np.zeros((1, 3))), [[0, 0, 0, 1]])
