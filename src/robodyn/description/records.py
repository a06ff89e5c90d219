"""A robot description: what a URDF says, as immutable records of SI floats.

Every element keeps the line it came from, so findings and errors can point at it.
A description is built once per file (see `description.load.load_description`) and carries
the exact text it was built from, from which the Pinocchio model is built too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

Vec3 = tuple[float, float, float]

# The records are frozen dataclasses: immutable, compared by value (a description by what
# it says; `checks.fix` compares joints and origins), `dataclasses.replace` for a changed
# copy. Creating each class costs start-up time (Python 3.11 compiles every generated
# method: ~0.2 ms each; benchmarks/startup.py), so a record gets only the methods it uses:
# no slots (a URDF's few hundred records gain nothing measurable from them), and no
# generated __repr__ where the class writes its own.


@dataclass(frozen=True)
class Pose:
    """A placement relative to a parent frame: translation xyz in [m], rpy in [rad]."""

    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)

    def rotation(self) -> np.ndarray:
        """The 3×3 rotation of the URDF rpy convention, R = Rz(yaw) Ry(pitch) Rx(roll)."""
        r, p, y = self.rpy
        cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
        return np.array([
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ])


@dataclass(frozen=True)
class Location:
    """Where an element was written: its file and line, and what the line counts.

    Attributes:
        file: the file, as shown to the user (the robot file as named, an included
            xacro file relative to the working folder when inside it).
        line: the line, or None.
        kind: "urdf" (a line of the URDF), "xacro-source" (of the xacro file that
            wrote the element), "xacro-expansion" (of the expanded text: the source is
            unknown), or "" without a line.
        calls: for a xacro source, the macro calls that produced the element, innermost
            first: (file, line, macro name).
    """

    file: str
    line: int | None
    kind: str = "urdf"
    calls: tuple[tuple[str, int, str], ...] = ()


@dataclass(frozen=True)
class Inertial:
    """A link's mass properties.

    Attributes:
        mass: in [kg].
        origin: the centre of mass (xyz, [m]) and the axes of `inertia` (rpy), link frame.
        inertia: (ixx, ixy, ixz, iyy, iyz, izz) in [kg·m²], about the centre of mass.
        line: the line of <inertial>.
    """

    mass: float
    origin: Pose
    inertia: tuple[float, float, float, float, float, float]
    line: int | None = None

    def tensor(self) -> np.ndarray:
        """The 3×3 inertia tensor about the centre of mass, in the `origin` axes [kg·m²]."""
        ixx, ixy, ixz, iyy, iyz, izz = self.inertia
        return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


@dataclass(frozen=True)
class Geometry:
    """A visual or collision shape.

    Attributes:
        role: "visual" or "collision".
        shape: "box", "cylinder", "sphere" or "mesh".
        size: box (x, y, z), cylinder (radius, length), sphere (radius,) in [m];
            mesh: its scale.
        origin: placement in the link frame.
        filename: the mesh file as written, or "".
        line: the line of <visual>/<collision>.
    """

    role: str
    shape: str
    size: tuple[float, ...]
    origin: Pose
    filename: str = ""
    line: int | None = None


@dataclass(frozen=True)
class Link:
    """A URDF link: its mass properties (None when it has no <inertial>) and shapes."""

    name: str
    inertial: Inertial | None
    geometries: tuple[Geometry, ...] = ()
    line: int | None = None


@dataclass(frozen=True)
class Mimic:
    """q = multiplier · q_joint + offset."""

    joint: str
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class Joint:
    """A URDF joint.

    Attributes:
        name, type, parent, child: as in the URDF.
        origin: the child frame in the parent link frame.
        axis: unit axis in the joint frame (normalised, as Pinocchio does).
        lower, upper: position limits in [rad] or [m], None when absent.
        effort: in [N·m] or [N]; velocity: in [rad/s] or [m/s]; None when absent.
        damping: viscous friction in [N·m·s/rad] or [N·s/m].
        friction: Coulomb friction in [N·m] or [N].
        mimic: the joint this one follows, or None.
        line: the line of <joint>.
    """

    name: str
    type: str
    parent: str
    child: str
    origin: Pose = Pose()
    axis: Vec3 = (1.0, 0.0, 0.0)
    lower: float | None = None
    upper: float | None = None
    effort: float | None = None
    velocity: float | None = None
    damping: float = 0.0
    friction: float = 0.0
    mimic: Mimic | None = None
    line: int | None = None

    @property
    def moves(self) -> bool:
        """Whether the joint has a degree of freedom of its own (not fixed, not mimic)."""
        return self.type != "fixed" and self.mimic is None


@dataclass(frozen=True, repr=False)
class Description:
    """A whole robot as its URDF describes it; immutable, compared by what it says.

    Attributes:
        name: the robot's name.
        path: the file it was read from, as the user named it.
        source: the bytes it was read from (a xacro file: its expansion, UTF-8);
            `sha256` is their digest.
        links, joints: in document order.
        root: the root link.
        text: the exact URDF text Pinocchio builds its model from.
        problems: structural problems accepted in loading (cosmetic ones, and with
            `lenient` loading parts that were dropped), for `check` to report.
        notes: what a user should be told about the loading (skipped elements).
        source_map: for a xacro file, line of the expanded text → where the element
            starting there was written; None for a URDF.
        files: every file read (a xacro file's includes and YAML files too).
        packages: the `description.packages.PackageResolver` that finds its meshes.

    Two descriptions are equal when name, path, source, links, joints and root are.
    A changed copy is `dataclasses.replace(description, source_map={})`. (No slots: the
    cached properties below need the instance's dict.) Its repr is short (below).
    """

    name: str
    path: str
    source: bytes
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    root: str
    text: str = field(default="", compare=False)
    problems: tuple[Any, ...] = field(default=(), compare=False)
    notes: tuple[str, ...] = field(default=(), compare=False)
    source_map: dict[int, Location] | None = field(default=None, compare=False)
    files: tuple[str, ...] = field(default=(), compare=False)
    packages: Any = field(default=None, compare=False)

    def __repr__(self) -> str:
        return (f"Description(name={self.name!r}, path={self.path!r}, "
                f"links=<{len(self.links)}>, joints=<{len(self.joints)}>, root={self.root!r})")

    def locate(self, line: int | None) -> Location:
        """Where the element at `line` of `text` was written (xacro source if known)."""
        if line is None:
            return Location(self.path, None, "")
        if self.source_map is None:
            return Location(self.path, line)
        return self.source_map.get(line) or Location(self.path, line, "xacro-expansion")

    def where(self, line: int | None) -> str:
        """The element at `line` of `text` for a message: 'robot.urdf:12',
        'urdf/leg.xacro:12' or 'robot.urdf.xacro (line 40 of its xacro expansion)'."""
        from robodyn.errors import chain, where

        found = self.locate(line)
        return where(self.path, found.line, found.file, found.kind) + chain(found.calls, 1)

    @cached_property
    def sha256(self) -> str:
        """The SHA-256 digest of `source`, in hex."""
        import hashlib  # only reports show it; OpenSSL costs start-up time

        return hashlib.sha256(self.source).hexdigest()

    @cached_property
    def _links(self) -> dict[str, Link]:
        return {link.name: link for link in self.links}

    @cached_property
    def _joints(self) -> dict[str, Joint]:
        return {joint.name: joint for joint in self.joints}

    def link(self, name: str) -> Link:
        """The link of that name."""
        return self._links[name]

    def joint(self, name: str) -> Joint:
        """The joint of that name."""
        return self._joints[name]
