"""Units and plausibility rules: unit mistakes are named, with a plausible value."""

from __future__ import annotations

import pytest

from robodyn.findings import Severity

from check_support import only

FOREARM_MASS = '<mass value="2.3"/>'
FOREARM = '<inertia ixx="0.0303723" ixy="0" ixz="0" iyy="0.0303723" iyz="0" izz="0.00184"/>'


def test_mass_in_grams(variant):
    """U002: 2300 'kg' with the inertia of 2.3 kg reads as grams."""
    path = variant("ir6", FOREARM_MASS, '<mass value="2300"/>')
    (f,) = only(path, "U002")
    assert f.severity == Severity.WARNING and f.subject == "forearm_link"
    assert "reads as grams (2.3 kg" in f.message


def test_inertia_in_kg_mm2(variant):
    """U003: the forearm's inertia written in kg·mm² (×10⁶)."""
    path = variant("ir6", FOREARM, '<inertia ixx="30372.3" ixy="0" ixz="0" iyy="30372.3" '
                   'iyz="0" izz="1840"/>')
    (f,) = only(path, "U003")
    assert f.subject == "forearm_link" and "reads as kg·mm²" in f.message
    assert "divide by 1e6" in f.hint


def test_implausible_density_without_a_unit_explanation(variant):
    """U001: the UR-style wrist: 1.2 kg with ~0.1 kg·m² is a 1 m box; hint gives a value."""
    path = variant("ir6", '<inertia ixx="0.00192" ixy="0" ixz="0" iyy="0.00192" iyz="0" '
                   'izz="0.00096"/>', '<inertia ixx="0.111" ixy="0" ixz="0" iyy="0.111" '
                   'iyz="0" izz="0.219"/>')
    (f,) = only(path, "U001")
    assert f.subject == "wrist_1_link" and "far too large for the mass" in f.message
    assert "kg·m² per axis" in f.hint


def test_identity_placeholder(variant):
    """U005: an identity tensor on a 2.3 kg link is a placeholder."""
    path = variant("ir6", FOREARM, '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>')
    (f,) = only(path, "U005")
    assert f.subject == "forearm_link" and "placeholder" in f.message
    assert only(path, "U001") == []  # the specific rule, not both


def test_tensor_reused_on_links_of_different_mass(variant):
    """U006: wrist_2 given wrist_1's tensor (same here) but a different mass."""
    path = variant("ir6", '<mass value="1.2"/>', '<mass value="1.2"/>',
                   '<mass value="1.2"/>', '<mass value="1.5"/>')
    (f,) = only(path, "U006")
    assert f.subject == "wrist_2_link" and "same inertia tensor as link 'wrist_1_link'" in \
        f.message


def test_offsets_in_millimetres(variant):
    """U004: the elbow 425 'm' above the shoulder reads as millimetres."""
    path = variant("ir6", '<origin xyz="0 -0.12 0.425"/>', '<origin xyz="0 -120 425"/>')
    (f,) = only(path, "U004")
    assert f.subject == "elbow" and "reads as millimetres (0.44" in f.message


def test_power_of_ten_placeholder_on_a_heavy_link(variant):
    """U005: 1e-3 kg·m² on an 8.4 kg upper arm is a 3 cm box at 3e5 kg/m³: a placeholder."""
    path = variant("ir6", '<inertia ixx="0.13279" ixy="0" ixz="0" iyy="0.13279" iyz="0" '
                   'izz="0.012705"/>', '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" '
                   'iyz="0" izz="0.001"/>')
    (f,) = only(path, "U005")
    assert f.subject == "upper_arm_link" and "placeholder" in f.message


def test_a_sphere_has_a_round_isotropic_tensor(variant):
    """The pendulum's 1 kg, 5 cm bob really has I = 2/5 m r² = 0.001: not a placeholder."""
    from robodyn.description.samples import samples_dir

    assert only(str(samples_dir() / "pendulum.urdf"), "U005") == []


def test_round_tensor_on_the_welded_base_is_left_alone(variant):
    """A round but plausible tensor on the base (welded) is not flagged."""
    path = variant("ir6", '<inertia ixx="0.00895833" ixy="0" ixz="0" iyy="0.00895833" '
                   'iyz="0" izz="0.01125"/>', '<inertia ixx="0.01" ixy="0" ixz="0" '
                   'iyy="0.01" iyz="0" izz="0.01"/>')
    assert only(path, "U005") == []


#: The corpus links U002 once called grams although fix refused every one: flat tensors,
#: sub-gram readings and a placeholder mass; (file, link, what U001 says instead).
NOT_GRAMS = [
    *[(f"allegro_hand_description/urdf/allegro_{side}_hand.urdf", f"link_{n}.0", "flat")
      for side in ("left", "right") for n in (1, 5, 9)],
    ("anymal_b_simple_description/robots/anymal-kinova.urdf", "jaco_front_hatch_support_v2",
     "0.205 g would be lighter"),
    ("anymal_b_simple_description/robots/anymal-kinova.urdf", "jaco_mounting_block",
     "0.1741 g would be lighter"),
    ("finger_edu_description/robots/finger_edu.urdf", "base_link",
     "exactly 1 kg is a placeholder"),
    ("human_description/robots/human.urdf", "left_clavicle", "flat"),
    ("human_description/robots/human.urdf", "right_clavicle", "flat"),
    ("romeo_description/urdf/romeo.urdf", "RShoulderYawLink", "flat"),
    ("romeo_description/urdf/romeo.urdf", "RElbowYawLink", "flat"),
    *[(f"tiago_description/robots/{name}.urdf", "xtion_link", "0.2197 g would be lighter")
      for name in ("tiago", "tiago_dual", "tiago_no_hand")],
]


def _link_findings(relative: str):  # type: ignore[no-untyped-def]
    """The link rules' findings (no dynamics) of one corpus file, default options."""
    from robodyn.checks.options import CheckOptions
    from robodyn.checks.runner import check_links
    from robodyn.description.load import load_description

    from support import corpus_urdf

    description = load_description(str(corpus_urdf(relative)), lenient=True)
    return check_links(description, CheckOptions())


@pytest.mark.parametrize("relative, link, why", NOT_GRAMS)
def test_corpus_links_that_do_not_read_as_grams(relative, link, why):
    """The 16 corpus links with a dense box that grams would explain but their numbers
    argue against: U001 says which argument (flat tensor, sub-gram, placeholder), no U002."""
    mine = [f for f in _link_findings(relative) if f.subject == link]
    assert [f.rule for f in mine if f.rule == "U002"] == []
    (u001,) = [f for f in mine if f.rule == "U001"]
    assert ("the tensor is a thin plate's" if why == "flat" else why) in \
        u001.message


def test_corpus_has_no_grams_finding_fix_would_refuse():
    """No U002 on the corpus is left for fix to refuse: each one check reports, fix corrects."""
    import robodyn

    from support import corpus_urdf

    for relative in sorted({relative for relative, _, _ in NOT_GRAMS}):
        plan = robodyn.fix(str(corpus_urdf(relative)))
        assert [r for r in plan.unfixed if r.finding.rule == "U002"] == [], relative


def test_flat_tensor_reads_as_flat_not_grams(variant):
    """A 2300 'kg' forearm with a plate's tensor (J1 + J2 = J3): U001 names the flat tensor."""
    path = variant("ir6", FOREARM_MASS + "\n      " + FOREARM, '<mass value="2300"/>\n      '
                   '<inertia ixx="30.6858" ixy="0" ixz="0" iyy="47.9358" iyz="0" izz="78.5833"/>')
    assert only(path, "U002") == []
    (f,) = only(path, "U001")
    assert "the tensor is a thin plate's (J1 + J2 ≈ J3)" in f.message
    assert "recompute the inertia" in f.hint
