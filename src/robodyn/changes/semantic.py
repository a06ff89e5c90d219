"""Semantic changes between two descriptions: what the robot is, not how it is spelled.

Links and joints are paired by name, then by structure: an unpaired joint of the old
robot and one of the new are the same joint renamed when their type, origin, axis,
limits, dynamics and mimic agree and their parent and child links are paired (or both
unpaired, which pairs them too); the links at the two ends of a paired joint are the
same links, whatever their names. Numbers are the same when they differ by at most
TOLERANCE (1e-5) of their quantity's scale (with a tiny absolute floor per kind), so
"0.1", "1e-1", `${0.3/3}` and a number rounded to 6 significant digits are the same
number (that rounding moves a number by at most 5e-6 of itself). The scales: a mass, a
limit (lower, upper, effort, velocity, damping, friction), a mimic multiplier and a
shape's size, their own magnitude (the larger of the two); a position (COM, an origin's
xyz), the robot's size (`robot_size`: its longest chain of joint offsets, at least its
largest offset); an inertia tensor and its principal moments, component by component,
the link's largest principal moment; an angle (a pose's rotation, compared as a
rotation matrix, so two rpy triples of one rotation are one pose; a mimic offset), π
rad; an axis, its largest component. The inertia tensor is compared in the link frame
(its `rpy` axes applied), so are principal moments and axes. Element order, comments
and whitespace never reach the records.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from typing import NamedTuple, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from robodyn.changes.meshes import Digests
from robodyn.description.records import Description, Geometry, Inertial, Joint, Link, Pose

TOLERANCE = 1e-5  # relative, of each quantity's scale (6-digit rounding moves ≤ 5e-6)
ANGLE = float(np.pi)  # [rad]: the scale of an angle
FLOOR = {"length": 1e-12, "angle": 1e-12, "mass": 1e-15, "inertia": 1e-18, "ratio": 1e-12,
         "torque": 1e-12}  # absolute floors [m], [rad], [kg], [kg·m²], [1], SI

#: A changed field's value, SI and JSON-ready: a number or a name, a vector, a matrix or a
#: list of shapes' words, or a small map (a pose's xyz and rpy, an inertial, a mimic).
Value: TypeAlias = (float | str | Sequence[float | str | Sequence[float]]
                    | Mapping[str, float | str | Sequence[float]] | None)


class Change(NamedTuple):
    """One field of one element that differs (JSON: element, kind, field, old, new).

    Attributes:
        element: the element's name in the new robot (the old one's when removed).
        kind: "link" or "joint".
        field: "mass", "com", "inertia", "principal_moments", "principal_axes",
            "visual", "collision", "type", "parent", "child", "origin", "axis",
            "lower", "upper", "effort", "velocity", "damping", "friction", "mimic",
            "name" (a rename), "added", "removed".
        old, new: the values, SI, JSON-ready (None where there is none).
    """

    element: str
    kind: str
    field: str
    old: Value
    new: Value


class Changes(NamedTuple):
    """What differs between two descriptions.

    Attributes:
        changes: every change, links first, in the new file's order.
        links, joints: old name → new name of every paired element.
    """

    changes: list[Change]
    links: dict[str, str]
    joints: dict[str, str]


def close(a: float | None, b: float | None, kind: str, scale: float = 0.0) -> bool:
    """Whether two numbers agree within TOLERANCE of their scale: the larger magnitude,
    or `scale` where larger (the floor of their kind at least); None agrees only with
    None."""
    if a is None or b is None:
        return a is b
    if not (np.isfinite(a) and np.isfinite(b)):
        return a == b
    return abs(a - b) <= max(TOLERANCE * max(abs(a), abs(b), scale), FLOOR[kind])


def close_vectors(a: ArrayLike, b: ArrayLike, kind: str, scale: float | None = None
                  ) -> bool:
    """Whether two vectors agree component by component within TOLERANCE of `scale`
    (None: their largest component's magnitude), the floor of their kind at least."""
    left, right = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if left.shape != right.shape:
        return False
    if not (np.all(np.isfinite(left)) and np.all(np.isfinite(right))):
        return bool(np.array_equal(left, right))
    if scale is None:
        scale = max(float(np.abs(left).max(initial=0.0)), float(np.abs(right).max(initial=0.0)))
    return float(np.abs(left - right).max(initial=0.0)) <= max(TOLERANCE * scale, FLOOR[kind])


def same_pose(a: Pose, b: Pose, size: float) -> bool:
    """Whether two poses are one transform: translations within TOLERANCE of the robot's
    `size` [m], rotation matrices within TOLERANCE of π (rad) of each other."""
    return close_vectors(a.xyz, b.xyz, "length", size) and close_vectors(
        a.rotation(), b.rotation(), "angle", ANGLE)


def robot_size(description: Description) -> float:
    """The robot's length scale [m]: its longest chain of joint offsets from the root (the
    sum of |xyz| of the joints' origins), at least its largest offset of any kind (joint
    and COM origins, shapes' origins)."""
    below: dict[str, list[Joint]] = {}
    for joint in description.joints:
        below.setdefault(joint.parent, []).append(joint)
    reach: dict[str, float] = {}
    stack = [(description.root, 0.0)]
    while stack:  # depth first; a link reached twice (a cycle) keeps its first length
        name, length = stack.pop()
        if name in reach:
            continue
        reach[name] = length
        stack += [(j.child, length + float(np.linalg.norm(j.origin.xyz)))
                  for j in below.get(name, [])]
    offsets = [float(np.linalg.norm(j.origin.xyz)) for j in description.joints]
    for link in description.links:
        if link.inertial is not None:
            offsets.append(float(np.linalg.norm(link.inertial.origin.xyz)))
        offsets += [float(np.linalg.norm(g.origin.xyz)) for g in link.geometries]
    finite = [v for v in [*reach.values(), *offsets] if np.isfinite(v)]
    return max(finite, default=0.0)


def compare(old: Description, new: Description,
            meshes: tuple[Digests, Digests] | None = None) -> Changes:
    """The semantic changes from `old` to `new`, with the pairing of their elements.

    `meshes`: the digests of each side's mesh files (`changes.meshes`), so a mesh whose
    bytes changed under the same filename is a visual or collision change; None compares
    meshes by filename and scale only."""
    size = max(robot_size(old), robot_size(new))
    links, joints = pair(old, new, size)
    changes: list[Change] = []
    back_links = {n: o for o, n in links.items()}
    back_joints = {n: o for o, n in joints.items()}
    for link in new.links:
        if link.name in back_links:
            before = old.link(back_links[link.name])
            if before.name != link.name:
                changes.append(Change(link.name, "link", "name", before.name, link.name))
            changes += link_changes(before, link, meshes, size)
        else:
            changes.append(Change(link.name, "link", "added", None, link.name))
    changes += [Change(link.name, "link", "removed", link.name, None)
                for link in old.links if link.name not in links]
    for joint in new.joints:
        if joint.name in back_joints:
            was = old.joint(back_joints[joint.name])
            if was.name != joint.name:
                changes.append(Change(joint.name, "joint", "name", was.name, joint.name))
            changes += joint_changes(was, joint, links, joints, size)
        else:
            changes.append(Change(joint.name, "joint", "added", None, joint.name))
    changes += [Change(joint.name, "joint", "removed", joint.name, None)
                for joint in old.joints if joint.name not in joints]
    return Changes(changes, links, joints)


def pair(old: Description, new: Description, size: float
         ) -> tuple[dict[str, str], dict[str, str]]:
    """Old name → new name of the links and of the joints that are the same element:
    by name, then by structure until nothing more pairs (`size`: the robots' length
    scale [m], `robot_size`)."""
    new_links = {link.name for link in new.links}
    new_joints = {joint.name for joint in new.joints}
    links = {link.name: link.name for link in old.links if link.name in new_links}
    joints = {joint.name: joint.name for joint in old.joints if joint.name in new_joints}
    if old.root not in links and new.root not in links.values():
        links[old.root] = new.root
    while True:
        before = (len(links), len(joints))
        _pair_ends(old, new, links, joints)
        _pair_renamed_joints(old, new, links, joints, size)
        if (len(links), len(joints)) == before:
            return links, joints


def _pair_ends(old: Description, new: Description, links: dict[str, str],
               joints: dict[str, str]) -> None:
    """The unpaired parent and child links of paired joints, paired."""
    taken = set(links.values())
    for old_name, new_name in joints.items():
        a, b = old.joint(old_name), new.joint(new_name)
        for mine, theirs in ((a.parent, b.parent), (a.child, b.child)):
            if mine not in links and theirs not in taken:
                links[mine] = theirs
                taken.add(theirs)


def _pair_renamed_joints(old: Description, new: Description, links: dict[str, str],
                         joints: dict[str, str], size: float) -> None:
    """Unpaired joints whose parameters agree and whose ends are paired alike (or both
    unpaired), paired when exactly one candidate fits."""
    taken_links = set(links.values())
    taken = set(joints.values())
    free = [j for j in new.joints if j.name not in taken]
    for joint in old.joints:
        if joint.name in joints:
            continue
        fits = [j for j in free if _same_parameters(joint, j, joints, size)
                and _ends_fit(joint.parent, j.parent, links, taken_links)
                and _ends_fit(joint.child, j.child, links, taken_links)]
        if len(fits) == 1:
            joints[joint.name] = fits[0].name
            free.remove(fits[0])


def _ends_fit(mine: str, theirs: str, links: dict[str, str], taken: set[str]) -> bool:
    """A joint end paired to that link, or both ends unpaired."""
    return links.get(mine) == theirs if mine in links else theirs not in taken


def _same_parameters(a: Joint, b: Joint, joints: dict[str, str], size: float) -> bool:
    """Whether two joints agree in everything but their names and ends."""
    return not any(True for _ in _joint_fields(a, b, joints, size))


def link_changes(old: Link, new: Link, meshes: tuple[Digests, Digests] | None = None,
                 size: float = 0.0) -> Iterator[Change]:
    """The changed fields of one link: mass, COM, inertia (tensor, principal moments and
    axes, link frame), visual and collision geometry (mesh content by `meshes`' digests,
    old side's and new side's); `size`: the robots' length scale [m]."""
    name = new.name
    a, b = old.inertial, new.inertial
    if (a is None) != (b is None):
        yield Change(name, "link", "inertial", _inertial_words(a), _inertial_words(b))
    elif a is not None and b is not None:
        if not close(a.mass, b.mass, "mass"):
            yield Change(name, "link", "mass", a.mass, b.mass)
        if not close_vectors(a.origin.xyz, b.origin.xyz, "length", size):
            yield Change(name, "link", "com", list(a.origin.xyz), list(b.origin.xyz))
        ta, tb = link_tensor(a), link_tensor(b)
        ma, axes_a = _eigen(ta)
        mb, axes_b = _eigen(tb)
        largest = max(float(np.abs(ma).max()), float(np.abs(mb).max()))
        if not close_vectors(ta, tb, "inertia", largest):
            yield Change(name, "link", "inertia", _six(ta), _six(tb))
            if not close_vectors(ma, mb, "inertia", largest):
                yield Change(name, "link", "principal_moments", ma.tolist(), mb.tolist())
            if _distinct(ma) and _distinct(mb) and not close_vectors(
                    np.abs(np.sum(axes_a * axes_b, axis=0)), np.ones(3), "angle", 1.0):
                yield Change(name, "link", "principal_axes", axes_a.T.tolist(),
                             axes_b.T.tolist())
    for role in ("visual", "collision"):
        mine = [g for g in old.geometries if g.role == role]
        theirs = [g for g in new.geometries if g.role == role]
        if _same_shapes(mine, theirs, None, size):
            if meshes is None or _same_shapes(mine, theirs, meshes, size):
                continue  # the same shapes (and the same bytes of their meshes)
            yield Change(name, "link", role, [_content_words(g, meshes[0]) for g in mine],
                         [_content_words(g, meshes[1]) for g in theirs])
        else:
            yield Change(name, "link", role, [shape_words(g) for g in mine],
                         [shape_words(g) for g in theirs])


def link_tensor(inertial: Inertial) -> np.ndarray:
    """The inertia tensor about the COM in the link frame's axes, R I Rᵀ [kg·m²]."""
    rotation = inertial.origin.rotation()
    return rotation @ inertial.tensor() @ rotation.T


def _eigen(tensor: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Principal moments (ascending) and axes (columns) of a tensor; NaN where it is not
    finite (then compared as they are)."""
    if not np.all(np.isfinite(tensor)):
        return np.full(3, np.nan), np.full((3, 3), np.nan)
    moments, axes = np.linalg.eigh(tensor)
    return moments, axes


def _six(tensor: np.ndarray) -> list[float]:
    """ixx, ixy, ixz, iyy, iyz, izz of a tensor."""
    return [float(tensor[i, j]) for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))]


def _distinct(moments: np.ndarray) -> bool:
    """Whether three principal moments are distinct enough to have unique axes."""
    scale = max(float(np.abs(moments).max()), 1e-300)
    return bool(np.diff(np.sort(moments)).min() > 1e-6 * scale)


def _inertial_words(inertial: Inertial | None) -> dict[str, float] | None:
    return None if inertial is None else {"mass": inertial.mass}


def _same_shapes(a: list[Geometry], b: list[Geometry],
                 meshes: tuple[Digests, Digests] | None, size: float) -> bool:
    """Whether two lists of shapes are the same shapes, in any order (with `meshes`:
    their mesh files' bytes too, where both sides' are known)."""
    if len(a) != len(b):
        return False
    left = list(b)
    for shape in a:
        match = next((g for g in left if _same_shape(shape, g, size)
                      and (meshes is None or _same_content(shape, g, meshes))), None)
        if match is None:
            return False
        left.remove(match)
    return True


def _same_shape(a: Geometry, b: Geometry, size: float) -> bool:
    """The same shape, file and size (within TOLERANCE of the size itself) at the same
    pose (`same_pose` at the robots' `size`)."""
    return (a.shape == b.shape and a.filename == b.filename
            and close_vectors(a.size, b.size, "length") and same_pose(a.origin, b.origin, size))


def _same_content(a: Geometry, b: Geometry, meshes: tuple[Digests, Digests]) -> bool:
    """Whether two meshes' files hold the same bytes (True where either is unknown)."""
    if a.shape != "mesh":
        return True
    before, after = meshes[0].get(a.filename), meshes[1].get(b.filename)
    return before is None or after is None or before == after


def _content_words(shape: Geometry, digests: Digests) -> str:
    """A shape's words with its mesh file's digest: 'mesh arm.stl (content 3f2a91c0)'."""
    digest = digests.get(shape.filename) if shape.shape == "mesh" else None
    words = shape_words(shape)
    return words if digest is None else f"{words} (content {digest[:8]})"


def shape_words(shape: Geometry) -> str:
    """A shape in a few words: 'box 0.1 0.1 0.2 at (0, 0, 0.1)', 'mesh arm.stl'."""
    size = " ".join(f"{v:.6g}" for v in shape.size)
    what = f"mesh {shape.filename}" + (f" scale {size}" if size != "1 1 1" else "") \
        if shape.shape == "mesh" else f"{shape.shape} {size}"
    if any(shape.origin.xyz) or any(shape.origin.rpy):
        what += " at xyz " + " ".join(f"{v:.6g}" for v in shape.origin.xyz)
        if any(shape.origin.rpy):
            what += " rpy " + " ".join(f"{v:.6g}" for v in shape.origin.rpy)
    return what


def joint_changes(old: Joint, new: Joint, links: dict[str, str],
                  joints: dict[str, str], size: float = 0.0) -> Iterator[Change]:
    """The changed fields of one joint: type, parent, child, origin, axis, limits,
    dynamics, mimic (ends and mimic compared through the pairing; `size`: the robots'
    length scale [m])."""
    if links.get(old.parent) != new.parent:
        yield Change(new.name, "joint", "parent", old.parent, new.parent)
    if links.get(old.child) != new.child:
        yield Change(new.name, "joint", "child", old.child, new.child)
    for field, before, after in _joint_fields(old, new, joints, size):
        yield Change(new.name, "joint", field, before, after)


def _joint_fields(old: Joint, new: Joint, joints: dict[str, str], size: float
                  ) -> Iterator[tuple[str, Value, Value]]:
    """(field, old, new) of each joint parameter that differs."""
    if old.type != new.type:
        yield "type", old.type, new.type
    if not same_pose(old.origin, new.origin, size):
        yield "origin", _pose(old.origin), _pose(new.origin)
    if old.type != "fixed" and not close_vectors(old.axis, new.axis, "ratio"):
        yield "axis", list(old.axis), list(new.axis)
    kind = "length" if new.type == "prismatic" else "angle"
    for field, unit in (("lower", kind), ("upper", kind), ("effort", "torque"),
                        ("velocity", "ratio"), ("damping", "ratio"), ("friction", "torque")):
        before, after = getattr(old, field), getattr(new, field)
        if not close(before, after, unit):
            yield field, before, after
    if not _same_mimic(old, new, joints):
        yield "mimic", _mimic(old), _mimic(new)


def _same_mimic(old: Joint, new: Joint, joints: dict[str, str]) -> bool:
    a, b = old.mimic, new.mimic
    if a is None or b is None:
        return a is b
    return (joints.get(a.joint) == b.joint and close(a.multiplier, b.multiplier, "ratio")
            and close(a.offset, b.offset, "angle", ANGLE))


def _mimic(joint: Joint) -> dict[str, str | float] | None:
    mimic = joint.mimic
    return None if mimic is None else {"joint": mimic.joint, "multiplier": mimic.multiplier,
                                       "offset": mimic.offset}


def _pose(pose: Pose) -> dict[str, list[float]]:
    return {"xyz": list(pose.xyz), "rpy": list(pose.rpy)}
