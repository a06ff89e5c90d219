"""render.diff_markdown: the pull-request comment of `robodyn diff`: what a reader sees
once a CommonMark renderer (markdown-it, with GitHub's tables) shows it, its sections,
and a cut comment that stays within its limit, keeps its lists in their order of
priority, and names exactly what it leaves out (counted in the text itself)."""

from __future__ import annotations

import re

import pytest
from lxml import html
from markdown_it import MarkdownIt

from robodyn.changes.record import DiffResult, WorstDelta
from robodyn.changes.semantic import Change
from robodyn.findings import Finding, Severity
from robodyn.render.diff_layout import headline, verdict
from robodyn.render.diff_markdown import (
    COMPACT,
    MARKER,
    _code,
    _escape,
    render_diff_markdown,
)

from diff_support import diff


def test_escape_leaves_no_markup_pipe_or_line_break():
    """Tags and entities as text, pipes and backticks escaped, a line break a space."""
    assert _escape("<b>a&b</b>|`x`\nend") == "&lt;b&gt;a&amp;b&lt;/b&gt;\\|\\`x\\` end"


def shown(markdown: str) -> html.HtmlElement:
    """The comment as a CommonMark renderer with GitHub's tables shows it (markdown-it,
    an independent parser), as parsed HTML to read the text from."""
    return html.fragment_fromstring(
        MarkdownIt("commonmark").enable("table").render(markdown), create_parent="div")


def test_names_show_as_they_are_in_title_summary_and_cells():
    """What a reader sees once GitHub renders the comment: the two sides in the title
    as named (a code span shows entities and backslashes literally, so none may be
    added there), a <summary> without backslashes (raw HTML shows them), and cells with
    their pipes, tags and backticks as text."""
    run = {"path": "runs/a|b.csv", "peak_tau": {"old": [2.0, 1.0], "new": [3.0, 1.0]},
           "rms_tau": {"old": [1.0, 0.0], "new": [0.5, 0.5]},
           "peak_effort_ratio": {"old": [0.2, 0.1], "new": [0.3, 0.1]}}
    old, new = "HEAD~1:robots/<a>&b|c.urdf", "x`y`.urdf"
    result = diff(old=old, new=new, trajectory=run, changes=[
        Change("<b>link|1</b>", "link", "mass", 1.0, 2.0)])
    page = shown(render_diff_markdown(result))
    title = page.find(".//h3")
    assert [code.text_content() for code in title.findall("code")] == [old, new]
    assert title.text_content() == f"robodyn diff: {old} → {new}"
    assert "run runs/a|b.csv" in [s.text_content() for s in page.iter("summary")]
    cells = [td.text_content() for td in page.find(".//table").iter("td")]
    assert cells[:3] == ["<b>link|1</b>", "link", "mass [kg]"]


def test_a_cut_gravity_summary_shows_its_bars():
    """The summary of cut gravity rows reads '|Δg|' once rendered, no backslash."""
    count = 60
    names = [f"joint_{j:02d}" for j in range(count)]
    full = render_diff_markdown(many_joints(names), limit=10**6)
    text = render_diff_markdown(many_joints(names), limit=len(full) // 2)
    summary = next(s.text_content() for s in shown(text).iter("summary")
                   if "gravity" in s.text_content())
    assert summary.endswith("joints of largest worst |Δg|") and "\\" not in summary


def test_a_code_span_is_fenced_past_its_backticks():
    """A name with backticks, or starting with one, keeps them in its code span."""
    for name in ("a`b", "``x", "` y `", " z "):
        page = shown(f"# {_code(name)}\n")
        assert page.find(".//code").text_content() == name, _code(name)


def test_the_comment_marker_title_headline_and_verdict():
    """The marker CI finds its comment by, the two sides in code spans, the headline in
    bold, the consequences, notes as a list (escaped), the verdict in italics last."""
    result = diff(old="HEAD~1:a.urdf", notes=["slide | is new"])
    lines = render_diff_markdown(result).splitlines()
    assert lines[0] == MARKER
    assert lines[1] == "### robodyn diff: `HEAD~1:a.urdf` → `new.urdf`"
    assert lines[3] == f"**{headline(result)}**"
    assert "| total mass [kg] | 2 | 3 | +1 |" in lines
    assert "- slide \\| is new" in lines
    assert lines[-1] == f"_{verdict(result)}_"


def test_few_changes_are_one_compact_table_and_many_fold_into_details():
    """Up to COMPACT changes: their table, no details of changes. More: the first
    COMPACT in the table, and all of them folded under <details>."""
    few = render_diff_markdown(diff(changes=[Change(f"l{i}", "link", "mass", 1.0, 2.0)
                                             for i in range(COMPACT)]))
    assert few.count("| link | mass [kg] |") == COMPACT and "changes</summary>" not in few
    many = render_diff_markdown(diff(changes=[Change(f"l{i}", "link", "mass", 1.0, 2.0)
                                              for i in range(COMPACT + 5)]))
    assert many.count("| link | mass [kg] |") == 2 * COMPACT + 5
    assert f"<summary>all {COMPACT + 5} changes</summary>" in many


def test_findings_introduced_in_the_open_resolved_ones_folded():
    """Introduced findings under a bold heading; resolved ones in <details>, counted."""
    text = render_diff_markdown(diff(
        introduced=[Finding("new.urdf", "I003", Severity.ERROR, "forearm", "bad")],
        resolved=[Finding("old.urdf", "D011", Severity.INFO, None, "coupled")]))
    assert "**Findings introduced**" in text
    assert "| introduced | error | I003 | forearm | bad |" in text
    assert "<summary>1 finding resolved</summary>" in text
    assert "| resolved | info | D011 | – | coupled |" in text


def test_gravity_and_a_run_are_folded():
    """The gravity rows and a run's rows each under their own <details>."""
    run = {"path": "run.csv", "peak_tau": {"old": [2.0, 1.0], "new": [3.0, 1.0]},
           "rms_tau": {"old": [1.0, 0.0], "new": [0.5, 0.5]},
           "peak_effort_ratio": {"old": [0.2, 0.1], "new": [0.3, 0.1]}}
    text = render_diff_markdown(diff(trajectory=run))
    assert ("<summary>gravity torques per joint (at q, and the worst over the workspace)"
            "</summary>") in text
    assert "| shoulder | 4 | 6 | +2 | -3 (25.0 %) | 0.5, 0.1 | N·m |" in text
    assert "<summary>run run.csv</summary>" in text
    assert "| shoulder | 2 → 3 (+50.0 %) |" in text
    assert "Truncated" not in text


def crowded() -> DiffResult:
    """30 changes, 5 introduced and 5 resolved findings with long messages."""
    return diff(changes=[Change(f"link_{i}", "link", "mass", 1.0, 2.0) for i in range(30)],
                introduced=[Finding("new.urdf", "I003", Severity.ERROR, f"in{i}", "bad " * 10)
                            for i in range(5)],
                resolved=[Finding("old.urdf", "U002", Severity.WARNING, f"re{i}",
                                  "gone " * 10) for i in range(5)])


def left_out(note: str, what: str) -> tuple[int, int] | None:
    """'(missing) of (total) <what>' in a cut comment's note, or None."""
    found = re.search(rf"(\d+) of (\d+) {what}", note)
    return (int(found[1]), int(found[2])) if found else None


@pytest.mark.parametrize("limit", [1500, 2000, 2500, 3000, 3500])
def test_a_cut_comment_keeps_its_lists_in_order_and_counts_what_it_left_out(limit):
    """Within the limit; the essentials (headline, consequences, gravity, verdict) kept;
    the compact changes first, then introduced, then resolved findings, then all the
    changes: a list has rows only when those before it are whole; the note's counts
    are what the comment lacks."""
    result = crowded()
    assert len(render_diff_markdown(result, limit=10**6)) > 3500
    text = render_diff_markdown(result, limit=limit)
    assert len(text) <= limit
    assert f"**{headline(result)}**" in text and "| total mass [kg] |" in text
    assert "| shoulder | 4 | 6 |" in text and text.endswith(f"_{verdict(result)}_\n")
    [note] = [line for line in text.splitlines() if line.startswith("> **Truncated**")]
    changes = text.count("| link | mass [kg] |")
    compact, every = min(changes, COMPACT), max(changes - COMPACT, 0)
    introduced, resolved = text.count("| introduced |"), text.count("| resolved |")
    whole = [compact == COMPACT, introduced == 5, resolved == 5, every == 30]
    started = [compact > 0, introduced > 0, resolved > 0, every > 0]
    for i in range(1, 4):
        assert not started[i] or all(whole[:i]), (limit, whole, started)
    most = max(compact, every)
    assert left_out(note, "changes") == ((30 - most, 30) if most < 30 else None), note
    for what, count in (("introduced findings", introduced), ("resolved findings", resolved)):
        assert left_out(note, what) == ((5 - count, 5) if count < 5 else None), note


def many_joints(names: list[str]) -> DiffResult:
    """A robot of many joints, joint j's worst |Δg| j + 1."""
    count = len(names)
    return diff(joint_names=names, kinds=["revolute"] * count,
                gravity={"q": [0.0] * count, "old": [1.0] * count, "new": [2.0] * count,
                         "delta": [1.0] * count,
                         "worst": [WorstDelta(name, -(j + 1.0), [0.0] * count, 0.5)
                                   for j, name in enumerate(names)]})


def test_a_robot_of_many_joints_keeps_the_gravity_rows_of_its_largest_changes():
    """Too many gravity rows for the limit: those of the largest worst |Δg| stay, in the
    robot's order, and the note counts the rest."""
    count = 60
    names = [f"joint_{j:02d}" for j in range(count)]
    full = render_diff_markdown(many_joints(names), limit=10**6)
    text = render_diff_markdown(many_joints(names), limit=len(full) // 2)
    assert len(text) <= len(full) // 2
    kept = re.findall(r"^\| (joint_\d\d) \| 1 \| 2 \|", text, flags=re.M)
    assert 0 < len(kept) < count
    assert kept == names[count - len(kept):]  # the largest |Δg|, in order
    assert f"the gravity rows of {count - len(kept)} of {count} joints not shown" in text
    assert f"; the {len(kept)} joints of largest worst |Δg|</summary>" in text


def test_a_cut_comment_leaves_room_for_a_jobs_marker_line():
    """docs/ci.md's workflow posts its own first line, `<!-- robodyn-diff: FILE -->`,
    above the comment: with a 200-character path the body still fits GitHub's 65,536
    characters (the comment alone filled them to within one row)."""
    changes = [Change(f"link_with_a_rather_long_name_{i}", "link", "mass", 1.0, 1.3)
               for i in range(2000)]
    text = render_diff_markdown(diff(changes=changes))
    assert "not shown" in text
    marker = f"<!-- robodyn-diff: {'robots/' + 'a' * 193} -->"
    assert len(marker + "\n" + text) <= 65_536
