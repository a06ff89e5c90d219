"""calc/simulation.py: user values into a controller, a plant and a run, against closed
forms (a small-angle pendulum's cos ωt, a floating robot's free fall ½ g t², critical
damping 2√(Kp M_ii) and 2√Kp), against what a controller guarantees (gravity
compensation holds still, PD with gravity compensation settles at its target), and its
refusals, each naming its option."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest

import robodyn
from robodyn.calc.simulation import FIXED, Body, gain_vector, run_simulation
from robodyn.dynamics.simulation.controllers import GAIN_KINDS
from robodyn.errors import InputError, NameNotFound, OptionError

G = 9.81
PD = GAIN_KINDS["pd-gravity"]
CT = GAIN_KINDS["computed-torque"]


@pytest.fixture(scope="module")
def arm():  # type: ignore[no-untyped-def]
    """The two-link arm (no friction in its URDF)."""
    return robodyn.load("two_link_arm")


@pytest.fixture(scope="module")
def scara():  # type: ignore[no-untyped-def]
    """The SCARA: revolute j1, j2, j4 and the prismatic quill."""
    return robodyn.load("scara")


def _arm_mass_diagonal(q: np.ndarray) -> np.ndarray:
    """M11, M22 of the two-link arm (tip masses 1 and 0.5 kg, 1 and 0.8 m, their own
    inertias 0.001 and 0.0005 kg·m²)."""
    m11 = 1.0 + 0.001 + 0.5 * (1.0 + 0.64 + 1.6 * np.cos(q[1])) + 0.0005
    return np.array([m11, 0.5 * 0.64 + 0.0005])


# ---------------------------------------------------------------- gain_vector

@pytest.mark.parametrize(("value", "expected"), [
    ("100", [100.0] * 4),
    (7.5, [7.5] * 4),
    ("1, 2, 3, 4", [1.0, 2.0, 3.0, 4.0]),
    ([1, 2, 3, 4], [1.0, 2.0, 3.0, 4.0]),
    ("j4=4, quill=3 N/mm, j2=2, j1=1", [1.0, 2.0, 3000.0, 4.0]),
    ({"j4": 4, "quill": 3000, "j2": 2, "j1": 1}, [1.0, 2.0, 3000.0, 4.0]),
])
def test_gain_vector_forms(scara, value, expected):
    """One gain for all, one per joint in order, or every joint by name (text with the
    prismatic quill's unit N/mm → 1000 N/m, or a map of SI numbers): the same per-joint
    gains."""
    np.testing.assert_allclose(gain_vector(scara, value, PD["kp"], "--kp"), expected,
                               rtol=1e-15)


def test_gain_vector_map_values_take_their_joints_units(scara):
    """A map's value may be text with its joint's unit, as in every other {joint: value}
    of the API: {"quill": "3 N/mm"} is 3000 N/m, {"j1": "10 N*m/deg"} 572.96 N·m/rad."""
    gains = gain_vector(scara, {"j1": "10 N*m/deg", "j2": 2, "quill": "3 N/mm", "j4": "4"},
                        PD["kp"], "--kp")
    np.testing.assert_allclose(gains, [10 * 180 / np.pi, 2.0, 3000.0, 4.0], rtol=1e-12)
    with pytest.raises(InputError, match=r"--kp of joint 'quill'.*'3 N\*m/rad' is not"):
        gain_vector(scara, {"j1": 1, "j2": 2, "quill": "3 N*m/rad", "j4": 4}, PD["kp"],
                    "--kp")


def test_gain_vector_units_follow_the_joint_kind(arm):
    """An angular stiffness in N·m/deg is converted per radian (× 180/π); the same text is
    no stiffness of the prismatic quill, which is named."""
    np.testing.assert_allclose(gain_vector(arm, "10 N*m/deg", PD["kp"], "--kp"),
                               [10 * 180 / np.pi] * 2, rtol=1e-12)
    with pytest.raises(InputError, match="--kp of joint 'quill'"):
        gain_vector(robodyn.load("scara"), "10 N*m/deg", PD["kp"], "--kp")


@pytest.mark.parametrize(("value", "error", "message"), [
    ("j1=1, 2", InputError, "--kp: mix of positional and name=value entries in 'j1=1, 2'"),
    ("j1=1", InputError, "--kp: no gain for joints j2, quill, j4"),
    ("j1=1, j1=2, j2=1, quill=1, j4=1", InputError, "--kp: joint 'j1' is given twice"),
    ("jx=1, j1=1", NameNotFound, "--kp: no joint named 'jx'"),
    ("1 2", InputError, "--kp: expected 1 value (for every joint) or 4 (one per joint), "
                        "got 2"),
    ("-1", InputError, "--kp: gains must be ≥ 0, got -1, -1, -1, -1"),
    ([1, 2], InputError, "--kp: expected 1 finite value or 4, got 2"),
    ([1, 2, np.nan, 4], InputError, "--kp: expected 1 finite value or 4, got 4"),
    ({"j1": 1}, InputError, "--kp: no gain for j2, quill, j4"),
    ({"j1": 1, "j2": 1, "quill": 1, "j4": 1, "zz": 1}, NameNotFound,
     "--kp: no joint named 'zz'"),
    ({"j1": 1, "j2": 2, "quill": 3, "j4": -4}, InputError, "--kp: gains must be ≥ 0"),
])
def test_gain_vector_refusals(scara, value, error, message):
    """Each malformed gain is refused with a message naming the option and the problem."""
    with pytest.raises(error, match=re.escape(message)):
        gain_vector(scara, value, PD["kp"], "--kp")


# ---------------------------------------------------------------- runs

def test_small_oscillations_of_the_frictionless_pendulum():
    """No torque from q0 = 1 mrad at rest: q(t) = q0 cos ωt, ω² = m g l / (I + m l²);
    the inputs record the settings and start state."""
    robot = robodyn.load("pendulum", friction=False)
    result = robot.simulate(q0=[1e-3], duration=0.5, controller="none")
    run = result.run
    omega = np.sqrt(1.0 * G * 0.5 / (0.001 + 0.25))
    np.testing.assert_allclose(run.t, np.linspace(0.0, 0.5, 501), rtol=0, atol=1e-12)
    np.testing.assert_allclose(run.q[:, 0], 1e-3 * np.cos(omega * run.t), rtol=0, atol=1e-9)
    assert result.inputs["simulation"] == {"controller": "none", "integrator": "rk4",
                                           "dt": 1e-3, "steps": 500, "saturate": False}
    assert result.inputs["q"] == [1e-3] and result.inputs["qd"] == [0.0]


def test_gravity_compensation_holds_the_arm_still(arm):
    """The gravity controller cancels g(q0) exactly: the arm stays at q0, at rest."""
    result = arm.simulate(q0="0.3 0.4", duration=0.05, controller="gravity",
                          integrator="semi-implicit")
    np.testing.assert_allclose(result.run.q, np.tile([0.3, 0.4], (51, 1)), atol=1e-12)
    np.testing.assert_allclose(result.run.qd, 0.0, atol=1e-10)


def test_pd_gravity_settles_at_its_target_with_critical_damping(arm):
    """PD with gravity compensation goes to its target; Kd defaults to 2√(Kp M_ii) at the
    target (said in a note), recorded with the gains' units."""
    target = np.array([0.3, -0.2])
    result = arm.simulate(q0="0 0", duration=3.0, dt=0.01, controller="pd-gravity",
                          target="0.3 -0.2", kp="100, 50")
    np.testing.assert_allclose(result.run.q[-1], target, atol=1e-4)
    settings = result.inputs["simulation"]
    expected_kd = 2 * np.sqrt(np.array([100.0, 50.0]) * _arm_mass_diagonal(target))
    np.testing.assert_allclose(settings["kd"], expected_kd, rtol=1e-9)
    assert settings["kp"] == [100.0, 50.0] and settings["target"] == [0.3, -0.2]
    assert settings["gain_units"] == {"kp": ["N*m/rad"] * 2, "kd": ["N*m*s/rad"] * 2}
    assert any(note.startswith("--kd: critical damping") for note in result.notes)


def test_computed_torque_tracks_a_reference_map(arm):
    """A reference map: the run starts at its first time and row (q and q̇), lasts its
    span, and computed torque with Kd = 2√Kp follows a reference it starts on."""
    t = np.linspace(1.0, 1.2, 21)
    q = np.column_stack([0.1 + t - 1.0, 0.2 - 0.5 * (t - 1.0)])
    qd = np.tile([1.0, -0.5], (21, 1))
    result = arm.simulate(reference={"t": t, "q": q, "qd": qd}, controller="computed-torque",
                          kp=400)
    run = result.run
    assert run.t[0] == 1.0 and run.t[-1] == pytest.approx(1.2, abs=1e-12)
    np.testing.assert_array_equal(run.q[0], q[0])
    np.testing.assert_array_equal(run.qd[0], qd[0])
    np.testing.assert_allclose(run.q[-1], q[-1], atol=1e-6)
    assert result.inputs["simulation"]["kd"] == [40.0, 40.0]
    assert result.inputs["simulation"]["gain_units"]["kp"] == ["1/s^2"] * 2


@pytest.mark.parametrize("q, message", [
    (np.zeros((3, 1)), "reference: q must have one column per joint (shoulder, elbow), "
                       "got shape (3, 1)"),
    (np.zeros((3, 3)), "reference: q must have one column per joint (shoulder, elbow), "
                       "got shape (3, 3)"),
    ([["a", "b"]] * 3, "reference: q holds values that are not numbers"),
])
def test_a_reference_map_of_the_wrong_shape_is_an_input_error(arm, q, message):
    """A reference map whose q has too few or too many columns, or words, is refused
    naming it (an InputError), not a Pinocchio ValueError from deep in the first step."""
    with pytest.raises(InputError, match=re.escape(message)):
        arm.simulate(reference={"t": [0.0, 0.1, 0.2], "q": q}, controller="computed-torque",
                     kp=100)


def test_a_one_joint_reference_map_may_give_q_as_a_flat_sequence():
    """For a robot with one joint, a flat q (one value per sample) is that joint's column,
    as q[:, None] is."""
    pendulum = robodyn.load("pendulum", friction=False)
    t = np.linspace(0.0, 0.2, 21)
    runs = [pendulum.simulate(reference={"t": t, "q": q}, controller="computed-torque",
                              kp=100).run for q in (0.1 * t, list(0.1 * t), 0.1 * t[:, None])]
    for run in runs[:2]:
        np.testing.assert_array_equal(run.q, runs[2].q)


def test_a_reference_file_gives_start_and_duration(arm, tmp_path):
    """A reference CSV (t, q_<joint>): the run starts at its first row, its derived q̇
    noted; a duration past its end is noted as holding the last position."""
    path = tmp_path / "reference.csv"
    rows = [f"{0.5 + 0.01 * i:.2f},{0.1 * i},{-0.05 * i}" for i in range(11)]
    path.write_text("t,q_shoulder,q_elbow\n" + "\n".join(rows) + "\n")
    result = arm.simulate(reference=str(path), duration=0.2, controller="pd-gravity", kp=50,
                          kd=5)
    assert result.run.t[0] == 0.5
    np.testing.assert_array_equal(result.run.q[0], [0.0, 0.0])
    assert result.inputs["simulation"]["reference"] == str(path)
    assert result.inputs["simulation"]["kd"] == [5.0, 5.0]
    assert any(n.startswith(f"reference {path}: derived from q(t)") for n in result.notes)
    assert any("the reference ends at t = 0.6 s" in n for n in result.notes)


def test_a_floating_robot_falls_freely():
    """A floating quadruped with no contacts and no torque falls as a body: its base
    z(t) = z0 − ½ g t² (joints at rest stay at rest), and the inputs name the base."""
    robot = robodyn.load("quadruped", base="floating")
    q0 = [0.5, -1.0] * 4
    result = robot.simulate(q0=q0, duration=0.1, dt=0.01, controller="none",
                            base_pose="0 0 1 0 0 0")
    run = result.run
    np.testing.assert_allclose(run.q, np.tile(q0, (11, 1)), atol=1e-9)
    base = np.asarray(run.base)  # x y z qx qy qz qw per step
    np.testing.assert_allclose(base[:, 2], 1.0 - 0.5 * G * run.t**2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(base[:, :2], 0.0, atol=1e-12)
    np.testing.assert_allclose(base[:, 3:], np.tile([0, 0, 0, 1.0], (11, 1)), atol=1e-12)
    np.testing.assert_allclose(np.asarray(run.base_twist)[-1], [0, 0, -G * 0.1, 0, 0, 0],
                               atol=1e-12)
    assert result.inputs["base"] == {"type": "floating", "frame": "trunk",
                                     "pose": [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                                     "twist": [0.0] * 6, "acceleration": [0.0] * 6}
    assert any("Coulomb friction of a floating robot" in n for n in result.notes)


def test_output_is_the_run_as_csv(arm, tmp_path):
    """output= writes the run (t, q_<joint>, …) as CSV, the rows those of result.run; the
    summary says where it went."""
    out = tmp_path / "run.csv"
    result = arm.simulate(q0="0.3 0.4", duration=0.02, controller="none", output=str(out))
    with out.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 21
    np.testing.assert_allclose([float(r["t"]) for r in rows], result.run.t, rtol=1e-15)
    np.testing.assert_allclose([[float(r["q_shoulder"]), float(r["q_elbow"])] for r in rows],
                               result.run.q, rtol=1e-15)
    assert result.info["run"] == str(out)
    assert f"run written to {out}" in result.notes


def test_output_may_not_replace_the_reference(arm, tmp_path):
    """The reference file is protected: writing the run over it is refused."""
    path = tmp_path / "reference.csv"
    path.write_text("t,q_shoulder,q_elbow\n0,0,0\n0.1,0,0\n0.2,0,0\n")
    before = path.read_text()
    with pytest.raises(InputError, match=re.escape(str(path))):
        arm.simulate(reference=str(path), controller="pd-gravity", kp=1, output=str(path))
    assert path.read_text() == before


def test_an_uneven_duration_is_rounded_to_whole_steps(arm):
    """10.5 steps' duration runs 10 steps, and a note gives the true length."""
    result = arm.simulate(q0="0 0", duration=0.0105, dt=0.001, controller="gravity")
    assert result.inputs["simulation"]["steps"] == 10
    assert "10 steps of 0.001 s: the run lasts 0.01 s" in result.notes


@pytest.mark.parametrize(("given", "error", "message"), [
    ({"controller": "fancy"}, InputError, "--controller: unknown choice 'fancy'"),
    ({"integrator": "leapfrog"}, InputError, "--integrator: unknown choice 'leapfrog'"),
    ({"dt": 0}, InputError, "--dt: 0 s is outside 1e-07 … 1 s"),
    ({"dt": "2 s"}, InputError, "--dt: 2 s is outside 1e-07 … 1 s"),
    ({"duration": None}, OptionError, "--duration is required"),
    ({"q0": None}, OptionError, "--q0 is required"),
    ({"duration": 4000}, InputError, "--duration: 4000 s is outside (0, 3600] s"),
    ({"duration": -1}, InputError, "--duration: -1 s is outside (0, 3600] s"),
    ({"duration": 3000, "dt": 1e-5}, InputError,
     "--duration 3000 s at --dt 1e-05 s is 300000000 steps; at most 1000000"),
    ({"target": "1 1"}, OptionError, "--target does not go with --controller none"),
    ({"controller": "gravity", "kp": 3}, OptionError,
     "--kp does not go with --controller gravity"),
    ({"controller": "pd-gravity"}, OptionError,
     "--controller pd-gravity needs --target or --reference (one)"),
    ({"controller": "pd-gravity", "target": "1 1"}, OptionError,
     "--controller pd-gravity needs --kp"),
    ({"reference": {"t": [0, 1], "x": [1, 2]}}, InputError,
     "reference: expected a map of arrays t, q [, qd, qdd], got keys t, x"),
    ({"contacts": ["tip"]}, OptionError, "--contact needs a floating base"),
])
def test_refusals_name_their_option(arm, given, error, message):
    """Each bad choice, missing or extra option is refused before any step, naming it."""
    arguments = {"q0": "0 0", "duration": 0.1, **given}
    with pytest.raises(error, match=re.escape(message)):
        arm.simulate(**arguments)


def test_run_simulation_directly_with_the_fixed_body(arm):
    """run_simulation, as Robot.simulate calls it, with FIXED (no base, no contacts): the
    gravity controller's run from q0, with the robot's name."""
    assert Body() == FIXED and FIXED.contacts is None and FIXED.friction_coefficient == 0.5
    result = run_simulation(arm, [0.1, 0.2], None, duration=0.01, dt=1e-3,
                            controller="gravity", target=None, kp=None, kd=None,
                            reference=None, integrator="euler", saturate=False, wrench=None,
                            output=None, inputs=(), on_progress=None)
    assert result.robot == "two_link_arm" and result.run.t.shape == (11,)
    np.testing.assert_allclose(result.run.q[-1], [0.1, 0.2], atol=1e-12)
    assert "base" not in result.inputs


def test_a_start_state_that_moves_a_held_contact_says_so():
    """The quadruped on its four feet with the trunk starting at 0.2 m/s along x: every
    foot moves with it (J q̇0 = (0.2, 0, 0) m/s), so the run, which keeps each contact's
    velocity, slides them 0.2 m/s × 0.05 s = 10 mm instead of holding them where they
    were; a warning per foot says so. Started at rest, no such warning."""
    robot = robodyn.load("quadruped", base="floating")
    feet = ["FL_foot", "FR_foot", "HL_foot", "HR_foot"]
    start = {"q0": [0.6, -1.2] * 4, "base_pose": "0 0 0.35 0 0 0", "contacts": feet,
             "controller": "gravity", "duration": 0.05}
    moving = robot.simulate(base_twist="0.2 0 0 0 0 0", **start)
    warned = [w for w in moving.warnings if "moves at 0.2 m/s at the start" in w]
    assert [w.split("'")[1] for w in warned] == feet
    for contact in moving.info["contact_forces"]["contacts"]:
        assert contact["drift"] == pytest.approx(0.01, rel=1e-6)
    still = robot.simulate(**start)
    assert not any("at the start" in w for w in still.warnings)


@pytest.mark.parametrize("reference", [
    {"t": ["a", "b"], "q": [[0.0, 0.0], [1.0, 1.0]]},
    {"t": [0.0, 1.0], "q": [[0.0, 0.0], [1.0]]},
    {"t": [0.0, 1.0], "q": [[0.0, 0.0], [1.0, 1.0]], "qd": [["x", 0.0], [0.0, 0.0]]},
])
def test_a_reference_map_of_what_are_not_numbers_is_refused(arm, reference):
    """A reference map whose t, q or qd holds words or ragged rows is an InputError
    naming the key, not NumPy's bare ValueError."""
    from robodyn.errors import InputError

    with pytest.raises(InputError, match=r"^reference: (t|q|qd) holds values that are not numbers"):
        arm.simulate(reference=reference, controller="computed-torque", kp=100)


def test_a_free_body_without_joints_falls_freely(tmp_path):
    """A floating robot with no joint (pybullet_data's objects) needs no q0: unforced, it
    falls as z(t) = −g t²/2 without turning ("--q0 is required" refused it)."""
    cube = tmp_path / "cube.urdf"
    cube.write_text("<robot name='cube'><link name='body'><inertial><mass value='2'/><inertia "
                    "ixx='0.01' ixy='0' ixz='0' iyy='0.02' iyz='0' izz='0.03'/></inertial>"
                    "</link></robot>")
    robot = robodyn.load(str(cube), base="floating")
    run = robot.simulate(duration=0.2, base_pose="0 0 1 0 0 0").run
    assert run.q.shape == (201, 0)
    np.testing.assert_allclose(run.base[:, 2], 1 - G * run.t**2 / 2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(run.base[:, 3:], [[0, 0, 0, 1]] * 201, rtol=0, atol=1e-15)
