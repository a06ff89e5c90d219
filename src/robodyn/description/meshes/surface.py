"""Mesh files a URDF names: found inside the allowed folders, read safely, cached per run.

`mesh_file` resolves a `<mesh filename>` (package://, file://, relative, absolute) with
the description's `packages.PackageResolver` and refuses what must not be opened: a file
outside the allowed folders, anything but a regular file, more than 64 MiB. `read_mesh`
reads the bytes itself and parses them (`mesh_readers`: STL, OBJ and COLLADA without
trimesh), so no mesh can make a reader open textures or material files elsewhere; a
COLLADA file that declares entities is refused, and its `<unit meter>` is applied.
Meshes are cached by their content for the whole run (a digest of the bytes, read once
per path, size and modification time): robot variants that share mesh files, and
packages that ship copies of the same mesh, read and parse each only once.
"""

from __future__ import annotations

import errno
import hashlib
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robodyn.description.meshes.readers import TooLarge, Unreadable, as_utf8, read_triangles
from robodyn.description.packages import PackageResolver, ResolveError
from robodyn.files import note_read

MAX_MESH_BYTES = 64 * 1024 * 1024
FORMATS = {".stl": "stl", ".obj": "obj", ".dae": "dae", ".ply": "ply", ".off": "off",
           ".glb": "glb", ".gltf": "gltf"}
_UNIT = re.compile(rb"<unit\b[^>]*\bmeter\s*=\s*[\"']([^\"']+)[\"']")
_ENTITY = re.compile(rb"<!ENTITY|<!DOCTYPE", re.I)
_CACHE: dict[tuple[str, str], Surface] = {}  # (digest, format) → its surface
_DIGESTS: dict[tuple[str, int, int], str] = {}  # file_key → the digest of its bytes
_CACHED_FACES = [0]
MAX_CACHED_FACES = 20_000_000
MAX_DIGESTS = 100_000
MERGE_DIGITS = 8  # corners closer than 1e-8 (file units) are one vertex


@dataclass(frozen=True)
class Surface:
    """A mesh file's triangles in metres (its `<unit>` applied, not yet its URDF scale):
    `triangles` (m, 3, 3) and their distinct corners `points` (n, 3), read-only; `closed`
    when it bounds a volume (see `closed`: judged in the file's own units)."""

    triangles: np.ndarray
    closed: bool
    points: np.ndarray

    @property
    def extents(self) -> np.ndarray:
        """Of the axis-aligned bounding box [m]."""
        corners = self.triangles.reshape(-1, 3)
        return corners.max(0) - corners.min(0)


class MeshProblem(Exception):
    """A mesh that cannot be used, as a finding of `rule`.

    Attributes:
        rule: S011 (not found), S012 (refused) or S013 (unreadable).
        hint: what to do about it.
    """

    def __init__(self, rule: str, message: str, hint: str = "") -> None:
        super().__init__(message)
        self.rule = rule
        self.message = message
        self.hint = hint


def mesh_file(filename: str, packages: PackageResolver) -> Path:
    """The file a `<mesh filename>` names, checked to be readable.

    Raises:
        MeshProblem: S011 when it cannot be found, S012 when it may not be read.
    """
    try:
        path = packages.resolve_uri(filename)
    except ResolveError as exc:
        if exc.refused:
            raise MeshProblem("S012", f"mesh '{filename}': {exc}; not read",
                              "give the package's folder with --package-path NAME=DIR, or "
                              "keep meshes inside the robot's package") from None
        raise MeshProblem("S011", f"mesh '{filename}': {exc}",
                          "give --package-path NAME=DIR or set ROS_PACKAGE_PATH" if
                          "package '" in str(exc) else "fix the filename") from None
    if not path.exists():
        if _loops(path):  # `packages.real` keeps the link of a loop
            raise MeshProblem("S011", f"mesh '{filename}': {path} is a symlink loop",
                              "point the link at the mesh file")
        raise MeshProblem("S011", f"mesh '{filename}': {path} does not exist",
                          "fix the filename, or add the mesh file")
    if not path.is_file():
        raise MeshProblem("S012", f"mesh '{filename}': {path} is not a regular file; not read")
    note_read(path)  # an input: no output of this run may replace it
    if path.stat().st_size > MAX_MESH_BYTES:
        raise MeshProblem("S012", f"mesh '{filename}': {path} is larger than "
                          f"{MAX_MESH_BYTES // 2**20} MiB; not read", "simplify the mesh")
    return path


def _loops(path: Path) -> bool:
    """Whether looking `path` up goes round a symlink loop (ELOOP)."""
    try:
        os.stat(path)
    except OSError as exc:
        return exc.errno == errno.ELOOP
    return False


def file_key(path: Path) -> tuple[str, int, int]:
    """(path, size, modification time): what identifies a file's contents in a run."""
    status = path.stat()
    return str(path), status.st_size, status.st_mtime_ns


def content_key(path: Path) -> tuple[str, str]:
    """(digest of the bytes, format): what identifies a mesh's surface in a run, wherever
    the file is (read and hashed once per `file_key`)."""
    key = file_key(path)
    if key not in _DIGESTS:
        _digest(path.read_bytes(), key)
    return _DIGESTS[key], path.suffix.lower()


def _digest(data: bytes, key: tuple[str, int, int]) -> str:
    """The digest of a file's bytes, remembered under its `file_key`."""
    digest = hashlib.blake2b(data, digest_size=16).hexdigest()
    if len(_DIGESTS) > MAX_DIGESTS:
        _DIGESTS.clear()
    _DIGESTS[key] = digest
    return digest


def read_mesh(path: Path, filename: str) -> Surface:
    """The triangles in a mesh file, cached per run by content.

    Raises:
        MeshProblem: S013 for a format robodyn cannot read, a file that cannot be parsed,
            one with no triangles, or a COLLADA file that declares entities.
    """
    key = file_key(path)
    data = None
    if key not in _DIGESTS:
        data = path.read_bytes()
        _digest(data, key)
    content = (_DIGESTS[key], path.suffix.lower())
    if content not in _CACHE:
        surface = _load(path, filename, path.read_bytes() if data is None else data)
        if _CACHED_FACES[0] > MAX_CACHED_FACES:
            _CACHE.clear()
            _CACHED_FACES[0] = 0
        _CACHE[content] = surface
        _CACHED_FACES[0] += len(surface.triangles)
    return _CACHE[content]


def _load(path: Path, filename: str, data: bytes) -> Surface:
    kind = FORMATS.get(path.suffix.lower())
    if kind is None:
        raise MeshProblem("S013", f"mesh '{filename}': robodyn cannot read {path.suffix} "
                          "files (STL, OBJ, DAE, PLY, OFF, glTF)",
                          "export the mesh as STL, OBJ or DAE")
    data = as_utf8(data) if kind == "dae" else data
    if kind == "dae" and _ENTITY.search(data):
        raise MeshProblem("S013", f"mesh '{filename}': the COLLADA file declares entities "
                          "(refused)", "export it again without a DOCTYPE")
    try:
        with np.errstate(all="ignore"):
            triangles = read_triangles(data, kind)
    except TooLarge as exc:
        raise MeshProblem("S013", f"mesh '{filename}' is too large: {exc}",
                          "simplify the mesh (fewer triangles), or leave it out") from None
    except Unreadable as exc:  # the readers' own words
        raise MeshProblem("S013", f"mesh '{filename}' cannot be read: {exc}",
                          "export the mesh again") from None
    except Exception as exc:  # a parser (lxml, numpy) on a broken file
        first = (str(exc).splitlines() or [""])[0][:160]
        raise MeshProblem("S013", f"mesh '{filename}' cannot be read: "
                          f"{type(exc).__name__}: {first}", "export the mesh again") from None
    if len(triangles) == 0:
        raise MeshProblem("S013", f"mesh '{filename}' holds no triangles",
                          "export the mesh with its faces")
    points, faces = vertices(triangles)
    is_closed = _closed(faces, len(points))
    unit = _UNIT.search(data[:65536]) if kind == "dae" else None
    if unit is not None:
        try:
            factor = float(unit.group(1))
        except ValueError:
            factor = 1.0
        if factor > 0 and factor != 1.0 and np.isfinite(factor):
            triangles, points = triangles * factor, points * factor
    triangles.flags.writeable = points.flags.writeable = False
    return Surface(triangles, is_closed, points)


def vertices(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct corners (joined on the merge grid; each the first of its group) and,
    for every corner of every triangle, its index among them: (n, 3), (m, 3)."""
    corners = triangles.reshape(-1, 3)
    if len(corners) == 0:
        return corners, np.zeros((0, 3), dtype=np.int64)
    grid = corners * 10.0**MERGE_DIGITS
    if np.abs(grid).max() < 2.0**62:
        keys = np.round(grid).astype(np.int64)
        with np.errstate(over="ignore"):  # a hash: wrapping is what it should do
            hashed = keys @ np.array([73856093, 19349663, 83492791], dtype=np.int64)
        order = np.argsort(hashed, kind="stable")
        ordered, hashes = keys[order], hashed[order]
        differs = (ordered[1:] != ordered[:-1]).any(axis=1)
        if (differs & (hashes[1:] == hashes[:-1])).any():  # two corners share a hash
            order = np.lexsort(keys.T[::-1])
            ordered = keys[order]
            differs = (ordered[1:] != ordered[:-1]).any(axis=1)
    else:  # beyond int64 on the grid (corners past 4.6e10 file units): exact equality
        order = np.lexsort(corners.T[::-1])
        ordered = corners[order]
        differs = (ordered[1:] != ordered[:-1]).any(axis=1)
    starts = np.concatenate([[True], differs])
    group = np.cumsum(starts) - 1
    index = np.empty(len(corners), dtype=np.int64)
    index[order] = group
    return corners[order[starts]], index.reshape(-1, 3)


def closed(triangles: np.ndarray) -> bool:
    """Whether every edge is shared by exactly two triangles, with corners joined on a
    1e-8 grid; an empty surface is not closed. Only positions count: normals and texture
    coordinates that split a vertex for rendering do not open a surface."""
    if len(triangles) == 0:
        return False
    points, faces = vertices(triangles)
    return _closed(faces, len(points))


def _closed(faces: np.ndarray, count: int) -> bool:
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]),
                    axis=1)
    codes = np.sort(edges[:, 0] * count + edges[:, 1])
    boundaries = np.flatnonzero(np.diff(codes)) + 1
    runs = np.diff(np.concatenate([[0], boundaries, [len(codes)]]))
    return bool((runs == 2).all())


def clear_cache() -> None:
    """Forget every mesh read (tests; a long-lived process)."""
    _CACHE.clear()
    _DIGESTS.clear()
    _CACHED_FACES[0] = 0
