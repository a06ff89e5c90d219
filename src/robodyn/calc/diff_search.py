"""The searches of `robodyn diff`: each joint's worst |Δg| and the payload capacity.

Both are a screen and a few refinements. The screen evaluates g at many sampled poses in
one `pin.rneaInParallel` call per robot (q̇ = q̈ = 0, so the RNEA is g); the refinement
climbs from the best seeds only, inside the box of the joint ranges, with scipy's
L-BFGS-B on Pinocchio's analytic ∂g/∂q (scipy imported only when a climb runs). g is a
trigonometric polynomial of the joint angles, smooth and cheap, so a climb from the best
of a few thousand samples ends at least as high as the best of thousands of random poses
(tests/calc/test_diff.py holds it against 5,000 drawn independently).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from robodyn.changes.record import WorstDelta
from robodyn.checks.capacity import LEVER, Capacity, bounds
from robodyn.checks.sampling import joint_ranges
from robodyn.dynamics.batch import generalized_forces
from robodyn.dynamics.terms import gravity_torques
from robodyn.model import RobotModel

Array = NDArray[np.float64]
Objective = Callable[[Array], tuple[float, Array]]

ITERATIONS = 300  # steps of one climb, at most
STARTS = 1  # climbs per joint, from its best samples
CAPACITY_JOINTS = 3  # joints whose capacity bound is refined: the lowest sampled
#: A joint's |Δg| is relative to its largest old |g|, at least this share of the robot's
#: largest old |g| (a joint gravity does not load: rounding is no 100 % change).
RELATIVE_FLOOR = 1e-6
ROUNDING = 1e-12  # |Δg| below this share of the largest old |g|: the same torque


def gravity_batch(robot: RobotModel, poses: Array) -> Array:
    """g at many poses (S, n) of the user's joints [N·m] or [N]: one rneaInParallel call
    on one thread (q̇ = q̈ = 0, where the RNEA is g)."""
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    zeros = np.zeros((robot.model.nv, len(poses)))
    forces = generalized_forces(robot, robot.configurations(poses), zeros, zeros, threads=1)
    return robot.reduce(forces)


def gravity_and_derivative(robot: RobotModel, pose: Array) -> tuple[Array, Array]:
    """g(q) [N·m] or [N] of the user's joints and ∂g/∂q (n, n), from one call of
    Pinocchio's analytic derivatives (which leave g in `data.g`)."""
    q = robot.configuration(pose)
    derivative = np.asarray(pin.computeGeneralizedGravityDerivatives(robot.model, robot.data, q))
    return robot.reduce(np.array(robot.data.g)), robot.reduce_matrix(derivative)


def climb(function: Objective, start: Array, lower: Array, upper: Array,
          iterations: int = ITERATIONS) -> tuple[Array, float]:
    """The highest point found of a smooth function inside the box [lower, upper] from
    `start` (`function` gives its value and gradient): scipy's L-BFGS-B on its negative
    with the analytic gradient, at most `iterations` iterations. Returns the point and
    its value; never lower than the start's (a failed or non-finite search keeps it)."""
    from scipy.optimize import minimize  # heavy (~0.3 s): only when a climb is needed

    x0 = np.clip(np.asarray(start, dtype=float), lower, upper)
    with np.errstate(all="ignore"):  # a 1e308 limit overflows: such points are refused
        value0, _ = function(x0)
        box = list(zip(_open(lower), _open(upper), strict=True))
        result = minimize(_negated(function), x0, jac=True, method="L-BFGS-B", bounds=box,
                          options={"maxiter": iterations})
    x = np.clip(np.asarray(result.x, dtype=float), lower, upper)
    value = -float(result.fun)
    if not np.isfinite(value) or not value > value0:
        return x0, value0
    return x, value


def _negated(function: Objective) -> Objective:
    """−f and −∇f of `function`, non-finite values made +inf (refused by the search)."""
    def negative(x: Array) -> tuple[float, Array]:
        value, gradient = function(x)
        if not (np.isfinite(value) and np.all(np.isfinite(gradient))):
            return float("inf"), np.zeros(len(x))
        return -float(value), -np.asarray(gradient, dtype=float)
    return negative


def _open(bound: Array) -> list[float | None]:
    """A box side for scipy: a joint without a usable limit (±1e300 and beyond) is open."""
    return [None if not np.isfinite(b) or abs(b) >= 1e300 else float(b) for b in bound]


class Pairing(NamedTuple):
    """How a new pose places the old robot: matched joints alike, the rest held.

    Attributes:
        mapping: for each new joint, the index of its old counterpart (−1: a new joint).
        held: the old robot's pose of its joints the new one lacks [rad] or [m].
    """

    mapping: NDArray[np.int_]
    held: Array

    @property
    def matched(self) -> NDArray[np.int_]:
        """The new joints that have an old counterpart."""
        return np.flatnonzero(self.mapping >= 0)

    def old_poses(self, poses: Array) -> Array:
        """The old robot's poses (…, n_old) for new ones (…, n_new)."""
        poses = np.asarray(poses, dtype=float)
        out = np.broadcast_to(self.held, (*poses.shape[:-1], len(self.held))).copy()
        out[..., self.mapping[self.matched]] = poses[..., self.matched]
        return out

    def new_gradient(self, gradient: Array) -> Array:
        """A gradient by the old robot's joints (n_old,) as one by the new's (n_new,)."""
        out = np.zeros(len(self.mapping))
        out[self.matched] = gradient[self.mapping[self.matched]]
        return out


def worst_deltas(old: RobotModel, new: RobotModel, pairing: Pairing, poses: Array,
                 g_new: Array, g_old: Array) -> tuple[list[WorstDelta], int]:
    """Each matched new joint's largest |g_new − g_old| over the new joint ranges, and
    how many climbs found it: the screened poses (S, n_new) with their g of each robot,
    then a climb of s·Δg_j (s the sign of its best sample) from its STARTS best samples.
    Joints the change does not load (|Δg| within rounding everywhere) are 0, unclimbed."""
    lower, upper = joint_ranges(new)
    floor = RELATIVE_FLOOR * float(np.abs(g_old).max(initial=0.0))
    same = ROUNDING * float(np.abs(g_old).max(initial=0.0))
    worst: list[WorstDelta] = []
    climbs = 0
    for j in pairing.matched:
        i = int(pairing.mapping[j])
        deltas = g_new[:, j] - g_old[:, i]
        scale = max(float(np.abs(g_old[:, i]).max(initial=0.0)), floor)
        best = int(np.argmax(np.abs(deltas)))
        pose, value = poses[best], float(deltas[best])
        if abs(value) > same:
            for start in np.argsort(-np.abs(deltas), kind="stable")[:STARTS]:
                found = _climb_delta(old, new, pairing, int(j), i, poses[start], lower, upper)
                climbs += 1
                at = float(gravity_torques(new, found)[j]
                           - gravity_torques(old, pairing.old_poses(found))[i])
                if abs(at) > abs(value):
                    pose, value = found, at
        if abs(value) <= same:
            value = 0.0  # rounding of the same torque
        worst.append(WorstDelta(new.names[j], value, pose.tolist(),
                                abs(value) / scale if scale > 0 else None))
    return worst, climbs


def _climb_delta(old: RobotModel, new: RobotModel, pairing: Pairing, j: int, i: int,
                 start: Array, lower: Array, upper: Array) -> Array:
    """The pose a climb of s·(g_new,j − g_old,i) ends at, s the sign at `start`."""
    def delta(x: Array) -> tuple[float, Array]:
        gn, dn = gravity_and_derivative(new, x)
        go, do = gravity_and_derivative(old, pairing.old_poses(x))
        return float(gn[j] - go[i]), dn[j] - pairing.new_gradient(do[i])

    sign = 1.0 if delta(start)[0] >= 0 else -1.0

    def signed(x: Array) -> tuple[float, Array]:
        value, gradient = delta(x)
        return sign * value, sign * gradient

    return climb(signed, start, lower, upper)[0]


def least_capacity(bare: RobotModel, unit: RobotModel, limits: Array, poses: Array,
                   g0: Array, g1: Array, most: int = CAPACITY_JOINTS) -> Capacity | None:
    """The smallest payload capacity found [kg] (`checks.capacity`'s closed form per
    pose): the sampled poses (S, n) with g₀ and g₁ (the 1 kg payload's share), then a
    climb down each of the `most` joints' bounds whose samples are lowest, from their
    lowest sample. None when no joint the payload loads has a limit."""
    sampled = bounds(limits, g0, g1)
    per_pose = sampled.min(axis=1)
    if not np.isfinite(per_pose).any():
        return None
    per_joint = sampled.min(axis=0)
    best_pose, best = poses[int(np.argmin(per_pose))], float(per_pose.min())
    lower, upper = joint_ranges(bare)
    loaded = np.flatnonzero(np.isfinite(per_joint))
    chosen = loaded[np.argsort(per_joint[loaded], kind="stable")[:most]]
    for joint in chosen:
        start = poses[int(np.argmin(sampled[:, joint]))]
        pose = climb(_lowering(bare, unit, limits, int(joint)), start, lower, upper)[0]
        found = _bounds_at(bare, unit, limits, pose)
        per_joint = np.minimum(per_joint, found)
        if found.min() < best:
            best_pose, best = pose, float(found.min())
    final = _bounds_at(bare, unit, limits, best_pose)
    method = (f"{len(poses)} sampled poses + a projected gradient descent of the "
              f"{len(chosen)} lowest joints' bounds from their lowest sample")
    return Capacity(max(best, 0.0), int(np.argmin(final)), np.array(best_pose, dtype=float),
                    np.maximum(per_joint, 0.0), max(float(per_pose.min()), 0.0), method)


def _bounds_at(bare: RobotModel, unit: RobotModel, limits: Array, pose: Array) -> Array:
    """Each joint's bound [kg] at one pose."""
    g0 = gravity_torques(bare, pose)
    return bounds(limits, g0, gravity_torques(unit, pose) - g0)


def _lowering(bare: RobotModel, unit: RobotModel, limits: Array, joint: int) -> Objective:
    """−b of one joint's bound b = (L − s g₀ⱼ)/|g₁ⱼ| (s = sign g₁ⱼ) [kg] and its
    gradient, −∇b = s (∇g₀ⱼ + b ∇g₁ⱼ)/|g₁ⱼ|; −inf where the payload does not load it."""
    def value(x: Array) -> tuple[float, Array]:
        g0, d0 = gravity_and_derivative(bare, x)
        gu, du = gravity_and_derivative(unit, x)
        g1, d1 = gu[joint] - g0[joint], du[joint] - d0[joint]
        if abs(g1) <= LEVER:
            return -np.inf, np.zeros(len(x))
        sign = np.sign(g1)
        with np.errstate(all="ignore"):  # a huge or subnormal limit: inf or 0
            bound = (limits[joint] - sign * g0[joint]) / abs(g1)
            gradient = sign * (d0[joint] + bound * d1) / abs(g1)
        return -float(bound), gradient

    return value
