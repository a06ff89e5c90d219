"""Geometry rules: centre of mass, inertia and principal axes against the shapes."""

from __future__ import annotations

from check_support import only

UPPER_ORIGIN = '<origin xyz="0 0 0.2125"/>\n      <mass value="8.4"/>'
UPPER = '<inertia ixx="0.13279" ixy="0" ixz="0" iyy="0.13279" iyz="0" izz="0.012705"/>'


def test_com_outside_the_shape(variant):
    """G001: the upper arm's centre of mass 1 m off its cylinder."""
    path = variant("ir6", UPPER_ORIGIN, '<origin xyz="1.0 0 0.2125"/>\n      <mass value="8.4"/>')
    (f,) = only(path, "G001")
    assert f.subject == "upper_arm_link" and "outside its collision shapes" in f.message


def test_inertia_far_from_the_shape(variant):
    """G002: twenty times the cylinder's inertia at the same mass."""
    path = variant("ir6", UPPER, '<inertia ixx="2.6558" ixy="0" ixz="0" iyy="2.6558" iyz="0" '
                   'izz="0.2541"/>')
    (f,) = only(path, "G002")
    assert f.subject == "upper_arm_link" and "20×" in f.message


def test_swapped_principal_axes(variant):
    """G003: a long cylinder along z whose largest moment is about z."""
    path = variant("ir6", UPPER, '<inertia ixx="0.012705" ixy="0" ixz="0" iyy="0.13279" '
                   'iyz="0" izz="0.13279"/>')
    (f,) = only(path, "G003")
    assert f.subject == "upper_arm_link" and "principal axes are swapped" in f.message
