"""The description records: Pose's rotation against Pinocchio's rpy and single-axis closed
forms, the inertia tensor's layout, which joints move, what makes two descriptions
equal, and where an element was written (URDF line, xacro source, expansion line)."""

from __future__ import annotations

import dataclasses
import hashlib

import numpy as np
import pytest

from robodyn.description.load import load_description
from robodyn.description.records import (
    Description,
    Inertial,
    Joint,
    Location,
    Mimic,
    Pose,
)


@pytest.mark.parametrize("rpy", [(0.3, -1.1, 2.5), (np.pi / 2, 0.4, -0.7), (-2.0, 1.4, 0.0)])
def test_rotation_is_pinocchios_rpy(rpy):
    """R = Rz(yaw) Ry(pitch) Rx(roll), as pinocchio.rpy.rpyToMatrix gives it: a rotation
    (orthonormal, det 1)."""
    import pinocchio as pin

    rotation = Pose(rpy=rpy).rotation()
    np.testing.assert_allclose(rotation, pin.rpy.rpyToMatrix(*rpy), rtol=0, atol=1e-15)
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), rtol=0, atol=1e-15)
    assert np.linalg.det(rotation) == pytest.approx(1.0, abs=1e-14)


def test_rotation_about_each_axis():
    """A roll of 90° takes y to z, a pitch of 90° takes z to x, a yaw of 90° takes x to y;
    no rotation is the identity whatever the translation."""
    quarter = np.pi / 2
    np.testing.assert_allclose(Pose(rpy=(quarter, 0, 0)).rotation() @ [0, 1, 0], [0, 0, 1],
                               atol=1e-15)
    np.testing.assert_allclose(Pose(rpy=(0, quarter, 0)).rotation() @ [0, 0, 1], [1, 0, 0],
                               atol=1e-15)
    np.testing.assert_allclose(Pose(rpy=(0, 0, quarter)).rotation() @ [1, 0, 0], [0, 1, 0],
                               atol=1e-15)
    np.testing.assert_array_equal(Pose(xyz=(1.0, 2.0, 3.0)).rotation(), np.eye(3))


def test_inertia_tensor_layout():
    """(ixx, ixy, ixz, iyy, iyz, izz) fill the symmetric 3×3 tensor in their places."""
    inertial = Inertial(2.0, Pose(), (1.0, 0.1, 0.2, 3.0, 0.3, 5.0))
    np.testing.assert_array_equal(inertial.tensor(), [[1.0, 0.1, 0.2], [0.1, 3.0, 0.3],
                                                      [0.2, 0.3, 5.0]])


def test_only_free_non_fixed_joints_move():
    """A revolute or prismatic joint moves; a fixed joint and a mimic joint do not."""
    assert Joint("a", "revolute", "p", "c").moves
    assert Joint("a", "prismatic", "p", "c").moves
    assert not Joint("a", "fixed", "p", "c").moves
    assert not Joint("a", "revolute", "p", "c", mimic=Mimic("b", 2.0)).moves


@pytest.fixture(scope="module")
def arm() -> Description:
    """The bundled two-link arm's description."""
    return load_description("two_link_arm")


def test_equality_is_by_what_the_description_says(arm):
    """Text, notes and source map do not count; a changed joint does; lookups by name
    give the records in `links` and `joints`."""
    assert dataclasses.replace(arm, text="", notes=("x",), source_map={}) == arm
    moved = dataclasses.replace(arm.joint("elbow"), upper=0.1)
    changed = dataclasses.replace(arm, joints=tuple(moved if j.name == "elbow" else j
                                                     for j in arm.joints))
    assert changed != arm
    assert arm.link("link1") is next(link for link in arm.links if link.name == "link1")
    assert arm.joint("elbow") is arm.joints[1]
    with pytest.raises(KeyError):
        arm.joint("wrist")


def test_repr_is_short_and_sha256_is_the_sources(arm):
    """The repr counts links and joints instead of listing them; sha256 is the hex digest
    of the bytes read (the empty source's is the well-known e3b0c442…)."""
    assert repr(arm) == (f"Description(name='two_link_arm', path={arm.path!r}, links=<4>, "
                         "joints=<3>, root='base')")
    assert arm.sha256 == hashlib.sha256(arm.source).hexdigest()
    assert dataclasses.replace(arm, source=b"").sha256 == (
        "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855")


def test_locate_and_where_of_a_urdf(arm):
    """In a URDF a line is that file's line ('two_link_arm.urdf:12'); no line is the file."""
    plain = dataclasses.replace(arm, path="arm.urdf", source_map=None)
    assert plain.locate(12) == Location("arm.urdf", 12, "urdf")
    assert plain.where(12) == "arm.urdf:12"
    assert plain.locate(None) == Location("arm.urdf", None, "")
    assert plain.where(None) == "arm.urdf"


def test_locate_and_where_of_a_xacro_expansion(arm):
    """In a xacro expansion a mapped line is its source file's line and macro call (the
    innermost one, then '… N more'); an unmapped one is the expansion's, said so."""
    calls = (("robot.urdf.xacro", 40, "leg"), ("robot.urdf.xacro", 60, "body"))
    source = Location("urdf/leg.xacro", 12, "xacro-source", calls)
    expanded = dataclasses.replace(arm, path="robot.urdf.xacro", source_map={7: source})
    assert expanded.locate(7) is source
    assert expanded.where(7) == ("urdf/leg.xacro:12 (in macro 'leg' called at "
                                 "robot.urdf.xacro:40) (… 1 more)")
    assert expanded.locate(8) == Location("robot.urdf.xacro", 8, "xacro-expansion")
    assert expanded.where(8) == "robot.urdf.xacro (line 8 of its xacro expansion)"
