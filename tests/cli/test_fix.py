"""robodyn fix through the CLI: diff, --output, --in-place, exit codes, refusals."""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
from pathlib import Path

import pytest
from click.testing import CliRunner

from robodyn.cli import cli
from robodyn.description.samples import samples_dir

from support import changed_values


@pytest.fixture
def defective(tmp_path):
    """ir6 with a mass in grams (fixable) and a third-short tensor (an error fix leaves)."""
    text = (samples_dir() / "ir6.urdf").read_text()
    text = text.replace('izz="0.012705"', 'izz="0.4"').replace('<mass value="2.3"/>',
                                                                '<mass value="2300"/>')
    path = tmp_path / "bad_arm.urdf"
    path.write_text(text)
    return path


@pytest.fixture
def grams(tmp_path):
    """ir6 with only a mass in grams: everything is fixable."""
    path = tmp_path / "grams.urdf"
    path.write_text((samples_dir() / "ir6.urdf").read_text().replace(
        '<mass value="2.3"/>', '<mass value="2300"/>'))
    return path


def fix(*args: str):
    return CliRunner().invoke(cli, ["fix", *args], catch_exceptions=False)


def test_default_is_a_diff_on_stdout_and_the_report_on_stderr(defective):
    """Without options: the unified diff on stdout, each change and refusal on stderr,
    the input untouched."""
    before = defective.read_bytes()
    result = fix(str(defective))
    assert result.exit_code == 1  # the I003 error remains
    assert result.stdout.startswith(f"--- {defective}\n+++ {defective}\n@@ ")
    assert '-      <mass value="2300"/>\n+      <mass value="2.3"/>\n' in result.stdout
    assert "U002 mass-reads-as-grams at link 'forearm_link'" in result.stderr
    assert "line 43: <mass value> 2300 → 2.3" in result.stderr
    assert "not fixed: I003 triangle-inequality at link 'upper_arm_link'" in result.stderr
    assert defective.read_bytes() == before


def test_the_diff_applies_with_patch_to_the_corrected_file(defective, tmp_path):
    """`patch` applies the diff and gives exactly what --output writes."""
    if shutil.which("patch") is None:
        pytest.skip("the patch program is not installed")
    diff = fix(str(defective)).stdout
    assert fix(str(defective), "-o", str(tmp_path / "fixed.urdf")).exit_code == 1
    copy = tmp_path / "copy.urdf"
    shutil.copy(defective, copy)
    subprocess.run(["patch", "-s", str(copy)], input=diff.encode(), check=True)
    assert copy.read_bytes() == (tmp_path / "fixed.urdf").read_bytes()


def test_output_writes_the_corrected_file_and_check_passes_it(grams, tmp_path):
    """--output: only the mass value changes, check finds nothing, exit 0."""
    out = tmp_path / "fixed.urdf"
    result = fix(str(grams), "--output", str(out))
    assert result.exit_code == 0 and result.stdout == ""
    assert changed_values(grams.read_text(), out.read_text()) == [("value", "2300", "2.3")]
    checked = CliRunner().invoke(cli, ["check", str(out), "--fail-on", "warning"])
    assert checked.exit_code == 0, checked.output


def test_output_dash_writes_the_corrected_bytes_to_stdout(grams):
    """-o -: the corrected URDF itself on stdout."""
    result = fix(str(grams), "-o", "-")
    assert result.stdout_bytes == grams.read_bytes().replace(b'"2300"', b'"2.3"')


def test_output_over_the_input_is_refused(grams):
    """--output naming the input is an input error; the file is untouched."""
    before = grams.read_bytes()
    result = fix(str(grams), "-o", str(grams))
    assert result.exit_code == 3 and "never writes over its inputs" in result.stderr
    assert grams.read_bytes() == before


@pytest.mark.parametrize("name", ["fixed.json", "fixed.xlsx", "fixed.urdf.xacro", "fixed"])
def test_output_not_named_as_a_urdf_is_a_usage_error(grams, tmp_path, name):
    """-o naming a file that is not a .urdf or .xml (x.json, x.xlsx): exit 2 before any
    work, nothing written (it got the URDF's bytes under a name saying JSON)."""
    result = fix(str(grams), "-o", str(tmp_path / name))
    assert result.exit_code == 2, result.output
    assert f"--output {tmp_path / name}: the corrected URDF is written to a .urdf or .xml" \
        in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grams.urdf"]


def test_in_place_rewrites_atomically_keeping_the_mode(grams):
    """--in-place: the file is corrected, keeps its permissions, no temporary is left."""
    os.chmod(grams, 0o640)
    result = fix(str(grams), "--in-place")
    assert result.exit_code == 0 and result.stdout == ""
    assert b'<mass value="2.3"/>' in grams.read_bytes()
    assert stat.S_IMODE(os.stat(grams).st_mode) == 0o640
    assert sorted(p.name for p in grams.parent.iterdir()) == ["grams.urdf"]


def test_in_place_with_nothing_to_fix_does_not_touch_the_file(tmp_path):
    """A clean file is not rewritten (its modification time stays)."""
    path = tmp_path / "clean.urdf"
    shutil.copy(samples_dir() / "ir6.urdf", path)
    os.utime(path, (1_000_000_000, 1_000_000_000))
    result = fix(str(path), "--in-place")
    assert result.exit_code == 0 and "nothing to fix" in result.stderr
    assert os.stat(path).st_mtime == 1_000_000_000


def test_in_place_on_a_bundled_robot_is_refused():
    """A bundled robot is part of robodyn: --in-place is refused with a hint."""
    result = fix("ir6", "--in-place")
    assert result.exit_code == 3 and "bundled robot" in result.stderr


@pytest.mark.parametrize("options", [["--diff", "-o", "x.urdf"], ["--diff", "--in-place"],
                                     ["-o", "x.urdf", "--in-place"]])
def test_output_modes_exclude_each_other(grams, options):
    """--diff, --output and --in-place are exclusive: a usage error."""
    result = fix(str(grams), *options)
    assert result.exit_code == 2 and "exclude each other" in result.stderr


@pytest.mark.parametrize("fail_on, code", [("error", 1), ("warning", 1), ("never", 0)])
def test_fail_on_judges_what_remains(defective, fail_on, code):
    """The exit code follows the findings left in the corrected file, as check's does."""
    assert fix(str(defective), "--fail-on", fail_on).exit_code == code


def test_configuration_is_honoured(grams, tmp_path):
    """[tool.robodyn] ignore = ["U002"]: nothing to fix; --no-config fixes it."""
    (tmp_path / "pyproject.toml").write_text('[tool.robodyn]\nignore = ["U002"]\n')
    os.chdir(tmp_path)
    assert "nothing to fix" in fix(str(grams)).stderr
    assert fix(str(grams), "--no-config").stdout != ""


@pytest.mark.parametrize("content, message", [
    ("<robot name='a'><link name='a'></robot>", "malformed XML"),
    ('<robot name="a" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property '
     'name="m" value="1"/><link name="a"/></robot>', "xacro"),
])
def test_unloadable_files_are_input_errors(tmp_path, content, message):
    """A file fix cannot load: exit 3, one line naming the problem."""
    path = tmp_path / "bad.urdf"
    path.write_text(content)
    result = fix(str(path))
    assert result.exit_code == 3 and message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_missing_file_is_an_input_error(tmp_path):
    """A path that does not exist: exit 3."""
    result = fix(str(Path(tmp_path) / "nope.urdf"))
    assert result.exit_code == 3 and "no such file" in result.stderr


def test_package_path_finds_the_meshes_of_from_meshes(tmp_path):
    """--package-path reaches fix as it reaches check: a package:// mesh outside the
    file's own package is read, not refused as "package not found (give --package-path)"."""
    package = tmp_path / "parts"
    (package / "meshes").mkdir(parents=True)
    (package / "package.xml").write_text("<package><name>parts</name></package>")
    side = 0.1  # a 0.1 m cube of 1 kg: side² / 6 = 0.00166667 kg·m² about each axis
    box = __import__("trimesh").creation.box(extents=(side, side, side))
    box.export(package / "meshes" / "cube.stl")
    urdf = tmp_path / "robot" / "cube.urdf"
    urdf.parent.mkdir()
    urdf.write_text(
        '<robot name="c"><link name="base"/>'
        '<joint name="j" type="revolute"><parent link="base"/><child link="cube"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        '<link name="cube"><inertial><mass value="1"/>'
        '<inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>'
        '<collision><geometry><mesh filename="package://parts/meshes/cube.stl"/></geometry>'
        '</collision></link></robot>')
    env = {k: v for k, v in os.environ.items() if k != "ROS_PACKAGE_PATH"}
    result = CliRunner().invoke(cli, ["fix", str(urdf), "--from-meshes", "--package-path",
                                      f"parts={package}", "-o", str(tmp_path / "out.urdf")],
                                env=env)
    assert "not found" not in result.output, result.output
    written = (tmp_path / "out.urdf").read_text()
    assert changed_values(urdf.read_text(), written) == [
        (name, "0.002", "0.00166667") for name in ("ixx", "iyy", "izz")]


def test_diff_of_a_latin1_file_is_in_its_encoding(tmp_path):
    """A file declared ISO-8859-1 gets its diff in ISO-8859-1: the lines are the file's
    bytes, so `patch` applies it (in UTF-8 the context line "Käfer" would not match)."""
    text = (samples_dir() / "ir6.urdf").read_text().replace(
        '<mass value="2.3"/>', '<!-- gewogen: 2,3 kg (Käfer) -->\n      <mass value="2300"/>')
    text = text.replace('<?xml version="1.0"?>',
                        '<?xml version="1.0" encoding="ISO-8859-1"?>')
    assert 'encoding="ISO-8859-1"' in text
    path = tmp_path / "latin.urdf"
    path.write_bytes(text.encode("latin-1"))
    result = CliRunner().invoke(cli, ["fix", str(path)])
    lines = result.stdout_bytes.split(b"\n")
    assert "      <!-- gewogen: 2,3 kg (Käfer) -->".encode("latin-1") in [
        line[1:] for line in lines]
    assert b'-      <mass value="2300"/>' in lines and b'+      <mass value="2.3"/>' in lines
