"""cli/motion.py: `inverse` and `forward` of one state through CliRunner, their JSON read
back against the pendulum's closed form τ = (I_yy + m l²) q̈ + m g l sin q + b q̇ + c sign q̇,
Pinocchio's own rnea/aba on the ir6 URDF, numpy's solve for the hand calculation, and the
usage errors of options that do not go together."""

from __future__ import annotations

import json
import math

import numpy as np
import pinocchio as pin
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import sample

INERTIA = 0.001 + 1.0 * 0.5 ** 2  # the pendulum's I_yy + m l² [kg·m²]
WEIGHT = 1.0 * 9.81 * 0.5  # m g l [N·m]
DAMPING, FRICTION = 0.05, 0.1  # its <dynamics> [N·m·s/rad], [N·m]


def _json(*args: str, stdin: str | None = None) -> dict:  # type: ignore[type-arg]
    result = CliRunner().invoke(cli, [*args, "--format", "json"], input=stdin,
                                catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def _vector(values) -> str:  # type: ignore[no-untyped-def]
    """Numbers as a positional --q/--tau value, every digit kept."""
    return " ".join(repr(float(v)) for v in values)


def _usage(*args: str) -> str:
    """The usage error's message line of a command line that exits 2."""
    result = CliRunner().invoke(cli, list(args), catch_exceptions=False)
    assert result.exit_code == 2, result.output
    return result.stderr.strip().splitlines()[-1]


@pytest.fixture(scope="module")
def ir6():  # type: ignore[no-untyped-def]
    """Pinocchio's own model of the ir6 URDF (gravity −9.81 ẑ, as robodyn's default)."""
    model = pin.buildModelFromUrdf(str(sample("ir6")))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    return model, model.createData()


def test_inverse_of_the_pendulum_is_its_closed_form():
    """τ at q = 30°, q̈ = 2 without friction; with it at q̇ = 1, damping and Coulomb add."""
    got = _json("inverse", "pendulum", "--q", "30 deg", "--qdd", "2", "--no-friction")
    assert got["joints"] == ["pivot"]
    assert got["tau"][0] == pytest.approx(INERTIA * 2 + WEIGHT * 0.5, rel=1e-12)
    got = _json("inverse", "pendulum", "--q", "30 deg", "--qd", "1", "--qdd", "2")
    assert got["tau"][0] == pytest.approx(INERTIA * 2 + WEIGHT * 0.5 + DAMPING + FRICTION,
                                          rel=1e-12)


def test_forward_of_the_pendulum_is_its_closed_form():
    """q̈ = (τ − m g l sin q) / (I_yy + m l²) at rest (no Coulomb force at q̇ = 0)."""
    got = _json("forward", "pendulum", "--q", "30 deg", "--tau", "1")
    assert got["qdd"][0] == pytest.approx((1 - WEIGHT * 0.5) / INERTIA, rel=1e-12)


def _configuration(model, angles: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Pinocchio's q of joint angles: (cos, sin) for a continuous joint (wrist_3)."""
    parts = []
    for joint, angle in zip(list(model.joints)[1:], angles, strict=True):
        parts += [math.cos(angle), math.sin(angle)] if joint.nq == 2 else [angle]
    return np.array(parts)


def test_inverse_and_forward_are_pinocchios_on_ir6(ir6):
    """ir6 at a pose with speeds: inverse's τ is pin.rnea, forward of that τ gives the
    q̈ back (pin.aba agrees), friction off; the continuous wrist_3 takes an angle."""
    model, data = ir6
    q, qd, qdd = (np.array([0.1, -0.7, 1.2, 0.3, -0.4, 0.5]),
                  np.array([0.2, -0.1, 0.3, 0.0, 0.5, -0.2]), np.array([1, 0, -1, 2, 0, 1.0]))
    tau = _json("inverse", "ir6", "--q", _vector(q), "--qd", _vector(qd), "--qdd",
                _vector(qdd), "--no-friction")["tau"]
    config = _configuration(model, q)
    np.testing.assert_allclose(tau, pin.rnea(model, data, config, qd, qdd), rtol=1e-10,
                               atol=1e-10)
    back = _json("forward", "ir6", "--q", _vector(q), "--qd", _vector(qd), "--tau",
                 _vector(tau), "--no-friction")["qdd"]
    np.testing.assert_allclose(back, qdd, rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(back, pin.aba(model, data, config, qd, np.array(tau)),
                               atol=1e-9)


def test_inverse_with_a_measured_state_shows_the_residual():
    """--state - takes q and the effort from stdin: τ is the closed form at rest, and the
    residual is effort − τ (Coulomb friction is none at q̇ = 0)."""
    got = _json("inverse", "pendulum", "--state", "-",
                stdin='{"position": {"pivot": "30 deg"}, "effort": {"pivot": 2.5}}')
    assert got["tau"][0] == pytest.approx(WEIGHT * 0.5, rel=1e-12)
    assert got["tau_measured"] == [2.5]
    assert got["residual"][0] == pytest.approx(2.5 - WEIGHT * 0.5, rel=1e-9)
    assert "state from standard input" in got["notes"]


def test_forward_by_hand_solves_the_equation_of_motion():
    """Without ROBOT, q̈ = M⁻¹ (τ − c − g − τ_ext), as numpy solves it."""
    m = np.array([[4.0, 1.0], [1.0, 2.0]])
    c, g, tau, ext = (np.array([0.5, -0.2]), np.array([12.0, 3.0]), np.array([30.0, 10.0]),
                      np.array([1.0, -1.0]))
    got = _json("forward", "--mass-matrix", "4 1; 1 2", "--bias", "0.5 -0.2",
                "--gravity-torque", "12 3", "--tau", "30 10", "--external-torque", "1 -1")
    np.testing.assert_allclose(got["qdd"], np.linalg.solve(m, tau - c - g - ext), rtol=1e-12)
    plain = _json("forward", "--mass-matrix", "4 1; 1 2", "--bias", "0.5 -0.2",
                  "--gravity-torque", "12 3", "--tau", "30 10")
    np.testing.assert_allclose(plain["qdd"], np.linalg.solve(m, tau - c - g), rtol=1e-12)
    assert got["joints"] == ["joint 1", "joint 2"]


@pytest.mark.parametrize("args, message", [
    (["forward", "--mass-matrix", "4 1; 1 2", "--tau", "30 10"],
     "Error: give ROBOT, or --bias, --gravity-torque for a hand calculation"),
    (["forward"], "Error: give ROBOT, or --mass-matrix, --bias, --gravity-torque, --tau for a "
                  "hand calculation"),
    (["forward", "--state", "-"], "Error: --state needs ROBOT"),
    (["forward", "pendulum", "--q", "0"], "Error: --tau is required"),
    (["forward", "pendulum", "--tau", "1", "--gravity-torque", "0"],
     "Error: --mass-matrix, --bias, --gravity-torque and --external-torque are for use "
     "without ROBOT"),
    (["inverse", "pendulum", "--summary", "s.json"], "Error: --summary goes with --trajectory"),
    (["inverse", "pendulum", "--lock", "pivot"], "Error: --lock goes with --trajectory"),
    (["inverse", "pendulum", "--trajectory", "r.csv", "--time-source", "gps"],
     "Error: Invalid value for '--time-source': 'gps' is not one of 'auto', 'header', "
     "'receive'."),
])
def test_options_that_do_not_go_together_are_usage_errors(args, message):
    """Each mix the commands refuse exits 2 with a message naming the options."""
    assert _usage(*args) == message


def test_a_value_of_the_wrong_unit_is_an_input_error():
    """--q in metres for a revolute joint: exit 3, one `Error:` line naming the joint's
    value."""
    result = CliRunner().invoke(cli, ["inverse", "pendulum", "--q", "1 m"])
    assert result.exit_code == 3
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("Error: ") and "1 m" in line
