"""robodyn diff's inputs: a run naming either robot's joints through renames, meshes whose
bytes changed under the same name, a side that does not load (named OLD or NEW, exit 3),
and the worst Δg search on a long chain against random poses."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from click.testing import CliRunner

import robodyn
from git_support import commit_files
from robodyn.cli import cli
from robodyn.description.samples import samples_dir
from robodyn.errors import InputError

from support import benchmark

IR6 = (samples_dir() / "ir6.urdf").read_text()
RENAMED = IR6.replace('name="elbow"', 'name="elbow_joint"')
JOINTS = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]


def swing(path: Path, names: list[str]) -> str:
    """A 1 s run of every joint swinging (q_<name> columns), as a CSV file."""
    t = np.linspace(0.0, 1.0, 201)
    columns = [0.4 * np.sin(2 * np.pi * t + k) + 0.2 for k in range(len(names))]
    lines = ["t," + ",".join(f"q_{n}" for n in names)]
    lines += [f"{t[i]:.4f}," + ",".join(f"{c[i]:.9f}" for c in columns) for i in range(len(t))]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.mark.parametrize("names", [JOINTS, [n.replace("elbow", "elbow_joint") for n in JOINTS]])
def test_a_run_naming_either_sides_joints_follows_the_renames(tmp_path, names):
    """A run with the old (or the new) names: both robots follow it whole (the renamed
    joint moves on both), the same robot gives the same peaks, and a note says so."""
    (tmp_path / "old.urdf").write_text(IR6)
    (tmp_path / "new.urdf").write_text(RENAMED)
    run = swing(tmp_path / "run.csv", names)
    result = robodyn.diff(str(tmp_path / "old.urdf"), str(tmp_path / "new.urdf"),
                          trajectory=run, check=False)
    assert result.renamed == {"elbow": "elbow_joint"}
    peaks = result.trajectory["peak_tau"]
    assert np.allclose(peaks["old"], peaks["new"], rtol=1e-9, atol=1e-9)
    alone = robodyn.diff(str(tmp_path / "old.urdf"), str(tmp_path / "old.urdf"),
                         trajectory=swing(tmp_path / "plain.csv", JOINTS), check=False)
    assert np.allclose(peaks["new"], alone.trajectory["peak_tau"]["new"], rtol=1e-9)
    side = "new" if names == JOINTS else "old"
    assert any(f"on the {side} robot" in note and "elbow" in note for note in result.notes)


MESH_URDF = """<?xml version="1.0"?>
<robot name="m">
  <link name="base"/>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0"
      izz="0.01"/></inertial>
    <visual><geometry><mesh filename="meshes/arm.stl"/></geometry></visual>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>
"""


def stl(size: float) -> str:
    """An ASCII STL of one triangle of the given size [m]."""
    return (f"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex {size} 0 0\n"
            f"vertex 0 {size} 0\nendloop\nendfacet\nendsolid a\n")


def test_a_mesh_whose_bytes_changed_is_a_geometry_change_in_two_folders(tmp_path):
    """Two folders with the same URDF and a different arm.stl: a visual change of 'arm';
    the same bytes: no change."""
    for name, size in (("old", 0.1), ("new", 0.2), ("same", 0.1)):
        (tmp_path / name / "meshes").mkdir(parents=True)
        (tmp_path / name / "robot.urdf").write_text(MESH_URDF)
        (tmp_path / name / "meshes" / "arm.stl").write_text(stl(size))
    old, new, same = (str(tmp_path / n / "robot.urdf") for n in ("old", "new", "same"))
    changed = robodyn.diff(old, new, check=False)
    assert [(c.element, c.field) for c in changed.changes] == [("arm", "visual")]
    before, after = changed.changes[0].old, changed.changes[0].new
    assert before != after and "arm.stl" in before[0] and "content" in after[0]
    assert robodyn.diff(old, same, check=False).changes == []


def test_a_mesh_whose_bytes_changed_between_revisions_is_a_geometry_change(tmp_path,
                                                                           monkeypatch):
    """HEAD~1:robot.urdf against HEAD:robot.urdf where only meshes/arm.stl changed: each
    revision's own mesh is read, so the change is found."""
    repo = tmp_path / "repo"
    commit_files(repo, {"robot.urdf": MESH_URDF, "meshes/arm.stl": stl(0.1)}, "first")
    commit_files(repo, {"meshes/arm.stl": stl(0.3)}, "second")
    monkeypatch.chdir(repo)
    result = robodyn.diff("HEAD~1:robot.urdf", "HEAD:robot.urdf", check=False)
    assert [(c.element, c.field) for c in result.changes] == [("arm", "visual")]
    assert robodyn.diff("HEAD~1:robot.urdf", "HEAD~1:robot.urdf", check=False).changes == []
    working = robodyn.diff("HEAD:robot.urdf", "robot.urdf", check=False)
    assert working.changes == []  # the working tree is the last commit


@pytest.fixture
def broken(tmp_path, monkeypatch):
    """A folder (a git repository) with ir6, a non-robot, a failing xacro and a robot
    whose mesh is a folder."""
    commit_files(tmp_path, {"ir6.urdf": IR6}, "first")
    (tmp_path / "x.urdf").write_text("<html/>")
    (tmp_path / "bad.urdf.xacro").write_text(
        '<?xml version="1.0"?>\n<robot xmlns:xacro="http://www.ros.org/wiki/xacro" '
        'name="r"><xacro:include filename="nope.xacro"/><link name="a"/></robot>\n')
    (tmp_path / "mesh.urdf").write_text(IR6.replace(
        '<link name="base_link">',
        '<link name="base_link"><visual><geometry><mesh filename="meshes/base.stl"/>'
        '</geometry></visual>'))
    (tmp_path / "meshes" / "base.stl").mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("bad, words", [
    ("missing.urdf", "missing.urdf"),
    ("nosuch:ir6.urdf", "no revision 'nosuch'"),
    ("HEAD:missing.urdf", "no file 'missing.urdf'"),
    ("x.urdf", "<html>"),
    ("bad.urdf.xacro", "nope.xacro"),
    ("mesh.urdf", "base.stl"),
])
@pytest.mark.parametrize("side", ["OLD", "NEW"])
def test_a_side_that_does_not_load_is_one_error_naming_it(broken, bad, words, side):
    """Either side not loading: exit 3, one `Error:` line naming OLD or NEW, the file as
    typed (with the line it was refused at, if any) and why — not a finding introduced."""
    arguments = [bad, "ir6.urdf"] if side == "OLD" else ["ir6.urdf", bad]
    result = CliRunner().invoke(cli, ["diff", *arguments])
    assert result.exit_code == 3, result.output
    line = result.stderr.strip()
    assert len(line.splitlines()) == 1
    assert re.match(rf"Error: {side} {re.escape(bad)}(:\d+)?: ", line) and words in line


def test_two_robots_with_nothing_in_common_exit_3(broken):
    """Unrelated robots: exit 3 naming both sides."""
    result = CliRunner().invoke(cli, ["diff", "pendulum", "ir6.urdf"])
    assert result.exit_code == 3
    assert "OLD pendulum and NEW ir6.urdf have no link or joint in common" in result.stderr


def test_the_api_names_the_side_too(broken):
    """robodyn.diff raises an InputError whose message starts with the side."""
    with pytest.raises(InputError, match=r"^NEW x\.urdf:1: the root element is <html>"):
        robodyn.diff("ir6.urdf", "x.urdf", check=False)


def configuration(model: pin.Model, angles: np.ndarray) -> np.ndarray:
    """Pinocchio's q of joint angles (a continuous joint as cos, sin)."""
    values: list[float] = []
    for joint, angle in zip(list(model.joints)[1:], angles, strict=True):
        values += [np.cos(angle), np.sin(angle)] if joint.nq == 2 else [angle]
    return np.array(values)


def test_the_worst_delta_g_of_a_long_chain_beats_5000_random_poses(tmp_path):
    """On the benchmark's 30-link chain (one link twice as heavy), each joint's worst |Δg|
    is at least the largest over 5,000 random poses (Pinocchio), and happens there."""
    chain = benchmark("diff").chain

    (tmp_path / "old.urdf").write_text(chain())
    (tmp_path / "new.urdf").write_text(chain(12))
    result = robodyn.diff(str(tmp_path / "old.urdf"), str(tmp_path / "new.urdf"), check=False)
    old, new = pin.buildModelFromXML(chain()), pin.buildModelFromXML(chain(12))
    od, nd = old.createData(), new.createData()
    poses = np.random.default_rng(11).uniform(-2.0, 2.0, (5000, new.nq))
    deltas = np.array([pin.computeGeneralizedGravity(new, nd, q)
                       - pin.computeGeneralizedGravity(old, od, q) for q in poses])
    for j, worst in enumerate(result.gravity["worst"]):
        assert abs(worst.delta) >= np.abs(deltas[:, j]).max() - 1e-9
        at = np.asarray(worst.q)
        delta = (pin.computeGeneralizedGravity(new, nd, configuration(new, at))
                 - pin.computeGeneralizedGravity(old, od, configuration(old, at)))[j]
        assert delta == pytest.approx(worst.delta, abs=1e-9)


@pytest.mark.parametrize(("settings", "message"), [
    ({"samples": "64"}, "--samples: expected a whole number from 16 to 100000, got '64'"),
    ({"samples": 4}, "--samples: expected a whole number from 16 to 100000, got 4"),
    ({"seed": -1}, "--seed: expected a whole number from 0 to 4294967295, got -1"),
    ({"fail_on": "bogus"}, "--fail-on: 'bogus' is not a severity"),
])
def test_the_apis_settings_are_checked_as_the_command_lines(settings, message):
    """diff(samples="64") raised NumPy's TypeError deep in the sampler, and a fail_on
    that is no severity was only found at exit_code(): each is an InputError at once,
    in the command line's bounds."""
    from robodyn.calc.diff import diff

    with pytest.raises(InputError, match=f"^{re.escape(message)}"):
        diff("ir6", "ir6", **settings)
