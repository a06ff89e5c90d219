"""Physical validity of each link's mass properties.

A rigid body's mass is positive, its inertia tensor about the centre of mass positive
semidefinite with principal moments obeying the triangle inequality J1 + J2 ≥ J3; all
of this together is the positive definiteness of its 4×4 pseudo-inertia (Wensing, Kim
and Slotine 2017). A body welded to the world cannot affect fixed-base dynamics, so its
defects are reported as warnings (other tools, and a floating base, still reject them).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin

from robodyn.checks.context import Target
from robodyn.description.records import Link
from robodyn.findings import Finding, Severity

POINT_FLOOR = 1e-12  # [kg·m²]: moments this small are a point mass plus rounding (iCub's
# "zeroed" tensors are ±1e-35…4e-18); a 1 g body 30 µm across has 1e-12
WELDED = ("; it is welded to the world, so it cannot change fixed-base dynamics, but "
          "simulators and floating-base models reject it")


def principal_moments(link: Link) -> np.ndarray:
    """Principal moments of inertia about the centre of mass, ascending [kg·m²]."""
    assert link.inertial is not None
    return np.linalg.eigvalsh(link.inertial.tensor())


def check_inertia(target: Target) -> Iterator[Finding]:
    """I001–I006 for every link."""
    for link in target.description.links:
        if link.inertial is None:
            continue
        yield from _link_findings(target, link)
    yield from _moving_bodies(target)


def _link_findings(target: Target, link: Link) -> Iterator[Finding]:
    """Mass sign, semidefiniteness and triangle inequality of one link's own tensor."""
    assert link.inertial is not None
    moving = target.moves(link)
    welded = "" if moving else WELDED
    severity = None if moving else Severity.WARNING
    mass, line = link.inertial.mass, link.inertial.line
    moments = principal_moments(link)
    scale = max(abs(moments).max(), 1e-300)
    j1, j2, j3 = moments
    if mass < 0 or (mass == 0 and moments.any()):
        what = "a negative mass" if mass < 0 else "an inertia but no mass"
        yield target.finding(
            "I001", link.name, f"{target.where(link)} '{link.name}' has {what} "
            f"({mass:g} kg, principal moments {j1:.3g}, {j2:.3g}, {j3:.3g} kg·m²)" + welded,
            "give the link's real mass in kg (weigh it, or take it from CAD)", line, severity)
        return
    if j1 < -max(1e-12 * scale, POINT_FLOOR):
        yield target.finding(
            "I002", link.name, f"{target.where(link)} '{link.name}': the inertia tensor has "
            f"a negative principal moment {j1:.4g} kg·m² (moments {j1:.4g}, {j2:.4g}, "
            f"{j3:.4g})" + welded,
            "URDF's ixy, ixz, iyz are the tensor's off-diagonal entries (−∫xy dm); CAD "
            "tools often report products of inertia with the opposite sign", line, severity)
        return
    margin = (j1 + j2 - j3) / scale
    if j1 + j2 - j3 < -POINT_FLOOR and margin < -target.options.triangle_tolerance:
        yield target.finding(
            "I003", link.name, f"{target.where(link)} '{link.name}': principal moments "
            f"{j1:.4g} + {j2:.4g} < {j3:.4g} kg·m² (short by {-margin:.2%} of the largest); "
            "no rigid body has such an inertia" + welded,
            "recompute the tensor about the centre of mass; a thin rod or plate reaches "
            "J1 + J2 = J3 but never goes below", line, severity)


def _body_inertia(target: Target, link: str) -> pin.Inertia:
    """The Pinocchio inertia of a link and all links welded below it, in its frame.

    Raises:
        RuntimeError: a tensor that is not positive semidefinite (reported by I002).
    """
    total = pin.Inertia.Zero()
    stack = [(link, pin.SE3.Identity())]
    while stack:
        name, placement = stack.pop()
        inertial = target.description.link(name).inertial
        if inertial is not None and inertial.mass > 0:
            rotation = inertial.origin.rotation()
            total += placement.act(pin.Inertia(
                inertial.mass, np.asarray(inertial.origin.xyz),
                rotation @ inertial.tensor() @ rotation.T))
        for joint in target.fixed_below.get(name, []):
            offset = pin.SE3(joint.origin.rotation(), np.asarray(joint.origin.xyz))
            stack.append((joint.child, placement * offset))
    return total


def _carriers(target: Target) -> Iterator[tuple[str, str, str, int | None]]:
    """What moves a rigid body: (child link, the carrier as messages name it, the
    subject of I006, its line), for each moving joint and, with --base floating, for the
    floating base, which moves the root body."""
    description = target.description
    if target.options.base == "floating":
        root = description.link(description.root)
        yield root.name, "the floating base", root.name, root.line
    for joint in description.joints:
        if joint.moves:
            yield joint.child, f"joint '{joint.name}'", joint.name, joint.line


def _moving_bodies(target: Target) -> Iterator[Finding]:
    """Per moving joint (and floating base), the rigid body it carries: I006, I001, I005,
    I004."""
    description = target.description
    for link, carrier, subject, carrier_line in _carriers(target):
        subtree = list(target.subtree(link))
        child = description.link(link)
        if sum(target.mass(name) for name in subtree) <= 0:
            if carrier == "the floating base":
                continue  # a robot with no mass at all: I001 and D002 say so
            joint = next(j for j in description.joints if j.name == subject)
            bare = [name for name in subtree if description.link(name).inertial is None]
            why = (f" ({', '.join(bare)} {'has' if len(bare) == 1 else 'have'} no <inertial>)"
                   if bare else "")
            yield target.finding(
                "I006", subject, f"{carrier} ({joint.type}) moves links "
                f"{', '.join(subtree)} with no mass at all{why}: the mass matrix is singular",
                "give the links below it their mass and inertia, or make the joint fixed",
                carrier_line)
            continue
        if any(name in target.flagged for name in target.rigid_body(link)):
            continue  # a link of this body is invalid: I001–I003 reported it
        try:
            body = _body_inertia(target, link)
        except RuntimeError:  # a tensor Pinocchio refuses: I002 has reported it
            continue
        welded = [name for name in target.rigid_body(link) if name != child.name]
        carried = f"'{child.name}'" + (f" with {', '.join(welded)} welded to it"
                                        if welded else "")
        if body.mass <= 0:
            if child.inertial is None:
                yield target.finding(
                    "I005", child.name, f"moving link '{child.name}' ("
                    + (f"below {carrier}" if carrier != "the floating base" else carrier)
                    + f") has no <inertial>: the body {carried} is massless",
                    "add its <inertial>, or merge it into a neighbour with a fixed joint",
                    child.line)
            else:
                yield target.finding(
                    "I001", child.name, f"the body {carrier} moves ({carried}) "
                    "has mass 0 kg", "give the link its real mass and inertia",
                    child.inertial.line)
            continue
        pseudo = np.asarray(body.toPseudoInertia().toMatrix())
        eigenvalues = np.linalg.eigvalsh(pseudo)
        if eigenvalues[0] <= 1e-9 * eigenvalues[-1]:
            line = child.inertial.line if child.inertial is not None else child.line
            yield target.finding(
                "I004", child.name, f"the body {carrier} moves ({carried}) has a "
                f"pseudo-inertia that is only semidefinite (smallest eigenvalue "
                f"{eigenvalues[0]:.3g} of {eigenvalues[-1]:.3g}): it is a point mass, a rod "
                "or a lamina", "fine as an idealisation, but it can make M singular; give "
                "the body its real extent", line)
