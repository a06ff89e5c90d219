"""checks.sampling: seeded poses inside the joint ranges, the same for a reordered file."""

from __future__ import annotations

import numpy as np

from robodyn.checks.sampling import UNLIMITED, joint_ranges, sample_positions
from robodyn.description.load import load_description, parse_description
from robodyn.model import build_model

TWO = """<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
{first}{second}</robot>"""
J1 = ('<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>'
      '<axis xyz="0 0 1"/><limit lower="-0.5" upper="1" effort="1" velocity="1"/></joint>')
J2 = ('<joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>'
      '<axis xyz="1 0 0"/><limit lower="-1e16" upper="1e16" effort="1" velocity="1"/>'
      '</joint>')


def model(first: str, second: str):  # type: ignore[no-untyped-def]
    return build_model(parse_description(TWO.format(first=first, second=second).encode(),
                                         "r.urdf"))


def test_ranges_are_the_limits_or_a_default_where_there_is_none():
    """A ±1e16 limit is no limit: a prismatic joint gets ±0.1 m."""
    lower, upper = joint_ranges(model(J1, J2))
    np.testing.assert_array_equal(lower, [-0.5, -0.1])
    np.testing.assert_array_equal(upper, [1.0, 0.1])
    assert UNLIMITED < 1e16


def test_samples_are_seeded_inside_and_independent_of_element_order():
    forward, reordered = model(J1, J2), model(J2, J1)
    poses = sample_positions(forward, 200, 7)
    lower, upper = joint_ranges(forward)
    assert poses.shape == (200, 2) and ((poses >= lower) & (poses <= upper)).all()
    np.testing.assert_array_equal(poses, sample_positions(forward, 200, 7))
    assert not np.array_equal(poses, sample_positions(forward, 200, 8))
    names = [j.name for j in reordered.joints]
    again = sample_positions(reordered, 200, 7)
    np.testing.assert_array_equal(again[:, [names.index("j1"), names.index("j2")]], poses)


def test_a_continuous_joint_samples_a_turn():
    robot = build_model(load_description("ir6"))
    lower, upper = joint_ranges(robot)
    continuous = [i for i, j in enumerate(robot.joints) if j.type == "continuous"]
    assert continuous and all(lower[i] == -np.pi and upper[i] == np.pi for i in continuous)
