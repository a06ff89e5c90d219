"""`inverse --trajectory` of a floating-base robot: base pose columns, the base wrench
over a run against MuJoCo's mj_inverse, contact forces over a run against closed forms.

The reference states are analytic: q(t), the base position and its roll-pitch-yaw are
smooth functions of t, so q̇, q̈, the base twist [ṗ, ω] (ω = ẏ e_z + ṗ Rz e_y +
ṙ Rz Ry e_x for R = Rz(y) Ry(p) Rx(r)) and its rate are known, while robodyn derives
them from the sampled poses; the tolerance is that of second-order differences.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.api import load
from robodyn.cli import cli
from robodyn.description.samples import samples_dir
from robodyn.dynamics.base import BaseState, full_acceleration, full_velocity, pose_from

from mujoco_floating import floating_model, state
from support import DATA

FEET = ["FL_foot", "FR_foot", "HL_foot", "HR_foot"]
DT = 2e-4


def _rpy(t):
    return np.stack([0.3 * np.sin(2 * t), 0.2 * np.cos(3 * t) - 0.1, 0.5 * t + 0.4 * np.sin(t)],
                    -1)


def _position(t):
    return np.stack([0.2 * t, -0.1 * np.sin(4 * t), 0.35 + 0.05 * np.cos(5 * t)], -1)


def _rot(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(3)
    R[i, i] = R[j, j] = c
    R[i, j], R[j, i] = -s, s
    return R


def _omega(t):
    """World-axes angular velocity of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    h = 1e-6
    _, pitch, yaw = _rpy(t)
    rate = (_rpy(t + h) - _rpy(t - h)) / (2 * h)
    Rz, Ry = _rot(2, yaw), _rot(1, pitch)
    return rate[2] * np.array([0, 0, 1.0]) + rate[1] * Rz[:, 1] + rate[0] * (Rz @ Ry)[:, 0]


def _derivatives(f, t, h=1e-5):
    return (f(t + h) - f(t - h)) / (2 * h), (f(t + h) - 2 * f(t) + f(t - h)) / h**2


def _joints(t, n):
    phases = np.arange(n)
    return 0.3 * np.sin(2 * t[..., None] + phases) - 0.2


def _write(path, t, n, names, base="rpy"):
    columns = {"t": t}
    q = _joints(t, n)
    for i, name in enumerate(names):
        columns[f"q_{name}"] = q[:, i]
    for k, axis in enumerate("xyz"):
        columns[f"base_{axis}"] = _position(t)[:, k]
    if base == "rpy":
        for k, angle in enumerate(("roll", "pitch", "yaw")):
            columns[f"base_{angle}"] = _rpy(t)[:, k]
    else:
        quaternions = np.array([pose_from(np.r_[0, 0, 0, r])[3:] for r in _rpy(t)])
        if base == "flipped":  # q and −q are one rotation; every other row negated
            quaternions[1::2] *= -1
        for k, name in enumerate(("qx", "qy", "qz", "qw")):
            columns[f"base_{name}"] = quaternions[:, k]
    header = ",".join(columns)
    rows = np.column_stack(list(columns.values()))
    path.write_text(header + "\n" + "\n".join(",".join(repr(float(v)) for v in row)
                                              for row in rows) + "\n")


@pytest.fixture(scope="module")
def quadruped():
    return load("quadruped", base="floating", friction=False)


def test_base_wrench_over_a_run_equals_mujocos_mj_inverse(quadruped, tmp_path):
    """Each row's joint torques and base wrench (world axes) equal MuJoCo's qfrc_inverse
    at the analytic state, to the accuracy of the differences robodyn derives with."""
    import mujoco

    robot = quadruped
    names = robot.joints
    n = len(names)
    t = np.arange(0, 0.4 + DT / 2, DT)
    run = tmp_path / "run.csv"
    _write(run, t, n, names)
    out = tmp_path / "tau.csv"
    result = robot.inverse_trajectory(str(run), output=str(out))
    table = np.genfromtxt(out, delimiter=",", names=True)
    model = floating_model((samples_dir() / "quadruped.urdf").read_text())
    worst = 0.0
    for row in range(50, len(t) - 50, 97):
        time = t[row]
        qd, qdd = _derivatives(lambda s: _joints(np.array([s]), n)[0], time)
        velocity, acceleration = _derivatives(_position, time)
        omega = _omega(time)
        omega_rate = (_omega(time + 1e-5) - _omega(time - 1e-5)) / 2e-5
        base = BaseState(pose_from(np.r_[_position(time), _rpy(time)]),
                         np.r_[velocity, omega], np.r_[acceleration, omega_rate])
        q = robot.model.configuration(_joints(np.array([time]), n)[0], base.pose)
        data = state(model, robot.model, q, full_velocity(robot.model, base, qd),
                     full_acceleration(robot.model, base, qdd))
        mujoco.mj_inverse(model, data)
        theirs = data.qfrc_inverse
        expected = np.r_[theirs[0:3], base.rotation @ theirs[3:6]]
        ours = np.array([table[f"base_{p}{a}"][row] for p in "fm" for a in "xyz"])
        scale = np.abs(theirs).max()
        worst = max(worst, np.abs(ours - expected).max() / scale)
        for joint in names:
            worst = max(worst, abs(table[f"tau_{joint}"][row]
                                   - theirs[model.joint(joint).dofadr[0]]) / scale)
    assert worst < 1e-6  # second-order differences at dt = 0.2 ms
    assert worst > 0  # the reference is independent: not the same numbers
    base = result.info["base"]
    assert base["frame"] == robot.model.base_frame
    assert base["peak_force"] == pytest.approx(
        np.linalg.norm(np.column_stack([table["base_fx"], table["base_fy"],
                                        table["base_fz"]]), axis=1).max())


@pytest.mark.parametrize("kind", ["quaternion", "flipped"])
def test_quaternion_columns_give_the_roll_pitch_yaw_answer(quadruped, tmp_path, kind):
    """A quaternion per row (even with q and −q alternating) gives what roll-pitch-yaw
    columns of the same rotations give."""
    names = quadruped.joints
    t = np.arange(0, 0.05, 1e-3)
    answers = []
    for base in ("rpy", kind):
        run, out = tmp_path / f"{base}.csv", tmp_path / f"{base}-tau.csv"
        _write(run, t, len(names), names, base)
        quadruped.inverse_trajectory(str(run), output=str(out))
        answers.append(np.genfromtxt(out, delimiter=",", skip_header=1))
    np.testing.assert_allclose(answers[1], answers[0], rtol=0, atol=1e-9)


def test_chunks_do_not_change_the_base_derivatives(quadruped, tmp_path, monkeypatch):
    """Windows overlap across chunks: the base wrench is the same at any chunk size."""
    import robodyn.runs.tables as trajectory

    names = quadruped.joints
    t = np.arange(0, 0.2, 1e-3)
    run = tmp_path / "run.parquet"
    csv = tmp_path / "run.csv"
    _write(csv, t, len(names), names)
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    pq.write_table(pacsv.read_csv(csv), run)
    whole, pieces = tmp_path / "whole.csv", tmp_path / "pieces.csv"
    quadruped.inverse_trajectory(str(run), output=str(whole))
    monkeypatch.setattr(trajectory, "CHUNK_ROWS", 7)
    quadruped.inverse_trajectory(str(run), output=str(pieces))
    assert whole.read_bytes() == pieces.read_bytes()


def test_contacts_over_a_run_carry_a_quarter_of_the_box_each(tmp_path):
    """The box on four feet, held still for a run: 9.81 N on each foot at every row."""
    run = tmp_path / "still.csv"
    run.write_text("t\n0\n0.1\n0.2\n0.3\n")
    out = tmp_path / "forces.csv"
    args = ["inverse", str(DATA / "box4.urdf"), "--base", "floating", "--trajectory",
            str(run), "-o", str(out), "--format", "json"]
    for foot in FEET:
        args += ["--contact", foot]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output[result.output.index("{"):])
    table = np.genfromtxt(out, delimiter=",", names=True)
    for foot in FEET:
        np.testing.assert_allclose(table[f"f_{foot}_z"], 9.81, rtol=1e-12)
        np.testing.assert_allclose(table[f"f_{foot}_x"], 0, atol=1e-12)
    contacts = {c["frame"]: c for c in summary["contacts"]}
    assert set(contacts) == set(FEET)
    for contact in contacts.values():
        assert contact["min_normal_force"] == pytest.approx(9.81, rel=1e-12)
        assert contact["peak_normal_force"] == pytest.approx(9.81, rel=1e-12)
    assert summary["held"] is True
    assert summary["total_mass"] == pytest.approx(4.0)


def test_standing_quadruped_over_a_run_carries_its_weight(quadruped, tmp_path):
    """The sample quadruped moving its legs slowly on its four feet: at every row the
    contacts' normal forces sum to m g, as the single-state balance gives."""
    names = quadruped.joints
    t = np.arange(0, 0.1, 1e-2)
    stance = {"FL_knee": -0.8, "FR_knee": -0.8, "HL_knee": -0.8, "HR_knee": -0.8}
    columns = {"t": t, **{f"q_{name}": np.full_like(t, stance.get(name, 0.0)) for name in names}}
    run = tmp_path / "stand.csv"
    run.write_text(",".join(columns) + "\n" + "\n".join(
        ",".join(repr(float(columns[k][i])) for k in columns) for i in range(len(t))) + "\n")
    out = tmp_path / "forces.csv"
    result = quadruped.inverse_trajectory(str(run), output=str(out), contacts=FEET)
    table = np.genfromtxt(out, delimiter=",", names=True)
    weight = result.info["total_mass"] * 9.81
    total = sum(table[f"f_{foot}_z"] for foot in FEET)
    np.testing.assert_allclose(total, weight, rtol=1e-9)
    single = quadruped.gravity([stance.get(name, 0.0) for name in names], contacts=FEET)
    for k, name in enumerate(names):
        np.testing.assert_allclose(table[f"tau_{name}"], single["tau"][k], atol=1e-9)


@pytest.mark.parametrize("header, message", [
    ("t,base_x,base_y", "base_z missing"),
    ("t,base_x,base_y,base_z,base_roll,base_pitch,base_yaw,base_qx,base_qy,base_qz,base_qw",
     "orientation is given twice"),
])
def test_incomplete_base_columns_are_refused(tmp_path, header, message):
    run = tmp_path / "bad.csv"
    count = header.count(",") + 1
    run.write_text(header + "\n" + "\n".join(",".join([str(i / 10)] + ["0"] * (count - 1))
                                             for i in range(4)) + "\n")
    result = CliRunner().invoke(cli, ["inverse", str(DATA / "box4.urdf"), "--base", "floating",
                                      "--trajectory", str(run)])
    assert result.exit_code == 3
    assert message in result.output and str(run) in result.output


def test_base_columns_need_a_floating_base(tmp_path):
    run = tmp_path / "run.csv"
    run.write_text("t,q_pivot,base_x,base_y,base_z\n0,0,0,0,0\n0.1,0,0,0,0\n0.2,0,0,0,0\n")
    result = CliRunner().invoke(cli, ["inverse", "pendulum", "--trajectory", str(run)])
    assert result.exit_code == 3
    assert "base_x" in result.output and "--base floating" in result.output


def test_a_quaternion_that_is_not_unit_is_refused_by_row(tmp_path):
    run = tmp_path / "run.csv"
    rows = ["0,0,0,0,0,0,0,1", "0.1,0,0,0,0,0,0,1", "0.2,0,0,0,0,0,0,3"]
    run.write_text("t,base_x,base_y,base_z,base_qx,base_qy,base_qz,base_qw\n"
                   + "\n".join(rows) + "\n")
    result = CliRunner().invoke(cli, ["inverse", str(DATA / "box4.urdf"), "--base", "floating",
                                      "--trajectory", str(run)])
    assert result.exit_code == 3
    assert "data row 3" in result.output and "length 3" in result.output


def test_a_base_held_still_gives_the_fixed_base_torques(tmp_path):
    """A floating run without base columns holds the base at the origin: the joints need
    the torques of the robot bolted there, and the base wrench is what holds it."""
    bag = str(DATA / "ir6_run.mcap")
    fixed, floating = tmp_path / "fixed.csv", tmp_path / "floating.csv"
    load("ir6").inverse_trajectory(bag, output=str(fixed))
    result = load("ir6", base="floating").inverse_trajectory(bag, output=str(floating))
    ours = np.genfromtxt(floating, delimiter=",", names=True)
    theirs = np.genfromtxt(fixed, delimiter=",", names=True)
    for name in theirs.dtype.names:
        np.testing.assert_allclose(ours[name], theirs[name], rtol=1e-12, atol=1e-12)
    assert "base_fz" in ours.dtype.names and (ours["base_fz"] > 0).all()  # it holds it up
    assert any("held at the origin" in note for note in result.notes)


@pytest.mark.parametrize("robot, header", [
    ("pendulum", "t,q_pivot"),
    (str(DATA / "box4.urdf"), "t,base_x,base_y,base_z"),
])
def test_values_that_overflow_are_one_line_model_errors(tmp_path, robot, header):
    """1e308 and −1e308 in turn overflow the differences: exit 3 in one line, no numpy
    warning on stderr, no file."""
    run = tmp_path / "huge.csv"
    width = header.count(",")
    rows = [[0, 1e308], [0.1, -1e308], [0.2, 1e308]]
    run.write_text(header + "\n" + "\n".join(
        ",".join(str(v) for v in [t] + [0.0] * (width - 1) + [value]) for t, value in rows)
        + "\n")
    out = tmp_path / "tau.csv"
    args = ["inverse", robot, "--trajectory", str(run), "-o", str(out)]
    if robot.endswith(".urdf"):
        args += ["--base", "floating"]
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = CliRunner().invoke(cli, args)
    assert not [w for w in caught if issubclass(w.category, RuntimeWarning)]
    assert result.exit_code == 3
    assert result.stderr.strip().splitlines() == [result.stderr.strip()]
    assert ("not finite" in result.stderr or "is beyond ±1e+100" in result.stderr) \
        and not out.exists()
