"""A report's document: its sections in order, the plot-less variant, and the index of
several robots (counts, verdict, links), on hand-made check results."""

from __future__ import annotations

from types import SimpleNamespace

from robodyn.checks.options import CheckOptions
from robodyn.findings import FileResult, Finding, Severity
from robodyn.reports import document as D
from robodyn.reports.blocks import Code, Link, Paragraph, Plot, Section, Table
from robodyn.reports.record import RobotReport


def _report(path: str, *severities: Severity, name: str | None = None) -> RobotReport:
    findings = [Finding(path, "D010" if s else "P001", s, None, f"{s.label} message")
                for s in severities]
    result = FileResult(path, findings)
    if name is not None:
        result.description = SimpleNamespace(name=name, notes=[])
    return RobotReport(result, CheckOptions(), command="robodyn check")


def test_sections_come_in_reading_order():
    """Findings, model, diagnostics, holding, then the run sections there are, then how
    it was made; title and subtitle from the robot and its path."""
    document = D.build_document(_report("robots/arm.urdf", name="arm"))
    assert [s.anchor for s in document.sections] == [
        "findings", "model", "diagnostics", "holding", "produced"]
    assert (document.title, document.subtitle) == ("robodyn report: arm", "robots/arm.urdf")
    assert document.verdict.level == "pass"


def test_run_sections_are_added_when_they_exist(monkeypatch):
    """A trajectory, measured-torque and targets section each sit between holding and
    how it was made, in that order; None leaves one out."""
    for name, anchor in (("trajectory_section", "trajectory"),
                         ("measured_section", None), ("targets_section", "targets")):
        monkeypatch.setattr(D, name, lambda report, plots, anchor=anchor: (
            None if anchor is None else Section(anchor, anchor, [Plot(anchor, "t", "<svg/>")])))
    document = D.build_document(_report("a.urdf"))
    assert [s.anchor for s in document.sections][3:] == [
        "holding", "trajectory", "targets", "produced"]
    assert [p.key for p in document.plots()] == ["trajectory", "targets"]


def test_without_plots_a_note_says_where_they_are(monkeypatch):
    """plots=False: the findings section ends with a note pointing to a report file, and
    the sections are asked for no plot."""
    asked = []
    monkeypatch.setattr(D, "trajectory_section",
                        lambda report, plots: asked.append(plots))
    document = D.build_document(_report("a.urdf"), plots=False)
    assert asked == [False]
    assert document.sections[0].blocks[-1] == Paragraph(
        "The plots are in the report written to a file (-o FILE.html or FILE.md).", "note")
    assert document.plots() == []


def test_index_rows_count_and_link_each_robot():
    """One row per robot linking its page, with its counts and its first serious
    finding; the totals and the failing files make the verdict."""
    reports = [_report("ok.urdf", Severity.INFO, name="ok"),
               _report("warn.urdf", Severity.WARNING, Severity.INFO),
               _report("bad.urdf", Severity.WARNING, Severity.ERROR, name="bad")]
    index = D.build_index(reports, ["ok.html", "warn.html", "bad.html"], "robodyn check x",
                          "error", 1)
    (table,) = index.sections[0].blocks
    assert isinstance(table, Table)
    assert [row[0] for row in table.rows] == [Link("ok.urdf", "ok.html"),
                                              Link("warn.urdf", "warn.html"),
                                              Link("bad.urdf", "bad.html")]
    assert [row[1:6] for row in table.rows] == [
        ["ok", "PASS", "0", "0", "1"], ["warn.urdf", "WARNINGS", "0", "1", "1"],
        ["bad", "ERRORS", "1", "1", "0"]]
    assert table.rows[0][6] == "" and table.rows[2][6] == "D010 energy-drift: error message"
    assert table.row_classes == ["pass", "warning", "error"]
    assert index.verdict.level == "errors"
    assert index.verdict.headline == "ERRORS: 3 files, 1 error, 2 warnings, 2 info"
    assert index.verdict.reasons == [
        "2 of 3 files have errors or warnings: warn.urdf, bad.urdf"]
    assert index.sections[1].blocks == [Code("robodyn check x"),
                                        Paragraph("exit code 1 (fail on error)")]


def test_an_index_of_passing_files_passes():
    """Only info findings: PASS, the headline's one file in the singular."""
    index = D.build_index([_report("a.urdf", Severity.INFO)], ["#a"], "c", "warning", 0)
    assert index.verdict.level == "pass"
    assert index.verdict.headline == "PASS: 1 file, 0 errors, 0 warnings, 1 info"
    assert index.verdict.reasons == ["1 file passes: no finding at warning or error"]
    assert index.subtitle == "1 file"


def test_an_index_of_one_failing_file_counts_in_the_singular():
    """One file with a warning: "1 of 1 file has …", and the subtitle "1 file"."""
    index = D.build_index([_report("w.urdf", Severity.WARNING)], ["#w"], "c", "warning", 1)
    assert index.verdict.reasons == ["1 of 1 file has errors or warnings: w.urdf"]
    assert index.subtitle == "1 file"
