"""robodyn check through the CLI: exit codes, every format, configuration discovery."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest
from click.testing import CliRunner

from robodyn.cli import cli
from robodyn.description.samples import samples_dir

from support import DATA

EVIL_NAME = '<script>alert("x")</script>'


@pytest.fixture
def defective(tmp_path):
    """A copy of ir6 with a triangle violation (error) and a mass in grams (warning)."""
    text = (samples_dir() / "ir6.urdf").read_text()
    text = text.replace('izz="0.012705"', 'izz="0.4"').replace('<mass value="2.3"/>',
                                                                '<mass value="2300"/>')
    path = tmp_path / "bad_arm.urdf"
    path.write_text(text)
    return str(path)


def check(*args: str):
    return CliRunner().invoke(cli, ["check", *args], catch_exceptions=False)


def test_clean_robots_exit_0():
    """The sample robots pass with --fail-on warning."""
    result = check(str(samples_dir()), "--fail-on", "warning")
    assert result.exit_code == 0, result.output
    assert "checked 5 files: 0 errors, 0 warnings" in result.stdout


@pytest.mark.parametrize("fail_on, code", [("error", 1), ("warning", 1), ("never", 0)])
def test_fail_on_sets_the_exit_code(defective, fail_on, code):
    """An error finding fails --fail-on error and warning; never always exits 0."""
    assert check(defective, "--fail-on", fail_on).exit_code == code


def test_warnings_alone_fail_only_fail_on_warning(tmp_path):
    """A file with only warnings: exit 0 on error, 1 on warning."""
    text = (samples_dir() / "ir6.urdf").read_text().replace('<mass value="2.3"/>',
                                                            '<mass value="2300"/>')
    path = tmp_path / "grams.urdf"
    path.write_text(text)
    assert check(str(path)).exit_code == 0
    assert check(str(path), "--fail-on", "warning").exit_code == 1


def test_json_has_the_contract_shape(defective):
    """JSON: findings with path, rule, severity, subject, message, hint, line (and where
    the line is: file, line_kind, calls); summary."""
    data = json.loads(check(defective, "--format", "json").stdout)
    keys = {"path", "rule", "severity", "subject", "message", "hint", "line", "file",
            "line_kind", "calls"}
    assert all(set(f) == keys for f in data["findings"])
    assert {(f["file"], f["line_kind"]) for f in data["findings"] if f["line"]} == {
        (defective, "urdf")}
    rules = {(f["rule"], f["severity"], f["subject"]) for f in data["findings"]}
    assert ("I003", "error", "upper_arm_link") in rules
    assert ("U002", "warning", "forearm_link") in rules
    assert data["summary"]["files"] == 1 and data["summary"]["error"] >= 1


def test_github_annotations(defective):
    """github: workflow commands with file, line and title; properties escaped."""
    lines = check(defective, "--format", "github").stdout.splitlines()
    triangle = next(line for line in lines if "I003" in line)
    assert triangle.startswith(f"::error file={defective},line=")
    assert ",title=I003 triangle-inequality::" in triangle
    assert any(line.startswith("::warning ") and "U002" in line for line in lines)


def test_sarif_is_2_1_0_with_rules_and_locations(defective):
    """sarif: version 2.1.0, every rule described, results with ruleId, level, region."""
    data = json.loads(check(defective, "--format", "sarif").stdout)
    assert data["version"] == "2.1.0" and "sarif-2.1.0" in data["$schema"]
    run = data["runs"][0]
    rules = run["tool"]["driver"]["rules"]
    result = next(r for r in run["results"] if r["ruleId"] == "I003")
    assert rules[result["ruleIndex"]]["id"] == "I003"
    assert result["level"] == "error"
    location = result["locations"][0]["physicalLocation"]
    assert location["region"]["startLine"] > 0
    assert location["artifactLocation"]["uri"].endswith("bad_arm.urdf")


def test_junit_counts_failures(defective):
    """junit: one failing test case per finding at or above --fail-on."""
    root = ET.fromstring(check(defective, "--format", "junit").stdout)
    errors = json.loads(check(defective, "--format", "json").stdout)["summary"]["error"]
    assert root.tag == "testsuites" and int(root.get("failures")) == errors
    root = ET.fromstring(check(str(samples_dir() / "ir6.urdf"), "--format", "junit").stdout)
    assert root.get("failures") == "0" and root.get("tests") == "1"


def test_markdown_is_the_report(defective):
    """md: the robot's report (verdict, then a row per finding with its hint)."""
    text = check(defective, "--format", "md").stdout
    assert text.startswith("# robodyn report: ir6") and "> **ERRORS: 1 error" in text
    rows = [line for line in text.splitlines() if "| I003 triangle-inequality |" in line]
    assert len(rows) == 1 and rows[0].startswith("| error | I003 triangle-inequality | "
                                                 "upper_arm_link |")
    assert "recompute the tensor" in rows[0]


def _evil_urdf(tmp_path):
    """ir6 with a link named like a script tag, and a defect on it."""
    text = (samples_dir() / "ir6.urdf").read_text()
    text = text.replace('"forearm_link"', '"&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;"')
    text = text.replace('<mass value="2.3"/>', '<mass value="2300"/>')
    path = tmp_path / "evil.urdf"
    path.write_text(text)
    return path


def test_html_escapes_everything_from_the_file(tmp_path):
    """html: a link named <script>…</script> appears as text, never as markup."""
    html = check(str(_evil_urdf(tmp_path)), "--format", "html").stdout
    assert EVIL_NAME not in html and "&lt;script&gt;" in html
    assert html.count("<script") == 0


def test_html_in_a_real_browser(tmp_path):
    """Headless Chromium renders the page: the evil name is text and no script ran."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        if os.environ.get("CI"):
            pytest.fail("CI must install Debian's chromium (see .ci/run)")
        pytest.skip("headless Chromium is not installed here (CI installs it)")
    page = tmp_path / "report.html"
    assert check(str(_evil_urdf(tmp_path)), "--format", "html", "--output",
                 str(page)).exit_code == 0
    profile = tmp_path / "profile"
    dom = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={profile}", "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=120, check=True).stdout
    assert "<script" not in dom.lower()
    assert "&lt;script&gt;alert" in dom  # shown as text in the table
    assert 'id="verdict"' in dom and "WARNINGS: 0 errors, 2 warnings" in dom


def test_output_is_written_atomically(tmp_path, defective):
    """--output writes the report file, nothing on stdout, exit code unchanged."""
    target = tmp_path / "report.sarif"
    result = check(defective, "--format", "sarif", "--output", str(target))
    assert result.exit_code == 1 and result.stdout == ""
    assert json.loads(target.read_text())["version"] == "2.1.0"


def test_config_found_upward_and_overridden(tmp_path, defective, monkeypatch):
    """[tool.robodyn] in a parent folder's pyproject applies; the command line wins."""
    project = tmp_path / "project"
    (project / "deep").mkdir(parents=True)
    (project / "pyproject.toml").write_text('[tool.robodyn]\nignore = ["I003"]\n'
                                            'fail-on = "never"\n')
    monkeypatch.chdir(project / "deep")
    data = json.loads(check(defective, "--format", "json").stdout)
    assert "I003" not in {f["rule"] for f in data["findings"]}
    assert data["summary"]["exit_code"] == 0
    assert check(defective, "--fail-on", "error").exit_code == 0  # I003 still ignored
    assert check(defective, "--fail-on", "warning").exit_code == 1  # U002 remains
    assert check(defective, "--no-config").exit_code == 1  # I003 is back


def test_bad_config_is_an_input_error(tmp_path, defective, monkeypatch):
    """An unknown key in [tool.robodyn]: exit 3 with one line."""
    (tmp_path / "pyproject.toml").write_text("[tool.robodyn]\nsamplez = 3\n")
    monkeypatch.chdir(tmp_path)
    result = check(defective)
    assert result.exit_code == 3 and "unknown key 'samplez'" in result.stderr


@pytest.mark.parametrize("args, fragment", [
    (["--config", "missing.toml"], "missing.toml: cannot open the configuration file"),
    (["--srdf", "robot.srdf"], "check --srdf needs --base floating"),
    (["--stance", "standing"], "check --stance needs --base floating"),
    (["--contact", "tool0"], "check --contact needs --base floating"),
])
def test_check_input_errors_exit_3(defective, args, fragment, tmp_path, monkeypatch):
    """Settings that cannot be used are input errors, one line each: none is ignored."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "robot.srdf").write_text("<robot name='r'/>")
    result = check(defective, *args)
    assert result.exit_code == 3 and fragment in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("args, fragment", [
    (["--select", "Q123"], "no rule or family 'Q123'"),
    (["--format", "pdf"], "Invalid value for '--format'"),
    (["--payload-frame", "tool0"], "need --payload MASS"),
])
def test_check_usage_errors_exit_2(defective, args, fragment):
    """Bad options are usage errors."""
    result = check(defective, *args)
    assert result.exit_code == 2 and fragment in result.stderr


def test_check_payload_options(tmp_path):
    """--payload on the CLI reaches the payload rules (capacity of the SCARA quill)."""
    data = json.loads(check(str(samples_dir() / "scara.urdf"), "--payload", "1 kg",
                            "--format", "json").stdout)
    capacity = next(f for f in data["findings"] if f["rule"] == "P003")
    assert f"{200 / 9.81 - 0.8:.4g} kg" in capacity["message"]


@pytest.mark.parametrize("fail_on", ["error", "warning", "never"])
@pytest.mark.parametrize("robots", [["/nonexistent"], ["pendulum", "missing/arm.urdf"],
                                    ["pendulum", "no_such_robot"]])
def test_a_path_that_does_not_exist_is_exit_3_whatever_fail_on(tmp_path, monkeypatch,
                                                              robots, fail_on):
    """A ROBOT that does not exist is an input error (one line, exit 3), never a finding
    --fail-on never lets pass; nothing is written."""
    monkeypatch.chdir(tmp_path)
    result = check(*robots, "--fail-on", fail_on, "-o", "out.json")
    assert result.exit_code == 3, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: ") and robots[-1].split("/")[-1] \
        in lines[0]
    assert not (tmp_path / "out.json").exists()


def test_an_existing_unreadable_file_is_a_finding_and_the_others_are_checked(tmp_path):
    """A dangling link and a non-URDF among several: S001/S002 findings, pendulum still
    checked, --fail-on never exits 0."""
    (tmp_path / "dangling.urdf").symlink_to(tmp_path / "moved.urdf")
    (tmp_path / "empty.urdf").write_text("")
    result = check("pendulum", str(tmp_path / "dangling.urdf"), str(tmp_path / "empty.urdf"),
                   "--fail-on", "never", "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert sorted(f["rule"] for f in data["findings"]) == ["S001", "S002"]
    assert data["summary"]["files"] == 3


@pytest.mark.parametrize("fmt", ["text", "json", "github", "sarif", "junit", "md", "html"])
def test_a_robot_that_is_a_symlink_loop_is_an_s001_finding(tmp_path, monkeypatch, fmt):
    """ROBOT a symlink loop, among others: an S001 finding in every format (SARIF's URI
    too), exit 1, never the RuntimeError of Path.resolve (exit 4)."""
    monkeypatch.chdir(tmp_path)
    Path("loop.urdf").symlink_to("loop.urdf")
    result = check("pendulum", "loop.urdf", "--format", fmt)
    assert result.exit_code == 1, result.output
    assert "loop.urdf" in result.stdout and "Internal error" not in result.stderr


def test_a_mesh_that_is_a_symlink_loop_is_s011(tmp_path, monkeypatch):
    """The mesh arm with its forearm mesh a symlink loop: S011 naming the loop, exit 0."""
    monkeypatch.chdir(tmp_path)
    shutil.copytree(DATA / "mesharm_description", "m")
    Path("m/meshes/forearm.obj").unlink()
    Path("m/meshes/forearm.obj").symlink_to("forearm.obj")
    result = check("m/urdf/mesharm.urdf.xacro", "--format", "json")
    assert result.exit_code == 0, result.output
    found = json.loads(result.stdout)["findings"]
    assert {f["rule"] for f in found} == {"S011"}
    assert all("symlink loop" in f["message"] for f in found)
