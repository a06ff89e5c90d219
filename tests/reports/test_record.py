"""`RobotReport`: its title from the description or the path, its exit code under
--fail-on."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from robodyn.checks.options import CheckOptions
from robodyn.findings import FileResult, Finding, Severity
from robodyn.reports.record import RobotReport


def _report(severities: list[Severity], fail_on: str) -> RobotReport:
    findings = [Finding("a.urdf", "D010", s, None, "m") for s in severities]
    return RobotReport(FileResult("a.urdf", findings), CheckOptions(), fail_on)


def test_title_is_the_robots_name_else_the_path():
    """A described file is titled by its URDF name; one that did not read, by its path."""
    report = RobotReport(FileResult("robots/a.urdf", []), CheckOptions())
    assert report.title == "robots/a.urdf"
    report.result.description = SimpleNamespace(name="arm")
    assert report.title == "arm"


@pytest.mark.parametrize(("severities", "fail_on", "code"), [
    ([Severity.WARNING], "never", 0),
    ([Severity.ERROR], "never", 0),
    ([Severity.WARNING], "error", 0),
    ([Severity.WARNING], "warning", 1),
    ([Severity.INFO], "info", 1),
    ([Severity.INFO], "warning", 0),
    ([], "info", 0),
])
def test_exit_code_is_one_at_or_above_fail_on(severities, fail_on, code):
    """1 when a finding is at or above --fail-on, 0 otherwise and always for "never"."""
    assert _report(severities, fail_on).exit_code == code


def test_defaults_are_a_report_that_never_fails_with_nothing_loaded():
    """By default: fail on never, no command, settings, versions, armature or runs."""
    report = RobotReport(FileResult("a.urdf", []), CheckOptions())
    assert (report.fail_on, report.command, report.settings, report.versions,
            report.armature, report.trajectory, report.targets) == (
        "never", "", [], {}, {}, None, None)
    assert RobotReport(FileResult("b", []), CheckOptions()).settings is not report.settings
