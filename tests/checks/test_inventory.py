"""The model's inventory for reports: link and joint rows against the two-link arm's URDF
read by hand, the box-equivalent density and the totals against closed forms, and the
reference pose (0 clipped into the limits, mimic joints following)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robodyn.checks.context import Target
from robodyn.checks.inventory import collect_inventory, reference_pose
from robodyn.checks.options import CheckOptions
from robodyn.description.load import load_description, parse_description
from robodyn.model import build_model

from support import sample

_I = '<inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/>'


def _target(description, robot: bool = True) -> Target:  # type: ignore[no-untyped-def]
    model = build_model(description, mimic=False) if robot else None
    return Target(description.path, description, model, CheckOptions(collect=True))


@pytest.fixture(scope="module")
def arm() -> dict:  # type: ignore[type-arg]
    """The two-link arm's inventory."""
    target = _target(load_description("two_link_arm"))
    collect_inventory(target)
    return target.evidence


def test_link_rows_give_mass_com_moments_and_box_density(arm):
    """link1: 1 kg at (1, 0, 0), moments 0.001 each: its uniform box is a cube of edge
    √(6·0.001/1) m, density 1 / edge³; the massless tip has no numbers; the base is the
    one link that does not move."""
    rows = {row["name"]: row for row in arm["links"]}
    assert list(rows) == ["base", "link1", "link2", "tip"]
    link1 = rows["link1"]
    assert (link1["mass"], link1["com"]) == (1.0, (1.0, 0.0, 0.0))
    assert link1["moments"] == pytest.approx((0.001,) * 3)
    edge = math.sqrt(6 * 0.001 / 1.0)
    assert link1["density"] == pytest.approx(1.0 / edge**3)
    edge2 = math.sqrt(6 * 0.0005 / 0.5)
    assert rows["link2"]["density"] == pytest.approx(0.5 / edge2**3)
    assert [rows[name]["moving"] for name in rows] == [False, True, True, True]
    tip = rows["tip"]
    assert (tip["mass"], tip["com"], tip["moments"], tip["density"]) == (None,) * 4
    text = sample("two_link_arm").read_text().splitlines()
    assert '<link name="tip"/>' in text[tip["line"] - 1]
    assert "<inertial>" in text[link1["line"] - 1]  # the <inertial>'s line, not <link>'s


def test_joint_rows_are_the_urdf_in_si(arm):
    """Each joint's type, links, axis, limits, effort, velocity, friction as written."""
    rows = {row["name"]: row for row in arm["joints"]}
    assert list(rows) == ["shoulder", "elbow", "tip_joint"]
    shoulder = rows["shoulder"]
    assert (shoulder["type"], shoulder["parent"], shoulder["child"]) == (
        "revolute", "base", "link1")
    assert shoulder["axis"] == (0.0, -1.0, 0.0)
    assert (shoulder["lower"], shoulder["upper"], shoulder["effort"], shoulder["velocity"]) \
        == (-3.14159, 3.14159, 50.0, 3.0)
    assert (shoulder["damping"], shoulder["friction"], shoulder["mimic"]) == (0.0, 0.0, None)
    tip = rows["tip_joint"]
    assert tip["type"] == "fixed" and tip["lower"] is None and tip["effort"] is None


def test_totals_are_the_arms_masses_and_centres_at_rest(arm):
    """At q = 0 the arm lies along +x: the moving 1 kg at x = 1 and 0.5 kg at x = 1.8
    have their centre at 1.9/1.5; with the 5 kg base at the origin, 1.9/6.5."""
    totals = arm["totals"]
    np.testing.assert_array_equal(totals["pose"], [0.0, 0.0])
    assert totals["names"] == ["shoulder", "elbow"]
    assert totals["moving_mass"] == pytest.approx(1.5) and totals["mass"] == pytest.approx(6.5)
    np.testing.assert_allclose(totals["moving_com"], [1.9 / 1.5, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(totals["com"], [1.9 / 6.5, 0.0, 0.0], atol=1e-12)


def test_without_a_model_there_are_rows_but_no_totals():
    """A target whose model could not be built still lists its links and joints."""
    target = _target(load_description("pendulum"), robot=False)
    collect_inventory(target)
    assert [row["name"] for row in target.evidence["links"]] == ["base", "bob"]
    assert [row["name"] for row in target.evidence["joints"]] == ["pivot"]
    assert "totals" not in target.evidence


LIMITED = f"""<robot name="limited">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/>{_I.format(i=0.01)}</inertial></link>
  <link name="b"><inertial><mass value="-1"/>{_I.format(i=0.01)}</inertial></link>
  <link name="c"><inertial><mass value="1"/>
    <inertia ixx="-0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="d"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="0.5" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="-0.2" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="2" offset="0.1"/></joint>
  <joint name="j4" type="revolute"><parent link="c"/><child link="d"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"""


def test_reference_pose_clips_zero_into_the_limits_and_follows_mimics():
    """0 clipped into [0.5, 1] is 0.5 and into [−1, −0.2] is −0.2; the mimic joint is
    2·0.5 + 0.1; a joint whose range holds 0 stays at 0."""
    target = _target(parse_description(LIMITED.encode(), "limited.urdf"))
    assert target.robot is not None and target.robot.names == ["j1", "j2", "j3", "j4"]
    np.testing.assert_allclose(reference_pose(target), [0.5, -0.2, 1.1, 0.0])


def test_no_density_for_a_negative_mass_or_moment_or_a_broken_triangle():
    """The box needs m > 0, J1 ≥ 0 and J1 + J2 > J3; rows keep mass and moments anyway;
    a mimic joint's row names its driver, multiplier and offset."""
    target = _target(parse_description(LIMITED.encode(), "limited.urdf"), robot=False)
    collect_inventory(target)
    rows = {row["name"]: row for row in target.evidence["links"]}
    assert rows["a"]["density"] is not None
    assert [rows[name]["density"] for name in "bcd"] == [None, None, None]
    assert rows["b"]["mass"] == -1.0
    assert rows["c"]["moments"] == pytest.approx((-0.01, 0.01, 0.01))
    assert rows["d"]["moments"] == pytest.approx((0.01, 0.01, 0.05))
    joints = {row["name"]: row for row in target.evidence["joints"]}
    assert joints["j3"]["mimic"] == ("j1", 2.0, 0.1)
