"""`load`, `make_payload` and `mobile_hint` (calc/loading.py): loads against the
pendulum's closed form (τ_g = m g l sin q) and Pinocchio's total mass, the payload's
inputs and their errors, options against their arguments, and the legged-robot note."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.calc.loading import load, make_payload, mobile_hint
from robodyn.calc.options import LoadOptions, SourceOptions
from robodyn.description.load import parse_description
from robodyn.dynamics.terms import gravity_torques
from robodyn.errors import InputError
from robodyn.model import STANDARD_GRAVITY, build_model

from support import sample

MIMIC = """<robot name="coupled"><link name="base"/>
  <link name="a"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="1"/>
    <mimic joint="j1" multiplier="-1"/></joint>
</robot>"""


def _pendulum_gravity(mass: float, q: float, g: float = 9.81, length: float = 0.5) -> float:
    """The pendulum's holding torque [N·m] with `mass` at the bob: m g l sin q."""
    return mass * g * length * np.sin(q)


def test_payload_at_the_bob_adds_to_the_closed_form():
    """2 kg at the bob's centre (bob frame, 0.5 m below the pivot) makes the holding
    torque that of a 3 kg bob, and Pinocchio's total mass 2 kg larger."""
    bare = load("pendulum")
    loaded = load("pendulum", payload="2 kg", payload_frame="bob", payload_com=[0, 0, -0.5])
    q = np.array([0.3])
    assert gravity_torques(bare.model, q)[0] == pytest.approx(_pendulum_gravity(1.0, 0.3))
    assert gravity_torques(loaded.model, q)[0] == pytest.approx(_pendulum_gravity(3.0, 0.3))
    assert pin.computeTotalMass(loaded.model.model) == pytest.approx(
        pin.computeTotalMass(bare.model.model) + 2.0)
    assert loaded.loads.payload is not None and loaded.loads.payload.mass == 2.0
    assert loaded.source == "pendulum"


def test_gravity_and_rotors_reach_the_model(tmp_path):
    """Gravity "0 0 -1.62" is the model's gravity and scales the closed form; a rotor
    map is the joint's armature; a rotor file's armature and damping reach the model,
    the file named in the loads."""
    moon = load("pendulum", gravity="0 0 -1.62", rotors={"pivot": 0.2})
    np.testing.assert_array_equal(moon.model.model.gravity.linear, [0.0, 0.0, -1.62])
    assert gravity_torques(moon.model, np.array([0.3]))[0] == pytest.approx(
        _pendulum_gravity(1.0, 0.3, g=1.62))
    np.testing.assert_array_equal(moon.model.model.armature, [0.2])
    assert moon.loads.rotors is None and dict(moon.loads.armature) == {"pivot": 0.2}
    side = tmp_path / "rotors.toml"
    side.write_text("[pivot]\narmature = 0.4\ndamping = 0.3\n")
    filed = load("pendulum", rotors=str(side))
    np.testing.assert_array_equal(filed.model.model.armature, [0.4])
    assert filed.model.joints[0].damping == 0.3
    assert filed.loads.rotors == str(side) and filed.loads.gravity == STANDARD_GRAVITY


def test_options_stand_for_their_arguments_but_not_beside_them(tmp_path):
    """LoadOptions give the same model as the arguments they stand for; options= with
    one of those arguments, or sources= with xacro_args, is a TypeError."""
    options = LoadOptions(gravity="0 0 -5", payload="1.5 kg", payload_frame="bob",
                          payload_com="0 0 -50 cm", friction=False)
    given = load("pendulum", options=options)
    spelled = load("pendulum", gravity="0 0 -5", payload="1.5 kg", payload_frame="bob",
                   payload_com="0 0 -50 cm", friction=False)
    assert given.loads == spelled.loads and given.loads.friction is False
    q = np.array([1.1])
    assert gravity_torques(given.model, q)[0] == pytest.approx(
        _pendulum_gravity(2.5, 1.1, g=5.0))
    with pytest.raises(TypeError, match="give options= or gravity … friction, not both"):
        load("pendulum", options=options, friction=False)
    with pytest.raises(TypeError, match="give sources= or xacro_args"):
        load("pendulum", sources=SourceOptions(), xacro_args={"a": "1"})


def test_mimic_and_base_choices_reach_the_model(tmp_path):
    """mimic=False frees the mimic joint (two user joints, not one); base="floating"
    gives a floating model with no legged-robot note."""
    path = tmp_path / "coupled.urdf"
    path.write_text(MIMIC)
    assert load(str(path)).joints == ["j1"]
    assert load(str(path), mimic=False).joints == ["j1", "j2"]
    floating = load("quadruped", base="floating")
    assert floating.model.floating
    assert not any("looks legged" in note for note in floating.notes)


def test_make_payload_converts_units_and_fills_defaults():
    """Mass "500 g" is 0.5 kg; CoM "10 0 0 cm" is (0.1, 0, 0) m; no CoM is the frame
    origin and no inertia a point mass; no mass at all is no payload."""
    payload = make_payload("500 g", "tool0", "10 0 0 cm")
    assert payload is not None
    assert payload.mass == pytest.approx(0.5) and payload.frame == "tool0"
    np.testing.assert_allclose(payload.com, [0.1, 0.0, 0.0], rtol=1e-12)
    np.testing.assert_array_equal(payload.inertia, np.zeros((3, 3)))
    point = make_payload(2.0)
    assert point is not None and point.frame is None and point.com == (0.0, 0.0, 0.0)
    assert make_payload(None) is None


def test_payload_inertia_of_three_or_six_values():
    """3 values are the principal moments (a diagonal tensor); 6 are ixx iyy izz ixy ixz
    iyz, placed symmetrically."""
    diagonal = make_payload(1.0, inertia="1 2 3")
    assert diagonal is not None
    np.testing.assert_array_equal(diagonal.inertia, np.diag([1.0, 2.0, 3.0]))
    full = make_payload(1.0, inertia=[2.0, 3.0, 4.0, 0.1, 0.2, 0.3])
    assert full is not None
    np.testing.assert_array_equal(full.inertia, [[2.0, 0.1, 0.2], [0.1, 3.0, 0.3],
                                                 [0.2, 0.3, 4.0]])


@pytest.mark.parametrize(("arguments", "message"), [
    ({"mass": None, "frame": "tool0"}, "payload_frame, payload_com and payload_inertia "
                                       "need a payload mass"),
    ({"mass": None, "inertia": "1 1 1"}, "need a payload mass"),
    ({"mass": -1.0}, "--payload: mass -1 kg is negative"),
    ({"mass": "2 m"}, "--payload: '2 m' is not a mass"),
    ({"mass": 1.0, "inertia": "1 2 3 4"}, "--payload-inertia: expected 3 values"),
    ({"mass": 1.0, "inertia": "1 1 3"}, "principal moments 1, 1, 3 kg·m² are not those of a "
                                       "rigid body"),
    ({"mass": 1.0, "inertia": "-1 2 2"}, "principal moments -1, 2, 2 kg·m²"),
    ({"mass": 1.0, "com": "1 2"}, "--payload-com: expected 3 values"),
])
def test_payload_errors_name_the_option_and_value(arguments, message):
    """A detail without a mass, a negative mass, a mass of the wrong kind, an inertia of
    the wrong count, or one violating J1 + J2 ≥ J3 or J ≥ 0: InputErrors saying so."""
    with pytest.raises(InputError) as error:
        make_payload(**arguments)
    assert message in error.value.message


def test_a_rod_inertia_is_a_rigid_body():
    """A thin rod's moments (J, J, 0) meet J1 + J2 ≥ J3 at its edge: accepted, as is a
    6-value tensor whose off-diagonal terms keep it positive."""
    assert make_payload(1.0, inertia="0 0.1 0.1") is not None
    assert make_payload(1.0, inertia="2 2 2 0.5 0 0") is not None


def test_mobile_hint_names_the_feet():
    """The fixed quadruped: the note names its four feet and the root, and suggests
    --base floating with a point contact at each; load adds it to the notes."""
    hint = mobile_hint(build_model(parse_description(sample("quadruped").read_bytes(),
                                                     "quadruped.urdf")))
    assert hint is not None
    assert "feet FL_foot, FR_foot, HL_foot, HR_foot" in hint
    assert "root link 'trunk' fixed to the world" in hint
    assert hint.endswith("--base floating --contact FL_foot --contact FR_foot "
                         "--contact HL_foot --contact HR_foot")
    assert hint in load("quadruped").notes


def test_two_feet_need_six_dimensional_contacts():
    """A biped (two links named foot): the suggested contacts are FRAME:6d, since two
    point contacts cannot hold a roll; one foot alone gives no note."""
    legs = "".join(
        f'<link name="{side}_shin"/><link name="{side}_foot"/>'
        f'<joint name="{side}_knee" type="revolute"><parent link="hip"/>'
        f'<child link="{side}_shin"/><axis xyz="0 1 0"/>'
        '<limit lower="-1" upper="1" effort="10" velocity="1"/></joint>'
        f'<joint name="{side}_ankle" type="revolute"><parent link="{side}_shin"/>'
        f'<child link="{side}_foot"/><axis xyz="0 1 0"/>'
        '<limit lower="-1" upper="1" effort="10" velocity="1"/></joint>'
        for side in ("left", "right"))
    biped = f'<robot name="biped"><link name="hip"/>{legs}</robot>'
    hint = mobile_hint(build_model(parse_description(biped.encode(), "biped.urdf")))
    assert hint is not None
    assert "--contact left_foot:6d --contact right_foot:6d" in hint
    one = biped.replace("right_foot", "right_hand")
    assert mobile_hint(build_model(parse_description(one.encode(), "one.urdf"))) is None


def test_rotor_map_values_are_checked_as_a_rotor_files_are():
    """A {joint: armature} map takes numbers [kg·m²] or texts with a unit ("0.3 kg*m^2"
    is 0.3, as in a rotor file); a negative, NaN, list or word value, or a rotors= that is
    neither a path nor a map, is an InputError naming the joint, never NumPy's error
    or a negative armature in the model."""
    texts = load("pendulum", rotors={"pivot": "0.3 kg*m^2"})
    np.testing.assert_allclose(texts.model.model.armature, [0.3], rtol=1e-15)
    for value, message in ((-0.1, "armature -0.1 kg·m² is negative"),
                           (float("nan"), "nan is not a finite number"),
                           ([1.0], "expected a number"), ("abc", "'abc' is not a number"),
                           ("2 kg", "'2 kg' is not a moment of inertia")):
        with pytest.raises(InputError, match=f"^--rotors of joint 'pivot': {message}"):
            load("pendulum", rotors={"pivot": value})
    with pytest.raises(InputError, match=r"^--rotors: expected a rotor file's path or a"):
        load("pendulum", rotors=["pivot"])  # type: ignore[arg-type]
