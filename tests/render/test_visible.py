"""No control character, C1 control or bidi override from a file survives raw in any
output: error lines, warnings, every check format, every calculation format, reports."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robodyn.changes.record import DiffResult, WorstDelta
from robodyn.changes.semantic import Change
from robodyn.cli import cli
from robodyn.errors import inline, one_line, visible
from robodyn.findings import CheckReport, Finding, Severity
from robodyn.render import (
    CALCULATION_FORMATS,
    CHECK_FORMATS,
    calculation_renderer,
    check_renderer,
    diff_renderer,
)
from robodyn.reports.pages import check_pages
from robodyn.results import Column, Result
from robodyn.values.units import TORQUE

from support import DATA

# Written out here, not taken from robodyn: C0 but tab and newline, DEL, C1, the line and
# paragraph separators, and the bidi marks, embeddings, overrides and isolates.
UNSAFE = ({*range(0x00, 0x09), *range(0x0B, 0x20), *range(0x7F, 0xA0), 0x2028, 0x2029,
           0x061C, 0x200E, 0x200F, *range(0x202A, 0x202F), *range(0x2066, 0x206A)})
HOSTILE = st.text(st.sampled_from([*map(chr, sorted(UNSAFE)), "a", "é", "τ", " ", "\\",
                                   "<", "&", "|", "%", ",", '"']), min_size=1, max_size=16)


def raw(text: str, allowed: str = "\t\n") -> list[str]:
    """The unsafe characters left in `text`."""
    return [c for c in text if ord(c) in UNSAFE and c not in allowed]


def test_visible_escapes_exactly_the_unsafe_characters():
    """Every unsafe code point is escaped, tab and newline kept, other text unchanged."""
    for code in UNSAFE:
        assert raw(visible(chr(code))) == []
        assert raw(visible(chr(code), json=True)) == []
        assert raw(one_line(chr(code)), allowed="") == []
    assert visible("a\tb\nc τ·² é") == "a\tb\nc τ·² é"
    assert visible("\u202e", json=True) == "\\u202e" and visible("\x85") == "\\x85"


def report_of(path: str, subject: str, message: str, hint: str) -> CheckReport:
    """A check report of one file with one finding of each severity."""
    findings = [Finding(path, "S001", Severity.ERROR, subject, message, hint, 3, path),
                Finding(path, "I003", Severity.WARNING, subject, message, hint, None),
                Finding(path, "U002", Severity.INFO, None, message, hint, 7, None,
                        "xacro-source", ((path, 2, subject),))]
    return CheckReport(files=[path], findings=findings, config=path)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(HOSTILE, HOSTILE, HOSTILE, HOSTILE)
@pytest.mark.parametrize("fmt", sorted(CHECK_FORMATS))
def test_no_unsafe_character_survives_a_check_format(fmt, path, subject, message, hint):
    """Paths, subjects, messages and hints with controls and bidi marks: none raw in any
    check format; the JSON ones still parse."""
    text = check_renderer(fmt)(report_of(path, subject, message, hint), "error")
    assert raw(text) == [], fmt
    if fmt in ("json", "sarif"):
        json.loads(text)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(HOSTILE, HOSTILE, HOSTILE)
@pytest.mark.parametrize("fmt", sorted(CALCULATION_FORMATS))
def test_no_unsafe_character_survives_a_calculation_format(fmt, robot, joint, note):
    """Robot and joint names, notes and warnings: none raw in table, json, csv or md."""
    column = Column("tau", "τ", np.array([1.5]), (TORQUE,))
    result = Result("gravity", robot, [joint], [column], notes=[note], warnings=[note],
                    inputs={"q": [0.0], "units": {"q": ["rad"]}})
    text = calculation_renderer(fmt)(result)
    assert raw(text) == [], fmt
    if fmt == "json":
        assert json.loads(text)["joints"] == [joint]  # JSON's own escape: the name itself


@pytest.mark.parametrize("fmt", ["md", "html"])
def test_no_unsafe_character_survives_a_check_report_page(fmt):
    """check --format md/html on stdout (the full report) escapes them too."""
    from robodyn.checks.options import CheckOptions
    from robodyn.findings import FileResult
    from robodyn.reports.robot_report import from_check

    bad = "arm\u202e\x85\x1b[2J"
    result = FileResult(bad, report_of(bad, bad, bad, bad).findings)
    page = from_check(result, CheckOptions(collect=True), "error", "robodyn check", None)
    assert raw(check_pages([page, page], None, fmt, "robodyn check", "error", 1)) == []


def test_mesh_bytes_and_bidi_names_reach_no_output_raw(tmp_path, monkeypatch):
    """A mesh holding NUL, DEL and ESC (its parse error quotes them) and a URDF joint named
    with U+202E and a C1 control: escaped on stdout, on stderr, in every check format,
    the report, and in a CSV run's header; check fails on the name (S016)."""
    monkeypatch.chdir(tmp_path)
    shutil.copytree(DATA / "mesharm_description", "m")
    Path("m/meshes/forearm.obj").write_bytes(b"v 1 2 3\nv 1 x\x00\x7f\x1b[31m\nf 1 2 3\n")
    runner = CliRunner()
    for fmt in ("text", "github", "sarif", "junit", "json", "md", "html"):
        result = runner.invoke(cli, ["check", "m/urdf/mesharm.urdf.xacro", "--format", fmt,
                                     "--fail-on", "warning"])
        assert result.exit_code == 1 and "forearm.obj" in result.stdout, result.output
        assert raw(result.stdout) == [] and raw(result.stderr) == [], fmt
    urdf = (DATA.parent.parent / "robots/pendulum.urdf").read_text()
    Path("bidi.urdf").write_text(urdf.replace('"pivot"', '"pi\u202e\x85vot"'))
    for args in (["gravity", "bidi.urdf", "--q", "0"], ["joints", "bidi.urdf"],
                 ["check", "bidi.urdf", "--format", "html"],
                 ["simulate", "bidi.urdf", "--q0", "0", "--duration", "0.01", "--dt",
                  "0.005", "-o", "-"], ["gravity", "bidi.urdf", "--q", "0 0"]):
        result = runner.invoke(cli, args)
        assert result.exit_code in ((1,) if args[0] == "check" else (0, 3)), result.output
        assert raw(result.stdout) == [] and raw(result.stderr) == [], args
    assert runner.invoke(cli, ["report", "bidi.urdf", "-o", "r.md"]).exit_code == 0
    written = [p.read_text() for p in Path(".").glob("r*") if p.is_file()]
    written += [p.read_text() for p in Path("r-plots").glob("*")]
    assert written and all(raw(text) == [] for text in written)


def test_a_csv_header_bidi_override_is_escaped_in_the_error_line(tmp_path):
    """A trajectory column 'q_\\u202epivot': the one Error line shows it escaped."""
    run = tmp_path / "b.csv"
    run.write_text("t,q_\u202epivot\n0,0\n0.1,0\n", encoding="utf-8")
    result = CliRunner().invoke(cli, ["inverse", "pendulum", "--trajectory", str(run)])
    assert result.exit_code == 3 and raw(result.stderr, allowed="\n") == [], result.stderr
    assert "\\u202e" in result.stderr and len(result.stderr.strip().splitlines()) == 1


# Any text, newlines, carriage returns and tabs included: a name from a file.
LINE_BREAKING = st.text(st.sampled_from([*map(chr, sorted(UNSAFE)), "\n", "\r", "\t", "a",
                                         "é", "|", "%", ",", '"', "\\"]),
                        min_size=1, max_size=12)


def lines_of(text: str) -> list[str]:
    """`text`'s lines as any reader splits them (\\r, \\x85, U+2028 included)."""
    return text.splitlines()


def gravity_result(joint: str, robot: str, note: str) -> Result:
    """A gravity result of two joints, the first named `joint`."""
    column = Column("tau", "τ", np.array([1.5, 2.0]), (TORQUE, TORQUE))
    return Result("gravity", robot, [joint, "b"], [column], notes=[note], warnings=[note],
                  inputs={"q": [0.0, 0.0], "units": {"q": ["rad", "rad"]}})


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(LINE_BREAKING, LINE_BREAKING, LINE_BREAKING)
@pytest.mark.parametrize("fmt", ["table", "md", "csv"])
def test_a_name_with_line_breaks_stays_on_its_row(fmt, joint, robot, note):
    """A joint, robot or note holding newlines or any control character: as many lines
    as with plain names, the joint's row one line, nothing raw; JSON keeps the name."""
    render = calculation_renderer(fmt, output="file")
    text = render(gravity_result(joint, robot, note))
    plain = render(gravity_result("j", "r", "n"))
    assert len(lines_of(text)) == len(lines_of(plain)), text
    assert raw(text) == [] and "\t" not in text
    row = [line for line in lines_of(text) if "1.5" in line]
    assert len(row) == 1 and (fmt != "table" or inline(joint) in row[0]), row
    data = json.loads(calculation_renderer("json")(gravity_result(joint, robot, note)))
    assert data["joints"][0] == joint


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(LINE_BREAKING, LINE_BREAKING, LINE_BREAKING)
def test_a_finding_with_line_breaks_is_one_annotation_and_one_sarif_line(subject, message,
                                                                        hint):
    """check --format github: one line per finding plus the tally; SARIF's message texts
    hold no control character (newline included) once parsed."""
    report = report_of("robot.urdf", subject, message, hint)
    github = check_renderer("github")(report, "error")
    assert len(lines_of(github)) == len(report.findings) + 1, github
    assert raw(github, allowed="\n") == [] and "\t" not in github
    sarif = json.loads(check_renderer("sarif")(report, "error"))
    for found in sarif["runs"][0]["results"]:
        assert raw(found["message"]["text"], allowed="") == [], found
    junit = check_renderer("junit")(report, "error")
    assert raw(junit, allowed="\n") == []


def diff_result(joint: str, message: str) -> DiffResult:
    """A diff of one renamed joint `joint` and one introduced finding about it."""
    worst = WorstDelta(joint, 0.5, [0.0], 0.1)
    finding = Finding("new.urdf", "S001", Severity.ERROR, joint, message, message, 3)
    return DiffResult("old.urdf", "new.urdf", ("new.urdf", "old.urdf"),
                      [Change(joint, "joint", "name", "elbow", joint)], {}, {"elbow": joint},
                      [joint], ["revolute"], (1.0, 2.0), ([0.0] * 3, [0.0] * 3),
                      {"q": [0.0], "old": [1.0], "new": [1.5], "delta": [0.5],
                       "worst": [worst]},
                      {"old": None, "new": None, "frame": None},
                      {k: {"min": 1.0, "median": 1.0, "max": 1.0} for k in ("old", "new")},
                      None, [finding], [], notes=[message])


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(LINE_BREAKING, LINE_BREAKING)
@pytest.mark.parametrize("fmt", ["table", "md", "github", "sarif"])
def test_a_diff_of_a_name_with_line_breaks_keeps_its_rows(fmt, joint, message):
    """robodyn diff with a joint renamed to any text: as many lines as a plain rename,
    nothing raw; SARIF's messages one line once parsed; JSON keeps the name."""
    render = diff_renderer(fmt)
    text, plain = render(diff_result(joint, message)), render(diff_result("j", "m"))
    assert raw(text, allowed="\n") == [] and "\t" not in text
    if fmt == "sarif":
        for found in json.loads(text)["runs"][0]["results"]:
            assert raw(found["message"]["text"], allowed="") == []
    else:
        assert len(lines_of(text)) == len(lines_of(plain)), text
    data = json.loads(diff_renderer("json")(diff_result(joint, message)))
    assert data["changes"][0]["element"] == joint


def test_a_joint_name_with_a_newline_is_one_row_of_gravity_and_check(tmp_path):
    """The tester's URDF: a joint named 'el\\x9b2Jbow&#10;x' (C1 control, character
    reference of a newline): one row of gravity's table, md and csv, escaped as \\n, and
    one name in the report's HTML and Markdown (tables, findings, plot labels)."""
    urdf = (DATA.parent.parent / "robots/pendulum.urdf").read_text()
    path = tmp_path / "nl.urdf"
    path.write_text(urdf.replace('"pivot"', '"el\u009b2Jbow&#10;x"'))
    runner = CliRunner()
    for fmt in ("table", "md", "csv"):
        result = runner.invoke(cli, ["gravity", str(path), "--q", "0", "--format", fmt])
        assert result.exit_code == 0, result.output
        rows = [line for line in lines_of(result.stdout) if "bow" in line]
        shown = "el\\x9b2Jbow\\nx" if fmt != "md" else "el\\\\x9b2Jbow\\\\nx"  # md: \\ is \
        assert len(rows) == 1 and shown in rows[0], result.stdout
        assert not any(line.startswith("x") for line in lines_of(result.stdout))
    for page in ("r.html", "r.md"):  # the report's tables, findings and plots' labels
        assert runner.invoke(cli, ["report", str(path), "-o", str(tmp_path / page)]
                             ).exit_code == 0
        written = [(tmp_path / page).read_text()] + [
            svg.read_text() for svg in tmp_path.glob("r-plots/*.svg")]
        assert any("el\\x9b2Jbow\\nx" in text for text in written)
        assert not any("Jbow\n" in text or "Jbow x" in text for text in written), page


def test_the_check_formats_copy_escapes_findings_and_leaves_the_evidence():
    """`visible_report`: the files, findings and config of a check report come back with
    their controls escaped; the per-file evidence (which no check format prints) is not
    walked, so the copy has none, and the report itself is untouched."""
    from robodyn.findings import CheckReport, FileResult, Finding, Severity
    from robodyn.render import visible_report

    finding = Finding("a\nb.urdf", "S016", Severity.ERROR, "el\x1bbow", "bad \u202e name",
                      "rename it")
    result = FileResult("a\nb.urdf", [finding], {"payload": {"names": ["el\x1bbow"]}}, None)
    report = CheckReport(["a\nb.urdf"], [finding], "robodyn\t.toml", [result])
    shown = visible_report(report)
    assert shown.files == ["a\\nb.urdf"] and shown.config == "robodyn\\t.toml"
    (copy,) = shown.findings
    assert (copy.path, copy.subject, copy.message) == ("a\\nb.urdf", "el\\x1bbow",
                                                       "bad \\u202e name")
    assert shown.results == [] and report.results == [result]
    assert report.findings[0].subject == "el\x1bbow"
