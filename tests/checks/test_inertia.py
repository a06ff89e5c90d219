"""Inertia rules: each planted defect is reported at its element with its severity."""

from __future__ import annotations

import pytest

from robodyn.findings import Severity

from check_support import findings, line_of, only

UPPER = '<inertia ixx="0.13279" ixy="0" ixz="0" iyy="0.13279" iyz="0" izz="0.012705"/>'


@pytest.mark.parametrize("robot", ["pendulum", "two_link_arm", "ir6", "scara"])
def test_sample_robots_are_clean(robot):
    """The bundled robots have no finding at all."""
    from robodyn.description.samples import samples_dir

    assert findings(str(samples_dir() / f"{robot}.urdf")) == []


def test_negative_mass_on_moving_link_is_an_error(variant):
    """I001: a negative mass on a moving link, at its <inertial>."""
    path = variant("ir6", '<mass value="2.3"/>', '<mass value="-2.3"/>')
    (f,) = only(path, "I001")
    assert f.severity == Severity.ERROR and f.subject == "forearm_link"
    assert "negative mass (-2.3 kg" in f.message
    assert f.line == line_of(path, '<link name="forearm_link">') + 1


def test_negative_mass_welded_to_the_world_is_a_warning_that_says_so(variant):
    """I001 on the base: a warning, explaining it cannot affect fixed-base dynamics."""
    path = variant("ir6", '<mass value="4.0"/>', '<mass value="-4.0"/>')
    (f,) = only(path, "I001")
    assert f.severity == Severity.WARNING and f.subject == "base_link"
    assert "welded to the world" in f.message and "cannot change fixed-base" in f.message


def test_massless_body_on_a_joint_is_an_error(variant):
    """I001: the body a revolute joint carries has mass 0 though links below have mass."""
    path = variant("ir6", '<mass value="2.3"/>\n      <inertia ixx="0.0303723" ixy="0" '
                   'ixz="0" iyy="0.0303723" iyz="0" izz="0.00184"/>',
                   '<mass value="0"/>\n      <inertia ixx="0" ixy="0" ixz="0" iyy="0" '
                   'iyz="0" izz="0"/>')
    (f,) = only(path, "I001")
    assert f.severity == Severity.ERROR and f.subject == "forearm_link"
    assert "joint 'elbow' moves" in f.message


def test_indefinite_tensor_is_an_error(variant):
    """I002: a product of inertia larger than the moments makes a negative eigenvalue."""
    path = variant("ir6", UPPER, UPPER.replace('ixy="0"', 'ixy="0.5"'))
    (f,) = only(path, "I002")
    assert f.severity == Severity.ERROR and f.subject == "upper_arm_link"
    assert "negative principal moment" in f.message


def test_triangle_violation_is_an_error_that_says_how_far(variant):
    """I003: 0.13 + 0.13 < 0.4 is reported with its shortfall."""
    path = variant("ir6", UPPER, UPPER.replace('izz="0.012705"', 'izz="0.4"'))
    (f,) = only(path, "I003")
    assert f.severity == Severity.ERROR and f.subject == "upper_arm_link"
    assert f"short by {(0.4 - 2 * 0.13279) / 0.4:.2%} of the largest" in f.message


def test_thin_rod_and_rounding_are_legitimate(variant):
    """A rod (J1 ≈ 0, J2 = J3) and a lamina rounded in the 6th digit pass I003."""
    rod = variant("ir6", UPPER, UPPER.replace('izz="0.012705"', 'izz="0"'), name="rod.urdf")
    assert only(rod, "I003") == [] and only(rod, "I002") == []
    lamina = variant("ir6", UPPER, UPPER.replace('izz="0.012705"', 'izz="0.265585"'),
                     name="lamina.urdf")  # 0.13279 + 0.13279 = 0.26558, 0.003 % short
    assert only(lamina, "I003") == []


def test_point_mass_body_is_a_degenerate_pseudo_inertia_warning(variant):
    """I004: the last body of the arm as a point mass."""
    path = variant("ir6", 'ixx="0.000121224" ixy="0" ixz="0" iyy="0.000121224" iyz="0" '
                   'izz="0.000175781"', 'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"')
    (f,) = only(path, "I004")
    assert f.severity == Severity.WARNING and f.subject == "wrist_3_link"
    assert "point mass, a rod or a lamina" in f.message


def test_moving_link_without_inertial_is_a_warning(variant):
    """I005: a moving body without <inertial> whose subtree has mass."""
    path = variant("ir6", '<link name="forearm_link">\n    <inertial>\n      <origin xyz="0 0 '
                   '0.196"/>\n      <mass value="2.3"/>\n      <inertia ixx="0.0303723" ixy="0" '
                   'ixz="0" iyy="0.0303723" iyz="0" izz="0.00184"/>\n    </inertial>',
                   '<link name="forearm_link">')
    (f,) = only(path, "I005")
    assert f.severity == Severity.WARNING and f.subject == "forearm_link"


def test_joint_moving_no_mass_is_an_error_at_the_joint(variant):
    """I006: wrist_3 moves only massless links: M is singular."""
    path = variant("ir6", '<mass value="0.25"/>\n      <inertia ixx="0.000121224" ixy="0" '
                   'ixz="0" iyy="0.000121224" iyz="0" izz="0.000175781"/>',
                   '<mass value="0"/>\n      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" '
                   'izz="0"/>')
    (f,) = only(path, "I006")
    assert f.severity == Severity.ERROR and f.subject == "wrist_3"
    assert "tool0 has no <inertial>" in f.message
    assert f.line == line_of(path, '<joint name="wrist_3"')
    assert only(path, "D002") or only(path, "D003")  # and the model says so too


ROD = ("<robot name='blob'><link name='rod'><inertial><mass value='0.1'/>"
       "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='0'/></inertial></link></robot>")


def test_a_floating_base_body_is_judged_as_a_moving_body(tmp_path):
    """With --base floating the root body moves too: pybullet_data's random_urdfs give a
    free object the rod tensor (1, 1, 0) kg·m², whose base M is singular about z (D002);
    I004 names the body, as it does for a body a joint moves. Fixed, it is welded: quiet."""
    path = tmp_path / "rod.urdf"
    path.write_text(ROD)
    (f,) = only(str(path), "I004", base="floating")
    assert f.severity == Severity.WARNING and f.subject == "rod"
    assert "the floating base moves ('rod')" in f.message and f.line == 1
    assert only(str(path), "I004") == []


def test_a_massless_floating_base_body_is_reported(tmp_path):
    """With --base floating, a root link without <inertial> that a revolute joint joins to
    a massive link (pybullet_data's pendulum5 'world') is a massless moving body: I005."""
    path = tmp_path / "pendulum.urdf"
    path.write_text("<robot name='p'><link name='world'/><link name='bob'><inertial>"
                    "<mass value='1'/><inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' "
                    "izz='0.01'/></inertial></link><joint name='pivot' type='continuous'>"
                    "<parent link='world'/><child link='bob'/><axis xyz='0 1 0'/></joint>"
                    "</robot>")
    (f,) = only(str(path), "I005", base="floating")
    assert f.subject == "world" and "the floating base" in f.message
    assert only(str(path), "I005") == []
