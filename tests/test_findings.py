"""robodyn.findings: severities, the tally and the exit code check's contract gives."""

from __future__ import annotations

import pytest

from robodyn.errors import InputError
from robodyn.findings import CheckReport, Finding, Severity, count_severities


def finding(path: str, severity: Severity, rule: str = "I001") -> Finding:
    return Finding(path, rule, severity, "arm", "what", "how")


def test_severities_are_ordered_and_read_from_their_labels():
    assert Severity.INFO < Severity.WARNING < Severity.ERROR
    assert [Severity.parse(s.label) for s in Severity] == list(Severity)
    with pytest.raises(InputError, match="'fatal' is not a severity"):
        Severity.parse("fatal")


REPORT = CheckReport(["a.urdf", "b.urdf", "c.urdf"], [
    finding("a.urdf", Severity.WARNING), finding("a.urdf", Severity.INFO),
    finding("c.urdf", Severity.WARNING)], "robodyn.toml")


def test_counts_tally_and_summary():
    assert count_severities(REPORT.findings) == {"error": 0, "warning": 2, "info": 1}
    assert REPORT.tally() == "3 files: 0 errors, 2 warnings, 1 info"
    assert CheckReport(["a.urdf"]).tally() == "1 file: 0 errors, 0 warnings, 0 info"
    assert REPORT.summary() == {"files": 3, "error": 0, "warning": 2, "info": 1,
                                "config": "robodyn.toml"}


def test_findings_by_file_keep_every_checked_file():
    grouped = REPORT.by_file()
    assert list(grouped) == ["a.urdf", "b.urdf", "c.urdf"] and grouped["b.urdf"] == []
    assert [f.severity for f in grouped["a.urdf"]] == [Severity.WARNING, Severity.INFO]


@pytest.mark.parametrize(("fail_on", "code"), [("error", 0), ("warning", 1), ("info", 1),
                                               ("never", 0)])
def test_the_exit_code_is_the_worst_finding_against_fail_on(fail_on, code):
    assert REPORT.exit_code(fail_on) == code
    errors = CheckReport(["a.urdf"], [finding("a.urdf", Severity.ERROR)])
    assert errors.exit_code("error") == 1 and errors.exit_code("never") == 0


@pytest.mark.parametrize("fail_on", ["severe", "", None])
def test_an_unknown_fail_on_is_an_input_error(fail_on):
    """exit_code("severe") (the API's fail_on, which no click.Choice checks) is an
    InputError listing the severities, not a bare KeyError from the enum."""
    with pytest.raises(InputError, match=r"^--fail-on: .* is not a severity") as caught:
        REPORT.exit_code(fail_on)  # type: ignore[arg-type]
    assert "error, warning, info, never" in str(caught.value)
