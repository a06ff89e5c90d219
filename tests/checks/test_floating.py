"""check --base floating: the whole body judged, its mass and CoM, the stance's balance."""

from __future__ import annotations

import pytest

from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file
from robodyn.description.load import load_description
from robodyn.errors import InputError
from robodyn.findings import Severity

from support import corpus_dir, corpus_urdf

GO1 = "go1_description/urdf/go1.urdf"
QUAD = ["FL_foot", "FR_foot", "RL_foot", "RR_foot"]


def _findings(path: str, **options):
    return check_file(str(corpus_urdf(path)), CheckOptions(samples=4, duration=0.05, **options))


def test_a_rank_one_base_tensor_is_an_error_once_the_base_floats():
    """go1's base tensor: a welded-link warning on a fixed base, an error on a floating one."""
    fixed = [f for f in _findings(GO1) if f.subject == "base" and f.rule == "I003"]
    floating = [f for f in _findings(GO1, base="floating") if f.subject == "base"
                and f.rule == "I003"]
    assert fixed[0].severity == Severity.WARNING and floating[0].severity == Severity.ERROR


def test_floating_base_reports_the_whole_bodys_mass():
    """D012 gives the total mass: the sum of the URDF's link masses."""
    description = load_description(str(corpus_urdf(GO1)))
    mass = sum(link.inertial.mass for link in description.links if link.inertial)
    (finding,) = [f for f in _findings(GO1, base="floating") if f.rule == "D012"]
    assert finding.severity == Severity.INFO and f"weighs {mass:.6g} kg" in finding.message


def test_a_held_stance_is_an_info_with_its_forces():
    """solo12 standing on four feet: held, the normal forces listed."""
    (finding,) = [f for f in _findings(
        "solo_description/robots/solo12.urdf", base="floating",
        contacts=("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"),
        srdf=str(corpus_dir() / "solo_description/srdf/solo.srdf"), stance="standing")
        if f.rule == "D013"]
    assert finding.severity == Severity.INFO and "FL_FOOT 6.131 N" in finding.message


def test_a_stance_that_cannot_be_held_is_an_error():
    """bolt on two point feet cannot balance: D013 error."""
    (finding,) = [f for f in _findings(
        "bolt_description/robots/bolt.urdf", base="floating", contacts=("FL_FOOT", "FR_FOOT"),
        srdf=str(corpus_dir() / "bolt_description/srdf/bolt.srdf")) if f.rule == "D013"]
    assert finding.severity == Severity.ERROR and "not held" in finding.message


def test_a_joint_too_weak_for_the_stance_is_a_warning():
    """simple_humanoid half-sitting: WAIST_P needs 42 N·m against a 30 N·m limit."""
    found = [f for f in _findings(
        "simple_humanoid_description/urdf/simple_humanoid.urdf", base="floating",
        contacts=("l_ankle:6d", "r_ankle:6d"),
        srdf=str(corpus_dir() / "simple_humanoid_description/srdf/simple_humanoid.srdf"),
        stance="half_sitting") if f.rule == "D013"]
    assert any("WAIST_P" in f.message and f.severity == Severity.WARNING for f in found)


def test_contacts_need_a_floating_base():
    """check --contact without --base floating is an input error."""
    with pytest.raises(InputError, match="needs --base floating"):
        CheckOptions(contacts=("FL_foot",))


@pytest.mark.parametrize("path", ["pr2_description/urdf/pr2.urdf",
                                  "tiago_pro_description/robots/tiago_pro.urdf",
                                  "talos_data/robots/talos_full_v2.urdf"])
def test_mimic_robots_are_judged_coupled_with_a_floating_base(path):
    """The coupled model of a floating robot with mimic joints is built floating too (it
    was built fixed, and Gᵀ M G failed on the base's six rows): D011 and D012 are given."""
    rules = {f.rule for f in _findings(path, base="floating")}
    assert {"D011", "D012"} <= rules
