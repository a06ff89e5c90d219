"""changes.meshes: a digest per mesh file, so new bytes under an old name are a change."""

from __future__ import annotations

import hashlib

import pytest

from robodyn.changes.meshes import mesh_digests
from robodyn.description.load import load_description
from robodyn.errors import InputError

URDF = """<robot name="m"><link name="base"><visual><geometry>
<mesh filename="meshes/{name}"/></geometry></visual></link></robot>"""


def robot(folder, name: str = "part.stl"):  # type: ignore[no-untyped-def]
    (folder / "robot.urdf").write_text(URDF.format(name=name))
    return load_description(str(folder / "robot.urdf"))


def test_a_mesh_is_known_by_its_bytes(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "part.stl").write_bytes(b"solid a\nendsolid a\n")
    before = mesh_digests(robot(tmp_path))
    assert before == {"meshes/part.stl": hashlib.blake2b(b"solid a\nendsolid a\n",
                                                         digest_size=16).hexdigest()}
    (tmp_path / "meshes" / "part.stl").write_bytes(b"solid b\nendsolid b\n")
    assert mesh_digests(robot(tmp_path)) != before


def test_a_missing_mesh_has_no_digest(tmp_path):
    assert mesh_digests(robot(tmp_path, "gone.stl")) == {"meshes/gone.stl": None}


def test_a_mesh_that_is_not_a_file_is_refused_naming_it(tmp_path):
    (tmp_path / "meshes" / "part.stl").mkdir(parents=True)
    with pytest.raises(InputError) as caught:
        mesh_digests(robot(tmp_path))
    assert "robot.urdf" in caught.value.message and "part.stl" in caught.value.message
