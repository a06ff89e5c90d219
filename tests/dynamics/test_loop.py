"""The simulation loop's direct ABA path and its finiteness checks in blocks."""

from __future__ import annotations

import re

import numpy as np
import pytest

from robodyn.api import load
from robodyn.dynamics.forward import forward_dynamics
from robodyn.dynamics.simulation.loop import Plant
from robodyn.dynamics.wrench import Wrench
from robodyn.errors import ModelError


@pytest.mark.parametrize("name", ["ir6", "scara", "two_link_arm"])
def test_the_direct_path_is_forward_dynamics(name):
    """The plant's own ABA call (friction and a wrench at a frame) gives forward_dynamics'
    q̈ exactly, at random states."""
    robot = load(name)
    model = robot.model
    frame = model.description.links[-1].name
    wrench = Wrench(frame, np.array([3.0, -2.0, 5.0]), np.array([0.1, 0.2, -0.3]),
                    "local-world-aligned")
    plant = Plant(model, friction=True, wrench=wrench)
    plant.stiction, plant.direct = None, True  # the direct path, with Coulomb friction too
    rng = np.random.default_rng(5)
    n = len(model.joints)
    for _ in range(5):
        q, qd, tau = rng.uniform(-2, 2, (3, n))
        expected = forward_dynamics(model, q, qd, tau, wrench=wrench, friction=True)
        assert np.array_equal(plant.accelerations(q, qd, tau), expected)


def test_a_diverging_run_names_its_first_row_that_is_not_finite():
    """A run that diverges names the time of its first non-finite row, not the end of a
    block of checked rows: the run up to the step before that time is all finite."""
    robot = load("two_link_arm", friction=False)
    settings = {"q0": "0 0", "dt": 0.001, "controller": "pd-gravity", "target": "1 1",
                "kp": 1e4, "kd": 0, "integrator": "euler"}
    with pytest.raises(ModelError, match=r"diverged at t = ") as caught:
        robot.simulate(duration=30, **settings)
    time = float(re.search(r"diverged at t = ([0-9.e+-]+) s", str(caught.value)).group(1))
    assert time > 1.0  # past the first blocks of rows
    run = robot.simulate(duration=time - 0.001, **settings).run
    assert np.isfinite(run.q).all() and np.isfinite(run.kinetic).all()
    with pytest.raises(ModelError, match=r"diverged"):
        robot.simulate(duration=time, **settings)
