"""A robot's report as a `Document`: the verdict first, then the evidence, section by
section; and the index of a check over several robots."""

from __future__ import annotations

from typing import TYPE_CHECKING

from robodyn.reports.blocks import Cell, Code, Document, Link, Paragraph, Section, Table, Verdict
from robodyn.reports.diagnostics import diagnostics_section
from robodyn.reports.holding import holding_section
from robodyn.reports.measured import measured_section
from robodyn.reports.model import model_section
from robodyn.reports.targets import targets_section
from robodyn.reports.trajectory import trajectory_section
from robodyn.reports.verdict import (
    HEADLINES,
    finding_line,
    findings_section,
    produced_section,
    tally,
    verdict,
)

if TYPE_CHECKING:
    from robodyn.reports.record import RobotReport


def build_document(report: RobotReport, plots: bool = True) -> Document:
    """The document of one `RobotReport`; `plots` False leaves the plots out."""
    sections = [findings_section(report), model_section(report),
                diagnostics_section(report, plots), holding_section(report, plots)]
    for run in (trajectory_section(report, plots), measured_section(report, plots),
                targets_section(report, plots)):
        if run is not None:
            sections.append(run)
    sections.append(produced_section(report))
    if not plots:
        sections[0].blocks.append(Paragraph(
            "The plots are in the report written to a file (-o FILE.html or FILE.md).",
            "note"))
    return Document(f"robodyn report: {report.title}", report.result.path, verdict(report),
                    sections)


def build_index(reports: list[RobotReport], pages: list[str], command: str, fail_on: str,
                exit_code: int) -> Document:
    """The index of a check over several robots: one row per robot, linking its page.

    Args:
        reports: the `RobotReport` of each file, in order.
        pages: the relative link of each one's page (or its anchor).
        command: the command line that produced the index.
        fail_on: the check's --fail-on; exit_code: what it exits with.
    """
    counts = {"error": 0, "warning": 0, "info": 0}
    rows: list[list[Cell]] = []
    classes: list[str] = []
    for report, page in zip(reports, pages, strict=True):
        result = report.result
        mine = result.counts()
        for key in counts:
            counts[key] += mine[key]
        serious = sorted((f for f in result.findings if f.severity.label != "info"),
                         key=lambda f: -f.severity)
        rows.append([Link(result.path, page), report.title, HEADLINES[result.verdict],
                     str(mine["error"]), str(mine["warning"]), str(mine["info"]),
                     finding_line(serious[0]) if serious else ""])
        classes.append({"errors": "error", "warnings": "warning"}.get(result.verdict, "pass"))
    level = ("errors" if counts["error"] else "warnings" if counts["warning"] else "pass")
    failing = [r.result.path for r in reports if r.result.verdict != "pass"]
    files = len(reports)
    plural = "s" * (files != 1)
    reasons = ([f"{len(failing)} of {files} file{plural} "
                f"{'has' if len(failing) == 1 else 'have'} errors or warnings: "
                + ", ".join(failing)] if failing else
               [f"{'all ' * (files != 1)}{files} file{plural} "
                f"pass{'es' * (files == 1)}: no finding at warning or error"])
    table = Table(["file", "robot", "verdict", "errors", "warnings", "info", "first reason"],
                  rows, "lllrrrl", row_classes=classes)
    made = Section("produced", "How this index was made", [
        Code(command), Paragraph(f"exit code {exit_code} (fail on {fail_on})")])
    summary = Section("robots", "Robots", [table])
    headline = f"{HEADLINES[level]}: {files} file{plural}, {tally(counts)}"
    return Document("robodyn check", f"{files} file{plural}", Verdict(level, headline, reasons, []),
                    [summary, made])
