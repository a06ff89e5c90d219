"""render.text's check output, off a terminal (as under pytest, in CI, piped): plain
text, never wrapped, findings grouped by file with their line, rule, severity, message
and hint, then the tally and the exit code the report gives."""

from __future__ import annotations

import pytest

from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport, Finding, Severity
from robodyn.render.text import render_check_text


@pytest.fixture
def report() -> CheckReport:
    """a.urdf with an error at line 12 with a hint and a long message, b.urdf clean."""
    return CheckReport(["a.urdf", "b.urdf"], [
        Finding("a.urdf", "I003", Severity.ERROR, "forearm", "word " * 60 + "end",
                hint="swap ixx and izz", line=12),
        Finding("a.urdf", "U002", Severity.WARNING, "base", "[bold]mass[/bold] in grams")])


def test_findings_are_grouped_under_their_file_in_order(report):
    """The file, then its findings (`line: code severity name: message`), its hint under
    it; a clean file says so; then the tally and the exit code for --fail-on."""
    lines = render_check_text(report, "error").splitlines()
    assert lines[0] == "a.urdf"
    assert lines[1] == f"  12: I003 error {RULES['I003'].name}: " + "word " * 60 + "end"
    assert lines[2] == "      hint: swap ixx and izz"
    assert lines[3] == f"  -: U002 warning {RULES['U002'].name}: [bold]mass[/bold] in grams"
    assert lines[4:6] == ["b.urdf", "  no findings"]
    assert lines[6] == f"checked {report.tally()}; fail on error: exit 1"
    assert len(lines) == 7


@pytest.mark.parametrize("fail_on, code", [("error", 1), ("warning", 1), ("never", 0)])
def test_the_last_line_gives_the_reports_exit_code(report, fail_on, code):
    """The summary names --fail-on and the exit code `CheckReport.exit_code` gives."""
    assert report.exit_code(fail_on) == code
    assert render_check_text(report, fail_on).splitlines()[-1].endswith(
        f"fail on {fail_on}: exit {code}")


def test_a_warning_only_report_passes_on_error():
    """Only a warning, --fail-on error: exit 0."""
    report = CheckReport(["a.urdf"], [Finding("a.urdf", "U002", Severity.WARNING, "base",
                                              "grams")])
    assert render_check_text(report, "error").splitlines()[-1].endswith("exit 0")


def test_no_markup_or_colour_codes_off_a_terminal(report):
    """rich's markup in a message is text, and no escape sequence is written."""
    text = render_check_text(report, "error")
    assert "[bold]mass[/bold]" in text and "\x1b" not in text


def test_the_config_used_is_named_last():
    """With a configuration file, a last line names it; without, none."""
    report = CheckReport(["a.urdf"], [], config="pyproject.toml")
    assert render_check_text(report, "error").splitlines()[-1] == "config: pyproject.toml"
    report.config = None
    assert "config" not in render_check_text(report, "error")
