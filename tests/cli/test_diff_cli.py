"""robodyn diff through the CLI: every format, the JSON contract, exit codes, the
Markdown comment's size limit."""

from __future__ import annotations

import json
import os

import pytest
from click.testing import CliRunner

from git_support import commit_files
from robodyn.changes.record import DiffResult, WorstDelta
from robodyn.changes.semantic import Change
from robodyn.cli import cli
from robodyn.description.samples import samples_dir
from robodyn.findings import Finding, Severity
from robodyn.render.diff_layout import distinct
from robodyn.render.diff_markdown import render_diff_markdown
from robodyn.render.diff_text import render_diff_table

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


def chain_result(links: int = 121) -> DiffResult:
    """A serial chain whose every link got heavier, with a larger COM and inertia: 3 changes
    a link, a gravity row and worst |Δg| per joint, 96 introduced findings with long
    messages, two resolved ones: far more than a comment holds."""
    joints = [f"joint_{i}" for i in range(links - 1)]
    changes = [change for i in range(links) for change in (
        Change(f"link_{i}", "link", "mass", 1.0, 1.5),
        Change(f"link_{i}", "link", "com", [0.05, 0.0, 0.0], [0.0612345, 0.0, 0.0]),
        Change(f"link_{i}", "link", "inertia", [0.01, 0.0, 0.0, 0.01, 0.0, 0.01],
               [0.015, 0.0, 0.0, 0.015, 0.0, 0.015]))]
    worst = [WorstDelta(name, -(links - 1 - j) * 7.5, [0.5] * len(joints), 0.5)
             for j, name in enumerate(joints)]
    message = "gravity torque exceeds the effort limit somewhere in the joint range " * 4
    introduced = [Finding("new.urdf", "D020", Severity.ERROR, name, message)
                  for name in joints[:96]]
    resolved = [Finding("old.urdf", "D011", Severity.WARNING, "link_3", "resolved one"),
                Finding("old.urdf", "I003", Severity.WARNING, "link_4", "resolved two")]
    g_old = [(links - 1 - j) * 10.0 for j in range(len(joints))]
    g_new = [g * 1.5 for g in g_old]
    return DiffResult("old.urdf", "new.urdf", ("new.urdf", "old.urdf"), changes, {}, {},
                      joints, ["revolute"] * len(joints), (121.0, 181.5),
                      ([6.0, 0.0, 0.0], [6.1, 0.0, 0.0]),
                      {"q": [0.0] * len(joints), "old": g_old, "new": g_new,
                       "delta": [b - a for a, b in zip(g_old, g_new, strict=True)],
                       "worst": worst},
                      {"old": 0.5, "new": 0.25, "frame": "link_120"},
                      {k: {"min": 1.0, "median": 2.0, "max": 3.0} for k in ("old", "new")},
                      None, introduced, resolved)


def test_a_cut_comment_keeps_the_consequences_and_names_what_it_cut():
    """A 120-joint chain's diff, too long for a comment: the headline, the consequences
    and every joint's gravity row with its worst Δg stay; the lists are cut, and the note
    counts what of each is left out (the introduced and resolved findings before the
    long list of changes)."""
    result = chain_result()
    full = render_diff_markdown(result, limit=10**7)
    assert len(full) > 65_536 and "Truncated" not in full
    text = render_diff_markdown(result)
    assert len(text) <= 65_536
    assert "**363 changes; total mass 121 → 181.5 kg (+50.0 %)" in text
    assert "| total mass [kg] |" in text and "| payload capacity at link_120 [kg] |" in text
    assert "gravity torques per joint" in text
    for j in range(120):
        worst = (120 - j) * 7.5
        assert f"| joint_{j} | {(120 - j) * 10:g} | {(120 - j) * 15:g} |" in text, j
        assert f"{worst:.4g} (50.0 %)" in text, j
    assert text.count("| introduced | error | D020 |") == 96
    assert "D011" in text and "I003" in text  # the resolved findings, before the changes
    shown = text.count("| link | ") - 20  # the rows of "all changes" beyond the compact 20
    note = next(line for line in text.splitlines() if "**Truncated**" in line)
    assert f"{363 - shown} of 363 changes not shown" in note, note
    assert "findings" not in note and "gravity" not in note
    assert text.rstrip().endswith("_")


def test_values_print_with_the_tables_digits():
    """Values alike on both sides, and a mass change below the tolerance (no semantic
    change): 4 significant digits in the table and the comment, never a float's repr; a
    change's list shows the digits that tell its changed element apart, the rest with 4."""
    result = empty_result([])
    result.mass = (1.5, 1.5000000001)
    result.capacity = {"old": 3.1968399592418164, "new": 3.1968399592418164, "frame": "tool"}
    for text in (render_diff_table(result), render_diff_markdown(result)):
        assert "no semantic change; total mass 1.5 → 1.5 kg" in text, text
        assert "16.822132" not in text and "3.19683995" not in text and "1.5000000001" not in text
        assert "3.197" in text
    assert distinct([16.822132000000003, 0.1, 0.0], [16.822132000000003, 0.1000001, 0.0]) \
        == ("(16.82, 0.1, 0)", "(16.82, 0.1000001, 0)")
    assert distinct({"xyz": [1.0, 2.0]}, {"xyz": [1.0, 2.00001]}) == \
        ("xyz (1, 2)", "xyz (1, 2.00001)")
    assert distinct(16.822132000000003, 16.822132000000003) == ("16.82", "16.82")
    assert distinct(1.5, 1.5000000001) == ("1.5", "1.5000000001")


def test_the_delta_column_has_one_minus():
    """Negative Δ (mass, capacity, g at q, worst Δg, a COM's components): the ASCII minus
    of the poses and percentages, never U+2212, in the table and the comment."""
    result = chain_result(6)
    result.mass = (2.0, 1.0)
    result.com = ([0.5, 0.5, 0.5], [0.25, 0.5, 0.75])
    result.gravity["delta"] = [-1.5] * 5
    for text in (render_diff_table(result), render_diff_markdown(result)):
        assert "\u2212" not in text
        assert "-1" in text and "-0.25" in text and "-1.5" in text and "-37.5" in text
        assert "-50.0 %" in text


def test_a_centre_of_mass_moved_by_rounding_shows_no_change():
    """A coordinate the change left alone moves by ~1e-17 m through the weighted mean: its
    Δ shows 0; a picometre's change and more shows; one side's missing condition shows –."""
    result = empty_result([])
    result.com = ([0.0, 0.1, 0.4], [0.0, 0.1 + 1.4e-17, 0.4 + 2e-9])
    result.condition = {"old": {"min": 1.0, "median": 9487.0, "max": 2e4}, "new": None}
    text = render_diff_table(result)
    assert "(0, 0, 2e-09)" in text and "e-17" not in text, text
    assert "centre of mass [m]" in text  # no joints: no pose
    assert "9487" in text and "cond M(q), median of samples" in text
