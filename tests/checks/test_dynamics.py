"""Dynamics diagnostics: singular M, gravity sign, energy drift, with the samples clean."""

from __future__ import annotations

import pytest

from robodyn.description.samples import samples_dir
from robodyn.findings import Severity

from check_support import findings, only


def test_singular_mass_matrix_names_the_joint(variant):
    """D002: a point-mass bob on its own axis: the pivot moves no inertia."""
    path = variant("pendulum", '<origin xyz="0 0 -0.5"/>\n      <mass value="1.0"/>\n      '
                   '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>',
                   '<origin xyz="0 0 0"/>\n      <mass value="1.0"/>\n      '
                   '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>')
    (f,) = only(path, "D002")
    assert f.severity == Severity.ERROR and f.subject == "pivot"
    assert "not positive definite" in f.message


def test_a_kinetic_energy_that_is_not_positive_says_so(variant):
    """D004 on the same massless pivot: ½ q̇ᵀ M q̇ and Pinocchio's energy agree (both 0 J);
    the message says the energy is not positive, not that the two differ."""
    path = variant("pendulum", '<origin xyz="0 0 -0.5"/>\n      <mass value="1.0"/>\n      '
                   '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>',
                   '<origin xyz="0 0 0"/>\n      <mass value="1.0"/>\n      '
                   '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>')
    (f,) = only(path, "D004")
    assert "is not positive" in f.message and "0 J" in f.message
    assert " but " not in f.message


def test_gravity_pointing_up_is_caught_and_explained():
    """D009: gravity "0 0 9.81" is reported with the reason."""
    (f,) = only(str(samples_dir() / "ir6.urdf"), "D009", gravity=(0.0, 0.0, 9.81))
    assert f.severity == Severity.ERROR and "points up" in f.message
    assert "fall" in f.message


def test_explicit_euler_drifts_and_rk4_does_not():
    """D010: explicit Euler at 10 ms drifts in energy; RK4 at 1 ms conserves it."""
    path = str(samples_dir() / "two_link_arm.urdf")
    (f,) = only(path, "D010", integrator="euler", dt=0.01)
    assert f.severity == Severity.WARNING and "euler simulation" in f.message
    assert only(path, "D010") == []


def test_fast_prismatic_joint_is_named_when_it_flies_away(variant):
    """D010: an unlimited light joint that flies away is named, with --lock as the fix."""
    path = variant("scara", '<limit lower="0" upper="0.2" effort="200" velocity="1.1"/>',
                   '<limit lower="0" upper="0.0001" effort="200" velocity="1.1"/>')
    (f,) = only(path, "D010", integrator="euler", dt=0.05, duration=3.0, drift_limit=1e-12)
    assert "joints that fly away: quill" in f.message
    locked = only(path, "D010", integrator="euler", dt=0.05, duration=3.0, drift_limit=1e-12,
                  lock=("quill",))
    assert all("quill" not in finding.message for finding in locked)


@pytest.mark.parametrize("robot", ["pendulum", "two_link_arm", "ir6", "scara"])
def test_identities_hold_on_the_samples(robot):
    """D001, D004–D008 never fire on valid models (Pinocchio's identities hold)."""
    rules = {f.rule for f in findings(str(samples_dir() / f"{robot}.urdf"), samples=32)}
    assert not rules & {"D001", "D002", "D004", "D005", "D006", "D007", "D008", "D009"}


def test_checks_energy_simulation_is_simulates():
    """D010's run (Pinocchio configurations) and `simulate` (joint values) share their
    integrator step: the same energies, released from the same pose."""
    import numpy as np

    from robodyn.api import load
    from robodyn.checks.simulation import simulate

    robot = load("ir6", friction=False)
    start = np.array([0.1, -1.0, 1.2, -0.4, 0.3, 2.5])
    for integrator in ("rk4", "semi-implicit", "euler"):
        check_run = simulate(robot.model, start, integrator, 1e-3, 0.5)
        run = robot.simulate(q0=start, duration=0.5, integrator=integrator).run
        np.testing.assert_allclose(check_run.kinetic, run.kinetic, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(check_run.potential, run.potential, rtol=1e-9, atol=1e-12)
