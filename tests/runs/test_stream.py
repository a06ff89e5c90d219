"""Joint states as text: `ros2 topic echo` and `rostopic echo` YAML, JSON, maps, stdin.

The echo samples in tests/data/echo were made by running the code `ros2 topic echo`
prints with (rosidl_runtime_py's message_to_yaml: yaml.dump of the fields in order,
then print(..., end="---\\n")) through PyYAML: block and --flow-style lists, and one
with --include-message-info documents and a "A message was lost!!!" notice.
"""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import pytest

from robodyn.errors import InputError
from robodyn.runs import echo
from robodyn.runs.stream import parse_states, read_first_state, read_state

from support import DATA

ECHO = DATA / "echo"
NAMES = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint"]


@pytest.mark.parametrize("name", ["ros2_topic_echo.yaml", "ros2_topic_echo_flow.yaml"])
def test_ros2_echo_block_and_flow_style(name: str) -> None:
    """Both echo layouts give the messages' names, arrays and stamps exactly."""
    states = parse_states((ECHO / name).read_text())
    assert len(states) == 2
    assert states[0].position == dict(zip(NAMES, [0.0, -1.5707963267948966, 1e-05],
                                          strict=True))
    assert states[0].velocity == dict(zip(NAMES, [0.0, 0.25, -0.5], strict=True))
    assert states[0].effort is None
    assert states[0].stamp == 1_700_000_000_123_456_789
    assert states[1].velocity is None
    assert states[1].effort is not None and math.isnan(states[1].effort["shoulder_lift_joint"])
    assert states[1].effort["elbow_joint"] == math.inf


def test_message_info_and_lost_message_notices_are_skipped() -> None:
    """--include-message-info documents and lost-message notices are not states."""
    states = parse_states((ECHO / "ros2_topic_echo_info_lost.yaml").read_text())
    assert [s.stamp for s in states] == [1_700_000_000_123_456_789, 1_700_000_000_125_456_789]


@pytest.mark.parametrize("name", ["ros2_topic_echo.yaml", "ros2_topic_echo_flow.yaml"])
def test_echo_reading_agrees_with_a_yaml_parser(name: str) -> None:
    """The echo layout read by runs.echo equals ruamel.yaml's safe reading."""
    from ruamel.yaml import YAML

    for document in (ECHO / name).read_text().split("---\n")[:-1]:
        ours = echo.load(document, "test")
        theirs = YAML(typ="safe", pure=True).load(document)
        assert json.dumps(ours, default=str) == json.dumps(theirs, default=str)


def test_anchors_and_yaml_words_are_read_as_yaml_reads_them() -> None:
    """Anchors, aliases and YAML's bool words are YAML's."""
    assert echo.load("a: &x 1\nb: *x\n", "test") == {"a": 1, "b": 1}
    assert echo.load("name: [on, off]\n", "test") == {"name": [True, False]}
    assert parse_states("a: &x 1\nb: *x\n")[0].position == {"a": 1.0, "b": 1.0}


def test_ros1_floats_are_floats_and_quoted_ones_text() -> None:
    """rostopic echo's nan, inf and 1e-05 (words in YAML 1.1) are floats; quoted, text."""
    value = echo.load("position: [nan, inf, -inf, 1e-05, .5, 2, '1e-05']\n", "test")
    assert math.isnan(value["position"][0])
    assert value["position"][1:] == [math.inf, -math.inf, 1e-05, 0.5, 2, "1e-05"]
    assert isinstance(value["position"][5], int)


@pytest.mark.parametrize("levels", [9, 40])
def test_a_billion_laughs_is_refused_before_it_is_walked(levels: int) -> None:
    """Aliases that expand a document beyond MAX_ALIASED values are an input error (the
    size is counted on the node graph, each node once, never expanded)."""
    lines = ["a0: &a0 [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, levels)]
    with pytest.raises(InputError, match=r"document 1: its aliases repeat more than 100000"):
        parse_states("\n".join(lines) + "\n")


def test_a_recursive_alias_is_refused() -> None:
    """An alias inside its own anchor expands without end: an input error."""
    with pytest.raises(InputError, match="aliases repeat"):
        parse_states("position: &p [1.0, *p]\n")


def test_aliases_within_the_bound_are_read() -> None:
    """A few repeated values through aliases are YAML, and read."""
    (state,) = parse_states("name: &n [a, b]\nposition: [1.0, 2.0]\nvelocity: &v [0.0, 0.0]\n"
                            "effort: *v\n")
    assert state.position == {"a": 1.0, "b": 2.0} and state.effort == {"a": 0.0, "b": 0.0}


def test_ros1_rostopic_echo() -> None:
    """ROS 1's layout (seq, secs/nsecs, flow lists) reads too."""
    text = ("header: \n  seq: 12\n  stamp: \n    secs: 1700000000\n    nsecs:   5000000\n"
            "  frame_id: ''\nname: [j1, j2]\nposition: [0.1, -0.2]\nvelocity: []\n"
            "effort: []\n---\n")
    (state,) = parse_states(text)
    assert state.position == {"j1": 0.1, "j2": -0.2}
    assert state.stamp == 1_700_000_000_005_000_000


@pytest.mark.parametrize("text", [
    json.dumps([{"j1": 0.1, "j2": 0.2}, {"j1": 0.3, "j2": 0.4}]),
    '{"j1": 0.1, "j2": 0.2}\n{"j1": 0.3, "j2": 0.4}\n',
    "- {j1: 0.1, j2: 0.2}\n- {j1: 0.3, j2: 0.4}\n",
    "j1: 0.1\nj2: 0.2\n---\nj1: 0.3\nj2: 0.4\n",
])
def test_maps_of_positions(text: str) -> None:
    """A list of {joint: value} maps, as JSON or YAML in any of their forms."""
    assert [s.position for s in parse_states(text)] == [{"j1": 0.1, "j2": 0.2},
                                                        {"j1": 0.3, "j2": 0.4}]


def test_values_with_units_and_field_maps() -> None:
    """Map values may carry units; per-field maps give velocity and effort; t is a time."""
    (state,) = parse_states("elbow: 30 deg\nwrist: 0.5\n")
    assert state.position == {"elbow": "30 deg", "wrist": 0.5}
    (state,) = parse_states('{"t": 0.5, "position": {"a": 1}, "velocity": {"a": "2 deg/s"},'
                            ' "effort": {"a": 3}}')
    assert (state.position, state.velocity, state.effort, state.stamp) == (
        {"a": 1.0}, {"a": "2 deg/s"}, {"a": 3.0}, 500_000_000)
    (state,) = parse_states(json.dumps({"name": ["j1"], "position": [1.5], "velocity": [],
                                        "effort": []}))
    assert state.position == {"j1": 1.5} and state.velocity is None


@pytest.mark.parametrize(("text", "message"), [
    ("", "standard input: no joint states"),
    ("name: [a, b]\nposition: [1.0]\n", "document 1: 2 names but 1 position values"),
    ("name: [a, b]\nposition: [1.0, 2.0, '...']\n",
     "position array was truncated by ros2 topic echo (hint: echo with --full-length)"),
    ("name: [a, a]\nposition: [1.0, 2.0]\n", "a joint name appears twice"),
    ("a: 1\n---\nb: [1, 2]\n", "document 2, joint 'b': [1, 2] is not a number"),
    ("[1, 2]", "document 1, item 1: expected a JointState or a {joint: position} map, got int"),
    ('{"a": 1', "document 1: not YAML"),
    ("a: [1\n", "document 1: not YAML"),
    ('{"position": {}}', "document 1: no positions"),
    ("t: 1e400\na: 1\n", "document 1: t = inf s is not a time of a run"),
    ('{"t": 1e20, "a": 1}', "document 1: t = 1e+20 s is not a time of a run"),
    ("a: 1\n---\nheader:\n  stamp:\n    sec: 100000000000000000000\n    nanosec: 0\n"
     "name: [a]\nposition: [1.0]\n",
     "document 2: header stamp sec = 100000000000000000000 is outside 0 … 4294967295"),
    ("header:\n  stamp:\n    sec: 5\n    nanosec: 1000000000\nname: [a]\nposition: [1.0]\n",
     "document 1: header stamp nanosec = 1000000000 is outside 0 … 999999999"),
    ("header:\n  stamp:\n    sec: -1\n    nanosec: 0\nname: [a]\nposition: [1.0]\n",
     "document 1: header stamp sec = -1 is outside"),
])
def test_errors(text: str, message: str) -> None:
    """Each defect is an input error naming the document and field."""
    with pytest.raises(InputError) as info:
        parse_states(text)
    assert message in str(info.value)


class _Once(io.StringIO):
    """A stream whose reading past its first message is a failure of the test."""

    def __init__(self, first: str) -> None:
        super().__init__(first + "THIS LINE MUST NOT BE READ\n")
        self.first = first

    def __iter__(self):  # type: ignore[no-untyped-def]
        yield from self.first.splitlines(keepends=True)
        raise AssertionError("read past the first joint state")


def test_the_first_state_is_taken_without_reading_further() -> None:
    """`ros2 topic echo | robodyn … --state -`: one message is read, then reading stops."""
    text = (ECHO / "ros2_topic_echo_info_lost.yaml").read_text()
    first = text[:text.index("A message was lost")]
    state = read_first_state(_Once(first))
    assert state.stamp == 1_700_000_000_123_456_789
    json_state = read_first_state(_Once('{"a": 1.5}\n'))
    assert json_state.position == {"a": 1.5}


def test_read_state_matches_the_robot_joints(tmp_path: Path) -> None:
    """Extra joints are dropped; a missing one is an error naming it."""
    values = read_state(str(ECHO / "ros2_topic_echo.yaml"), ["elbow_joint", "shoulder_pan_joint"])
    assert values.q == {"elbow_joint": 1e-05, "shoulder_pan_joint": 0.0}
    assert values.qd == {"elbow_joint": -0.5, "shoulder_pan_joint": 0.0}
    assert values.tau is None
    with pytest.raises(InputError, match=r"no position for joint wrist \(hint: it has "
                                         "shoulder_pan_joint"):
        read_state(str(ECHO / "ros2_topic_echo.yaml"), ["wrist"])
    path = tmp_path / "partial.json"
    path.write_text('{"position": {"a": 1, "b": 2}, "velocity": {"a": 1}}')
    with pytest.raises(InputError, match="the velocity of some joints but not of b"):
        read_state(str(path), ["a", "b"])


@pytest.mark.parametrize("text", ["[" * 100_000, '{"a":' * 50_000,
                                  "".join(" " * i + "a:\n" for i in range(3000))])
def test_deep_nesting_is_an_input_error(text: str) -> None:
    """Hostile nesting is a one-line input error, not a crash."""
    with pytest.raises(InputError, match="nested too deeply"):
        parse_states(text)
