"""calc/posture.py through the API: SRDF stances and joint-state files for Python users."""

from __future__ import annotations

import json

import numpy as np
import pytest

import robodyn
from robodyn.calc.options import LoadOptions, SourceOptions
from robodyn.errors import InputError, OptionError

G, MB, LB = 9.81, 1.0, 0.5  # the pendulum sample: bob mass [kg], arm [m]
SRDF = """<robot name="two_link_arm">
  <group name="arm"><joint name="shoulder"/><joint name="elbow"/></group>
  <group_state name="bent" group="arm">
    <joint name="shoulder" value="0.3"/><joint name="elbow" value="-0.7"/>
  </group_state>
  <group_state name="other" group="arm">
    <joint name="shoulder" value="1.1"/><joint name="elbow" value="0.2"/>
    <joint name="not_a_joint_of_it" value="1"/>
  </group_state>
</robot>
"""


@pytest.fixture
def srdf(tmp_path):  # type: ignore[no-untyped-def]
    """The two-link arm's SRDF with two stances (the second names a foreign joint)."""
    path = tmp_path / "arm.srdf"
    path.write_text(SRDF)
    return str(path)


def test_gravity_at_an_srdf_stance_is_gravity_at_its_joint_values(srdf):
    """gravity(srdf=, stance=) computes at the stance's q, the same τ as those q given."""
    robot = robodyn.load("two_link_arm")
    at_stance = robot.gravity(srdf=srdf, stance="bent")
    given = robot.gravity(q={"shoulder": 0.3, "elbow": -0.7})
    assert at_stance.inputs["q"] == pytest.approx([0.3, -0.7])
    assert at_stance["tau"] == pytest.approx(given["tau"], rel=1e-15)


@pytest.mark.parametrize(("q", "start"), [
    (None, [0.3, -0.7]),              # the first <group_state>
    ("elbow=0.5", [0.3, 0.5]),        # named values replace the stance's one by one
    ({"elbow": 0.5}, [0.3, 0.5]),     # so do the keys of a map
    ("0.1 0.2", [0.1, 0.2]),          # positional values replace it all
])
def test_q_overrides_the_stance(q, start, srdf):
    """q over a stance: by name joint by joint, positional all at once."""
    result = robodyn.load("two_link_arm").inverse(q, srdf=srdf)
    assert result.inputs["q"] == pytest.approx(start)


def test_stance_joints_the_robot_lacks_are_warned_of(srdf):
    """A stance's joint that is not the robot's is ignored, and the result says so."""
    result = robodyn.load("two_link_arm").gravity(srdf=srdf, stance="other")
    assert result.inputs["q"] == pytest.approx([1.1, 0.2])
    assert any("not_a_joint_of_it" in w and "ignored" in w for w in result.warnings)


def test_simulate_starts_at_the_stance(srdf):
    """simulate(srdf=) starts at the stance: the run's first row is its q."""
    summary = robodyn.load("two_link_arm").simulate(srdf=srdf, stance="other",
                                                    controller="gravity", duration=0.01)
    assert summary.run.q[0] == pytest.approx([1.1, 0.2])


def test_a_state_file_gives_q_and_the_measured_effort(tmp_path):
    """gravity(state=FILE): q from the state, τ = m g l sin q, its effort as τ_meas."""
    state = tmp_path / "state.json"
    state.write_text(json.dumps({"position": {"pivot": "30 deg"}, "effort": {"pivot": 2.5}}))
    result = robodyn.load("pendulum").gravity(state=str(state))
    expected = MB * G * LB * np.sin(np.pi / 6)
    assert result["tau"] == pytest.approx([expected], rel=1e-12)
    assert result["tau_measured"] == pytest.approx([2.5])
    assert result["residual"] == pytest.approx([2.5 - expected], rel=1e-12)
    assert any(note.startswith(f"state from {state}") for note in result.notes)


def test_a_state_effort_that_is_nan_is_not_measured(tmp_path):
    """A joint state whose effort of one joint is NaN (a joint with no torque sensor) is
    compared on the others, with a note, as a run's NaN effort column is; forward, which
    applies the efforts, still refuses it."""
    state = tmp_path / "state.yaml"
    state.write_text("name: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]\n"
                     "position: [0.0, 0.3, 0.5, 0.0, 0.0, 0.0]\n"
                     "effort: [0.0, -22.0, .nan, 0.0, 0.0, 0.0]\n---\n")
    robot = robodyn.load("ir6")
    result = robot.inverse(state=str(state))
    elbow = result.joints.index("elbow")
    assert np.isnan(result["tau_measured"][elbow]) and np.isnan(result["residual"][elbow])
    assert result["tau_measured"][1] == -22.0
    assert result["residual"][1] == pytest.approx(-22.0 - result["tau"][1], abs=1e-12)
    assert any("no effort (NaN) for elbow" in note for note in result.notes)
    with pytest.raises(InputError, match="elbow"):
        robot.forward(state=str(state))


def test_given_values_win_over_the_states(tmp_path):
    """inverse(state=, qd=): the state's q, the given q̇ (not the state's velocity)."""
    state = tmp_path / "state.json"
    state.write_text(json.dumps({"position": {"pivot": 0.0}, "velocity": {"pivot": 3.0}}))
    robot = robodyn.load("pendulum", friction=False)
    from_state = robot.inverse(state=str(state))
    given = robot.inverse(state=str(state), qd="0")
    assert from_state.inputs["qd"] == [3.0] and given.inputs["qd"] == [0.0]
    assert any("no acceleration" in note for note in given.notes)


@pytest.mark.parametrize(("call", "message"), [
    (lambda r, s: r.gravity("0", state=s), "--q and --state both give q"),
    (lambda r, s: r.gravity(stance="bent"), "--stance needs --srdf FILE"),
    (lambda r, s: r.gravity(), "--q is required"),
    (lambda r, s: r.forward(state=s), "the joint state has no effort: give --tau"),
])
def test_missing_or_clashing_values_are_option_errors(call, message, tmp_path):
    """q twice, a stance without its SRDF, no q, no τ: OptionError (the CLI's exit 2)."""
    state = tmp_path / "state.json"
    state.write_text(json.dumps({"pivot": 0.1}))
    with pytest.raises(OptionError, match=message):
        call(robodyn.load("pendulum"), str(state))


def test_load_takes_the_options_record():
    """load(options=LoadOptions(...)) is load with those arguments (gravity, payload)."""
    record = robodyn.load("ir6", options=LoadOptions(gravity="0 0 -1.62", payload="1 kg"),
                          sources=SourceOptions())
    given = robodyn.load("ir6", gravity="0 0 -1.62", payload="1 kg")
    q = "0, -45 deg, 90 deg, 0, 30 deg, 0"
    assert record.loads == given.loads
    assert record.gravity(q)["payload_delta"] == pytest.approx(
        given.gravity(q)["payload_delta"], rel=1e-15)
    assert np.abs(record.gravity(q)["payload_delta"]).max() > 0.1
    with pytest.raises(TypeError):
        robodyn.load("pendulum", payload="1 kg", options=LoadOptions())


def test_a_stance_that_names_none_of_the_robots_joints_is_an_error(tmp_path):
    """An SRDF stance of another robot (none of its joints are this robot's) is an input
    error naming the stance, not a quiet answer at q = 0."""
    import pytest

    import robodyn
    from robodyn.errors import InputError

    srdf = tmp_path / "other.srdf"
    srdf.write_text('<robot name="other"><group_state name="home" group="arm">'
                    '<joint name="not_a_joint" value="0.3"/></group_state></robot>')
    with pytest.raises(InputError, match="names none of the robot's joints"):
        robodyn.load("ir6").gravity(srdf=str(srdf), stance="home")


def test_velocities_accelerations_and_torques_given_over_a_stance_are_kept(srdf):
    """At the 'bent' stance with q̇ = (1, −2), q̈ = (0.5, 3) given: inverse computes with
    them, the same τ as at the stance's q given by name (they were dropped, so inverse
    silently computed at rest and forward refused --tau as missing); forward's q̈ at the
    τ so found gives back the q̈."""
    from robodyn.calc.posture import joint_state

    robot = robodyn.load("two_link_arm")
    q = {"shoulder": 0.3, "elbow": -0.7}
    given = joint_state(robot, None, ("qd", "qdd"), qd="1 -2", qdd="0.5 3", tau="4 5",
                        srdf=srdf, stance="bent")
    assert (given.qd, given.qdd, given.tau) == ("1 -2", "0.5 3", "4 5")
    posed = robot.posture(None, ("qd", "qdd"), srdf=srdf, qd="1 -2", qdd="0.5 3")
    assert (posed.qd, posed.qdd) == ("1 -2", "0.5 3")
    from click.testing import CliRunner

    from robodyn.cli import cli

    out = CliRunner().invoke(cli, ["inverse", "two_link_arm", "--srdf", srdf, "--qd", "1 -2",
                                   "--qdd", "0.5 3", "--no-friction", "--format", "json"])
    assert out.exit_code == 0, out.stderr
    expected = robodyn.load("two_link_arm", friction=False).inverse(q, "1 -2", "0.5 3")["tau"]
    assert json.loads(out.stdout)["tau"] == pytest.approx(list(expected), rel=1e-14)
    tau = " ".join(repr(float(v)) for v in expected)
    back = CliRunner().invoke(cli, ["forward", "two_link_arm", "--srdf", srdf, "--qd", "1 -2",
                                    "--tau", tau, "--no-friction", "--format", "json"])
    assert back.exit_code == 0, back.stderr
    assert json.loads(back.stdout)["qdd"] == pytest.approx([0.5, 3.0], rel=1e-10)


@pytest.mark.parametrize("state", [{"elbow": 1.0}, 3, [0.0] * 6])
def test_a_state_that_is_no_joint_state_is_refused(state):
    """state= of a dict, a number or a list (positions belong in q=) is an InputError
    saying what a state is, not an AttributeError ('dict' has no attribute 'stamp');
    read_state of one likewise (not "expected a JointState … got str")."""
    from robodyn.errors import InputError

    robot = robodyn.load("ir6")
    with pytest.raises(InputError, match=r"^--state: expected a joint state file") as caught:
        robot.gravity(state=state)
    assert "q=" in str(caught.value.hint)
    with pytest.raises(InputError, match=r"^read_state: expected a joint state file"):
        robot.read_state(state)


def test_the_result_says_which_stance_gave_q(srdf):
    """A result computed at an SRDF stance says so in its notes (every format shows
    them): the stance, the file, '(its first)' when none was named, and '--q over it'
    when named values replace some of its joints; a q given alone adds no such note."""
    robot = robodyn.load("two_link_arm")
    first = robot.gravity(srdf=srdf)
    assert f"joint positions from stance 'bent' of {srdf} (its first)" in first.notes
    named = robot.gravity(srdf=srdf, stance="bent", q="elbow=0.1")
    assert f"joint positions from stance 'bent' of {srdf}, --q over it" in named.notes
    assert named.inputs["q"] == pytest.approx([0.3, 0.1])
    assert not any("stance" in n for n in robot.gravity(q="0.3 0.1").notes)
