"""The mesh geometry rules: planted defects in a description package with real meshes are
reported at the right link and at the xacro line that wrote it; the clean arm is quiet;
the mass properties agree with closed forms."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file
from robodyn.description.packages import Sources
from robodyn.findings import Severity

from support import DATA

PACKAGE = DATA / "mesharm_description"
MESHARM = str(PACKAGE / "urdf" / "mesharm.urdf.xacro")


def _findings(defect: str, path: str = MESHARM, **options):  # type: ignore[no-untyped-def]
    sources = Sources.of(xacro_args={"defect": defect}, environ={})
    return check_file(path, CheckOptions(sources=sources, **options))


def test_clean_mesh_arm_is_quiet():
    """The arm whose inertials are those of its meshes gets no finding at all."""
    assert _findings("none") == []


PLANTED = {  # defect: (rule, link, the file whose line the finding names)
    "com_off": ("G001", "upper_arm", "parts.xacro"),
    "swapped_axes": ("G003", "upper_arm", "parts.xacro"),
    "about_origin": ("G006", "forearm", "parts.xacro"),
    "wrong_body": ("G007", "hand", "mesharm.urdf.xacro"),
    "mm_no_scale": ("G004", "base_link", "parts.xacro"),
}


@pytest.mark.parametrize("defect", sorted(PLANTED))
def test_planted_defect_is_reported_at_its_link_and_xacro_line(defect):
    """Each planted defect is one warning, at its link's <inertial> in the xacro source."""
    rule, link, file = PLANTED[defect]
    (finding,) = _findings(defect)
    assert (finding.rule, finding.subject, finding.severity) == (rule, link, Severity.WARNING)
    assert finding.line_kind == "xacro-source" and Path(finding.source).name == file
    assert "<inertial>" in Path(finding.source).read_text().splitlines()[finding.line - 1]
    assert finding.calls and Path(finding.calls[-1][0]).name == "mesharm.urdf.xacro"


def test_messages_give_the_meshs_tensor():
    """A tensor in the wrong axes or of the wrong body is reported with the mesh's."""
    (axes,) = _findings("swapped_axes")
    assert "x and z exchanged" in axes.message
    assert "the mesh gives ixx=0.0158 iyy=0.0158 izz=0.001595" in axes.message
    (other,) = _findings("wrong_body")
    assert "link 'upper_arm''s collision mesh at 2 kg" in other.message
    assert "which gives ixx=0.0008667 iyy=0.001333 izz=0.001667" in other.message
    (scale,) = _findings("mm_no_scale")
    assert "reads as millimetres" in scale.message and 'scale="0.001' in scale.hint


def test_a_thousandfold_tensor_is_reported_at_its_link():
    """1000× too large: the units rules report it (one defect, one finding)."""
    (finding,) = _findings("thousand")
    assert (finding.rule, finding.subject) == ("U001", "hand")


def test_mesh_rules_can_be_left_out():
    """A mesh rule ignored reports nothing (the meshes are then not read: see
    tests/cli/test_xacro.py)."""
    assert _findings("com_off", ignore=frozenset({"G001"})) == []


def _arm_with_mesh(tmp_path: Path, filename: str) -> str:
    """A copy of the package with a URDF of mesharm whose hand has meshes `filename`."""
    import shutil

    from robodyn.description.load import load_description

    text = load_description(MESHARM).text.replace(
        "package://mesharm_description/meshes/hand.dae", filename)
    copy = shutil.copytree(PACKAGE, tmp_path / "mesharm_description")
    path = copy / "urdf" / "mesharm.urdf"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("filename, rule", [
    ("package://mesharm_description/meshes/missing.stl", "S011"),
    ("/etc/passwd", "S012"),
    ("package://mesharm_description/../../../outside.stl", "S012"),
    ("package://mesharm_description/package.xml", "S013"),
])
def test_unusable_meshes_are_findings_not_crashes(tmp_path, filename, rule):
    """A missing, refused or unreadable mesh is a warning at its link; the rest is judged."""
    findings = check_file(_arm_with_mesh(tmp_path, filename), CheckOptions(sources=Sources()))
    assert {(f.rule, f.subject) for f in findings} == {(rule, "hand")}
    assert findings[0].severity == Severity.WARNING and "\n" not in findings[0].message


def test_box_mesh_has_the_box_closed_form_inertia():
    """The hand's COLLADA box gives m(b² + c²)/12 … about its centre, volume a·b·c."""
    from robodyn.checks.mesh_body import mesh_body
    from robodyn.description.load import load_description

    description = load_description(MESHARM)
    hand = [g for g in description.link("hand").geometries if g.role == "collision"]
    body = mesh_body(hand, description.packages)
    a, b, c, m = 0.08, 0.06, 0.04, 0.5
    assert body.solid is not None and body.volume == pytest.approx(a * b * c)
    expected = m / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    assert body.tensor(m) == pytest.approx(expected, rel=1e-6)  # COLLADA stores float32
    assert body.fill.centroid == pytest.approx([0, 0, c / 2], abs=1e-9)
    assert body.outside(np.array([0.0, 0.0, c + 0.1])) == pytest.approx(0.1)
    assert body.outside(np.array([0.0, 0.0, c / 2])) == pytest.approx(-c / 2)


def test_scaled_millimetre_mesh_equals_the_metre_box():
    """base.stl, drawn in mm and scaled by 0.001, is the 0.2 × 0.2 × 0.1 m box."""
    from robodyn.checks.mesh_body import mesh_body
    from robodyn.description.load import load_description

    description = load_description(MESHARM)
    base = [g for g in description.link("base_link").geometries if g.role == "collision"]
    body = mesh_body(base, description.packages)
    assert body.extents == pytest.approx([0.2, 0.2, 0.1])
    assert body.tensor(4.0, about=np.zeros(3))[0, 0] == pytest.approx(
        4.0 * (0.2**2 + 0.1**2) / 12 + 4.0 * 0.05**2)
