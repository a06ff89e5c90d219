"""What each mesh of a description holds: a digest of its bytes, so a mesh whose content
changed under the same filename is a geometry change.

Each `<mesh filename>` is resolved as `check` resolves it (`description.meshes.surface.
mesh_file`: inside the allowed folders, a regular file, at most MAX_MESH_BYTES), on each
side from its own file, so a `REV:path` reads its meshes at that revision; the bytes are
read with `files.read_input`'s bound and hashed (BLAKE2b, 128 bits).
"""

from __future__ import annotations

import hashlib

from robodyn.description.meshes.surface import MAX_MESH_BYTES, MeshProblem, mesh_file
from robodyn.description.records import Description
from robodyn.errors import InputError
from robodyn.files import read_input

#: Digests of a description's meshes: filename as written → hex digest, None where the
#: file is not found (its content is then unknown, compared by name only).
Digests = dict[str, str | None]


def mesh_digests(description: Description) -> Digests:
    """The digest of every mesh file the description names.

    Raises:
        InputError: a mesh that exists but may not or cannot be read (outside the
            allowed folders, not a regular file, larger than MAX_MESH_BYTES, no
            permission), naming the mesh and why.
    """
    digests: Digests = {}
    if description.packages is None:
        return digests
    for link in description.links:
        for shape in link.geometries:
            if shape.shape != "mesh" or shape.filename in digests:
                continue
            digests[shape.filename] = _digest(description, shape.filename)
    return digests


def _digest(description: Description, filename: str) -> str | None:
    """One mesh's digest; None when it is not found (S011)."""
    try:
        path = mesh_file(filename, description.packages)
    except MeshProblem as problem:
        if problem.rule == "S011":
            return None
        raise InputError(f"{description.path}: {problem.message}", problem.hint or None) from None
    data = read_input(path, "mesh", MAX_MESH_BYTES)
    return hashlib.blake2b(data, digest_size=16).hexdigest()
