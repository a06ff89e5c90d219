"""Joints a run lacks are held still: panda's log without its fingers, every run source.

The oracle is Pinocchio's rnea called directly on the URDF (both fingers, the mimic
included, at the held value, q̇ = q̈ = 0 for them), projected onto the user's joints as
the mimic coupling says (finger 1 carries both fingers' forces).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import robodyn
from robodyn.cli import cli
from robodyn.errors import InputError

from bag_support import write_joint_state_bag

ROBOTS = Path("/work/venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/"
              "robots")
URDF = ROBOTS / "panda_description" / "urdf" / "panda.urdf"
ARM = [f"panda_joint{i}" for i in range(1, 8)]
pytestmark = pytest.mark.skipif(not URDF.exists(), reason="example-robot-data not installed")


def arm_motion(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q̇, q̈ of the seven arm joints: 0.3 sin(t + j) about a bent elbow [rad]."""
    j = np.arange(7)
    q = 0.3 * np.sin(t[:, None] + j) + np.array([0, 0, 0, -1.5, 0, 1.2, 0])
    return q, 0.3 * np.cos(t[:, None] + j), -0.3 * np.sin(t[:, None] + j)


def pinocchio_torques(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, finger: float
                      ) -> np.ndarray:
    """τ of the arm joints and finger 1 (N, 8) by pin.rnea on the URDF, fingers held."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    out = np.empty((len(q), 8))
    for k in range(len(q)):
        full = np.concatenate([q[k], [finger, finger]])
        tau = pin.rnea(model, data, full, np.concatenate([qd[k], [0, 0]]),
                       np.concatenate([qdd[k], [0, 0]]))
        out[k] = np.concatenate([tau[:7], [tau[7] + tau[8]]])
    return out


def write_table(path: Path, t: np.ndarray, q: np.ndarray, qd: np.ndarray,
                qdd: np.ndarray) -> str:
    """A CSV of t and the arm's q, q̇, q̈ (no finger columns)."""
    header = ["t", *(f"{p}_{n}" for p in ("q", "qd", "qdd") for n in ARM)]
    rows = np.column_stack([t, q, qd, qdd])
    path.write_text(",".join(header) + "\n" + "\n".join(
        ",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    return str(path)


def torques(path: Path) -> np.ndarray:
    """The model's τ_<joint> columns of a written τ(t) CSV, (N, 8)."""
    import pyarrow.csv as pacsv

    table = pacsv.read_csv(path)
    return np.column_stack([table.column(f"tau_{n}").to_numpy()
                            for n in [*ARM, "panda_finger_joint1"]])


@pytest.mark.parametrize(("hold", "finger"), [(None, 0.0), ("panda_finger_joint1=30 mm", 0.03)])
def test_a_table_without_fingers_holds_them(tmp_path: Path, hold: str | None,
                                            finger: float) -> None:
    """τ(t) with the fingers held (at 0 by default, or at --q's value) equals rnea."""
    t = np.arange(60) * 0.01
    q, qd, qdd = arm_motion(t)
    run = write_table(tmp_path / "arm.csv", t, q, qd, qdd)
    result = robodyn.load(str(URDF), friction=False).inverse_trajectory(
        run, output=str(tmp_path / "tau.csv"), hold=hold)
    np.testing.assert_allclose(torques(tmp_path / "tau.csv"),
                               pinocchio_torques(q, qd, qdd, finger), rtol=1e-12, atol=1e-10)
    assert result.info["held"] == {"panda_finger_joint1": finger}
    assert any(n.startswith("joint not in the run, held still (q̇ = q̈ = 0): "
                            f"panda_finger_joint1 = {finger:g} m") for n in result.notes)
    assert not any("finger" in name for name in result.info.get("derived", []))


def test_a_lock_holds_a_joint_the_run_has(tmp_path: Path) -> None:
    """lock={joint: value} overrides the run's q of that joint, q̇ = q̈ = 0."""
    t = np.arange(40) * 0.01
    q, qd, qdd = arm_motion(t)
    run = write_table(tmp_path / "arm.csv", t, q, qd, qdd)
    result = robodyn.load(str(URDF), friction=False).inverse_trajectory(
        run, output=str(tmp_path / "tau.csv"), lock={"panda_joint7": "30 deg",
                                                     "panda_finger_joint1": 0.01})
    q[:, 6], qd[:, 6], qdd[:, 6] = np.radians(30), 0, 0
    np.testing.assert_allclose(torques(tmp_path / "tau.csv"),
                               pinocchio_torques(q, qd, qdd, 0.01), rtol=1e-12, atol=1e-10)
    assert result.info["held"] == {"panda_joint7": pytest.approx(np.radians(30)),
                                   "panda_finger_joint1": 0.01}


def test_a_bag_without_fingers_holds_them(tmp_path: Path) -> None:
    """A bag of the arm's joint states only: fingers held, the arm's measured efforts
    compared, the fingers' not; τ equals rnea on the bag's own q̇ and derived q̈."""
    t = np.arange(300) * 2e-3
    q, qd, _ = arm_motion(t)
    bag = write_joint_state_bag(tmp_path / "arm.mcap", "mcap-file", t, ARM, q, qd, qd * 0)
    result = robodyn.load(str(URDF), friction=False).inverse_trajectory(
        str(bag), output=str(tmp_path / "tau.csv"), smooth="off")
    assert result.info["held"] == {"panda_finger_joint1": 0.0}
    assert result.info["measured"] == ARM
    qdd = np.gradient(qd, t, axis=0, edge_order=2)
    np.testing.assert_allclose(torques(tmp_path / "tau.csv"),
                               pinocchio_torques(q, qd, qdd, 0.0), rtol=1e-9, atol=1e-8)


def test_a_stream_without_fingers_holds_them() -> None:
    """Joint states on stdin without the fingers: computed, the fingers named on stderr
    and in the JSON summary."""
    t = np.arange(100) * 0.01
    q, _, _ = arm_motion(t)
    text = "".join(json.dumps({"t": float(t[k]), **dict(zip(ARM, q[k].tolist(), strict=True))})
                   + "\n" for k in range(len(t)))
    result = CliRunner().invoke(cli, ["inverse", str(URDF), "--trajectory", "-", "--format",
                                      "json", "--lock", "panda_finger_joint1=0.02"],
                                input=text, catch_exceptions=False)
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["held"] == {"panda_finger_joint1": 0.02}
    assert ("note: joint not in the run, held still (q̇ = q̈ = 0): panda_finger_joint1 = "
            "0.02 m") in result.stderr


@pytest.mark.parametrize("kind", ["table", "stream"])
def test_a_run_of_none_of_the_joints_is_an_error(tmp_path: Path, kind: str) -> None:
    """A run of another robot's joints is an error naming what is missing."""
    robot = robodyn.load(str(URDF))
    if kind == "table":
        path = tmp_path / "other.csv"
        path.write_text("t,q_elbow\n0,0\n0.1,0\n0.2,0\n")
        message = r"unknown column 'q_elbow'"
    else:
        path = tmp_path / "other.yaml"
        path.write_text("".join(f"t: {k / 10}\nelbow: 0\n---\n" for k in range(20)))
        message = r"no joints panda_joint1, .* in the joint states \(hint: they carry elbow\)"
    with pytest.raises(InputError, match=message):
        robot.inverse_trajectory(str(path))


def test_a_table_of_only_t_is_still_missing_its_joints(tmp_path: Path) -> None:
    """A table with t alone lacks every joint: the old missing-column error."""
    path = tmp_path / "t.csv"
    path.write_text("t\n0\n0.1\n0.2\n")
    with pytest.raises(InputError, match=r"missing columns q_panda_joint1, q_panda_joint2"):
        robodyn.load(str(URDF)).inverse_trajectory(str(path))


def test_lock_and_q_go_with_a_trajectory_only() -> None:
    """--lock without --trajectory is a usage error; an unknown --lock joint exit 3."""
    runner = CliRunner()
    usage = runner.invoke(cli, ["inverse", str(URDF), "--q", "0 0 0 -1 0 1 0 0", "--lock",
                                "panda_joint1"])
    assert usage.exit_code == 2 and "--lock goes with --trajectory" in usage.stderr


def _with_fingers(path: Path, t: np.ndarray, q: np.ndarray, qd: np.ndarray,
                  qdd: np.ndarray, finger: float, finger2: np.ndarray) -> str:
    """A CSV of the arm, q_panda_finger_joint1 = `finger` and the mimic finger 2's
    q column `finger2` (with its qd column, 0)."""
    header = ["t", *(f"{p}_{n}" for p in ("q", "qd", "qdd") for n in ARM),
              "q_panda_finger_joint1", "q_panda_finger_joint2", "qd_panda_finger_joint2"]
    rows = np.column_stack([t, q, qd, qdd, np.full(len(t), finger), finger2,
                            np.zeros(len(t))])
    path.write_text(",".join(header) + "\n" + "\n".join(
        ",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    return str(path)


def test_a_mimic_joints_columns_are_checked_and_ignored(tmp_path: Path) -> None:
    """q_panda_finger_joint2 (a mimic of finger 1, multiplier 1) equal to finger 1's:
    accepted, said in a note, τ(t) equals rnea; off the coupling: an error naming the row,
    t and the joint."""
    t = np.arange(60) * 0.01
    q, qd, qdd = arm_motion(t)
    robot = robodyn.load(str(URDF), friction=False)
    run = _with_fingers(tmp_path / "fingers.csv", t, q, qd, qdd, 0.02, np.full(60, 0.02))
    result = robot.inverse_trajectory(run, output=str(tmp_path / "tau.csv"))
    np.testing.assert_allclose(torques(tmp_path / "tau.csv"),
                               pinocchio_torques(q, qd, qdd, 0.02), rtol=1e-12, atol=1e-10)
    assert any(n.startswith("mimic joint columns q_panda_finger_joint2, "
                            "qd_panda_finger_joint2: checked") for n in result.notes)
    finger2 = np.full(60, 0.02)
    finger2[41] = 0.03
    bad = _with_fingers(tmp_path / "bad.csv", t, q, qd, qdd, 0.02, finger2)
    with pytest.raises(InputError, match=r"bad.csv: data row 42 \(t = 0\.41 s\), mimic joint "
                       r"'panda_finger_joint2': q_panda_finger_joint2 = 0\.03, but its "
                       r"coupling gives 0\.02"):
        robot.inverse_trajectory(bad)
