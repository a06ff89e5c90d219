"""Loading a URDF into a `Description`: read once, parse safely, convert, cache.

The file is parsed by lxml with entities off, checked (`urdf_xml`), and converted by
yourdfpy from that same tree. yourdfpy takes ~1 s to import, so the result is cached
as JSON under the SHA-256 of the file's bytes: the same bytes always give the same
description, and a changed file is parsed anew.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from functools import cache
from pathlib import Path
from typing import Any

from robodyn import __version__
from robodyn.description import Description, Geometry, Inertial, Joint, Link, Mimic, Pose
from robodyn.errors import URDFError
from robodyn.samples import resolve_robot
from robodyn.units import cache_dir
from robodyn.urdf_xml import parse_xml, read_bytes, structure_problems

_CACHE_FORMAT = 1


def load_description(robot: str, *, use_cache: bool = True,
                     lenient: bool = False) -> Description:
    """Load the URDF a ROBOT argument names (a path or a bundled robot's name).

    Args:
        robot: a path to a .urdf file or the name of a bundled sample robot.
        use_cache: whether to use the on-disk cache of parsed descriptions.
        lenient: accept problems that leave the description usable (a mimic of a missing
            joint: the mimic is dropped). Such descriptions are never cached.

    Returns:
        The checked description.

    Raises:
        InputError: unreadable file, malformed XML, or an invalid robot description
            (the first problem found, with file and line).
    """
    path = resolve_robot(robot)
    data = read_bytes(path)
    shown = robot if Path(robot).exists() else str(path)
    text = _decode(data, shown)
    digest = hashlib.sha256(data).hexdigest()
    use_cache = use_cache and not os.environ.get("ROBODYN_NO_CACHE")
    if use_cache and (cached := _read_cache(digest, text, shown)) is not None:
        return cached
    description, flawless = parse_description(data, text, shown, digest, lenient=lenient)
    if use_cache and flawless:
        _write_cache(description)
    return description


def _decode(data: bytes, path: str) -> str:
    """The file's text: UTF-8, or the encoding its XML declaration names."""
    import re

    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        declared = re.match(rb"""\s*<\?xml[^>]*encoding=["']([A-Za-z0-9._-]+)["']""", data)
        if declared is None:
            raise URDFError(path, None, f"not UTF-8 text (byte {exc.start})", rule="S001",
                            hint="save the file as UTF-8, or declare its encoding") from exc
        encoding = declared.group(1).decode("ascii")
        try:
            return data.decode(encoding)
        except (LookupError, UnicodeDecodeError) as error:
            raise URDFError(path, 1, f"neither UTF-8 nor its declared encoding {encoding}",
                            rule="S001") from error


def parse_description(data: bytes, text: str, path: str, digest: str,
                      lenient: bool = False) -> tuple[Description, bool]:
    """Parse and check URDF bytes, and convert them with yourdfpy (no cache).

    Returns:
        The description, and whether the file had no problem at all.
    """
    root = parse_xml(data, path)
    problems = structure_problems(root, path)
    if problems and not (lenient and all(not p.fatal for p in problems)):
        raise next(p for p in problems if p.fatal or not lenient)
    for problem in problems:  # non-fatal: a mimic of a missing joint
        joint = next(j for j in root.iterfind("joint") if j.get("name") == problem.subject)
        joint.remove(joint.find("mimic"))
    from yourdfpy import URDF

    try:
        robot = URDF._parse_robot(xml_element=root)
    except Exception as exc:  # yourdfpy raises bare KeyError/TypeError on odd input
        detail = f"{type(exc).__name__}: {exc}"
        raise URDFError(path, None, f"yourdfpy cannot read it: {detail}") from exc
    lines = {(e.tag, e.get("name")): e.sourceline for e in root if e.tag in ("link", "joint")}
    inertial_lines = {
        e.get("name"): e.find("inertial").sourceline
        for e in root.iterfind("link") if e.find("inertial") is not None
    }
    geometry_lines = {
        e.get("name"): {role: [g.sourceline for g in e.iterfind(role)]
                        for role in ("visual", "collision")}
        for e in root.iterfind("link")
    }
    links = tuple(
        _link(link, lines[("link", link.name)], inertial_lines.get(link.name),
              geometry_lines[link.name])
        for link in robot.links
    )
    joints = tuple(_joint(joint, lines[("joint", joint.name)]) for joint in robot.joints)
    children = {joint.child for joint in joints}
    root_link = next(link.name for link in links if link.name not in children)
    return Description(robot.name, path, digest, links, joints, root_link, text), not problems


def _pose(matrix: Any) -> Pose:
    """A Pose from yourdfpy's 4×4 homogeneous matrix (None: identity)."""
    if matrix is None:
        return Pose()
    import numpy as np

    rotation = np.asarray(matrix)[:3, :3]
    pitch = float(np.arcsin(np.clip(-rotation[2, 0], -1.0, 1.0)))
    if abs(rotation[2, 0]) < 1.0 - 1e-12:
        roll = float(np.arctan2(rotation[2, 1], rotation[2, 2]))
        yaw = float(np.arctan2(rotation[1, 0], rotation[0, 0]))
    else:  # gimbal lock: put the whole rotation about z into yaw
        roll = 0.0
        yaw = float(np.arctan2(-rotation[0, 1], rotation[1, 1]))
    xyz = tuple(float(v) for v in np.asarray(matrix)[:3, 3])
    return Pose(xyz, (roll, pitch, yaw))  # type: ignore[arg-type]


def _link(link: Any, line: int, inertial_line: int | None, shape_lines: dict) -> Link:
    """Convert a yourdfpy Link; `shape_lines` maps "visual"/"collision" to their lines."""
    inertial = None
    if link.inertial is not None:
        tensor = link.inertial.inertia
        inertial = Inertial(
            mass=float(link.inertial.mass),
            origin=_pose(link.inertial.origin),
            inertia=tuple(float(tensor[i, j]) for i, j in  # type: ignore[arg-type]
                          ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))),
            line=inertial_line,
        )
    shapes = [
        _geometry(role, item, item_line)
        for role, items in (("visual", link.visuals), ("collision", link.collisions))
        for item, item_line in zip(items, shape_lines[role], strict=True)
    ]
    return Link(link.name, inertial, tuple(g for g in shapes if g is not None), line)


def _geometry(role: str, item: Any, line: int | None) -> Geometry | None:
    """Convert a yourdfpy Visual or Collision; None when it has no geometry."""
    geometry = item.geometry
    if geometry is None:
        return None
    origin = _pose(item.origin)
    if geometry.box is not None:
        return Geometry(role, "box", tuple(float(v) for v in geometry.box.size), origin, "", line)
    if geometry.cylinder is not None:
        size = (float(geometry.cylinder.radius), float(geometry.cylinder.length))
        return Geometry(role, "cylinder", size, origin, "", line)
    if geometry.sphere is not None:
        return Geometry(role, "sphere", (float(geometry.sphere.radius),), origin, "", line)
    if geometry.mesh is not None:
        scale = geometry.mesh.scale
        if scale is None:
            scale = (1.0, 1.0, 1.0)
        elif not hasattr(scale, "__len__"):
            scale = (scale,) * 3
        return Geometry(role, "mesh", tuple(float(v) for v in scale), origin,
                        str(geometry.mesh.filename), line)
    return None


def _joint(joint: Any, line: int) -> Joint:
    """Convert a yourdfpy Joint."""
    limit, dynamics, mimic = joint.limit, joint.dynamics, joint.mimic
    def number(value: Any) -> float | None:
        return None if value is None else float(value)

    return Joint(
        name=joint.name,
        type=joint.type,
        parent=joint.parent,
        child=joint.child,
        origin=_pose(joint.origin),
        axis=tuple(float(v) for v in joint.axis),  # type: ignore[arg-type]
        lower=None if limit is None else number(limit.lower),
        upper=None if limit is None else number(limit.upper),
        effort=None if limit is None else number(limit.effort),
        velocity=None if limit is None else number(limit.velocity),
        damping=0.0 if dynamics is None else float(dynamics.damping or 0.0),
        friction=0.0 if dynamics is None else float(dynamics.friction or 0.0),
        mimic=None if mimic is None else Mimic(
            mimic.joint,
            1.0 if mimic.multiplier is None else float(mimic.multiplier),
            0.0 if mimic.offset is None else float(mimic.offset),
        ),
        line=line,
    )


@cache
def _parser_digest() -> str:
    """A digest of the code that reads and checks URDFs: a change to it empties the cache."""
    folder = Path(__file__).parent
    code = hashlib.sha256()
    for name in ("urdf_xml.py", "loading.py", "description.py"):
        code.update((folder / name).read_bytes())
    return code.hexdigest()[:16]


def _cache_file(digest: str) -> Path:
    """Where the description of a file with this digest is cached."""
    key = f"{digest}-{__version__}-{_CACHE_FORMAT}-{_parser_digest()}"
    return Path(cache_dir()) / "descriptions" / f"{key}.json"


def _read_cache(digest: str, text: str, path: str) -> Description | None:
    """The cached description of these bytes, or None (absent or unreadable cache)."""
    try:
        data = json.loads(_cache_file(digest).read_text(encoding="utf-8"))
        description = Description.from_dict(data, text, path)
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return description if description.sha256 == digest else None


def _write_cache(description: Description) -> None:
    """Store a description atomically; a cache that cannot be written is skipped."""
    target = _cache_file(description.sha256)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(
            "w", dir=target.parent, delete=False, suffix=".tmp", encoding="utf-8"
        ) as handle:
            json.dump(description.to_dict(), handle)
        os.replace(handle.name, target)
    except OSError:
        return
