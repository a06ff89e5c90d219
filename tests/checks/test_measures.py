"""What the dynamics diagnostics measure: `relative` and the message helpers against hand
values, `Worst`'s bookkeeping, and `definiteness` on mass matrices whose eigenvalues are
known (diagonal ones, and a rotated one against numpy)."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.checks.context import Target
from robodyn.checks.measures import HINTS, Worst, definiteness, joint_line, pose_text, relative
from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import RULES
from robodyn.description.load import load_description

from support import sample


def _target(**options) -> Target:  # type: ignore[no-untyped-def]
    description = load_description("two_link_arm")
    return Target(description.path, description, None, CheckOptions(**options))


def test_relative_difference_is_scaled_by_the_larger_magnitude():
    """max|a − b| over the larger of max|a|, max|b|; the scale never falls below 1e-12."""
    assert relative(np.array([1.0, -4.0]), np.array([1.5, -3.0])) == pytest.approx(1.0 / 4)
    assert relative(np.array([2.0]), np.array([-2.0])) == pytest.approx(2.0)
    assert relative(np.array([1e-15]), np.array([0.0])) == pytest.approx(1e-3)
    assert relative(np.zeros(3), np.zeros(3)) == 0.0
    assert relative(np.array([]), np.array([])) == 0.0


def test_joint_line_is_the_joints_line_and_none_for_the_robot_or_base():
    """The line of the joint's <joint> element; None for no subject or a base_ coordinate."""
    target = _target()
    lines = sample("two_link_arm").read_text().splitlines()
    line = joint_line(target, "elbow")
    assert line is not None and '<joint name="elbow"' in lines[line - 1]
    assert joint_line(target, None) is None and joint_line(target, "base_rz") is None


def test_pose_text_rounds_to_three_digits():
    """'q = (…)' with each value to three significant digits."""
    assert pose_text(np.array([0.12345, -2.0, 1e-5])) == "q = (0.123, -2, 1e-05)"
    assert pose_text(np.array([])) == "q = ()"


def test_worst_keeps_the_largest_value_and_where_it_occurred():
    """Each quantity keeps its largest value and a copy of that sample's positions (a
    later change to the caller's array does not move it); ties keep the first."""
    worst = Worst()
    pose = np.array([0.1, 0.2])
    worst.measure("condition", 10.0, pose)
    worst.measure("condition", 5.0, np.array([9.0, 9.0]))
    worst.measure("condition", 10.0, np.array([8.0, 8.0]))
    pose[:] = -1.0
    assert worst.measured == {"condition": 10.0}
    np.testing.assert_array_equal(worst.where["condition"], [0.1, 0.2])
    worst.measure("condition", 12.0, np.array([3, 4]))
    assert worst.measured["condition"] == 12.0 and worst.where["condition"].dtype == float


def test_worst_reports_the_highest_scoring_sample_per_rule():
    """`note` keeps, per rule, the message and subject of the highest score."""
    worst = Worst()
    worst.note("D006", 1e-6, "small", "j1")
    worst.note("D006", 1e-3, "large", "j2")
    worst.note("D006", 1e-4, "middle")
    worst.note("D004", 0.5, "other")
    assert worst.entries == {"D006": (1e-3, "large", "j2"), "D004": (0.5, "other", None)}


def test_a_positive_definite_matrix_gives_its_condition_and_no_finding():
    """diag(4, 0.5): eigenvalues (0.5, 4), condition 8, smallest eigenvalue negated −0.5;
    below the limit, no entry."""
    worst = Worst()
    positions = np.array([0.3, -0.2])
    eigenvalues = definiteness(_target(), np.diag([4.0, 0.5]), positions, worst,
                               ["shoulder", "elbow"], "")
    np.testing.assert_allclose(eigenvalues, [0.5, 4.0])
    assert worst.measured == pytest.approx({"min_eigenvalue_negated": -0.5, "condition": 8.0})
    np.testing.assert_array_equal(worst.where["condition"], positions)
    assert worst.entries == {}


def test_an_ill_conditioned_matrix_is_d003_along_its_weakest_joint():
    """Condition 8 above a limit of 5: D003 naming the joint of the smallest eigenvalue
    (the second here), with the condition and that eigenvalue."""
    worst = Worst()
    definiteness(_target(condition_limit=5.0), np.diag([4.0, 0.5]), np.zeros(2), worst,
                 ["shoulder", "elbow"], "")
    score, message, subject = worst.entries["D003"]
    assert score == pytest.approx(8.0) and subject == "elbow"
    assert "M has condition number 8 (smallest eigenvalue 0.5, mostly along joint " \
           "'elbow'), above 5" in message and message.startswith("at q = (0, 0), ")


def test_an_indefinite_matrix_is_d002_and_no_condition_is_measured():
    """A rotated diag(2, −1): eigenvalues as numpy's, D002 scored by the negated smallest
    eigenvalue, along the joint its eigenvector mostly moves; the coupled model's numbers
    are prefixed and its message says which matrix."""
    angle = 0.3  # the eigenvector of −1 is (−sin, cos): mostly the second joint
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    M = R @ np.diag([2.0, -1.0]) @ R.T
    worst = Worst()
    eigenvalues = definiteness(_target(), M, np.array([1.0, 2.0]), worst, ["a", "b"],
                               " of the coupled model")
    np.testing.assert_allclose(eigenvalues, np.linalg.eigvalsh(M))
    assert set(worst.measured) == {"coupled_min_eigenvalue_negated"}
    assert worst.measured["coupled_min_eigenvalue_negated"] == pytest.approx(1.0)
    score, message, subject = worst.entries["D002"]
    assert (score, subject) == (pytest.approx(1.0), "b")
    assert "M of the coupled model is not positive definite: smallest eigenvalue -1" in message


def test_every_dynamics_rule_up_to_d011_has_a_hint():
    """HINTS covers D001–D011 (D012, D013 give their own), and names only real rules."""
    assert set(HINTS) == {f"D0{i:02d}" for i in range(1, 12)}
    assert set(HINTS) <= set(RULES) and all(HINTS.values())
