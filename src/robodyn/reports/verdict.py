"""The top of a report: the verdict and its reasons, the findings, how it was made."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from robodyn.checks.capacity import pose_words
from robodyn.checks.rules import RULES
from robodyn.findings import Finding, Severity
from robodyn.reports.blocks import Block, Code, Facts, Paragraph, Section, Table, Verdict

if TYPE_CHECKING:
    from robodyn.checks.options import CheckOptions
    from robodyn.reports.record import RobotReport

REASONS = 4  # findings named in the verdict; the table has them all
HEADLINES = {"pass": "PASS", "warnings": "WARNINGS", "errors": "ERRORS"}


def finding_line(finding: Finding) -> str:
    """'I003 triangle-inequality · upper_arm_link · line 33: message'."""
    where = " · ".join(part for part in (finding.subject, _location(finding)) if part)
    return (f"{finding.rule} {RULES[finding.rule].name}" + (f" · {where}" if where else "")
            + f": {finding.message}")


def _location(finding: Finding) -> str:
    """'line 33', 'urdf/arm.xacro:12', 'expansion line 40', or '' without a line."""
    if finding.line is None:
        return ""
    where = finding.where
    return f"line {where}" if where.isdigit() else where


def tally(counts: dict[str, int]) -> str:
    """'1 error, 2 warnings, 0 info'."""
    return (f"{counts['error']} error{'s' * (counts['error'] != 1)}, {counts['warning']} "
            f"warning{'s' * (counts['warning'] != 1)}, {counts['info']} info")


def verdict(report: RobotReport) -> Verdict:
    """Pass, warnings or errors, with the findings that decide it and the key numbers."""
    result = report.result
    level = result.verdict
    serious = sorted((f for f in result.findings if f.severity > Severity.INFO),
                     key=lambda f: -f.severity)
    reasons = [f"{f.severity.label}: {finding_line(f)}" for f in serious[:REASONS]]
    if len(serious) > REASONS:
        reasons.append(f"… and {len(serious) - REASONS} more: see Findings")
    if not serious:
        reasons.append("no finding at warning or error" + (
            f"; {result.counts()['info']} for information" if result.counts()["info"] else ""))
    return Verdict(level, f"{HEADLINES[level]}: {tally(result.counts())}", reasons,
                   key_numbers(result.evidence, report.options))


def key_numbers(evidence: dict[str, Any], options: CheckOptions) -> list[str]:
    """The measured numbers a reader wants first: M, energy drift, payload capacity."""
    lines = []
    measured = evidence.get("measured", {})
    if "min_eigenvalue_negated" in measured:
        poses = len(evidence.get("poses", []))
        smallest = -measured["min_eigenvalue_negated"]
        line = (f"mass matrix over {poses} sampled poses: smallest eigenvalue {smallest:.4g}")
        if "condition" in measured:
            line += (f", condition number up to {measured['condition']:.4g} (limit "
                     f"{options.condition_limit:g})")
        lines.append(line)
    run = evidence.get("simulation")
    if run is not None:
        lines.append(f"energy drift {run.drift:.2g} over {options.duration:g} s of an "
                     f"unforced {options.integrator} run (tolerance {options.drift_limit:g})")
    capacity = evidence.get("payload", {}).get("capacity")
    if capacity is not None:
        frame = evidence["payload"]["frame"]
        pose = pose_words(evidence["payload"]["capacity_pose"])
        lines.append(f"payload capacity {capacity[0]:.4g} kg at {frame} (worst case over the "
                     f"joint ranges), limited by joint {capacity[1]} at q = ({pose}); "
                     f"searched: {evidence['payload']['capacity_method']}")
    totals = evidence.get("totals")
    if totals is not None:
        lines.append(f"mass {totals['mass']:.4g} kg ({totals['moving_mass']:.4g} kg moving)")
    return lines


def findings_section(report: RobotReport) -> Section:
    """Every finding with its hint, worst first (then in file order)."""
    findings = sorted(report.result.findings, key=lambda f: -f.severity)
    section = Section("findings", "Findings")
    if not findings:
        section.blocks.append(Paragraph("No findings."))
        return section
    rows = [[f.severity.label, f"{f.rule} {RULES[f.rule].name}", f.subject or "",
             f.where if f.line is not None else "", f.message, f.hint] for f in findings]
    section.blocks.append(Table(["severity", "rule", "subject", "line", "message", "hint"],
                                rows, "lllrll",
                                row_classes=[f.severity.label for f in findings]))
    return section


def produced_section(report: RobotReport) -> Section:
    """The command, inputs, settings and versions that produced the report."""
    result = report.result
    exit_line = (f"{report.exit_code} (fail on {report.fail_on})")
    blocks: list[Block] = [
        Code(report.command),
        Facts([*report.settings, ("exit code", exit_line),
               ("versions", ", ".join(f"{k} {v}" for k, v in report.versions.items()))]),
    ]
    if result.description is not None and result.description.notes:
        blocks.append(Paragraph("loading: " + "; ".join(result.description.notes), "note"))
    return Section("produced", "How this report was made", blocks)


def pose(values: np.ndarray | None) -> str:
    """'q = (0.1, −0.5, …)' of a sampled pose, or '' for none."""
    if values is None:
        return ""
    return "q = (" + ", ".join(f"{v:.3g}" for v in values) + ")"
