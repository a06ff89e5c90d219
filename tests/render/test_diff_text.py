"""render.diff_text: the plain tables of `robodyn diff`: columns padded to the widest
cell in terminal cells (a CJK name takes two a character), and the sections a hand-made
diff has, in order, and only those."""

from __future__ import annotations

from robodyn.changes.semantic import Change
from robodyn.findings import Finding, Severity
from robodyn.render.boxes import width
from robodyn.render.diff_layout import headline, verdict
from robodyn.render.diff_text import render_diff_table, table

from diff_support import diff


def test_columns_are_padded_to_their_widest_cell_with_a_rule_under_the_titles():
    """Each column as wide as its widest cell plus two spaces; a dashed rule of those
    widths; no trailing spaces."""
    assert table(["a", "bb"], [["long cell", "x"], ["y", "zzz"]]) == [
        "a          bb", "---------  ---", "long cell  x", "y          zzz"]


def test_wide_characters_are_measured_in_terminal_cells():
    """A name of CJK characters takes two cells each: the next column starts at the same
    cell on every line."""
    lines = table(["joint", "unit"], [["関節一", "N·m"], ["j", "N"]])
    starts = [width(line[:line.index(unit)]) for line, unit in
              zip(lines[2:], ("N·m", "N"), strict=True)]
    assert starts == [8, 8] and width(lines[0][:lines[0].index("unit")]) == 8
    assert lines[1] == "------  ----"


def test_a_diff_without_changes_joints_run_or_findings_has_only_its_consequences():
    """Title, headline, the consequences, the verdict: no empty section."""
    result = diff(joint_names=[], kinds=[], gravity={"q": [], "old": [], "new": [],
                                                     "delta": [], "worst": []})
    text = render_diff_table(result)
    lines = text.splitlines()
    assert lines[:3] == ["robodyn diff old.urdf → new.urdf", headline(result), ""]
    assert lines[3] == "Consequences"
    for section in ("Changes", "Gravity torques", "Run ", "Findings", "note:"):
        assert section not in text
    assert lines[-1] == verdict(result) and text.endswith("\n")


def test_every_section_in_order():
    """Changes, consequences, gravity, the run, findings, notes, verdict."""
    run = {"path": "run.csv", "peak_tau": {"old": [2.0, 1.0], "new": [3.0, 1.0]},
           "rms_tau": {"old": [1.0, 0.0], "new": [0.5, 0.5]},
           "peak_effort_ratio": {"old": [0.2, 0.1], "new": [0.3, 0.1]}}
    result = diff(changes=[Change("base", "link", "mass", 2.0, 3.0)], trajectory=run,
                  introduced=[Finding("new.urdf", "I003", Severity.ERROR, "forearm", "bad")],
                  notes=["slide is new"])
    lines = render_diff_table(result).splitlines()
    heads = [line for line in lines if line in ("Changes", "Consequences", "Gravity torques",
                                                "Run run.csv", "Findings")]
    assert heads == ["Changes", "Consequences", "Gravity torques", "Run run.csv", "Findings"]
    assert lines[lines.index("Changes") + 3].split() == ["base", "link", "mass", "[kg]", "2",
                                                         "3"]
    assert lines[lines.index("Findings") + 3].split() == ["introduced", "error", "I003",
                                                          "forearm", "bad"]
    assert lines[-2:] == ["note: slide is new", verdict(result)]
    assert lines[-1].startswith("exit 1")
