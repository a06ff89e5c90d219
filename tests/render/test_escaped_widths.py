"""Names with control characters or bidi overrides are escaped before the columns are
measured: every table (boxes, diff, identify) stays aligned once shown."""

from __future__ import annotations

from click.testing import CliRunner

from robodyn.cli import cli
from robodyn.errors import visible
from robodyn.render.boxes import draw, width
from robodyn.render.diff_text import table

HOSTILE = "j\x1b[31m\u202eend"  # escaped: j\x1b[31m\u202eend, 19 cells instead of 9
NAMES = ["j1", HOSTILE, "short"]


def test_box_table_lines_all_one_width():
    """A box table with an escaped joint name: every line (borders included) as wide."""
    text = visible(draw(["joint", "τ [N·m]"], [[name, "1.5"] for name in NAMES],
                        title="gravity"))
    lines = text.splitlines()[1:]  # under the title
    assert "\\x1b" in text and "\\u202e" in text
    assert len({width(line) for line in lines}) == 1, lines


def test_box_table_drawn_vertically_keeps_the_escapes_within_the_limit():
    """Too wide for the limit: drawn vertically, no shown line wider than the limit."""
    text = visible(draw(["joint", "a long heading", "another"],
                        [[HOSTILE * 3, "1.5", "2.5"]], limit=30))
    assert all(width(line) <= 30 for line in text.splitlines()), text


def test_diff_table_lines_all_one_width():
    """diff's plain table: with cells of one width in the last column every line, the
    rule included, is as wide once escaped."""
    lines = [visible(line) for line in table(["joint", "kind"],
                                             [[name, "link"] for name in NAMES])]
    assert "\\u202e" in lines[3]
    assert len({width(line) for line in lines}) == 1, lines


def test_diff_cli_gravity_columns_align(tmp_path):
    """robodyn diff of a joint named with a C1 CSI and U+202E (XML admits no ESC): in the
    gravity table each row's columns start where the rule's dashes do."""
    urdf = ('<robot name="r"><link name="base"/><link name="l1"><inertial>'
            '<origin xyz="0.1 0 0"/><mass value="{m}"/><inertia ixx="0.01" iyy="0.01" '
            'izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>'
            '<joint name="j&#x9b;2J&#x202e;end" type="revolute"><parent link="base"/>'
            '<child link="l1"/><axis xyz="0 1 0"/>'
            '<limit effort="10" velocity="1" lower="-1" upper="1"/></joint></robot>')
    (tmp_path / "old.urdf").write_text(urdf.format(m=1))
    (tmp_path / "new.urdf").write_text(urdf.format(m=2))
    done = CliRunner().invoke(cli, ["diff", str(tmp_path / "old.urdf"),
                                    str(tmp_path / "new.urdf"), "--samples", "16"])
    lines = done.output.splitlines()
    start = lines.index("Gravity torques")
    head, rule, row = lines[start + 1:start + 4]
    assert "\\x9b" in row and "\\u202e" in row
    starts = [i for i, c in enumerate(rule) if c == "-" and (i == 0 or rule[i - 1] == " ")]
    for line in (head, row):
        assert all(line[i - 2:i] == "  " and line[i] != " " for i in starts[1:]), (rule, line)
