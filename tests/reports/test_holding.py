"""The holding and payload section on the two-link arm with 1 kg at its elbow frame
(holding torques and capacity against the closed forms of point masses on a planar arm),
and on hand-made payload evidence (units, rounding, exceeded limits, notes)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file_result
from robodyn.description.load import parse_description
from robodyn.findings import FileResult, Finding, Severity
from robodyn.model import Payload
from robodyn.reports import holding
from robodyn.reports.blocks import Paragraph, Plot, Table
from robodyn.reports.holding import NO_PAYLOAD, holding_section
from robodyn.reports.record import RobotReport

G = 9.81
OPTIONS = CheckOptions(collect=True, samples=6, duration=0.05)
LOADED = replace(OPTIONS, payload=Payload(1.0))


@pytest.fixture(scope="module")
def arm() -> RobotReport:
    """The two-link arm checked with a 1 kg payload at link2's frame (the elbow axis)."""
    return RobotReport(check_file_result("two_link_arm", LOADED), LOADED)


def _table(report: RobotReport) -> Table:
    return next(b for b in holding_section(report, False).blocks if isinstance(b, Table))


def test_payload_torques_are_the_point_mass_closed_forms(arm):
    """Shoulder: without payload |g (m1 cos q1 + m2 (cos q1 + 0.8 cos(q1 + q2)))| with
    m1 = 1 kg at 1 m and m2 = 0.5 kg at 1.8 m; the payload 1 m out adds g cos q1; at
    the elbow, whose axis the payload sits on, it adds nothing (0, not rounding)."""
    q = np.asarray(arm.result.evidence["payload"]["poses"])
    c1, c12 = np.cos(q[:, 0]), np.cos(q[:, 0] + q[:, 1])
    without = G * np.abs(1.0 * c1 + 0.5 * (c1 + 0.8 * c12)).max()
    with_payload = G * np.abs(2.0 * c1 + 0.5 * (c1 + 0.8 * c12)).max()
    rows = {row[0]: row for row in _table(arm).rows}
    assert rows["shoulder"][1:5] == ["50 N·m", f"{without:.4g} N·m", f"{with_payload:.4g} N·m",
                                     f"{G * np.abs(c1).max():.4g} N·m"]
    assert rows["elbow"][1] == "20 N·m" and rows["elbow"][4] == "0 N·m"
    assert rows["elbow"][5] == "—" and rows["shoulder"][6] == "within"
    assert _table(arm).caption == "1 kg at 'link2', over the sampled poses."


def test_capacity_is_where_the_stretched_arm_binds(arm):
    """Held out horizontally the shoulder carries g (1 + 0.5·1.8 + m) ≤ 50 N·m: the
    capacity is 50/g − 1.9 kg, bound by the shoulder."""
    capacity = 50 / G - 1.9
    rows = {row[0]: row for row in _table(arm).rows}
    assert rows["shoulder"][5] == f"{capacity:.4g} kg"
    text = holding_section(arm, False).blocks[-1]
    assert isinstance(text, Paragraph) and text.text.startswith(
        f"Payload capacity {capacity:.4g} kg, the worst case over the joint ranges: joint "
        "'shoulder' binds at q = (")
    assert "Searched: " in text.text


def test_plots_are_the_envelope_and_the_capacity(arm, monkeypatch):
    """With plots: the holding envelope drawn with the payload's frame, and the
    capacity plot given each joint's bound, the robot's capacity, its joint and the
    payload's mass."""
    drawn = []
    monkeypatch.setattr(holding, "holding_plot",
                        lambda envelope, frame: drawn.append(("holding", frame)) or "<svg/>")
    monkeypatch.setattr(holding, "capacity_plot", lambda names, per_joint, mass, joint, payload:
                        drawn.append(("capacity", names, mass, joint, payload)) or "<svg/>")
    plots = [b for b in holding_section(arm, True).blocks if isinstance(b, Plot)]
    assert [p.key for p in plots] == ["holding", "capacity"]
    assert plots[0].caption.startswith("Blue: without payload; orange: with the payload.")
    assert drawn == [("holding", "link2"),
                     ("capacity", ["shoulder", "elbow"], pytest.approx(50 / G - 1.9),
                      "shoulder", 1.0)]


SLIDER = """<robot name="s"><link name="base"/><link name="a"/><link name="b"/>
<joint name="rail" type="prismatic"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
<limit lower="0" upper="1" effort="100" velocity="1"/></joint>
<joint name="turn" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="5" velocity="1"/></joint></robot>"""


def _made(findings=(), **payload) -> RobotReport:  # type: ignore[no-untyped-def]
    evidence = {"names": ["rail", "turn"], "frame": "b", "mass": 2.0,
                "limits": np.array([100.0, np.inf]), "peak_without": np.array([10.0, 1e-14]),
                "peak_with": np.array([30.0, 2.0]), "added": np.array([20.0, 2.0]),
                "per_joint": np.array([4.0, np.inf]), "capacity": (4.0, "rail"),
                "capacity_pose": np.array([0.5, -0.004]), "capacity_sampled": 4.0,
                "capacity_method": "16 sampled poses"}
    evidence.update(payload)
    result = FileResult("s.urdf", list(findings), {"holding": {}, "payload": evidence},
                        parse_description(SLIDER.encode(), "s.urdf"))
    return RobotReport(result, OPTIONS)


def test_units_limits_rounding_and_exceeded_limits():
    """A prismatic joint's torques in N, a joint without effort limit '—'; a peak 1e−14
    beside a column's 10 is rounding, shown as 0; a P002 finding marks its joint."""
    table = _table(_made([Finding("s", "P002", Severity.WARNING, "turn", "m")]))
    assert table.rows[0] == ["rail", "100 N", "10 N", "30 N", "20 N", "4 kg", "within"]
    assert table.rows[1] == ["turn", "—", "0 N·m", "2 N·m", "2 N·m", "—", "exceeds (P002)"]
    assert table.row_classes == ["", "warning"]


def test_capacity_text_compares_with_the_samples():
    """A search that went lower than the samples says what the samples gave; one that
    did not says so; the pose has no '-0'."""
    lower = holding_section(_made(capacity_sampled=4.5), False).blocks[-1].text  # type: ignore[union-attr]
    assert lower == ("Payload capacity 4 kg, the worst case over the joint ranges: joint "
                     "'rail' binds at q = (0.5, 0). Searched: 16 sampled poses; the samples "
                     "alone gave 4.5 kg.")
    assert holding_section(_made(), False).blocks[-1].text.endswith(  # type: ignore[union-attr]
        "; no lower than the samples.")
    none = holding_section(_made(capacity=None), False).blocks[-1]
    assert none == Paragraph("No payload capacity: no joint the payload loads has an effort "
                             "limit.", "note")


def test_notes_without_holding_or_payload():
    """No model: one note. No payload: the note on --payload, or the P001 finding's
    message when the payload could not be placed."""
    assert holding_section(RobotReport(FileResult("x", []), OPTIONS), True).blocks == [
        Paragraph("Not computed: no model could be built.", "note")]
    bare = RobotReport(FileResult("x", [], {"holding": {}, "poses": [0] * 3}), OPTIONS)
    first, last = holding_section(bare, False).blocks
    assert "over 3 sampled poses" in first.text  # type: ignore[union-attr]
    assert last == Paragraph(NO_PAYLOAD, "note")
    failed = Finding("x", "P001", Severity.WARNING, None, "the payload cannot be placed: no")
    bare.result.findings.append(failed)
    assert holding_section(bare, False).blocks[-1] == Paragraph(
        "the payload cannot be placed: no.", "note")


def test_a_free_body_has_no_joint_to_hold(tmp_path):
    """A floating robot with no joint (pybullet_data's objects, `report cube.urdf --base
    floating`): the section says so in a note, with no plot of zero panels (which was
    matplotlib's "Number of rows must be a positive integer", exit 4)."""
    cube = tmp_path / "cube.urdf"
    cube.write_text("<robot name='cube'><link name='body'><inertial><mass value='1'/><inertia "
                    "ixx='0.002' ixy='0' ixz='0' iyy='0.002' iyz='0' izz='0.002'/></inertial>"
                    "</link></robot>")
    options = replace(OPTIONS, base="floating")
    report = RobotReport(check_file_result(str(cube), options), options)
    blocks = holding_section(report, True).blocks
    assert blocks == [Paragraph("No joint holds anything: the robot is one free body, whose "
                                "weight (D012) its floating base carries.", "note")]
