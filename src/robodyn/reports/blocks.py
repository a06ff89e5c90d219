"""The parts a report is made of, before it is HTML or Markdown.

Section builders (`verdict`, `model`, `diagnostics`, `holding`, `trajectory`, …) turn a
`RobotReport` into these; `html` and `markdown` write them. Every string here is plain
text (names straight from the URDF included): the writers escape it for their format.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Link:
    """A table cell or line that links to another page or an anchor."""

    text: str
    href: str


Cell = str | Link


@dataclass(frozen=True)
class Table:
    """A table: a header row, rows of cells, and per column "l" or "r" alignment.

    Attributes:
        row_classes: per row, a class for styling ("error", "warning", "pass"), or "".
    """

    header: list[str]
    rows: Sequence[Sequence[Cell]]
    align: str = ""
    caption: str = ""
    row_classes: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class Paragraph:
    """A paragraph of text; `kind` "note" is set apart (what was not judged, and why)."""

    text: str
    kind: str = ""


@dataclass(frozen=True)
class Facts:
    """Name–value pairs (inputs, versions, totals)."""

    items: list[tuple[str, str]]


@dataclass(frozen=True)
class Code:
    """A command line, shown verbatim."""

    text: str


@dataclass(frozen=True)
class Plot:
    """A plot as SVG text.

    Attributes:
        key: a file-name-safe name, unique in its report ("energy", "holding").
        title: what it shows, one line (the image's alternative text).
        svg: the SVG document matplotlib wrote.
        caption: how to read it.
    """

    key: str
    title: str
    svg: str
    caption: str = ""


Block = Table | Paragraph | Facts | Code | Plot


@dataclass
class Section:
    """A titled part of a report; `anchor` is unique in its document."""

    anchor: str
    title: str
    blocks: list[Block] = field(default_factory=list)


@dataclass(frozen=True)
class Verdict:
    """The first thing a reader sees.

    Attributes:
        level: "pass", "warnings" or "errors".
        headline: "ERRORS: 1 error, 1 warning, 0 info".
        reasons: the findings that decide it, worst first, one line each.
        evidence: the key measured numbers, one line each.
    """

    level: str
    headline: str
    reasons: list[str]
    evidence: list[str]


@dataclass
class Document:
    """One robot's report."""

    title: str
    subtitle: str
    verdict: Verdict
    sections: list[Section]

    def plots(self) -> list[Plot]:
        """Every plot, in order."""
        return [block for section in self.sections for block in section.blocks
                if isinstance(block, Plot)]
