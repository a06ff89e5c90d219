"""Mesh files: found only inside the allowed folders, read from bytes by robodyn's own
readers, refused when they are not what a mesh file should be."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robodyn.description.meshes.surface import MeshProblem, mesh_file, read_mesh
from robodyn.description.packages import PackageResolver, Sources

from support import DATA

MESHES = DATA / "mesharm_description" / "meshes"


@pytest.fixture
def package(tmp_path):  # type: ignore[no-untyped-def]
    """A package with a robot file and a meshes/ folder; its resolver."""
    root = tmp_path / "pkg"
    (root / "meshes").mkdir(parents=True)
    (root / "urdf").mkdir()
    (root / "package.xml").write_text("<package><name>pkg</name></package>")
    (root / "urdf/r.urdf").write_text('<robot name="r"><link name="a"/></robot>')
    return root, PackageResolver(root / "urdf/r.urdf", Sources())


@pytest.mark.parametrize("name, triangles", [("base.stl", 12), ("upper_arm.stl", 192),
                                             ("forearm.obj", 192), ("hand.dae", 12)])
def test_formats_read_as_closed_surfaces(name, triangles):
    """STL, OBJ and COLLADA each read as one closed surface of the file's triangles."""
    surface = read_mesh(MESHES / name, name)
    assert surface.closed and surface.triangles.shape == (triangles, 3, 3)
    assert len(surface.points) == (8 if triangles == 12 else 98)


def test_reads_cannot_be_changed():
    """The cached surface is read-only: no caller can change what the next one reads."""
    surface = read_mesh(MESHES / "hand.dae", "hand.dae")
    with pytest.raises(ValueError):
        surface.triangles[0, 0, 0] = 1.0
    with pytest.raises(ValueError):
        surface.points[0, 0] = 1.0
    assert read_mesh(MESHES / "hand.dae", "hand.dae").extents == pytest.approx(
        [0.08, 0.06, 0.04])


def test_collada_unit_is_applied(package):
    """<unit meter="0.001"> scales the mesh."""
    root, _ = package
    text = (MESHES / "hand.dae").read_text().replace("<asset>",
                                                     '<asset><unit meter="0.001"/>', 1)
    (root / "meshes/mm.dae").write_text(text)
    surface = read_mesh(root / "meshes/mm.dae", "mm.dae")
    assert surface.extents == pytest.approx([0.08e-3, 0.06e-3, 0.04e-3])
    assert np.ptp(surface.points, axis=0) == pytest.approx([0.08e-3, 0.06e-3, 0.04e-3])


@pytest.mark.parametrize("filename, rule, message", [
    ("package://pkg/meshes/none.stl", "S011", "does not exist"),
    ("package://other/m.stl", "S011", "package 'other' not found"),
    ("/etc/passwd", "S012", "outside the allowed folders"),
    ("package://pkg/../../x.stl", "S012", "points outside package 'pkg'"),
    ("package://pkg/meshes/folder.stl", "S012", "not a regular file"),
])
def test_unusable_mesh_files_are_problems(package, filename, rule, message):
    """Missing, unknown, outside or not a file: a problem with its rule, nothing read."""
    root, resolver = package
    (root / "meshes/folder.stl").mkdir()
    with pytest.raises(MeshProblem) as info:
        mesh_file(filename, resolver)
    assert info.value.rule == rule and message in info.value.message


@pytest.mark.parametrize("filename", [
    "package://pkg/meshes/loop.stl", "../meshes/loop.stl", "package://pkg/loops/a.stl",
    "package://pkg/meshes/twin_a.stl"])
def test_a_symlink_loop_is_a_mesh_finding(package, filename):
    """A mesh that is a symlink loop (itself, a pair, a looping folder): S011 naming the
    loop, not a RuntimeError of Path.resolve (exit 4)."""
    root, resolver = package
    (root / "meshes/loop.stl").symlink_to("loop.stl")
    (root / "meshes/twin_a.stl").symlink_to("twin_b.stl")
    (root / "meshes/twin_b.stl").symlink_to("twin_a.stl")
    (root / "loops").symlink_to("loops")
    with pytest.raises(MeshProblem) as info:
        mesh_file(filename, resolver)
    assert info.value.rule == "S011" and "symlink loop" in info.value.message


def test_package_and_robot_folders_that_loop_are_no_crash(tmp_path):
    """A package folder, a ROS_PACKAGE_PATH entry and the robot's own path that loop:
    package lookups answer (not found), never raise RuntimeError."""
    from robodyn.description.packages import ResolveError

    (tmp_path / "p").symlink_to("p")
    (tmp_path / "r.urdf").symlink_to("r.urdf")
    resolver = PackageResolver(tmp_path / "r.urdf", Sources(
        package_paths={"pkg": str(tmp_path / "p")}, ros_package_path=(str(tmp_path / "p"),)))
    with pytest.raises(ResolveError):
        resolver.find("other")
    with pytest.raises(MeshProblem) as info:
        mesh_file("package://pkg/m.stl", resolver)
    assert info.value.rule in ("S011", "S012")


@pytest.mark.parametrize("name, content, message", [
    ("robot.mesh", b"ogre", "cannot read .mesh files"),
    ("empty.obj", b"# nothing here\n", "holds no triangles"),
    ("entity.dae", b'<?xml version="1.0"?><!DOCTYPE c [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
                   b"<COLLADA/>", "declares entities"),
    ("broken.dae", b"<COLLADA><not closed", "cannot be read"),
])
def test_unreadable_meshes_are_s013(package, name, content, message):
    """Formats robodyn cannot read, files without triangles, COLLADA with entities."""
    root, resolver = package
    (root / "meshes" / name).write_bytes(content)
    with pytest.raises(MeshProblem) as info:
        read_mesh(mesh_file(f"package://pkg/meshes/{name}", resolver), name)
    assert info.value.rule == "S013" and message in info.value.message


def test_copies_of_a_mesh_are_parsed_once_and_a_changed_file_again(tmp_path):
    """Two files with the same bytes share one surface (parsed once); rewriting one with
    other bytes reads it anew."""
    import os

    from robodyn.description.meshes import surface as meshes

    meshes.clear_cache()
    triangle = ("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n")
    first, second = Path(tmp_path, "a.stl"), Path(tmp_path, "b.stl")
    first.write_text(triangle)
    second.write_text(triangle)
    assert meshes.read_mesh(first, "a.stl") is meshes.read_mesh(second, "b.stl")
    assert len(meshes._CACHE) == 1
    second.write_text(triangle.replace("vertex 0 1 0", "vertex 0 2 0"))
    os.utime(second, ns=(1, 1))  # another modification time, whatever the clock says
    changed = meshes.read_mesh(second, "b.stl")
    assert changed.triangles[0, 2, 1] == 2.0
    assert len(meshes._CACHE) == 2
    meshes.clear_cache()
