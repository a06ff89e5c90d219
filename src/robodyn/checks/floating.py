"""Floating-base diagnostics: the whole body's mass and CoM, and the stance's balance.

With `--base floating` the top-left blocks of the whole-body mass matrix are the robot's
mass and the moment of its centre of mass, M[:3, :3] = m I and M[:3, 3:6] = −m [c]×
(base axes, c from the base origin): D012 checks them against Pinocchio's total mass and
centre of mass and reports both. With `--contact` frames, D013 judges the stance (an SRDF
`--stance`, else every joint at 0): whether some contact forces inside every friction cone
(about the ground's normal, at μ) hold it, the least μ that would, and whether a joint
needs more than its effort limit.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin

from robodyn.checks.context import Target
from robodyn.description.stance import read_stance
from robodyn.dynamics.base import BaseState, rotation
from robodyn.dynamics.contacts import Contact
from robodyn.dynamics.terms import inverse_dynamics
from robodyn.findings import Finding, Severity
from robodyn.model import symmetric
from robodyn.results import format_number

EXACT = 1e-9


def check_floating(target: Target) -> Iterator[Finding]:
    """D012 and D013 for a floating-base model."""
    robot = target.robot
    if robot is None or not robot.floating:
        return
    positions, pose = _stance(target)
    yield from _mass_and_centre(target, robot.configuration(positions, pose))
    if target.options.contacts:
        yield from _balance(target, positions, pose)


def _stance(target: Target) -> tuple[np.ndarray, np.ndarray | None]:
    """The stance's joint positions and base pose."""
    assert target.robot is not None
    positions = np.zeros(len(target.robot.joints))
    if target.options.srdf is None:
        return positions, None
    stance = read_stance(target.options.srdf, target.options.stance)
    for i, name in enumerate(target.robot.names):
        positions[i] = stance.joints.get(name, 0.0)
    return positions, stance.base


def _mass_and_centre(target: Target, q: np.ndarray) -> Iterator[Finding]:
    """D012: m and c from the mass matrix's base block against Pinocchio's own."""
    robot = target.robot
    assert robot is not None
    model, data = robot.model, robot.data
    M = symmetric(pin.crba(model, data, q))
    mass = float(pin.computeTotalMass(model))
    com = np.array(pin.centerOfMass(model, data, q))
    from_matrix = float(np.trace(M[:3, :3]) / 3)
    skew = -M[:3, 3:6] / max(from_matrix, 1e-300)
    local_com = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    world_com = q[:3] + rotation(q[:7]) @ local_com
    error = max(abs(from_matrix - mass) / max(mass, 1e-12),
                float(np.abs(world_com - com).max()) / max(1.0, float(np.abs(com).max())),
                float(np.abs(M[:3, :3] - mass * np.eye(3)).max()) / max(mass, 1e-12))
    target.evidence["floating"] = {"total_mass": mass, "com": com, "identity_error": error}
    shown = ", ".join(f"{v:.4g}" for v in com)
    if error > EXACT:
        yield target.finding("D012", None, f"the whole-body mass matrix gives mass "
                             f"{from_matrix:.6g} kg and CoM {world_com} but Pinocchio "
                             f"{mass:.6g} kg and ({shown}) m (off by {error:.3g})",
                             "report it: the floating-base identities hold on any model",
                             severity=Severity.ERROR)
        return
    yield target.finding("D012", None, f"floating base '{robot.base_frame}': the robot weighs "
                         f"{mass:.6g} kg with its centre of mass at ({shown}) m (world) in "
                         f"the stance; the mass matrix agrees to {error:.1g}")


def _balance(target: Target, positions: np.ndarray, pose: np.ndarray | None
             ) -> Iterator[Finding]:
    """D013: the contacts hold the stance with push-only forces, within μ and the limits."""
    options, robot = target.options, target.robot
    assert robot is not None
    contacts = [Contact.parse(text) for text in options.contacts]
    for contact in contacts:
        robot.frame_id(contact.frame, "--contact")
    zero = np.zeros(len(robot.joints))
    mu = options.friction_coefficient
    parts = inverse_dynamics(robot, positions, zero, zero, friction=False,
                             base=BaseState.at_rest(pose), contacts=contacts,
                             friction_coefficient=mu)
    held = parts.balance
    assert held is not None
    target.evidence["stance"] = {"positions": positions, "tau": parts.tau, "balance": held}
    least = held.least_friction
    if not held.held:
        slips = least is not None and np.isfinite(least)
        yield target.finding("D013", None, f"the stance is not held on {len(contacts)} "
                             f"contacts: {held.reason}",
                             f"raise μ to {least:.4g} if the ground allows" if slips else
                             "check the contact frames and the stance (--srdf/--stance), or "
                             "use 6d contacts for flat feet",
                             severity=Severity.WARNING if slips else Severity.ERROR)
        return
    problems = []
    for tau, joint in zip(parts.tau, robot.joints, strict=True):
        if joint.effort is not None and 0 < joint.effort < abs(tau):
            problems.append(f"joint '{joint.name}' needs {abs(tau):.4g}, above its effort "
                            f"limit {format_number(joint.effort)}")
    for problem in problems:
        yield target.finding("D013", None, f"in the stance, {problem}",
                             "raise the joint's effort limit if its motor allows")
    if not problems:
        weight = float(np.sum([f.normal_force for f in held.forces]))
        forces = ", ".join(f"{f.contact.frame} {f.normal_force:.4g} N" for f in held.forces)
        need = "" if least is None else f"; it needs μ ≥ {least:.4g} (μ = {mu:g})"
        yield target.finding("D013", None, f"the stance is held: normal forces {forces} "
                             f"({weight:.6g} N in all, minimum-norm){need}",
                             severity=Severity.INFO)
