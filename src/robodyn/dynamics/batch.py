"""Inverse dynamics of many states at once, with Pinocchio's rneaInParallel."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from robodyn.dynamics.terms import friction_torques
from robodyn.model import RobotModel

_MOST_THREADS: int | None = None  # no cap


def limit_threads(count: int) -> None:
    """Run Pinocchio's parallel algorithms on at most `count` threads in this process.

    They use OpenMP (libgomp), whose thread team does not survive `fork`: a process
    forked after a parallel region ran hangs in its next region of more than one thread.
    `check --jobs` workers run on one (the files are the parallelism there).
    """
    global _MOST_THREADS
    _MOST_THREADS = count


def inverse_dynamics_batch(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    accelerations: np.ndarray,
    *,
    friction: bool = True,
    threads: int = 2,
    pool: object | None = None,
) -> np.ndarray:
    """τ for many states at once.

    Args:
        positions, velocities, accelerations: shape (N, n_joints), SI per joint.
        friction: whether to add the URDF friction.
        threads: worker threads.
        pool: a `pin.ModelPool` of the robot's model to reuse across calls, or None.

    Returns:
        τ of shape (N, n_joints) [N·m] or [N].
    """
    q = robot.configurations(positions)
    v = robot.expand(velocities).T
    a = robot.expand(accelerations).T
    result = robot.reduce(generalized_forces(robot, q, v, a, threads, pool))
    if friction:
        result = result + friction_torques(robot, velocities)
    return result


def generalized_forces(robot: RobotModel, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                       threads: int = 2, pool: object | None = None) -> np.ndarray:
    """RNEA of many whole-model states: q (nq, N), v and a (nv, N) → (N, nv)."""
    count = q.shape[1]
    threads = max(1, threads if _MOST_THREADS is None else min(threads, _MOST_THREADS))
    if pool is None:
        pool = pin.ModelPool(robot.model, threads)
    # The form that fills a given output array corrupts the heap when nv = 1 (pin 4.1:
    # "free(): invalid pointer"); the returning form squeezes a dimension of size 1.
    tau = np.asarray(pin.rneaInParallel(threads, pool, np.asfortranarray(q),
                                        np.asfortranarray(v), np.asfortranarray(a)))
    return tau.reshape(robot.model.nv, count).T
