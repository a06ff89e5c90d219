"""Package folders without ROS: --package-path, ROS_PACKAGE_PATH, the file's own package,
and the containment of every path handed out."""

from __future__ import annotations

from pathlib import Path

import pytest

from robodyn.description.packages import PackageResolver, ResolveError, Sources, enclosing_package
from robodyn.errors import InputError


def _package(folder: Path, name: str) -> Path:
    folder.mkdir(parents=True)
    (folder / "package.xml").write_text(f"<package><name>{name}</name></package>")
    return folder


def _robot(folder: Path) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "r.urdf"
    path.write_text('<robot name="r"><link name="a"/></robot>')
    return path


def test_ros_package_path_by_folder_name_and_by_package_xml(tmp_path):
    """A package is D/NAME, or a folder below D whose package.xml names it."""
    _package(tmp_path / "src/group/robot_a", "robot_a")
    _package(tmp_path / "src/odd_folder", "robot_b")
    sources = Sources.of(environ={"ROS_PACKAGE_PATH": str(tmp_path / "src")})
    resolver = PackageResolver(_robot(tmp_path / "elsewhere"), sources)
    assert resolver.find("robot_a") == (tmp_path / "src/group/robot_a").resolve()
    assert resolver.find("robot_b") == (tmp_path / "src/odd_folder").resolve()
    with pytest.raises(ResolveError, match="package 'nope' not found"):
        resolver.find("nope")


def test_package_path_option_wins_and_ros_package_path_is_ordered(tmp_path):
    """--package-path beats ROS_PACKAGE_PATH, whose folders are searched in order."""
    first = _package(tmp_path / "a/robot", "robot")
    second = _package(tmp_path / "b/robot", "robot")
    environ = {"ROS_PACKAGE_PATH": f"{tmp_path / 'b'}:{tmp_path / 'a'}"}
    top = _robot(tmp_path / "x")
    assert PackageResolver(top, Sources.of(environ=environ)).find("robot") == second.resolve()
    chosen = Sources.of(package_paths={"robot": str(first)}, environ=environ)
    assert PackageResolver(top, chosen).find("robot") == first.resolve()


def test_ignore_markers_and_hidden_folders_are_not_crawled(tmp_path):
    """COLCON_IGNORE'd and hidden folders hold no packages (as rospkg's crawl)."""
    _package(tmp_path / "ws/.cache/robot", "robot")
    _package(tmp_path / "ws/build/robot", "robot")
    (tmp_path / "ws/build/COLCON_IGNORE").write_text("")
    sources = Sources.of(environ={"ROS_PACKAGE_PATH": str(tmp_path / "ws")})
    with pytest.raises(ResolveError):
        PackageResolver(_robot(tmp_path / "x"), sources).find("robot")


def test_own_package_is_found_by_name_and_by_folder(tmp_path):
    """The file's package is found under its package.xml name and its folder name."""
    package = _package(tmp_path / "example-robot-data", "example_robot_descriptions")
    resolver = PackageResolver(_robot(package / "robots/arm/urdf"), Sources())
    assert resolver.find("example_robot_descriptions") == package.resolve()
    assert resolver.find("example-robot-data") == package.resolve()
    assert resolver.find("arm") == (package / "robots/arm").resolve()  # an ancestor inside it
    assert enclosing_package(package / "robots/x.urdf") == ("example_robot_descriptions",
                                                           package.resolve())


def test_uri_forms_resolve(tmp_path):
    """package://, package:/// (talos), file://, relative and absolute paths."""
    package = _package(tmp_path / "pkg", "pkg")
    mesh = package / "meshes/m.stl"
    mesh.parent.mkdir()
    mesh.write_text("solid")
    resolver = PackageResolver(_robot(package / "urdf"), Sources())
    for uri in ("package://pkg/meshes/m.stl", "package:///pkg/meshes/m.stl",
                f"file://{mesh}", str(mesh), "../meshes/m.stl"):
        assert resolver.resolve_uri(uri) == mesh.resolve()


@pytest.mark.parametrize("uri, message", [
    ("package://pkg/../../outside.stl", "points outside package 'pkg'"),
    ("/etc/passwd", "outside the allowed folders"),
    ("../../outside.stl", "outside the allowed folders"),
    ("$(find pkg)/m.stl", "unexpanded xacro substitution"),
    ("model://pkg/m.stl", "unsupported URI scheme"),
    ("package://nope/m.stl", "package 'nope' not found"),
])
def test_uris_that_leave_the_allowed_folders_are_refused(tmp_path, uri, message):
    """Nothing outside the package paths is handed out; refusals say so."""
    package = _package(tmp_path / "pkg", "pkg")
    (tmp_path / "outside.stl").write_text("solid")
    resolver = PackageResolver(_robot(package / "urdf"), Sources())
    with pytest.raises(ResolveError, match=message.replace("(", r"\(").replace("$", r"\$")):
        resolver.resolve_uri(uri)


def test_symlinks_are_resolved_before_the_containment_test(tmp_path):
    """A link inside a package pointing at /etc is outside."""
    package = _package(tmp_path / "pkg", "pkg")
    (package / "escape").symlink_to("/etc")
    resolver = PackageResolver(_robot(package / "urdf"), Sources())
    with pytest.raises(ResolveError) as info:
        resolver.resolve_uri("package://pkg/escape/passwd")
    assert info.value.refused


def test_package_path_option_is_checked(tmp_path):
    """A bad --package-path is an input error naming it."""
    with pytest.raises(InputError, match="is not a folder"):
        Sources.of(package_paths={"robot": str(tmp_path / "missing")})
    with pytest.raises(InputError, match="is not a package name"):
        Sources.of(package_paths={"../x": str(tmp_path)})
