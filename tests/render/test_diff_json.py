"""render.diff_json: the text parsed back with json.loads against the hand-made diff it
came from: the contract's keys, deltas computed by hand, units per joint kind, and every
NaN or infinity as null (JSON has no text for them)."""

from __future__ import annotations

import json
import math

from robodyn.changes.record import DiffResult
from robodyn.changes.semantic import Change
from robodyn.findings import Finding, Severity
from robodyn.render.diff_json import _finite, diff_data, finding_data, render_diff_json

from diff_support import diff


def loaded(result: DiffResult) -> dict:  # type: ignore[type-arg]
    text = render_diff_json(result)
    assert text.endswith("}\n")
    return json.loads(text)


def refused(word: str) -> None:
    """json's hook for NaN, Infinity, -Infinity: none may be in the text."""
    raise AssertionError(f"{word} in the JSON")


def test_the_contract_and_its_deltas():
    """changes as element/kind/field/old/new; mass, COM and capacity with new − old;
    gravity and its worst change per joint as given; the exit code the result gives."""
    data = loaded(diff(changes=[Change("base", "link", "com", [0.0, 0.0, 0.5],
                                       [0.0, 0.25, 0.5])]))
    assert data["command"] == "diff" and (data["old"], data["new"]) == ("old.urdf", "new.urdf")
    assert data["changes"] == [{"element": "base", "kind": "link", "field": "com",
                                "old": [0.0, 0.0, 0.5], "new": [0.0, 0.25, 0.5]}]
    assert data["mass"] == {"old": 2.0, "new": 3.0, "delta": 1.0}
    assert data["com"]["delta"] == [0.0, 0.25, 0.0]
    assert data["payload_capacity"] == {"old": 4.0, "new": 3.0, "delta": -1.0, "frame": "tool"}
    assert data["gravity"]["delta"] == [2.0, 9.81]
    assert data["gravity"]["worst"] == [{"joint": "shoulder", "delta": -3.0, "q": [0.5, 0.1],
                                         "relative": 0.25}]
    assert data["joints"] == ["shoulder", "slide"]
    assert (data["exit_code"], data["fail_on"], data["exceeded"]) == (0, "error", [])


def test_units_follow_each_joints_kind():
    """Torques in N·m for a revolute joint and N for a prismatic one; positions rad, m."""
    units = loaded(diff())["units"]
    assert units["gravity"] == ["N·m", "N"] and units["q"] == ["rad", "m"]
    assert units["trajectory"]["peak_tau"] == ["N·m", "N"]
    assert (units["mass"], units["com"], units["payload_capacity"]) == ("kg", "m", "kg")


def test_nan_and_infinity_are_null_however_deep():
    """A massless robot's NaN centre of mass, a singular mass matrix's infinite condition
    and an infinite change in a list of a map: null, and the text is strict JSON."""
    nan, inf = float("nan"), float("inf")
    result = diff(com=([nan, nan, nan], [0.0, 0.0, 0.5]),
                  condition={"old": {"min": 1.0, "median": inf, "max": inf},
                             "new": {"min": 1.0, "median": 2.0, "max": 3.0}},
                  changes=[Change("base", "link", "inertia", {"ixx": [inf, -inf]}, 1.0)])
    text = render_diff_json(result)
    data = json.loads(text, parse_constant=refused)
    assert data["com"] == {"old": [None] * 3, "new": [0.0, 0.0, 0.5], "delta": [None] * 3}
    assert data["condition"]["old"] == {"min": 1.0, "median": None, "max": None}
    assert data["changes"][0]["old"] == {"ixx": [None, None]}
    assert _finite((1.0, (math.nan,))) == [1.0, [None]]


def test_a_capacity_known_on_one_side_has_no_delta():
    """new − old is null where either side is unknown."""
    data = loaded(diff(capacity={"old": None, "new": 3.0, "frame": "tool"}))
    assert data["payload_capacity"] == {"old": None, "new": 3.0, "delta": None,
                                        "frame": "tool"}


def test_findings_are_as_checks_json_gives_them():
    """Introduced and resolved findings with check's keys; a finding without a line has
    no line kind, one in an included file names that file."""
    with_line = Finding("new.urdf", "I003", Severity.ERROR, "forearm", "broken", hint="fix",
                        line=7, file="arm.xacro", line_kind="xacro-source")
    whole = Finding("old.urdf", "D011", Severity.INFO, None, "coupled")
    assert finding_data(with_line) == {
        "path": "new.urdf", "rule": "I003", "severity": "error", "subject": "forearm",
        "message": "broken", "hint": "fix", "line": 7, "file": "arm.xacro",
        "line_kind": "xacro-source"}
    assert finding_data(whole)["file"] == "old.urdf" and finding_data(whole)["line_kind"] is None
    data = loaded(diff(introduced=[with_line], resolved=[whole]))
    assert data["findings"] == {"introduced": [finding_data(with_line)],
                                "resolved": [finding_data(whole)]}
    assert data["exit_code"] == 1


def test_renames_exceeded_limits_and_notes():
    """Only the renamed pairs of links and joints; each --fail-above quantity over its
    limit (and exit 1); the notes."""
    result = diff(links={"base": "base", "arm": "upper_arm"}, joints={"j1": "shoulder"},
                  exceeded=[("gravity", 50.0, 10.0)], notes=["slide is new"])
    assert diff_data(result)["renamed"] == {"arm": "upper_arm", "j1": "shoulder"}
    data = loaded(result)
    assert data["exceeded"] == [{"quantity": "gravity", "change": 50.0, "limit": 10.0}]
    assert data["exit_code"] == 1 and data["notes"] == ["slide is new"]


def test_a_capacity_at_another_end_effector_names_each_sides_frame():
    """Where the new robot's end effector is another link ("moved"), old_frame and
    new_frame say where each capacity is."""
    data = loaded(diff(capacity={"old": 4.0, "new": 5.0, "frame": "wrist", "old_frame": "tool",
                                 "new_frame": "wrist", "moved": True}))
    assert data["payload_capacity"] == {"old": 4.0, "new": 5.0, "delta": 1.0, "frame": "wrist",
                                        "old_frame": "tool", "new_frame": "wrist"}
