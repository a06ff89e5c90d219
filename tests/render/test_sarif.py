"""render.sarif: the log parsed back with json: every rule described once and indexed by
its results, levels, locations relative to the working folder (absolute file URIs
elsewhere), regions, logical locations and the macro calls of a xacro finding."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robodyn import __version__
from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport, Finding, Severity
from robodyn.render.sarif import SCHEMA, render_sarif, sarif_data


def finding(**fields) -> Finding:  # type: ignore[no-untyped-def]
    values = {"path": "robot.urdf", "rule": "I003", "severity": Severity.ERROR,
              "subject": "forearm", "message": "moments break the triangle inequality."}
    return Finding(**{**values, **fields})


def results(report: CheckReport) -> list[dict]:  # type: ignore[type-arg]
    log = json.loads(render_sarif(report, "error"))
    return log["runs"][0]["results"]


def test_the_log_describes_every_rule_once_with_its_default_level():
    """Schema and version 2.1.0; the driver is robodyn at its version; one rule per code,
    sorted, with its name, summary, family and level."""
    log = json.loads(render_sarif(CheckReport(["robot.urdf"], []), "error"))
    assert (log["$schema"], log["version"]) == (SCHEMA, "2.1.0")
    driver = log["runs"][0]["tool"]["driver"]
    assert (driver["name"], driver["version"]) == ("robodyn", __version__)
    assert [r["id"] for r in driver["rules"]] == sorted(RULES)
    levels = {"error": Severity.ERROR, "warning": Severity.WARNING, "note": Severity.INFO}
    for rule in driver["rules"]:
        code = rule["id"]
        assert rule["name"] == RULES[code].name
        assert rule["shortDescription"]["text"] == RULES[code].summary
        assert rule["properties"]["family"] == RULES[code].family
        assert levels[rule["defaultConfiguration"]["level"]] == RULES[code].severity
    assert log["runs"][0]["results"] == []


def test_a_results_rule_index_points_at_its_rule():
    """ruleIndex is the position of ruleId in the rules array, whatever the code."""
    report = CheckReport(["robot.urdf"], [finding(rule=code) for code in ("U006", "D001",
                                                                           "S016")])
    data = sarif_data(report)
    rules = data["runs"][0]["tool"]["driver"]["rules"]
    for result in data["runs"][0]["results"]:
        assert rules[result["ruleIndex"]]["id"] == result["ruleId"]


@pytest.mark.parametrize("severity, level", [(Severity.ERROR, "error"),
                                             (Severity.WARNING, "warning"),
                                             (Severity.INFO, "note")])
def test_a_findings_severity_is_its_level(severity, level):
    """error, warning, note (SARIF's name for info)."""
    assert results(CheckReport(["robot.urdf"], [finding(severity=severity)]))[0]["level"] == \
        level


def test_a_file_below_the_working_folder_is_a_relative_uri(tmp_path):
    """Below the working folder (the test's tmp_path): a relative POSIX path; its line a
    region; the subject a logical location; the hint in the message."""
    (tmp_path / "urdf").mkdir()
    (tmp_path / "urdf" / "robot.urdf").write_text("<robot/>")
    [result] = results(CheckReport(["urdf/robot.urdf"], [
        finding(path="urdf/robot.urdf", line=12, hint="swap ixx and izz.")]))
    location = result["locations"][0]
    assert location["physicalLocation"] == {"artifactLocation": {"uri": "urdf/robot.urdf"},
                                            "region": {"startLine": 12}}
    assert location["logicalLocations"] == [{"name": "forearm"}]
    assert result["message"]["text"] == ("moments break the triangle inequality. "
                                         "Hint: swap ixx and izz.")
    [bare] = results(CheckReport(["urdf/robot.urdf"], [
        finding(path="urdf/robot.urdf", message="no moving joint", hint="weld less")]))
    assert bare["message"]["text"] == "no moving joint. Hint: weld less"


def test_a_file_elsewhere_is_an_absolute_file_uri(tmp_path_factory):
    """Outside the working folder: the file's absolute file:// URI."""
    outside = tmp_path_factory.mktemp("outside") / "robot.urdf"
    outside.write_text("<robot/>")
    [result] = results(CheckReport([str(outside)], [finding(path=str(outside))]))
    uri = result["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
    assert uri == outside.resolve().as_uri()


def test_a_symlink_is_reported_at_its_target(tmp_path, tmp_path_factory):
    """A link in the working folder to a file elsewhere: the target's URI (where the
    viewer finds the text), not the link's."""
    target = tmp_path_factory.mktemp("real") / "robot.urdf"
    target.write_text("<robot/>")
    Path(tmp_path / "link.urdf").symlink_to(target)
    [result] = results(CheckReport(["link.urdf"], [finding(path="link.urdf")]))
    uri = result["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
    assert uri == target.resolve().as_uri()


def test_no_region_and_no_logical_location_without_line_and_subject():
    """A whole-file finding: only the artifact, no region, no logical location."""
    [result] = results(CheckReport(["robot.urdf"], [finding(subject=None)]))
    assert result["locations"] == [{"physicalLocation": {
        "artifactLocation": {"uri": "robot.urdf"}}}]
    assert "relatedLocations" not in result


def test_a_line_of_the_expansion_is_named_in_the_text_not_as_region():
    """A line of a xacro expansion is no line of the file: no region; the text says it."""
    [result] = results(CheckReport(["robot.xacro"], [
        finding(path="robot.xacro", line=40, line_kind="xacro-expansion")]))
    assert "region" not in result["locations"][0]["physicalLocation"]
    assert result["message"]["text"].endswith("(expansion line 40 of robot.xacro.)")


def test_macro_calls_are_related_locations_innermost_first():
    """Each macro call of a xacro finding is a related location, numbered from 0, at its
    file and line; the finding itself is in the included file."""
    [result] = results(CheckReport(["robot.xacro"], [finding(
        path="robot.xacro", file="arm.xacro", line=7, line_kind="xacro-source",
        calls=(("arm.xacro", 30, "link_macro"), ("robot.xacro", 3, "arm")))]))
    assert result["locations"][0]["physicalLocation"] == {
        "artifactLocation": {"uri": "arm.xacro"}, "region": {"startLine": 7}}
    assert result["relatedLocations"] == [
        {"id": 0, "message": {"text": "macro 'link_macro' called here"},
         "physicalLocation": {"artifactLocation": {"uri": "arm.xacro"},
                              "region": {"startLine": 30}}},
        {"id": 1, "message": {"text": "macro 'arm' called here"},
         "physicalLocation": {"artifactLocation": {"uri": "robot.xacro"},
                              "region": {"startLine": 3}}}]
