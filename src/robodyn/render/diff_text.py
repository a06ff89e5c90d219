"""`robodyn diff` as plain-text tables (the terminal's default)."""

from __future__ import annotations

from robodyn.changes.record import DiffResult
from robodyn.render.boxes import escaped, width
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


def table(titles: list[str], rows: list[list[str]]) -> list[str]:
    """Columns padded to their widest cell [terminal cells], a rule under the titles;
    names from files escaped first (`boxes.escaped`), so the escapes are measured."""
    titles, rows, _ = escaped(titles, rows)
    widths = [max(width(row[i]) for row in [titles, *rows]) for i in range(len(titles))]
    lines = ["  ".join(cell + " " * (size - width(cell)) for cell, size in
                       zip(row, widths, strict=True)).rstrip() for row in [titles, *rows]]
    lines.insert(1, "  ".join("-" * width for width in widths))
    return lines


def render_diff_table(result: DiffResult) -> str:
    """The diff: headline, changes, consequences, gravity per joint, run, findings."""
    lines = [f"robodyn diff {result.old} → {result.new}", headline(result), ""]
    if result.changes:
        lines += ["Changes", *table(["element", "kind", "field", "old", "new"],
                                    change_rows(result)), ""]
    lines += ["Consequences", *table(["quantity", "old", "new", "Δ"], consequence_rows(result)),
              ""]
    if result.joint_names:
        lines += ["Gravity torques", *table(GRAVITY_TITLES, gravity_rows(result)), ""]
    if result.trajectory is not None:
        lines += [f"Run {result.trajectory['path']}",
                  *table(TRAJECTORY_TITLES, trajectory_rows(result)), ""]
    rows = finding_rows(result)
    if rows:
        lines += ["Findings", *table(["", "severity", "rule", "element", "message"], rows), ""]
    lines += [f"note: {note}" for note in result.notes]
    lines.append(verdict(result))
    return "\n".join(lines) + "\n"
