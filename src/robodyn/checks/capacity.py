"""Payload capacity: the worst case over the joint ranges, searched, not only sampled.

Holding torque is affine in the payload mass, g(q, m) = g₀(q) + m g₁(q), so at one pose
the largest mass every joint can hold is closed form:

    capacity(q) = min_j (limit_j − sign(g₁ⱼ) g₀ⱼ) / |g₁ⱼ|   (0 where |g₀ⱼ| > limit_j)

The capacity of the robot is its minimum over the joint ranges. A sample of poses only
bounds it from above (on panda with 3 kg at its TCP: 4.04 kg over 16 poses, 3.4 kg over
1000, 3.28–3.30 kg over 20 000), so each joint's own bound, a smooth function of q, is
descended inside the joint ranges from the samples where it is lowest (scipy's
L-BFGS-B with bounds, on Pinocchio's analytic ∂g/∂q). The answer is the capacity at
a real pose, lower than or equal to every sample's; each descent finds a local minimum,
so a lower one may exist elsewhere.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from robodyn.checks.sampling import joint_ranges, sample_positions
from robodyn.dynamics.terms import gravity_torques
from robodyn.model import RobotModel

STARTS = 2  # descents per joint, from this many of its worst samples
# joints descended, those whose sampled bound is lowest: the capacity is the least bound,
# and on each of example-robot-data's 22 robots with one (≤ 7 loaded joints) and on a
# 29-joint chain the two lowest already give the full search's answer to the digit
# (benchmarks/diff.py: the chain's search in 1/7 of the time; tests/checks/test_capacity)
MOST = 4
ITERATIONS = 100  # L-BFGS-B iterations of one descent, at most
LEVER = 1e-12  # |g₁ⱼ| [N·m/kg] below this: the payload does not load the joint


@dataclass(frozen=True)
class Capacity:
    """The largest payload every joint holds at every pose found.

    Attributes:
        mass: the capacity [kg] (≥ 0).
        joint: the index of the joint that binds there.
        pose: the joint positions where it binds [rad] or [m].
        per_joint: each joint's own smallest bound over the poses seen [kg] (inf: never
            binds).
        sampled: the smallest capacity over the samples alone [kg].
        method: how it was found, for messages.
    """

    mass: float
    joint: int
    pose: np.ndarray
    per_joint: np.ndarray
    sampled: float
    method: str


def pose_words(pose: np.ndarray) -> str:
    """A pose as printed: two decimals, no minus sign on a zero ("-2.06, -4.71, 0"), so a
    search that ends a rounding away on another install prints the same words."""
    words = (f"{v:.2f}".rstrip("0").rstrip(".") for v in pose)
    return ", ".join("0" if w in ("-0", "0", "") else w for w in words)


def bounds(limits: np.ndarray, g0: np.ndarray, g1: np.ndarray) -> np.ndarray:
    """Each joint's largest payload [kg] at each pose, from g₀, g₁ (..., n) [N·m] or [N]
    and the effort limits (n,) (inf: none); inf where the payload does not load a joint,
    0 where the robot alone already exceeds the limit."""
    with np.errstate(all="ignore"):  # a huge limit over a tiny lever: inf, not a warning
        bound = np.where(np.abs(g1) > LEVER, (limits - g0 * np.sign(g1)) / np.abs(g1), np.inf)
    return np.where(np.abs(g0) > limits, 0.0, bound)


def effort_limits(robot: RobotModel) -> np.ndarray:
    """Each joint's effort limit [N·m] or [N]; inf where it has none (absent or ≤ 0)."""
    return np.array([np.inf if j.effort is None or j.effort <= 0 else j.effort
                     for j in robot.joints])


def sampled_gravity(bare: RobotModel, unit: RobotModel, poses: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """g₀ and g₁ (S, n) at sampled poses (S, n): the robot's own holding torques and
    the 1 kg payload's share [N·m] or [N]."""
    g0 = np.array([gravity_torques(bare, q) for q in poses])
    return g0, np.array([gravity_torques(unit, q) for q in poses]) - g0


def capacity(bare: RobotModel, unit: RobotModel, samples: int, seed: int
             ) -> Capacity | None:
    """`check`'s payload capacity (P003): `samples` poses drawn with `seed`
    (`checks.sampling`), then `worst_case`; None when no joint has an effort limit or
    none the payload loads. `robodyn diff` calls it for both robots, so the two commands
    agree."""
    limits = effort_limits(bare)
    if not np.isfinite(limits).any():
        return None
    poses = sample_positions(bare, samples, seed)
    return worst_case(bare, unit, limits, poses, *sampled_gravity(bare, unit, poses))


def worst_case(bare: RobotModel, unit: RobotModel, limits: np.ndarray, poses: np.ndarray,
               g0: np.ndarray, g1: np.ndarray, starts: int = STARTS,
               most: int | None = MOST) -> Capacity | None:
    """The smallest capacity over the joint ranges; None when no joint the payload loads
    has a limit.

    min over q of min over j of bound_j(q) is min over j of min over q of bound_j(q): so
    each joint's own bound is descended from the `starts` samples where it is lowest,
    and the capacity is the lowest pose found (the samples' included).

    Args:
        bare, unit: the model without payload, and with a 1 kg payload.
        limits: effort limits per joint (inf: none).
        poses: sampled joint positions (S, n); g0, g1: their g₀ and g₁ (S, n).
        starts: descents per joint, from this many of its worst samples.
        most: descend only this many joints, those whose sampled bound is lowest (None:
            every loaded joint); the capacity is the least bound, so the others rarely
            decide it (long chains: `MOST`).
    """
    sampled = bounds(limits, g0, g1)
    per_pose = sampled.min(axis=1)
    if not np.isfinite(per_pose).any():
        return None
    per_joint = sampled.min(axis=0)
    best_pose, best = poses[int(np.argmin(per_pose))], float(per_pose.min())
    lower, upper = joint_ranges(bare)
    descended = 0
    loaded = np.flatnonzero(np.isfinite(per_joint))
    every = len(loaded)
    if most is not None:
        loaded = loaded[np.argsort(per_joint[loaded], kind="stable")[:most]]
    for joint in loaded:
        for start in np.argsort(sampled[:, joint], kind="stable")[:starts]:
            pose = _descent(bare, unit, limits, int(joint), poses[start], lower, upper)
            found = _at(bare, unit, limits, pose)
            per_joint = np.minimum(per_joint, found)
            descended += 1
            if found.min() < best:
                best_pose, best = pose, float(found.min())
    final = _at(bare, unit, limits, best_pose)
    which = ("each loaded joint's bound from its" if len(loaded) == every else
             f"the bounds of the {len(loaded)} of {every} loaded joints lowest there, each "
             "from its")
    method = (f"{len(poses)} sampled poses + L-BFGS-B descent on {which} "
              f"{min(starts, len(poses))} worst ({descended} descents)")
    return Capacity(max(best, 0.0), int(np.argmin(final)), np.array(best_pose, dtype=float),
                    np.maximum(per_joint, 0.0), max(float(per_pose.min()), 0.0), method)


def _at(bare: RobotModel, unit: RobotModel, limits: np.ndarray, pose: np.ndarray
        ) -> np.ndarray:
    """Each joint's bound [kg] at one pose."""
    g0 = gravity_torques(bare, pose)
    return bounds(limits, g0, gravity_torques(unit, pose) - g0)


def gravity_and_derivative(robot: RobotModel, pose: np.ndarray
                           ) -> tuple[np.ndarray, np.ndarray]:
    """g(q) [N·m] or [N] of the user's joints and its Jacobian ∂g/∂q (n, n), by
    Pinocchio's analytic derivatives (a continuous joint's derivative is by its angle);
    g is the one the derivative pass leaves in `data.g` (no second pass)."""
    q = robot.configuration(pose, None)
    derivative = np.asarray(pin.computeGeneralizedGravityDerivatives(robot.model, robot.data, q))
    return robot.reduce(np.array(robot.data.g)), robot.reduce_matrix(derivative)


def _binding(bare: RobotModel, unit: RobotModel, limits: np.ndarray, pose: np.ndarray,
             joint: int) -> tuple[float, np.ndarray]:
    """One joint's bound [kg] at a pose and its gradient [kg/rad] or [kg/m]:
    b = (L − s g₀ⱼ)/|g₁ⱼ| with s = sign g₁ⱼ, so ∇b = −s (∇g₀ⱼ + b ∇g₁ⱼ)/|g₁ⱼ|."""
    g0, d0 = gravity_and_derivative(bare, pose)
    gu, du = gravity_and_derivative(unit, pose)
    g1, d1 = gu[joint] - g0[joint], du[joint] - d0[joint]
    if abs(g1) <= LEVER:
        return np.inf, np.zeros(len(pose))
    sign = np.sign(g1)
    with np.errstate(all="ignore"):  # a huge or subnormal limit: inf or 0, not a warning
        bound = (limits[joint] - sign * g0[joint]) / abs(g1)
        gradient = -sign * (d0[joint] + bound * d1) / abs(g1)
    return float(bound), gradient


def _descent(bare: RobotModel, unit: RobotModel, limits: np.ndarray, joint: int,
             pose: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Minimise one joint's bound over the box of the joint ranges from `pose`, by
    scipy's L-BFGS-B with the analytic gradient; the start where the bound is not finite
    there (the payload does not load the joint)."""
    def bound(x: np.ndarray) -> tuple[float, np.ndarray]:
        value, gradient = _binding(bare, unit, limits, x, joint)
        return (value, gradient) if np.isfinite(value) else (1e300, np.zeros(len(x)))

    if not np.isfinite(_binding(bare, unit, limits, pose, joint)[0]):
        return pose
    return descend(bound, pose, lower, upper)


def descend(function: Callable[[np.ndarray], tuple[float, np.ndarray]], start: np.ndarray,
            lower: np.ndarray, upper: np.ndarray, iterations: int = ITERATIONS
            ) -> np.ndarray:
    """The pose where a smooth function of the joint positions is least, descended from
    `start` inside the box of the joint ranges by scipy's L-BFGS-B (`function` gives its
    value and gradient). Shared by the capacity search and `robodyn diff`'s worst Δg."""
    from scipy.optimize import minimize

    found = minimize(function, np.clip(start, lower, upper), jac=True, method="L-BFGS-B",
                     bounds=list(zip(lower, upper, strict=True)),
                     options={"maxiter": iterations})
    return np.asarray(found.x, dtype=float)
