"""Units and plausibility rules: unit mistakes are named, with a plausible value."""

from __future__ import annotations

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
    from robodyn.io.samples import samples_dir

    assert only(str(samples_dir() / "pendulum.urdf"), "U005") == []


def test_round_tensor_on_the_welded_base_is_left_alone(variant):
    """A round but plausible tensor on the base (welded) is not flagged."""
    path = variant("ir6", '<inertia ixx="0.00895833" ixy="0" ixz="0" iyy="0.00895833" '
                   'iyz="0" izz="0.01125"/>', '<inertia ixx="0.01" ixy="0" ixz="0" '
                   'iyy="0.01" iyz="0" izz="0.01"/>')
    assert only(path, "U005") == []
