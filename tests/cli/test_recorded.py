"""Recorded runs and joint states at the command line: bags, streams, --state, options."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from bag_support import T0, Message, Other, write_joint_state_bag, write_messages

G, MB, LB, IB = 9.81, 1.0, 0.5, 0.001  # the pendulum: point mass at 0.5 m, plus a rod
DAMPING, FRICTION = 0.05, 0.1  # its <dynamics>


def run(*args: str, code: int = 0, stdin: str | None = None):
    """Run robodyn with arguments (and stdin); assert the exit code."""
    result = CliRunner().invoke(cli, list(args), input=stdin, catch_exceptions=False)
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def swing(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """q = 0.8 sin(2t), its derivatives, and the pendulum's closed-form torque."""
    q, qd, qdd = 0.8 * np.sin(2 * t), 1.6 * np.cos(2 * t), -3.2 * np.sin(2 * t)
    tau = (IB + MB * LB**2) * qdd + MB * G * LB * np.sin(q)
    return q, qd, qdd, tau + DAMPING * qd + FRICTION * np.sign(qd)


@pytest.fixture
def bag(tmp_path: Path) -> str:
    """A pendulum swinging for 4 s at 250 Hz, efforts from the closed form."""
    t = np.arange(1001) / 250
    q, qd, _, tau = swing(t)
    return str(write_joint_state_bag(tmp_path / "swing.mcap", "mcap-file", t, ["pivot"],
                                     q[:, None], qd[:, None], tau[:, None]))


def test_bag_summary_in_json_has_the_comparison_in_joint_order(bag: str) -> None:
    """JSON: residual_rms, residual_peak, explained as per-joint lists; friction_fit as
    one {viscous, viscous_se, coulomb, coulomb_se, …} per joint; the derivation named
    (the closed form's positions are noise-free: numpy.gradient, and why)."""
    data = json.loads(run("inverse", "pendulum", "--trajectory", bag, "--format",
                          "json").stdout)
    assert data["joints"] == ["pivot"]
    assert data["residual_rms"][0] < 1e-3 and data["residual_peak"][0] < 1e-2
    assert data["explained"][0] == pytest.approx(1.0, abs=1e-6)
    (fit,) = data["friction_fit"]
    assert fit["viscous"] == pytest.approx(DAMPING, abs=1e-3)
    assert fit["coulomb"] == pytest.approx(FRICTION, abs=1e-3)
    assert {"viscous_se", "coulomb_se", "samples", "rms"} <= set(fit)
    assert data["units"]["friction_fit"]["viscous"] == ["N*m*s/rad"]
    choice = data["derivatives"].pop("choice")
    assert data["derivatives"] == {"method": "numpy.gradient", "order": 2}
    assert choice.startswith("the data are noise-free (noise of q̇ ")
    assert data["derived"] == ["qdd_pivot"] and data["source"] == "bag"


def test_bag_summary_table_shows_both_tables(bag: str, tmp_path: Path) -> None:
    """The table format prints the comparison and the friction fit; -o gets τ_meas too."""
    out = tmp_path / "tau.parquet"
    text = run("inverse", "pendulum", "--trajectory", bag, "-o", str(out)).stdout
    assert "measured τ against the model" in text and "friction fitted to τ_meas" in text
    assert "damping b [N·m·s/rad]" in text
    import pyarrow.parquet as pq

    table = pq.read_table(out)
    assert table.column_names == ["t", "tau_pivot", "tau_measured_pivot"]
    np.testing.assert_allclose(table.column("tau_measured_pivot").to_numpy(),
                               swing(np.arange(1001) / 250)[3], rtol=1e-15)


def test_smooth_off_and_a_window_are_said(bag: str) -> None:
    """--smooth off uses numpy.gradient (and says plain differences amplify noise);
    --smooth "20 ms" at 250 Hz 5 samples, raised to the least for order 4: 7."""
    off = json.loads(run("inverse", "pendulum", "--trajectory", bag, "--smooth", "off",
                         "--format", "json").stdout)
    assert off["derivatives"] == {"method": "numpy.gradient", "order": 2}
    assert any("plain differences amplify the noise" in note for note in off["notes"])
    window = json.loads(run("inverse", "pendulum", "--trajectory", bag, "--smooth", "20 ms",
                            "--format", "json").stdout)
    assert window["derivatives"]["samples"] == 7


def test_an_echo_stream_on_stdin_is_a_trajectory(tmp_path: Path) -> None:
    """`ros2 topic echo /joint_states | robodyn inverse ROBOT --trajectory -`."""
    t = np.arange(201) / 100
    q, qd, _, tau = (values.tolist() for values in swing(t))
    documents = []
    for k in range(len(t)):
        stamp = T0 + round(t[k] * 1e9)
        documents.append(
            f"header:\n  stamp:\n    sec: {stamp // 10**9}\n    nanosec: {stamp % 10**9}\n"
            f"  frame_id: ''\nname:\n- pivot\n- other\nposition:\n- {q[k]!r}\n- 0.0\n"
            f"velocity:\n- {qd[k]!r}\n- 0.0\neffort:\n- {tau[k]!r}\n- 0.0\n---\n")
    data = json.loads(run("inverse", "pendulum", "--trajectory", "-", "--format", "json",
                          stdin="".join(documents)).stdout)
    assert data["source"] == "stream" and data["samples"] == 201
    assert data["residual_rms"][0] < 2e-3


def _maps(times: list[str]) -> str:
    """A stream of {t, pivot} maps, one per time (as written)."""
    return "".join(f"t: {t}\npivot: {0.01 * k}\n---\n" for k, t in enumerate(times))


@pytest.mark.parametrize(("times", "message"), [
    ([*(f"{k / 100}" for k in range(1, 30)), "1e400"],
     "Error: standard input: document 30: t = inf s is not a time of a run"),
    ([*(f"{k / 100}" for k in range(1, 30)), "1e20"],
     "Error: standard input: document 30: t = 1e+20 s is not a time of a run"),
])
def test_absurd_times_of_a_stream_are_input_errors(times: list[str], message: str) -> None:
    """t: 1e400 or 1e20 s in a stream: exit 3 naming the document and t, not exit 4."""
    result = run("inverse", "pendulum", "--trajectory", "-", code=3, stdin=_maps(times))
    assert result.stderr.startswith(message) and "Traceback" not in result.stderr


def test_a_stream_of_maps_may_start_at_t_0() -> None:
    """t = 0 is a time the user wrote, not an unset header stamp: 100 samples at 10 ms."""
    data = json.loads(run("inverse", "pendulum", "--trajectory", "-", "--format", "json",
                          stdin=_maps([f"{k / 100}" for k in range(100)])).stdout)
    assert data["samples"] == 100 and data["duration"] == pytest.approx(0.99)


def test_a_header_stamp_of_1e20_s_is_an_input_error() -> None:
    """`sec: 100000000000000000000` in an echo stream: exit 3 naming document and field."""
    documents = "".join(
        f"header:\n  stamp:\n    sec: {10**20 if k == 3 else 1700000000}\n    nanosec: "
        f"{k * 10**7}\n  frame_id: ''\nname:\n- pivot\nposition:\n- {0.01 * k}\n"
        "velocity: []\neffort: []\n---\n" for k in range(40))
    result = run("inverse", "pendulum", "--trajectory", "-", code=3, stdin=documents)
    assert result.stderr.startswith("Error: standard input: document 4: header stamp sec = "
                                    "100000000000000000000 is outside 0 … 4294967295")


@pytest.mark.parametrize("column", ["q_pivot", "qd_pivot", "tau_pivot"])
def test_an_overflowing_value_is_one_error_and_no_numpy_warning(tmp_path: Path,
                                                                column: str) -> None:
    """One value of 1e160 in a run: exit 3 naming the file, row, time and joint; with
    warnings turned into errors nothing of numpy's is raised (it would be exit 4)."""
    import warnings

    t = np.arange(50) / 100
    values = {"q_pivot": 0.1 * t, "qd_pivot": np.full(50, 0.1), "tau_pivot": np.ones(50)}
    values[column] = values[column].copy()
    values[column][20] = 1e160
    path = tmp_path / "run.csv"
    path.write_text("t," + ",".join(values) + "\n" + "".join(
        f"{float(t[k])!r}," + ",".join(repr(float(v[k])) for v in values.values()) + "\n"
        for k in range(50)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = run("inverse", "pendulum", "--trajectory", str(path), code=3)
    assert result.stderr.startswith(f"Error: {path}: data row 21 (t = 0.2 s), joint 'pivot': ")
    assert f"{column} = 1e+160" in result.stderr
    assert "RuntimeWarning" not in result.stderr and len(result.stderr.splitlines()) == 1


@pytest.mark.parametrize(("args", "message"), [
    (["--topic", "/nope"], "no topic /nope (hint: JointState topics: /joint_states"),
    (["--trajectory-units", "ms"], "the times of joint states are stamps"),
    (["--smooth", "-5 ms"], "--smooth: the window must be longer than 0 s"),
    (["--smooth", "5 kg"], "'5 kg' is not a time"),
])
def test_bad_reading_options_are_one_line_errors(bag: str, args: list[str], message: str
                                                ) -> None:
    """A bad topic, unit or window: exit 3 with one line."""
    result = CliRunner().invoke(cli, ["inverse", "pendulum", "--trajectory", bag, *args])
    assert result.exit_code == 3 and message in result.stderr, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_several_joint_state_topics_need_topic(tmp_path: Path) -> None:
    """Two JointState topics: exit 3 listing them; --topic picks one."""
    messages = [Message(T0 + k * 10**7, T0 + k * 10**7, ["pivot"], [0.1 * k],
                        topic=topic) for k in range(10) for topic in ("/a", "/b")]
    path = str(write_messages(tmp_path / "two.bag", "ros1", [*messages, Other(T0)]))
    result = CliRunner().invoke(cli, ["inverse", "pendulum", "--trajectory", path])
    assert result.exit_code == 3
    assert "2 JointState topics: /a (sensor_msgs/msg/JointState, 10 messages), /b" in \
        result.stderr and "choose one with --topic" in result.stderr
    run("inverse", "pendulum", "--trajectory", path, "--topic", "/b")


def test_reading_options_need_a_trajectory() -> None:
    """--topic, --smooth … without --trajectory, and --state with --q: usage errors."""
    result = CliRunner().invoke(cli, ["inverse", "pendulum", "--q", "0", "--topic", "/js"])
    assert result.exit_code == 2 and "--topic goes with --trajectory" in result.stderr
    result = CliRunner().invoke(cli, ["gravity", "pendulum", "--q", "0", "--state", "-"],
                                input='{"pivot": 0}')
    assert result.exit_code == 2 and "--q and --state both give q" in result.stderr


ECHO_ONCE = ("header:\n  stamp:\n    sec: 1700000000\n    nanosec: 5\n  frame_id: ''\n"
             "name:\n- extra\n- pivot\nposition:\n- 9.0\n- 0.5235987755982988\n"
             "velocity:\n- 0.0\n- 1.0\neffort:\n- 0.0\n- 2.5\n---\n")


def test_state_on_stdin_for_gravity_shows_the_effort_beside_it() -> None:
    """`ros2 topic echo --once /joint_states | robodyn gravity ROBOT --state -`: q from
    the message (extra joints ignored), its effort beside g(q), the residual."""
    data = json.loads(run("gravity", "pendulum", "--state", "-", "--format", "json",
                          stdin=ECHO_ONCE).stdout)
    expected = MB * G * LB * np.sin(np.pi / 6)
    assert data["tau"][0] == pytest.approx(expected, rel=1e-12)
    assert data["tau_measured"] == [2.5]
    assert data["residual"][0] == pytest.approx(2.5 - expected, rel=1e-12)
    assert data["inputs"]["q"] == [0.5235987755982988]
    assert "state from standard input (stamp 1700000000.000000005 s)" in data["notes"]


def test_state_gives_inverse_its_velocity_and_forward_its_torque() -> None:
    """inverse takes q, q̇ from the state (q̈ 0, said); forward takes q, q̇ and τ = effort."""
    inverse = json.loads(run("inverse", "pendulum", "--state", "-", "--format", "json",
                             stdin=ECHO_ONCE).stdout)
    assert inverse["inputs"]["qd"] == [1.0] and inverse["inputs"]["qdd"] == [0.0]
    assert any("q̈ = 0 (give --qdd)" in note for note in inverse["notes"])
    stated = json.loads(run("forward", "pendulum", "--state", "-", "--format", "json",
                            stdin=ECHO_ONCE).stdout)
    typed = json.loads(run("forward", "pendulum", "--q", "0.5235987755982988", "--qd", "1",
                           "--tau", "2.5", "--format", "json").stdout)
    assert stated["qdd"] == typed["qdd"]
    given = json.loads(run("forward", "pendulum", "--state", "-", "--tau", "0", "--format",
                           "json", stdin=ECHO_ONCE).stdout)
    assert given["inputs"]["tau"] == [0.0]


def test_state_maps_with_units_and_for_wrench(tmp_path: Path) -> None:
    """A {joint: value} map with units, from a file; wrench takes q from it."""
    path = tmp_path / "state.yaml"
    path.write_text("pivot: 30 deg\n")
    by_file = json.loads(run("wrench", "pendulum", "--state", str(path), "--frame", "bob",
                             "--force", "1 0 0", "--format", "json").stdout)
    typed = json.loads(run("wrench", "pendulum", "--q", "30 deg", "--frame", "bob",
                           "--force", "1 0 0", "--format", "json").stdout)
    assert by_file["tau"] == typed["tau"]
    result = CliRunner().invoke(cli, ["forward", "pendulum", "--state", str(path)])
    assert result.exit_code == 2 and "the joint state has no effort: give --tau" in \
        result.stderr


def test_a_state_missing_a_joint_is_an_input_error() -> None:
    """A message without one of the robot's joints: exit 3 naming it."""
    result = CliRunner().invoke(cli, ["gravity", "ir6", "--state", "-"], input=ECHO_ONCE)
    assert result.exit_code == 3
    assert "no position for joints shoulder_pan, shoulder_lift" in result.stderr


def test_trajectory_units_are_checked(tmp_path: Path) -> None:
    """--trajectory-units takes one unit per kind; anything else is a one-line error."""
    path = tmp_path / "deg.csv"
    path.write_text("t,q_pivot\n0,0\n1,10\n2,20\n")
    data = json.loads(run("inverse", "pendulum", "--trajectory", str(path),
                          "--trajectory-units", "deg", "--format", "json").stdout)
    assert data["peak_qd"][0] == pytest.approx(np.radians(10))
    for units, message in (("kg", "'kg' is not a unit of angle, length, time, torque or "
                                  "force"), ("deg, rad", "two angle units: deg and rad")):
        result = CliRunner().invoke(cli, ["inverse", "pendulum", "--trajectory", str(path),
                                          "--trajectory-units", units])
        assert result.exit_code == 3 and message in result.stderr, result.stderr


def test_nothing_is_written_into_a_bag_folder(tmp_path: Path) -> None:
    """--summary over the metadata.yaml of the bag being read is refused."""
    t = np.arange(100) / 100
    q, qd, _, tau = swing(t)
    folder = write_joint_state_bag(tmp_path / "run", "sqlite3", t, ["pivot"], q[:, None],
                                   qd[:, None], tau[:, None])
    before = (folder / "metadata.yaml").read_bytes()
    result = CliRunner().invoke(cli, ["inverse", "pendulum", "--trajectory", str(folder),
                                      "--summary", str(folder / "metadata.yaml")])
    assert result.exit_code == 3 and "robodyn never writes over its inputs" in result.stderr
    assert (folder / "metadata.yaml").read_bytes() == before


def test_a_joint_without_effort_is_not_compared(tmp_path: Path) -> None:
    """A driver reporting no effort for one joint (NaN): that joint's comparison is null
    in JSON and a note says so; the others are compared, prismatic ones in N·s/m."""
    t = np.arange(300) / 250
    scale = np.array([1, 2, 3, 4])
    q = 0.3 * np.sin(t[:, None] * scale) + np.array([0, 0, 0.1, 0])
    qd = 0.3 * scale * np.cos(t[:, None] * scale)
    names = ["j1", "j2", "quill", "j4"]
    messages = [Message(T0 + k * 4_000_000, T0 + k * 4_000_000, names, q[k], qd[k],
                        [1.0 + 0.1 * qd[k, 0], np.nan, 2.0 + qd[k, 2], 3.0]) for k in range(300)]
    path = str(write_messages(tmp_path / "scara.mcap", "mcap-file", messages))
    data = json.loads(run("inverse", "scara", "--trajectory", path, "--format", "json").stdout)
    assert data["measured"] == ["j1", "quill", "j4"]
    assert data["residual_rms"][1] is None and data["friction_fit"][1]["viscous"] is None
    assert data["residual_rms"][0] is not None
    assert data["units"]["friction_fit"]["viscous"] == ["N*m*s/rad", "N*m*s/rad", "N*s/m",
                                                        "N*m*s/rad"]
    assert "no measured torque for j2: not compared" in data["notes"]


def test_a_terminal_on_stdin_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    """--state - with stdin a terminal is a usage error, not a wait for typing."""
    import sys

    import click

    from robodyn.cli.calculate import refuse_a_terminal

    class Terminal:
        def isatty(self) -> bool:
            return True

    monkeypatch.setattr(sys, "stdin", Terminal())
    with pytest.raises(click.UsageError, match="standard input, which is a terminal"):
        refuse_a_terminal("--state -")


def test_a_model_that_explains_under_half_is_said_to_disagree(tmp_path: Path) -> None:
    """Efforts of the wrong sign (explained < 0): a plain sentence naming the joint, in
    JSON and in Markdown; the right sign gets none."""
    t = np.arange(1001) / 250
    q, qd, _, tau = swing(t)
    flipped = str(write_joint_state_bag(tmp_path / "flipped.mcap", "mcap-file", t, ["pivot"],
                                        q[:, None], qd[:, None], -tau[:, None]))
    data = json.loads(run("inverse", "pendulum", "--trajectory", flipped, "--format",
                          "json").stdout)
    assert data["explained"][0] < 0
    said = [note for note in data["notes"] if "disagree" in note]
    assert said == [note for note in said if note.startswith(
        "joint 'pivot': the model and the data disagree: the model explains 0% of the "
        "measured torque's variance (explained ")]
    assert len(said) == 1 and "< 0.5)" in said[0]
    markdown = run("inverse", "pendulum", "--trajectory", flipped, "--format", "md").stdout
    assert "joint 'pivot': the model and the data disagree" in markdown
    right = str(write_joint_state_bag(tmp_path / "right.mcap", "mcap-file", t, ["pivot"],
                                      q[:, None], qd[:, None], tau[:, None]))
    assert "disagree" not in run("inverse", "pendulum", "--trajectory", right).stdout


@pytest.mark.parametrize("name", ["l1.mcap", "l1.bag", "l1.csv", "l1"])
def test_a_trajectory_that_is_a_symlink_loop_says_so(tmp_path: Path, name: str) -> None:
    """A trajectory whose links loop (a pair, any suffix or none): one Error line naming
    the loop, exit 3, not "no such file" or "unknown trajectory format"."""
    other = tmp_path / f"l2{Path(name).suffix}"
    (tmp_path / name).symlink_to(other)
    other.symlink_to(tmp_path / name)
    result = run("inverse", "pendulum", "--trajectory", str(tmp_path / name), code=3)
    errors = [line for line in result.stderr.splitlines() if line.startswith("Error:")]
    assert len(errors) == 1 and "is a symlink loop" in errors[0], result.stderr


@pytest.mark.parametrize("count", [5, 20, 51])
def test_auto_smoothing_reads_a_bag_shorter_than_its_window(tmp_path: Path, count: int
                                                            ) -> None:
    """5 to 51 messages at 1 kHz (the default window needs 51): --smooth auto reads them
    as --smooth off does, saying the window it fell back to."""
    t = np.arange(count) / 1000
    q, _, _, tau = swing(t)
    path = str(write_joint_state_bag(tmp_path / "short.mcap", "mcap-file", t, ["pivot"],
                                     q[:, None], None, tau[:, None]))
    run("inverse", "pendulum", "--trajectory", path, "--smooth", "off")
    data = json.loads(run("inverse", "pendulum", "--trajectory", path, "--format",
                          "json").stdout)
    assert data["derivatives"]["method"] in ("numpy.gradient", "savitzky-golay")
    assert "too few" in data["derivatives"]["choice"]
