"""The report's building blocks: a document's plots in reading order, frozen values,
defaults not shared between instances."""

from __future__ import annotations

import dataclasses

import pytest

from robodyn.reports.blocks import (
    Code,
    Document,
    Facts,
    Link,
    Paragraph,
    Plot,
    Section,
    Table,
    Verdict,
)


def _plot(key: str) -> Plot:
    return Plot(key, f"title of {key}", "<svg/>")


def test_plots_are_every_plot_of_every_section_in_order():
    """`Document.plots` walks the sections in order and, in each, the blocks in order,
    keeping the plots only."""
    sections = [
        Section("a", "A", [Paragraph("text"), _plot("one"), Table(["h"], [["x"]]), _plot("two")]),
        Section("b", "B", [Facts([("k", "v")]), Code("robodyn check")]),
        Section("c", "C", [_plot("three")]),
    ]
    document = Document("t", "s", Verdict("pass", "PASS", [], []), sections)
    assert [p.key for p in document.plots()] == ["one", "two", "three"]
    assert Document("t", "s", Verdict("pass", "PASS", [], []), []).plots() == []


def test_blocks_are_frozen_sections_are_not():
    """Blocks, links and verdicts cannot be changed once made; a section's blocks can
    be appended to (the builders do)."""
    for value, name in ((Link("x", "#x"), "href"), (Paragraph("p"), "text"),
                        (Plot("k", "t", "<svg/>"), "svg"),
                        (Verdict("pass", "PASS", [], []), "level")):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(value, name, "changed")
    section = Section("s", "S")
    section.blocks.append(Paragraph("added"))
    assert section.blocks == [Paragraph("added")]


def test_defaults_are_not_shared_between_instances():
    """Each section and table gets its own empty list by default (no list shared by
    every instance, which one append would change for all)."""
    one, other = Section("a", "A"), Section("b", "B")
    one.blocks.append(Code("x"))
    assert other.blocks == []
    assert Table(["h"], []).row_classes is not Table(["h"], []).row_classes
    assert Paragraph("p").kind == "" and Table(["h"], []).align == ""
