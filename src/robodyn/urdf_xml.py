"""Reading URDF text safely and checking its structure, with the line of every problem.

Untrusted URDFs are normal in CI, so the XML parser resolves no entities, loads no DTD
and fetches nothing; a document that declares entities is refused outright. Every
numeric attribute robodyn uses is checked here, so what reaches yourdfpy and Pinocchio
is well formed.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from robodyn.errors import URDFError

MAX_BYTES = 64 * 1024 * 1024
MAX_LINKS = 2000  # real robots have a few hundred; Pinocchio's parser slows superlinearly
MAX_MAGNITUDE = 1e12  # no SI quantity of a robot (kg, m, kg·m², N·m, rad/s) is larger
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")

# Numeric attributes: (element path below <link> or <joint>, attribute, count, required).
_LINK_NUMBERS = (
    ("inertial/origin", "xyz", 3, False),
    ("inertial/origin", "rpy", 3, False),
    ("inertial/mass", "value", 1, True),
    *(("inertial/inertia", name, 1, True) for name in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")),
    *((f"{role}/origin", a, 3, False) for role in ("visual", "collision") for a in ("xyz", "rpy")),
    *((f"{role}/geometry/box", "size", 3, True) for role in ("visual", "collision")),
    *((f"{role}/geometry/cylinder", a, 1, True) for role in ("visual", "collision")
      for a in ("radius", "length")),
    *((f"{role}/geometry/sphere", "radius", 1, True) for role in ("visual", "collision")),
    *((f"{role}/geometry/mesh", "scale", 3, False) for role in ("visual", "collision")),
)
_JOINT_NUMBERS = (
    ("origin", "xyz", 3, False),
    ("origin", "rpy", 3, False),
    ("axis", "xyz", 3, False),
    ("limit", "lower", 1, False),
    ("limit", "upper", 1, False),
    ("limit", "effort", 1, True),  # urdfdom, and so Pinocchio, require both
    ("limit", "velocity", 1, True),
    ("dynamics", "damping", 1, False),
    ("dynamics", "friction", 1, False),
    ("mimic", "multiplier", 1, False),
    ("mimic", "offset", 1, False),
)


def read_bytes(path: Path) -> bytes:
    """Read a URDF file, refusing what is missing, not a file, or unreasonably large."""
    shown = str(path)
    if not path.exists():
        raise URDFError(shown, None, "no such file", "give a .urdf path or a bundled robot's name",
                        rule="S001")
    if not path.is_file():
        raise URDFError(shown, None, "not a file", rule="S001")
    size = path.stat().st_size
    if size > MAX_BYTES:
        raise URDFError(shown, None, f"file of {size} bytes exceeds {MAX_BYTES} bytes",
                        rule="S001")
    try:
        return path.read_bytes()
    except OSError as exc:
        raise URDFError(shown, None, f"cannot read: {exc.strerror}", rule="S001") from exc


def parse_xml(data: bytes, path: str, *, comments: bool = False) -> Any:
    """Parse URDF bytes into an lxml root element, safely (comments kept if asked).

    Raises:
        URDFError: malformed XML, a DTD with entity declarations, or a root that is not
            <robot>.
    """
    from lxml import etree

    if b"<!ENTITY" in data:
        raise URDFError(
            path, data[: data.index(b"<!ENTITY")].count(b"\n") + 1,
            "the document declares a DTD or entities, which a URDF never needs",
            "remove the <!DOCTYPE …> block; robodyn does not expand entities", rule="S003",
        )
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=not comments,
        remove_pis=True,
    )
    try:
        root = etree.fromstring(data, parser=parser)
    except etree.XMLSyntaxError as exc:
        message = exc.msg if hasattr(exc, "msg") and exc.msg else str(exc)
        raise URDFError(path, exc.lineno, f"malformed XML: {message}", rule="S002") from exc
    except ValueError as exc:
        raise URDFError(path, None, f"malformed XML: {exc}", rule="S002") from exc
    if root is None:
        raise URDFError(path, None, "malformed XML: empty document", rule="S002")
    dtd = root.getroottree().docinfo.internalDTD
    if dtd is not None and (list(dtd.iterentities()) or list(dtd.elements())):
        raise URDFError(
            path, 1, "the document declares a DTD or entities, which a URDF never needs",
            "remove the <!DOCTYPE …> block; robodyn does not expand entities", rule="S003",
        )
    if any(isinstance(node, etree._Entity) for node in root.iter()):
        raise URDFError(path, 1, "the document uses entity references, which robodyn refuses",
                        rule="S003")
    if root.tag != "robot":
        raise URDFError(path, root.sourceline, f"the root element is <{root.tag}>, not <robot>")
    return root


def _describe(element: Any) -> str:
    """'link 'arm'' or 'joint 'elbow'' for the <link>/<joint> containing an element."""
    while element is not None and element.tag not in ("link", "joint"):
        element = element.getparent()
    if element is None:
        return "robot"
    return f"{element.tag} '{element.get('name', '?')}'"


def _number_error(owner: Any, element: Any, path: str, message: str,
                  hint: str | None = None) -> URDFError:
    """A problem with a numeric attribute of a <link> or <joint>."""
    return URDFError(path, element.sourceline, message, hint, rule="S005",
                     subject=owner.get("name"))


def _number_problems(owner: Any, specs: tuple, path: str) -> Iterator[URDFError]:
    """Problems with the numeric attributes below one <link> or <joint>."""
    for sub, attribute, count, required in specs:
        for element in owner.iterfind(sub):
            raw = element.get(attribute)
            where = f"{_describe(owner)}: <{element.tag} {attribute}=\"{raw}\">"
            if raw is None:
                if required:
                    yield _number_error(
                        owner, element, path,
                        f"{_describe(owner)}: <{element.tag}> lacks the attribute '{attribute}'",
                        "URDF requires it; write 0 if that is the value",
                    )
                continue
            fields = raw.split()
            if len(fields) != count:
                yield _number_error(owner, element, path, f"{where}: expected {count} numbers")
                continue
            for field in fields:
                try:
                    value = float(field)
                except ValueError:
                    yield _number_error(owner, element, path, f"{where}: '{field}' is not a number")
                    break
                if not math.isfinite(value):
                    yield _number_error(owner, element, path, f"{where}: '{field}' is not finite")
                    break
                if abs(value) > MAX_MAGNITUDE and element.tag != "limit":  # ±1e16: unlimited
                    yield _number_error(
                        owner, element, path, f"{where}: {field} exceeds {MAX_MAGNITUDE:g} in "
                        "magnitude: no robot has such a number, and it overflows the dynamics",
                        "write the value in SI units")
                    break


def structure_problems(root: Any, path: str) -> list[URDFError]:
    """Every structural problem of a parsed URDF, in document order.

    Covers: names of the robot, links and joints; duplicates; joint types; parent and
    child links that exist; the tree (one root, one parent per link, no cycle); mimic
    targets; every numeric attribute robodyn reads.
    """
    problems: list[URDFError] = []
    count = sum(1 for _ in root.iterfind("link"))
    if count > MAX_LINKS:
        return [URDFError(path, root.sourceline, f"the robot has {count} links; robodyn reads "
                          f"at most {MAX_LINKS}", "split the description")]
    if not root.get("name"):
        problems.append(URDFError(path, root.sourceline, "<robot> has no name attribute"))
    links: dict[str, Any] = {}
    for link in root.iterfind("link"):
        name = link.get("name")
        if not name:
            problems.append(URDFError(path, link.sourceline, "a <link> has no name"))
        elif name in links:
            problems.append(URDFError(
                path, link.sourceline, f"link '{name}' is defined twice",
                f"the first is at line {links[name].sourceline}", subject=name,
            ))
        else:
            links[name] = link
        problems.extend(_number_problems(link, _LINK_NUMBERS, path))
    if not links:
        problems.append(URDFError(path, root.sourceline, "the robot has no <link>"))
    joints: dict[str, Any] = {}
    parent_of: dict[str, tuple[str, str]] = {}  # child link -> (joint, parent link)
    for joint in root.iterfind("joint"):
        for problem in _joint_problems(joint, joints, links, parent_of, path):
            problem.subject = joint.get("name")
            problems.append(problem)
        problems.extend(_number_problems(joint, _JOINT_NUMBERS, path))
    for joint in joints.values():
        problems.extend(_axis_problems(joint, path))
        mimic = joint.find("mimic")
        if mimic is not None and mimic.get("joint") not in joints:
            problems.append(URDFError(
                path, mimic.sourceline,
                f"joint '{joint.get('name')}' mimics '{mimic.get('joint')}', which does not exist",
                "name an existing joint, or remove the <mimic>", subject=joint.get("name"),
                fatal=False,
            ))
    if links and not problems:
        problems.extend(_tree_problems(links, parent_of, path))
    return problems


def _joint_problems(
    joint: Any, joints: dict, links: dict, parent_of: dict[str, tuple[str, str]], path: str
) -> Iterator[URDFError]:
    """Problems of one <joint>: name, type, parent and child; records it if sound."""
    name = joint.get("name")
    line = joint.sourceline
    if not name:
        yield URDFError(path, line, "a <joint> has no name")
        return
    if name in joints:
        yield URDFError(path, line, f"joint '{name}' is defined twice",
                        f"the first is at line {joints[name].sourceline}")
        return
    kind = joint.get("type")
    if kind not in JOINT_TYPES:
        yield URDFError(path, line, f"joint '{name}' has type '{kind}'",
                        f"use one of {', '.join(JOINT_TYPES)}")
        return
    ends = {}
    for end in ("parent", "child"):
        element = joint.find(end)
        target = None if element is None else element.get("link")
        if target is None:
            yield URDFError(path, line, f"joint '{name}' has no <{end} link=…>")
            return
        if target not in links:
            yield URDFError(path, element.sourceline,
                            f"joint '{name}': {end} link '{target}' does not exist")
            return
        ends[end] = target
    if ends["child"] in parent_of:
        yield URDFError(path, line, f"joint '{name}': link '{ends['child']}' already has a "
                        f"parent joint '{parent_of[ends['child']][0]}'",
                        "a link is the child of exactly one joint")
        return
    joints[name] = joint
    parent_of[ends["child"]] = (name, ends["parent"])


def _axis_problems(joint: Any, path: str) -> Iterator[URDFError]:
    """A moving joint's <axis> must not be the zero vector."""
    axis = joint.find("axis")
    if axis is None or joint.get("type") not in ("revolute", "continuous", "prismatic"):
        return
    try:
        values = [float(v) for v in (axis.get("xyz") or "1 0 0").split()]
    except ValueError:
        return  # reported as a number problem
    if len(values) == 3 and not any(values):
        yield URDFError(path, axis.sourceline,
                        f"joint '{joint.get('name')}': <axis xyz=\"{axis.get('xyz')}\"> has "
                        "zero length, so the joint moves along nothing",
                        "give the unit axis of the joint, e.g. \"0 0 1\"", rule="S005",
                        subject=joint.get("name"))


def _tree_problems(
    links: dict, parent_of: dict[str, tuple[str, str]], path: str
) -> list[URDFError]:
    """One root link, and every link reachable from it without a cycle."""
    roots = [name for name in links if name not in parent_of]
    if not roots:
        return [URDFError(path, None, "every link has a parent: the joints form a cycle")]
    if len(roots) > 1:
        return [URDFError(path, links[roots[1]].sourceline,
                          f"more than one root link: {', '.join(roots)}",
                          "connect every link to the tree with a joint")]
    children: dict[str, list[str]] = {}
    for child, (_, parent) in parent_of.items():
        children.setdefault(parent, []).append(child)
    reached, stack = set(), [roots[0]]
    while stack:
        name = stack.pop()
        reached.add(name)
        stack.extend(children.get(name, []))
    cut_off = [name for name in links if name not in reached]
    if cut_off:
        joint = parent_of[cut_off[0]][0]
        return [URDFError(path, links[cut_off[0]].sourceline,
                          f"links {', '.join(cut_off)} form a cycle through joint '{joint}'",
                          "a URDF is a tree: remove the joint that closes the loop")]
    return []
