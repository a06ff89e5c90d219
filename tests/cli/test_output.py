"""Outputs: never over a file the run read, only in a format robodyn can write."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import DATA

XACRO = "m/urdf/mesharm.urdf.xacro"


def invoke(*args: str):
    return CliRunner().invoke(cli, list(args))


def tree(folder: Path) -> dict[str, bytes]:
    """Every file below a folder with its bytes."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*")
            if p.is_file()}


@pytest.fixture
def mesharm(tmp_path, monkeypatch):
    """A copy of the mesh arm package in m/, the working folder at tmp_path."""
    shutil.copytree(DATA / "mesharm_description", tmp_path / "m")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def refused(result) -> str:
    """The one `Error:` line of an output refused as an input (exit 3)."""
    assert result.exit_code == 3, (result.exit_code, result.output)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: "), result.stderr
    assert "robodyn never writes over its inputs" in lines[0], lines[0]
    return lines[0]


INCLUDED = ["m/urdf/parts.xacro", "m/config/links.yaml", "m/meshes/forearm.obj"]


@pytest.mark.parametrize("target", INCLUDED)
@pytest.mark.parametrize("command", [
    ["check", XACRO, "--format", "json", "-o", "{t}"],
    ["gravity", XACRO, "--q", "0 0 0", "--format", "json", "-o", "{t}"],
    ["simulate", XACRO, "--q0", "0 0 0", "--duration", "0.01", "--dt", "0.005", "-o",
     "run.csv", "--summary", "{t}", "--format", "json"],
])
def test_no_output_replaces_a_file_the_expansion_or_check_read(mesharm, command, target):
    """-o / --summary naming a xacro include, a load_yaml file or a mesh: refused, exit 3,
    and nothing at all is written (not the run either)."""
    if command[0] != "check" and target.endswith(".obj"):
        pytest.skip("only check reads the meshes")
    before = tree(mesharm)
    refused(invoke(*[a.format(t=target) for a in command]))
    assert tree(mesharm) == before


@pytest.mark.parametrize("link", ["symlink", "hardlink"])
def test_an_output_linked_to_a_mesh_is_refused(mesharm, link):
    """A symlink or hard link to a mesh the check read, as -o: refused, the mesh kept."""
    mesh = mesharm / "m/meshes/hand.dae"
    (os.symlink if link == "symlink" else os.link)(mesh, mesharm / "out.json")
    before = mesh.read_bytes()
    result = invoke("check", XACRO, "-o", "out.json")
    assert result.exit_code == 3 and result.stderr.startswith("Error: out.json: the output ")
    assert mesh.read_bytes() == before


def test_a_mesh_read_in_a_worker_process_is_protected(mesharm):
    """check -j 2 over two robots: a mesh the second one's worker read is an input too."""
    shutil.copytree(mesharm / "m", mesharm / "n")
    before = tree(mesharm)
    refused(invoke("check", XACRO, "n/urdf/mesharm.urdf.xacro", "-j", "2", "-o",
                   "n/meshes/base.stl", "--format", "json"))
    assert tree(mesharm) == before


def test_report_never_writes_through_a_link_to_an_include(mesharm):
    """report -o r.md, r.md a symlink to an included xacro file: refused, nothing written."""
    os.symlink(mesharm / "m/urdf/parts.xacro", mesharm / "r.md")
    before = tree(mesharm / "m")
    refused(invoke("report", XACRO, "-o", "r.md"))
    assert tree(mesharm / "m") == before and not (mesharm / "r-plots").exists()


def test_fix_in_place_writes_the_urdf_and_never_another_input(tmp_path, monkeypatch):
    """fix --in-place corrects the URDF itself; fix -o naming it stays refused."""
    monkeypatch.chdir(tmp_path)
    shutil.copy(DATA / "bad_arm.urdf", "arm.urdf")
    original = Path("arm.urdf").read_bytes()
    refused(invoke("fix", "arm.urdf", "-o", "arm.urdf"))
    assert Path("arm.urdf").read_bytes() == original
    assert invoke("fix", "arm.urdf", "--in-place").exit_code in (0, 1)
    assert Path("arm.urdf").read_bytes() != original


def test_inputs_of_an_earlier_command_are_not_inputs_of_the_next(tmp_path, monkeypatch):
    """The files read are those of this run: a file read by one command may be the
    output of the next (in one process, as with the API or a test runner)."""
    monkeypatch.chdir(tmp_path)
    shutil.copy(DATA / "bad_arm.urdf", "arm.urdf")
    assert invoke("check", "arm.urdf", "-o", "out.json").exit_code in (0, 1)
    assert invoke("check", "out.json", "--fail-on", "never", "-o", "r.json").exit_code == 0
    assert invoke("gravity", "pendulum", "--q", "0", "-o", "arm.urdf.json").exit_code == 0
    shutil.copy(DATA / "bad_arm.urdf", "b.urdf")
    assert invoke("gravity", "pendulum", "--q", "0", "--format", "json",
                  "-o", "out.json").exit_code == 0


# ------------------------------------------------------------------ formats by suffix

@pytest.mark.parametrize("command", [
    ["gravity", "pendulum", "--q", "0", "-o", "x.xlsx"],
    ["check", "pendulum", "-o", "x.xlsx"],
    ["simulate", "pendulum", "--q0", "0", "--duration", "0.01", "--dt", "0.005",
     "-o", "run.csv", "--summary", "x.xlsx"],
])
def test_a_suffix_robodyn_cannot_write_is_refused(tmp_path, monkeypatch, command):
    """-o x.xlsx: a usage error listing the formats and their suffixes; nothing written."""
    monkeypatch.chdir(tmp_path)
    result = invoke(*command)
    assert result.exit_code == 2, result.output
    assert "robodyn writes no '.xlsx' files" in result.stderr
    assert "json (.json)" in result.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", [
    ["inverse", "pendulum", "--trajectory", str(DATA / "swing.csv"), "-o", "summary.json"],
    ["simulate", "pendulum", "--q0", "0", "--duration", "0.01", "--dt", "0.005",
     "-o", "summary.md"],
])
def test_a_run_output_named_like_a_summary_points_at_summary(tmp_path, monkeypatch, command):
    """-o summary.json of a run: one Error line (exit 3) saying to use --summary; nothing
    written."""
    monkeypatch.chdir(tmp_path)
    result = invoke(*command)
    assert result.exit_code == 3, result.output
    assert len(result.stderr.strip().splitlines()) == 1
    assert f"--summary {command[-1]}" in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_explicit_format_and_plain_names_still_write(tmp_path, monkeypatch):
    """--format json -o x.log, -o x (no suffix) and check -o x.txt write their format."""
    import json

    monkeypatch.chdir(tmp_path)
    assert invoke("gravity", "pendulum", "--q", "0", "--format", "json",
                  "-o", "x.log").exit_code == 0
    assert json.loads(Path("x.log").read_text())["command"] == "gravity"
    assert invoke("gravity", "pendulum", "--q", "0", "-o", "x").exit_code == 0
    assert "robodyn gravity" in Path("x").read_text()
    assert invoke("check", "pendulum", "-o", "x.txt").exit_code == 0
    assert "checked 1 file" in Path("x.txt").read_text()


@pytest.mark.parametrize("command", [
    ["simulate", "pendulum", "--q0", "0.5", "--duration", "0.01", "--dt", "0.005"],
    ["inverse", "pendulum", "--trajectory", str(DATA / "swing.csv")],
])
def test_a_run_and_its_summary_may_not_both_go_to_stdout(tmp_path, monkeypatch, command):
    """-o - --summary -: the run's CSV and the summary would be one stream on stdout that
    no reader can split (a table after the CSV's rows); a usage error before the run,
    nothing on stdout. Either alone still goes to stdout (the summary then to stderr)."""
    monkeypatch.chdir(tmp_path)
    result = invoke(*command, "-o", "-", "--summary", "-")
    assert result.exit_code == 2, result.output
    assert "--output - and --summary - both write to stdout" in result.stderr
    assert result.stdout == ""
    alone = invoke(*command, "-o", "-")
    assert alone.exit_code == 0 and alone.stdout.startswith('"t",')
