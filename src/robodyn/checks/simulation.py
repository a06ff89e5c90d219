"""Unforced, frictionless simulation for the energy-drift check (Pinocchio's ABA).

It runs on Pinocchio's configurations of the model with every joint independent, advanced
by `pin.integrate`, with the integrator step `simulate` uses (`dynamics.simulation.integrators`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from robodyn.dynamics.simulation.integrators import Chart
from robodyn.dynamics.simulation.integrators import step as advance
from robodyn.errors import NameNotFound
from robodyn.model import RobotModel, symmetric

#: Pinocchio's joints whose configuration space is curved (not a vector space, nor SO(2)).
CURVED = ("JointModelFreeFlyer", "JointModelSpherical", "JointModelPlanar")


def _chart(model: pin.Model) -> Chart | None:
    """RK4's chart of a model with a curved joint: δ̇ = (∂(q0 ⊕ δ)/∂δ)⁻¹ q̇; else None."""
    joints = model.joints
    if not any(joints[i].shortname() in CURVED for i in range(1, len(joints))):
        return None

    def rate(q: np.ndarray, displacement: np.ndarray, v: np.ndarray) -> np.ndarray:
        jacobian = pin.dIntegrate(model, q, displacement, pin.ArgumentPosition.ARG1)
        return np.linalg.solve(jacobian, v)
    return rate


@dataclass(frozen=True)
class Run:
    """The outcome of a simulation.

    Attributes:
        drift: max |E(t) − E(0)| divided by the largest kinetic energy reached.
        peak_kinetic: the largest kinetic energy [J].
        names: the joints simulated (locked ones left out).
        travel: per simulated joint, the largest distance from the start [rad] or [m].
        time, kinetic, potential: the energy [J] over time [s], from the start.
    """

    drift: float
    peak_kinetic: float
    names: list[str]
    travel: np.ndarray
    time: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray


def simulate(robot: RobotModel, start: np.ndarray, integrator: str, dt: float,
             duration: float, lock: tuple[str, ...] = ()) -> Run:
    """Release the robot from rest at `start` with τ = 0 and integrate.

    Args:
        robot: the model (gravity as set on it).
        start: joint positions [rad] or [m].
        integrator: "rk4", "euler" or "semi-implicit" (Euler on v, then q).
        dt: step [s]; duration: simulated time [s].
        lock: joints held at their start position.
    """
    model = robot.model
    q = robot.configuration(start)
    every = [joint.name for joint in robot.every_joint]
    unknown = [name for name in lock if name not in every]
    if unknown:
        raise NameNotFound("--lock", "moving joint", unknown[0], every)
    locked = {joint.idx_v for joint in robot.every_joint if joint.name in lock}
    free = np.array([index not in locked for index in range(model.nv)])
    names = [joint.name for joint in sorted(robot.every_joint, key=lambda j: j.idx_v)
             if joint.idx_v not in locked]
    data = model.createData()
    v = np.zeros(model.nv)
    tau = np.zeros(model.nv)
    unlocked = bool(free.all())

    def acceleration(q: np.ndarray, v: np.ndarray) -> np.ndarray:
        if unlocked:
            return np.asarray(pin.aba(model, data, q, v, tau))
        # locked joints keep q̇ = q̈ = 0, so the free ones obey M_ff q̈_f = −(C q̇ + g)_f
        M = symmetric(pin.crba(model, data, q))
        bias = np.asarray(pin.nonLinearEffects(model, data, q, v))
        a = np.zeros(model.nv)
        a[free] = np.linalg.solve(M[np.ix_(free, free)], -bias[free])
        return a

    def energy(q: np.ndarray, v: np.ndarray) -> tuple[float, float]:
        kinetic = pin.computeKineticEnergy(model, data, q, v)
        return kinetic, kinetic + pin.computePotentialEnergy(model, data, q)

    steps = max(1, round(duration / dt))
    kinetic = np.zeros(steps + 1)
    potential = np.zeros(steps + 1)
    kinetic[0], total = energy(q, v)
    potential[0] = total - kinetic[0]
    start_q = q.copy()
    travel = np.zeros(model.nv)
    def derivative(t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        return acceleration(q, v)

    def integrate(q: np.ndarray, displacement: np.ndarray) -> np.ndarray:
        return pin.integrate(model, q, displacement)

    chart = _chart(model)
    for step in range(1, steps + 1):
        q, v = advance(integrator, integrate, derivative, (step - 1) * dt, q, v, dt,
                       chart=chart)
        kinetic[step], total = energy(q, v)
        potential[step] = total - kinetic[step]
        if not np.isfinite(total):
            return Run(float("inf"), float(np.nanmax(kinetic[:step])), names,
                       np.full(int(free.sum()), np.inf), np.arange(step) * dt,
                       kinetic[:step], potential[:step])
        if step % 10 == 0 or step == steps:
            travel = np.maximum(travel, np.abs(pin.difference(model, start_q, q)))
    totals = kinetic + potential
    peak = float(kinetic.max())
    drift = float(np.abs(totals - totals[0]).max())
    return Run(drift / peak if peak > 1e-12 else 0.0, peak, names, travel[free],
               np.arange(steps + 1) * dt, kinetic, potential)
