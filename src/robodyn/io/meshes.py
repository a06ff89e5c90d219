"""Mesh files a URDF names: found inside the allowed folders, read safely, cached per run.

`mesh_file` resolves a `<mesh filename>` (package://, file://, relative, absolute) with
the description's `packages.PackageResolver` and refuses what must not be opened: a file
outside the allowed folders, anything but a regular file, more than 64 MiB. `read_mesh`
reads the bytes itself and hands them to trimesh (imported here only: ~0.6 s), so a
COLLADA or OBJ file cannot make trimesh open textures or material files elsewhere; a
COLLADA file that declares entities is refused, and its `<unit meter>` is applied
(trimesh records it but never scales). Meshes are cached by path, size and modification
time for the whole run: a folder of robot variants shares its mesh files.
"""

from __future__ import annotations

import io
import re
from pathlib import Path
from typing import Any

from robodyn.io.packages import PackageResolver, ResolveError

MAX_MESH_BYTES = 64 * 1024 * 1024
FORMATS = {".stl": "stl", ".obj": "obj", ".dae": "dae", ".ply": "ply", ".off": "off",
           ".glb": "glb", ".gltf": "gltf"}
_UNIT = re.compile(rb"<unit\b[^>]*\bmeter\s*=\s*[\"']([^\"']+)[\"']")
_ENTITY = re.compile(rb"<!ENTITY|<!DOCTYPE", re.I)
_CACHE: dict[tuple[str, int, int], Any] = {}
_CACHED_FACES = [0]
MAX_CACHED_FACES = 20_000_000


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
        raise MeshProblem("S011", f"mesh '{filename}': {path} does not exist",
                          "fix the filename, or add the mesh file")
    if not path.is_file():
        raise MeshProblem("S012", f"mesh '{filename}': {path} is not a regular file; not read")
    if path.stat().st_size > MAX_MESH_BYTES:
        raise MeshProblem("S012", f"mesh '{filename}': {path} is larger than "
                          f"{MAX_MESH_BYTES // 2**20} MiB; not read", "simplify the mesh")
    return path


def file_key(path: Path) -> tuple[str, int, int]:
    """(path, size, modification time): what identifies a file's contents in a run."""
    status = path.stat()
    return str(path), status.st_size, status.st_mtime_ns


def read_mesh(path: Path, filename: str) -> tuple[Any, bool]:
    """The mesh in a file as one `trimesh.Trimesh` (scene flattened; a copy, free to
    change) and whether it is watertight, cached per run.

    Raises:
        MeshProblem: S013 for a format trimesh cannot read, a file with no triangles or
            a COLLADA file that declares entities.
    """
    key = file_key(path)
    if key not in _CACHE:
        mesh = _load(path, filename)
        if _CACHED_FACES[0] > MAX_CACHED_FACES:
            _CACHE.clear()
            _CACHED_FACES[0] = 0
        _CACHE[key] = (mesh, bool(mesh.is_watertight))
        _CACHED_FACES[0] += len(mesh.faces)
    mesh, watertight = _CACHE[key]
    return mesh.copy(), watertight


def _load(path: Path, filename: str) -> Any:
    import trimesh

    kind = FORMATS.get(path.suffix.lower())
    if kind is None:
        raise MeshProblem("S013", f"mesh '{filename}': robodyn cannot read {path.suffix} "
                          "files (STL, OBJ, DAE, PLY, OFF, glTF)",
                          "export the mesh as STL, OBJ or DAE")
    data = path.read_bytes()
    if kind == "dae" and _ENTITY.search(data[:65536]):
        raise MeshProblem("S013", f"mesh '{filename}': the COLLADA file declares entities "
                          "(refused)", "export it again without a DOCTYPE")
    try:
        mesh = trimesh.load(io.BytesIO(data), file_type=kind, force="mesh")
    except Exception as exc:  # trimesh and its readers raise anything on a broken file
        first = (str(exc).splitlines() or [""])[0][:160]
        raise MeshProblem("S013", f"mesh '{filename}' cannot be read: "
                          f"{type(exc).__name__}: {first}", "export the mesh again") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise MeshProblem("S013", f"mesh '{filename}' holds no triangles",
                          "export the mesh with its faces")
    unit = _UNIT.search(data[:65536]) if kind == "dae" else None
    if unit is not None:
        try:
            factor = float(unit.group(1))
        except ValueError:
            factor = 1.0
        if factor > 0 and factor != 1.0:
            mesh.apply_scale(factor)
    return mesh


def clear_cache() -> None:
    """Forget every mesh read (tests; a long-lived process)."""
    _CACHE.clear()
    _CACHED_FACES[0] = 0
