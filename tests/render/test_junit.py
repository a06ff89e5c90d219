"""render.junit: the XML parsed back with ElementTree: one suite per file, a failing case
per finding at or above --fail-on, one passing case for a file without, counts that add
up."""

from __future__ import annotations

from xml.etree import ElementTree as ET

import pytest

from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport, Finding, Severity
from robodyn.render.junit import render_junit


@pytest.fixture
def report() -> CheckReport:
    """a.urdf with an error (line 12, a hint) and a warning, b.urdf with an info finding,
    c.urdf clean."""
    return CheckReport(["a.urdf", "b.urdf", "c.urdf"], [
        Finding("a.urdf", "I003", Severity.ERROR, "forearm", "moments <break> & fail",
                hint="swap ixx and izz", line=12),
        Finding("a.urdf", "U002", Severity.WARNING, "base", "mass reads as grams"),
        Finding("b.urdf", "D011", Severity.INFO, None, "coupled model")])


def parsed(report: CheckReport, fail_on: str) -> ET.Element:
    text = render_junit(report, fail_on)
    assert text.startswith('<?xml version="1.0" encoding="UTF-8"?>\n')
    return ET.fromstring(text.split("\n", 1)[1])


def test_one_suite_per_file_in_order(report):
    """Every checked file is a test suite, in the report's order, its classname the file."""
    root = parsed(report, "error")
    assert root.tag == "testsuites" and root.get("name") == "robodyn check"
    assert [s.get("name") for s in root] == ["a.urdf", "b.urdf", "c.urdf"]
    for suite in root:
        assert {case.get("classname") for case in suite} == {suite.get("name")}


@pytest.mark.parametrize("fail_on, failing", [("error", {"a.urdf": 1}),
                                              ("warning", {"a.urdf": 2}),
                                              ("info", {"a.urdf": 2, "b.urdf": 1}),
                                              ("never", {})])
def test_the_findings_at_or_above_fail_on_are_the_failures(report, fail_on, failing):
    """Failures per suite are the findings at or above the threshold (none for never);
    a suite without one has one passing case; the totals are the sums."""
    root = parsed(report, fail_on)
    for suite in root:
        count = failing.get(suite.get("name"), 0)
        cases = suite.findall("testcase")
        assert int(suite.get("failures")) == count == len(suite.findall("testcase/failure"))
        assert int(suite.get("tests")) == len(cases) == max(1, count)
        if not count:
            assert cases[0].get("name") == f"no findings at or above {fail_on}"
    assert int(root.get("failures")) == sum(failing.values())
    assert int(root.get("tests")) == sum(int(s.get("tests")) for s in root)


def test_a_failure_names_rule_subject_and_says_where_and_what_to_do(report):
    """The case is named by code, rule name and element (the file for none); the failure
    carries the severity, the message (markup kept as text), its line and the hint."""
    root = parsed(report, "info")
    first = root[0].find("testcase")
    assert first.get("name") == f"I003 {RULES['I003'].name}: forearm"
    failure = first.find("failure")
    assert failure.get("type") == "error" and failure.get("message") == "moments <break> & fail"
    assert failure.text == "moments <break> & fail (line 12)\nhint: swap ixx and izz"
    whole_file = root[1].find("testcase")
    assert whole_file.get("name") == f"D011 {RULES['D011'].name}: b.urdf"
    assert whole_file.find("failure").text.startswith("coupled model\n")


def test_a_report_of_a_clean_file_passes():
    """A report without findings: one suite, one passing case, no failure."""
    root = parsed(CheckReport(["ok.urdf"], []), "warning")
    assert (root.get("tests"), root.get("failures")) == ("1", "0")
    assert root.find("testsuite/testcase/failure") is None
