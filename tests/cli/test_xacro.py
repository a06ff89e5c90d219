"""xacro robots at the command line: every command takes them, with --xacro-arg and
--package-path, and gives the same numbers and findings as the URDF stock xacro expands."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import DATA, stock_xacro

IR6 = DATA / "xacro" / "ir6.urdf.xacro"
PACKAGE = DATA / "mesharm_description"
MESHARM = PACKAGE / "urdf" / "mesharm.urdf.xacro"
Q = "0, -60 deg, 90 deg, 10 deg, 20 deg, 30 deg"


def run(*args: str, code: int = 0):  # type: ignore[no-untyped-def]
    result = CliRunner().invoke(cli, [str(a) for a in args])
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def xacro_command(path: Path, output: Path, *args: str) -> Path:
    """The URDF the `xacro` command of the xacro package writes (a trusted file)."""
    command = shutil.which("xacro", path=str(Path(sys.executable).parent)) or "xacro"
    subprocess.run([command, str(path), "-o", str(output), *args], check=True)
    return output


def test_every_robot_command_takes_the_source_options():
    """Each command with a ROBOT argument has --xacro-arg and --package-path."""
    context = click.Context(cli)
    for name in cli.list_commands(context):
        command = cli.get_command(context, name)
        params = {p.name for p in command.params}
        if params & {"robot", "robots"}:
            assert {"xacro_args", "package_paths"} <= params, name


@pytest.mark.parametrize("args", [
    ["inverse", "--q", Q, "--qd", "1 1 1 1 1 1", "--qdd", "1 0 1 0 1 0", "--terms"],
    ["forward", "--q", Q, "--tau", "1 2 3 1 2 3"],
    ["gravity", "--q", Q, "--payload", "2 kg"],
    ["wrench", "--q", Q, "--frame", "tool0", "--force", "0 0 -50"],
    ["joints"],
])
def test_xacro_robot_gives_the_numbers_of_its_expansion(tmp_path, args):
    """ir6.urdf.xacro and the URDF stock xacro makes of it compute the same numbers."""
    urdf = xacro_command(IR6, tmp_path / "ir6.urdf")
    ours = json.loads(run(args[0], IR6, *args[1:], "--format", "json").stdout)
    theirs = json.loads(run(args[0], urdf, *args[1:], "--format", "json").stdout)
    for data in (ours, theirs):
        data.pop("inputs", None)
        data.pop("robot", None)
    assert ours == theirs


def test_xacro_arguments_reach_every_command(tmp_path):
    """--xacro-arg prefix:=left_ renames the joints the vectors follow and the frames."""
    data = json.loads(run("wrench", IR6, "--xacro-arg", "prefix:=left_", "--q", Q, "--frame",
                          "left_tool0", "--force", "0 0 -50", "--format", "json").stdout)
    assert data["joints"][0] == "left_shoulder_pan"
    urdf = xacro_command(IR6, tmp_path / "left.urdf", "prefix:=left_")
    theirs = json.loads(run("wrench", urdf, "--q", Q, "--frame", "left_tool0", "--force",
                            "0 0 -50", "--format", "json").stdout)
    assert data["tau"] == theirs["tau"]


@pytest.mark.parametrize("defect", ["none", "com_off", "swapped_axes", "about_origin",
                                    "wrong_body", "mm_no_scale", "thousand"])
def test_xacro_robot_gets_the_findings_of_its_expansion(tmp_path, defect):
    """check finds the same things in mesharm.urdf.xacro as in its stock expansion (placed
    in a copy of the package, so that its meshes resolve alike); only the lines differ."""
    copy = shutil.copytree(PACKAGE, tmp_path / "mesharm_description")
    urdf = copy / "urdf" / "mesharm.urdf"
    urdf.write_text(stock_xacro(copy / "urdf" / "mesharm.urdf.xacro",
                                {"mesharm_description": copy}, defect=defect))
    ours = json.loads(run("check", MESHARM, "--xacro-arg", f"defect:={defect}", "--format",
                          "json", "--fail-on", "never").stdout)
    theirs = json.loads(run("check", urdf, "--format", "json", "--fail-on", "never").stdout)
    assert [(f["rule"], f["severity"], f["subject"], f["message"]) for f in ours["findings"]] \
        == [(f["rule"], f["severity"], f["subject"], f["message"]) for f in theirs["findings"]]
    assert ours["summary"]["warning"] == (defect != "none")
    assert all(f["line_kind"] == "xacro-source" for f in ours["findings"])
    assert all(f["line_kind"] == "urdf" for f in theirs["findings"])


def test_check_json_says_where_in_the_xacro_source(tmp_path):
    """JSON findings of a xacro file name the included file, the line kind, the calls."""
    out = run("check", MESHARM, "--xacro-arg", "defect:=com_off", "--format", "json",
              code=0).stdout
    (finding,) = json.loads(out)["findings"]
    assert Path(finding["file"]).name == "parts.xacro" and finding["line_kind"] == "xacro-source"
    assert [c["macro"] for c in finding["calls"]] == ["cylinder_inertial", "mesh_link"]
    github = run("check", MESHARM, "--xacro-arg", "defect:=com_off", "--format", "github").stdout
    assert f"file={PACKAGE / 'urdf' / 'parts.xacro'},line={finding['line']}," in github


def test_xacro_errors_are_one_line_exit_3():
    """A xacro file that cannot be expanded: exit 3, one Error line at file:line."""
    result = run("gravity", DATA / "xacro/broken/undefined_property.urdf.xacro", "--q", "0",
                 code=3)
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("Error: ") and "undefined_property.urdf.xacro:4: undefined" in line


def test_bad_source_options(tmp_path):
    """A malformed option is a usage error (2); a missing package folder an input error (3)."""
    assert "expected NAME:=VALUE" in run("joints", IR6, "--xacro-arg", "prefix=a", code=2).stderr
    assert "expected NAME=DIR" in run("joints", IR6, "--package-path", "pkg", code=2).stderr
    result = run("joints", IR6, "--package-path", f"pkg={tmp_path / 'none'}", code=3)
    assert "is not a folder" in result.stderr


def test_package_path_and_ros_package_path_find_other_packages(tmp_path, monkeypatch):
    """A robot that includes another package finds it by --package-path or ROS_PACKAGE_PATH."""
    robot = tmp_path / "cell.urdf.xacro"
    robot.write_text('<robot name="cell" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                     '<xacro:include filename="$(find ir6_pkg)/ir6.urdf.xacro"/></robot>')
    pkg = shutil.copytree(DATA / "xacro", tmp_path / "src" / "ir6_pkg")
    (pkg / "package.xml").write_text("<package><name>ir6_pkg</name></package>")
    assert "not found" in run("joints", robot, code=3).stderr
    assert "shoulder_pan" in run("joints", robot, "--package-path", f"ir6_pkg={pkg}").stdout
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "src"))
    assert "shoulder_pan" in run("joints", robot).stdout


def test_check_folder_takes_xacro_files_and_skips_their_generated_urdf(tmp_path):
    """In a folder, ir6.urdf.xacro is checked, the ir6.urdf xacro generated from it is not,
    nor is a macro library; a URDF written by hand is."""
    from support import sample

    shutil.copy(IR6, tmp_path)
    shutil.copy(IR6.parent / "ir6_macros.xacro", tmp_path)
    xacro_command(IR6, tmp_path / "ir6.urdf")
    shutil.copy(sample("scara"), tmp_path / "scara.urdf")
    (tmp_path / "parts.urdf.xacro").write_text(
        '<robot xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<xacro:macro name="m"><link name="a"/></xacro:macro></robot>')
    out = json.loads(run("check", tmp_path, "--format", "json").stdout)
    assert out["summary"]["files"] == 2 and out["findings"] == []
    text = run("check", tmp_path).stdout.splitlines()
    assert str(tmp_path / "ir6.urdf.xacro") in text and str(tmp_path / "scara.urdf") in text


@pytest.mark.parametrize("args, absent", [
    (["gravity", "ir6", "--q", "0 0 0 0 0 0"], ["trimesh", "xacro", "yourdfpy"]),
    (["gravity", str(IR6), "--q", "0 0 0 0 0 0"], ["trimesh", "xacro", "yourdfpy"]),
    (["check", "ir6"], ["trimesh", "xacro", "scipy"]),
    (["check", str(MESHARM), "--select", "inertia,units,dynamics"], ["trimesh", "scipy"]),
])
def test_heavy_modules_stay_out_of_the_way(args, absent):
    """Calculations never import trimesh or xacro (xacro runs in the child); check never
    imports trimesh or scipy for STL, OBJ or COLLADA meshes."""
    code = ("import sys; from robodyn.cli import cli\n"
            f"try:\n    cli({args!r})\nexcept SystemExit:\n    pass\n"
            f"print(sorted(set({absent!r}) & {{m.split('.')[0] for m in sys.modules}}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"


def test_check_of_a_mesh_robot_reads_its_meshes_without_mesh_libraries():
    """The other side of the import test: mesh rules on mesharm read its four meshes (STL,
    OBJ, COLLADA) with robodyn's own readers; trimesh, pycollada and scipy stay out."""
    code = ("import sys; from robodyn.cli import cli\n"
            f"try:\n    cli(['check', {str(MESHARM)!r}])\nexcept SystemExit:\n    pass\n"
            "from robodyn.description.meshes import surface as meshes\n"
            "print(len(meshes._CACHE), sorted({'trimesh', 'collada', 'scipy'} & "
            "{m.split('.')[0] for m in sys.modules}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip().splitlines()[-1] == "4 []"
