"""robodyn excite through click's CliRunner: the file, the limits, the round trip, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

ARM = ["two_link_arm", "--duration", "5 s", "--harmonics", "4", "--seed", "1"]


def run(*args: str, code: int = 0):
    """Run robodyn with arguments; assert the exit code."""
    result = CliRunner().invoke(cli, list(args), catch_exceptions=False)
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def read(path: str) -> dict[str, np.ndarray]:
    """A written trajectory's columns."""
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    table = pq.read_table(path) if path.endswith(".parquet") else pacsv.read_csv(path)
    return {name: table.column(name).to_numpy() for name in table.column_names}


@pytest.fixture(scope="module")
def arm_run(tmp_path_factory):
    """The two-link arm's trajectory at 1 kHz (Parquet) and its JSON summary."""
    path = str(tmp_path_factory.mktemp("excite") / "arm.parquet")
    result = run("excite", *ARM, "--rate", "1 kHz", "--margin", "20%",
                 "--acceleration-limit", "15", "-o", path, "--format", "json")
    return path, json.loads(result.stdout)


def test_the_file_starts_and_ends_at_rest(arm_run):
    """q̇ and q̈ are zero in the first and last rows (to 1e-9), at t = 0 and t = T."""
    columns = read(arm_run[0])
    assert columns["t"][0] == 0 and columns["t"][-1] == pytest.approx(5.0)
    for key in columns:
        if key.startswith(("qd_", "qdd_")):
            assert abs(columns[key][0]) < 1e-9 and abs(columns[key][-1]) < 1e-9


def test_the_file_keeps_the_urdf_limits_with_the_margin(arm_run):
    """On the 1 kHz rows: |q − middle| ≤ 0.8 half range, |q̇| ≤ 0.8 v_max, |q̈| ≤ 0.8·15."""
    import robodyn

    columns = read(arm_run[0])
    for joint in robodyn.load("two_link_arm").model.joints:
        middle, half = (joint.lower + joint.upper) / 2, (joint.upper - joint.lower) / 2
        assert np.abs(columns[f"q_{joint.name}"] - middle).max() <= 0.8 * half + 1e-9
        assert np.abs(columns[f"qd_{joint.name}"]).max() <= 0.8 * joint.velocity + 1e-9
        assert np.abs(columns[f"qdd_{joint.name}"]).max() <= 0.8 * 15 + 1e-9


def test_the_summary_compares_with_random_trajectories(arm_run):
    """The optimised condition number is below the random sets' median."""
    summary = arm_run[1]
    assert summary["condition_number"] < summary["random_median"]
    assert summary["random_sets"] == 20 and "column-scaled" in summary["criterion"]


def test_the_file_round_trips_through_inverse(arm_run):
    """robodyn inverse --trajectory reads the written file (exit 0, every row)."""
    result = run("inverse", "two_link_arm", "--trajectory", arm_run[0], "--format", "json")
    assert json.loads(result.stdout)["samples"] == 5001


def test_the_same_seed_writes_the_same_bytes(tmp_path):
    """Deterministic for a seed: two runs write identical CSV files."""
    run("excite", *ARM, "-o", "a.csv")
    run("excite", *ARM, "-o", "b.csv")
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()


def test_ir6_is_excited_clear_of_the_ground(tmp_path):
    """ir6 with default settings: clear of the ground and itself, round trip exit 0."""
    result = run("excite", "ir6", "-o", "ir6.csv", "--format", "json")
    summary = json.loads(result.stdout)
    assert summary["collisions"].endswith("clear") and summary["rows"] == 1001
    assert summary["condition_number"] < summary["random_median"]
    run("inverse", "ir6", "--trajectory", "ir6.csv")


@pytest.mark.parametrize("args, words", [
    (["--duration", "0"], "--duration: 0 s must be positive"),
    (["--duration", "-2 s"], "must be positive"),
    (["--harmonics", "0"], "--harmonics: 0 is below 2"),
    (["--duration", "5 s", "--base-frequency", "0.3"], "whole number"),
    (["--margin", "100%"], "--margin"),
    (["-o", "x.txt"], "x.txt: a run is written as CSV or Parquet"),
])
def test_bad_values_exit_3(args, words):
    """A bad duration, harmonics, frequency, margin or output: one Error line, exit 3."""
    result = run("excite", "two_link_arm", *args, code=3)
    assert words in result.stderr and result.stderr.count("\n") == 1


def test_a_robot_without_moving_joints_exits_3(tmp_path):
    """A URDF whose only joint is fixed: exit 3, nothing written."""
    (tmp_path / "still.urdf").write_text(
        '<robot name="still"><link name="a"><inertial><mass value="1"/><inertia ixx="1" '
        'ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link><link name="b"/>'
        '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>')
    result = run("excite", "still.urdf", "-o", "out.csv", code=3)
    assert "no moving joint" in result.stderr and not (tmp_path / "out.csv").exists()


def test_dash_writes_the_trajectory_alone_to_stdout_and_the_summary_to_stderr():
    """-o -: stdout is the trajectory's CSV alone (as simulate and inverse write a run),
    the summary goes to stderr."""
    result = run("excite", *ARM, "-o", "-")
    lines = result.stdout.splitlines()
    assert lines[0] == ('"t","q_shoulder","qd_shoulder","qdd_shoulder","q_elbow","qd_elbow",'
                        '"qdd_elbow"')
    assert len(lines) == 1 + 501 and all(len(line.split(",")) == 7 for line in lines)
    assert "robodyn excite: two_link_arm" in result.stderr
