"""render.diff_layout: the words of `robodyn diff`'s tables, from hand-made results whose
every number is chosen so the expected words follow by hand (a mass 2 → 3 kg is +50 %,
a capacity known on one side only has no Δ)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.changes.record import WorstDelta
from robodyn.changes.semantic import Change
from robodyn.findings import Finding, Severity
from robodyn.render.diff_layout import (
    POSE_SHOWN,
    change_rows,
    consequence_rows,
    distinct,
    finding_rows,
    gravity_rows,
    headline,
    number,
    percent,
    signed,
    trajectory_rows,
    verdict,
    where,
)

from diff_support import diff


@pytest.mark.parametrize("value, words", [
    (None, "–"), (float("nan"), "–"), (float("inf"), "∞"), (-float("inf"), "-∞"),
    (0.0, "0"), (-0.0, "0"), (0, "0"), (True, "True"), ("revolute", "revolute"),
    (1 / 3, "0.3333"), (123456.0, "1.235e+05"), (7, "7"),
    ([1.0, 0.5], "(1, 0.5)"), ([], "()"), (["a", "b"], "a; b"),
    ({"xyz": [0.0, 1.0], "rpy": 0.25}, "xyz (0, 1), rpy 0.25")])
def test_number_words(value, words):
    """None and NaN a dash, infinities ∞, zero 0 (never -0), four significant digits,
    lists in parentheses, lists of words joined by '; ', maps as 'key value'."""
    assert number(value) == words


def test_number_takes_its_digits():
    """`digits` significant digits, down into lists and maps."""
    assert number(math.pi, 7) == "3.141593"
    assert number({"x": [math.pi]}, 2) == "x (3.1)"


FLOATS = st.floats(-1e300, 1e300)  # 4 digits of a double near its largest read as inf


@settings(max_examples=150, deadline=None)
@given(FLOATS, FLOATS)
def test_distinct_values_print_apart_and_equal_ones_alike(a, b):
    """Two different numbers never print as the same words (at most 17 digits tell any
    two doubles apart); equal ones print with the table's four digits; each word reads
    back within its own rounding."""
    old, new = distinct(a, b)
    if a == b:
        assert (old, new) == (number(a), number(b))
    else:
        assert old != new
        for word, value in ((old, a), (new, b)):
            assert float(word) == pytest.approx(value, rel=1e-3, abs=1e-300)


def test_distinct_lists_of_different_lengths_and_maps_of_different_keys_go_whole():
    """Only lists of one length and maps of the same keys go element by element; others
    print whole, as `number` does."""
    assert distinct([1.0], [1.0, 2.0]) == ("(1)", "(1, 2)")
    assert distinct({"a": 1.0}, {"b": 1.0}) == ("a 1", "b 1")
    assert distinct(None, 2.5) == ("–", "2.5")


@pytest.mark.parametrize("value, words", [(2.5, "+2.5"), (0.0, "+0"), (-0.125, "-0.125"),
                                          (None, "–"), (-1e-7, "-1e-07")])
def test_signed_has_a_sign_and_the_ascii_minus(value, words):
    """Every difference has its sign, and a minus is '-' (never U+2212)."""
    assert signed(value) == words


@pytest.mark.parametrize("old, new, words", [
    (2.0, 3.0, "+50.0 %"), (4.0, 3.0, "-25.0 %"), (-2.0, -1.0, "+50.0 %"),
    (0.0, 1.0, ""), (None, 1.0, ""), (1.0, None, ""), (1.0, float("inf"), ""),
    (float("inf"), float("inf"), "")])
def test_percent_is_relative_to_the_old_magnitude(old, new, words):
    """(new − old)/|old| with a sign and one decimal; nothing without an old value, from
    0, or where the change is not finite."""
    assert percent(old, new) == words


def test_headline_names_the_changes_the_mass_the_capacity_and_the_findings():
    """Counts with their plurals, the mass change with its percentage, the capacity
    change, the findings introduced and resolved."""
    error = Finding("new.urdf", "I003", Severity.ERROR, "forearm", "broken")
    result = diff(changes=[Change("base", "link", "mass", 2.0, 3.0)], introduced=[error])
    assert headline(result) == ("1 change; total mass 2 → 3 kg (+50.0 %); payload capacity "
                                "4 → 3 kg; 1 finding introduced, 0 resolved")
    two = diff(changes=[Change("base", "link", "mass", 2.0, 3.0)] * 2, resolved=[error] * 2)
    assert headline(two).startswith("2 changes;")
    assert headline(two).endswith("; 0 findings introduced, 2 resolved")


def test_headline_leaves_out_what_did_not_change():
    """No change, the same mass, the same capacity, an unknown one: only the findings."""
    for capacity in ({"old": 3.0, "new": 3.0, "frame": "tool"},
                     {"old": None, "new": 3.0, "frame": "tool"}):
        result = diff(mass=(2.0, 2.0), capacity=capacity)
        assert headline(result) == "no semantic change; 0 findings introduced, 0 resolved"


def test_a_massless_robot_gaining_mass_has_no_percentage():
    """0 → 1 kg: the mass change without a relative one."""
    assert "total mass 0 → 1 kg;" in headline(diff(mass=(0.0, 1.0)))


def test_change_rows_put_the_unit_on_the_field():
    """A field with a unit gets it in brackets; limits (unit of their joint) and fields
    without an entry get none; old and new are the words that tell them apart."""
    result = diff(changes=[Change("base", "link", "mass", 2.0, 2.00001),
                           Change("elbow", "joint", "lower", -1.0, -1.5),
                           Change("elbow", "joint", "type", "revolute", "prismatic")])
    assert change_rows(result) == [
        ["base", "link", "mass [kg]", "2", "2.00001"],
        ["elbow", "joint", "lower", "-1", "-1.5"],
        ["elbow", "joint", "type", "revolute", "prismatic"]]


def test_gravity_rows_per_joint_with_its_unit_and_worst_change():
    """A revolute joint's torques in N·m, a prismatic one's in N; the worst |Δg| with its
    share of the old peak and its pose; a joint without one has dashes."""
    assert gravity_rows(diff()) == [
        ["shoulder", "4", "6", "+2", "-3 (25.0 %)", "0.5, 0.1", "N·m"],
        ["slide", "19.62", "29.43", "+9.81", "–", "–", "N"]]


def test_a_worst_change_without_an_old_peak_has_no_percentage():
    """relative None (the old torque was 0 everywhere): the signed change alone."""
    result = diff(gravity={"q": [0.0, 0.0], "old": [0.0, 0.0], "new": [1.0, 0.0],
                           "delta": [1.0, 0.0],
                           "worst": [WorstDelta("shoulder", 1.0, [0.0, 0.0], None)]})
    assert gravity_rows(result)[0][4] == "+1"


def test_where_is_any_for_no_change_and_shortens_long_poses():
    """No change (|Δ| ≤ 1e-9): any pose; a short pose at two decimals; a long one its
    first POSE_SHOWN values and how many more."""
    assert where([0.5, 0.25], 1e-10) == "any"
    assert where([0.5, -0.004, 1.257], 1.0) == "0.5, 0, 1.26"
    long = where([0.1] * (POSE_SHOWN + 3), -2.0)
    assert long == ", ".join(["0.1"] * POSE_SHOWN) + " … (3 more; --format json has all)"


def test_consequence_rows_mass_com_capacity_and_condition():
    """Mass with its Δ, the COM with its Δ per component, the capacity at its frame, the
    condition's median and maximum with their relative change."""
    assert consequence_rows(diff()) == [
        ["total mass [kg]", "2", "3", "+1"],
        ["centre of mass at q [m]", "(0, 0, 0.5)", "(0, 0.25, 0.5)", "(0, 0.25, 0)"],
        ["payload capacity at tool [kg]", "4", "3", "-1"],
        ["cond M(q), median of samples", "10", "20", "+100.0 %"],
        ["cond M(q), max of samples", "100", "100", "+0.0 %"]]


def test_a_capacity_known_on_one_side_has_no_delta_and_none_no_row():
    """Known on one side: its row, Δ a dash; known on neither: no row."""
    one = consequence_rows(diff(capacity={"old": None, "new": 3.0, "frame": "tool"}))
    assert ["payload capacity at tool [kg]", "–", "3", "–"] in one
    none = consequence_rows(diff(capacity={"old": None, "new": None, "frame": None}))
    assert not any("payload" in row[0] for row in none)


def test_trajectory_rows_old_to_new_with_percentages():
    """No run: no rows. A run: each joint's peak, RMS and peak/limit as 'old → new (%)',
    the percentage left out where there is none."""
    assert trajectory_rows(diff()) == []
    run = {"path": "run.csv", "peak_tau": {"old": [2.0, 1.0], "new": [3.0, 1.0]},
           "rms_tau": {"old": [1.0, 0.0], "new": [0.5, 0.5]},
           "peak_effort_ratio": {"old": [0.2, None], "new": [0.3, None]}}
    assert trajectory_rows(diff(trajectory=run)) == [
        ["shoulder", "2 → 3 (+50.0 %)", "1 → 0.5 (-50.0 %)", "0.2 → 0.3 (+50.0 %)"],
        ["slide", "1 → 1 (+0.0 %)", "0 → 0.5", "– → –"]]


def test_finding_rows_introduced_before_resolved():
    """Introduced findings first, then resolved ones; a whole-file finding's element is a
    dash."""
    introduced = [Finding("new.urdf", "I003", Severity.ERROR, "forearm", "broken")]
    resolved = [Finding("old.urdf", "D011", Severity.INFO, None, "coupled")]
    assert finding_rows(diff(introduced=introduced, resolved=resolved)) == [
        ["introduced", "error", "I003", "forearm", "broken"],
        ["resolved", "info", "D011", "–", "coupled"]]


def test_verdict_says_what_decides_the_exit_code():
    """Without an exceeded limit: the exit code and --fail-on; with one: exit 1 and each
    quantity over its limit."""
    assert verdict(diff()) == "exit 0 (--fail-on error: only introduced findings count)"
    error = Finding("new.urdf", "I003", Severity.ERROR, "forearm", "broken")
    assert verdict(diff(introduced=[error], fail_on="warning")).startswith("exit 1 (")
    over = diff(exceeded=[("gravity", 50.04, 10.0), ("peak-torque", 12.5, 2.5)])
    assert verdict(over) == ("exit 1: gravity changed 50.0 % (limit 10 %); peak-torque "
                             "changed 12.5 % (limit 2.5 %)")
