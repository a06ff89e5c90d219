"""Inertia from meshes (checks/mesh_inertia.py) and `robodyn fix --from-meshes`."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.checks.mesh_inertia import inertia_from_meshes
from robodyn.description.load import load_description
from robodyn.description.records import Inertial

PACKAGE = Path(__file__).resolve().parents[1] / "data" / "mesharm_description"


def _arm(tmp_path: Path, hand: str = "hand.dae") -> str:
    """mesharm expanded into a URDF in a copy of its package, the hand's mesh `hand`."""
    text = load_description(str(PACKAGE / "urdf" / "mesharm.urdf.xacro")).text
    copy = shutil.copytree(PACKAGE, tmp_path / "mesharm_description")
    path = copy / "urdf" / "mesharm.urdf"
    path.write_text(text.replace("meshes/hand.dae", f"meshes/{hand}"))
    return str(path)


def _link(path: str, name: str):
    description = load_description(path)
    return description, description.link(name)


def test_a_box_mesh_gives_the_closed_form(tmp_path):
    """The hand (an 8×6×4 cm box mesh, 0.5 kg): m(b² + c²)/12 … and its centre."""
    found = inertia_from_meshes(*_link(_arm(tmp_path), "hand"))
    assert isinstance(found, Inertial)
    m, x, y, z = 0.5, 0.08, 0.06, 0.04
    assert np.allclose(found.inertia, [m * (y**2 + z**2) / 12, 0, 0, m * (x**2 + z**2) / 12,
                                       0, m * (x**2 + y**2) / 12], rtol=1e-9, atol=1e-15)
    assert np.allclose(found.origin.xyz, (0, 0, 0.02), atol=1e-12)


def test_a_cylinder_mesh_gives_the_prism_closed_form(tmp_path):
    """The upper arm (a 48-sided prism, R 4 cm, l 0.3 m, 2 kg): izz = m R²(1 + 2cos²(π/n))/6,
    ixx = m(R²(1 + 2cos²(π/n))/12 + l²/12)."""
    found = inertia_from_meshes(*_link(_arm(tmp_path), "upper_arm"))
    assert isinstance(found, Inertial)
    m, R, length, n = 2.0, 0.04, 0.3, 48
    polar = R**2 * (1 + 2 * np.cos(np.pi / n) ** 2) / 6
    ixx = m * (polar / 2 + length**2 / 12)
    assert np.allclose(found.inertia, [ixx, 0, 0, ixx, 0, m * polar], rtol=1e-6, atol=1e-12)


def test_an_open_mesh_is_refused(tmp_path):
    """A mesh with one triangle bounds no volume: refused with the reason."""
    path = _arm(tmp_path, "open.stl")
    (Path(path).parents[1] / "meshes" / "open.stl").write_text(
        "solid o\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\n"
        "vertex 0 0.1 0\nendloop\nendfacet\nendsolid o\n")
    found = inertia_from_meshes(*_link(path, "hand"))
    assert isinstance(found, str) and ("not closed" in found or "no volume" in found)


def test_a_missing_mesh_is_refused(tmp_path):
    """A mesh file that does not exist: refused, naming it."""
    found = inertia_from_meshes(*_link(_arm(tmp_path, "missing.stl"), "hand"))
    assert isinstance(found, str) and "missing.stl" in found


def test_fix_from_meshes_writes_the_mesh_tensors_and_refuses_the_rest(tmp_path):
    """robodyn.fix(from_meshes=True): the upper arm gets the prism's izz; a missing hand
    mesh is one refusal with its reason; nothing but inertia values changes."""
    plan = robodyn.fix(_arm(tmp_path, "missing.stl"), from_meshes=True)
    changed = {(c.link, c.attribute): float(c.new) for c in plan.changes}
    polar = 0.04**2 * (1 + 2 * np.cos(np.pi / 48) ** 2) / 6
    assert changed[("upper_arm", "izz")] == pytest.approx(2.0 * polar, rel=1e-5)
    assert [r.finding.subject for r in plan.unfixed] == ["hand"]
    assert "missing.stl" in plan.unfixed[0].reason
    assert {c.element for c in plan.changes} == {"inertia"}
