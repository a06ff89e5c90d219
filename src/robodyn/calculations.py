"""One function per calculation command: run the dynamics and describe the result.

Each takes SI values (already parsed) and returns a `Result` for the renderers.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from robodyn import units
from robodyn.dynamics import (
    Wrench,
    forward_dynamics,
    gravity_torques,
    inverse_dynamics,
    inverse_dynamics_batch,
    solve_forward,
    wrench_torques,
)
from robodyn.model import RobotModel
from robodyn.results import Result, column
from robodyn.trajectory import Trajectory, summarize


@dataclass(frozen=True)
class Loads:
    """What acts on the robot besides its own dynamics.

    Attributes:
        wrench: a wrench the robot exerts at a frame, or None.
        friction: whether the URDF's damping and Coulomb friction apply.
    """

    wrench: Wrench | None = None
    friction: bool = True


def _kinds(robot: RobotModel, quantity: str) -> list[units.Kind]:
    from robodyn.vectors import JOINT_QUANTITY_KINDS

    return [JOINT_QUANTITY_KINDS[quantity][int(p)] for p in robot.prismatic]


def _info(robot: RobotModel, loads: Loads) -> dict:
    """Facts every calculation states: gravity, payload frame, wrench and its convention."""
    info: dict = {"gravity_vector": [float(v) for v in robot.model.gravity.linear]}
    if robot.payload_frame is not None:
        info["payload_frame"] = robot.payload_frame
    if loads.wrench is not None:
        w = loads.wrench
        info["wrench"] = {
            "frame": w.frame,
            "reference": w.reference,
            "force": [float(v) for v in w.force],
            "moment": [float(v) for v in w.moment],
            "convention": "exerted by the robot on its environment; tau includes J^T F",
        }
    info["friction_model"] = ("damping*qd + friction*sign(qd) from URDF <dynamics>"
                              if loads.friction else "off")
    return info


def inverse(robot: RobotModel, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
            loads: Loads, *, terms: bool = False, matrices: bool = False) -> Result:
    """τ for one state; with `terms`, each term of the equation; with `matrices`, M and C."""
    parts = inverse_dynamics(robot, q, qd, qdd, wrench=loads.wrench, friction=loads.friction)
    kinds = _kinds(robot, "tau")
    columns = [column("tau", "τ", parts.tau, kinds)]
    if terms:
        columns += [
            column("inertial", "M q̈", parts.inertial, kinds),
            column("coriolis", "C q̇", parts.coriolis, kinds),
            column("gravity", "g", parts.gravity, kinds),
            column("external", "Jᵀ F_ext", parts.external, kinds),
            column("friction", "τ_f", parts.friction, kinds),
        ]
    result = Result("inverse", robot.description.name, robot.names, columns, _info(robot, loads))
    if matrices:
        result.matrices["mass_matrix"] = ("M(q) [SI]", parts.mass_matrix)
        result.matrices["coriolis_matrix"] = ("C(q, q̇) [SI]", parts.coriolis_matrix)
    return result


def forward(robot: RobotModel, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
            loads: Loads) -> Result:
    """q̈ for one state and applied torques (Pinocchio's ABA)."""
    qdd = forward_dynamics(robot, q, qd, tau, wrench=loads.wrench, friction=loads.friction)
    result = Result("forward", robot.description.name, robot.names,
                    [column("qdd", "q̈", qdd, _kinds(robot, "qdd"))], _info(robot, loads))
    if loads.friction:
        result.notes.append("Coulomb friction uses sign(q̇): none on a joint at rest")
    return result


def gravity(robot: RobotModel, q: np.ndarray, loads: Loads,
            unloaded: RobotModel | None = None) -> Result:
    """g(q) (plus Jᵀ F of a wrench); with `unloaded`, also without the payload."""
    tau = gravity_torques(robot, q)
    if loads.wrench is not None:
        tau = tau + wrench_torques(robot, q, loads.wrench)
    kinds = _kinds(robot, "tau")
    columns = [column("tau", "τ", tau, kinds)]
    if unloaded is not None:
        bare = gravity_torques(unloaded, q)
        if loads.wrench is not None:
            bare = bare + wrench_torques(unloaded, q, loads.wrench)
        columns = [column("tau", "τ with payload", tau, kinds),
                   column("tau_without_payload", "τ without payload", bare, kinds),
                   column("payload_delta", "Δ payload", tau - bare, kinds)]
    info = _info(robot, loads)
    del info["friction_model"]  # a static pose feels no friction
    return Result("gravity", robot.description.name, robot.names, columns, info)


def wrench(robot: RobotModel, q: np.ndarray, applied: Wrench,
           unloaded: RobotModel | None = None) -> Result:
    """Jᵀ F: the joint torques that balance a wrench the robot exerts at a frame.

    With `unloaded` (the robot without the payload `robot` carries), also the torques
    that carry the payload's weight, so τ = Jᵀ F + Δg_payload (the robot's own weight
    excluded).
    """
    kinds = _kinds(robot, "tau")
    balance = wrench_torques(robot, q, applied)
    info = _info(robot, Loads(wrench=applied))
    del info["friction_model"]
    if unloaded is None:
        del info["gravity_vector"]
        columns = [column("tau", "τ = Jᵀ F", balance, kinds)]
    else:
        carry = gravity_torques(robot, q) - gravity_torques(unloaded, q)
        columns = [column("tau", "τ = Jᵀ F + payload", balance + carry, kinds),
                   column("wrench_torque", "Jᵀ F", balance, kinds),
                   column("payload_torque", "payload weight", carry, kinds)]
    return Result("wrench", robot.description.name, robot.names, columns, info)


def textbook_forward(mass_matrix: np.ndarray, bias: np.ndarray, gravity_torque: np.ndarray,
                     tau: np.ndarray, external: np.ndarray | None) -> Result:
    """q̈ of M q̈ = τ − c − g − τ_ext for numbers given by hand (no URDF)."""
    qdd = solve_forward(mass_matrix, bias, gravity_torque, tau, external)
    names = [f"joint {i + 1}" for i in range(len(qdd))]
    result = Result("forward", "(hand-entered M, c, g)", names,
                    [column("qdd", "q̈", qdd, [units.ANGULAR_ACCELERATION] * len(qdd))],
                    {"equation": "M qdd = tau - c - g - tau_ext (Cholesky solve)"})
    result.notes.append("units: M [kg·m²], c, g, τ [N·m] give q̈ [rad/s²] "
                        "(any consistent set works)")
    return result


def inverse_trajectory(
    robot: RobotModel,
    trajectory: Trajectory,
    loads: Loads,
    progress: Callable[[int], None] | None = None,
    chunk: int = 20_000,
) -> tuple[np.ndarray, Result]:
    """τ(t) for every sample (Pinocchio's rneaInParallel) and its per-joint summary.

    Args:
        robot: the model.
        trajectory: the states.
        loads: friction on or off (a wrench is not supported over a trajectory).
        progress: called with the number of samples done after each chunk, or None to
            compute all samples in one batch.
        chunk: samples per batch when reporting progress.

    Returns:
        τ of shape (N, n_joints) and the summary.
    """
    count = len(trajectory.t)
    step = chunk if progress is not None else max(count, 1)
    tau = np.empty((count, len(robot.joints)))
    threads = max(1, min(os.cpu_count() or 1, 8))
    for start in range(0, count, step):
        stop = min(count, start + step)
        tau[start:stop] = inverse_dynamics_batch(
            robot, trajectory.q[start:stop], trajectory.qd[start:stop],
            trajectory.qdd[start:stop], friction=loads.friction, threads=threads)
        if progress is not None:
            progress(stop - start)
    summary = summarize(robot, trajectory, tau)
    summary.info.update(_info(robot, loads))
    return tau, summary
