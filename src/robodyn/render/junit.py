"""JUnit XML: one test suite per file, one test case per finding at or above --fail-on."""

from __future__ import annotations

from xml.etree import ElementTree as ET

from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport, Severity


def render_junit(report: CheckReport, fail_on: str) -> str:
    """Findings at or above `fail_on` are failures; a clean file is one passing case."""
    threshold = None if fail_on == "never" else Severity.parse(fail_on)
    suites = ET.Element("testsuites", name="robodyn check")
    total = failed = 0
    for path, findings in report.by_file().items():
        failing = [f for f in findings if threshold is not None and f.severity >= threshold]
        suite = ET.SubElement(suites, "testsuite", name=path,
                              tests=str(max(1, len(failing))), failures=str(len(failing)))
        for f in failing:
            where = f" (line {f.where})" if f.line is not None else ""
            case = ET.SubElement(suite, "testcase", classname=path,
                                 name=f"{f.rule} {RULES[f.rule].name}: {f.subject or path}")
            failure = ET.SubElement(case, "failure", type=f.severity.label,
                                    message=f.message)
            failure.text = f"{f.message}{where}\nhint: {f.hint}"
        if not failing:
            ET.SubElement(suite, "testcase", classname=path,
                          name=f"no findings at or above {fail_on}")
        total += max(1, len(failing))
        failed += len(failing)
    suites.set("tests", str(total))
    suites.set("failures", str(failed))
    ET.indent(suites)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(suites, "unicode") + "\n"
