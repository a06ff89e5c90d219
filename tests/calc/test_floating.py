"""The API's floating base (calc/floating.py): base states from text with units, the
contact list and its errors, the JSON of contacts and totals against the quadruped's
closed forms (mass 9.8 kg, its centre of mass with straight legs, m g / 4 per foot), the
warnings on gravity, violated and moving contacts."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest

from robodyn.calc.floating import (
    base_state,
    contact_list,
    contact_record,
    describe,
    floating_inputs,
    moving_contacts,
)
from robodyn.calc.loading import load
from robodyn.dynamics.contacts import Balance, Contact, ContactForce, ContactMotion, balance
from robodyn.errors import InputError, NameNotFound, OptionError

FEET = ["FL_foot", "FR_foot", "HL_foot", "HR_foot"]
MASS = 6.0 + 4 * (0.6 + 0.3 + 0.05)  # trunk, then each leg's thigh, shin and foot [kg]


@pytest.fixture(scope="module")
def quadruped():  # type: ignore[no-untyped-def]
    return load("quadruped", base="floating").model


@pytest.fixture(scope="module")
def ir6():  # type: ignore[no-untyped-def]
    return load("ir6").model


def _standing(robot, height: float = 0.5, gravity=None):  # type: ignore[no-untyped-def]
    """q of the quadruped with straight legs and its trunk at `height`, and the balance
    of its four point feet at rest (no least μ or torque ranges)."""
    base = base_state(robot, f"0 0 {height} 0 0 0")
    assert base is not None
    q = robot.configuration(np.zeros(len(robot.joints)), base.pose)
    zero = np.zeros(robot.model.nv)
    tau = pin.rnea(robot.model, robot.data, q, zero, zero)
    return q, balance(robot, q, tau, [Contact(f) for f in FEET], detail=False)


def test_base_state_reads_lengths_angles_and_rates(quadruped):
    """"1 2 3 0 0 90 deg" is a base at (1, 2, 3) m turned a quarter about z (quaternion
    (0, 0, sin 45°, cos 45°)); "180 deg/s" is π rad/s; numbers pass as SI; nothing given
    is the origin at rest."""
    state = base_state(quadruped, "1 2 3 0 0 90 deg", "1 0 0 0 0 180 deg/s",
                       [0, 0, 1, 0, 0, 0])
    assert state is not None
    half = np.sqrt(0.5)
    np.testing.assert_allclose(state.pose, [1, 2, 3, 0, 0, half, half], atol=1e-15)
    np.testing.assert_allclose(state.twist, [1, 0, 0, 0, 0, np.pi], rtol=1e-15)
    np.testing.assert_array_equal(state.acceleration, [0, 0, 1, 0, 0, 0])
    quaternion = base_state(quadruped, [0, 0, 1, 0, 0, half, half])
    assert quaternion is not None
    np.testing.assert_allclose(quaternion.pose, [0, 0, 1, 0, 0, half, half], rtol=1e-15)
    rest = base_state(quadruped)
    assert rest is not None
    np.testing.assert_array_equal(rest.pose, [0, 0, 0, 0, 0, 0, 1])
    assert not rest.twist.any() and not rest.acceleration.any()


@pytest.mark.parametrize(("arguments", "message"), [
    ({"pose": "1 2 3"}, "--base-pose: expected 6 values (x y z roll pitch yaw) or 7 "
                        "(x y z qx qy qz qw), got 3"),
    ({"pose": "1 m 2 3 4 5 6 kg"}, "--base-pose entry 6: '6 kg' is not an angle"),
    ({"twist": "1 2 3"}, "--base-twist: expected 6 values (3 linear, 3 angular), got 3"),
    ({"twist": "1 m/s 0 0 0 0 1 m/s"}, "--base-twist entry 6: '1 m/s' is not an angular"),
    ({"acceleration": [1, 2]}, "--base-acc: expected 6 values"),
])
def test_bad_base_values_name_the_option_and_entry(quadruped, arguments, message):
    """A wrong count or a unit of the wrong kind: an InputError naming the option (and
    the entry)."""
    with pytest.raises(InputError) as error:
        base_state(quadruped, **arguments)
    assert message in error.value.message


def test_a_fixed_base_takes_no_base_values_and_no_contacts(ir6):
    """ir6 (fixed): no base state; a base value or a contact is an OptionError naming
    it and suggesting --base floating; with refuse_fixed=False its contacts are parsed
    (forward refuses them itself)."""
    assert floating_inputs(ir6) == (None, [])
    for arguments, option in (({"pose": "0 0 1 0 0 0"}, "--base-pose"),
                              ({"twist": [0] * 6}, "--base-twist"),
                              ({"acceleration": [0] * 6}, "--base-acc")):
        with pytest.raises(OptionError, match=f"{option} needs a floating base") as error:
            base_state(ir6, **arguments)
        assert error.value.hint == "add --base floating"
    with pytest.raises(OptionError, match="--contact needs a floating base"):
        floating_inputs(ir6, contacts=["tool0"])
    assert floating_inputs(ir6, contacts=["tool0:6d"], refuse_fixed=False) == (
        None, [Contact("tool0", "6d")])


def test_contacts_are_parsed_and_checked(quadruped):
    """FRAME, FRAME:6d and FRAME@normal become Contacts (normal made unit); Contact
    values pass as they are; a frame twice or an unknown one is an InputError naming it."""
    base, contacts = floating_inputs(quadruped, contacts=["FL_foot", "FR_foot:6d",
                                                          "HL_foot@0,0,2"])
    assert base is not None
    assert contacts == [Contact("FL_foot"), Contact("FR_foot", "6d"),
                        Contact("HL_foot", "point", (0.0, 0.0, 1.0))]
    given = Contact("HR_foot", "6d", "frame")
    assert contact_list(quadruped, [given, "FL_foot"]) == [given, Contact("FL_foot")]
    assert contact_list(quadruped, None) == [] and contact_list(quadruped, []) == []
    with pytest.raises(InputError, match="--contact: frame 'FL_foot' is given twice"):
        contact_list(quadruped, ["FL_foot", "FL_foot:6d"])
    with pytest.raises(NameNotFound, match="--contact: no frame named 'FL_fot'") as error:
        contact_list(quadruped, ["FL_fot"])
    assert "did you mean 'FL_foot'?" in (error.value.hint or "")


def _force(ratio: float, unloaded: bool = False, moment: bool = False) -> ContactForce:
    kind = "6d" if moment else "point"
    return ContactForce(Contact("F", kind), np.array([ratio * 10.0, 0.0, 10.0]),
                        np.array([0.0, 0.5, 0.0]) if moment else None, 10.0, ratio,
                        np.array([0.05, 0.0]) if moment else None, np.array([0.0, 0.0, 1.0]),
                        unloaded)


def test_contact_record_judges_friction_against_the_coefficient():
    """At μ = 0.5: a ratio of 0.2 holds, 0.8 slips; a pulling contact (ratio inf) has no
    ratio and slips; an unloaded one (ratio 0 or 0/0) has no ratio and does not slip. Records are
    JSON-ready lists and floats."""
    held = contact_record(_force(0.2), 0.5)
    assert held == {"frame": "F", "kind": "point", "normal": [0.0, 0.0, 1.0],
                    "force": [2.0, 0.0, 10.0], "normal_force": 10.0, "friction_ratio": 0.2,
                    "unloaded": False, "slips": False}
    assert contact_record(_force(0.8), 0.5)["slips"] is True
    pulls = contact_record(_force(np.inf), 0.5)
    assert pulls["friction_ratio"] is None and pulls["slips"] is True
    idle = contact_record(_force(0.0, unloaded=True), 0.5)
    assert idle["friction_ratio"] is None and idle["slips"] is False
    nothing = ContactForce(Contact("F"), np.zeros(3), None, 0.0, float("nan"), None,
                           np.array([0.0, 0.0, 1.0]), unloaded=True)  # 0/0
    assert contact_record(nothing, 0.5)["slips"] is False
    assert json.loads(json.dumps(held)) == held


def test_a_six_d_contact_adds_its_moment_and_centre_of_pressure():
    """A 6d contact's record has its moment [N·m] and centre of pressure [m] too."""
    record = contact_record(_force(0.1, moment=True), 0.5)
    assert record["kind"] == "6d"
    assert record["moment"] == [0.0, 0.5, 0.0] and record["cop"] == [0.05, 0.0]


def test_describe_gives_the_totals_and_the_feet_forces(quadruped):
    """Standing on straight legs at 0.5 m: total mass 9.8 kg; the centre of mass on the
    z axis at (6·0.5 + 4·(0.6·0.4 + 0.3·0.2 + 0.05·0.1)) / 9.8 m; each foot pushes
    m g / 4 up, within friction; no warning; the base frame and its wrench as given."""
    q, standing = _standing(quadruped)
    info: dict[str, object] = {}
    warnings = describe(quadruped, info, q, np.zeros(6), standing, 0.5)
    assert warnings == []
    assert info["total_mass"] == pytest.approx(MASS, rel=1e-12)
    height = (6 * 0.5 + 4 * (0.6 * 0.4 + 0.3 * 0.2 + 0.05 * 0.1)) / MASS
    np.testing.assert_allclose(info["com"], [0.0, 0.0, height], atol=1e-12)
    assert info["base"] == {"frame": "trunk", "axes": "world", "point": "base origin",
                            "wrench": [0.0] * 6}
    feet = info["contacts"]
    assert [c["frame"] for c in feet] == FEET  # type: ignore[union-attr]
    for contact in feet:  # type: ignore[union-attr]
        assert contact["normal_force"] == pytest.approx(MASS * 9.81 / 4, rel=1e-9)
        assert contact["slips"] is False
    assert info["held"] is True and info["friction_coefficient"] == 0.5
    json.dumps(info)


def test_describe_moves_the_com_with_the_base(quadruped):
    """The centre of mass follows the base: 0.1 m higher, 0.1 m higher."""
    low, high = {}, {}  # type: ignore[var-annotated]
    for info, height in ((low, 0.5), (high, 0.6)):
        q, standing = _standing(quadruped, height)
        describe(quadruped, info, q, None, standing, 0.5)
    np.testing.assert_allclose(np.subtract(high["com"], low["com"]), [0, 0, 0.1], atol=1e-12)
    assert low["base"]["wrench"] is None


def test_describe_of_a_fixed_base_adds_nothing(ir6):
    """A fixed base: no info, no warnings."""
    info: dict[str, object] = {}
    assert describe(ir6, info, np.zeros(6), None, None, 0.5) == [] and info == {}


def test_describe_without_a_balance_gives_totals_only(quadruped):
    """No contacts (balance None): totals and base only."""
    q, _ = _standing(quadruped)
    info: dict[str, object] = {}
    assert describe(quadruped, info, q, np.ones(6), None, 0.5) == []
    assert set(info) == {"total_mass", "com", "base"}


def test_unbounded_ranges_and_friction_become_null(quadruped):
    """An infinite least friction coefficient and infinite torque bounds are null in
    the JSON; the reason is kept and said in a warning ("not held: …")."""
    q, standing = _standing(quadruped)
    ranges = np.tile([-np.inf, 2.0], (len(quadruped.joints), 1))
    odd = Balance(standing.forces, standing.joint_forces, 0.0, False, "it tips", True, 0.5,
                  float("inf"), ranges)
    info: dict[str, object] = {}
    warnings = describe(quadruped, info, q, None, odd, 0.5)
    assert info["least_friction_coefficient"] is None
    joints = info["torque_range"]["joints"]  # type: ignore[index]
    assert list(joints) == quadruped.names and joints["FL_hip"] == [None, 2.0]
    assert info["reason"] == "it tips"
    assert "the pose is not held: it tips" in warnings


def test_gravity_along_the_ground_is_warned(quadruped):
    """Gravity along −x with the ground's normal +z (90° apart): a warning naming every
    foot and --contact-normal (world gravity −z warns of nothing: the test above)."""
    sideways = load("quadruped", base="floating", gravity="-9.81 0 0").model
    q, standing = _standing(quadruped)  # feet on the ground z = 0, normals +z
    warnings = describe(sideways, {}, q, None, standing, 0.5)
    (warning,) = [w for w in warnings if "more than 45°" in w]
    assert warning.startswith("gravity (-9.81 0 0 m/s²)")
    assert f"normal at {', '.join(FEET)}:" in warning and "--contact-normal" in warning


def test_violated_contacts_are_recorded_and_warned(quadruped):
    """A point contact moving at (0.3, 0.4, 0) m/s: its record and a warning at 0.5
    m/s; a 6d one turning adds its angular rates; one at rest no warning."""
    q, standing = _standing(quadruped)
    moving = ContactMotion(Contact("FL_foot"), np.array([0.3, 0.4, 0.0]),
                           np.array([0.0, 0.0, 2.0]), True)
    turning = ContactMotion(Contact("FR_foot", "6d"), np.zeros(6),
                            np.array([0, 0, 0, 0, 0, 3.0]), True)
    still = ContactMotion(Contact("HL_foot"), np.zeros(3), np.zeros(3), False)
    info: dict[str, object] = {}
    warnings = describe(quadruped, info, q, None, standing, 0.5, [moving, turning, still])
    motion = info["contact_motion"]
    assert motion["violated"] is True and motion["axes"] == "world"  # type: ignore[index]
    records = motion["contacts"]  # type: ignore[index]
    assert records[0] == {"frame": "FL_foot", "velocity": [0.3, 0.4, 0.0],
                          "acceleration": [0.0, 0.0, 2.0], "violated": True}
    assert records[1]["angular_acceleration"] == [0.0, 0.0, 3.0]
    assert "angular_velocity" not in records[0]
    said = [w for w in warnings if "is violated" in w]
    assert len(said) == 2
    assert "contact 'FL_foot' is violated: the state moves its frame at 0.5 m/s and " \
           "accelerates it at 2 m/s²" in said[0]
    assert "turning at 0 rad/s and 3 rad/s²" in said[1]


def test_moving_contacts_warn_of_feet_the_state_moves(quadruped, ir6):
    """The base sliding at 0.2 m/s along x carries each foot at 0.2 m/s: four warnings;
    at rest, none; a fixed base or no base state, none."""
    contacts = [Contact(f) for f in FEET]
    state = {"q": np.zeros(len(quadruped.joints)), "qd": np.zeros(len(quadruped.joints))}
    sliding = base_state(quadruped, "0 0 0.5 0 0 0", [0.2, 0, 0, 0, 0, 0])
    warnings = moving_contacts(quadruped, state, sliding, contacts)
    assert [w.split("'")[1] for w in warnings] == FEET
    assert all("moves at 0.2 m/s in this state" in w for w in warnings)
    assert moving_contacts(quadruped, state, base_state(quadruped, "0 0 0.5 0 0 0"),
                           contacts) == []
    assert moving_contacts(quadruped, state, None, contacts) == []
    assert moving_contacts(ir6, {"q": np.zeros(6), "qd": np.ones(6)}, None,
                           [Contact("tool0")]) == []


def test_one_contact_given_alone_is_that_contact(quadruped):
    """contacts="FL_foot" (a string, not a list) is the one contact FL_foot, not the
    frames "F", "L", … of its letters; a Contact alone likewise."""
    assert contact_list(quadruped, "FL_foot:6d") == [Contact("FL_foot", "6d")]
    assert contact_list(quadruped, Contact("HL_foot")) == [Contact("HL_foot")]
    assert floating_inputs(quadruped, contacts="FR_foot")[1] == [Contact("FR_foot")]
    robot = load("quadruped", base="floating")
    alone = robot.forward(q=np.zeros(len(robot.joints)), base_pose="0 0 0.35 0 0 0",
                          contacts="FL_foot:6d")
    listed = robot.forward(q=np.zeros(len(robot.joints)), base_pose="0 0 0.35 0 0 0",
                           contacts=["FL_foot:6d"])
    assert alone.info["contacts"] == listed.info["contacts"]
