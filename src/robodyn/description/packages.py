"""ROS package folders without ROS: `$(find pkg)`, `package://pkg/…` and what may be read.

A package NAME is found, in this order:

1. `--package-path NAME=DIR` (repeatable);
2. the robot file's own package: the nearest folder above it with a package.xml,
   under its `<name>` and under its folder name (example-robot-data's URDFs say
   `package://example-robot-data/…` while its package.xml says
   `example_robot_descriptions`);
3. each `ROS_PACKAGE_PATH` folder D in order: D itself if its package.xml names NAME,
   then D/NAME, then a crawl of D (at most 4 levels; hidden folders and folders with
   CATKIN_IGNORE, COLCON_IGNORE or AMENT_IGNORE skipped; no descent into a package);
4. a folder named NAME above the robot file, inside the folders already allowed.

Only the allowed roots may be read: the robot file's folder, its own package, every
`--package-path` folder and every `ROS_PACKAGE_PATH` folder. Paths are compared after
resolving symlinks, so a link to /etc inside a package is still outside.
"""

import os
import re
from collections.abc import Iterable, Mapping
from functools import cached_property
from pathlib import Path
from types import MappingProxyType
from typing import NamedTuple

from robodyn.errors import InputError

MAX_DEPTH = 4
IGNORE_MARKERS = ("CATKIN_IGNORE", "COLCON_IGNORE", "AMENT_IGNORE")
# Patterns compiled on first use (re caches them): most runs resolve no package.
_NAME = rb"<name>\s*([^<\s]+)\s*</name>"
_PACKAGE_NAME = r"^[A-Za-z0-9_][A-Za-z0-9_.\-]*$"
_SCHEME = r"^[A-Za-z][A-Za-z0-9+.-]*://"
_NONE: Mapping[str, str] = MappingProxyType({})


class ResolveError(Exception):
    """A package or file reference that cannot be resolved (one-line message).

    Attributes:
        refused: True when the target exists but lies outside the allowed folders.
    """

    def __init__(self, message: str, refused: bool = False) -> None:
        super().__init__(message)
        self.refused = refused


class Sources(NamedTuple):
    """Where a robot's files may come from: xacro arguments and package folders.

    Attributes:
        xacro_args: `<xacro:arg>` values by name.
        package_paths: package name → its folder (`--package-path NAME=DIR`).
        ros_package_path: the folders of ROS_PACKAGE_PATH, in order.
    """

    xacro_args: Mapping[str, str] = _NONE
    package_paths: Mapping[str, str] = _NONE
    ros_package_path: tuple[str, ...] = ()

    @classmethod
    def of(cls, xacro_args: Mapping[str, str] | None = None,
           package_paths: Mapping[str, str | os.PathLike] | None = None,
           environ: Mapping[str, str] | None = None) -> "Sources":
        """Checked sources; ROS_PACKAGE_PATH is read from `environ` (default os.environ).

        Raises:
            InputError: a package name that is not one, or a folder that does not exist.
        """
        folders = {}
        for name, folder in (package_paths or {}).items():
            if not re.match(_PACKAGE_NAME, name or ""):
                raise InputError(f"--package-path {name}={folder}: '{name}' is not a package "
                                 "name", "write NAME=DIR, e.g. my_robot_description=src/my_robot")
            if not os.path.isdir(Path(folder).expanduser()):  # False for a name too long
                raise InputError(f"--package-path {name}={folder}: {folder} is not a folder")
            folders[name] = str(real(Path(folder).expanduser()))
        arguments = {}
        for name, value in (xacro_args or {}).items():
            if not name or not isinstance(value, str | int | float):
                raise InputError(f"--xacro-arg {name!r}: expected NAME:=VALUE, VALUE text or a "
                                 "number")
            arguments[name] = str(value)
        ros = (os.environ if environ is None else environ).get("ROS_PACKAGE_PATH", "")
        return cls(arguments, folders,
                   tuple(d for d in ros.split(os.pathsep) if d))


def real(path: str | os.PathLike) -> Path:
    """The absolute path with every symlink resolved that can be: `Path.resolve()`, which
    raises RuntimeError on a symlink loop (Python < 3.13); here the loop's link is kept,
    and reading it then fails as a missing file does (ELOOP)."""
    return Path(os.path.realpath(os.path.abspath(path)))


def package_xml_name(folder: Path) -> str | None:
    """The `<name>` in folder/package.xml, read without an XML parser (no entities)."""
    try:
        with open(folder / "package.xml", "rb") as stream:
            data = stream.read(65536)
    except OSError:
        return None
    match = re.search(_NAME, data)
    return match.group(1).decode("utf-8", "replace") if match else None


def enclosing_package(path: Path, levels: int = 5) -> tuple[str, Path] | None:
    """(name, folder) of the nearest folder above `path` that holds a package.xml."""
    folder = real(path).parent
    for _ in range(levels):
        name = package_xml_name(folder)
        if name is not None:
            return name, folder
        if folder.parent == folder:
            return None
        folder = folder.parent
    return None


def is_within(path: Path, roots: Iterable[Path], resolved_roots: bool = False) -> bool:
    """Whether `path` (symlinks resolved) lies inside one of the roots (resolved, unless
    the caller says they are already)."""
    resolved = real(path)
    folders = roots if resolved_roots else (real(r) for r in roots)
    return any(resolved == root or root in resolved.parents for root in folders)


class PackageResolver:
    """Finds packages and mesh files for one robot file, inside its allowed roots.

    Args:
        top: the robot file (.urdf or .xacro).
        sources: the package folders given.
    """

    def __init__(self, top: Path, sources: Sources | None = None) -> None:
        self._given = Path(top)
        self._sources = sources or Sources()
        self._crawled: dict[Path, dict[str, Path]] = {}
        self._resolved: dict[str, Path | ResolveError] = {}

    # The folders are looked up when first needed (a run that reads no mesh never does).
    @cached_property
    def top(self) -> Path:
        return real(self._given)

    @cached_property
    def base_dir(self) -> Path:
        return self.top.parent

    @cached_property
    def explicit(self) -> dict[str, Path]:
        return {n: real(d) for n, d in self._sources.package_paths.items()}

    @cached_property
    def own(self) -> dict[str, Path]:
        found = enclosing_package(self.top)
        if found is None:
            return {}
        name, folder = found
        return {name: folder, folder.name: folder}

    @cached_property
    def search_dirs(self) -> list[Path]:
        return [real(d) for d in self._sources.ros_package_path
                if Path(d).is_dir()]

    def roots(self) -> list[Path]:
        """Every folder reads may happen in."""
        return [self.base_dir, *self.explicit.values(), *self.own.values(), *self.search_dirs]

    def find(self, name: str) -> Path:
        """The folder of package `name` (what `$(find name)` gives).

        Raises:
            ResolveError: no such package among the sources.
        """
        if not re.match(_PACKAGE_NAME, name or ""):
            raise ResolveError(f"'{name}' is not a package name")
        for table in (self.explicit, self.own):
            if name in table:
                return table[name]
        for folder in self.search_dirs:
            if package_xml_name(folder) == name:
                return folder
            if (folder / name).is_dir():
                return real(folder / name)
            hit = self._crawl(folder).get(name)
            if hit is not None:
                return real(hit)
        for folder in self.top.parents:
            if folder.name == name and is_within(folder, self.roots()):
                return folder
        searched = [f"--package-path {n}=…" for n in sorted(self.explicit)]
        searched += [str(d) for d in (*self.own.values(), *self.search_dirs)]
        raise ResolveError(f"package '{name}' not found" + (
            f" (searched {', '.join(dict.fromkeys(searched))})" if searched else
            " (give --package-path NAME=DIR or set ROS_PACKAGE_PATH)"))

    def _crawl(self, top: Path) -> dict[str, Path]:
        """Packages below a ROS_PACKAGE_PATH folder by their package.xml names (rospkg's crawl)."""
        if top in self._crawled:
            return self._crawled[top]
        found: dict[str, Path] = {}
        stack = [(top, 0)]
        while stack:
            folder, depth = stack.pop()
            try:
                entries = sorted(p for p in folder.iterdir() if p.is_dir() and not p.is_symlink())
            except OSError:
                continue
            for sub in entries:
                if sub.name.startswith(".") or any((sub / m).exists() for m in IGNORE_MARKERS):
                    continue
                name = package_xml_name(sub)
                if name is not None:
                    found.setdefault(name, sub)
                elif depth + 1 < MAX_DEPTH:
                    stack.append((sub, depth + 1))
        self._crawled[top] = found
        return found

    def resolve_uri(self, uri: str) -> Path:
        """A `<mesh filename>` → the file (see `_resolve_uri`), remembered."""
        if uri not in self._resolved:
            try:
                self._resolved[uri] = self._resolve_uri(uri)
            except ResolveError as exc:
                self._resolved[uri] = exc
        found = self._resolved[uri]
        if isinstance(found, ResolveError):
            raise found
        return found

    def _resolve_uri(self, uri: str) -> Path:
        """A `<mesh filename>` → the file, which must lie inside the allowed roots.

        Accepts `package://pkg/rel` (also `package:///pkg/rel`), `file:///abs`, absolute
        paths and paths relative to the robot file's folder.

        Raises:
            ResolveError: an unknown package, an unexpanded `$(…)`, another URI scheme,
                or (with `refused`) a file outside the allowed roots.
        """
        if "$(" in uri or "${" in uri:
            raise ResolveError(f"'{uri}' holds an unexpanded xacro substitution")
        if uri.startswith("package://"):
            name, _, relative = uri[len("package://"):].lstrip("/").partition("/")
            if not relative:
                raise ResolveError(f"'{uri}' names no file inside the package")
            root = self.find(name)
            path = real(root / relative)
            if not is_within(path, [root], resolved_roots=True):
                raise ResolveError(f"'{uri}' points outside package '{name}' ({path})",
                                   refused=True)
            return path
        if uri.startswith("file://"):
            path = Path(uri[len("file://"):])
        elif re.match(_SCHEME, uri):
            raise ResolveError(f"'{uri}': unsupported URI scheme")
        else:
            path = self.base_dir / uri
        path = real(path)
        if not is_within(path, self.roots(), resolved_roots=True):
            raise ResolveError(f"{path} is outside the allowed folders "
                               f"({', '.join(str(r) for r in dict.fromkeys(self.roots()))})",
                               refused=True)
        return path
