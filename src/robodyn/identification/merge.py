"""Fixed links merged into the moving body that carries them, and split back out.

Pinocchio merges every link welded by fixed joints (a hand, a tool flange, a camera)
into the body of the moving joint that carries them, in that joint's frame. The
identification fits that body's 10 parameters; the rule for writing them back is:

    the change is written to the moving joint's child link; the fixed links it carries
    keep their URDF inertials.

So the child link's new parameters are the body's minus what the fixed links carry
(constant, from the URDF), and the fit requires that difference, not only the whole
body, to be physically consistent: the link written is a real body. The child link's
frame is the joint's frame (URDF's convention), so no transformation is needed.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from robodyn.description.records import Description, Link
from robodyn.identification.regressor import Layout
from robodyn.model import RobotModel


class LinkInertial(NamedTuple):
    """A link's mass properties as URDF writes them (origin rpy 0).

    Attributes:
        mass: [kg]; com: the centre of mass in the link frame [m];
        inertia: (ixx, ixy, ixz, iyy, iyz, izz) about the centre of mass, link axes [kg·m²].
    """

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]

    def principal(self) -> np.ndarray:
        """The principal moments, ascending [kg·m²]."""
        ixx, ixy, ixz, iyy, iyz, izz = self.inertia
        return np.linalg.eigvalsh(np.array([[ixx, ixy, ixz], [ixy, iyy, iyz],
                                            [ixz, iyz, izz]]))


def link_parameters(link: Link) -> np.ndarray:
    """The 10 dynamic parameters of a link's own inertial, about its frame (zeros when it
    has none)."""
    if link.inertial is None:
        return np.zeros(10)
    inertial = link.inertial
    rotation = inertial.origin.rotation()
    inertia = pin.Inertia(inertial.mass, np.asarray(inertial.origin.xyz, dtype=float),
                          rotation @ inertial.tensor() @ rotation.T)
    return np.asarray(inertia.toDynamicParameters())


def carried_parameters(robot: RobotModel, where: Layout) -> np.ndarray:
    """Per body (k, 10): what its fixed links carry, Pinocchio's body minus the child
    link's own inertial."""
    description: Description = robot.description
    links = {link.name: link for link in description.links}
    carried = np.zeros((len(where.bodies), 10))
    for k, name in enumerate(where.links):
        whole = np.asarray(robot.model.inertias[k + 1].toDynamicParameters())
        carried[k] = whole - link_parameters(links[name])
        carried[k][np.abs(carried[k]) < 1e-12 * max(1.0, np.abs(whole).max())] = 0.0
    return carried


def carries_fixed_links(robot: RobotModel, where: Layout) -> dict[str, list[str]]:
    """Per child link of a moving joint, the links fixed joints weld to it."""
    fixed: dict[str, list[str]] = {}
    children: dict[str, list[str]] = {}
    for joint in robot.description.joints:
        if joint.type == "fixed":
            children.setdefault(joint.parent, []).append(joint.child)
    for link in where.links:
        found, todo = [], list(children.get(link, []))
        while todo:
            name = todo.pop()
            found.append(name)
            todo += children.get(name, [])
        if found:
            fixed[link] = sorted(found)
    return fixed


def inertial_of(parameters: np.ndarray) -> LinkInertial:
    """A link's mass, centre of mass and inertia about it from its 10 parameters."""
    inertia = pin.Inertia.FromDynamicParameters(np.asarray(parameters, dtype=float))
    tensor = np.asarray(inertia.inertia)
    com = np.asarray(inertia.lever)
    return LinkInertial(float(inertia.mass), (float(com[0]), float(com[1]), float(com[2])),
                        (float(tensor[0, 0]), float(tensor[0, 1]), float(tensor[0, 2]),
                         float(tensor[1, 1]), float(tensor[1, 2]), float(tensor[2, 2])))


def pseudo_inertia(parameters: np.ndarray) -> np.ndarray:
    """The 4×4 pseudo-inertia J = [[½tr(Ī)·1 − Ī, h], [hᵀ, m]] of 10 parameters
    (Wensing et al. 2017): positive definite exactly when a density realises them."""
    m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = np.asarray(parameters, dtype=float)
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    sigma = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    J = np.zeros((4, 4))
    J[:3, :3] = sigma
    J[:3, 3] = J[3, :3] = (hx, hy, hz)
    J[3, 3] = m
    return J
