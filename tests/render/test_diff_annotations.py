"""render.diff_annotations: SARIF and GitHub annotations of `robodyn diff` hold the
introduced findings only (a baseline), at the new file, as render.sarif and
render.github write them; the --fail-above quantities and the verdict follow."""

from __future__ import annotations

import json

from robodyn.findings import CheckReport, Finding, Severity
from robodyn.render.diff_annotations import (
    introduced_report,
    render_diff_github,
    render_diff_sarif,
)
from robodyn.render.diff_layout import headline, verdict
from robodyn.render.github import render_github
from robodyn.render.sarif import render_sarif

from diff_support import diff

INTRODUCED = [Finding("new.urdf", "I003", Severity.ERROR, "forearm", "broken", line=9),
              Finding("new.urdf", "U002", Severity.WARNING, "base", "grams")]
RESOLVED = [Finding("old.urdf", "D011", Severity.INFO, None, "coupled")]


def test_the_introduced_report_is_of_the_new_file_with_the_introduced_findings():
    """One file, the new side's; the introduced findings, in order; none resolved."""
    report = introduced_report(diff(introduced=INTRODUCED, resolved=RESOLVED))
    assert report.files == ["new.urdf"] and report.findings == INTRODUCED


def test_sarif_is_checks_sarif_of_the_introduced_findings():
    """The same log as check's SARIF of a report holding the introduced findings alone."""
    result = diff(introduced=INTRODUCED, resolved=RESOLVED)
    text = render_diff_sarif(result)
    assert text == render_sarif(CheckReport(["new.urdf"], INTRODUCED), "error")
    assert [r["ruleId"] for r in json.loads(text)["runs"][0]["results"]] == ["I003", "U002"]


def test_sarif_of_a_change_that_only_resolves_is_empty():
    """Resolved findings are no result."""
    log = json.loads(render_diff_sarif(diff(resolved=RESOLVED)))
    assert log["runs"][0]["results"] == []


def test_github_annotates_the_introduced_findings_then_gives_the_verdict():
    """check's annotation lines of the introduced findings (not check's tally), then one
    line: the two sides, the headline and the verdict."""
    result = diff(introduced=INTRODUCED, resolved=RESOLVED)
    lines = render_diff_github(result).splitlines()
    check = render_github(CheckReport(["new.urdf"], INTRODUCED), "error").splitlines()
    assert lines[:2] == check[:2] and check[2].startswith("robodyn check:")
    assert len(lines) == 3
    assert lines[2] == f"robodyn diff old.urdf → new.urdf: {headline(result)}; {verdict(result)}"
    assert "D011" not in "\n".join(lines)


def test_a_limit_exceeded_is_an_error_annotation_on_the_new_file():
    """Each --fail-above quantity over its limit: an ::error at the new file, titled by
    the option, its change and limit in the message; the verdict says exit 1."""
    result = diff(exceeded=[("gravity", 50.04, 10.0), ("peak-torque", 12.5, 2.5)])
    lines = render_diff_github(result).splitlines()
    assert lines[:2] == [
        "::error file=new.urdf,title=robodyn diff --fail-above::gravity changed 50.0 %25 "
        "(limit 10 %25)",
        "::error file=new.urdf,title=robodyn diff --fail-above::peak-torque changed 12.5 %25 "
        "(limit 2.5 %25)"]
    assert lines[2].endswith("exit 1: gravity changed 50.0 % (limit 10 %); peak-torque "
                             "changed 12.5 % (limit 2.5 %)")


def test_a_new_file_with_commas_and_colons_is_escaped_as_a_property():
    """The new side's path is a property: its ':' and ',' escaped."""
    result = diff(paths=("a:b,c.urdf", "old.urdf"), exceeded=[("gravity", 20.0, 10.0)])
    assert render_diff_github(result).startswith("::error file=a%3Ab%2Cc.urdf,title=")
