"""The friction cones and contact violations on the command line and in check.

solo12 stands on flat ground (its SRDF's standing stance) under g = (0, −3, −9.34) m/s²:
any distribution needs μ ≥ 3/9.34 (the tangential over the normal part of the weight).
"""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file
from robodyn.cli import cli
from robodyn.findings import Severity

from support import corpus_dir, corpus_urdf

SOLO = "solo_description/robots/solo12.urdf"
FEET = ["--contact", "FL_FOOT", "--contact", "FR_FOOT", "--contact", "HL_FOOT",
        "--contact", "HR_FOOT"]
STANCE = ["--srdf", str(corpus_dir() / "solo_description/srdf/solo.srdf"), "--stance",
          "standing"]
TILTED = ["--gravity", "0 -3 -9.34"]


def run(*args: str, code: int = 0):
    result = CliRunner().invoke(cli, list(args))
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def test_tilted_gravity_is_not_held_below_the_needed_mu():
    """gravity --friction-coefficient 0.2: held false, the least μ 0.3212 in JSON, text and
    a warning on stderr."""
    args = ["gravity", str(corpus_urdf(SOLO)), "--base", "floating", *STANCE, *FEET, *TILTED,
            "--friction-coefficient", "0.2"]
    data = json.loads(run(*args, "--format", "json").stdout)
    assert data["held"] is False
    assert data["least_friction_coefficient"] == pytest.approx(3 / 9.34, rel=1e-5)
    result = run(*args)
    assert "held: no" in result.stdout and "least friction coefficient: 0.321199" in result.stdout
    assert "not held" in result.stderr and "μ ≥ 0.3212" in result.stderr


def test_contact_normal_sets_every_contacts_ground():
    """--contact-normal along −g: no friction needed (least μ 0), each contact's normal in
    the JSON is the unit vector given."""
    data = json.loads(run("gravity", str(corpus_urdf(SOLO)), "--base", "floating", *STANCE,
                          *FEET, *TILTED, "--contact-normal", "0 3 9.34",
                          "--friction-coefficient", "0", "--format", "json").stdout)
    assert data["held"] is True
    assert data["least_friction_coefficient"] == pytest.approx(0.0, abs=1e-6)
    size = (3**2 + 9.34**2) ** 0.5
    for contact in data["contacts"]:
        assert contact["normal"] == pytest.approx([0.0, 3 / size, 9.34 / size], abs=1e-12)


def test_the_torque_ranges_are_shown():
    """Redundant feet: each joint's range over the valid distributions, in JSON and text."""
    args = ["gravity", str(corpus_urdf(SOLO)), "--base", "floating", *STANCE, *FEET]
    data = json.loads(run(*args, "--format", "json").stdout)
    joints = data["torque_range"]["joints"]
    assert len(joints) == 12 and all(low <= high for low, high in joints.values())
    assert "joint torques over the contact forces inside every friction cone" in run(*args).stdout


def test_inverse_warns_when_the_base_acceleration_moves_the_feet():
    """inverse --base-acc "0 0 2 0 0 0" with the joints still lifts every foot at 2 m/s²:
    a warning on stderr and contact_motion.violated in the JSON."""
    args = ["inverse", str(corpus_urdf(SOLO)), "--base", "floating", *STANCE, *FEET,
            "--base-acc", "0 0 2 0 0 0"]
    result = run(*args, "--format", "json")
    data = json.loads(result.stdout)
    assert data["contact_motion"]["violated"] is True
    assert all(c["acceleration"] == pytest.approx([0, 0, 2], abs=1e-12)
               for c in data["contact_motion"]["contacts"])
    assert "contact 'FL_FOOT' is violated" in result.stderr and "2 m/s²" in result.stderr


def test_check_judges_the_stance_against_the_ground():
    """D013 under tilted gravity at μ = 0.2: a warning that the stance needs μ ≥ 0.3212."""
    options = CheckOptions(samples=4, duration=0.05, base="floating",
                           contacts=("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"),
                           srdf=str(corpus_dir() / "solo_description/srdf/solo.srdf"),
                           stance="standing", friction_coefficient=0.2,
                           gravity=(0.0, -3.0, -9.34))
    (finding,) = [f for f in check_file(str(corpus_urdf(SOLO)), options) if f.rule == "D013"]
    assert finding.severity == Severity.WARNING
    assert "not held" in finding.message and "0.3212" in finding.message


@pytest.mark.parametrize("normal", ["0 0 0", "0 0", "a b c", "0 0 nan"])
def test_a_bad_contact_normal_names_its_option(normal):
    """A --contact-normal without a direction is refused as --contact-normal, not as the
    --contact FOOT@… it would be spliced into."""
    result = run("gravity", str(corpus_urdf(SOLO)), "--base", "floating", *STANCE, *FEET,
                 "--contact-normal", normal, code=3)
    assert f"Error: --contact-normal: the normal '{normal}'" in result.stderr
    assert "--contact FL_FOOT" not in result.stderr


def test_zero_gravity_contacts_are_said_unloaded():
    """--gravity "0 0 0": each contact 'unloaded', never '∞ (it pulls)' nor a slip reason."""
    result = run("gravity", str(corpus_urdf(SOLO)), "--base", "floating", *STANCE, *FEET,
                 "--gravity", "0 0 0")
    lines = [line for line in result.stdout.splitlines() if line.startswith("contact ")]
    assert len(lines) == 4 and all("unloaded" in line for line in lines), lines
    assert "pulls" not in result.stdout and "slip" not in result.stdout + result.stderr
    assert "held: yes" in result.stdout
