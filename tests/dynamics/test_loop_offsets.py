"""The simulation loop's direct ABA path with a rotor file's torque offsets."""

from __future__ import annotations

import numpy as np

from robodyn.api import load
from robodyn.dynamics.forward import forward_dynamics
from robodyn.dynamics.simulation.loop import Plant


def test_the_direct_path_applies_the_rotor_offsets(tmp_path):
    """With `offset` in the rotor file the plant's own ABA call gives forward_dynamics'
    q̈ exactly, and differs from the same robot without offsets."""
    rotors = tmp_path / "rotors.toml"
    rotors.write_text("[shoulder_lift]\noffset = 1.5\n[elbow]\noffset = -0.7\n")
    model = load("ir6", rotors=str(rotors)).model
    plain = load("ir6").model
    plant = Plant(model, friction=True)
    plant.stiction, plant.direct = None, True  # the direct path (ir6 has Coulomb friction)
    rng = np.random.default_rng(3)
    n = len(model.joints)
    for _ in range(3):
        q, qd, tau = rng.uniform(-2, 2, (3, n))
        expected = forward_dynamics(model, q, qd, tau, friction=True)
        assert np.array_equal(plant.accelerations(q, qd, tau), expected)
        assert not np.allclose(expected, forward_dynamics(plain, q, qd, tau, friction=True))
