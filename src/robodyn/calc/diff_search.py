"""The search of `robodyn diff`: each joint's worst |Δg| (the payload capacity is
`check`'s own search, `checks.capacity`), on each robot's joints in Pinocchio's order
(`canonical`: a reordered file gives the same numbers).

It is a screen and a few refinements. The screen evaluates g at many sampled poses in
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
from robodyn.checks.sampling import joint_ranges
from robodyn.dynamics.batch import generalized_forces
from robodyn.dynamics.terms import gravity_torques
from robodyn.model import RobotModel

Array = NDArray[np.float64]
Objective = Callable[[Array], tuple[float, Array]]

ITERATIONS = 300  # steps of one climb, at most
STARTS = 1  # climbs per joint, from its best samples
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


class Canonical(NamedTuple):
    """A robot with its joints in Pinocchio's order (its tree's, depth first with each
    link's children by joint name: the same for a file and its reordered copy), so
    sampled poses, searches and matrices are the same numbers whatever the file's order.

    Attributes:
        robot: the view (the same Pinocchio model and data, joints reordered).
        order: for each joint of the view, its index in the user's (file) order.
    """

    robot: RobotModel
    order: NDArray[np.int_]

    def user(self, values: Array) -> Array:
        """Values (…, n) by the view's joints as values by the user's joints."""
        values = np.asarray(values, dtype=float)
        out = np.empty_like(values)
        out[..., self.order] = values
        return out


def canonical(robot: RobotModel) -> Canonical:
    """The robot with its joints in Pinocchio's order (`Canonical`); itself when the
    file's order is already that."""
    order = np.argsort([joint.idx_v for joint in robot.joints], kind="stable")
    if np.array_equal(order, np.arange(len(order))):
        return Canonical(robot, order)
    place = np.empty(len(order), dtype=int)
    place[order] = np.arange(len(order))
    joints = tuple(robot.joints[i]._replace(position=k) for k, i in enumerate(order))
    mimics = tuple(m._replace(driver=int(place[m.driver])) if m.driver is not None else m
                   for m in robot.mimics)
    view = RobotModel(robot.description, robot.model, robot.data, joints, mimics,
                      robot.payload_frame, list(robot.notes), robot.base, robot.base_frame)
    return Canonical(view, order)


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
