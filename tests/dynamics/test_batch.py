"""dynamics.batch: τ of many states by one rneaInParallel call, as one rnea per state."""

from __future__ import annotations

import numpy as np

from robodyn.description.load import load_description
from robodyn.dynamics import terms
from robodyn.dynamics.batch import inverse_dynamics_batch
from robodyn.model import build_model


def test_the_batch_is_the_per_state_torques(rng):
    """ir6 (continuous joints: robodyn maps q to (cos, sin)) and the pendulum (nv = 1,
    where pin 4.1's filling form of the batch corrupts the heap), with friction."""
    for name in ("ir6", "pendulum"):
        robot = build_model(load_description(name))
        n = len(robot.joints)
        q, v, a = (rng.uniform(-2, 2, (7, n)) for _ in range(3))
        batch = inverse_dynamics_batch(robot, q, v, a, threads=2)
        assert batch.shape == (7, n)
        one_by_one = np.array([terms.required_torques(robot, q[i], v[i], a[i])
                               for i in range(7)])
        np.testing.assert_allclose(batch, one_by_one, rtol=1e-12, atol=1e-12)
        without = inverse_dynamics_batch(robot, q, v, a, friction=False, threads=1)
        np.testing.assert_allclose(batch - without, terms.friction_torques(robot, v),
                                   atol=1e-12)
