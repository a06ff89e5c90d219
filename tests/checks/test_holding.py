"""checks.holding: each joint's holding-torque envelope over its range, against
Pinocchio's g(q) at the same swept poses."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from robodyn.checks.holding import holding_envelope
from robodyn.checks.sampling import sample_positions
from robodyn.description.load import load_description
from robodyn.description.samples import samples_dir
from robodyn.model import Payload, build_model


def test_the_envelope_is_the_range_of_g_over_the_swept_poses():
    description = load_description("two_link_arm")
    robot = build_model(description)
    unit = build_model(description, payload=Payload(1.0, "tip"))
    poses = sample_positions(robot, 5, 3)
    envelope = holding_envelope(robot, poses, unit, mass=2.0, grid=7)
    model = pin.buildModelFromUrdf(str(samples_dir() / "two_link_arm.urdf"))
    data = model.createData()
    lowest, highest = envelope["bare"]
    for j in range(2):
        for k, x in enumerate(envelope["positions"][j]):
            swept = poses.copy()
            swept[:, j] = x
            g = np.array([pin.computeGeneralizedGravity(model, data, p)[j] for p in swept])
            assert abs(lowest[j, k] - g.min()) < 1e-12
            assert abs(highest[j, k] - g.max()) < 1e-12
    loaded_low, loaded_high = envelope["loaded"]
    assert (loaded_high - loaded_low >= -1e-12).all()
    # the shoulder holds the 2 kg at the tip on top of the arm: its largest |τ| grows
    assert np.abs(loaded_high[0]).max() > np.abs(highest[0]).max()
    assert envelope["mass"] == 2.0 and envelope["names"] == list(robot.names)
