"""Computed torque against Coulomb friction and stiction: a joint held at rest by static
friction breaks away as its reference leaves, so with the plant's own model the run tracks
the reference as closely as without friction; the summary says when joints stuck.

Pendulum (robots/pendulum.urdf): I = 0.251 kg·m², friction 0.1 N·m. Its reference
q = b sin(ω t), b = 0.1 rad, ω = 1 rad/s, reverses with |I q̈| = I b ω² = 0.0251 N·m,
a quarter of the friction: at each reversal static friction can hold the joint, which is
what sign(q̇) = 0 in the feed-forward let it do.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from robodyn.api import load
from robodyn.calc.options import LoadOptions

from support import corpus_urdf

PENDULUM_INERTIA = 1.0 * 0.5**2 + 0.001
PENDULUM_FRICTION = 0.1


def _slow_sine(duration: float = 5.0, step: float = 0.01, b: float = 0.1, w: float = 1.0):
    """q_ref = b sin(ω t) sampled every `step`, and its closed form (q, q̇, q̈) at times."""
    t = np.arange(0.0, duration + step / 2, step)

    def at(time):
        time = np.asarray(time)[..., None]
        return b * np.sin(w * time), b * w * np.cos(w * time), -b * w * w * np.sin(w * time)

    q, qd, qdd = at(t)
    return {"t": t, "q": q, "qd": qd, "qdd": qdd}, at


def _tracking_error(friction: bool) -> tuple[float, object]:
    """max |q_ref − q| [rad] of computed torque (Kp 100) on the pendulum's slow sine."""
    robot = load("pendulum", friction=friction)
    reference, at = _slow_sine()
    result = robot.simulate(controller="computed-torque", reference=reference, kp=100)
    return float(np.abs(result.run.q - at(result.run.t)[0]).max()), result


def test_the_pendulum_reference_reverses_where_friction_could_hold_it():
    """The case is the one it claims: q̇_ref changes sign with |I q̈_ref| < friction."""
    _, at = _slow_sine()
    t = np.linspace(0, 5, 5001)
    qd, qdd = at(t)[1][:, 0], at(t)[2][:, 0]
    turns = np.flatnonzero(np.sign(qd[1:]) != np.sign(qd[:-1]))
    assert len(turns) >= 2
    assert (PENDULUM_INERTIA * np.abs(qdd[turns]) < PENDULUM_FRICTION / 2).all()


def test_computed_torque_tracks_through_reversals_with_coulomb_friction():
    """With friction the error stays within 10× the frictionless run's (integration error
    alone) and below 1e-9 rad; no row is held by stiction, no warning."""
    with_friction, result = _tracking_error(True)
    without, _ = _tracking_error(False)
    assert with_friction < 1e-9
    assert with_friction <= 10 * without
    assert not result.run.stuck.any()
    assert not any("stiction" in warning for warning in result.warnings)


def test_pd_gravity_sticking_at_a_reversal_is_warned():
    """pd-gravity has no friction feed-forward: static friction holds the pendulum at the
    reversals while the reference moves on, and the summary says so."""
    robot = load("pendulum")
    reference, _ = _slow_sine()
    result = robot.simulate(controller="pd-gravity", reference=reference, kp=5)
    assert result.run.stuck.any()
    warning = next(w for w in result.warnings if "static friction held" in w)
    assert "joint 'pivot'" in warning and "its reference moved" in warning


def _excited(tmp_path, urdf: str, duration: float) -> str:
    """An excitation trajectory of the robot (starting and ending at rest), as a file."""
    path = str(tmp_path / "traj.csv")
    load(urdf).excite(duration=duration, output=path)
    return path


def test_ur5_with_rotor_friction_tracks_an_excitation(tmp_path):
    """UR5 with 2 N·m of Coulomb friction per joint from --rotors, on an excitation that
    starts at rest: no joint stays stuck, the error stays below 1e-3 rad (0.02 rad when
    the feed-forward took friction as sign(q̇) = 0 at rest), and no effort limit is
    exceeded."""
    urdf = str(corpus_urdf("ur_description/urdf/ur5_robot.urdf"))
    rotors = tmp_path / "rotors.toml"
    joints = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
              "wrist_2_joint", "wrist_3_joint"]
    rotors.write_text("".join(f"[{name}]\narmature = 0.01\ndamping = 0.4\nfriction = 2.0\n"
                              for name in joints))
    reference = _excited(tmp_path, urdf, 2.0)
    robot = load(urdf, options=LoadOptions(rotors=str(rotors)))
    result = robot.simulate(controller="computed-torque", reference=reference, kp=400,
                            duration=2.0, dt=0.002)
    run = result.run
    assert np.abs(run.error).max() < 1e-3
    assert not run.stuck[1:-1].any()
    assert not result.info["limits_exceeded"]


def test_talos_gripper_breaks_away_with_its_reference(tmp_path):
    """Talos's left arm (1 N·m of URDF friction per joint) on an excitation from rest: the
    gripper no longer sticks (0.48 rad of error before), every error below 0.02 rad.
    The copy's effort limits are doubled: its gripper's friction equals its effort limit
    (and its shoulder holds the middle of its range at 97 % of its own), so on the URDF
    as it is excite holds the gripper still."""
    text = corpus_urdf("talos_data/robots/talos_left_arm.urdf").read_text()
    text = re.sub(r'effort="([0-9.eE+-]+)"', lambda m: f'effort="{2 * float(m.group(1))}"',
                  text)
    urdf = str(tmp_path / "talos_left_arm.urdf")
    Path(urdf).write_text(text)
    reference = _excited(tmp_path, urdf, 2.0)
    result = load(urdf).simulate(controller="computed-torque", reference=reference, kp=400,
                                 duration=2.0, dt=0.002)
    run = result.run
    assert np.abs(run.error).max() < 0.02
    assert run.stuck[1:].sum() < 0.02 * run.stuck[1:].size
    assert not any("static friction held" in warning for warning in result.warnings)


@pytest.mark.parametrize("controller", ["gravity", "none"])
def test_no_warning_where_nothing_was_meant_to_move(controller):
    """A pendulum held still by friction (gravity, or τ = 0 within its friction) is not
    warned about: no reference moved."""
    result = load("pendulum").simulate(q0=0.01, controller=controller, duration=0.2)
    assert result.run.stuck.all()
    assert not any("static friction held" in warning for warning in result.warnings)


def test_pd_gravity_held_short_of_its_target_is_noted():
    """Kp·e = 1 N·m/rad · 0.05 rad is half the pendulum's 0.1 N·m of friction: it never
    leaves q = 0, and the summary notes it ends held 0.05 rad from its target."""
    result = load("pendulum").simulate(q0=0.0, controller="pd-gravity", target=0.05, kp=1,
                                       duration=0.2)
    assert result.run.stuck.all() and (result.run.q == 0).all()
    assert any("ends held by static friction 0.05 rad from its target" in note
               for note in result.notes)
    assert not any("static friction held" in warning for warning in result.warnings)
