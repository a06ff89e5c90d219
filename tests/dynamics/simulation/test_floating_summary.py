"""The floating base and contacts of a simulated run, summarised (`describe_run`), on
runs of the bundled quadruped made by hand: the base's travel and turn against the poses
written, the centre of mass against pin.centerOfMass, and per contact the normal force,
friction ratio, pulling, slipping and drift against the forces and motions given."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from robodyn.description.load import load_description
from robodyn.dynamics.contacts import Contact
from robodyn.dynamics.simulation.floating_summary import describe_run
from robodyn.dynamics.simulation.loop import Limits, Run
from robodyn.model import build_model
from robodyn.results import Result

ROWS = 5
STANCE = np.array([0.3, -0.6] * 4)


@pytest.fixture(scope="module")
def quadruped():  # type: ignore[no-untyped-def]
    return build_model(load_description("quadruped"), base="floating")


def _pose(x: float, yaw: float) -> np.ndarray:
    return np.r_[x, 0.0, 0.5, 0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)]


def _run(robot, travel: float = 0.0, turn: float = 0.0, contacts=(), forces=None) -> Run:  # type: ignore[no-untyped-def]
    """Joints held at STANCE while the base moves `travel` m along x and turns `turn` rad
    about z, evenly over the rows."""
    t = np.linspace(0.0, 0.4, ROWS)
    share = t / t[-1]
    base = np.array([_pose(travel * s, turn * s) for s in share])
    q = np.tile(STANCE, (ROWS, 1))
    zeros = np.zeros_like(q)
    flags = np.zeros_like(q, dtype=bool)
    n = len(robot.joints)
    none = np.full(n, np.nan)
    return Run(robot.names, [False] * n, "gravity", "rk4", 0.1, False, t, q, zeros, zeros,
               zeros, None, flags, flags, np.zeros(ROWS), np.zeros(ROWS),
               Limits(none, none, np.full(n, -np.inf), np.full(n, np.inf)), base,
               np.zeros((ROWS, 6)), list(contacts), forces)


def _result(robot) -> Result:  # type: ignore[no-untyped-def]
    return Result("simulate", "", robot.names, [])


def test_the_base_and_centre_of_mass_are_where_the_run_put_them(quadruped):
    """A base carried 1 m along x and turned 0.4 rad: its start and end positions, the
    turn, the centre of mass at both ends (pin.centerOfMass) and the total mass; no
    contact facts without contacts."""
    run = _run(quadruped, travel=1.0, turn=0.4)
    result = _result(quadruped)
    describe_run(quadruped, run, result, 0.5)
    base = result.info["floating_base"]
    assert base["frame"] == "trunk"
    assert base["position_start"] == [0.0, 0.0, 0.5]
    assert base["position_end"] == pytest.approx([1.0, 0.0, 0.5])
    assert base["rotation"] == pytest.approx(0.4, rel=1e-12)
    data = quadruped.model.createData()
    for key, row in (("com_start", 0), ("com_end", -1)):
        expected = pin.centerOfMass(quadruped.model, data,
                                    quadruped.configuration(STANCE, run.base[row]))
        assert base[key] == pytest.approx(list(expected), abs=1e-12)
    assert base["total_mass"] == pytest.approx(9.8)
    moved = np.linalg.norm(np.subtract(base["com_end"], base["com_start"]))
    assert result.notes == [f"floating base trunk: from (0, 0, 0.5) to (1, 0, 0.5) m, turned "
                            f"0.4 rad; centre of mass moved {moved:.4g} m (mass 9.8 kg)"]
    assert "contact_forces" not in result.info and result.warnings == []


def test_a_contact_that_pulls_and_one_that_slips_are_warned_of(quadruped):
    """FL pushing with |f_t| / f_n = 0.5 in one row and pulling (−1 N) in another, HR
    pushing straight up: at μ = 0.4 FL pulled and would slip, HR neither; the sums of
    normal forces per row are the rows' sums; a rigidly carried foot drifts 1 m."""
    front = np.array([[3.0, 4.0, 10.0], [0.0, 0.0, -1.0], [1.0, 0.0, 10.0],
                      [0.0, 0.0, 10.0], [0.0, 0.0, 10.0]])
    hind = np.tile([0.0, 0.0, 20.0], (ROWS, 1))
    contacts = [Contact("FL_foot"), Contact("HR_foot")]
    run = _run(quadruped, travel=1.0, contacts=contacts, forces=np.hstack([front, hind]))
    result = _result(quadruped)
    describe_run(quadruped, run, result, 0.4)
    facts = result.info["contact_forces"]
    fl, hr = facts["contacts"]
    assert fl["normal"] == [0.0, 0.0, 1.0]
    assert (fl["peak_normal_force"], fl["min_normal_force"]) == (10.0, -1.0)
    assert fl["pulled"] is True and fl["slipped"] is True
    assert fl["peak_friction_ratio"] == pytest.approx(0.5)
    assert hr["pulled"] is False and hr["slipped"] is False and hr["peak_friction_ratio"] == 0
    assert fl["drift"] == pytest.approx(1.0) and hr["drift"] == pytest.approx(1.0)
    assert facts["normal_force_sum"] == [19.0, 30.0]
    assert facts["weight"] == pytest.approx(9.8 * np.linalg.norm(quadruped.model.gravity.linear))
    assert "rotation_drift" not in fl
    assert result.warnings == [
        "contact 'FL_foot' pulls on the robot (normal force down to -1 N, first at t = 0.1 "
        "s): the simulated contacts are bilateral; a real one would have lifted off",
        "contact 'FL_foot' would slip: peak friction ratio 0.5 above μ = 0.4"]
    assert any(note.startswith("contact FL_foot (point): normal force -1 … 10 N, peak "
                               "friction ratio 0.5 (μ = 0.4), frame drift 1 m")
               for note in result.notes)
    assert result.notes[-1].startswith("contact normal forces sum to 19 … 30 N (weight")


def test_a_contact_never_pushing_has_no_friction_ratio(quadruped):
    """A foot carrying nothing in any row: no ratio (None, "—"), not slipped, not pulled."""
    run = _run(quadruped, contacts=[Contact("FL_foot")], forces=np.zeros((ROWS, 3)))
    result = _result(quadruped)
    describe_run(quadruped, run, result, 0.5)
    record = result.info["contact_forces"]["contacts"][0]
    assert record["peak_friction_ratio"] is None
    assert record["slipped"] is False and record["pulled"] is False
    assert record["drift"] == 0.0
    assert any("peak friction ratio — (μ = 0.5)" in note for note in result.notes)
    assert result.warnings == []


def test_a_tilted_ground_normal_is_the_contacts_own(quadruped):
    """A contact on a slope with normal (0, 0.6, 0.8): a force of 10 N along it is all
    normal (ratio 0); one straight up is 8 N normal with 6 N tangential (ratio 0.75)."""
    slope = Contact("FL_foot", normal=(0.0, 0.6, 0.8))
    forces = np.tile([0.0, 6.0, 8.0], (ROWS, 1))
    forces[2] = [0.0, 0.0, 10.0]
    result = _result(quadruped)
    describe_run(quadruped, _run(quadruped, contacts=[slope], forces=forces), result, 1.0)
    record = result.info["contact_forces"]["contacts"][0]
    assert record["normal"] == pytest.approx([0.0, 0.6, 0.8])
    assert record["peak_normal_force"] == pytest.approx(10.0)
    assert record["min_normal_force"] == pytest.approx(8.0)
    assert record["peak_friction_ratio"] == pytest.approx(0.75)


def test_a_6d_contact_reports_how_far_its_frame_turned(quadruped):
    """A 6d foot on a base turning 0.3 rad about z with the joints still: the frame turns
    0.3 rad with it; its force columns are the first three of its six."""
    forces = np.tile([0.0, 0.0, 50.0, 1.0, 2.0, 3.0], (ROWS, 1))
    run = _run(quadruped, turn=0.3, contacts=[Contact("FL_foot", "6d")], forces=forces)
    result = _result(quadruped)
    describe_run(quadruped, run, result, 0.5)
    record = result.info["contact_forces"]["contacts"][0]
    assert record["rotation_drift"] == pytest.approx(0.3, rel=1e-9)
    assert record["peak_normal_force"] == 50.0 and record["peak_friction_ratio"] == 0.0
    assert result.info["floating_base"]["rotation"] == pytest.approx(0.3, rel=1e-12)


def test_a_base_quaternion_and_its_negative_are_no_turn(quadruped):
    """q and −q are the same rotation: a base ending at the negated start quaternion has
    turned 0 rad."""
    run = _run(quadruped)
    base = run.base.copy()
    base[-1, 3:] = -base[-1, 3:]
    result = _result(quadruped)
    describe_run(quadruped, replace(run, base=base), result, 0.5)
    assert result.info["floating_base"]["rotation"] == pytest.approx(0.0, abs=1e-7)
