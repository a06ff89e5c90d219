"""dynamics.mass_properties: the moving bodies' mass and centre and the whole robot's, by
the textbook two-link arm's closed form."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.description.load import load_description, parse_description
from robodyn.dynamics.mass_properties import mass_properties
from robodyn.model import build_model


def test_the_two_link_arm_by_hand():
    """Point masses m1 = 1 kg at l1 = 1 m and m2 = 0.5 kg at l1 + l2 = 1.8 m along the arm
    (stretched out at q = 0), a 5 kg base welded to the world: the moving centre is
    (1·1 + 0.5·1.8)/1.5 along the arm, the whole robot's adds the base at its COM."""
    robot = build_model(load_description("two_link_arm"))
    found = mass_properties(robot, np.zeros(2))
    assert found.moving_mass == pytest.approx(1.5) and found.mass == pytest.approx(6.5)
    along = (1.0 * 1.0 + 0.5 * 1.8) / 1.5
    assert np.linalg.norm(found.moving_com) == pytest.approx(along, rel=1e-12)
    base = robot.model.inertias[0]
    np.testing.assert_allclose(found.com, (1.5 * found.moving_com + 5.0 * base.lever) / 6.5,
                               atol=1e-15)


def test_nothing_welded_to_the_world_is_the_moving_centre_to_the_bit():
    robot = build_model(parse_description(b"""<robot name="r"><link name="base"/>
<link name="a"><inertial><origin xyz="0.3 0.1 0"/><mass value="2"/>
<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>""", "r.urdf"))
    found = mass_properties(robot, np.array([0.0]))
    assert found.mass == found.moving_mass == 2.0
    np.testing.assert_array_equal(found.com, found.moving_com)
    np.testing.assert_allclose(found.com, [0.3, 0.1, 0.0], atol=1e-15)
