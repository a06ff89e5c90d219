"""The floating base and the contacts of a simulated run, summarised.

The base: where it and the centre of mass started and ended, and how far the base turned.
Per contact: the peak and least normal force (along the ground's normal, world +z unless
the contact gives its own: never −gravity, which a tilted gravity turns off the ground),
whether it pulled (a negative normal force: the simulated contacts are bilateral, a real
foot would have lifted), the peak friction ratio |f_t| / f_n over the rows where it
pushes, against μ, and how far its frame drifted from where it was held at t = 0 (the
constraint is on accelerations, so integration error moves it). Totals: the least and
largest sum of normal forces, beside the weight m·|g|.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from robodyn.dynamics.contacts import normals
from robodyn.dynamics.simulation.loop import Run
from robodyn.model import RobotModel
from robodyn.results import Result

PULL = 1e-9  # a normal force below −PULL·max(1, weight) [N] counts as pulling


def _frames(robot: RobotModel, run: Run
            ) -> tuple[np.ndarray, list[np.ndarray], list[list[np.ndarray]]]:
    """The CoM at the first and last rows (2, 3) and, per contact, its frame's positions
    (N, 3) and rotations in every row (the frames' kinematics only where there are
    contacts)."""
    assert run.base is not None
    model, data = robot.model, robot.data
    com = np.array([pin.centerOfMass(model, data, robot.configuration(run.q[k], run.base[k]))
                    for k in (0, -1)])
    ids = [robot.frame_id(c.frame, "--contact") for c in run.contacts]
    places = [np.empty((len(run.t), 3)) for _ in ids]
    turns: list[list[np.ndarray]] = [[] for _ in ids]
    if not ids:
        return com, places, turns
    for k in range(len(run.t)):
        pin.framesForwardKinematics(model, data, robot.configuration(run.q[k], run.base[k]))
        for i, frame in enumerate(ids):
            places[i][k] = data.oMf[frame].translation
            turns[i].append(data.oMf[frame].rotation.copy())
    return com, places, turns


def _angle(first: np.ndarray, second: np.ndarray) -> float:
    """The angle [rad] of the rotation between two rotation matrices."""
    cosine = (np.trace(first.T @ second) - 1) / 2
    return float(np.arccos(np.clip(cosine, -1.0, 1.0)))


def _base_quaternion_angle(start: np.ndarray, end: np.ndarray) -> float:
    """The angle [rad] between two unit quaternions (x y z w)."""
    dot = abs(float(np.dot(start, end)))
    return float(2 * np.arccos(min(1.0, dot)))


def describe_run(robot: RobotModel, run: Run, result: Result,
                 friction_coefficient: float) -> None:
    """Put the base and contact facts into the summary: info (JSON, SI), notes and
    warnings (with units)."""
    assert run.base is not None
    com, places, turns = _frames(robot, run)
    mass = float(pin.computeTotalMass(robot.model))
    weight = mass * float(np.linalg.norm(robot.model.gravity.linear))
    base = {"frame": robot.base_frame, "axes": "world",
            "position_start": [float(v) for v in run.base[0, :3]],
            "position_end": [float(v) for v in run.base[-1, :3]],
            "rotation": _base_quaternion_angle(run.base[0, 3:], run.base[-1, 3:]),
            "com_start": [float(v) for v in com[0]], "com_end": [float(v) for v in com[-1]],
            "total_mass": mass,
            "units": {"position": "m", "rotation": "rad", "com": "m", "total_mass": "kg"}}
    result.info["floating_base"] = base
    moved = np.linalg.norm(com[-1] - com[0])
    result.notes.append(
        f"floating base {robot.base_frame}: from {_triple(run.base[0, :3])} to "
        f"{_triple(run.base[-1, :3])} m, turned {base['rotation']:.4g} rad; centre of mass "
        f"moved {moved:.4g} m (mass {mass:.6g} kg)")
    if run.contacts:
        _contacts(robot, run, result, places, turns, weight, friction_coefficient)


def _triple(values: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in values) + ")"


def _contacts(robot: RobotModel, run: Run, result: Result, places: list[np.ndarray],
              turns: list[list[np.ndarray]], weight: float, mu: float) -> None:
    """The per-contact numbers, their sum against the weight, and the warnings."""
    assert run.forces is not None and run.base is not None
    axes = normals(robot, robot.configuration(run.q[0], run.base[0]), run.contacts)
    records, sums, start = [], [], 0
    for contact, place, turn, up in zip(run.contacts, places, turns, axes, strict=True):
        force = run.forces[:, start:start + 3]
        start += contact.size
        normal = force @ up
        sums.append(normal)
        tangential = np.linalg.norm(force - normal[:, None] * up, axis=1)
        pushing = normal > PULL * max(1.0, weight)
        ratio = float((tangential[pushing] / normal[pushing]).max()) if pushing.any() else None
        pulling = normal < -PULL * max(1.0, weight)
        pulled = bool(pulling.any())
        drift = float(np.linalg.norm(place - place[0], axis=1).max())
        record: dict[str, Any] = {
            "frame": contact.frame, "kind": contact.kind, "normal": [float(v) for v in up],
            "peak_normal_force": float(normal.max()), "min_normal_force": float(normal.min()),
            "pulled": pulled, "peak_friction_ratio": ratio,
            "slipped": ratio is not None and ratio > mu, "drift": drift}
        if contact.kind == "6d":
            record["rotation_drift"] = max(_angle(turn[0], r) for r in turn)
        records.append(record)
        result.notes.append(
            f"contact {contact.frame} ({contact.kind}): normal force {normal.min():.6g} … "
            f"{normal.max():.6g} N, peak friction ratio "
            f"{'—' if ratio is None else f'{ratio:.3g}'} (μ = {mu:g}), frame drift "
            f"{drift:.3g} m")
        _warn(result, contact.frame, normal,
              float(run.t[int(np.argmax(pulling))]) if pulled else None, ratio, mu)
    total = np.sum(sums, axis=0)
    result.info["contact_forces"] = {
        "axes": "world", "on": "the robot", "friction_coefficient": mu,
        "weight": weight, "normal_force_sum": [float(total.min()), float(total.max())],
        "contacts": records,
        "units": {"force": "N", "weight": "N", "drift": "m", "rotation_drift": "rad",
                  "friction_ratio": "1"}}
    result.notes.append(f"contact normal forces sum to {total.min():.9g} … {total.max():.9g} N "
                        f"(weight m·|g| = {weight:.9g} N)")


def _warn(result: Result, frame: str, normal: np.ndarray, first: float | None,
          ratio: float | None, mu: float) -> None:
    """A warning for a contact that pulled (first at t = `first` [s]) or would slip."""
    if first is not None:
        result.warnings.append(
            f"contact '{frame}' pulls on the robot (normal force down to {normal.min():.4g} N, "
            f"first at t = {first:g} s): the simulated contacts are bilateral; a real one "
            "would have lifted off")
    if ratio is not None and ratio > mu:
        result.warnings.append(f"contact '{frame}' would slip: peak friction ratio "
                               f"{ratio:.3g} above μ = {mu:g}")
