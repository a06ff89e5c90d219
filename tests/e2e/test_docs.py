"""The README: every command documented, every example's output the real one."""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from robodyn.cli import COMMANDS, cli

from support import ROOT, normalized

README = ROOT / "README.md"
BLOCK = re.compile(r"```console\n(.*?)```", re.S)
INSTALL = "python3 -m venv .venv && . .venv/bin/activate && python -m pip install . && "


def examples(text: str) -> list[tuple[str, str]]:
    """(command, shown output) for every `$ ` line of the README's console blocks."""
    found = []
    for block in BLOCK.findall(text):
        for chunk in re.split(r"^\$ ", block, flags=re.M)[1:]:
            command, _, output = chunk.partition("\n")
            found.append((command, output))
    return found


def run_example(command: str) -> str:
    """What a user sees for an example command: stdout and stderr, and $? if echoed;
    `cat FILE | robodyn …` gives the file on stdin."""
    echo = command.endswith("; echo $?")
    command = command.removesuffix("; echo $?").removeprefix(INSTALL)
    stdin = None
    if command.startswith("cat ") and " | robodyn " in command:
        source, command = command.split(" | ", 1)
        stdin = Path(shlex.split(source)[1]).read_text(encoding="utf-8")
    argv = shlex.split(command)
    assert argv[0] == "robodyn", command
    result = CliRunner().invoke(cli, argv[1:], prog_name="robodyn", input=stdin)
    output = result.output + (f"{result.exit_code}\n" if echo else "")
    assert echo or result.exit_code == 0, output
    return output


@pytest.fixture
def in_scratch_copy(tmp_path, monkeypatch):
    """Examples run in a scratch folder holding the files they read."""
    shutil.copytree(ROOT / "tests" / "data", tmp_path / "tests" / "data")
    monkeypatch.chdir(tmp_path)


def test_readme_examples_show_their_real_output(in_scratch_copy, regenerate):
    """Each README example prints exactly what the README shows (--regenerate rewrites)."""
    text = README.read_text(encoding="utf-8")
    cases = examples(text)
    assert len(cases) >= 8
    if regenerate:
        def fill(match: re.Match) -> str:
            lines = []
            for chunk in re.split(r"^\$ ", match.group(1), flags=re.M)[1:]:
                command = chunk.partition("\n")[0]
                lines.append(f"$ {command}\n{run_example(command)}")
            return "```console\n" + "".join(lines) + "```"
        README.write_text(BLOCK.sub(fill, text), encoding="utf-8")
        return
    for command, shown in cases:
        assert normalized(run_example(command)) == normalized(shown), command


def test_readme_first_screen_has_install_run_and_test_commands():
    """The first screen: one install-and-run command on a sample robot that works on a
    fresh machine (a new virtual environment first), one test command, and Chromium."""
    first_screen = "\n".join(README.read_text(encoding="utf-8").splitlines()[:40])
    assert f"$ {INSTALL}robodyn inverse ir6" in first_screen
    assert '$ python -m pip install ".[test]" && python -m pytest' in first_screen
    assert "`apt-get install chromium`" in first_screen


def test_ci_runs_the_readme_test_command():
    """.ci/run does what the README's first screen says: a new virtual environment, the
    test extra installed into it, the README's test command."""
    script = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert re.search(r"^python3 -m venv (\S+)\n(?:#.*\n)*\. \1/bin/activate$", script, re.M)
    assert 'python -m pip install ".[test]" && python -m pytest' in script


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_is_in_the_readme_tour(command):
    """Each robodyn command has an example in the README."""
    assert f"$ robodyn {command} " in README.read_text(encoding="utf-8")


CI_DOC = ROOT / "docs" / "ci.md"


def ci_commands() -> list[str]:
    """The robodyn commands of docs/ci.md's YAML: `run:`/`script:` lines and their blocks."""
    yaml = pytest.importorskip("yaml", reason="PyYAML comes with pre-commit, a test "
                               "dependency")
    commands = []
    for block in re.findall(r"```yaml\n(.*?)```", CI_DOC.read_text(encoding="utf-8"), re.S):
        data = yaml.safe_load(block)
        assert data is not None, block

        def walk(node: object) -> None:
            if isinstance(node, dict):
                for key, value in node.items():
                    if key in ("run", "script"):
                        lines = value if isinstance(value, list) else str(value).splitlines()
                        text = "\n".join(str(line) for line in lines).replace("\\\n", " ")
                        commands.extend(line.strip() for line in text.splitlines()
                                        if line.strip().startswith("robodyn "))
                    walk(value)
            elif isinstance(node, list):
                for item in node:
                    walk(item)
        walk(data)
    return commands


def test_ci_doc_yaml_is_valid_and_its_commands_work(tmp_path, monkeypatch):
    """Every YAML block of docs/ci.md parses, and each robodyn command in them runs on a
    folder of robots (exit 0 or 1) and writes a SARIF or JUnit report CI can read."""
    import json
    from xml.etree import ElementTree as ET

    commands = ci_commands()
    assert len(commands) >= 2
    (tmp_path / "urdf").mkdir()
    shutil.copy(ROOT / "robots" / "ir6.urdf", tmp_path / "urdf" / "arm.urdf")
    shutil.copy(ROOT / "tests" / "data" / "bad_arm.urdf", tmp_path / "urdf" / "bad_arm.urdf")
    monkeypatch.chdir(tmp_path)
    git_repository(tmp_path)  # the diff jobs compare a file with its base revision
    shell = {'$(basename "$file")': "arm.urdf", '"$BASE:$file"': "HEAD:urdf/arm.urdf",
             '"HEAD:$f"': "HEAD:urdf/arm.urdf", '"$file"': "urdf/arm.urdf",
             '"$f"': "urdf/arm.urdf"}
    ran = 0
    for command in commands:
        for variable, value in shell.items():
            command = command.replace(variable, value)
        command = command.split(" || ")[0].split(" >> ")[0]
        assert "$" not in command, command
        args = shlex.split(command)[1:]
        result = CliRunner().invoke(cli, args, prog_name="robodyn")
        assert result.exit_code in (0, 1), (command, result.output)
        ran += args[0] == "diff"
    assert ran >= 3  # the GitHub, pre-commit and GitLab diff jobs
    sarif = json.loads((tmp_path / "robodyn.sarif").read_text())
    assert sarif["version"] == "2.1.0" and sarif["runs"][0]["results"]
    assert {r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
            for r in sarif["runs"][0]["results"]} == {"urdf/bad_arm.urdf"}
    suites = ET.parse(tmp_path / "robodyn-junit.xml").getroot()
    assert int(suites.get("failures")) >= 1


def git_repository(folder: Path) -> None:
    """`folder` as a git repository whose HEAD holds its files (for REV:path)."""
    import subprocess

    environment = {"GIT_CONFIG_NOSYSTEM": "1", "HOME": str(folder), "PATH": "/usr/bin:/bin",
                   "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
                   "GIT_COMMITTER_EMAIL": "t@t"}
    for args in (["init", "-q"], ["add", "-A"], ["commit", "-qm", "base"]):
        subprocess.run(["git", *args], cwd=folder, env=environment, check=True)


def test_ci_doc_names_the_hook_the_repository_ships():
    """docs/ci.md configures the hook id that .pre-commit-hooks.yaml defines."""
    hooks = (ROOT / ".pre-commit-hooks.yaml").read_text(encoding="utf-8")
    assert "id: robodyn-check" in hooks and "id: robodyn-check" in CI_DOC.read_text(
        encoding="utf-8")


def _github_diff_script() -> str:
    """The shell of docs/ci.md's GitHub Actions diff step."""
    yaml = pytest.importorskip("yaml", reason="PyYAML comes with pre-commit, a test "
                               "dependency")
    for block in re.findall(r"```yaml\n(.*?)```", CI_DOC.read_text(encoding="utf-8"), re.S):
        data = yaml.safe_load(block)
        if isinstance(data, dict) and data.get("name") == "robodyn diff":
            steps = data["jobs"]["diff"]["steps"]
            return next(step["run"] for step in steps if "BASE" in step.get("env", {}))
    raise AssertionError("docs/ci.md has no GitHub Actions diff job")


STUB_GH = """#!/bin/sh
# gh as the job calls it: records each call; no comment exists yet
echo "$*" >> "$GH_LOG"
case "$1 $2" in
  "pr comment") cat "$5" > "$GH_POSTED.$(wc -l < "$GH_LOG")";;
esac
exit 0
"""


@pytest.mark.parametrize("factor, status, posted", [("${2 * m}", 1, 1), ("${1 * m}", 0, 0),
                                                    ("${nowhere * m}", 1, 0)])
def test_ci_docs_github_job_diffs_a_robot_whose_include_changed(tmp_path, factor, status,
                                                                 posted):
    """docs/ci.md's GitHub job, run as Actions runs it (bash -eo pipefail, gh stubbed), on
    a pull request that changes only a xacro include of the robot: the robot is diffed;
    a doubled mass (gravity far above 25 %) posts one comment, marked with the file, and
    fails the job; an include refactored to the same robot posts nothing and passes; an
    include that no longer expands (exit 3) fails the job and posts nothing stale."""
    import os
    import subprocess
    import sys

    data = ROOT / "tests" / "data" / "xacro"
    repo = tmp_path / "repo"
    (repo / "urdf").mkdir(parents=True)
    shutil.copy(data / "ir6.urdf.xacro", repo / "urdf" / "ir6.urdf.xacro")
    macros = (data / "ir6_macros.xacro").read_text()
    (repo / "urdf" / "ir6_macros.xacro").write_text(macros)
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t", "-c", "commit.gpgsign=false"]
    subprocess.run([*git, "init", "-q"], cwd=repo, check=True)
    subprocess.run([*git, "add", "-A"], cwd=repo, check=True)
    subprocess.run([*git, "commit", "-qm", "base"], cwd=repo, check=True)
    base = subprocess.run(["git", "rev-parse", "HEAD"], cwd=repo, check=True,
                          capture_output=True, text=True).stdout.strip()
    assert "${m}" in macros
    (repo / "urdf" / "ir6_macros.xacro").write_text(macros.replace("${m}", factor, 1))
    subprocess.run([*git, "commit", "-qam", "pull request"], cwd=repo, check=True)
    stubs = tmp_path / "bin"
    stubs.mkdir()
    (stubs / "gh").write_text(STUB_GH)
    (stubs / "gh").chmod(0o755)
    log = tmp_path / "gh.log"
    environment = {"PATH": os.pathsep.join([str(stubs), str(Path(sys.executable).parent),
                                            "/usr/bin", "/bin"]),
                   "HOME": str(tmp_path), "BASE": base, "PR": "7", "GH_LOG": str(log),
                   "GH_POSTED": str(tmp_path / "posted")}
    done = subprocess.run(["bash", "--noprofile", "--norc", "-eo", "pipefail", "-c",
                           _github_diff_script()], cwd=repo, env=environment,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == status, done.stdout + done.stderr
    calls = log.read_text().splitlines() if log.exists() else []
    looked = any(c.startswith("api repos/{owner}/{repo}/issues/7/comments") for c in calls)
    assert looked == ("nowhere" not in factor)  # a robot that cannot be compared: no gh
    if "nowhere" in factor:
        assert "::error file=urdf/ir6.urdf.xacro::" in done.stdout
    bodies = sorted(tmp_path.glob("posted.*"))
    assert len(bodies) == posted, calls
    if posted:
        body = bodies[0].read_text()
        assert body.startswith("<!-- robodyn-diff: urdf/ir6.urdf.xacro -->\n")
        assert "robodyn diff" in body and "gravity" in body.lower()
