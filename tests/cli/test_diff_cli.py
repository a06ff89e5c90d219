"""robodyn diff through the CLI: every format, the JSON contract, exit codes, the
Markdown comment's size limit."""

from __future__ import annotations

import json
import os

import pytest
from click.testing import CliRunner

from git_support import commit_files
from robodyn.changes.record import DiffResult
from robodyn.changes.semantic import Change
from robodyn.cli import cli
from robodyn.description.samples import samples_dir
from robodyn.render.diff_markdown import render_diff_markdown

IR6 = (samples_dir() / "ir6.urdf").read_text()
DEFECT = IR6.replace('izz="0.00184"', 'izz="0.4"').replace('<mass value="2.3"/>',
                                                           '<mass value="4.6"/>')


@pytest.fixture
def repo(tmp_path):
    """A repository whose second commit makes the forearm heavier and breaks its inertia."""
    root = tmp_path / "repo"
    commit_files(root, {"robot.urdf": IR6}, "first")
    commit_files(root, {"robot.urdf": DEFECT}, "second")
    os.chdir(root)
    return root


def run(*arguments: str):
    """The CLI's result for the arguments."""
    return CliRunner().invoke(cli, ["diff", *arguments])


def test_json_holds_the_contract(repo):
    """changes, gravity (q, old, new, delta, worst per joint), payload_capacity, findings,
    units; exit 1 for the introduced error."""
    result = run("HEAD~1:robot.urdf", "robot.urdf", "--format", "json")
    assert result.exit_code == 1, result.output
    data = json.loads(result.stdout)
    assert {"changes", "gravity", "payload_capacity", "findings", "units"} <= set(data)
    assert {"element", "kind", "field", "old", "new"} == set(data["changes"][0])
    assert {"element": "forearm_link", "kind": "link", "field": "mass", "old": 2.3,
            "new": 4.6} in data["changes"]
    assert {"q", "old", "new", "delta", "worst"} <= set(data["gravity"])
    assert [w["joint"] for w in data["gravity"]["worst"]] == data["joints"]
    assert all({"joint", "delta", "q"} <= set(w) for w in data["gravity"]["worst"])
    assert {"old", "new"} <= set(data["payload_capacity"])
    assert data["findings"]["introduced"] and data["findings"]["resolved"] == []
    assert data["units"]["mass"] == "kg"


def test_the_reverse_change_resolves_and_passes(repo):
    """NEW fixing what OLD had: the findings are resolved, exit 0."""
    result = run("HEAD:robot.urdf", "HEAD~1:robot.urdf", "--format", "json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["findings"]["resolved"]


def test_fail_above(repo):
    """--fail-above "gravity 10%" fails on the doubled forearm mass, even with
    --fail-on never."""
    assert run("HEAD~1:robot.urdf", "robot.urdf", "--fail-on", "never",
               "--fail-above", "gravity 10%").exit_code == 1
    assert run("HEAD~1:robot.urdf", "robot.urdf", "--fail-on", "never",
               "--fail-above", "gravity 1000%").exit_code == 0


@pytest.mark.parametrize("arguments, words", [
    (("nosuch:robot.urdf", "robot.urdf"), "no revision 'nosuch'"),
    (("HEAD:missing.urdf", "robot.urdf"), "no file 'missing.urdf'"),
    (("pendulum", "robot.urdf"), "no link or joint in common"),
])
def test_bad_input_is_one_line_and_exit_3(repo, arguments, words):
    """A missing revision, a missing path, unrelated robots: `Error: …`, exit 3."""
    result = run(*arguments)
    assert result.exit_code == 3
    assert result.stderr.startswith("Error: ") and words in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_sarif_and_github_hold_only_the_introduced_findings(repo):
    """SARIF results and ::error lines: the introduced findings, at the repository path."""
    sarif = json.loads(run("HEAD~1:robot.urdf", "HEAD:robot.urdf", "--format", "sarif").stdout)
    results = sarif["runs"][0]["results"]
    assert results and all(r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
                           == "robot.urdf" for r in results)
    github = run("HEAD~1:robot.urdf", "HEAD:robot.urdf", "--format", "github").stdout
    assert "::error file=robot.urdf" in github
    same = run("HEAD:robot.urdf", "HEAD:robot.urdf", "--format", "sarif")
    assert json.loads(same.stdout)["runs"][0]["results"] == [] and same.exit_code == 0


def test_table_and_markdown(repo):
    """The table and the comment name the change and the consequences."""
    table = run("HEAD~1:robot.urdf", "robot.urdf").stdout
    assert "forearm_link" in table and "total mass" in table and "worst Δg" in table
    md = run("HEAD~1:robot.urdf", "robot.urdf", "--format", "md").stdout
    assert md.startswith("<!-- robodyn-diff -->\n### robodyn diff")
    assert "<details>" in md and "| forearm_link | link | mass [kg] | 2.3 | 4.6 |" in md


def test_a_reformatted_file_is_no_change(repo):
    """Only whitespace and comments changed: no change, exit 0."""
    commit_files(repo, {"robot.urdf": IR6.replace("<robot", "<!-- c -->\n<robot", 1)
                        .replace("  <", "    <")}, "reformat")
    os.chdir(repo)
    commit_files(repo, {"other.txt": "x"}, "other")
    result = run("HEAD~3:robot.urdf", "HEAD:robot.urdf", "--format", "json")
    assert json.loads(result.stdout)["changes"] == [] and result.exit_code == 0


def empty_result(changes: list[Change]) -> DiffResult:
    """A diff result with only changes (for the renderer's size limit)."""
    return DiffResult("old.urdf", "new.urdf", ("new.urdf", "old.urdf"), changes, {}, {}, [],
                      [], (1.0, 2.0), ([0.0] * 3, [0.0] * 3),
                      {"q": [], "old": [], "new": [], "delta": [], "worst": []},
                      {"old": None, "new": None, "frame": None},
                      {k: {"min": 1.0, "median": 1.0, "max": 1.0} for k in ("old", "new")},
                      None, [], [])


def test_markdown_stays_within_githubs_comment_limit():
    """20 000 changes: the comment is cut below 65 536 characters, with a note."""
    changes = [Change(f"link_{i}", "link", "mass", 1.0, 2.0) for i in range(20_000)]
    text = render_diff_markdown(empty_result(changes))
    assert len(text) <= 65_536
    assert "Truncated" in text and text.rstrip().endswith("_")
    small = render_diff_markdown(empty_result(changes[:3]))
    assert "Truncated" not in small
