"""Synthetic runs for identify's tests: a perturbed ir6 (the "real" robot), its torques by
Pinocchio's rnea plus friction, rotor inertia and offsets, with noise, as CSV tables."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from lxml import etree

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
IR6 = ROBOTS / "ir6.urdf"


@dataclass
class Truth:
    """The robot the runs come from: its URDF text and its joint-side parameters."""

    text: str
    joints: list[str]
    damping: np.ndarray
    friction: np.ndarray
    armature: np.ndarray
    offset: np.ndarray

    def model(self) -> pin.Model:
        """Pinocchio's model of the truth, armature included."""
        model = pin.buildModelFromXML(self.text)
        model.armature = self.armature.copy()
        return model

    def torques(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """τ of each sample: rnea + b q̇ + c sign q̇ + offset (N, n)."""
        model = self.model()
        data = model.createData()
        rigid = np.array([pin.rnea(model, data, configuration(model, q[i]), qd[i], qdd[i])
                          for i in range(len(q))])
        return rigid + self.damping * qd + self.friction * np.sign(qd) + self.offset


def configuration(model: pin.Model, angles: np.ndarray) -> np.ndarray:
    """Pinocchio's q of one angle per joint (a continuous joint as cos, sin)."""
    q = np.empty(model.nq)
    for i in range(1, model.njoints):
        joint = model.joints[i]
        value = angles[joint.idx_v]
        if joint.nq == 1:
            q[joint.idx_q] = value
        else:
            q[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)
    return q


def perturbed(text: str, rng: np.random.Generator, fixed_tool: float = 0.0) -> str:
    """A URDF with masses ±30 %, COMs ±2 cm, second moments ×0.6–1.8 (so the tensor stays
    physical); with `fixed_tool` kg, the tool0 link gets that mass on a fixed joint."""
    root = etree.fromstring(text.encode())
    for link in root.iter("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass = inertial.find("mass")
        mass.set("value", repr(float(mass.get("value")) * rng.uniform(0.7, 1.3)))
        origin = inertial.find("origin")
        if origin is None:
            origin = etree.SubElement(inertial, "origin")
        xyz = np.array([float(v) for v in (origin.get("xyz") or "0 0 0").split()])
        origin.set("xyz", " ".join(repr(float(v)) for v in xyz + rng.uniform(-0.02, 0.02, 3)))
        tensor = inertial.find("inertia")
        inertia = np.diag([float(tensor.get(k)) for k in ("ixx", "iyy", "izz")])
        sigma = 0.5 * np.trace(inertia) - np.diag(inertia)
        sigma = sigma * rng.uniform(0.6, 1.8, 3)
        new = sigma.sum() - sigma
        for key, value in zip(("ixx", "iyy", "izz"), new, strict=True):
            tensor.set(key, repr(float(value)))
    if fixed_tool:
        tool = root.find("link[@name='tool0']")
        inertial = etree.SubElement(tool, "inertial")
        etree.SubElement(inertial, "origin", xyz="0.01 0 0.05")
        etree.SubElement(inertial, "mass", value=repr(fixed_tool))
        etree.SubElement(inertial, "inertia", ixx="0.002", ixy="0", ixz="0", iyy="0.002",
                         iyz="0", izz="0.001")
    return etree.tostring(root, encoding="unicode")


def with_fixed_tool(text: str, mass: float) -> str:
    """ir6 whose tool0 link (fixed to wrist_3) carries `mass` kg."""
    return perturbed(text, _Unchanged(), fixed_tool=mass)  # type: ignore[arg-type]


class _Unchanged:
    """A generator whose every draw leaves values as they are."""

    def uniform(self, low: float, high: float, size: int | None = None):
        if size is None:
            return 1.0 if low > 0 else 0.0
        return np.ones(size) if low > 0 else np.zeros(size)


def truth_of(text: str, rng: np.random.Generator) -> Truth:
    """Friction, rotor inertia and offsets drawn for each moving joint of a URDF."""
    model = pin.buildModelFromXML(text)
    joints = [model.names[i] for i in range(1, model.njoints)]
    n = model.nv
    return Truth(text, joints, rng.uniform(0.2, 2.0, n), rng.uniform(0.2, 2.0, n),
                 rng.uniform(0.02, 0.3, n), rng.uniform(-0.5, 0.5, n))


def multisine(n: int, seconds: float, rate: float, rng: np.random.Generator,
              amplitude: float = 0.7, harmonics: int = 5, base: float = 0.1
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """t, q, q̇, q̈ of a sum of sines per joint (random phases and amplitudes)."""
    t = np.arange(int(seconds * rate)) / rate
    q, qd, qdd = (np.zeros((len(t), n)) for _ in range(3))
    for j in range(n):
        for k in range(1, harmonics + 1):
            w = 2 * np.pi * base * k * rng.uniform(0.9, 1.1)
            a = amplitude / harmonics * rng.uniform(0.5, 1.5) / np.sqrt(k)
            phase = rng.uniform(0, 2 * np.pi)
            q[:, j] += a * np.sin(w * t + phase)
            qd[:, j] += a * w * np.cos(w * t + phase)
            qdd[:, j] -= a * w * w * np.sin(w * t + phase)
    return t, q, qd, qdd


def write_run(path: Path, joints: list[str], t: np.ndarray, q: np.ndarray,
              qd: np.ndarray | None, tau: np.ndarray) -> Path:
    """A CSV run: t, q_<joint> (qd_<joint>), tau_<joint>, SI."""
    columns = ["t"] + [f"q_{j}" for j in joints]
    blocks = [t[:, None], q]
    if qd is not None:
        columns += [f"qd_{j}" for j in joints]
        blocks.append(qd)
    columns += [f"tau_{j}" for j in joints]
    blocks.append(tau)
    np.savetxt(path, np.hstack(blocks), delimiter=",", header=",".join(columns),
               comments="", fmt="%.10g")
    return path


def noisy_run(path: Path, truth: Truth, rng: np.random.Generator, seconds: float = 40.0,
              rate: float = 200.0, tau_noise: float = 0.05, q_noise: float = 1e-5,
              qd_noise: float = 1e-3) -> Path:
    """A recorded run of the truth: τ, q and q̇ with white noise."""
    t, q, qd, qdd = multisine(len(truth.joints), seconds, rate, rng)
    tau = truth.torques(q, qd, qdd)
    return write_run(path, truth.joints, t, q + rng.normal(0, q_noise, q.shape),
                     qd + rng.normal(0, qd_noise, qd.shape),
                     tau + rng.normal(0, tau_noise, tau.shape))


def held_run(path: Path, truth: Truth, rng: np.random.Generator, held: set[str],
             seconds: float = 20.0, rate: float = 200.0, centre: np.ndarray | None = None,
             tau_noise: float = 0.05) -> Path:
    """A run of the truth whose `held` joints never move (at 0) and are not logged: the
    other joints' q, q̇ and τ (noise on τ), each about `centre` [rad] (default 0)."""
    t, q, qd, qdd = multisine(len(truth.joints), seconds, rate, rng, amplitude=0.5)
    if centre is not None:
        q = q + centre
    keep = np.array([name not in held for name in truth.joints])
    for array in (q, qd, qdd):
        array[:, ~keep] = 0.0
    tau = truth.torques(q, qd, qdd) + rng.normal(0, tau_noise, q.shape)
    names = [name for name, k in zip(truth.joints, keep, strict=True) if k]
    return write_run(path, names, t, q[:, keep], qd[:, keep], tau[:, keep])
