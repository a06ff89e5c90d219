"""Reading vectors with units and joint names."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.errors import InputError
from robodyn.values import units
from robodyn.values.vectors import parse_joint_vector, parse_matrix, parse_scalar, parse_vector

NAMES = ["base", "lift", "quill"]
PRISMATIC = [False, False, True]


def q(text: str) -> np.ndarray:
    return parse_joint_vector(text, NAMES, PRISMATIC, "q", "--q")


@pytest.mark.parametrize("text", ["0, 30 deg, 100 mm", "0 30deg 0.1 m", "0,30 deg,10 cm",
                                  "0 0.5235987755982988 0.1"])
def test_positional_values_with_units(text):
    """Commas or spaces, units attached or apart, all give SI values."""
    np.testing.assert_allclose(q(text), [0.0, math.radians(30), 0.1], rtol=1e-15)


def test_named_values_leave_others_zero():
    """name=value pairs set those joints; the others are 0."""
    np.testing.assert_allclose(q("lift=90 deg, quill=5 mm"), [0, math.pi / 2, 0.005])


@pytest.mark.parametrize("text, message", [
    ("1 2", "expected 3 values, one per joint (base, lift, quill), got 2"),
    ("wrist=1", "no joint named 'wrist'"),
    ("base=1, base=2", "joint 'base' is given twice"),
    ("base=1 2 3", "mix of positional and name=value"),
    ("0, 3 kg, 0", "--q of joint 'lift': '3 kg' is not an angle"),
    ("0, 0, 30 deg", "--q of joint 'quill': '30 deg' is not a length"),
    ("0, 0, 1 parsec/s", "is not a length"),
    ("nan 0 0", "'nan' is not a number"),
    ("0 0 nan", "'nan' is not a number"),
    ("0 0 inf", "'inf' is not a number"),
    ("0 0 -", "'-' is not a number"),
    ("0 0 .", "'.' is not a number"),
    ("0 0 +-1", "'+-1' is not a number"),
    ("0 0 ١", "'١' is not a number"),
    ("", "no values given"),
    ("0, 0, 1 blorp", "unknown unit 'blorp'"),
])
def test_bad_joint_vectors_are_named(text, message):
    """Each bad vector is an input error that says what was expected."""
    with pytest.raises(InputError) as caught:
        q(text)
    assert message in str(caught.value)


def test_values_for_a_robot_without_joints_are_refused_by_count():
    """A vector given to a robot with no joint (a free body) is one value too many: an
    input error saying none were expected, not a crash on the hint's joint name."""
    with pytest.raises(InputError) as caught:
        parse_joint_vector("1", [], [], "q", "--q")
    assert caught.value.message == "--q: expected no values (the robot has no joint), got 1: 1"
    assert caught.value.hint == "give none"


def test_no_joints_take_the_empty_vector():
    """A robot without joints (a free rigid body) takes "" for each vector: zero values,
    as expected."""
    assert parse_joint_vector("", [], [], "q", "--q").shape == (0,)
    assert parse_joint_vector("  ", [], [], "tau", "--tau").shape == (0,)


def test_torque_units_by_joint_type():
    """τ takes N·m on revolute and N on prismatic joints."""
    tau = parse_joint_vector("1 N*m, 2000 mN*m, 3 N", NAMES, PRISMATIC, "tau", "--tau")
    np.testing.assert_allclose(tau, [1, 2, 3])
    with pytest.raises(InputError, match="'3 N' is not a torque"):
        parse_joint_vector("3 N, 2, 3", NAMES, PRISMATIC, "tau", "--tau")


def test_velocity_and_acceleration_units():
    """q̇ and q̈ accept angular and linear rates by joint type."""
    qd = parse_joint_vector("180 deg/s, 1 rad/s, 10 mm/s", NAMES, PRISMATIC, "qd", "--qd")
    np.testing.assert_allclose(qd, [math.pi, 1, 0.01])
    qdd = parse_joint_vector("0, 0, 9.81 m/s^2", NAMES, PRISMATIC, "qdd", "--qdd")
    np.testing.assert_allclose(qdd, [0, 0, 9.81])


def test_shared_trailing_unit_applies_to_all_entries():
    """'0 0 50 mm' is three lengths in millimetres."""
    np.testing.assert_allclose(parse_vector("0 0 50 mm", units.LENGTH, "--com", 3), [0, 0, 0.05])
    np.testing.assert_allclose(parse_vector("0, 0, -9.81", units.ACCELERATION, "--g", 3),
                               [0, 0, -9.81])


@pytest.mark.parametrize(("text", "expected"), [
    ("1 1 1 0 0 0 deg", [math.radians(1)] * 3 + [0] * 3),
    ("1, 2, 3, 4, 5, 6 deg", [math.radians(v) for v in range(1, 7)]),
    ("0, 30 deg, 1, 2, 3, 4", [0, math.radians(30), 1, 2, 3, 4]),  # mixed: per value
    ("1 2 3 4 5 6", [1, 2, 3, 4, 5, 6]),
])
def test_a_trailing_unit_after_bare_numbers_applies_to_all(text, expected):
    """'1 1 1 0 0 0 deg' is six angles in degrees; a unit among others stays its own."""
    six = [f"j{i}" for i in range(6)]
    np.testing.assert_allclose(parse_joint_vector(text, six, [False] * 6, "q", "--q"),
                               expected, rtol=1e-15)


def test_a_trailing_unit_on_mixed_joints():
    """'10 20 5 mm' is lengths for every joint: an error naming the revolute one; with a
    unit per value, or a fitting one on all-prismatic joints, it is read."""
    with pytest.raises(InputError) as caught:
        q("10 20 5 mm")
    assert str(caught.value).startswith(
        "--q: the unit 'mm' after the last value applies to every value, but joint 'base' "
        "is revolute and takes an angle")
    np.testing.assert_allclose(q("10 deg, 20 deg, 5 mm"),
                               [math.radians(10), math.radians(20), 0.005])
    np.testing.assert_allclose(parse_joint_vector("10 20 mm", ["x", "y"], [True, True], "q",
                                                  "--q"), [0.01, 0.02])
    tau = parse_joint_vector("1 2 3 kN", ["x", "y", "z"], [True] * 3, "tau", "--tau")
    np.testing.assert_allclose(tau, [1000, 2000, 3000])


def test_vector_size_is_enforced():
    """A 3-vector option refuses two values."""
    with pytest.raises(InputError, match="expected 3 values, got 2"):
        parse_vector("1 2", units.FORCE, "--force", 3)


def test_scalar_mass_in_grams():
    """'500 g' is 0.5 kg."""
    assert parse_scalar("500 g", units.MASS, "--payload") == pytest.approx(0.5)


def test_matrix_rows():
    """Rows separated by ';' of equal length."""
    np.testing.assert_array_equal(parse_matrix("4 1; 1 2", "--m"), [[4, 1], [1, 2]])
    with pytest.raises(InputError, match="rows of different lengths"):
        parse_matrix("4 1; 1", "--m")


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(-1e6, 1e6, allow_nan=False), min_size=3, max_size=3),
       st.sampled_from([("deg", math.pi / 180), ("rad", 1.0), ("", 1.0)]))
def test_formatted_numbers_round_trip(values, unit):
    """Any finite numbers written with repr and a unit read back as the same SI values."""
    name, factor = unit
    last = " m" if name else ""  # after bare numbers a unit would apply to all of them
    text = ", ".join(f"{v!r} {name}".strip() for v in values[:2]) + f", {values[2]!r}{last}"
    parsed = q(text)
    np.testing.assert_allclose(parsed[:2], np.array(values[:2]) * factor, rtol=1e-14, atol=0)
    assert parsed[2] == values[2]


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=40))
def test_any_text_is_read_or_refused_cleanly(text):
    """Whatever a user types, the result is values or an InputError, never a crash."""
    try:
        values = q(text)
    except InputError:
        return
    assert values.shape == (3,) and np.isfinite(values).all()


@pytest.mark.parametrize("text, expected", [
    ("[0, 1, 2]", [0.0, 1.0, 2.0]),
    ("0, 1 2", [0.0, 1.0, 2.0]),
    ("-pi/2, pi, 3*pi/4", [-np.pi / 2, np.pi, 3 * np.pi / 4]),
    ("2pi 0 0", [2 * np.pi, 0.0, 0.0]),
    ("90°, 45 deg, -pi / 4 rad", [np.pi / 2, np.pi / 4, -np.pi / 4]),
])
def test_spellings_engineers_write(text, expected):
    """Brackets, mixed separators, pi expressions and ° are understood."""
    values = parse_joint_vector(text, ["a", "b", "c"], [False] * 3, "q", "--q")
    np.testing.assert_allclose(values, expected, rtol=1e-15)


def test_name_equals_with_spaces():
    """`name = 30 deg` (spaces around =) is a named value."""
    values = parse_joint_vector("b = 30 deg, c=1", ["a", "b", "c"], [False] * 3, "q", "--q")
    np.testing.assert_allclose(values, [0.0, np.pi / 6, 1.0])


@pytest.mark.parametrize("text", ["5 Nm", "5 N m", "5 N*m", "5 N·m", "5 N * m",
                                  "5000 mN*m", "0.005 kN*m"])
def test_torque_spellings(text):
    """Nm, N m, N*m, N·m, mN*m, kN*m all read as newton-metres."""
    assert parse_scalar(text, units.TORQUE, "--tau") == pytest.approx(5.0, rel=1e-12)


def test_refused_values_say_what_was_understood():
    """A wrong count lists the values read."""
    with pytest.raises(InputError, match=r"got 2: 0, 30 deg"):
        parse_joint_vector("0, 30 deg", ["a", "b", "c"], [False] * 3, "q", "--q")


def test_a_reciprocal_unit_joins_its_number():
    """"100 1/s², 50 1/s^2" is two values with the unit 1/s²; "1/pi, 1/2" stays numbers."""
    assert parse_vector("100 1/s², 50 1/s^2", units.RATE_SQUARED, "--kp").tolist() == [100, 50]
    assert parse_vector("1/pi, 1/2", units.NUMBER, "x").tolist() == pytest.approx(
        [1 / math.pi, 0.5])


@settings(max_examples=3000, deadline=None)
@given(st.text(st.sampled_from(list("0123456789 .eE+-,\t٣_inafx[]")), max_size=20))
def test_plain_numbers_read_as_the_general_grammar_reads_them(text):
    """The shortcut for plain numbers gives the general grammar's items, or steps aside."""
    from robodyn.values.vectors import _items, _plain_numbers

    plain = _plain_numbers(text)
    try:
        general = _items(text, "--q")
    except InputError:
        assert plain is None
        return
    if plain is not None:
        assert plain == general
        assert [math.copysign(1, a.number) for a in plain] == [
            math.copysign(1, b.number) for b in general]  # -0 stays -0


@pytest.mark.parametrize("text, position", [
    ("1,,2", 2), (",1,2,3", 1), ("1,2,3,", 4), ("[1, ,2, 3]", 2), ("0 30 deg,,1", 3),
    (" , ", 1),
])
def test_an_empty_field_is_refused_at_its_position(text, position):
    """An empty field between commas is refused, naming its position: dropping it would
    shift every later value to the next joint."""
    with pytest.raises(InputError, match=rf"--q: empty value at position {position} of"):
        q(text)


@pytest.mark.parametrize("text", ["1, 2, 3", "1 2 3", "1,2,3", "1 ,2 , 3", "[1,2,3]"])
def test_commas_and_spaces_still_separate(text):
    """One comma, with or without spaces, or spaces alone separate values."""
    assert q(text).tolist() == [1.0, 2.0, 3.0]


@pytest.mark.parametrize("text, character, position", [
    ("1 \u202e deg 1 1", "\\u202e", 3),
    ("1\x00 1 1", "\\x00", 2),
    ("1\u200b, 1, 1", "\\u200b", 2),
    ("1 1 1\x85", "\\x85", 6),
    ("\ufeff1 1 1", "\\ufeff", 1),
    ("1 1 \udcff", "\\udcff", 5),
])
def test_control_and_format_characters_are_refused(text, character, position):
    """A control, bidi or format character (Cc, Cf) in a value is refused, shown escaped,
    at its position: "1 \\u202e deg" must not read as 1 rad."""
    with pytest.raises(InputError) as caught:
        q(text)
    message = str(caught.value)
    assert f"'{character}' at position {position}" in message
    assert message.isprintable()


def test_tabs_and_newlines_separate_values():
    """Tab, newline and carriage return are whitespace between values, not refused."""
    assert q("1\t2\r\n3").tolist() == [1.0, 2.0, 3.0]
