"""identify's inputs through the CLI: a xacro ROBOT writes its expanded URDF and says so;
a floating base and every bad run exit 3 with one line naming what, nothing written."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.calc.loading import load
from robodyn.cli import cli
from support_identify import IR6, multisine, truth_of, write_run

XACRO = Path(__file__).resolve().parents[1] / "data" / "xacro" / "ir6.urdf.xacro"


def _run(path: Path, scale: float = 1.0, change=None, names=None, seconds: float = 20
         ) -> Path:
    """An ir6 run of its own URDF's model (noise 0.05 N·m), motion × `scale`, its τ
    changed in place by `change(tau, q)`, its columns named after `names`."""
    rng = np.random.default_rng(3)
    truth = truth_of(IR6.read_text(), rng)
    t, q, qd, qdd = multisine(6, seconds, 50, rng)
    q, qd, qdd = q * scale, qd * scale, qdd * scale
    tau = truth.torques(q, qd, qdd) + rng.normal(0, 0.05, q.shape)
    if change is not None:
        change(tau, q)
    return write_run(path, names or truth.joints, t, q, qd, tau)


def _outputs(tmp_path: Path) -> list[str]:
    """The three outputs identify is asked to write."""
    return ["-o", str(tmp_path / "new.urdf"), "--rotors-output", str(tmp_path / "new.toml"),
            "--summary", str(tmp_path / "summary.json")]


def _floating_urdf(tmp_path: Path) -> str:
    """ir6 rooted on a floating joint from an 'odom' link."""
    text = IR6.read_text().replace(
        '<link name="base_link">', '<link name="odom"/>\n  <joint name="base_float" '
        'type="floating"><parent link="odom"/><child link="base_link"/></joint>\n'
        '  <link name="base_link">', 1)
    path = tmp_path / "floating.urdf"
    path.write_text(text)
    return str(path)


def test_a_xacro_robot_writes_its_expanded_urdf_and_says_so(tmp_path):
    """identify on ir6.urdf.xacro: NEW.urdf is plain URDF (no xacro element left) that
    loads and carries the identified values; one line of the summary says so."""
    run = _run(tmp_path / "run.csv")
    done = CliRunner().invoke(cli, ["identify", str(XACRO), "--trajectory", str(run),
                                    "-o", str(tmp_path / "new.urdf")])
    assert done.exit_code == 0, done.output
    said = [line for line in done.output.splitlines() if "expanded URDF of the xacro" in line]
    assert len(said) == 1 and str(tmp_path / "new.urdf") in said[0]
    text = (tmp_path / "new.urdf").read_text()
    assert "<xacro:" not in text and "${" not in text
    new = load(str(tmp_path / "new.urdf")).model.description
    old = load(str(XACRO)).model.description
    assert [li.name for li in new.links] == [li.name for li in old.links]
    masses = [li.inertial.mass for li in new.links if li.inertial is not None]
    assert masses != [li.inertial.mass for li in old.links if li.inertial is not None]
    assert XACRO.read_text().count("<xacro:") > 0  # the source is untouched


@pytest.mark.parametrize(("case", "words"), [
    ("floating_urdf", "joint 'base_float' is floating: robot 'ir6' has a floating base, "
                      "and identification is for fixed-base robots today"),
    ("base_floating", "--base floating: identification is for fixed-base robots today"),
    ("base_columns", "column 'base_x' is a floating base's pose: identification is for "
                     "fixed-base robots today"),
    ("joint_mismatch", "unknown column 'q_elbw'"),
    ("other_robot", "unknown column 'q_pivot'"),
    ("nan", "data row 6, column 'tau_elbow': the value is missing or not finite"),
    ("constant", "tau_shoulder_lift: the measured torque is constant"),
    ("saturated", "saturated"),
    ("short", "samples are too few to determine"),
    ("still", "barely move"),
    ("little_excited", "the run does not determine"),
    ("no_torque", "the run has no measured torques"),
])
def test_bad_inputs_exit_3_with_one_line_and_nothing_written(tmp_path, case, words):
    """Each bad robot or run: exit 3, one `Error:` line naming it, no output written."""
    robot, extra = "ir6", []
    run = tmp_path / "run.csv"
    if case == "floating_urdf":
        robot = _floating_urdf(tmp_path)
        _run(run)
    elif case == "base_floating":
        extra = ["--base", "floating"]
        _run(run)
    elif case == "base_columns":  # a floating-base run (simulate --base floating)
        _run(run)
        lines = run.read_text().splitlines()
        pose = ["base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"]
        run.write_text("\n".join([",".join([lines[0], *pose])]
                                 + [line + ",0,0,0.5,0,0,0,1" for line in lines[1:]]) + "\n")
    elif case == "joint_mismatch":
        names = list(truth_of(IR6.read_text(), np.random.default_rng(0)).joints)
        names[2] = "elbw"
        _run(run, names=names)
    elif case == "other_robot":
        t = np.arange(0, 5, 0.01)
        write_run(run, ["pivot"], t, np.sin(t)[:, None], np.cos(t)[:, None],
                  np.sin(t)[:, None])
    elif case == "nan":
        _run(run, change=lambda tau, q: tau.__setitem__((5, 2), np.nan))
    elif case == "constant":
        _run(run, change=lambda tau, q: tau.__setitem__((slice(None), 1), 3.0))
    elif case == "saturated":
        _run(run, change=lambda tau, q: np.clip(tau, -1.0, 1.0, out=tau))
    elif case == "short":
        _run(run)
        run.write_text("\n".join(run.read_text().splitlines()[:12]) + "\n")
    elif case == "still":
        _run(run, change=lambda tau, q: q.__setitem__((slice(None), 3), 0.2))
    elif case == "little_excited":
        _run(run, scale=0.03)
    elif case == "no_torque":
        _run(run)
        lines = run.read_text().splitlines()
        keep = [i for i, c in enumerate(lines[0].split(",")) if not c.startswith("tau_")]
        run.write_text("\n".join(",".join(line.split(",")[i] for i in keep)
                                 for line in lines) + "\n")
    done = CliRunner().invoke(cli, ["identify", robot, "--trajectory", str(run), *extra,
                                    *_outputs(tmp_path)])
    assert done.exit_code == 3, done.output
    assert done.output.startswith("Error: ") and done.output.count("\n") == 1, done.output
    assert words in done.output
    assert "add --base floating" not in done.output  # a hint identify would refuse
    for name in ("new.urdf", "new.toml", "summary.json"):
        assert not (tmp_path / name).exists(), name


def test_undetermined_offsets_name_no_offsets_which_then_fits(tmp_path):
    """A run too small to tell wrist_1's offset from its other torques: the refusal's hint
    names --no-offsets, and identify with --no-offsets fits the same run (exit 0)."""
    run = _run(tmp_path / "run.csv", scale=0.2)
    done = CliRunner().invoke(cli, ["identify", "ir6", "--trajectory", str(run),
                                    *_outputs(tmp_path)])
    assert done.exit_code == 3 and done.output.count("\n") == 1, done.output
    assert "does not determine offset:" in done.output and "--no-offsets" in done.output
    again = CliRunner().invoke(cli, ["identify", "ir6", "--trajectory", str(run),
                                     "--no-offsets", *_outputs(tmp_path)])
    assert again.exit_code == 0, again.output


def test_a_robot_excite_refuses_is_not_sent_to_excite(tmp_path):
    """ir6 with wrist_3 continuous and without a velocity limit (excite refuses it): the
    refusal of a poor run says why excite cannot help instead of suggesting it."""
    text = IR6.read_text().replace('<limit effort="28" velocity="3.2"/>',
                                   '<limit effort="28" velocity="0"/>', 1)
    assert text != IR6.read_text()
    robot = tmp_path / "unlimited.urdf"
    robot.write_text(text)
    run = _run(tmp_path / "run.csv", scale=0.03)
    done = CliRunner().invoke(cli, ["identify", str(robot), "--trajectory", str(run),
                                    *_outputs(tmp_path)])
    assert done.exit_code == 3 and done.output.count("\n") == 1, done.output
    assert ("robodyn excite cannot make one for this robot: joint 'wrist_3' has neither "
            "position nor velocity limits") in done.output
    assert "robodyn excite ROBOT" not in done.output
