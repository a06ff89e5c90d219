"""A made-up `robodyn diff` result for the renderers' tests (tests/render/test_diff_*.py)."""

from __future__ import annotations

from robodyn.changes.record import DiffResult, WorstDelta


def diff(**fields) -> DiffResult:  # type: ignore[no-untyped-def]
    """A diff of a two-joint robot (a revolute shoulder, a prismatic slide) whose mass
    went 2 → 3 kg, with `fields` replaced."""
    values = dict(
        old="old.urdf", new="new.urdf", paths=("new.urdf", "old.urdf"), changes=[],
        links={}, joints={}, joint_names=["shoulder", "slide"],
        kinds=["revolute", "prismatic"], mass=(2.0, 3.0),
        com=([0.0, 0.0, 0.5], [0.0, 0.25, 0.5]),
        gravity={"q": [0.0, 0.0], "old": [4.0, 19.62], "new": [6.0, 29.43],
                 "delta": [2.0, 9.81],
                 "worst": [WorstDelta("shoulder", -3.0, [0.5, 0.1], 0.25)]},
        capacity={"old": 4.0, "new": 3.0, "frame": "tool"},
        condition={"old": {"min": 1.0, "median": 10.0, "max": 100.0},
                   "new": {"min": 1.0, "median": 20.0, "max": 100.0}},
        trajectory=None, introduced=[], resolved=[])
    return DiffResult(**{**values, **fields})
