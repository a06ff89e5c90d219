"""Structural checks of a parsed URDF, with the line of every problem.

Every element and attribute robodyn or urdfdom (inside Pinocchio) reads is checked here,
with urdfdom's rules, so that what robodyn reads and what Pinocchio builds are one robot:
numbers in urdfdom's grammar (no `inf`, `1_000` or hex), required elements and
attributes present, names unique, one tree. Problems come in three weights:

- fatal: the robot cannot be built (a missing <mass>, a cycle, a bad number);
- dropped: an element that can be left out, changing the robot (a mimic of a missing
  joint): `check` reports it and judges the rest; a calculation refuses the file;
- cosmetic: a broken <visual> or <collision> that urdfdom skips: it changes no dynamics
  (rule S009, info).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING

from robodyn.errors import URDFError, inline, unsafe_characters

if TYPE_CHECKING:
    from lxml.etree import _Element

MAX_LINKS = 2000  # real robots have a few hundred; Pinocchio's parser slows superlinearly
MAX_MAGNITUDE = 1e12  # no SI quantity of a robot (kg, m, kg·m², N·m, rad/s) is larger
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
MOVING = ("revolute", "continuous", "prismatic")
NUMBER = r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z"  # urdfdom's grammar
# An attribute's numbers as urdfdom reads them: fields of NUMBER separated by spaces (only;
# urdfdom splits at spaces and skips empty fields). The same grammar, without ambiguity and
# possessive, so a hostile attribute of a million digits is matched in linear time.
_FIELD = r"[+-]?(?:[0-9]++(?:\.[0-9]*+)?|\.[0-9]++)(?:[eE][+-]?[0-9]++)?"
_NUMBERS = re.compile(rf" *+(?:{_FIELD}(?: ++{_FIELD})*+ *+)?+")
SHAPES = ("box", "cylinder", "sphere", "mesh")
# The bidirectional marks (ALM, LRM, RLM), embeddings, overrides and isolates.
_BIDI_MARKS = frozenset("\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e"
                        "\u2066\u2067\u2068\u2069")

# Numeric attributes: (element path below <link> or <joint>, attribute, count, required).
_LINK_NUMBERS = (
    ("inertial/origin", "xyz", 3, False),
    ("inertial/origin", "rpy", 3, False),
    ("inertial/mass", "value", 1, True),
    *(("inertial/inertia", name, 1, True) for name in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")),
)
_SHAPE_NUMBERS = (
    ("origin", "xyz", 3, False),
    ("origin", "rpy", 3, False),
    ("geometry/box", "size", 3, True),
    ("geometry/cylinder", "radius", 1, True),
    ("geometry/cylinder", "length", 1, True),
    ("geometry/sphere", "radius", 1, True),
    ("geometry/mesh", "scale", 3, False),
)
_JOINT_NUMBERS = (
    ("origin", "xyz", 3, False),
    ("origin", "rpy", 3, False),
    ("axis", "xyz", 3, False),
    ("limit", "lower", 1, False),
    ("limit", "upper", 1, False),
    ("limit", "effort", 1, True),  # urdfdom requires both
    ("limit", "velocity", 1, True),
    ("dynamics", "damping", 1, False),
    ("dynamics", "friction", 1, False),
    ("mimic", "multiplier", 1, False),
    ("mimic", "offset", 1, False),
    ("calibration", "rising", 1, False),
    ("calibration", "falling", 1, False),
    ("safety_controller", "soft_lower_limit", 1, False),
    ("safety_controller", "soft_upper_limit", 1, False),
    ("safety_controller", "k_position", 1, False),
    ("safety_controller", "k_velocity", 1, True),
)


def parse_numbers(raw: str) -> list[float] | None:
    """The numbers of an attribute in urdfdom's grammar, or None if one is not a number.

    urdfdom splits the text at spaces (only) and reads each non-empty field.
    """
    if _NUMBERS.fullmatch(raw) is None:
        return None
    return [float(field) for field in raw.split(" ") if field]


def describe(element: _Element) -> str:
    """'link 'arm'' or 'joint 'elbow'' for the <link>/<joint> containing an element."""
    while element is not None and element.tag not in ("link", "joint"):
        element = element.getparent()
    if element is None:
        return "robot"
    return f"{element.tag} '{element.get('name', '?')}'"


def structure_problems(root: _Element, path: str) -> list[URDFError]:
    """Every structural problem of a parsed URDF, in document order.

    Covers: names of the robot, links and joints; duplicates; joint types, limits and
    axes; parent and child links that exist; the tree (one root, one parent per link, no
    cycle); mimic targets; required elements; every numeric attribute.
    """
    count = sum(1 for _ in root.iterfind("link"))
    if count > MAX_LINKS:
        return [URDFError(path, root.sourceline, f"the robot has {count} links; robodyn reads "
                          f"at most {MAX_LINKS}", "split the description")]
    problems: list[URDFError] = []
    if not root.get("name"):
        problems.append(URDFError(path, root.sourceline, "<robot> has no name attribute"))
    links = _links(root, path, problems)
    joints: dict[str, _Element] = {}
    parent_of: dict[str, tuple[str, str]] = {}  # child link -> (joint, parent link)
    for joint in root.iterfind("joint"):
        for problem in _joint_problems(joint, joints, links, parent_of, path):
            problem.subject = joint.get("name")
            problems.append(problem)
        problems.extend(_number_problems(joint, _JOINT_ELEMENTS, path))
    for joint in joints.values():
        problems.extend(_axis_problems(joint, path))
        problems.extend(_mimic_problems(joint, joints, path))
    if links and not any(p.fatal for p in problems):
        problems.extend(_tree_problems(links, parent_of, path))
    return problems


def name_problems(root: _Element, path: str) -> list[URDFError]:
    """S016 (an error, not blocking: the robot is built as written): the robot, a link
    or a joint whose name holds a control character (a newline, a tab, ESC, C1), DEL,
    U+2028/9 or a bidirectional mark or override (U+202E reverses the text after it, the
    "Trojan Source" spoofing of what a reviewer reads). Each names the element and shows
    the name escaped, with the characters."""
    problems = []
    for element in (root, *root.iterfind("link"), *root.iterfind("joint")):
        name = element.get("name") or ""
        found = unsafe_characters(name)
        if not found:
            continue
        kind = "robot" if element is root else element.tag
        problems.append(URDFError(
            path, element.sourceline,
            f"{kind} '{inline(name)}' has {_characters(found)} in its name: "
            + ("it displays reordered or hidden (bidi spoofing), " if _bidi(found) else "")
            + "outputs show it escaped and a command line cannot easily type it",
            "rename it with printable characters only", rule="S016",
            subject=None if element is root else name, fatal=False))
    return problems


def _characters(found: list[str]) -> str:
    """'the characters U+202E RIGHT-TO-LEFT OVERRIDE, U+000A' for the characters found."""
    import unicodedata  # only for a hostile name: the gravity path never loads it

    named = [f"U+{ord(c):04X}" + (f" {unicodedata.name(c)}" if unicodedata.name(c, "") else "")
             for c in found]
    return ("the character " if len(named) == 1 else "the characters ") + ", ".join(named)


def _bidi(found: list[str]) -> bool:
    """Whether any of the characters is a bidirectional mark, embedding, override or
    isolate."""
    return any(c in _BIDI_MARKS for c in found)


def _links(root: _Element, path: str, problems: list[URDFError]) -> dict[str, _Element]:
    """The links by name, appending the problems of each to `problems`."""
    links: dict[str, _Element] = {}
    for link in root.iterfind("link"):
        name = link.get("name")
        if not name:
            problems.append(URDFError(path, link.sourceline, "a <link> has no name"))
        elif name in links:
            problems.append(URDFError(
                path, link.sourceline, f"link '{name}' is defined twice",
                f"the first is at line {links[name].sourceline}", subject=name))
        else:
            links[name] = link
        problems.extend(_inertial_problems(link, path))
        problems.extend(_number_problems(link, _LINK_ELEMENTS, path))
        for role in ("visual", "collision"):
            for shape in link.iterfind(role):
                problems.extend(shape_problems(link, shape, path))
    if not links:
        problems.append(URDFError(path, root.sourceline, "the robot has no <link>"))
    return links


def _inertial_problems(link: _Element, path: str) -> Iterator[URDFError]:
    """An <inertial> needs <mass> and <inertia>: urdfdom drops it otherwise (mass 0)."""
    inertial = link.find("inertial")
    if inertial is None:
        return
    for child in ("mass", "inertia"):
        if inertial.find(child) is None:
            yield URDFError(path, inertial.sourceline,
                            f"link '{link.get('name')}': <inertial> has no <{child}>",
                            f"add <{child} …/>; urdfdom would ignore the whole <inertial> "
                            "and take the link as massless", rule="S005",
                            subject=link.get("name"))


def shape_problems(link: _Element, shape: _Element, path: str) -> Iterator[URDFError]:
    """A <visual>/<collision> urdfdom cannot read: it is skipped (no effect on dynamics)."""
    name = link.get("name")
    where = f"link '{name}': <{shape.tag}>"

    def problem(message: str) -> URDFError:
        return URDFError(path, shape.sourceline, f"{where} {message}; urdfdom skips it",
                         rule="S009", subject=name, fatal=False, cosmetic=True)

    geometry = shape.find("geometry")
    if geometry is None:
        yield problem("has no <geometry>")
        return
    kinds = [child for child in geometry if isinstance(child.tag, str)]
    if not kinds:
        yield problem("has an empty <geometry>")
        return
    if kinds[0].tag not in SHAPES:
        yield problem(f"has a <{kinds[0].tag}> geometry, which URDF does not define "
                      f"({', '.join(SHAPES)})")
        return
    if kinds[0].tag == "mesh" and not kinds[0].get("filename"):
        yield problem("has a <mesh> without filename")
        return
    material = shape.find("material")
    if shape.tag == "visual" and material is not None and not material.get("name"):
        yield problem("has a <material> without name")
        return
    for problem_ in _number_problems(shape, _SHAPE_ELEMENTS, path, owner=link):
        problem_.fatal, problem_.cosmetic, problem_.rule = False, True, "S009"
        yield problem_


def _by_element(specs: tuple) -> tuple[tuple[str, tuple[tuple[str, int, bool], ...]], ...]:
    """The specs grouped by element path: (path, ((attribute, count, required), …))."""
    paths = dict.fromkeys(sub for sub, *_ in specs)
    return tuple((sub, tuple((a, c, r) for s, a, c, r in specs if s == sub)) for sub in paths)


_LINK_ELEMENTS, _SHAPE_ELEMENTS, _JOINT_ELEMENTS = (
    _by_element(specs) for specs in (_LINK_NUMBERS, _SHAPE_NUMBERS, _JOINT_NUMBERS))


def _number_problems(element: _Element, specs: tuple, path: str,
                     owner: _Element = None) -> Iterator[URDFError]:
    """Problems with the numeric attributes below an element (of a <link> or <joint>), in
    document order; `specs` grouped by `_by_element`."""
    owner = element if owner is None else owner
    name = owner.get("name")
    for sub, attributes in specs:
        for node in element.iterfind(sub):
            for attribute, count, required in attributes:
                raw = node.get(attribute)
                if raw is None:
                    if required:
                        yield URDFError(path, node.sourceline,
                                        f"{describe(owner)}: <{node.tag}> lacks the attribute "
                                        f"'{attribute}'", "URDF requires it; write 0 if that "
                                        "is the value", rule="S005", subject=name)
                    continue
                message = _number_message(raw, count, node.tag != "limit")
                if message is not None:
                    yield URDFError(path, node.sourceline,
                                    f"{describe(owner)}: <{node.tag} {attribute}=\"{raw}\">: "
                                    f"{message}", "write plain decimal numbers in SI units, "
                                    "separated by spaces", rule="S005", subject=name)


def _number_message(raw: str, count: int, bounded: bool) -> str | None:
    """What is wrong with an attribute's numbers, or None."""
    if count == 1 and raw.strip() and raw != raw.rstrip():
        return "a space after the number (urdfdom then reads no number at all)"
    values = parse_numbers(raw)
    if values is None:
        bad = next(f for f in raw.split(" ") if f and re.match(NUMBER, f) is None)
        return f"'{bad}' is not a number"
    if len(values) != count:
        return f"expected {count} number{'s' * (count > 1)}, got {len(values)}"
    for value in values:
        if not math.isfinite(value):
            return f"'{raw}' is not a finite number"
        if bounded and abs(value) > MAX_MAGNITUDE:  # limits may use ±1e16 for "none"
            return (f"{value:g} exceeds {MAX_MAGNITUDE:g} in magnitude: no robot has such "
                    "a number, and it overflows the dynamics")
    return None


def _joint_problems(
    joint: _Element, joints: dict, links: dict, parent_of: dict[str, tuple[str, str]], path: str
) -> Iterator[URDFError]:
    """Problems of one <joint>: name, type, limits, parent and child; records it if sound."""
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
    if kind in ("revolute", "prismatic") and joint.find("limit") is None:
        yield URDFError(path, line, f"{kind} joint '{name}' has no <limit>",
                        "URDF requires <limit lower upper effort velocity> on revolute and "
                        "prismatic joints", rule="S005")
    ends = {}
    for end in ("parent", "child"):
        element = joint.find(end)
        target = None if element is None else element.get("link")
        if target is None:
            yield URDFError(path, line, f"joint '{name}' has no <{end} link=…>")
            return
        if target not in links:
            yield URDFError(path, element.sourceline,
                            f"joint '{name}': {end} link '{target}' does not exist",
                            _closest(target, links))
            return
        ends[end] = target
    if ends["child"] in parent_of:
        yield URDFError(path, line, f"joint '{name}': link '{ends['child']}' already has a "
                        f"parent joint '{parent_of[ends['child']][0]}'",
                        "a link is the child of exactly one joint")
        return
    joints[name] = joint
    parent_of[ends["child"]] = (name, ends["parent"])


def _closest(name: str, names: Iterable[str]) -> str:
    """'did you mean …?' for a name that does not exist."""
    import difflib  # only for a wrong name: the gravity path never loads difflib

    close = difflib.get_close_matches(name, list(names), n=1)
    return f"did you mean '{close[0]}'?" if close else "check the spelling"


def _axis_problems(joint: _Element, path: str) -> Iterator[URDFError]:
    """A moving joint's <axis> must have a non-zero xyz (urdfdom reads none as zero)."""
    axis = joint.find("axis")
    if axis is None or joint.get("type") not in MOVING:
        return
    raw = axis.get("xyz")
    values = parse_numbers(raw) if raw is not None else [0.0, 0.0, 0.0]
    if values is None or len(values) != 3:
        return  # reported as a number problem
    if not any(values):
        shown = "<axis> without xyz" if raw is None else f"<axis xyz=\"{raw}\">"
        yield URDFError(path, axis.sourceline,
                        f"joint '{joint.get('name')}': {shown} is the zero vector (urdfdom "
                        "reads a missing xyz as 0 0 0), so the joint moves along nothing",
                        "give the unit axis of the joint, e.g. xyz=\"0 0 1\"", rule="S005",
                        subject=joint.get("name"))


def _mimic_problems(joint: _Element, joints: dict, path: str) -> Iterator[URDFError]:
    """A <mimic> names an existing joint (a missing one is dropped, not fatal)."""
    mimic = joint.find("mimic")
    if mimic is None:
        return
    name, target = joint.get("name"), mimic.get("joint")
    if not target:
        yield URDFError(path, mimic.sourceline, f"joint '{name}': <mimic> names no joint",
                        "write <mimic joint=\"…\"/>", rule="S004", subject=name)
    elif target not in joints:
        yield URDFError(path, mimic.sourceline,
                        f"joint '{name}' mimics '{target}', which does not exist",
                        f"name an existing joint, or remove the <mimic>; "
                        f"{_closest(target, joints)}", subject=name, fatal=False)


def _tree_problems(
    links: dict, parent_of: dict[str, tuple[str, str]], path: str
) -> list[URDFError]:
    """One root link, and every link reachable from it without a cycle."""
    roots = [name for name in links if name not in parent_of]
    if not roots:
        return [URDFError(path, None, "every link has a parent: the joints form a cycle")]
    if len(roots) > 1:
        return [URDFError(path, links[roots[1]].sourceline,
                          f"more than one root link: {', '.join(roots[:10])}"
                          + (f" and {len(roots) - 10} more" if len(roots) > 10 else ""),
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
                          f"links {', '.join(cut_off[:10])} form a cycle through joint "
                          f"'{joint}'", "a URDF is a tree: remove the joint that closes the "
                          "loop")]
    return []
