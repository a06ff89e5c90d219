"""Simulation: the equation of motion integrated under a controller's torques.

    M(q) q̈ = τ − C(q, q̇) q̇ − g(q) − Jᵀ F_ext − τ_f(q̇),   τ = sat(controller(t, q, q̇))

q̈ is Pinocchio's ABA (or, with mimic joints, the Cholesky solve of Gᵀ M G q̈ = τ − Gᵀ h)
through `forward_dynamics`; the state is the user's joint values (one per joint, a mimic
joint following its driver, a continuous joint's angle counting turns: advancing it is
what `pin.integrate` does to its (cos, sin)). The controller is a continuous-time law,
evaluated wherever the integrator evaluates the dynamics (each RK4 stage); with
`saturate`, its command is clipped to the URDF effort limits. Each recorded row holds the
state, the q̈ and the τ at that instant, so inverse dynamics of a row gives back its τ.
With friction, joints at rest stick while their Coulomb friction holds them
(`dynamics.simulation.stiction`), so a run comes to rest instead of chattering.

`Plant` is the fixed-base robot; `dynamics.simulation.floating_plant.FloatingPlant` the floating one
(its state starts with the base's pose and twist, `pose_size` and `twist_size` entries,
and its contacts' forces are recorded per row). Their `motion`, `integrate` and
`energies` are all the loop asks of the robot.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from robodyn.dynamics.contacts import Contact
from robodyn.dynamics.forward import forward_dynamics
from robodyn.dynamics.simulation.controllers import Controller
from robodyn.dynamics.simulation.integrators import step
from robodyn.dynamics.simulation.stiction import StickSlip
from robodyn.dynamics.wrench import Wrench, wrench_forces
from robodyn.errors import ModelError
from robodyn.model import RobotModel
from robodyn.runs.tables import ENERGY_COLUMNS

if TYPE_CHECKING:
    from robodyn.dynamics.simulation.floating_plant import FloatingPlant

#: A floating base's pose in a run file: position [m] and unit quaternion, world frame.
BASE_COLUMNS = ("base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw")
MAX_STEPS = 1_000_000  # ~100 s of Python per million RK4 steps; ~30 values kept per step


class Plant:
    """The robot the controller acts on (a fixed base: the state is the user's joints).

    Args:
        robot: the model (gravity, payload, armature as loaded).
        friction: whether the URDF's damping and Coulomb friction act (joints at rest
            stick while their Coulomb friction holds them: `dynamics.simulation.stiction`).
        wrench: the constant wrench the robot exerts at a frame, or None.
    """

    chart = None  # the user's joint coordinates are flat: RK4 needs no chart

    def __init__(self, robot: RobotModel, friction: bool = True,
                 wrench: Wrench | None = None) -> None:
        self.robot, self.friction, self.wrench = robot, friction, wrench
        stick = StickSlip(robot, wrench) if friction else None
        self.stiction = stick if stick is not None and stick.sticky.any() else None
        damping, coulomb = robot.joint_friction()
        offsets = robot.torque_offsets()
        # Pinocchio's ABA called directly (`forward_dynamics`' arithmetic, without its
        # per-call checks and records): no stiction and no mimic coupling.
        self.direct = self.stiction is None and not robot.coupled and not robot.floating
        self._friction = (damping, coulomb, offsets) if friction and (
            damping.any() or coulomb.any() or offsets.any()) else None

    pose_size, twist_size = 0, 0  # no base in the state
    contacts: list[Contact] = []  # noqa: RUF012 (never written to)

    def motion(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray]:
        """q̈ under τ, and the contact forces (none)."""
        return self.accelerations(q, qd, tau), np.zeros(0)

    def base_twist(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The base's twist (none: the base is fixed)."""
        return np.zeros(0)

    def accelerations(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q̈ [rad/s²] or [m/s²] under joint torques τ [N·m] or [N]."""
        if self.stiction is not None:
            return self.stiction.accelerations(q, qd, tau)
        if not self.direct:
            return forward_dynamics(self.robot, q, qd, tau, wrench=self.wrench,
                                    friction=self.friction, validate=False)
        robot = self.robot
        if robot.identity_coordinates:  # Pinocchio reads the vectors as they are
            config, v, applied = q, qd, tau
        else:
            config, v, applied = robot.configuration(q), robot.expand(qd), robot.expand(tau)
        if self.wrench is not None or self._friction is not None:
            passive = np.zeros(robot.model.nv)
            if self.wrench is not None:
                passive += wrench_forces(robot, config, self.wrench)
            if self._friction is not None:
                damping, coulomb, offsets = self._friction
                passive += damping * v + coulomb * np.sign(v) + offsets
            applied = applied - passive
        return robot.gather(pin.aba(robot.model, robot.data, config, v, applied))

    def settle(self, q: np.ndarray, passed: np.ndarray, after: np.ndarray,
               command: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """q̇ at the end of a step, the joints that passed through rest in it (a mask)
        stopped there if friction holds them."""
        if self.stiction is None:
            return after
        return self.stiction.settle(q, passed, after, command)

    def sticky(self) -> np.ndarray:
        """Per joint, whether Coulomb friction can hold it at rest (a mask)."""
        if self.stiction is None:
            return np.zeros(len(self.robot.joints), dtype=bool)
        return self.stiction.sticky

    def integrate(self, q: np.ndarray, displacement: np.ndarray) -> np.ndarray:
        """Joint values advanced by a displacement [rad] or [m]."""
        return q + displacement

    def energies(self, q: np.ndarray, qd: np.ndarray) -> tuple[float, float]:
        """(kinetic, potential) energy [J], rotor inertia included."""
        robot = self.robot
        config, v = robot.configuration(q), robot.expand(qd)
        kinetic = pin.computeKineticEnergy(robot.model, robot.data, config, v)
        return float(kinetic), float(pin.computePotentialEnergy(robot.model, robot.data,
                                                                config))

    def run_base_twist(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The base's twist in every row (none: the base is fixed), (N, 0)."""
        return np.zeros((len(q), 0))

    def run_energies(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """(kinetic, potential) energy [J] of every row of a run, (N, 2): the rows'
        configurations made in one batch, then two Pinocchio calls per row."""
        robot = self.robot
        model, data = robot.model, robot.data
        configs, velocities = robot.configurations(q).T, robot.expand(qd)
        kinetic, potential = pin.computeKineticEnergy, pin.computePotentialEnergy
        return np.array([(kinetic(model, data, c, v), potential(model, data, c))
                         for c, v in zip(configs, velocities, strict=True)]).reshape(-1, 2)


@dataclass(frozen=True)
class Limits:
    """The URDF limits per user joint, SI: NaN (effort, velocity) or ±inf where none."""

    effort: np.ndarray
    velocity: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


def joint_limits(robot: RobotModel) -> Limits:
    """The limits of the user's joints (a limit ≤ 0 counts as none)."""
    joints = robot.joints

    def positive(value: float | None) -> float:
        return np.nan if value is None or value <= 0 else value

    return Limits(
        effort=np.array([positive(j.effort) for j in joints]),
        velocity=np.array([positive(j.velocity) for j in joints]),
        lower=np.array([-np.inf if j.lower is None else j.lower for j in joints]),
        upper=np.array([np.inf if j.upper is None else j.upper for j in joints]))


@dataclass(frozen=True)
class Run:
    """A simulated run: one row per step, everything a plot or a summary needs.

    Attributes:
        joints, prismatic: the joints, in order, and which of them translate.
        controller, integrator: their names; dt: the step [s]; saturate: whether τ was
            clipped to the effort limits.
        t: times [s], shape (N,).
        q, qd, qdd: positions, velocities, accelerations (N, n), SI per joint.
        tau: the applied joint torques (N, n) [N·m] or [N].
        desired: the positions the controller aims at (N, n), or None (no aim).
        saturated: (N, n), where the command was clipped.
        stuck: (N, n), where Coulomb friction held the joint at rest.
        kinetic, potential: energies (N,) [J].
        limits: the URDF limits.
        base: a floating base's poses (N, 7), x y z [m] and a unit quaternion qx qy qz
            qw, or None; base_twist: its velocity (N, 6) [m/s, rad/s], world axes.
        contacts: the contacts held; forces: what they apply to the robot (N, Σ 3 or 6),
            world axes [N] (and [N·m] for a 6d contact), or None.
    """

    joints: list[str]
    prismatic: list[bool]
    controller: str
    integrator: str
    dt: float
    saturate: bool
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    desired: np.ndarray | None
    saturated: np.ndarray
    stuck: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    limits: Limits
    base: np.ndarray | None = None
    base_twist: np.ndarray | None = None
    contacts: list[Contact] = field(default_factory=list)
    forces: np.ndarray | None = None

    @property
    def energy(self) -> np.ndarray:
        """Total mechanical energy (N,) [J]."""
        return self.kinetic + self.potential

    @property
    def error(self) -> np.ndarray | None:
        """desired − q (N, n), or None without an aim."""
        return None if self.desired is None else self.desired - self.q

    def columns(self) -> dict[str, np.ndarray]:
        """The run as trajectory-file columns, in order: t, then per joint q_, qd_, qdd_,
        tau_ (and qref_, the desired positions, with an aim), a floating base's pose
        (`BASE_COLUMNS`), per contact f_<frame>_x/_y/_z [N] (and m_<frame>_x/_y/_z [N·m]
        for a 6d contact), then the energies [J]."""
        columns = {"t": self.t}
        series = [("q", self.q), ("qd", self.qd), ("qdd", self.qdd), ("tau", self.tau)]
        if self.desired is not None:
            series.append(("qref", self.desired))
        for prefix, values in series:
            for i, name in enumerate(self.joints):
                columns[f"{prefix}_{name}"] = values[:, i]
        if self.base is not None:
            columns.update(zip(BASE_COLUMNS, self.base.T, strict=True))
        columns.update(self.contact_columns())
        columns.update(zip(ENERGY_COLUMNS, (self.kinetic, self.potential, self.energy),
                           strict=True))
        return columns

    def contact_columns(self) -> dict[str, np.ndarray]:
        """f_<frame>_x/_y/_z (and m_<frame>_x/_y/_z of a 6d contact) per contact."""
        columns: dict[str, np.ndarray] = {}
        start = 0
        for contact in self.contacts:
            assert self.forces is not None
            names = [f"f_{contact.frame}_{axis}" for axis in "xyz"]
            if contact.kind == "6d":
                names += [f"m_{contact.frame}_{axis}" for axis in "xyz"]
            for name in names:
                columns[name] = self.forces[:, start]
                start += 1
        return columns


def simulate(plant: Plant | FloatingPlant, controller: Controller, q0: np.ndarray,
             qd0: np.ndarray, *, dt: float, steps: int, integrator: str = "rk4",
             start: float = 0.0, saturate: bool = False,
             on_progress: Callable[[int, int], None] | None = None) -> Run:
    """Integrate the closed loop from (q0, q̇0) for `steps` steps of `dt`.

    Args:
        plant: the robot; controller: the torque law (of the plant's state).
        q0, qd0: the initial state, SI per joint (a floating plant's: the base first).
        dt: the step [s]; steps: how many; integrator: "rk4", "semi-implicit", "euler".
        start: the time of the first row [s].
        saturate: clip τ to ±effort limit where the URDF gives one.
        on_progress: called with (steps done, steps in all) about every 1 % of the run.

    Raises:
        ModelError: the state or the accelerations stop being finite (the run diverges).
        KeyboardInterrupt: passes through; nothing is kept.
    """
    robot = plant.robot
    limits = joint_limits(robot)
    bound = np.where(np.isnan(limits.effort), np.inf, limits.effort) if saturate else None
    n = len(robot.joints)
    P, V = plant.pose_size, plant.twist_size  # the base's entries in q and q̇ (or 0)
    t = start + dt * np.arange(steps + 1)
    q_rows, qd_rows, qdd_rows, tau_rows = (np.empty((steps + 1, n)) for _ in range(4))
    state_rows = np.empty((steps + 1, P)), np.empty((steps + 1, V))  # the base's q, q̇
    force_rows = np.empty((steps + 1, sum(c.size for c in plant.contacts)))
    clipped = np.zeros((steps + 1, n), dtype=bool)
    torques = controller.torques

    def command(time: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        tau = torques(time, q, qd)
        return tau if bound is None else np.clip(tau, -bound, bound)

    crossings = _Crossings(n) if plant.sticky().any() else None
    accelerations = plant.accelerations
    if crossings is None:
        def derivative(time: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
            return accelerations(q, qd, command(time, q, qd))
    else:
        def derivative(time: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
            crossings.see(qd[V:])
            return accelerations(q, qd, command(time, q, qd))

    q, qd = np.asarray(q0, dtype=float).copy(), np.asarray(qd0, dtype=float).copy()
    every = max(1, steps // 100)
    checked = 0  # rows before this one are known finite
    # Pinocchio's ABA alone runs on with a NaN: its rows are checked in blocks; other
    # plants (stiction, contacts) are checked row by row, before they see one.
    check_every = _CHECK_EVERY if getattr(plant, "direct", False) else 1
    for k in range(steps + 1):
        try:
            requested = torques(t[k], q, qd)
            tau = requested if bound is None else np.clip(requested, -bound, bound)
            qdd, force_rows[k] = plant.motion(q, qd, tau)
            q_rows[k], qd_rows[k], qdd_rows[k], tau_rows[k] = q[P:], qd[V:], qdd[V:], tau
            if P:
                state_rows[0][k], state_rows[1][k] = q[:P], qd[:V]
            if bound is not None:
                clipped[k] = tau != requested
            if k - checked >= check_every or k == steps:
                checked = _require_finite(robot, t, checked, k + 1, q_rows, qd_rows,
                                          qdd_rows, tau_rows, force_rows, *state_rows)
            if k < steps:
                if crossings is None:
                    q, qd = step(integrator, plant.integrate, derivative, t[k], q, qd, dt,
                                 qdd, plant.chart)
                else:
                    crossings.start(qd[V:])
                    q, qd = step(integrator, plant.integrate, derivative, t[k], q, qd, dt,
                                 qdd, plant.chart)
                    crossings.see(qd[V:])
                    qd = plant.settle(q, crossings.passed, qd,
                                      functools.partial(command, t[k + 1], q))
        except ModelError as exc:
            _require_finite(robot, t, checked, k, q_rows, qd_rows, qdd_rows, tau_rows,
                            force_rows, *state_rows)
            raise _diverged(robot, t[k], exc.message) from exc
        except np.linalg.LinAlgError as exc:  # a mass matrix singular mid-run
            _require_finite(robot, t, checked, k, q_rows, qd_rows, qdd_rows, tau_rows,
                            force_rows, *state_rows)
            raise _diverged(robot, t[k], "the mass matrix became singular") from exc
        if on_progress is not None and (k % every == 0 or k == steps):
            on_progress(k, steps)
    full_q = np.hstack([state_rows[0], q_rows]) if P else q_rows
    full_qd = np.hstack([state_rows[1], qd_rows]) if P else qd_rows
    energies = plant.run_energies(full_q, full_qd)
    desired = _desired(controller, t)
    base_rows = state_rows[0] if P else None
    twist_rows = plant.run_base_twist(full_q, full_qd) if P else None
    stuck = plant.sticky() & (qd_rows == 0) & (qdd_rows == 0)
    return Run(robot.names, robot.prismatic, controller.name, integrator, dt, saturate, t,
               q_rows, qd_rows, qdd_rows, tau_rows, desired, clipped, stuck, energies[:, 0],
               energies[:, 1], limits, base_rows, twist_rows,
               list(plant.contacts), force_rows if plant.contacts else None)


_CHECK_EVERY = 256  # rows between finiteness checks (a diverged run stops within them)


def _desired(controller: Controller, t: np.ndarray) -> np.ndarray | None:
    """The positions the controller aims at in every row (N, n), or None without an aim."""
    if controller.desired(float(t[0])) is None:
        return None
    return np.array([controller.desired(time) for time in t])


class _Crossings:
    """Which joints' velocities change sign within a step, at any stage."""

    def __init__(self, joints: int) -> None:
        self.sign = np.zeros(joints)
        self.passed = np.zeros(joints, dtype=bool)

    def start(self, qd: np.ndarray) -> None:
        """A step starts from velocities q̇."""
        self.sign = np.sign(qd)
        self.passed = np.zeros(len(qd), dtype=bool)

    def see(self, qd: np.ndarray) -> None:
        """The step evaluates (or ends at) velocities q̇."""
        self.passed |= qd * self.sign < 0


def _require_finite(robot: RobotModel, t: np.ndarray, first: int, end: int,
                    *rows: np.ndarray) -> int:
    """Rows first … end − 1 of every series finite, else a model error naming the time of
    the first row that is not (never a NaN in a run). Returns `end`."""
    bad = np.zeros(end - first, dtype=bool)
    for values in rows:
        block = values[first:end]
        if block.size:
            bad |= ~np.isfinite(block).all(axis=1)
    if bad.any():
        time = t[first + int(np.argmax(bad))]
        raise _diverged(robot, time, f"{robot.description.path}: the state is not finite")
    return end


def _diverged(robot: RobotModel, time: float, reason: str) -> ModelError:
    """The error of a run that stopped at `time`."""
    prefix = f"{robot.description.path}: "
    reason = reason.removeprefix(prefix)
    return ModelError(f"{prefix}the simulation diverged at t = {time:.6g} s ({reason})",
                      "use a smaller --dt, --integrator rk4, or smaller gains")
