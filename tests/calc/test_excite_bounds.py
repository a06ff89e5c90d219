"""excite's bounds on its input: work, memory, rate, seed, tiny limits, header names."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import robodyn
from robodyn.calc.excite import MAX_CELLS, MAX_SECONDS, estimated_seconds
from robodyn.cli import cli
from robodyn.errors import InputError

ARM = ["two_link_arm", "--duration", "2 s", "--harmonics", "3"]


def run(*args: str, code: int = 0):
    """Run robodyn with arguments; assert the exit code."""
    result = CliRunner().invoke(cli, list(args), catch_exceptions=False)
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def chain(tmp_path, joints: int, names: list[str] | None = None, velocity: str = "1",
          lower: str = "-1", upper: str = "1", effort: str = "10", dynamics: str = "") -> str:
    """A serial chain URDF of revolute joints (named `names`, else j0, j1, …)."""
    names = names or [f"j{i}" for i in range(joints)]
    inertial = ('<inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.01" '
                'iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial>')
    parts = ['<?xml version="1.0"?><robot name="chain">', f'<link name="l0">{inertial}</link>']
    for i, name in enumerate(names):
        axis = ("0 0 1", "0 1 0", "1 0 0")[i % 3]
        parts += [f'<link name="l{i + 1}">{inertial}</link>',
                  f'<joint name="{name}" type="revolute"><parent link="l{i}"/>'
                  f'<child link="l{i + 1}"/><origin xyz="0.2 0 0"/><axis xyz="{axis}"/>'
                  f'<limit effort="{effort}" velocity="{velocity}" lower="{lower}" '
                  f'upper="{upper}"/>{dynamics}</joint>']
    path = tmp_path / "chain.urdf"
    path.write_text("".join(parts) + "</robot>")
    return str(path)


def test_a_large_robot_is_refused_up_front_with_the_numbers(tmp_path):
    """A 24-joint chain whose random starts alone exceed --max-seconds 10 by the cost
    model's bound: refused before anything runs, naming the sizes and the way out."""
    result = run("excite", chain(tmp_path, 24), "-o", str(tmp_path / "x.csv"),
                 "--max-seconds", "10", code=3)
    assert result.stderr.startswith("Error: ") and result.stderr.count("\n") == 1
    for words in ("24 joints", "5 harmonics", "100 samples", "2400 × 312", "--harmonics",
                  "at most 10 s (--max-seconds)", "give --max-seconds "):
        assert words in result.stderr
    assert not (tmp_path / "x.csv").exists()


def test_the_search_is_judged_by_the_measured_cost_of_an_evaluation(tmp_path):
    """budget: 12 joints at the defaults (62 evaluations per iteration, 60 iterations)
    pass at 5 ms an evaluation (~36 s with SLSQP's subproblems) and are refused at
    50 ms, with --max-seconds in the hint; a larger --max-seconds allows them."""
    from robodyn.calc.excite import _bounds, _family, budget

    robot = robodyn.load(chain(tmp_path, 12))
    family, bounds = _family(10.0, 5, None), _bounds(robot, 0.1, None)
    budget(robot, family, bounds, 100, MAX_SECONDS)(0.005)
    with pytest.raises(InputError, match=r"50 ms per evaluation as measured") as refused:
        budget(robot, family, bounds, 100, MAX_SECONDS)(0.05)
    assert "62 evaluations per iteration" in str(refused.value)
    assert "give --max-seconds 20" in refused.value.hint  # 62 × 60 × 0.05 s + QPs ≈ 203 s
    budget(robot, family, bounds, 100, 400.0)(0.05)


def test_the_optimiser_reports_its_measured_evaluation_before_searching():
    """optimise calls `measured` once, before SLSQP, with a positive cost [s]; raising
    there stops it."""
    from robodyn.calc.excite import _bounds, _family
    from robodyn.identification.excitation import optimise

    robot = robodyn.load("two_link_arm")
    family, bounds = _family(2.0, 3, None), _bounds(robot, 0.1, None)
    seen: list[float] = []

    def stop(seconds: float, clearance: float) -> None:
        seen.append(seconds)
        raise InputError("stopped")

    with pytest.raises(InputError, match="stopped"):
        optimise(robot.model, family, bounds, np.linspace(0, 2, 50, endpoint=False),
                 measured=stop)
    assert len(seen) == 1 and seen[0] > 0


def test_an_unsuccessful_search_is_a_warning_and_keeps_every_limit(tmp_path, monkeypatch):
    """SLSQP stopped after 1 iteration ("Iteration limit reached", not a success): exit
    0 with a warning quoting the optimiser, and every written row within the limits."""
    import pyarrow.csv as pacsv

    monkeypatch.setattr("robodyn.calc.excite.MAX_ITERATIONS", 1)
    out = tmp_path / "x.csv"
    result = run("excite", *ARM, "-o", str(out))
    assert "warning: scipy's SLSQP ended without success after 1 iterations: Iteration " \
           "limit reached" in result.stderr
    assert "keeps every limit" in result.stderr
    table = pacsv.read_csv(out)
    for joint in robodyn.load("two_link_arm").model.joints:
        middle, half = (joint.lower + joint.upper) / 2, (joint.upper - joint.lower) / 2
        q = table.column(f"q_{joint.name}").to_numpy()
        qd = table.column(f"qd_{joint.name}").to_numpy()
        assert np.abs(q - middle).max() <= 0.9 * half + 1e-9
        assert np.abs(qd).max() <= 0.9 * joint.velocity + 1e-9


def test_a_trajectory_beyond_a_limit_is_refused_and_not_written(tmp_path, monkeypatch):
    """Were the fitted trajectory to leave a limit (its motion tripled here), excite
    refuses it, naming the joint and the limit, and writes nothing."""
    from robodyn.calc import excite as module
    from robodyn.identification.excitation import scaled

    fitted = module._fitted
    monkeypatch.setattr(module, "_fitted",
                        lambda *args: (scaled(fitted(*args)[0], 3.0), None))
    out = tmp_path / "x.csv"
    result = run("excite", *ARM, "-o", str(out), code=3)
    assert "of joint 'shoulder' (with the margin); not written" in result.stderr \
        or "of joint 'elbow' (with the margin); not written" in result.stderr
    assert not out.exists()


def test_the_cost_estimate_grows_with_every_factor():
    """The estimate: linear in iterations, growing in joints, harmonics and samples (the
    gradient's evaluations grow with the joints, not the harmonics: those grow SLSQP's
    subproblem)."""
    base = estimated_seconds(6, 5, 100, 2400)
    assert estimated_seconds(6, 5, 100, 2400, iterations=30) == pytest.approx(base / 2)
    assert estimated_seconds(12, 5, 100, 2400) > 4 * base  # twice the evaluations, each twice
    assert estimated_seconds(6, 10, 100, 2400) > 1.05 * base
    assert estimated_seconds(6, 5, 200, 4800) == pytest.approx(2 * base)
    assert estimated_seconds(6, 5, 100, 2400) < MAX_SECONDS  # ir6's default runs


@pytest.mark.parametrize("harmonics", ["51", "100000"])
def test_too_many_harmonics_are_refused(harmonics):
    """--harmonics above 50: one Error line naming the option, exit 3 (no MemoryError)."""
    result = run("excite", "ir6", "--harmonics", harmonics, code=3)
    assert result.stderr == f"Error: --harmonics: {harmonics} is above 50 (hint: give 2 … " \
                            "50 (5 is the default))\n"


def test_a_trajectory_too_large_for_memory_is_refused_before_optimising(tmp_path):
    """10000 s at 100 Hz of ir6: 1e6 rows × (18 + 27) values is over MAX_CELLS: exit 3."""
    assert MAX_CELLS < 1_000_001 * (18 + 27)
    result = run("excite", "ir6", "--duration", "10000 s", "-o", str(tmp_path / "x.csv"),
                 code=3)
    assert result.stderr.startswith("Error: --duration, --rate: 1000001 rows")
    assert not (tmp_path / "x.csv").exists()


@pytest.mark.parametrize("rate", ["1e-300 Hz", "0.5 Hz"])
def test_a_rate_below_two_rows_per_period_of_the_top_harmonic_is_refused(rate):
    """--rate below 2 K f (here 2 · 3 · 0.5 Hz = 3 Hz): exit 3 naming --rate."""
    result = run("excite", *ARM, "--rate", rate, code=3)
    assert result.stderr.startswith("Error: --rate: ") and "give --rate 3 Hz" in result.stderr


def test_a_negative_seed_is_an_error_on_seed():
    """--seed -5: a usage error on --seed (exit 2), not one blaming the robot file."""
    result = run("excite", *ARM, "--seed", "-5", code=2)
    assert "--seed" in result.stderr and "urdf" not in result.stderr.lower()


@pytest.mark.parametrize("seed", [-5, 2**32, 1.5, True])
def test_the_api_checks_the_seed(seed):
    """Robot.excite: a seed outside [0, 2³² − 1] or not whole raises an InputError on it."""
    with pytest.raises(InputError, match=r"^--seed: "):
        robodyn.load("two_link_arm").excite(duration=2.0, harmonics=3, seed=seed)


def test_a_subnormal_velocity_limit_is_refused(tmp_path):
    """velocity="5e-324": exit 3 naming the joint and its limit, no RuntimeWarning."""
    path = chain(tmp_path, 2, velocity="5e-324")
    result = run("excite", path, "--duration", "2 s", code=3)
    assert result.stderr.startswith(f"Error: {path}: joint 'j0' has velocity limit 4.94066e-324")
    assert "RuntimeWarning" not in result.stderr


def test_a_subnormal_position_range_is_refused(tmp_path):
    """lower 0, upper 5e-324: a range no motion fits, refused naming the joint."""
    path = chain(tmp_path, 2, lower="0", upper="5e-324")
    result = run("excite", path, "--duration", "2 s", code=3)
    assert result.stderr.startswith(f"Error: {path}: joint 'j0' has position range")


def test_a_tiny_acceleration_limit_is_refused():
    """--acceleration-limit 1e-320: below what excite can move at, exit 3."""
    result = run("excite", *ARM, "--acceleration-limit", "1e-320", code=3)
    assert result.stderr.startswith("Error: --acceleration-limit: ")


def test_joint_names_with_brackets_are_written_exactly_and_read_back(tmp_path):
    """Joints j[1], k]2[: headers q_j[1] … exactly; inverse --trajectory reads them, and
    its q̇ peak is the file's max |qd_j[1]|."""
    import pyarrow.csv as pacsv

    path = chain(tmp_path, 2, names=["j[1]", "k]2["])
    out = str(tmp_path / "x.csv")
    run("excite", path, "--duration", "2 s", "--harmonics", "3", "-o", out)
    table = pacsv.read_csv(out)
    assert table.column_names == ["t", "q_j[1]", "qd_j[1]", "qdd_j[1]",
                                  "q_k]2[", "qd_k]2[", "qdd_k]2["]
    result = run("inverse", path, "--trajectory", out, "--format", "json")
    import json

    rows = json.loads(result.stdout)
    text = json.dumps(rows)
    assert "j[1]" in text and "k]2[" in text
    peak = np.abs(table.column("qd_j[1]").to_numpy()).max()
    assert f"{peak:.6g}"[:5] in text.replace("\\u", "")


def test_a_bracket_name_keeps_a_following_unit(tmp_path):
    """q_j[1] [deg] is joint j[1]'s position in degrees (the unit after the name)."""
    from robodyn.runs.tables import read_layout

    path = chain(tmp_path, 1, names=["j[1]"])
    csv = tmp_path / "deg.csv"
    csv.write_text("t,q_j[1] [deg]\n0,0\n0.1,1\n0.2,2\n")
    layout = read_layout(str(csv), robodyn.load(path).model)
    assert layout.columns[("q", 0)] == "q_j[1] [deg]"
    assert layout.scale["q_j[1] [deg]"] == pytest.approx(np.pi / 180)


@pytest.mark.parametrize("command", [["excite", "--duration", "2 s"],
                                     ["simulate", "--duration", "0.01 s", "--q0", "0"]])
@pytest.mark.parametrize(("name", "shown"), [("a&#155;[31m", "a\\x9b[31m"),
                                             ("a&#8238;b", "a\\u202eb"), ("a&#9;b", "a\\tb")])
def test_a_joint_name_with_a_control_character_is_refused_before_writing(tmp_path, command,
                                                                         name, shown):
    """A C1 control, a bidi override or a tab in a joint name: a warning (S016), then
    excite and simulate refuse to write its header (exit 3), and write nothing."""
    path = chain(tmp_path, 1, names=[name])
    out = tmp_path / "x.csv"
    result = run(command[0], path, *command[1:], "-o", str(out), code=3)
    warning, error = result.stderr.splitlines()  # the name's S016, then the refusal
    assert warning.startswith("warning: ") and f"joint '{shown}'" in warning
    assert error.startswith(f"Error: column 'q_{shown}'")
    assert not out.exists()


def test_the_first_call_in_a_process_gives_the_same_trajectory_as_later_ones(tmp_path):
    """The API's first excite in a fresh interpreter (BLAS on two threads, scipy not yet
    imported) writes the bytes its second call and the CLI write: the one-BLAS-thread
    limit also holds scipy's own OpenBLAS, which the search loads."""
    import os
    import subprocess
    import sys

    code = ("import robodyn.api as a, sys\n"
            "for name in sys.argv[1:]:\n"
            "    a.excite('two_link_arm', duration='2 s', harmonics=3, output=name)\n")
    env = dict(os.environ, OPENBLAS_NUM_THREADS="2")
    subprocess.run([sys.executable, "-c", code, "first.csv", "second.csv"], cwd=tmp_path,
                   env=env, check=True)
    run("excite", *ARM, "-o", str(tmp_path / "cli.csv"))
    first = (tmp_path / "first.csv").read_bytes()
    assert first == (tmp_path / "second.csv").read_bytes()
    assert first == (tmp_path / "cli.csv").read_bytes()


def test_mimic_joints_keep_their_own_limits_with_the_margin(tmp_path):
    """A mimic joint's URDF limits bind its driver: mimic_chain's 'twist' (= −spin,
    continuous) stays within 90 % of its ±3 rad and 4 rad/s, 'j2' (= 0.5·j1 + 0.2) and
    'slide' (= 0.005·j1 + 0.003) within theirs, on every written row."""
    import csv

    from support import ROOT

    out = tmp_path / "mimic.csv"
    run("excite", str(ROOT / "tests" / "data" / "mimic_chain.urdf"), "--duration", "2 s",
        "--harmonics", "3", "-o", str(out))
    rows = list(csv.reader(out.open()))
    table = {name: np.array([float(row[k]) for row in rows[1:]])
             for k, name in enumerate(rows[0])}
    followers = {"twist": (-table["q_spin"], table["qd_spin"], -3, 3, 4),
                 "j2": (0.5 * table["q_j1"] + 0.2, 0.5 * table["qd_j1"], -2, 2, 3),
                 "slide": (0.005 * table["q_j1"] + 0.003, 0.005 * table["qd_j1"],
                           -0.05, 0.05, 0.5)}
    for name, (q, qd, lower, upper, velocity) in followers.items():
        middle, half = (lower + upper) / 2, 0.9 * (upper - lower) / 2
        assert np.abs(q - middle).max() <= half * (1 + 1e-9), name
        assert np.abs(qd).max() <= 0.9 * velocity * (1 + 1e-9), name


def test_the_condition_number_is_that_of_the_written_trajectory(tmp_path, monkeypatch):
    """The summary's κ is the written file's: its series (refitted from the rows) on the
    optimisation samples, Pinocchio's regressor plus rotor and friction columns on the
    chosen base columns, each at unit norm. scara at 2 s, K = 3 has its motion scaled
    by ~0.1 % after the search to keep the limits on the 100 Hz rows."""
    import pinocchio as pin

    from robodyn.identification.excitation import Regressor

    from support import ROOT

    chosen = []
    choose = Regressor.choose_columns
    monkeypatch.setattr(Regressor, "choose_columns",
                        lambda self, W: chosen.append(choose(self, W)) or chosen[-1])
    out = tmp_path / "scara.csv"
    info = robodyn.excite("scara", duration="2 s", harmonics=3, output=str(out)).info
    table = np.genfromtxt(out, delimiter=",", names=True)
    model = pin.buildModelFromUrdf(str(ROOT / "robots" / "scara.urdf"))
    names = list(model.names[1:])
    w, K = 2 * np.pi * info["base_frequency"], info["harmonics"]
    k = np.arange(1, K + 1)

    def basis(t):
        t = np.asarray(t)[:, None]
        wk = w * k
        return (np.hstack([np.ones_like(t), np.sin(wk * t), np.cos(wk * t)]),
                np.hstack([np.zeros_like(t), wk * np.cos(wk * t), -wk * np.sin(wk * t)]),
                np.hstack([np.zeros_like(t), -(w * k) ** 2 * np.sin(w * k * t),
                           -(w * k) ** 2 * np.cos(w * k * t)]))

    q_rows = np.column_stack([table[f"q_{name}"] for name in names])
    x = np.linalg.lstsq(basis(table["t"])[0], q_rows, rcond=None)[0]
    t = np.arange(info["samples"]) * info["duration"] / info["samples"]
    q, qd, qdd = (B @ x for B in basis(t))
    qd = np.where(np.abs(qd) < 1e-9, 0.0, qd)  # at rest at t = 0: no Coulomb sign
    data = model.createData()
    W = np.vstack([np.hstack([pin.computeJointTorqueRegressor(model, data, q[i], qd[i], qdd[i]),
                              np.diag(qdd[i]), np.diag(qd[i]), np.diag(np.sign(qd[i]))])
                   for i in range(len(t))])
    B = W[:, chosen[-1]]
    sigma = np.linalg.svd(B / np.linalg.norm(B, axis=0), compute_uv=False)
    assert info["condition_number"] == pytest.approx(sigma[0] / sigma[-1], rel=1e-9)


def test_the_collision_check_counts_in_the_search_estimate(monkeypatch):
    """ir6's clearance (its value and gradient once per SLSQP iteration) is part of the
    search's cost: made 50 ms slower per call, the search is refused by --max-seconds
    before it starts, with the clearance's measured cost in the message."""
    import time

    from robodyn.calc.clearance import Clearance

    def slow(method):
        def wrapped(self, *args, **kwargs):
            time.sleep(0.05)
            return method(self, *args, **kwargs)
        return wrapped

    monkeypatch.setattr(Clearance, "__call__", slow(Clearance.__call__))
    monkeypatch.setattr(Clearance, "gradient", slow(Clearance.gradient))
    searched = []
    monkeypatch.setattr("scipy.optimize.minimize",
                        lambda *args, **kwargs: searched.append(1) or pytest.fail("searched"))
    with pytest.raises(InputError, match=r"collision check") as refused:
        robodyn.excite("ir6", duration="2 s", harmonics=2, max_seconds="8 s")
    assert not searched and "--max-seconds" in refused.value.message


@pytest.mark.parametrize("harmonics", [2.5, "3", 7.0001])
def test_harmonics_that_are_not_a_whole_number_say_so(harmonics):
    """The API's harmonics=2.5 (or the text "3") is refused as not a whole number, not
    as "below 2"."""
    with pytest.raises(InputError, match=r"--harmonics: .* is not a whole number") as refused:
        robodyn.excite("two_link_arm", duration="2 s", harmonics=harmonics)
    assert "below" not in refused.value.message


def test_one_acceleration_limit_is_checked_against_each_joints_dimension():
    """One --acceleration-limit with a unit holds for every joint in that joint's own
    dimension: "3 rad/s^2" on scara (its quill is prismatic) is refused at the quill
    instead of becoming 3 m/s²; a bare number holds for all; "0.5 m/s^2" is refused at
    j1."""
    from robodyn.calc.excite import _bounds

    robot = robodyn.load("scara")
    with pytest.raises(InputError, match=r"joint 'quill'.*not an acceleration"):
        _bounds(robot, 0.1, "3 rad/s^2")
    with pytest.raises(InputError, match=r"joint 'j1'.*not an angular acceleration"):
        _bounds(robot, 0.1, "0.5 m/s^2")
    np.testing.assert_allclose(_bounds(robot, 0.1, "2").acceleration, 0.9 * 2.0)


def test_acceleration_limits_named_for_some_joints_leave_the_others_unlimited():
    """--acceleration-limit "quill=0.5": the quill's |q̈| ≤ 0.9·0.5 m/s², the other joints
    without an acceleration limit (not a limit of 0, which was refused)."""
    from robodyn.calc.excite import _bounds

    limit = _bounds(robodyn.load("scara"), 0.1, "quill=0.5").acceleration
    assert limit[2] == pytest.approx(0.45) and np.isinf(np.delete(limit, 2)).all()


@pytest.mark.parametrize("harmonics", ["3", 2.5, True, None])
def test_harmonics_that_are_not_whole_numbers_are_named_so(harmonics):
    """harmonics="3", 2.5, True or None is "not a whole number", not "3 is below 2" (the
    message a text or a fraction used to get, or a bare TypeError for None)."""
    robot = robodyn.load("two_link_arm")
    with pytest.raises(InputError, match=r"^--harmonics: .* is not a whole number"):
        robot.excite(duration=2.0, harmonics=harmonics)
    with pytest.raises(InputError, match=r"^--harmonics: 1 is below 2"):
        robot.excite(duration=2.0, harmonics=1)


def test_a_refusal_names_the_robot_as_the_user_named_it():
    """A bundled robot's budget refusal starts with 'ir6:', what the user typed, not the
    path of the URDF inside the installed package."""
    result = run("excite", "ir6", "--max-seconds", "1", "-o", "e.csv", code=3)
    assert result.stderr.startswith("Error: ir6: excite's "), result.stderr
    assert "site-packages" not in result.stderr and "robots/ir6.urdf" not in result.stderr


def _written_torques(urdf: str, path) -> tuple[list[str], np.ndarray]:
    """τ of every written row by Pinocchio's rnea on the raw URDF, plus its <dynamics>
    friction (b q̇ + c sign q̇), independently of robodyn's inverse."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    table = np.genfromtxt(path, delimiter=",", names=True)
    names = [str(model.names[i]) for i in range(1, model.njoints)]
    q, qd, qdd = (np.column_stack([table[f"{k}_{n}"] for n in names])
                  for k in ("q", "qd", "qdd"))
    tau = np.array([pin.rnea(model, data, *row) for row in zip(q, qd, qdd, strict=True)])
    tau += np.asarray(model.damping) * qd + np.asarray(model.friction) * np.sign(qd)
    return names, tau


def _vertical(urdf: str) -> str:
    """The chain with every axis vertical: gravity loads no joint."""
    path = Path(urdf)
    path.write_text(path.read_text().replace('<axis xyz="0 1 0"/>', '<axis xyz="0 0 1"/>')
                    .replace('<axis xyz="1 0 0"/>', '<axis xyz="0 0 1"/>'))
    return urdf


def test_the_written_torques_keep_every_effort_limit_with_the_margin(tmp_path):
    """A light 3-joint chain whose 1 N·m effort limits its fastest motions would exceed:
    every written row's τ (Pinocchio's rnea on the raw URDF plus its friction) keeps
    |τ| ≤ 0.9 N·m, the summary's effort share is that maximum, and the bound was what
    held the motion back (a share near 1, a velocity limit no longer filled)."""
    urdf = _vertical(chain(tmp_path, 3, effort="1", velocity="3",
                           dynamics='<dynamics damping="0.01" friction="0.02"/>'))
    out = tmp_path / "x.csv"
    result = robodyn.load(urdf).excite(duration=4.0, harmonics=4, output=str(out))
    names, tau = _written_torques(urdf, out)
    assert names == result.joints
    peak = np.abs(tau).max(axis=0)
    assert peak.max() <= 0.9 * (1 + 1e-9)
    np.testing.assert_allclose(result["effort_used"], peak / 0.9, rtol=1e-9)
    assert result["effort_used"].max() > 0.8
    assert result["velocity_used"].min() < 0.9  # shrunk for the effort, not the speed


def test_a_joint_whose_friction_takes_its_whole_effort_is_held_still(tmp_path):
    """A joint whose Coulomb friction (1 N·m) is its effort limit cannot move within it:
    it is held still (its column constant, so its friction is 0 at rest), with a warning
    saying so; the other joints move and keep their limits."""
    urdf = _vertical(chain(tmp_path, 2, effort="1", velocity="1",
                           dynamics='<dynamics damping="0" friction="1"/>'))
    text = Path(urdf).read_text().replace('<dynamics damping="0" friction="1"/>', "", 1)
    Path(urdf).write_text(text)  # only the second joint keeps its friction
    out = tmp_path / "x.csv"
    result = robodyn.load(urdf).excite(duration=4.0, harmonics=3, output=str(out))
    table = np.genfromtxt(out, delimiter=",", names=True)
    assert np.ptp(table["q_j1"]) == 0 and np.ptp(table["q_j0"]) > 0.1
    assert any("joint 'j1' is held still" in w for w in result.warnings)
    _, tau = _written_torques(urdf, out)
    assert np.abs(tau).max() <= 0.9 * (1 + 1e-9)


def test_a_robot_that_cannot_hold_its_start_within_its_effort_is_refused(tmp_path):
    """Gravity at the middle of the ranges needs 9.81 × (0.1 + 0.3) ≈ 3.92 N·m of the
    first joint of a chain whose effort limit is 1 N·m (y axis: gravity loads it), and
    no pose within ±0.9 rad needs under 0.9: one line naming the joint and both
    torques, exit 3, nothing written."""
    urdf = chain(tmp_path, 2, effort="1")
    text = Path(urdf).read_text().replace('<axis xyz="0 0 1"/>', '<axis xyz="0 1 0"/>', 1)
    Path(urdf).write_text(text)
    result = run("excite", urdf, "-o", str(tmp_path / "x.csv"), code=3)
    assert result.stderr.count("\n") == 1
    assert ("joint 'j0' cannot hold its weight within its effort limit with the margin "
            "(0.9 N·m) at any pose found within the position limits") in result.stderr
    assert "at the middle of the ranges joint 'j0' needs 3.924" in result.stderr
    assert not (tmp_path / "x.csv").exists()


def test_the_motion_is_centred_where_the_joints_hold_their_weight(tmp_path):
    """Two horizontal links on y axes whose ranges' middle (−0.7 rad) needs ~3 N·m of
    a 1 N·m first joint, but which hang nearly vertical at the lower end of the range:
    the motion is centred there (a note says where and why) and every written row's τ
    (Pinocchio's rnea on the raw URDF) keeps 0.9 N·m."""
    urdf = chain(tmp_path, 2, effort="1", lower="-1.6", upper="0.2")
    text = Path(urdf).read_text().replace('<axis xyz="0 0 1"/>', '<axis xyz="0 1 0"/>', 1)
    Path(urdf).write_text(text)
    out = tmp_path / "x.csv"
    result = robodyn.load(urdf).excite(duration=4.0, harmonics=3, output=str(out))
    assert any(note.startswith("the motion is centred at q = ") and "joint 'j0' needs"
               in note for note in result.notes)
    _, tau = _written_torques(urdf, out)
    assert np.abs(tau).max() <= 0.9 * (1 + 1e-9)
    table = np.genfromtxt(out, delimiter=",", names=True)
    assert np.ptp(table["q_j0"]) > 0.05 and np.ptp(table["q_j1"]) > 0.05  # both move


def test_the_effort_constraints_gradient_is_its_finite_difference():
    """SLSQP's effort inequalities (per joint and sample, the limit ∓ τ) have the
    gradient of their central finite differences, on ir6 (a continuous joint, friction off)
    and on the pendulum (viscous and Coulomb friction): RNEA derivatives chained through
    the Fourier basis."""
    from robodyn.calc.excite import _effort, _effort_constraint
    from robodyn.identification.excitation import Fourier

    family = Fourier(3, 0.5, 2.0)
    t = np.linspace(0.0, 2.0, 40)
    rng = np.random.default_rng(1)
    for name in ("ir6", "pendulum"):
        robot = robodyn.load(name)
        (constraint,) = _effort_constraint(robot, family, t, _effort(robot, 0.1))
        x = rng.normal(size=len(robot.joints) * family.size) * 0.3
        analytic = constraint["jac"](x)
        numeric = np.zeros_like(analytic)
        for i in range(len(x)):
            step = np.zeros_like(x)
            step[i] = 1e-6
            numeric[:, i] = (constraint["fun"](x + step) - constraint["fun"](x - step)) / 2e-6
        assert np.abs(analytic - numeric).max() <= 1e-6 * max(1.0, np.abs(numeric).max())


def test_a_joint_without_an_effort_limit_shows_no_effort_share(tmp_path):
    """effort="0" (URDFs' "unlimited") bounds nothing: its share is NaN ("—"), not 0."""
    urdf = _vertical(chain(tmp_path, 2, effort="0"))
    result = robodyn.load(urdf).excite(duration=2.0, harmonics=3)
    assert np.isnan(result["effort_used"]).all()


def test_a_joint_loaded_by_the_others_motion_is_not_held_still():
    """two_link_arm at --margin 0.5 (seed 0): SLSQP's point leaves the shoulder's effort
    limit on the written rows, mostly by the elbow's motion. The shoulder used to be
    shrunk ten times and then held still, which left the condition number infinite;
    standing still does not free a joint its neighbours load (only friction does), so
    every joint's motion shrinks instead: no joint held, a finite κ, every limit kept."""
    result = robodyn.load("two_link_arm").excite(duration=2.0, margin=0.5)
    assert not any("held still" in warning for warning in result.warnings)
    assert np.isfinite(result.info["condition_number"])
    used = {c.key: c.values for c in result.columns}
    assert (used["velocity_used"] > 0.01).all() and (used["effort_used"] <= 1 + 1e-9).all()


def test_the_random_starts_are_judged_by_their_pace():
    """optimise reports each random start (how many, the seconds so far); raising there
    stops it. `_starts_within` refuses when the starts so far, at their pace, put all 20
    over --max-seconds: minitaur's 450 covering spheres took 110 s of starts before its
    search was refused at --max-seconds 30; one 4.7 s start now says ~94 s."""
    from robodyn.calc.clearance import Clearance
    from robodyn.calc.excite import _bounds, _family, _starts_within
    from robodyn.identification.excitation import RANDOM_SETS, optimise

    robot = robodyn.load("two_link_arm")
    family, bounds = _family(2.0, 3, None), _bounds(robot, 0.1, None)
    seen: list[tuple[int, float]] = []
    optimise(robot.model, family, bounds, np.linspace(0, 2, 50, endpoint=False),
             max_iterations=1, starting=lambda done, seconds: seen.append((done, seconds)))
    assert [done for done, _ in seen] == list(range(1, RANDOM_SETS + 1))
    seconds = [s for _, s in seen]
    assert seconds == sorted(seconds)
    check = _starts_within(robot, Clearance(robot.model, bounds.start), 30.0)
    check(10, 2.0)  # 4 s for the 20
    with pytest.raises(InputError, match=r"20 random starts would take ~94 s \(1 took 4\.7 s") \
            as refused:
        check(1, 4.7)
    assert "at most 30 s (--max-seconds)" in str(refused.value)
    assert "give --max-seconds 94" in refused.value.hint
    with pytest.raises(InputError, match="stopped"):
        optimise(robot.model, family, bounds, np.linspace(0, 2, 50, endpoint=False),
                 starting=_stop)


def _stop(done: int, seconds: float) -> None:
    raise InputError("stopped")
