"""render.github: workflow-command escaping against GitHub's own unescaping (the runner's
`%25`, `%0D`, `%0A`, `%3A`, `%2C`), and one annotation per finding with its file, line,
title and message as the findings say."""

from __future__ import annotations

import pytest

from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport, Finding, Severity
from robodyn.render.github import _data, _property, render_github


def unescaped(text: str, prop: bool = False) -> str:
    """What the Actions runner makes of an escaped value (its `%` last, as it does)."""
    if prop:
        text = text.replace("%3A", ":").replace("%2C", ",")
    return text.replace("%0D", "\r").replace("%0A", "\n").replace("%25", "%")


TEXTS = ["plain", "50 % of it", "a\nb\r\nc", "x: y, z", "%0A stays text", "%%3A%2C",
         "::error file=evil::injected", "100%"]


@pytest.mark.parametrize("text", TEXTS)
def test_data_and_properties_unescape_to_the_text(text):
    """Every message and property comes back whole from GitHub's unescaping, and holds
    no line break (a second command) and a property no `:` or `,` (a second property)."""
    assert unescaped(_data(text)) == text
    assert unescaped(_property(text), prop=True) == text
    assert "\n" not in _data(text) and "\r" not in _data(text)
    assert ":" not in _property(text) and "," not in _property(text)


def test_a_percent_code_in_the_text_is_not_read_as_an_escape():
    """A literal "%0A" is written as "%250A", so the runner shows "%0A", not a newline."""
    assert _data("%0A") == "%250A"
    assert _property("a%3Ab") == "a%253Ab"


def finding(severity: Severity = Severity.ERROR, **fields) -> Finding:  # type: ignore[no-untyped-def]
    """A finding of robot.urdf's forearm, with `fields` replaced."""
    values = {"path": "robot.urdf", "rule": "I003", "severity": severity,
              "subject": "forearm", "message": "the moments break the triangle inequality"}
    return Finding(**{**values, **fields})


@pytest.mark.parametrize("severity, command", [(Severity.ERROR, "error"),
                                               (Severity.WARNING, "warning"),
                                               (Severity.INFO, "notice")])
def test_each_severity_is_its_command(severity, command):
    """error → ::error, warning → ::warning, info → ::notice (GitHub has no ::info)."""
    line = render_github(CheckReport(["robot.urdf"], [finding(severity)]), "error"
                         ).splitlines()[0]
    assert line.startswith(f"::{command} file=robot.urdf,")


def test_an_annotation_carries_file_line_title_and_hint():
    """file= the file, line= the finding's line, title= code and rule name (escaped),
    the message with its hint after `::`."""
    text = render_github(CheckReport(["robot.urdf"], [
        finding(line=12, hint="swap ixx and izz")]), "error")
    title = f"I003 {RULES['I003'].name}"
    assert text.splitlines()[0] == (
        f"::error file=robot.urdf,line=12,title={_property(title)}::"
        "the moments break the triangle inequality (hint: swap ixx and izz)")


def test_an_included_file_is_the_annotations_file():
    """A finding in an included xacro file is annotated there, at its line there."""
    line = render_github(CheckReport(["robot.urdf.xacro"], [
        finding(path="robot.urdf.xacro", file="urdf/arm.xacro", line=7,
                line_kind="xacro-source")]), "error").splitlines()[0]
    assert line.startswith("::error file=urdf/arm.xacro,line=7,title=")


def test_a_line_of_the_expansion_is_named_in_the_message_not_as_line():
    """A line of the xacro expansion is no line of any file: no line=, and the message
    says where it is."""
    line = render_github(CheckReport(["robot.urdf.xacro"], [
        finding(path="robot.urdf.xacro", line=40, line_kind="xacro-expansion")]), "error"
    ).splitlines()[0]
    assert ",line=" not in line
    assert line.endswith("(expansion line 40 of robot.urdf.xacro)")


def test_one_line_per_finding_then_the_tally():
    """Every finding is one line, in order, and the last line is the report's tally; a
    newline in a message stays in its annotation as %0A."""
    findings = [finding(message="first\nsecond"), finding(Severity.WARNING, rule="U002"),
                finding(Severity.INFO, rule="D011", path="other.urdf", subject=None)]
    report = CheckReport(["robot.urdf", "other.urdf"], findings)
    lines = render_github(report, "warning").splitlines()
    assert len(lines) == 4
    assert [line.split(" ", 1)[0] for line in lines[:3]] == ["::error", "::warning", "::notice"]
    assert lines[0].endswith("::first%0Asecond")
    assert lines[3] == f"robodyn check: {report.tally()}"
    assert lines[3] == "robodyn check: 2 files: 1 error, 1 warning, 1 info"
