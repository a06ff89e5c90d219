"""Loading a URDF into a `Description`: read once, parse safely, check, convert.

The bytes are read once and decoded (a xacro file is expanded first, in a sandbox, and
its elements keep the xacro lines that wrote them); lxml parses the text with DTDs
refused; `structure` checks every element and number with urdfdom's rules; the same
tree is converted here into immutable records of SI floats, and the same text is what
Pinocchio builds its model from. Nothing is cached: parsing a few hundred links takes
milliseconds, and an answer can never come from a stale or poisoned cache.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from robodyn.description.packages import PackageResolver, Sources
from robodyn.description.records import (
    Description,
    Geometry,
    Inertial,
    Joint,
    Link,
    Location,
    Mimic,
    Pose,
)
from robodyn.description.samples import resolve_robot
from robodyn.description.structure import (
    SHAPES,
    name_problems,
    parse_numbers,
    shape_problems,
    structure_problems,
)
from robodyn.description.xml import declaration_problem, decode, parse_xml, read_bytes
from robodyn.errors import URDFError

if TYPE_CHECKING:
    from lxml.etree import _Element

    from robodyn.description.xacro.expansion import Expansion


def load_description(robot: str, *, lenient: bool = False,
                     sources: Sources | None = None) -> Description:
    """Load the robot a ROBOT argument names: a .urdf, a .xacro, or a bundled robot.

    A `.xacro` file (and a `.urdf` that still holds xacro macros or `${…}`) is expanded
    in the sandbox of `description.xacro.expansion`; its elements then point at the xacro
    lines that wrote them.

    Args:
        robot: a path to a .urdf or .urdf.xacro file or the name of a bundled robot.
        lenient: accept problems that leave a usable description (a mimic of a missing
            joint: the mimic is dropped), as `check` does to judge the rest of a file.
            Cosmetic problems (a broken <visual>) are always accepted, as notes.
        sources: xacro arguments and package folders (default: ROS_PACKAGE_PATH only).

    Returns:
        The checked description; `notes` says what was skipped or assumed.

    Raises:
        InputError: unreadable file, malformed XML, a failed xacro expansion, or an
            invalid robot description (the first problem found, with file and line).
    """
    path, notes = resolve_robot(robot)
    shown = robot if path == Path(robot) else str(path)
    sources = Sources.of() if sources is None else sources
    data = read_bytes(path)  # also for a xacro file: unreadable files fail alike
    packages = PackageResolver(path, sources)
    if not is_xacro(path):
        text = decode(data, shown)
        root = parse_xml(text, shown)
        if not _unexpanded(root):
            return _describe(text, root, shown, data, lenient,
                             notes, packages=packages, files=(shown,))
        notes += (f"{shown} uses xacro macros: expanded with xacro",)
    # Dispatch point: only a xacro file loads the expansion (subprocess, tempfile, json).
    from robodyn.description.xacro.expansion import expand_xacro

    expansion = expand_xacro(path, shown, sources)
    return _from_expansion(expansion, shown, lenient, notes, packages)


def is_xacro(path: Path) -> bool:
    """Whether a file is xacro input by its name (`robot.urdf.xacro`, `robot.xacro`)."""
    return path.name.lower().endswith(".xacro")


def _from_expansion(expansion: Expansion, shown: str, lenient: bool, notes: tuple[str, ...],
                    packages: PackageResolver) -> Description:
    """The description of a xacro file's expansion, its lines mapped to the xacro source."""
    text = expansion.text
    try:
        root = parse_xml(text, shown)
    except URDFError as exc:
        raise _relocated(exc, {}) from exc
    elements = [e for e in root.iter() if isinstance(e.tag, str)]
    source_map = {} if len(elements) != len(expansion.sources) else {
        e.sourceline: s for e, s in zip(elements, expansion.sources, strict=True)
        if s is not None}
    notes += tuple(f"xacro: {w}" for w in expansion.warnings)
    return _describe(text, root, shown, text.encode(), lenient,
                     notes, packages=packages, files=expansion.files, source_map=source_map)


def parse_description(data: bytes, path: str, *, lenient: bool = False,
                      notes: tuple[str, ...] = ()) -> Description:
    """Parse, check and convert URDF bytes; `path` names them in messages.

    Raises:
        URDFError: as `load_description`; xacro text is refused (it needs its files).
    """
    text = decode(data, path)
    root = parse_xml(text, path)
    if _unexpanded(root):
        raise URDFError(path, root.sourceline, "this is xacro text, not a URDF",
                        "give robodyn the .xacro file itself, which it expands", rule="S010")
    return _describe(text, root, path, data, lenient, notes)


def _describe(text: str, root: _Element, path: str, source: bytes, lenient: bool,
              notes: tuple[str, ...], *, packages: PackageResolver | None = None,
              files: tuple[str, ...] = (),
              source_map: dict[int, Location] | None = None) -> Description:
    """Check a parsed tree and convert it; problems point at the xacro source if any."""
    problems = structure_problems(root, path)
    if source_map is not None:
        problems = [_relocated(p, source_map) for p in problems]
    blocking = [p for p in problems if p.fatal or not (lenient or p.cosmetic)]
    if blocking:
        blocking[0].problems = tuple(problems)
        raise blocking[0]
    dropped = {p.subject for p in problems if not p.fatal and not p.cosmetic}
    cosmetic = [p for p in problems if p.cosmetic]
    if cosmetic:
        more = f" and {len(cosmetic) - 1} more (robodyn check lists them)" if len(cosmetic) > 1 \
            else ""
        notes = (*notes, f"{cosmetic[0]} (skipped{more})")
    declaration = declaration_problem(text, path)
    if declaration is not None:  # read as XML 1.0: a warning, nothing left out
        problems = [declaration, *problems]
        notes = (*notes, str(declaration))
    named = name_problems(root, path)  # built as written: a finding, nothing left out
    if named:
        if source_map is not None:
            named = [_relocated(p, source_map) for p in named]
        problems = [*problems, *named]
        more = f" (and {len(named) - 1} more: robodyn check lists them)" if len(named) > 1 \
            else ""
        notes = (*notes, f"{named[0]}{more}")
    links = tuple(_link(element, bool(cosmetic)) for element in root.iterfind("link"))
    joints = tuple(_joint(element, element.get("name") in dropped)
                   for element in root.iterfind("joint"))
    children = {joint.child for joint in joints}
    root_link = next(link.name for link in links if link.name not in children)
    return Description(
        name=root.get("name"), path=path, source=source, links=links, joints=joints,
        root=root_link, text=text, problems=tuple(problems), notes=notes,
        source_map=source_map, files=files, packages=packages)


def _relocated(problem: URDFError, source_map: dict[int, Location]) -> URDFError:
    """A problem found in a xacro expansion, pointed at the xacro line that wrote it."""
    found = source_map.get(problem.line) if problem.line is not None else None
    if found is None:
        found = Location(problem.path, problem.line,
                         "xacro-expansion" if problem.line is not None else "")
    moved = URDFError(problem.path, found.line, problem.detail, problem.hint, problem.rule,
                      problem.subject, problem.fatal, problem.cosmetic,
                      None if found.file == problem.path else found.file, found.kind,
                      found.calls)
    return moved


def _unexpanded(root: _Element) -> bool:
    """Whether a document still needs xacro: macros, properties or ${…} in link/joint values."""
    for element in root.iter():
        tag = element.tag if isinstance(element.tag, str) else ""
        if "xacro" in tag and tag.rsplit("}", 1)[-1] in ("property", "macro", "arg"):
            return True
    return any("${" in value for element in root.iter("link", "joint")
               for node in element.iter() for value in node.attrib.values())


def _vector(element: _Element, attribute: str, default: tuple[float, ...]) -> tuple[float, ...]:
    """An attribute's checked numbers, or the default when the element or it is absent."""
    raw = None if element is None else element.get(attribute)
    if raw is None:
        return default
    values = parse_numbers(raw)
    assert values is not None  # structure_problems refused anything else
    return tuple(values)


def _scalar(element: _Element, attribute: str, default: float | None) -> float | None:
    values = _vector(element, attribute, () if default is None else (default,))
    return values[0] if values else None


def _pose(element: _Element) -> Pose:
    """The <origin> below an element (identity when absent)."""
    origin = None if element is None else element.find("origin")
    return Pose(_vector(origin, "xyz", (0.0,) * 3), _vector(origin, "rpy", (0.0,) * 3))  # type: ignore[arg-type]


def _link(element: _Element, some_unreadable: bool) -> Link:
    """A <link>: its inertial (None when absent) and its readable shapes (when the
    structure check found `some_unreadable` shapes in the file, those are left out)."""
    inertial = None
    node = element.find("inertial")
    if node is not None:
        tensor = node.find("inertia")
        inertial = Inertial(
            mass=float(_scalar(node.find("mass"), "value", None)),  # type: ignore[arg-type]
            origin=_pose(node),
            inertia=tuple(float(_scalar(tensor, name, None))  # type: ignore[arg-type]
                          for name in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")),
            line=node.sourceline,
        )
    shapes = [_geometry(shape) for role in ("visual", "collision")
              for shape in element.iterfind(role)
              if not (some_unreadable and any(shape_problems(element, shape, "")))]
    return Link(element.get("name"), inertial, tuple(g for g in shapes if g is not None),
                element.sourceline)


def _geometry(shape: _Element) -> Geometry | None:
    """A <visual>/<collision> shape, or None when urdfdom would skip it."""
    geometry = shape.find("geometry")
    kinds = [] if geometry is None else [c for c in geometry if isinstance(c.tag, str)]
    if not kinds or kinds[0].tag not in SHAPES:
        return None
    node, origin = kinds[0], _pose(shape)
    if node.tag == "box":
        size = _vector(node, "size", ())
    elif node.tag == "cylinder":
        size = (_scalar(node, "radius", None), _scalar(node, "length", None))  # type: ignore[assignment]
    elif node.tag == "sphere":
        size = (_scalar(node, "radius", None),)  # type: ignore[assignment]
    else:
        if not node.get("filename"):
            return None
        return Geometry(shape.tag, "mesh", _vector(node, "scale", (1.0,) * 3), origin,
                        node.get("filename"), shape.sourceline)
    if any(value is None for value in size):
        return None
    return Geometry(shape.tag, node.tag, size, origin, "", shape.sourceline)


def _joint(element: _Element, drop_mimic: bool) -> Joint:
    """A <joint>, its axis normalised as Pinocchio does; its mimic unless dropped."""
    limit, dynamics, mimic = (element.find(tag) for tag in ("limit", "dynamics", "mimic"))
    axis = _vector(element.find("axis"), "xyz", (1.0, 0.0, 0.0))
    norm = sum(v * v for v in axis) ** 0.5
    if norm > 0:
        axis = tuple(v / norm for v in axis)
    has_limit = limit is not None
    return Joint(
        name=element.get("name"),
        type=element.get("type"),
        parent=element.find("parent").get("link"),
        child=element.find("child").get("link"),
        origin=_pose(element),
        axis=axis,  # type: ignore[arg-type]
        lower=_scalar(limit, "lower", None) if has_limit else None,
        upper=_scalar(limit, "upper", None) if has_limit else None,
        effort=_scalar(limit, "effort", None) if has_limit else None,
        velocity=_scalar(limit, "velocity", None) if has_limit else None,
        damping=float(_scalar(dynamics, "damping", 0.0)),  # type: ignore[arg-type]
        friction=float(_scalar(dynamics, "friction", 0.0)),  # type: ignore[arg-type]
        mimic=None if mimic is None or drop_mimic else Mimic(
            mimic.get("joint"), float(_scalar(mimic, "multiplier", 1.0)),  # type: ignore[arg-type]
            float(_scalar(mimic, "offset", 0.0))),  # type: ignore[arg-type]
        line=element.sourceline,
    )
