"""The Python API: the same numbers and errors as the command line, without a subprocess."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

import robodyn
from robodyn.cli import cli
from robodyn.errors import InputError, NameNotFound

POSE = "0, -90 deg, 90 deg, 0, 0, 0"


def test_text_si_numbers_and_maps_give_the_same_state():
    """q as text with units, as SI numbers, or as {joint: value}: one answer."""
    robot = robodyn.load("ir6")
    by_text = robot.gravity(q=POSE)["tau"]
    by_numbers = robot.gravity(q=[0, -np.pi / 2, np.pi / 2, 0, 0, 0])["tau"]
    by_map = robot.gravity(q={"shoulder_lift": "-90 deg", "elbow": np.pi / 2})["tau"]
    np.testing.assert_array_equal(by_text, by_numbers)
    np.testing.assert_array_equal(by_text, by_map)


def test_api_equals_the_command_line():
    """robot.inverse(...) gives exactly what `robodyn inverse --format json` prints."""
    robot = robodyn.load("ir6", payload="2 kg")
    result = robot.inverse(q=POSE, qd="0.1 0.2 0.3 0 0 0", qdd="1 1 1 0 0 0", terms=True)
    cli_data = json.loads(CliRunner().invoke(cli, [
        "inverse", "ir6", "--q", POSE, "--qd", "0.1 0.2 0.3 0 0 0", "--qdd", "1 1 1 0 0 0",
        "--terms", "--payload", "2 kg", "--format", "json"]).stdout)
    for key in ("tau", "inertial", "coriolis", "gravity", "external", "friction"):
        assert list(result[key]) == cli_data[key]
    assert result.units["tau"] == cli_data["units"]["tau"] == ["N*m"] * 6
    assert result.inputs["payload"]["mass"] == 2.0


def test_api_errors_are_the_command_lines():
    """The API raises robodyn's errors, with the same messages."""
    robot = robodyn.load("ir6")
    with pytest.raises(NameNotFound, match="did you mean 'wrist_3'"):
        robot.gravity(q={"wrist3": 1.0})
    with pytest.raises(InputError, match="'3 kg' is not an angle"):
        robot.gravity(q="0, 3 kg, 0, 0, 0, 0")
    with pytest.raises(InputError, match="expected 6 values"):
        robot.gravity(q=[0.0, 1.0])
    with pytest.raises(InputError, match="must be finite"):
        robot.gravity(q=[np.nan] * 6)


def test_result_keys_and_matrices():
    """A Result gives its columns and matrices by key, and lists them."""
    result = robodyn.load("two_link_arm").inverse(q=[0.3, 0.4], qd=[1, 0], matrices=True)
    assert result.keys() == ["tau", "mass_matrix", "coriolis_matrix"]
    assert result["mass_matrix"].shape == (2, 2)
    with pytest.raises(KeyError, match="the result has tau"):
        result["qdd"]


def test_check_returns_the_report():
    """robodyn.check(paths) gives the CheckReport the CLI renders."""
    report = robodyn.check(["ir6", "scara"], samples=4)
    assert report.files == ["ir6", "scara"] and report.exit_code("warning") == 0


def test_forward_by_hand():
    """The textbook example through the API."""
    result = robodyn.forward_by_hand(np.array([[4.0, 1.0], [1.0, 2.0]]), "0.5 -0.2", [12, 3],
                                     [30, 10])
    np.testing.assert_allclose(result["qdd"], [27.8 / 7, 11.3 / 7], rtol=1e-14)


def test_import_robodyn_is_light():
    """`import robodyn` imports neither numpy nor Pinocchio until the API is used."""
    code = "import sys, robodyn; print(sorted({'numpy', 'pinocchio'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_simulate_returns_a_summary_with_the_run_for_plots():
    """Robot.simulate: the summary Result, its `run` (t, q, desired, τ, limits) and progress."""
    seen = []
    robot = robodyn.load("two_link_arm")
    result = robot.simulate(q0="0 0", duration=0.2, controller="pd-gravity",
                            target="0.3 -0.2", kp=80,
                            on_progress=lambda done, total: seen.append((done, total)))
    run = result.run
    assert result.command == "simulate" and result.robot == "two_link_arm"
    assert result.keys()[:3] == ["final_error", "max_error", "settling_time"]
    assert run.t.shape == (201,) and run.q.shape == run.tau.shape == run.desired.shape
    assert run.desired[0].tolist() == [0.3, -0.2]
    assert run.limits.effort.tolist() == [50.0, 20.0] and run.limits.upper[0] == 3.14159
    assert seen[-1] == (200, 200) and len(seen) > 10


def test_paths_may_be_pathlib_paths(tmp_path):
    """Every API function that takes a file takes a pathlib.Path as its text (load,
    check, fix, diff, report, a state, an SRDF, a run and its output), the result's
    inputs staying JSON; before, each failed with a bare TypeError or AttributeError."""
    from pathlib import Path

    from support import DATA, ROOT

    urdf = ROOT / "robots" / "ir6.urdf"
    heavy = DATA / "ir6_heavy_forearm.urdf"
    robot = robodyn.load(urdf)
    assert robot.source == str(urdf)
    json.dumps(robot.gravity(q=[0] * 6).inputs, allow_nan=False)
    assert robodyn.check(urdf, samples=2).files == [str(urdf)]
    assert robodyn.check([urdf], samples=2).files == [str(urdf)]
    assert robodyn.fix(urdf).path == str(urdf)
    assert robodyn.diff(urdf, heavy).new == str(heavy)
    state = robot.read_state(DATA / "ir6_state.yaml")
    np.testing.assert_array_equal(robot.gravity(state=DATA / "ir6_state.yaml")["tau"],
                                  robot.gravity(q=state.q)["tau"])
    out = tmp_path / "tau.csv"
    summary = robot.inverse_trajectory(DATA / "ir6_run.mcap", output=out)
    assert out.is_file() and isinstance(summary.inputs["trajectory"], str)
    json.dumps(summary.inputs, allow_nan=False)
    made = robodyn.report(Path(urdf), tmp_path / "ir6.md")
    assert (tmp_path / "ir6.md").is_file() and made.result.path == str(urdf)


def test_check_takes_the_loads_as_load_and_report_do():
    """robodyn.check(..., payload="2 kg", gravity="0 0 -1.62") assesses that payload under
    that gravity (what CheckOptions gets is the Payload and the vector), where it failed
    with AttributeError ('str' object has no attribute 'mass') and NumPy's ValueError;
    fix() likewise; a payload_frame without a payload is refused as load refuses it."""
    from robodyn.checks.options import CheckOptions
    from robodyn.model import Payload

    by_text = robodyn.check("ir6", samples=2, payload="2 kg", payload_com="0 0 5 cm",
                            gravity="0 0 -1.62")
    typed = robodyn.check("ir6", samples=2, gravity=(0.0, 0.0, -1.62),
                          payload=Payload(2.0, None, (0.0, 0.0, 0.05), ((0.0,) * 3,) * 3))
    assert [f.message for f in by_text.findings] == [f.message for f in typed.findings]
    assert any("2 kg payload" in f.message for f in by_text.findings)
    assert robodyn.fix("ir6", payload="2 kg", gravity="0 0 -9.81").path == "ir6"
    with pytest.raises(InputError, match="need a payload mass"):
        robodyn.check("ir6", payload_frame="tool0")
    assert CheckOptions().payload is None


def test_forward_by_hand_takes_m_as_the_command_line_writes_it():
    """forward_by_hand("4 1; 1 2", …) is the array [[4, 1], [1, 2]] (the CLI's text);
    a matrix with words in it is an InputError, not NumPy's ValueError."""
    by_text = robodyn.forward_by_hand("4 1; 1 2", "0.5 -0.2", [12, 3], [30, 10])
    np.testing.assert_allclose(by_text["qdd"], [27.8 / 7, 11.3 / 7], rtol=1e-14)
    with pytest.raises(InputError, match=r"^--mass-matrix: expected a square matrix of numbers"):
        robodyn.forward_by_hand([["a", 1], [1, 2]], [0, 0], [0, 0], [1, 1])
