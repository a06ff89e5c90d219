"""The top of a report: finding lines, tallies, the verdict and its key numbers, the
findings table and how the report was made, on hand-made findings and evidence."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from robodyn.checks.options import CheckOptions
from robodyn.findings import FileResult, Finding, Severity
from robodyn.reports.blocks import Code, Facts, Paragraph, Table
from robodyn.reports.record import RobotReport
from robodyn.reports.verdict import (
    REASONS,
    finding_line,
    findings_section,
    key_numbers,
    pose,
    produced_section,
    tally,
    verdict,
)


def _finding(rule: str, severity: Severity, subject: str | None = None, line: int | None = None,
             **more) -> Finding:  # type: ignore[no-untyped-def]
    return Finding("arm.urdf", rule, severity, subject, f"{rule} message", f"{rule} hint",
                   line, **more)


def _report(findings: list[Finding], evidence: dict | None = None, **more) -> RobotReport:  # type: ignore[no-untyped-def,type-arg]
    return RobotReport(FileResult("arm.urdf", findings, evidence or {}), CheckOptions(), **more)


def test_finding_line_names_rule_subject_and_where():
    """'RULE name · subject · line N: message'; a xacro source gives 'file:line', an
    expansion line says so, and without subject or line those parts are left out."""
    assert finding_line(_finding("I003", Severity.ERROR, "upper_arm", 33)) == (
        "I003 triangle-inequality · upper_arm · line 33: I003 message")
    assert finding_line(_finding("I003", Severity.ERROR, None, 12, file="urdf/arm.xacro",
                                 line_kind="xacro-source")) == (
        "I003 triangle-inequality · urdf/arm.xacro:12: I003 message")
    assert finding_line(_finding("D002", Severity.ERROR, "elbow", 40,
                                 line_kind="xacro-expansion")) == (
        "D002 mass-matrix-not-pd · elbow · expansion line 40: D002 message")
    assert finding_line(_finding("D010", Severity.WARNING)) == "D010 energy-drift: D010 message"


def test_tally_says_one_in_the_singular():
    """'1 error, 1 warning' but '0 errors, 2 warnings'; info has no plural."""
    assert tally({"error": 1, "warning": 1, "info": 1}) == "1 error, 1 warning, 1 info"
    assert tally({"error": 0, "warning": 2, "info": 5}) == "0 errors, 2 warnings, 5 info"


def test_verdict_names_the_worst_findings_first_and_counts_the_rest():
    """Errors before warnings, info left out of the reasons, at most REASONS named and
    the others counted; the headline tallies every finding."""
    findings = ([_finding("D010", Severity.WARNING, f"w{i}") for i in range(3)]
                + [_finding("P001", Severity.INFO)]
                + [_finding("I003", Severity.ERROR, f"e{i}") for i in range(3)])
    made = verdict(_report(findings))
    assert made.level == "errors"
    assert made.headline == "ERRORS: 3 errors, 3 warnings, 1 info"
    assert len(made.reasons) == REASONS + 1
    assert [r.split(":")[0] for r in made.reasons[:REASONS]] == ["error"] * 3 + ["warning"]
    assert made.reasons[0] == "error: I003 triangle-inequality · e0: I003 message"
    assert made.reasons[-1] == f"… and {6 - REASONS} more: see Findings"


def test_a_pass_says_why_and_counts_the_info():
    """No warning or error: PASS, with the number of info findings when there are some."""
    assert verdict(_report([])).reasons == ["no finding at warning or error"]
    made = verdict(_report([_finding("P001", Severity.INFO)] * 2))
    assert made.level == "pass" and made.headline == "PASS: 0 errors, 0 warnings, 2 info"
    assert made.reasons == ["no finding at warning or error; 2 for information"]


def test_key_numbers_read_the_evidence():
    """The smallest eigenvalue is the negated measure, the condition number has its
    limit, the drift its run, the capacity its joint and pose, the totals their mass."""
    options = CheckOptions(condition_limit=1e8, duration=2.0, drift_limit=1e-3)
    evidence = {"measured": {"min_eigenvalue_negated": -0.25, "condition": 1234.5},
                "poses": [0] * 7, "simulation": SimpleNamespace(drift=3.14e-7),
                "payload": {"capacity": (2.5, "elbow"), "frame": "tool0",
                            "capacity_pose": np.array([-0.004, 1.5]),
                            "capacity_method": "16 sampled poses"},
                "totals": {"mass": 6.5, "moving_mass": 1.5}}
    lines = key_numbers(evidence, options)
    assert lines == [
        "mass matrix over 7 sampled poses: smallest eigenvalue 0.25, condition number up "
        "to 1234 (limit 1e+08)",
        "energy drift 3.1e-07 over 2 s of an unforced rk4 run (tolerance 0.001)",
        "payload capacity 2.5 kg at tool0 (worst case over the joint ranges), limited by "
        "joint elbow at q = (0, 1.5); searched: 16 sampled poses",
        "mass 6.5 kg (1.5 kg moving)"]
    assert key_numbers({}, options) == []


def test_findings_table_is_worst_first_in_file_order():
    """Rows sorted by severity, ties kept in the order found; the line column is empty
    without a line; the row classes are the severities."""
    findings = [_finding("P001", Severity.INFO, line=3), _finding("D010", Severity.WARNING),
                _finding("I003", Severity.ERROR, "a", 9), _finding("D002", Severity.ERROR, "b")]
    (table,) = findings_section(_report(findings)).blocks
    assert isinstance(table, Table)
    assert [row[1] for row in table.rows] == ["I003 triangle-inequality",
                                              "D002 mass-matrix-not-pd", "D010 energy-drift",
                                              "P001 payload-holding-torque"]
    assert [row[3] for row in table.rows] == ["9", "", "", "3"]
    assert table.row_classes == ["error", "error", "warning", "info"]
    assert findings_section(_report([])).blocks == [Paragraph("No findings.")]


def test_produced_section_has_the_command_settings_exit_code_and_notes():
    """The command verbatim, the settings then the exit code under --fail-on and the
    versions; the description's loading notes as a note."""
    report = _report([_finding("D010", Severity.WARNING)], fail_on="warning",
                     command="robodyn check arm.urdf", settings=[("URDF", "arm.urdf")],
                     versions={"robodyn": "1.2.3", "pinocchio": "3.0.0"})
    code, facts = produced_section(report).blocks
    assert code == Code("robodyn check arm.urdf")
    assert isinstance(facts, Facts) and facts.items == [
        ("URDF", "arm.urdf"), ("exit code", "1 (fail on warning)"),
        ("versions", "robodyn 1.2.3, pinocchio 3.0.0")]
    report.result.description = SimpleNamespace(notes=["a", "b"])
    assert produced_section(report).blocks[-1] == Paragraph("loading: a; b", "note")


def test_pose_has_three_digits_or_is_empty():
    """'q = (0.123, -2)' from an array, '' from None."""
    assert pose(np.array([0.12345, -2.0])) == "q = (0.123, -2)"
    assert pose(None) == ""
