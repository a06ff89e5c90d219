"""Coulomb friction in a run: joints at rest stick until the friction cannot hold them.

τ_f = damping·q̇ + friction·sign(q̇) is discontinuous at q̇ = 0; integrated as it stands,
a joint coming to rest (or held at rest by gravity compensation, where rounding leaves a
q̈ of 1e-15) chatters: each step the full friction torque reverses its velocity. The run
therefore uses the set-valued law at rest (Coulomb's, whose sign(0) is anywhere in
[−1, 1]): a joint with q̇ = 0 stays at rest while the friction torque holding it stays
within its Coulomb level; otherwise it is released, and at that instant feels no Coulomb
friction (sign(0) = 0, as `forward` computes), then sliding friction. A joint whose
velocity changes sign within a step (at the step's end or at any of its stages: with a
light link, one step of Coulomb friction can reverse the velocity several times over) is
stopped at the end of the step (an inelastic impulse at that joint, which takes kinetic
energy out) when its friction can hold it there.

For a user joint driving mimic joints, the Coulomb level is Σ |G_ji| friction_j: the
friction of every joint that moves with it.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin

from robodyn.dynamics.forward import forward_dynamics
from robodyn.dynamics.terms import friction_forces, mass_matrix, required_torques
from robodyn.dynamics.wrench import Wrench
from robodyn.model import RobotModel


def coulomb_levels(robot: RobotModel) -> np.ndarray:
    """The Coulomb friction torque of each user joint when it slides [N·m] or [N]."""
    friction = np.zeros(robot.model.nv)
    for joint in robot.every_joint:
        friction[joint.idx_v] = joint.friction
    return np.abs(robot.coupling).T @ friction


class StickSlip:
    """Forward dynamics with friction, joints at rest held by static friction.

    Args:
        robot: the model; wrench: the wrench the robot exerts at a frame, or None.
    """

    def __init__(self, robot: RobotModel, wrench: Wrench | None) -> None:
        self.robot, self.wrench = robot, wrench
        self.levels = coulomb_levels(robot)
        self.sticky = self.levels > 0
        # Without mimic joints or a wrench, M(q) and the other terms come from one
        # configuration, one crba and one rnea: `_index` picks Gᵀ sym(M) G out of crba's
        # upper triangle in one take (the same numbers as `mass_matrix`).
        self._index = None if robot.coupled or wrench is not None else _user_index(robot)
        self._zero = np.zeros(robot.model.nv)  # q̈ = 0 for the rnea (never written)

    def accelerations(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q̈ [rad/s²] or [m/s²] under τ, joints at rest held while friction can."""
        at_rest = self.sticky & (qd == 0)
        if not at_rest.any():
            return forward_dynamics(self.robot, q, qd, tau, wrench=self.wrench,
                                    friction=True, validate=False)
        M, rest = self._system(q, qd, tau)
        return _solve(M, rest, at_rest, self.levels)[0]

    def held(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The joints at rest (q̇ = 0) that friction holds at (q, q̇) under τ (a mask)."""
        at_rest = self.sticky & (qd == 0)
        if not at_rest.any():
            return at_rest
        M, rest = self._system(q, qd, tau)
        return _solve(M, rest, at_rest, self.levels)[1]

    def settle(self, q: np.ndarray, passed: np.ndarray, after: np.ndarray,
               command: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """q̇ at the end of a step: joints that passed through rest in it are stopped
        there when friction can hold them (under the torques `command(q̇)` gives).

        Args:
            q: positions at the end of the step; passed: per joint, whether its velocity
                changed sign in the step (at any stage); after: q̇ at the end of the step.
        """
        crossed = self.sticky & passed
        if not crossed.any():
            return after
        stopped = self.stop(q, after, crossed)
        keep = crossed & self.held(q, stopped, command(stopped))
        if (keep == crossed).all():
            return stopped
        return self.stop(q, after, keep)

    def stop(self, q: np.ndarray, qd: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """q̇ after an impulse at `joints` brings them to rest: the closest velocity in the
        kinetic-energy metric, so the others feel the reaction and energy only drops."""
        if not joints.any():
            return qd
        M = mass_matrix(self.robot, q)
        free = ~joints
        result = np.zeros_like(qd)
        if free.any():
            result[free] = qd[free] + np.linalg.solve(M[np.ix_(free, free)],
                                                      M[np.ix_(free, joints)] @ qd[joints])
        return result

    def _system(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """M(q) and τ minus every other term (C q̇ + g + Jᵀ F + sliding friction)."""
        if self._index is not None:
            return self._direct_system(q, qd, tau)
        others = required_torques(self.robot, q, qd, np.zeros_like(qd), wrench=self.wrench,
                                  friction=True)
        return mass_matrix(self.robot, q), tau - others


    def _direct_system(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray]:
        """`_system` without mimic joints or a wrench: `mass_matrix` and
        `required_torques`' arithmetic from one configuration (bit for bit)."""
        robot = self.robot
        model, data = robot.model, robot.data
        assert self._index is not None
        if robot.identity_coordinates:
            config, v = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        else:
            config, v = robot.configuration(q), robot.expand(qd)
        M = pin.crba(model, data, config).take(self._index) + 0.0  # sym(M)'s x + 0
        full = np.array(pin.rnea(model, data, config, v, self._zero))
        full += friction_forces(robot, v)
        others = full if robot.identity_coordinates else robot.reduce(full)
        return M, tau - others


def _user_index(robot: RobotModel) -> np.ndarray:
    """Flat indices into crba's matrix (nv × nv, upper triangle filled) of Gᵀ M G per
    user joint pair, without mimic joints: entry (i, j) is M[min(a, b), max(a, b)] of the
    joints' velocity indices a, b (what `symmetric` then `reduce_matrix` pick)."""
    nv = robot.model.nv
    places = robot.reduce_matrix(np.arange(nv * nv).reshape(nv, nv))
    rows, columns = np.divmod(places, nv)
    return np.minimum(rows, columns) * nv + np.maximum(rows, columns)


def _solve(M: np.ndarray, rest: np.ndarray, at_rest: np.ndarray, levels: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray]:
    """q̈ of M q̈ = rest − f_static with q̈ = 0 at the joints held, and the held mask.

    Joints at rest are held while the friction they need, |rest_i − (M q̈)_i|, is within
    their Coulomb level; the one that needs the most beyond it is released first.
    """
    held = at_rest.copy()
    n = len(rest)
    while True:
        free = np.flatnonzero(~held)  # (indices: a take is a tenth of np.ix_'s time)
        qdd = np.zeros(n)
        if free.size:
            qdd[free] = np.linalg.solve(M.take(free, 0).take(free, 1), rest[free])
        need = np.abs(rest - M @ qdd)
        excess = np.where(held, need - levels, -np.inf)
        if not held.any() or excess.max() <= 0:
            return qdd, held
        held[int(np.argmax(excess))] = False
