"""Error lines are bounded: long values are cut, long lists of alternatives shortened."""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from robodyn.cli import cli
from robodyn.errors import MAX_LINE, MAX_LISTED, MAX_VALUE, InputError, listed, one_line
from robodyn.runs.bags import read_bag

from bag_support import Message, write_messages


def error_line(*args: str) -> str:
    """The one `Error:` line of a command that must exit 3."""
    result = CliRunner().invoke(cli, list(args))
    assert result.exit_code == 3, (result.exit_code, result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: "), result.stderr[:2000]
    return lines[0]


def test_a_long_value_is_cut_saying_how_much_is_left():
    """one_line shows MAX_VALUE characters, then '… (N more characters)'."""
    assert one_line("x" * (MAX_VALUE + 7)) == "x" * MAX_VALUE + "… (7 more characters)"
    assert one_line("x" * MAX_VALUE) == "x" * MAX_VALUE


def test_cutting_keeps_escaping():
    """A cut value still has its control characters and bidi marks escaped."""
    shown = one_line("\x1b[31m\u202e" + "y" * 2000)
    assert shown.startswith("\\x1b[31m\\u202e") and shown.endswith("(1506 more characters)")


def test_a_long_list_shows_twenty_and_a_count():
    """listed shows MAX_LISTED items, then '… and N more'."""
    names = [f"j{i}" for i in range(800)]
    assert listed(names) == ", ".join(names[:MAX_LISTED]) + f" … and {800 - MAX_LISTED} more"
    assert listed(names[:3]) == "j0, j1, j2"


def test_a_megabyte_column_name_gives_a_short_error_line(tmp_path):
    """A CSV whose header is a 1 MB name: one Error line of at most MAX_LINE characters
    (it echoed the whole name)."""
    path = tmp_path / "run.csv"
    path.write_text("t," + "x" * 1_000_000 + "\n0,0\n")
    line = error_line("inverse", "pendulum", "--trajectory", str(path))
    assert "unknown column" in line and "more characters" in line
    assert len(line) <= len("Error: ") + MAX_LINE + len("… (1000000 more characters)")


def test_a_whole_line_is_cut_at_max_line():
    """The CLI's whole-line bound: a message of any length shows MAX_LINE characters."""
    assert len(one_line("z" * 10**6, MAX_LINE)) == MAX_LINE + len("… (998000 more characters)")


def test_many_joint_state_topics_are_listed_shortly(tmp_path):
    """A bag of 30 JointState topics lists 20 of them and says how many more."""
    messages = [Message(1000 + k, 1000 + k, ["a"], [0.0], topic=f"/js{k:02d}")
                for k in range(30)]
    path = write_messages(tmp_path / "run.bag", "ros1", messages)
    with pytest.raises(InputError, match="30 JointState topics") as caught:
        read_bag(str(path), ["a"])
    assert "/js19 " in caught.value.message and "/js20 " not in caught.value.message
    assert caught.value.message.endswith("… and 10 more")
