"""Findings: what a check says about a file, and the report that decides the exit code."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

from robodyn.errors import InputError


class Severity(IntEnum):
    """How bad a finding is; ordered, so `--fail-on` compares them."""

    INFO = 0
    WARNING = 1
    ERROR = 2

    @property
    def label(self) -> str:
        """'info', 'warning' or 'error'."""
        return self.name.lower()

    @staticmethod
    def parse(text: str) -> Severity:
        """A severity from its label ("error", "warning", "info"; any case).

        Raises:
            InputError: another text (a `fail_on` of the API is not checked by click).
        """
        try:
            return Severity[text.upper()]
        except (KeyError, AttributeError):
            raise InputError(f"--fail-on: {text!r} is not a severity",
                             "use one of error, warning, info, never") from None


@dataclass(frozen=True)
class Finding:
    """One problem (or fact) found in one file.

    Attributes:
        path: the file, as the user named it.
        rule: the rule's stable code ("I003").
        severity: how bad it is.
        subject: the link or joint concerned, or None for the whole file.
        message: what is wrong, with the numbers.
        hint: what to do about it.
        line: the line of the element concerned, or None.
        file: the file `line` is in when it is not `path` (an included xacro file).
        line_kind: what `line` counts: "urdf", "xacro-source", "xacro-expansion" (a
            line of the expanded text: the xacro source is unknown), "" without a line.
        calls: for a xacro source, the macro calls that produced the element,
            innermost first: (file, line, macro name).
    """

    path: str
    rule: str
    severity: Severity
    subject: str | None
    message: str
    hint: str = ""
    line: int | None = None
    file: str | None = None
    line_kind: str = "urdf"
    calls: tuple[tuple[str, int, str], ...] = ()

    @property
    def source(self) -> str:
        """The file `line` is in (an included xacro file, or `path`)."""
        return self.file or self.path

    @property
    def source_line(self) -> int | None:
        """`line` when it is a line of `source` (not of a xacro expansion), else None."""
        return None if self.line_kind == "xacro-expansion" else self.line

    @property
    def where(self) -> str:
        """The location as text: '12', 'urdf/common.xacro:12', 'expansion line 40', '-'."""
        if self.line is None:
            return "-"
        if self.line_kind == "xacro-expansion":
            return f"expansion line {self.line}"
        return f"{self.file}:{self.line}" if self.file and self.file != self.path \
            else str(self.line)


@dataclass
class FileResult:
    """What checking one file gave: its findings and the numbers measured on the way.

    Attributes:
        path: the file, as the user named it.
        findings: its findings, filtered by the options and inline suppressions.
        evidence: the measured numbers, pass or fail, by name (see
            `checks.context.Target.evidence`); empty when the file did not load.
        description: what the file says, or None when it could not be read.
        read: the files a worker process had read when it checked this one (its xacro
            includes, meshes…), which no output may replace; empty when checked here.
    """

    path: str
    findings: list[Finding]
    evidence: dict[str, Any] = field(default_factory=dict)
    description: Any = None
    read: tuple[str, ...] = ()

    @property
    def verdict(self) -> str:
        """"errors", "warnings" or "pass" (info findings do not count)."""
        worst = max((f.severity for f in self.findings), default=Severity.INFO)
        return {Severity.ERROR: "errors", Severity.WARNING: "warnings"}.get(worst, "pass")

    def counts(self) -> dict[str, int]:
        """Number of findings per severity label."""
        return count_severities(self.findings)


def count_severities(findings: list[Finding]) -> dict[str, int]:
    """Number of findings per severity label, worst first."""
    counts = {s.label: 0 for s in reversed(Severity)}
    for finding in findings:
        counts[finding.severity.label] += 1
    return counts


@dataclass
class CheckReport:
    """The findings of a check run over several files, in file order.

    Attributes:
        files: the files checked.
        findings: every file's findings, in file order.
        config: the configuration file used, or None.
        results: per file, its findings and evidence (`FileResult`), in file order.
    """

    files: list[str] = field(default_factory=list)
    findings: list[Finding] = field(default_factory=list)
    config: str | None = None
    results: list[FileResult] = field(default_factory=list)

    def counts(self) -> dict[str, int]:
        """Number of findings per severity label."""
        return count_severities(self.findings)

    def summary(self) -> dict[str, int | str | None]:
        """The JSON summary: files checked, findings per severity, the config file used."""
        return {"files": len(self.files), **self.counts(), "config": self.config}

    def by_file(self) -> dict[str, list[Finding]]:
        """Findings grouped by file, every checked file present."""
        grouped: dict[str, list[Finding]] = {path: [] for path in self.files}
        for finding in self.findings:
            grouped.setdefault(finding.path, []).append(finding)
        return grouped

    def tally(self) -> str:
        """'3 files: 1 error, 2 warnings, 0 info'."""
        counts = self.counts()
        files = len(self.files)
        return (f"{files} file{'s' * (files != 1)}: {counts['error']} "
                f"error{'s' * (counts['error'] != 1)}, {counts['warning']} "
                f"warning{'s' * (counts['warning'] != 1)}, {counts['info']} info")

    def exit_code(self, fail_on: str) -> int:
        """1 if any finding is at or above `fail_on` ("error", "warning", "never"), else 0."""
        if fail_on == "never":
            return 0
        threshold = Severity.parse(fail_on)
        return int(any(f.severity >= threshold for f in self.findings))
