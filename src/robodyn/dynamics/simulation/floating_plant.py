"""The plant of a floating robot: its base free, optionally held at contacts.

The state is the base and the user's joints:

    q = [x y z, qx qy qz qw, joints…]     q̇ = [ṗ (world axes), ω (base axes), joints…]

which is MuJoCo's free joint (so "semi-implicit" is its mjINT_EULER step for step). The
base advances on R³ × SO(3) (`pin.liegroups`: p ⊕ Δp, R ⊕ exp(Δω)); joints as in the
fixed-base plant. q̈ is Pinocchio's ABA, or with contacts its constraintDynamics: each
contact frame is held where it is (rigid, bilateral, J q̈ = −J̇ q̇), without Baumgarte
stabilisation; the summary reports how far the frames drifted from where they were at
t = 0. The contact forces are what the environment applies to the robot, world axes.

RK4 runs in the chart at the step's start (`chart`: a stage's ω becomes the rate of the
displacement from the start through the inverse right Jacobian of SO(3)'s exponential),
so it is fourth order when the base tumbles too (error ×1/16 per halved step).

Coulomb friction uses sign(q̇) with joints slower than `REST` counted at rest (no
stiction model here): a robot held at rest by its controller does not chatter on the
1e-16 rad/s that rounding leaves.

Without contacts, mimic joints or a wrench, and with the joints in Pinocchio's order (one
coordinate each), the plant is `direct`: its state *is* the configuration and velocity
of a copy of the model whose root joint is a translation then a spherical joint
(`state_model`: q = [p, quaternion], v = [ṗ world axes, ω base axes], this state's very
coordinates). Pinocchio's ABA on that model returns the state's acceleration
[p̈, ω̇, q̈] in one call, its `integrate` is R³ × SO(3)'s, and the chart's inverse
Jacobian is in closed form (`inverse_right_jacobian`): the same equations as the
general path (which converts to and from the free flyer's base-axes twist), to rounding
(≤ 1e-13 relative per step; the tests hold the two against each other).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from robodyn.dynamics.base import BaseState, cross, rotation, rotations
from robodyn.dynamics.contacts import Contact
from robodyn.dynamics.forward import forward_motion
from robodyn.dynamics.terms import friction_forces
from robodyn.dynamics.wrench import Wrench
from robodyn.errors import ModelError
from robodyn.model import RobotModel

POSE, TWIST = 7, 6  # the base's entries in q and q̇
REST = 1e-9  # [rad/s] or [m/s]: below it a joint feels no Coulomb friction
_NO_FORCES = np.zeros(0)  # the contact forces of a plant without contacts (never written)
_NO_FORCES.flags.writeable = False


def friction_torques(robot: RobotModel, velocities: np.ndarray) -> np.ndarray:
    """τ_f = Gᵀ (damping·q̇ + friction·sign(q̇)) [N·m] or [N], joints slower than `REST`
    counted at rest (their damping, below REST·damping, left out with it)."""
    v = robot.expand(velocities)
    return robot.reduce(friction_forces(robot, np.where(np.abs(v) < REST, 0.0, v)))


class FloatingPlant:
    """A robot whose base is a free body, on `contacts` held by the environment.

    Args:
        robot: a floating-base model (gravity, payload, armature as loaded).
        friction: whether the URDF's damping and Coulomb friction act.
        wrench: the constant wrench the robot exerts at a frame, or None.
        contacts: frames held where they are (none: the robot flies or falls).
    """

    pose_size, twist_size = POSE, TWIST

    def __init__(self, robot: RobotModel, friction: bool = True,
                 wrench: Wrench | None = None, contacts: list[Contact] | None = None) -> None:
        self.robot, self.friction, self.wrench = robot, friction, wrench
        self.contacts = list(contacts or [])
        self.group = pin.liegroups.R3() * pin.liegroups.SO3()
        #: Whether the state is a Pinocchio state of `state_model` (see the module).
        self.direct = (not self.contacts and wrench is None and not robot.coupled
                       and _joints_in_order(robot))
        if self.direct:
            self._model = state_model(robot.model)
            self._data = self._model.createData()
            self._torques = np.zeros(robot.model.nv)  # the base's rows stay 0
            damping, coulomb = robot.joint_friction()
            self._dissipates = friction and bool(
                damping.any() or coulomb.any() or robot.torque_offsets().any())

    # ---------------------------------------------------------------- the state

    def base_state(self, q: np.ndarray, qd: np.ndarray) -> BaseState:
        """The base's pose and world-axes twist [m/s, rad/s] of a state."""
        pose = np.asarray(q[:POSE], dtype=float)
        twist = np.concatenate([qd[:3], rotation(pose) @ qd[3:TWIST]])
        return BaseState(pose, twist, np.zeros(6))

    def base_twist(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The base's velocity [m/s] and angular velocity [rad/s], world axes."""
        return self.base_state(q, qd).twist

    def pinocchio_state(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio's configuration and velocity (free-flyer twist in base axes)."""
        robot = self.robot
        config = robot.configuration(q[POSE:], q[:POSE])
        v = robot.expand(qd[TWIST:])
        v[:3] = rotation(q[:POSE]).T @ qd[:3]
        v[3:6] = qd[3:TWIST]
        return config, v

    @staticmethod
    def start(pose: np.ndarray, twist: np.ndarray, q: np.ndarray, qd: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
        """The state of a base pose, a world-axes twist and joint values."""
        omega = rotation(pose).T @ np.asarray(twist[3:], dtype=float)
        return (np.concatenate([pose, q]),
                np.concatenate([twist[:3], omega, qd]))

    # ---------------------------------------------------------------- what the loop asks

    def motion(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray]:
        """The state's acceleration [p̈, ω̇ (base axes), q̈] and the stacked contact forces
        on the robot (world axes; [N], and [N·m] for a 6d contact) under joint torques τ."""
        if self.direct:
            return self._direct(q, qd, tau), _NO_FORCES
        if not self.contacts and not self.robot.coupled and self.wrench is None:
            return self._flying(q, qd, tau), np.zeros(0)
        state = self.base_state(q, qd)
        joints = np.asarray(qd[TWIST:], dtype=float)
        torques = np.asarray(tau, dtype=float)
        if self.friction:
            torques = torques - friction_torques(self.robot, joints)
        motion = forward_motion(self.robot, q[POSE:], joints, torques, wrench=self.wrench,
                                friction=False, validate=False, base=state,
                                contacts=self.contacts)
        assert motion.base_acceleration is not None
        rates = np.concatenate([motion.base_acceleration[:3],
                                state.rotation.T @ motion.base_acceleration[3:], motion.qdd])
        forces = (np.concatenate(motion.contact_forces) if motion.contact_forces
                  else np.zeros(0))
        return rates, forces

    def _flying(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """`motion`'s accelerations without contacts, coupling or wrench: forward_motion's
        arithmetic, step for step, with Pinocchio's ABA called directly."""
        robot = self.robot
        pose = np.asarray(q[:POSE], dtype=float)
        R = rotation(pose)
        joints = np.asarray(qd[TWIST:], dtype=float)
        torques = np.asarray(tau, dtype=float)
        if self.friction:
            torques = torques - friction_torques(robot, joints)
        config = robot.configuration(q[POSE:], pose)
        v = robot.expand(joints)
        v[:3] = R.T @ qd[:3]
        v[3:6] = R.T @ (R @ qd[3:TWIST])  # the world-axes ω back in base axes, as recorded
        a = np.array(pin.aba(robot.model, robot.data, config, v, robot.expand(torques)))
        if not np.isfinite(a).all():
            raise ModelError(f"{robot.description.path}: q̈ is not finite: the mass matrix "
                             "is singular or the inputs overflow")
        linear = R @ (a[:3] + cross(v[3:6], v[:3]))
        return np.concatenate([linear, R.T @ (R @ a[3:6]), robot.gather(a)])

    def _direct(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The state's acceleration [p̈, ω̇, q̈] of a direct plant: one ABA of the state
        model (no finiteness check here: the loop checks the rows in blocks)."""
        torques = self._torques
        if self._dissipates:
            torques[TWIST:] = tau - friction_torques(self.robot, qd[TWIST:])
        else:
            torques[TWIST:] = tau
        return pin.aba(self._model, self._data, q, qd, torques)

    def accelerations(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The state's acceleration under joint torques τ [N·m] or [N]."""
        if self.direct:
            return self._direct(q, qd, tau)
        return self.motion(q, qd, tau)[0]

    def settle(self, q: np.ndarray, passed: np.ndarray, after: np.ndarray,
               command: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """q̇ at the end of a step (no stiction model for a floating robot)."""
        return after

    def sticky(self) -> np.ndarray:
        """No joint sticks (a mask over the user's joints)."""
        return np.zeros(len(self.robot.joints), dtype=bool)

    def integrate(self, q: np.ndarray, displacement: np.ndarray) -> np.ndarray:
        """The state's positions advanced by Δ = Δt·q̇: the base on R³ × SO(3)."""
        if self.direct:
            return pin.integrate(self._model, q, displacement)
        pose = self.group.integrate(np.asarray(q[:POSE], dtype=float), displacement[:TWIST])
        return np.concatenate([pose, q[POSE:] + displacement[TWIST:]])

    def chart(self, q: np.ndarray, displacement: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """δ̇ of a displacement δ from q moving at q̇: the base's ω through
        (∂(R ⊕ δ)/∂δ)⁻¹, the rest as it is (see `dynamics.simulation.integrators`)."""
        if self.direct:
            rate = qd.copy()
            rate[3:TWIST] = inverse_right_jacobian(displacement[3:TWIST], qd[3:TWIST])
            return rate
        jacobian = self.group.dIntegrate_dv(np.asarray(q[:POSE], dtype=float),
                                            displacement[:TWIST])
        rate = np.array(qd, dtype=float)
        rate[:TWIST] = np.linalg.solve(jacobian, qd[:TWIST])
        return rate

    def energies(self, q: np.ndarray, qd: np.ndarray) -> tuple[float, float]:
        """(kinetic, potential) energy [J] of the whole body."""
        model, data = self.robot.model, self.robot.data
        config, v = self.pinocchio_state(q, qd)
        return (float(pin.computeKineticEnergy(model, data, config, v)),
                float(pin.computePotentialEnergy(model, data, config)))

    def run_energies(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """(kinetic, potential) energy [J] of every row of a run's states, (N, 2) (a
        direct plant's from its state model, the rows as they are)."""
        if self.direct:
            model, data = self._model, self._data
            kinetic, potential = pin.computeKineticEnergy, pin.computePotentialEnergy
            return np.array([(kinetic(model, data, a, b), potential(model, data, a))
                             for a, b in zip(q, qd, strict=True)]).reshape(-1, 2)
        return np.array([self.energies(a, b) for a, b in zip(q, qd, strict=True)]
                        ).reshape(-1, 2)

    def run_base_twist(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The base's world-axes twist [m/s, rad/s] in every row of a run's states, (N, 6)
        (a direct plant's in one batch)."""
        if self.direct:
            q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
            omega = np.einsum("nij,nj->ni", rotations(q[:, 3:POSE]), qd[:, 3:TWIST])
            return np.hstack([qd[:, :3], omega])
        return np.array([self.base_twist(a, b) for a, b in zip(q, qd, strict=True)]
                        ).reshape(-1, TWIST)


def state_model(model: pin.Model) -> pin.Model:
    """A copy of a floating model whose root joint (the free flyer) is a translation then
    a spherical joint: its q and v are the floating plant's state ([p, quaternion] and
    [ṗ world axes, ω base axes]); bodies, placements, armature and gravity as the
    model's (frames are not copied: it serves the dynamics only)."""
    root = pin.JointModelComposite(2)
    root.addJoint(pin.JointModelTranslation())
    root.addJoint(pin.JointModelSpherical())
    copy = pin.Model()
    copy.name = model.name
    copy.gravity = model.gravity
    for i in range(1, model.njoints):
        joint = copy.addJoint(int(model.parents[i]), root if i == 1 else model.joints[i],
                              model.jointPlacements[i], model.names[i])
        copy.appendBodyToJoint(joint, model.inertias[i], pin.SE3.Identity())
    copy.armature = np.array(model.armature)
    return copy


def _joints_in_order(robot: RobotModel) -> bool:
    """Whether the user's joints are Pinocchio's after the base, one coordinate each, in
    order (so the plant's state is a Pinocchio state as it is)."""
    model, joints = robot.model, robot.joints
    return (model.nq == POSE + len(joints) and model.nv == TWIST + len(joints)
            and model.njoints == 2 + len(joints)
            and [j.idx_q for j in joints] == list(range(POSE, model.nq))
            and [j.idx_v for j in joints] == list(range(TWIST, model.nv))
            and all(j.nq == 1 for j in joints))


def inverse_right_jacobian(delta: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Jr(δ)⁻¹ ω, SO(3)'s inverse right Jacobian of the exponential at δ [rad] applied to
    ω: ω + ½ δ × ω + (1/θ² − (1 + cos θ)/(2 θ sin θ)) δ × (δ × ω), θ = |δ| (the
    coefficient's series below θ = 1e-3, where the closed form loses digits). Written
    out because Pinocchio's forms are slower or lose digits at a step's small angles:
    `pin.Jlog3(pin.exp3(δ)) @ ω` is off by 1e-9 at θ = 1e-4, `solve(pin.Jexp3(δ), ω)`
    by 1e-13 with a LAPACK call per stage; tests/dynamics/simulation/
    test_floating_direct.py holds this one to a long-double reference and the old path."""
    d1, d2, d3 = delta.tolist()
    w1, w2, w3 = omega.tolist()
    angle2 = d1 * d1 + d2 * d2 + d3 * d3
    if angle2 < 1e-6:
        c = 1 / 12 + angle2 * (1 / 720 + angle2 / 30240)
    else:
        angle = math.sqrt(angle2)
        c = 1 / angle2 - (1 + math.cos(angle)) / (2 * angle * math.sin(angle))
    u1, u2, u3 = d2 * w3 - d3 * w2, d3 * w1 - d1 * w3, d1 * w2 - d2 * w1
    return np.array([w1 + 0.5 * u1 + c * (d2 * u3 - d3 * u2),
                     w2 + 0.5 * u2 + c * (d3 * u1 - d1 * u3),
                     w3 + 0.5 * u3 + c * (d1 * u2 - d2 * u1)])
