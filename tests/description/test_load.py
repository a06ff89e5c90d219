"""Loading URDFs: by path or name, the cache, agreement with Pinocchio, the corpus."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robodyn.description.load import load_description
from robodyn.description.samples import sample_robots
from robodyn.errors import InputError, RobodynError, URDFError
from robodyn.model import build_model

from support import corpus_dir, sample


def test_bundled_robots_are_addressable_by_name():
    """The four sample robots are found by name, installed or from a checkout."""
    assert {"pendulum", "two_link_arm", "ir6", "scara"} <= set(sample_robots())
    assert load_description("ir6").name == "ir6"


@pytest.mark.parametrize("name", ["ir6", "pendulum", "quadruped", "ir6.urdf", "IR6", "", ".",
                                  "..", "robots/ir6", "*", "ir?", "ir6\x00", "./ir6"])
def test_a_name_is_a_bundled_robot_exactly_when_the_listing_has_it(name, tmp_path,
                                                                    monkeypatch):
    """The direct look-up of a bundled robot agrees with the listing of them all."""
    from robodyn.description.samples import _sample

    monkeypatch.chdir(tmp_path)  # no file of that name here
    assert _sample(name) == sample_robots().get(name)


def test_unknown_robot_lists_the_bundled_ones():
    """A ROBOT that is neither a file nor a sample is an input error listing the samples."""
    with pytest.raises(InputError, match=r"no file or bundled robot named 'pendulm'.*did you "
                                         r"mean 'pendulum'\?.*ir6"):
        load_description("pendulm")


def test_name_and_path_give_the_same_description():
    """Loading by name and by path gives equal descriptions."""
    assert load_description("scara") == load_description(str(sample("scara")))


def test_lenient_load_drops_a_broken_mimic_strict_load_refuses_it(tmp_path):
    """A mimic of a missing joint: check's lenient load drops it; calculations refuse it."""
    urdf = tmp_path / "mimic.urdf"
    urdf.write_text(sample("two_link_arm").read_text().replace(
        '<axis xyz="0 -1 0"/>\n    <limit lower="-3.14159" upper="3.14159" effort="20"',
        '<axis xyz="0 -1 0"/>\n    <mimic joint="ghost"/>\n    <limit lower="-3.14159" '
        'upper="3.14159" effort="20"'))
    lenient = load_description(str(urdf), lenient=True)
    assert lenient.joint("elbow").mimic is None
    assert [p.rule for p in lenient.problems] == ["S004"]
    with pytest.raises(URDFError, match="mimics 'ghost', which does not exist"):
        load_description(str(urdf))


def test_loading_leaves_the_file_untouched(tmp_path):
    """Inputs are never modified: the bytes and mtime stay the same."""
    urdf = tmp_path / "arm.urdf"
    urdf.write_bytes(sample("ir6").read_bytes())
    before = (urdf.read_bytes(), urdf.stat().st_mtime_ns)
    load_description(str(urdf))
    assert (urdf.read_bytes(), urdf.stat().st_mtime_ns) == before


@pytest.mark.parametrize("content, message", [
    (b"\xff<robot/>", "not UTF-8"),
    (b"<robot name='r'><link name='a'/><link name='a'/></robot>", "defined twice"),
])
def test_bad_files_raise_urdf_errors(tmp_path, content, message):
    """Undecodable or invalid files raise a URDFError naming the file."""
    urdf = tmp_path / "bad.urdf"
    urdf.write_bytes(content)
    with pytest.raises(URDFError, match=message) as caught:
        load_description(str(urdf))
    assert str(urdf) in str(caught.value)


def test_declared_latin1_encoding_is_honoured(tmp_path):
    """A file declaring ISO-8859-1 loads like its UTF-8 twin."""
    text = sample("pendulum").read_text().replace('<?xml version="1.0"?>',
                                                  '<?xml version="1.0" encoding="ISO-8859-1"?>')
    urdf = tmp_path / "latin1.urdf"
    urdf.write_bytes(text.replace("A one-link", "A one-link \u00e9").encode("latin-1"))
    assert load_description(str(urdf)).joint("pivot") == load_description("pendulum").joint(
        "pivot")


def test_directory_and_oversized_file_are_refused(tmp_path, monkeypatch):
    """A folder is not a file; a file past the size limit is refused before reading."""
    with pytest.raises(URDFError, match="the URDF is a folder"):
        load_description(str(tmp_path))
    urdf = tmp_path / "big.urdf"
    urdf.write_bytes(sample("pendulum").read_bytes())
    monkeypatch.setattr("robodyn.description.xml.MAX_BYTES", 100)
    with pytest.raises(URDFError, match="more than the 100 robodyn reads"):
        load_description(str(urdf))


@pytest.mark.parametrize("name", ["pendulum", "two_link_arm", "ir6", "scara"])
def test_description_agrees_with_pinocchio(name):
    """Mass, limits, damping and friction as robodyn read them equal Pinocchio's parse."""
    robot = build_model(load_description(name))
    description = robot.description
    masses = sum(link.inertial.mass for link in description.links if link.inertial)
    every_body = sum(inertia.mass for inertia in robot.model.inertias)  # the world's too
    assert every_body == pytest.approx(masses, rel=1e-14)
    for joint in robot.joints:
        urdf = description.joint(joint.name)
        assert robot.model.effortLimit[joint.idx_v] == urdf.effort
        assert robot.model.velocityLimit[joint.idx_v] == urdf.velocity
        assert robot.model.damping[joint.idx_v] == urdf.damping
        assert robot.model.friction[joint.idx_v] == urdf.friction
        if urdf.type != "continuous":
            assert robot.model.lowerPositionLimit[joint.idx_q] == urdf.lower


def test_inertial_pose_keeps_its_rpy():
    """An inertial rpy of (π/2, 0, 0) is read as written."""
    inertial = load_description("ir6").link("wrist_1_link").inertial
    np.testing.assert_allclose(inertial.origin.rpy, (np.pi / 2, 0, 0), atol=1e-15)
    np.testing.assert_allclose(inertial.origin.xyz, (0, 0.06, 0))


def test_every_element_keeps_its_line():
    """Links, joints and inertials carry the line they stand on in the file."""
    description = load_description("pendulum")
    lines = sample("pendulum").read_text().splitlines()
    joint = description.joint("pivot")
    assert '<joint name="pivot"' in lines[joint.line - 1]
    assert "<inertial>" in lines[description.link("bob").inertial.line - 1]


def corpus_files() -> list[Path]:
    return sorted(corpus_dir().rglob("*.urdf"))


def test_corpus_is_present():
    """The example-robot-data package ships its ~69 URDFs (a test dependency)."""
    assert len(corpus_files()) >= 60


@pytest.mark.parametrize("path", corpus_files(), ids=lambda p: p.name)
def test_every_corpus_urdf_loads_or_fails_cleanly(path):
    """Each real URDF builds a model or raises a RobodynError: nothing else escapes."""
    try:
        build_model(load_description(str(path)))
    except RobodynError as exc:
        assert str(path) in str(exc)


def test_utf16_file_that_declares_its_encoding_loads(tmp_path):
    """A UTF-16 file with a byte-order mark and declaration loads like its UTF-8 twin."""
    text = sample("pendulum").read_text().replace('<?xml version="1.0"?>',
                                                  '<?xml version="1.0" encoding="UTF-16"?>')
    urdf = tmp_path / "utf16.urdf"
    urdf.write_bytes(text.encode("utf-16"))
    assert load_description(str(urdf)).links == load_description("pendulum").links


def test_symlink_loop_is_named_as_such(tmp_path):
    """A symlink loop is reported as one, not as a missing file."""
    (tmp_path / "a.urdf").symlink_to(tmp_path / "b.urdf")
    (tmp_path / "b.urdf").symlink_to(tmp_path / "a.urdf")
    with pytest.raises(URDFError, match="Too many levels of symbolic links"):
        load_description(str(tmp_path / "a.urdf"))


def test_fifo_is_refused_without_blocking(tmp_path):
    """A FIFO given as ROBOT is refused before anything is read (no hang)."""
    import os

    fifo = tmp_path / "pipe.urdf"
    os.mkfifo(fifo)
    with pytest.raises(URDFError, match="not a regular file"):
        load_description(str(fifo))


def test_file_shadowing_a_bundled_robot_is_used_with_a_note(tmp_path, monkeypatch):
    """A file named like a bundled robot in the working folder wins, and says so."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pendulum").write_text(sample("two_link_arm").read_text())
    description = load_description("pendulum")
    assert description.name == "two_link_arm"
    assert "not the bundled robot" in description.notes[0]
    assert load_description("./pendulum").notes == ()


def test_broken_visual_is_skipped_with_a_note(tmp_path):
    """A <visual> urdfdom cannot read changes no dynamics: loaded, with a note."""
    urdf = tmp_path / "visual.urdf"
    urdf.write_text(sample("pendulum").read_text().replace(
        "<inertial>", "<visual><geometry/></visual><inertial>", 1))
    description = load_description(str(urdf))
    assert "has an empty <geometry>; urdfdom skips it (skipped)" in description.notes[0]


def _matrix(pose):
    """The 4×4 transform of a Pose."""
    matrix = np.eye(4)
    matrix[:3, :3] = pose.rotation()
    matrix[:3, 3] = pose.xyz
    return matrix


@pytest.mark.parametrize("path", corpus_files(), ids=lambda p: p.name)
def test_description_agrees_with_yourdfpy(path):
    """robodyn's own reading equals yourdfpy's (an independent parser) on every corpus file."""
    yourdfpy = pytest.importorskip("yourdfpy")
    try:
        description = load_description(str(path), lenient=True)
    except RobodynError:
        return  # refused files are covered by the corpus check test
    other = yourdfpy.URDF.load(str(path), load_meshes=False, build_scene_graph=False)
    links = {link.name: link for link in other.robot.links}
    assert set(links) == {link.name for link in description.links}
    for link in description.links:
        theirs = links[link.name].inertial
        if link.inertial is None:
            assert theirs is None or theirs.mass is None
            continue
        assert link.inertial.mass == theirs.mass
        np.testing.assert_allclose(link.inertial.tensor(), theirs.inertia, rtol=0, atol=0)
        origin = np.eye(4) if theirs.origin is None else theirs.origin
        np.testing.assert_allclose(_matrix(link.inertial.origin), origin, atol=1e-15)
    joints = {joint.name: joint for joint in other.robot.joints}
    for joint in description.joints:
        theirs = joints[joint.name]
        assert (joint.type, joint.parent, joint.child) == (theirs.type, theirs.parent,
                                                           theirs.child)
        origin = np.eye(4) if theirs.origin is None else theirs.origin
        np.testing.assert_allclose(_matrix(joint.origin), origin, atol=1e-15)
        if joint.type != "fixed":
            axis = np.asarray(theirs.axis, dtype=float)
            np.testing.assert_allclose(joint.axis, axis / np.linalg.norm(axis), atol=1e-15)
        if theirs.limit is not None and joint.type != "fixed":
            assert (joint.effort, joint.velocity) == (theirs.limit.effort, theirs.limit.velocity)
        if theirs.dynamics is not None:
            assert joint.damping == float(theirs.dynamics.damping or 0.0)  # it keeps text
