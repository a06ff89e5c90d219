"""Shell completion: robots, and frame and joint names of the robot on the command line."""

from __future__ import annotations

import pytest
from click.shell_completion import ShellComplete
from click.testing import CliRunner

from robodyn.cli import cli


def completions(*args: str, incomplete: str = "") -> list[str]:
    """What click completes for a command line ending in `incomplete`."""
    complete = ShellComplete(cli, {}, "robodyn", "_ROBODYN_COMPLETE")
    return [item.value for item in complete.get_completions(list(args), incomplete)]


def shell(kind: str, words: list[str], cword: int) -> str:
    """The completion output a shell's script receives (COMP_WORDS as it splits them)."""
    result = CliRunner().invoke(cli, [], prog_name="robodyn", env={
        "_ROBODYN_COMPLETE": f"{kind}_complete", "COMP_WORDS": " ".join(words),
        "COMP_CWORD": str(cword)})
    assert result.exit_code == 0 and result.stderr == ""
    return result.stdout


def test_frames_of_the_robot_on_the_line():
    """--frame completes ir6's links and joints that match."""
    assert completions("wrench", "ir6", "--frame", incomplete="wrist_1") == [
        "wrist_1_link", "wrist_1"]
    assert completions("gravity", "ir6", "--payload-frame", incomplete="to") == ["tool0"]


def test_frames_when_the_robot_comes_first_among_other_options():
    """The robot is found whatever options stand between it and --frame."""
    assert completions("wrench", "--q", "0 0 0 0 0 0", "ir6", "--frame",
                       incomplete="fl") == ["flange"]


@pytest.mark.parametrize("incomplete, expected", [
    ("sh", ["shoulder_pan=", "shoulder_lift="]),
    ("elbow=0.5,sh", ["elbow=0.5,shoulder_pan=", "elbow=0.5,shoulder_lift="]),
    ("shoulder_pan=1 deg, elbow=2 w", ["shoulder_pan=1 deg, elbow=2 wrist_1=",
                                       "shoulder_pan=1 deg, elbow=2 wrist_2=",
                                       "shoulder_pan=1 deg, elbow=2 wrist_3="]),
    ("elbow=0.", []), ("0 0 ", []),
])
def test_joint_names_for_name_value_vectors(incomplete, expected):
    """--q completes `name=` for joints not yet named; nothing inside a value or after
    positional values."""
    assert completions("gravity", "ir6", "--q", incomplete=incomplete) == expected


def test_joint_names_for_every_state_vector_and_lock():
    """--qd, --qdd, --tau and check's --lock complete the scara's joints."""
    assert completions("forward", "scara", "--tau", incomplete="q") == ["quill="]
    assert completions("inverse", "scara", "--qdd", incomplete="j") == ["j1=", "j2=", "j4="]
    assert completions("check", "scara", "--lock", incomplete="") == ["j1", "j2", "quill",
                                                                      "j4"]


def test_robot_argument_offers_files_and_bundled_robots():
    """ROBOT: the shell's file completion, and the bundled robots that match."""
    complete = ShellComplete(cli, {}, "robodyn", "_ROBODYN_COMPLETE")
    items = complete.get_completions(["gravity"], "s")
    assert [(i.type, i.value) for i in items] == [("file", "s"), ("plain", "scara")]


def test_unreadable_robot_completes_nothing_silently(tmp_path):
    """A robot that cannot be read: no completion, no error, nothing printed."""
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot")
    assert completions("wrench", str(broken), "--frame", incomplete="") == []
    assert completions("wrench", "no_such_robot", "--frame", incomplete="") == []
    assert shell("bash", ["robodyn", "wrench", str(broken), "--frame", ""], 4).strip() == ""


def test_bash_splits_at_equals_and_gets_the_part_after_it():
    """Bash hands `elbow`, `=`, `0.5,sh` for `elbow=0.5,sh` and replaces the part after
    the last "=": the answers are that part's completions."""
    words = ["robodyn", "gravity", "ir6", "--q", "elbow", "=", "0.5,sh"]
    assert shell("bash", words, 6).split() == ["plain,0.5,shoulder_pan=",
                                               "plain,0.5,shoulder_lift="]
    words = ["robodyn", "wrench", "ir6", "--frame", "=", "to"]
    assert shell("bash", words, 5).split() == ["plain,tool0"]


def test_zsh_and_fish_get_whole_words():
    """zsh and fish keep `elbow=0.5,sh` as one word."""
    words = ["robodyn", "gravity", "ir6", "--q", "elbow=0.5,sh"]
    assert "elbow=0.5,shoulder_pan=" in shell("zsh", words, 4)
    result = CliRunner().invoke(cli, [], prog_name="robodyn", env={
        "_ROBODYN_COMPLETE": "fish_complete", "COMP_WORDS": "robodyn wrench ir6 --frame",
        "COMP_CWORD": "tool"})
    assert "plain,tool0" in result.stdout


@pytest.mark.parametrize("kind, marker", [("bash", "complete -o nosort -F"),
                                          ("zsh", "#compdef robodyn"),
                                          ("fish", "complete --no-files --command robodyn")])
def test_the_completion_scripts_are_printed(kind, marker):
    """_ROBODYN_COMPLETE=<shell>_source prints the script the README says to source."""
    result = CliRunner().invoke(cli, [], prog_name="robodyn",
                                env={"_ROBODYN_COMPLETE": f"{kind}_source"})
    assert result.exit_code == 0 and marker in result.stdout


def test_contact_frames_then_their_kind():
    """--contact completes the frames, then :point and :6d after a colon (bash too)."""
    assert "FL_foot" in completions("gravity", "quadruped", "--contact", incomplete="FL_f")
    assert completions("check", "quadruped", "--contact", incomplete="FL_foot:") == [
        "FL_foot:point", "FL_foot:6d"]
    words = ["robodyn", "gravity", "quadruped", "--contact", "FL_foot", ":", "6"]
    assert shell("bash", words, 6).split() == ["plain,6d"]
