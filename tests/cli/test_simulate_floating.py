"""robodyn simulate --base floating [--contact …] through click's CliRunner."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.csv as pacsv
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

FEET = ["--contact", "FL_foot", "--contact", "FR_foot", "--contact", "HL_foot",
        "--contact", "HR_foot"]
STANDING = ["quadruped", "--base", "floating", "--base-pose", "0 0 0.35 0 0 0",
            "--q0", "0.6 -1.2 0.6 -1.2 0.6 -1.2 0.6 -1.2", *FEET]


def run(*args: str, code: int = 0):
    """Run `robodyn simulate` with arguments; assert the exit code."""
    result = CliRunner().invoke(cli, ["simulate", *args], catch_exceptions=False)
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def test_the_standing_quadruped_stands_and_its_feet_carry_its_weight():
    """--controller gravity for 1 s: JSON summary with the base (m) and contact forces (N),
    their normal forces summing to m·g; the run file's base and force columns still."""
    result = run(*STANDING, "--controller", "gravity", "--duration", "1s",
                 "--integrator", "semi-implicit", "--format", "json", "-o", "run.csv")
    summary = json.loads(result.stdout)
    forces = summary["contact_forces"]
    assert forces["units"]["force"] == "N" and summary["floating_base"]["units"]["com"] == "m"
    assert forces["normal_force_sum"] == pytest.approx([9.8 * 9.81] * 2, rel=1e-9)
    assert [c["frame"] for c in forces["contacts"]] == ["FL_foot", "FR_foot", "HL_foot",
                                                        "HR_foot"]
    assert summary["inputs"]["contacts"] == [f"{f}:point" for f in FEET[1::2]]
    table = pacsv.read_csv("run.csv")
    columns = {name: table.column(name).to_numpy() for name in table.column_names}
    for name in ("base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw",
                 "q_FL_knee"):
        assert np.ptp(columns[name]) <= 1e-9, name
    assert columns["base_z"][0] == 0.35 and columns["base_qw"][0] == 1.0
    normal = sum(columns[f"f_{foot}_z"] for foot in FEET[1::2])
    np.testing.assert_allclose(normal, 9.8 * 9.81, rtol=1e-9)


def test_without_torque_the_quadruped_collapses_and_the_table_says_so():
    """--controller none: the knees fold; the table footer gives the base and each contact's
    normal forces with units."""
    result = run(*STANDING, "--duration", "0.2s", "-o", "fall.parquet")
    assert "floating base trunk: from (0, 0, 0.35) to" in result.stdout
    assert "contact FL_foot (point): normal force" in result.stdout
    assert "contact normal forces sum to" in result.stdout and "N (weight m·|g| = 96.138 N)" \
        in result.stdout
    import pyarrow.parquet as pq

    knee = pq.read_table("fall.parquet").column("q_FL_knee").to_numpy()
    assert abs(knee[-1] - knee[0]) > 0.1


def test_computed_torque_of_a_free_floating_base_is_refused():
    """No contacts: exit 3 with a one-line reason."""
    result = run("quadruped", "--base", "floating", "--q0", "0.6 -1.2 0.6 -1.2 0.6 -1.2 0.6 "
                 "-1.2", "--controller", "computed-torque", "--target", "0 0 0 0 0 0 0 0",
                 "--kp", "100", "--duration", "0.1", code=3)
    assert result.stderr.startswith("Error: --controller computed-torque: a floating base "
                                    "without contacts is underactuated")
    assert len(result.stderr.strip().splitlines()) == 1


def test_a_contact_on_a_fixed_base_is_refused():
    """--contact without --base floating: a usage error (exit 2), the hint names
    --base floating."""
    result = run("quadruped", "--q0", "0.6 -1.2 0.6 -1.2 0.6 -1.2 0.6 -1.2", *FEET[:2],
                 "--duration", "0.1", code=2)
    assert "--contact needs a floating base" in result.stderr and "--base floating" \
        in result.stderr


def test_contacts_on_a_robot_with_mimic_joints_are_refused_up_front():
    """The constrained dynamics do not couple mimic joints yet: said before the run, as
    what it is (not as a divergence with a hint about the step)."""
    from support import corpus_urdf

    result = run(str(corpus_urdf("pr2_description/urdf/pr2.urdf")), "--base", "floating",
                 "--q0", "r_shoulder_pan_joint=0", "--contact", "fl_caster_l_wheel_link",
                 "--duration", "0.01", code=3)
    assert "do not yet handle mimic joints" in result.stderr
    assert "diverged" not in result.stderr and "--dt" not in result.stderr
