"""`robodyn diff` as a pull-request comment: a headline, a compact table of what changed,
the consequences, the details folded in <details>, within GitHub's comment limit."""

from __future__ import annotations

import re

from robodyn.changes.record import DiffResult
from robodyn.render.diff_layout import (
    GRAVITY_TITLES,
    TRAJECTORY_TITLES,
    change_rows,
    consequence_rows,
    finding_rows,
    gravity_rows,
    headline,
    trajectory_rows,
    verdict,
)

# characters of a GitHub comment (65,536), less room for a CI job's own first line
# above it: docs/ci.md's workflow posts `<!-- robodyn-diff: FILE -->` first
LIMIT = 65_536 - 1_024
COMPACT = 20  # changes shown before the rest fold into <details>
MARKER = "<!-- robodyn-diff -->"  # lets a CI job find and update its own comment


def _escape(text: str) -> str:
    """Text safe in Markdown: no HTML tags or entities, no table pipes, no line breaks."""
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace("|", "\\|").replace("\n", " ").replace("`", "\\`"))


def _html(text: str) -> str:
    """Text safe in raw HTML (a <summary>): GitHub shows an HTML block as it is, so a
    Markdown escape there (`\\|`) would show its backslash."""
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace(
        "\n", " ")


def _code(text: str) -> str:
    """Text as a Markdown code span, shown as it is: a code span's content is literal (an
    entity or a backslash escape there would show), so it is fenced by more backticks
    than any run of them in it, padded where it starts or ends with one."""
    text = text.replace("\n", " ")
    fence = "`" * (max((len(run) for run in re.findall("`+", text)), default=0) + 1)
    pad = " " if text[:1] == "`" or text[-1:] == "`" or (
        text[:1] == " " and text[-1:] == " ") else ""
    return f"{fence}{pad}{text}{pad}{fence}"


def _table(titles: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(_escape(t) for t in titles) + " |",
             "|" + "|".join(" --- " for _ in titles) + "|"]
    return lines + ["| " + " | ".join(_escape(str(c)) for c in row) + " |" for row in rows]


def _details(summary: str, body: list[str]) -> list[str]:
    return ["<details>", f"<summary>{_html(summary)}</summary>", "", *body, "",
            "</details>", ""]


def render_diff_markdown(result: DiffResult, limit: int = LIMIT) -> str:
    """The comment. The headline and the consequences (the robot's mass, COM, capacity,
    condition; gravity per joint with the worst |Δg|; a run's effects) always come; the
    long lists (changes, findings) get what room is left under `limit` characters, in
    that order of priority: the first COMPACT changes, the introduced findings, the
    resolved ones, then all the changes. Whatever is cut is named in a note."""
    rows = change_rows(result)
    findings = finding_rows(result)
    lists = {"compact": rows[:COMPACT],
             "introduced": [r for r in findings if r[0] == "introduced"],
             "resolved": [r for r in findings if r[0] == "resolved"],
             "all": rows if len(rows) > COMPACT else []}
    gravity, run = gravity_rows(result), trajectory_rows(result)
    shown = {key: len(value) for key, value in lists.items()}
    joints = _worst_first(result, len(gravity))
    text = _compose(result, lists, shown, gravity, run, joints, cut=False)
    if len(text) <= limit:
        return text
    # The essentials alone, with the longest note there could be; the lists in the rest.
    for key in shown:
        shown[key] = 0
    while joints and len(_compose(result, lists, shown, gravity, run, joints, cut=True)) \
            > limit:  # only a robot of some thousand joints: its smallest |Δg| go first
        joints = joints[:len(joints) * 9 // 10]
    for key in ("compact", "introduced", "resolved", "all"):
        low, high = 0, len(lists[key])
        while low < high:  # the most rows of this list that fit
            shown[key] = (low + high + 1) // 2
            if len(_compose(result, lists, shown, gravity, run, joints, cut=True)) <= limit:
                low = shown[key]
            else:
                high = shown[key] - 1
        shown[key] = low
    text = _compose(result, lists, shown, gravity, run, joints, cut=True)
    return text if len(text) <= limit else text[:limit - 1].rsplit("\n", 1)[0] + "\n"


def _worst_first(result: DiffResult, count: int) -> list[int]:
    """The joints' indices, the largest worst |Δg| first (the gravity rows kept longest)."""
    worst = {w.joint: abs(w.delta) for w in result.gravity["worst"]}
    return sorted(range(count), key=lambda j: -worst.get(result.joint_names[j], 0.0))


def _compose(result: DiffResult, lists: dict[str, list[list[str]]], shown: dict[str, int],
             gravity: list[list[str]], run: list[list[str]], joints: list[int],
             cut: bool) -> str:
    """The comment with the first `shown[key]` rows of each list and the gravity and run
    rows of `joints` (in the robot's order); `cut`: a note names what is left out."""
    findings = ["", "severity", "rule", "element", "message"]
    changes = ["element", "kind", "field", "old", "new"]
    kept = sorted(joints)
    lines = [MARKER, f"### robodyn diff: {_code(result.old)} → {_code(result.new)}",
             "", f"**{_escape(headline(result))}**", ""]
    if shown["compact"]:
        lines += [*_table(changes, lists["compact"][:shown["compact"]]), ""]
    lines += [*_table(["quantity", "old", "new", "Δ"], consequence_rows(result)), ""]
    if shown["introduced"]:
        lines += ["**Findings introduced**", "",
                  *_table(findings, lists["introduced"][:shown["introduced"]]), ""]
    if shown["all"] > shown["compact"]:  # more than the compact table has
        every = len(lists["all"])
        lines += _details(f"all {every} changes" if shown["all"] == every else
                          f"the first {shown['all']} of {every} changes",
                          _table(changes, lists["all"][:shown["all"]]))
    hidden = len(gravity) - len(kept)
    if gravity:
        lines += _details("gravity torques per joint (at q, and the worst over the "
                          "workspace)" + (f"; the {len(kept)} joints of largest worst |Δg|"
                                          if hidden else ""),
                          _table(GRAVITY_TITLES, [gravity[j] for j in kept]))
    if result.trajectory is not None:
        lines += _details(f"run {result.trajectory['path']}",
                          _table(TRAJECTORY_TITLES, [run[j] for j in kept if j < len(run)]))
    if shown["resolved"]:
        every = len(lists["resolved"])
        lines += _details((f"{every} finding{'s' * (every != 1)}" if shown["resolved"] == every
                           else f"{shown['resolved']} of {every} findings") + " resolved",
                          _table(findings, lists["resolved"][:shown["resolved"]]))
    if cut:
        lines += [f"> **Truncated** to stay within GitHub's 65,536-character comment limit: "
                  f"{_left_out(lists, shown, hidden, len(gravity))} not shown; "
                  "`robodyn diff --format json` has everything.", ""]
    lines += [f"- {_escape(note)}" for note in result.notes] + ["", f"_{_escape(verdict(result))}_"]
    return "\n".join(lines) + "\n"


def _left_out(lists: dict[str, list[list[str]]], shown: dict[str, int], hidden: int,
              joints: int) -> str:
    """What a cut comment leaves out, in words ("101 of 121 changes and 3 resolved
    findings")."""
    changes = len(lists["all"]) or len(lists["compact"])
    words = []
    if (missing := changes - max(shown["compact"], shown["all"])) > 0:
        words.append(f"{missing} of {changes} changes")
    for key in ("introduced", "resolved"):
        if (missing := len(lists[key]) - shown[key]) > 0:
            words.append(f"{missing} of {len(lists[key])} {key} findings")
    if hidden:
        words.append(f"the gravity rows of {hidden} of {joints} joints")
    if not words:
        return "nothing"
    return ", ".join(words[:-1]) + " and " + words[-1] if len(words) > 1 else words[0]
