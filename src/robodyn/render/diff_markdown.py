"""`robodyn diff` as a pull-request comment: a headline, a compact table of what changed,
the consequences, the details folded in <details>, within GitHub's comment limit."""

from __future__ import annotations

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

LIMIT = 65_536  # characters of a GitHub comment
COMPACT = 20  # changes shown before the rest fold into <details>
MARKER = "<!-- robodyn-diff -->"  # lets a CI job find and update its own comment


def _escape(text: str) -> str:
    """Text safe in Markdown: no HTML tags or entities, no table pipes, no line breaks."""
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace("|", "\\|").replace("\n", " ").replace("`", "\\`"))


def _table(titles: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(_escape(t) for t in titles) + " |",
             "|" + "|".join(" --- " for _ in titles) + "|"]
    return lines + ["| " + " | ".join(_escape(str(c)) for c in row) + " |" for row in rows]


def _details(summary: str, body: list[str]) -> list[str]:
    return ["<details>", f"<summary>{_escape(summary)}</summary>", "", *body, "",
            "</details>", ""]


def render_diff_markdown(result: DiffResult, limit: int = LIMIT) -> str:
    """The comment; past `limit` characters the details are cut with a note saying so."""
    top = [MARKER, f"### robodyn diff: `{_escape(result.old)}` → `{_escape(result.new)}`",
           "", f"**{_escape(headline(result))}**", ""]
    rows = change_rows(result)
    if rows:
        top += [*_table(["element", "kind", "field", "old", "new"], rows[:COMPACT]), ""]
    top += [*_table(["quantity", "old", "new", "Δ"], consequence_rows(result)), ""]
    introduced = [r for r in finding_rows(result) if r[0] == "introduced"]
    if introduced:
        top += ["**Findings introduced**", "",
                *_table(["", "severity", "rule", "element", "message"], introduced), ""]
    details: list[list[str]] = []
    if len(rows) > COMPACT:
        details.append(_details(f"all {len(rows)} changes", _table(
            ["element", "kind", "field", "old", "new"], rows)))
    if result.joint_names:
        details.append(_details("gravity torques per joint (at q, and the worst over the "
                                "workspace)", _table(GRAVITY_TITLES, gravity_rows(result))))
    if result.trajectory is not None:
        details.append(_details(f"run {result.trajectory['path']}",
                                _table(TRAJECTORY_TITLES, trajectory_rows(result))))
    resolved = [r for r in finding_rows(result) if r[0] == "resolved"]
    if resolved:
        details.append(_details(f"{len(resolved)} findings resolved", _table(
            ["", "severity", "rule", "element", "message"], resolved)))
    end = [f"- {_escape(note)}" for note in result.notes] + ["", f"_{_escape(verdict(result))}_"]
    return _fit(top, details, end, limit)


def _fit(top: list[str], details: list[list[str]], end: list[str], limit: int) -> str:
    """The parts joined, the details (then the top's rows) cut to fit `limit`."""
    tail = "\n".join(end) + "\n"
    text = "\n".join(top) + "\n"
    cut = False
    for block in details:
        piece = "\n".join(block) + "\n"
        if len(text) + len(piece) + len(tail) + 200 > limit:
            cut = True
            break
        text += piece
    if len(text) + len(tail) + 200 > limit:
        text = text[:max(limit - len(tail) - 200, 0)].rsplit("\n", 1)[0] + "\n"
        cut = True
    if cut:
        text += ("\n> **Truncated** to stay within GitHub's 65,536-character comment limit; "
                 "`robodyn diff --format json` has everything.\n\n")
    return text + tail
