"""`robodyn diff` as SARIF and GitHub annotations: only the findings the change
introduced (a baseline, as linters use: a pull request is judged on what it adds)."""

from __future__ import annotations

from robodyn.changes.record import DiffResult
from robodyn.findings import CheckReport
from robodyn.render.diff_layout import headline, verdict
from robodyn.render.github import _data, _property, render_github
from robodyn.render.sarif import render_sarif


def introduced_report(result: DiffResult) -> CheckReport:
    """The introduced findings as a check report of the new file."""
    return CheckReport(files=[result.paths[0]], findings=list(result.introduced))


def render_diff_sarif(result: DiffResult) -> str:
    """SARIF 2.1.0 of the introduced findings."""
    return render_sarif(introduced_report(result), result.fail_on)


def render_diff_github(result: DiffResult) -> str:
    """`::error file=…` lines of the introduced findings, then the verdict."""
    lines = render_github(introduced_report(result), result.fail_on).splitlines()[:-1]
    for quantity, change, limit in result.exceeded:
        lines.append(f"::error file={_property(result.paths[0])},"
                     f"title={_property('robodyn diff --fail-above')}::"
                     + _data(f"{quantity} changed {change:.1f} % (limit {limit:g} %)"))
    lines += [f"robodyn diff {result.old} → {result.new}: {headline(result)}; "
              f"{verdict(result)}"]
    return "\n".join(lines) + "\n"
