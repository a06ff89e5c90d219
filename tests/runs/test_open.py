"""Opening a run of any kind for the two-link arm and the pendulum: the option parsers
(units, smoothing, held and locked joints), joints held still where the run lacks them,
streams of joint states with units, and the errors that name the option or file."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from robodyn.description.load import load_description
from robodyn.errors import InputError, NameNotFound
from robodyn.model import build_model
from robodyn.runs.open import (
    RunOptions,
    hold_values,
    lock_values,
    open_run,
    parse_smooth,
    parse_units,
    rest_value,
)


@pytest.fixture(scope="module")
def arm():  # type: ignore[no-untyped-def]
    """The two-link arm's model (shoulder, elbow: revolute, ±3.14159 rad)."""
    return build_model(load_description("two_link_arm"))


def _csv(path, header: str, rows) -> str:  # type: ignore[no-untyped-def]
    path.write_text(header + "\n" + "\n".join(",".join(f"{v:.17g}" for v in row)
                                              for row in rows))
    return str(path)


def _all(run):  # type: ignore[no-untyped-def]
    chunks = list(run.chunks)
    return tuple(np.concatenate([getattr(c, name) for c in chunks])
                 for name in ("t", "q", "qd", "qdd"))


@pytest.mark.parametrize(("lower", "upper", "value"), [
    (None, None, 0.0), (-1.0, 1.0, 0.0), (0.2, 1.0, 0.2), (-1.0, -0.5, -0.5), (None, -2.0, -2.0),
])
def test_rest_value_is_zero_moved_into_the_limits(lower, upper, value):
    """0, or the limit nearest to it when 0 lies outside [lower, upper]."""
    assert rest_value(lower, upper) == value


def test_parse_units_one_per_kind():
    """Comma- or space-separated units keyed by kind; two of a kind, or something not a
    unit of angle, length, time, torque or force, are errors naming it."""
    assert parse_units("deg, ms") == {"angle": "deg", "time": "ms"}
    assert parse_units("mm N") == {"length": "mm", "force": "N"}
    assert parse_units("N*m") == {"torque": "N*m"}
    assert parse_units(None) == {} and parse_units("  ") == {}
    with pytest.raises(InputError, match="two angle units: deg and rad"):
        parse_units("deg, rad")
    with pytest.raises(InputError, match="'kg' is not a unit of angle, length"):
        parse_units("kg")


def test_parse_smooth_auto_off_or_a_window():
    """None is auto, the words whatever their case, a window in s from a number or with
    a unit; a window not longer than 0 is refused."""
    assert parse_smooth(None) == "auto" and parse_smooth(" OFF ") == "off"
    assert parse_smooth("50 ms") == pytest.approx(0.05) and parse_smooth(0.02) == 0.02
    with pytest.raises(InputError, match="longer than 0 s, got 0"):
        parse_smooth("0 s")
    with pytest.raises(InputError):
        parse_smooth(-1)


def test_hold_and_lock_values(arm):
    """--q gives the named joints, or every joint when positional, in rad (units allowed);
    --lock values are converted too, None or "" left for later, unknown joints refused."""
    assert hold_values(arm, "elbow=0.5") == {"elbow": 0.5}
    assert hold_values(arm, "0.1 -0.2") == {"shoulder": 0.1, "elbow": -0.2}
    held = hold_values(arm, "elbow=90 deg")
    assert held == {"elbow": pytest.approx(math.pi / 2)}
    assert hold_values(arm, {"shoulder": 0.25}) == {"shoulder": 0.25}
    assert hold_values(arm, None) == {}
    locked = lock_values(arm, {"elbow": "30 deg", "shoulder": ""})
    assert locked == {"elbow": pytest.approx(math.pi / 6), "shoulder": None}
    with pytest.raises(NameNotFound, match="wrist"):
        lock_values(arm, {"wrist": 0})


def test_holding_or_locking_a_mimic_joint_says_it_follows_its_driver():
    """--q beside a run and --lock naming a mimic joint: it follows its driver (named, with
    the coupling), not "no joint named"; a name that is nowhere stays NameNotFound."""
    from support import DATA

    chain = build_model(load_description(str(DATA / "mimic_chain.urdf")))
    with pytest.raises(InputError, match=r"--q: joint 'slide' is a mimic joint: it follows "
                                         r"'j1' \(q = 0.005·q_j1 \+ 0.003\)") as held:
        hold_values(chain, "slide=0.1")
    assert not isinstance(held.value, NameNotFound)
    with pytest.raises(InputError, match="--lock: joint 'twist' is a mimic joint: it follows "
                                         "'spin'") as locked:
        lock_values(chain, {"twist": None})
    assert not isinstance(locked.value, NameNotFound)
    with pytest.raises(NameNotFound, match="wrist"):
        lock_values(chain, {"wrist": 0})


def test_a_table_lacking_a_joint_holds_it_still(arm, tmp_path):
    """A run of the shoulder only: the elbow is held at its --q value (q̇ = q̈ = 0), its
    derivatives not listed, a note saying so; the shoulder's own q passes through."""
    t = np.linspace(0, 1, 51)
    path = _csv(tmp_path / "run.csv", "t,q_shoulder", np.column_stack([t, 0.2 * t]))
    run = open_run(path, arm, RunOptions(hold={"elbow": 0.3}))
    assert (run.kind, run.rows, run.held) == ("table", 51, {"elbow": 0.3})
    assert run.derived == ("qd_shoulder", "qdd_shoulder")
    assert any(n.startswith("joint not in the run, held still (q̇ = q̈ = 0): elbow = 0.3 rad")
               for n in run.notes)
    times, q, qd, qdd = _all(run)
    np.testing.assert_allclose(q[:, 0], 0.2 * times, atol=1e-15)
    assert (q[:, 1] == 0.3).all() and (qd[:, 1] == 0).all() and (qdd[:, 1] == 0).all()
    np.testing.assert_allclose(qd[:, 0], 0.2, rtol=1e-9)


def test_a_locked_joint_is_held_whatever_the_run_says(arm, tmp_path):
    """--lock elbow=0.7 replaces the run's elbow column; without a value, its --q value."""
    t = np.linspace(0, 1, 21)
    path = _csv(tmp_path / "run.csv", "t,q_shoulder,q_elbow", np.column_stack([t, t, -t]))
    run = open_run(path, arm, RunOptions(lock={"elbow": 0.7}))
    assert run.held == {"elbow": 0.7}
    assert any(n.startswith("joint locked, held still") for n in run.notes)
    assert (_all(run)[1][:, 1] == 0.7).all()
    run = open_run(path, arm, RunOptions(lock={"elbow": None}, hold={"elbow": -0.1}))
    assert run.held == {"elbow": -0.1}


def test_a_stream_of_joint_states_with_units(arm, tmp_path):
    """JSON maps with t [s] and positions in degrees: the stream's q in rad, t as given,
    derivatives derived for both joints."""
    t = np.linspace(0, 0.5, 26)
    states = [{"t": float(s), "position": {"shoulder": f"{10 * s} deg", "elbow": 0.1}}
              for s in t]
    path = tmp_path / "states.json"
    path.write_text(json.dumps(states))
    run = open_run(str(path), arm, RunOptions(smooth="off"))
    assert run.kind == "stream" and run.rows == 26 and run.measured == ()
    assert run.derived == ("qd_shoulder", "qd_elbow", "qdd_shoulder", "qdd_elbow")
    times, q, qd, _ = _all(run)
    np.testing.assert_allclose(times, t, atol=1e-9)
    np.testing.assert_allclose(q[:, 0], np.radians(10 * t), rtol=1e-12)
    np.testing.assert_allclose(qd[:, 0], np.radians(10), rtol=1e-9)


def test_errors_name_the_option_or_the_file(arm, tmp_path):
    """An unknown --q joint, time source, --topic on a table, a time unit for joint
    states and too short a stream are input errors saying which."""
    path = _csv(tmp_path / "run.csv", "t,q_shoulder", [[0, 0], [0.1, 0.1], [0.2, 0.2]])
    with pytest.raises(NameNotFound, match="knee"):
        open_run(path, arm, RunOptions(hold={"knee": 0.0}))
    with pytest.raises(InputError, match="unknown time source 'wall'"):
        open_run(path, arm, RunOptions(time="wall"))
    with pytest.raises(InputError, match="--topic is for bags, not tables"):
        open_run(path, arm, RunOptions(topic="/joint_states"))
    stream = tmp_path / "s.json"
    stream.write_text(json.dumps([{"t": 0.0, "shoulder": 0.0, "elbow": 0.0},
                                  {"t": 0.1, "shoulder": 0.1, "elbow": 0.0}]))
    with pytest.raises(InputError, match="the times of joint states are stamps"):
        open_run(str(stream), arm, RunOptions(units={"time": "ms"}))
    with pytest.raises(InputError, match="2 samples are too few to derive q̈"):
        open_run(str(stream), arm, RunOptions(smooth="off"))


def test_a_joint_state_streams_wrapped_continuous_angle_is_unwrapped(tmp_path):
    """ros2 topic echo of ir6 whose continuous wrist_3 turns at 1.5 rad/s, its position
    wrapped into (−π, π] as a driver publishes it, no velocity: the q̇ and q̈ derived are
    the turn's, not its 2π jumps'."""
    model = build_model(load_description("ir6"))
    names = model.names
    t = np.arange(0, 4, 0.01)
    wrapped = np.angle(np.exp(1j * (1.5 * t - 1.0)))
    assert np.sum(np.abs(np.diff(wrapped)) > 6) >= 1
    messages = []
    for k, when in enumerate(t):
        position = [0.1 * float(when)] * 5 + [float(wrapped[k])]
        stamp = round(when * 1e9)
        messages.append("header:\n  stamp:\n    sec: " + str(1700000000 + stamp // 10**9)
                        + "\n    nanosec: " + str(stamp % 10**9) + "\n  frame_id: ''\nname:\n"
                        + "".join(f"- {n}\n" for n in names) + "position:\n"
                        + "".join(f"- {p!r}\n" for p in position)
                        + "velocity: []\neffort: []\n")
    path = tmp_path / "turn.yaml"
    path.write_text("---\n".join(messages))
    _, _, qd, qdd = _all(open_run(str(path), model, RunOptions(smooth="off")))
    np.testing.assert_allclose(qd[:, 5], 1.5, rtol=1e-6)
    np.testing.assert_allclose(qdd[:, 5], 0.0, atol=1e-4)
    np.testing.assert_allclose(qd[:, 0], 0.1, rtol=1e-6)


def _wrapped(angle):  # type: ignore[no-untyped-def]
    """An angle as a driver publishing continuous joints in [−π, π) writes it."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def test_a_continuous_joints_wrapped_angle_counts_turns_in_a_bag(tmp_path):
    """ir6's wrist_3 (continuous) turning at 4 rad/s, published wrapped into [−π, π):
    its q̇ is 4 and its q̈ 0 through both wraps (not a 2π jump read as 600 rad/s), its
    pose unchanged (q ≡ the recorded angle mod 2π), and a note names the joint."""
    from bag_support import write_joint_state_bag

    robot = build_model(load_description("ir6"))
    t = np.arange(300) * 0.01
    q = np.tile([0.1, -1.0, 1.2, 0.3, -0.4, 0.0], (len(t), 1))
    q[:, 5] = 4.0 * t - 1.0
    recorded = q.copy()
    recorded[:, 5] = _wrapped(q[:, 5])
    bag = write_joint_state_bag(tmp_path / "run.mcap", "mcap-file", t, robot.names, recorded)
    run = open_run(str(bag), robot, RunOptions(smooth="off"))
    _, got, qd, qdd = _all(run)
    np.testing.assert_allclose(qd[:, 5], 4.0, rtol=1e-6)
    np.testing.assert_allclose(qdd[:, 5], 0.0, atol=1e-4)
    np.testing.assert_allclose(np.cos(got[:, 5]), np.cos(q[:, 5]), atol=1e-12)
    np.testing.assert_allclose(np.sin(got[:, 5]), np.sin(q[:, 5]), atol=1e-12)
    np.testing.assert_array_equal(got[:, :5], recorded[:, :5])
    assert any(n.startswith("joint 'wrist_3' (continuous): its angle wraps by a turn in 2 "
                            "steps") for n in run.notes), run.notes


def test_a_bags_mimic_joints_are_checked_against_their_leaders(tmp_path):
    """mimic_chain's j2 = 0.5·j1 + 0.2 and twist = −spin recorded in a bag: values on
    the coupling pass (and change nothing), a position or velocity off it is refused
    naming the sample, the joint and both values, as a table's mimic column is; a bag
    of mimic joints only is refused."""
    from pathlib import Path

    from bag_support import write_joint_state_bag

    robot = build_model(load_description(
        str(Path(__file__).parents[1] / "data" / "mimic_chain.urdf")))
    assert robot.names == ["j1", "spin"]
    t = np.arange(40) * 0.01
    j1, spin = 0.3 * np.sin(t), 0.2 * t
    names = ["j1", "j2", "spin", "twist"]
    position = np.column_stack([j1, 0.5 * j1 + 0.2, spin, -spin])
    velocity = np.column_stack([0.3 * np.cos(t), 0.15 * np.cos(t), 0.2 + 0 * t, -0.2 + 0 * t])
    bag = write_joint_state_bag(tmp_path / "good.mcap", "mcap-file", t, names, position,
                                velocity)
    _, q, qd, _ = _all(open_run(str(bag), robot, RunOptions(smooth="off")))
    np.testing.assert_array_equal(q, position[:, [0, 2]])
    np.testing.assert_array_equal(qd, velocity[:, [0, 2]])
    off = position.copy()
    off[12, 1] += 0.05
    bag = write_joint_state_bag(tmp_path / "off.mcap", "mcap-file", t, names, off, velocity)
    with pytest.raises(InputError, match=r"off\.mcap: sample 13 \(t = 0\.12 s\), mimic joint "
                       r"'j2': position 0\.26\d+, but its coupling gives 0\.21\d+ \(0\.5 × "
                       r"the position of 'j1' \+ 0\.2\)"):
        open_run(str(bag), robot)
    fast = velocity.copy()
    fast[5, 3] = 0.2
    bag = write_joint_state_bag(tmp_path / "fast.mcap", "mcap-file", t, names, position, fast)
    with pytest.raises(InputError, match=r"sample 6 \(t = 0\.05 s\), mimic joint 'twist': "
                       r"velocity 0\.2, but its coupling gives -0\.2"):
        open_run(str(bag), robot)
    bag = write_joint_state_bag(tmp_path / "mimics.mcap", "mcap-file", t, ["j2", "twist"],
                                np.ascontiguousarray(position[:, [1, 3]]))
    with pytest.raises(InputError, match="no joints j1, spin in the joint states, only mimic"):
        open_run(str(bag), robot)


def test_lock_by_joint_names_alone(arm):
    """lock=["elbow"] or lock="elbow" (names alone, as --lock elbow) holds each at its
    --q value later (None), as {"elbow": None} does; a lock that is neither names nor a
    map is an InputError, not a bare ValueError from dict()."""
    assert lock_values(arm, ["elbow", "shoulder"]) == {"elbow": None, "shoulder": None}
    assert lock_values(arm, "elbow") == {"elbow": None}
    assert lock_values(arm, ("elbow",)) == lock_values(arm, {"elbow": None})
    with pytest.raises(NameNotFound, match="--lock: no joint named 'elbw'"):
        lock_values(arm, ["elbw"])
    with pytest.raises(InputError, match=r"^--lock: expected joint names or a"):
        lock_values(arm, 3)


def test_run_units_as_a_map_are_checked_by_kind():
    """{"angle": "deg", "time": "ms"} is what "deg, ms" gives; a key that is no kind
    ("angles": a typo that left the run's degrees read as radians) or a unit of another
    kind is refused, naming it and the kinds."""
    from robodyn.runs.open import run_units

    assert run_units({"angle": "deg", "time": "ms"}) == parse_units("deg, ms")
    assert run_units("deg") == {"angle": "deg"} and run_units(None) == {}
    with pytest.raises(InputError, match="no kind 'angles'") as caught:
        run_units({"angles": "deg"})
    assert "angle, length, time, torque, force" in str(caught.value.hint)
    for given in ({"angle": "kg"}, {"angle": "ms"}, {"time": 5}):
        with pytest.raises(InputError, match=r"^--trajectory-units: .*'.*' is not a unit of"):
            run_units(given)  # type: ignore[arg-type]


def test_a_run_read_with_a_mistyped_unit_map_is_refused(arm, tmp_path):
    """inverse_trajectory(units={"angles": "deg"}) is refused before the run is read,
    where it used to read the degrees as radians without a word."""
    import robodyn

    path = _csv(tmp_path / "run.csv", "t,q_shoulder,q_elbow",
                [(i * 0.01, 10.0 * i, 0.0) for i in range(50)])
    robot = robodyn.load("two_link_arm")
    with pytest.raises(InputError, match="no kind 'angles'"):
        robot.inverse_trajectory(path, units={"angles": "deg"})
    by_map = robot.inverse_trajectory(path, units={"angle": "deg"})
    assert by_map["peak_qd"].tolist() == robot.inverse_trajectory(path, units="deg")[
        "peak_qd"].tolist()


@pytest.mark.parametrize("smooth", [[0.05], True, math.inf, {"window": 0.05}])
def test_a_smoothing_window_of_the_wrong_type_is_refused(smooth):
    """smooth=[0.05], True, inf or a dict is an InputError naming --smooth, not an
    AttributeError ('list' object has no attribute 'strip'), a 1 s window from True or
    an infinite one."""
    with pytest.raises(InputError, match=r"^--smooth: "):
        parse_smooth(smooth)  # type: ignore[arg-type]
