"""The one-quaternion rotation and the 3-vector cross product against numpy's batch forms."""

from __future__ import annotations

import numpy as np

from robodyn.dynamics.base import BaseState, cross, rotation, rotations


def test_one_rotation_is_the_batchs_rotation_exactly():
    """rotation(pose) equals rotations(quaternions)[i] bit for bit, unnormalised too."""
    rng = np.random.default_rng(7)
    quaternions = rng.normal(size=(2000, 4)) * rng.uniform(0.5, 2.0, (2000, 1))
    batch = rotations(quaternions)
    for quaternion, expected in zip(quaternions, batch, strict=True):
        assert np.array_equal(rotation(np.concatenate([[1.0, 2.0, 3.0], quaternion])), expected)


def test_cross_is_numpys_cross_exactly():
    """cross(a, b) equals numpy.cross bit for bit."""
    rng = np.random.default_rng(8)
    for a, b in rng.normal(size=(2000, 2, 3)) * 1e3:
        assert np.array_equal(cross(a, b), np.cross(a, b))


def test_a_states_rotation_is_its_poses():
    """BaseState.rotation (made once) is the rotation of its pose, orthonormal."""
    state = BaseState(np.array([0, 0, 1, 0.1, -0.2, 0.3, 0.9]), np.zeros(6), np.zeros(6))
    assert np.array_equal(state.rotation, rotation(state.pose))
    assert np.allclose(state.rotation @ state.rotation.T, np.eye(3), atol=1e-15)
