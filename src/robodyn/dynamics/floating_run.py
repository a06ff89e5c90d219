"""A floating-base robot over a run: the base's motion from its poses, the wrench the
environment must apply to the base, or the contacts' forces that carry it.

The base's twist and acceleration come from the derivatives of its pose columns
(`runs.windows.Chunk.base_rate`, `base_rate2`): ṗ and p̈ directly, ω = 2 vec(q̇ ⊗ q̄) and
ω̇ = 2 vec(q̈ ⊗ q̄) of the quaternion's, then Pinocchio's free-flyer v and a as
`dynamics.base` converts one state. With contacts, each row is balanced as `inverse
--contact` balances one state (minimum-norm forces, `dynamics.contacts.balance`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from robodyn.dynamics.base import rotations, world_rates
from robodyn.dynamics.batch import generalized_forces
from robodyn.dynamics.contacts import Contact, balance, contact_motion
from robodyn.model import IDENTITY_POSE, RobotModel
from robodyn.runs.windows import Chunk


def whole_body_states(robot: RobotModel, chunk: Chunk
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Pinocchio's q (nq, N), v and a (nv, N) of a chunk's rows, base included, and the
    base rotations (N, 3, 3)."""
    pose = chunk.base
    if pose is None:
        pose = np.broadcast_to(np.asarray(IDENTITY_POSE), (len(chunk.t), 7))
    q = robot.configurations(chunk.q, pose)
    v = robot.expand(chunk.qd).T
    a = robot.expand(chunk.qdd).T
    R = rotations(pose[:, 3:])
    if chunk.base is not None:
        rate, rate2 = chunk.base_rate, chunk.base_rate2
        assert rate is not None and rate2 is not None
        omega, omega_rate = world_rates(pose[:, 3:], rate[:, 3:], rate2[:, 3:])
        v_lin = np.einsum("nji,nj->ni", R, rate[:, :3])  # Rᵀ ṗ
        v_ang = np.einsum("nji,nj->ni", R, omega)
        a_lin = np.einsum("nji,nj->ni", R, rate2[:, :3]) - np.cross(v_ang, v_lin)
        a_ang = np.einsum("nji,nj->ni", R, omega_rate)
        v[:6] = np.column_stack([v_lin, v_ang]).T
        a[:6] = np.column_stack([a_lin, a_ang]).T
    return q, v, a, R


def base_wrenches(local: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The base rows of generalized forces (N, 6), base axes, as world-axes wrenches
    (force, moment about the base origin)."""
    return np.column_stack([np.einsum("nij,nj->ni", R, local[:, :3]),
                            np.einsum("nij,nj->ni", R, local[:, 3:6])])


@dataclass
class ContactTally:
    """The contacts' forces over a run, accumulated chunk by chunk.

    Attributes:
        contacts: the contacts, in order.
        min_normal, peak_normal: per contact [N] (along its ground normal); peak_ratio:
            the largest |f_t| / f_n of the minimum-norm forces.
        unheld: rows whose pose no distribution inside the friction cones holds;
            first_unheld: the time of the first [s], or None.
        peak_speed, peak_acceleration: per contact, the largest |J q̇| [m/s] and
            |J q̈ + J̇ q̇| [m/s²] of its frame origin (a held contact's are 0).
        moved: rows in which the run moves a contact frame; first_moved: the first's time.
        rows: rows balanced.
    """

    contacts: list[Contact]
    min_normal: np.ndarray = field(init=False)
    peak_normal: np.ndarray = field(init=False)
    peak_ratio: np.ndarray = field(init=False)
    peak_speed: np.ndarray = field(init=False)
    peak_acceleration: np.ndarray = field(init=False)
    unheld: int = 0
    first_unheld: float | None = None
    moved: int = 0
    first_moved: float | None = None
    rows: int = 0

    def __post_init__(self) -> None:
        n = len(self.contacts)
        self.min_normal = np.full(n, np.inf)
        self.peak_normal = np.full(n, -np.inf)
        self.peak_ratio = np.zeros(n)
        self.peak_speed = np.zeros(n)
        self.peak_acceleration = np.zeros(n)

    def record(self) -> list[dict[str, object]]:
        """Per contact: frame, kind, min and peak normal force [N], peak friction ratio,
        the peak speed [m/s] and acceleration [m/s²] of its frame."""
        return [{"frame": c.frame, "kind": c.kind, "min_normal_force": float(low),
                 "peak_normal_force": float(high), "peak_friction_ratio": float(ratio),
                 "peak_speed": float(speed), "peak_acceleration": float(accel)}
                for c, low, high, ratio, speed, accel in zip(
                    self.contacts, self.min_normal, self.peak_normal, self.peak_ratio,
                    self.peak_speed, self.peak_acceleration, strict=True)]

    def see_motion(self, robot: RobotModel, time: float, q: np.ndarray, v: np.ndarray,
                   a: np.ndarray, data: object) -> None:
        """One row's contact frame velocities and accelerations into the peaks."""
        moving = contact_motion(robot, q, v, a, self.contacts, data)
        for k, item in enumerate(moving):
            self.peak_speed[k] = max(self.peak_speed[k], float(np.linalg.norm(item.velocity[:3])))
            self.peak_acceleration[k] = max(self.peak_acceleration[k],
                                            float(np.linalg.norm(item.acceleration[:3])))
        if any(item.violated for item in moving):
            self.moved += 1
            if self.first_moved is None:
                self.first_moved = time


def balanced(robot: RobotModel, t: np.ndarray, q: np.ndarray, tau_full: np.ndarray,
             tally: ContactTally, friction_coefficient: float = 0.5,
             rates: tuple[np.ndarray, np.ndarray] | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
    """Each row balanced by the contacts: the generalized forces left for the joints
    (N, nv) and the contact forces (N, 3 per contact), world axes, on the robot; a row is
    unheld when no distribution inside the friction cones at μ balances it. With `rates`
    (Pinocchio's v and a, (nv, N)), how each row moves the contact frames is tallied."""
    remaining = np.empty_like(tau_full)
    forces = np.empty((len(t), 3 * len(tally.contacts)))
    data = robot.model.createData()
    for row in range(len(t)):
        if rates is not None:
            tally.see_motion(robot, float(t[row]), q[:, row], rates[0][:, row],
                             rates[1][:, row], data)
        held = balance(robot, q[:, row], tau_full[row], tally.contacts,
                       friction_coefficient, detail=False)
        remaining[row] = held.joint_forces
        for k, force in enumerate(held.forces):
            forces[row, 3 * k:3 * k + 3] = force.force
            tally.min_normal[k] = min(tally.min_normal[k], force.normal_force)
            tally.peak_normal[k] = max(tally.peak_normal[k], force.normal_force)
            if np.isfinite(force.friction_ratio):  # a contact that pulls is unheld
                tally.peak_ratio[k] = max(tally.peak_ratio[k], force.friction_ratio)
        if not held.held:
            tally.unheld += 1
            if tally.first_unheld is None:
                tally.first_unheld = float(t[row])
    tally.rows += len(t)
    return remaining, forces


class FloatingRun:
    """A floating robot's whole body over a run, chunk by chunk: the joint torques, and
    the base wrench (no contacts) or the contact forces per row, with their summary.

    Args:
        robot: a floating-base model.
        contacts: the contacts that carry it, or none (the environment holds the base).
        friction_coefficient: μ the contacts' friction ratios are judged against.
    """

    def __init__(self, robot: RobotModel, contacts: list[Contact],
                 friction_coefficient: float = 0.5) -> None:
        self.robot = robot
        self.contacts = contacts
        self.friction_coefficient = friction_coefficient
        self.tally = ContactTally(contacts) if contacts else None
        self.peak = np.zeros(2)  # |force| [N], |moment| [N·m] of the base wrench
        self.peak_time = np.zeros(2)
        self.squares = np.zeros(2)
        self.rows = 0

    @property
    def columns(self) -> list[str]:
        """The names of the per-row columns `add` returns."""
        if self.tally is None:
            return [f"base_{part}{axis}" for part in "fm" for axis in "xyz"]
        return [f"f_{c.frame}_{axis}" for c in self.tally.contacts for axis in "xyz"]

    def add(self, chunk: Chunk, threads: int, pool: object) -> tuple[np.ndarray, np.ndarray]:
        """A chunk's rigid-body joint torques (N, n) and its per-row columns."""
        q, v, a, R = whole_body_states(self.robot, chunk)
        full = generalized_forces(self.robot, q, v, a, threads, pool)
        t = chunk.t
        if self.tally is not None:
            remaining, forces = balanced(self.robot, t, q, full, self.tally,
                                         self.friction_coefficient, (v, a))
            return self.robot.reduce(remaining), forces
        wrench = base_wrenches(full[:, :6], R)
        for k, part in enumerate((wrench[:, :3], wrench[:, 3:])):
            size = np.linalg.norm(part, axis=1)
            row = int(size.argmax())
            if size[row] > self.peak[k]:
                self.peak[k], self.peak_time[k] = size[row], t[row]
            self.squares[k] += float(size @ size)
        self.rows += len(t)
        return self.robot.reduce(full), wrench

    def describe(self, info: dict[str, object], warnings: list[str]) -> None:
        """The base's or the contacts' summary into a result's info (and warnings)."""
        info["total_mass"] = float(pin.computeTotalMass(self.robot.model))
        if self.tally is None:
            rms = np.sqrt(self.squares / max(self.rows, 1))
            info["base"] = {"frame": self.robot.base_frame, "axes": "world",
                            "point": "base origin", "peak_force": float(self.peak[0]),
                            "peak_force_time": float(self.peak_time[0]),
                            "peak_moment": float(self.peak[1]),
                            "peak_moment_time": float(self.peak_time[1]),
                            "rms_force": float(rms[0]), "rms_moment": float(rms[1])}
            return
        tally = self.tally
        info["contacts"] = tally.record()
        info["held"] = tally.unheld == 0
        info["friction_coefficient"] = self.friction_coefficient
        for contact, ratio in zip(tally.contacts, tally.peak_ratio, strict=True):
            if ratio > self.friction_coefficient:
                warnings.append(f"contact '{contact.frame}': the minimum-norm force's friction "
                                f"ratio reaches {ratio:.3g}, above μ = "
                                f"{self.friction_coefficient:g} (the rows it holds have other "
                                "forces inside every cone)")
        if tally.moved:
            warnings.append(f"the run moves a contact frame in {tally.moved} of {tally.rows} "
                            f"samples (first at t = {tally.first_moved:g} s; peak speed "
                            f"{tally.peak_speed.max():.3g} m/s, acceleration "
                            f"{tally.peak_acceleration.max():.3g} m/s²): the contacts are "
                            "violated, so their forces are those of a different motion")
        info["contacts_moved"] = tally.moved
        if tally.unheld:
            warnings.append(f"the contacts cannot hold the robot in {tally.unheld} of "
                            f"{tally.rows} samples (first at t = {tally.first_unheld:g} s): "
                            "no forces inside the friction cones balance the base (a contact "
                            "would slip or must pull, or the robot tips)")
