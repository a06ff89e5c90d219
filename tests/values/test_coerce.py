"""values/coerce.py: what an API caller passes (text with units, SI numbers, {joint:
value} maps) into SI arrays, against hand-converted values, and the refusals with
messages naming the option, the joint and the value."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robodyn.errors import InputError, NameNotFound
from robodyn.values import units
from robodyn.values.coerce import as_joint_vector, as_scalar, as_vector
from robodyn.values.vectors import MAX_MAGNITUDE

NAMES = ["elbow", "slide"]  # a revolute joint, then a prismatic one
PRISMATIC = [False, True]


def test_vector_text_and_numbers_agree():
    """Text with units is converted to SI ("10 cm, 2 mm" → 0.1, 0.002 m); numbers are
    taken as SI, a scalar as one value."""
    np.testing.assert_allclose(as_vector("10 cm, 2 mm", units.LENGTH, "--x"), [0.1, 0.002],
                               rtol=1e-15)
    np.testing.assert_array_equal(as_vector([0.1, 0.002], units.LENGTH, "--x"),
                                  [0.1, 0.002])
    np.testing.assert_array_equal(as_vector(3, units.LENGTH, "--x", 1), [3.0])


@pytest.mark.parametrize(("value", "size", "message"), [
    ([1.0, 2.0], 3, "--x: expected 3 values, got shape (2,)"),
    ([[1.0, 2.0]], None, "--x: expected a list of values, got shape (1, 2)"),
    ("1 2", 3, "--x: expected 3 values, got 2"),
])
def test_vector_of_the_wrong_size_or_shape(value, size, message):
    """A vector of another size than asked, or not one-dimensional, is refused with its
    shape."""
    with pytest.raises(InputError) as caught:
        as_vector(value, units.LENGTH, "--x", size)
    assert str(caught.value).startswith(message)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 2 * MAX_MAGNITUDE])
def test_vector_values_must_be_finite_and_bounded(bad):
    """NaN, ±inf or a magnitude above 1e12 (SI) is refused, the values shown."""
    with pytest.raises(InputError, match=r"--x: values must be finite and at most 1e\+12 "
                                         r"in SI units, got 1, "):
        as_vector([1.0, bad], units.LENGTH, "--x")
    np.testing.assert_array_equal(as_vector([-MAX_MAGNITUDE], units.LENGTH, "--x"),
                                  [-MAX_MAGNITUDE])


def test_scalar_from_text_or_number():
    """Text is converted ("500 g" is 0.5 kg, "2 ms" 0.002 s); a number is taken as SI."""
    assert as_scalar("500 g", units.MASS, "--payload") == pytest.approx(0.5, rel=1e-15)
    assert as_scalar("2 ms", units.TIME, "--dt") == pytest.approx(0.002, rel=1e-15)
    assert as_scalar(7, units.MASS, "--payload") == 7.0
    assert isinstance(as_scalar(7, units.MASS, "--payload"), float)


def test_scalar_of_the_wrong_kind_names_what_it_is_not():
    """A time is not a mass: "3 s" is refused, naming the option, the text and the units to use."""
    with pytest.raises(InputError, match=r"--payload.*'3 s' is not a mass") as caught:
        as_scalar("3 s", units.MASS, "--payload")
    assert "kg" in str(caught.value.hint)


@pytest.mark.parametrize("value", [True, False])
def test_scalar_refuses_a_bool(value):
    """True is not taken as 1 kg: booleans are refused by name."""
    with pytest.raises(InputError, match=f"--payload: expected a number, got {value}"):
        as_scalar(value, units.MASS, "--payload")


@pytest.mark.parametrize("value", [math.nan, math.inf, -2e12])
def test_scalar_must_be_finite_and_bounded(value):
    """NaN, inf or |x| > 1e12 is refused, the value shown."""
    with pytest.raises(InputError, match=r"--dt: .* is not a finite number of at most 1e\+12"):
        as_scalar(value, units.TIME, "--dt")


def test_joint_vector_none_is_zeros():
    """No value gives zeros, one per joint."""
    values = as_joint_vector(None, NAMES, PRISMATIC, "qd", "--qd")
    np.testing.assert_array_equal(values, [0.0, 0.0])


def test_joint_vector_map_converts_each_joint_by_its_kind():
    """In {joint: value}, a revolute joint's q is an angle (90 deg → π/2 rad), a
    prismatic one's a length (10 cm → 0.1 m), numbers are SI; joints not named are 0."""
    both = as_joint_vector({"slide": "10 cm", "elbow": "90 deg"}, NAMES, PRISMATIC, "q", "--q")
    np.testing.assert_allclose(both, [np.pi / 2, 0.1], rtol=1e-15)
    one = as_joint_vector({"slide": 0.25}, NAMES, PRISMATIC, "q", "--q")
    np.testing.assert_array_equal(one, [0.0, 0.25])
    force = as_joint_vector({"slide": "2 kN"}, NAMES, PRISMATIC, "tau", "--tau")
    np.testing.assert_allclose(force, [0.0, 2000.0], rtol=1e-15)


def test_joint_vector_text_and_map_and_sequence_agree():
    """The same state as text, as a map and as SI numbers in joint order: one vector."""
    by_text = as_joint_vector("elbow=30 deg, slide=5 mm", NAMES, PRISMATIC, "q", "--q")
    by_map = as_joint_vector({"elbow": "30 deg", "slide": "5 mm"}, NAMES, PRISMATIC, "q",
                             "--q")
    by_numbers = as_joint_vector([np.pi / 6, 0.005], NAMES, PRISMATIC, "q", "--q")
    np.testing.assert_allclose(by_text, by_numbers, rtol=1e-15)
    np.testing.assert_allclose(by_map, by_numbers, rtol=1e-15)


def test_joint_vector_map_with_the_wrong_kind_names_the_joint():
    """An angle for a prismatic joint is refused, naming the joint."""
    with pytest.raises(InputError, match=r"--q of joint 'slide'.*'2 deg' is not a length"):
        as_joint_vector({"slide": "2 deg"}, NAMES, PRISMATIC, "q", "--q")


def test_joint_vector_map_with_an_unknown_joint_lists_the_joints():
    """A name that is no joint raises NameNotFound with the closest name and the list."""
    with pytest.raises(NameNotFound, match="--q: no joint named 'elbw'") as caught:
        as_joint_vector({"elbw": 1.0}, NAMES, PRISMATIC, "q", "--q")
    assert caught.value.names == NAMES
    assert "did you mean 'elbow'" in str(caught.value.hint)


def test_joint_vector_map_value_must_be_finite():
    """A map's non-finite number is refused, naming the joint."""
    with pytest.raises(InputError, match="--q of joint 'elbow': nan is not a finite"):
        as_joint_vector({"elbow": math.nan}, NAMES, PRISMATIC, "q", "--q")


def test_joint_vector_of_the_wrong_length_lists_the_joints():
    """Numbers in joint order must be one per joint; the message lists the joints."""
    with pytest.raises(InputError, match=r"--q: expected 2 values, one per joint "
                                         r"\(elbow, slide\), got 3"):
        as_joint_vector([0.0, 1.0, 2.0], NAMES, PRISMATIC, "q", "--q")


def test_joint_vector_numbers_must_be_finite():
    """Numbers in joint order with an inf are refused."""
    with pytest.raises(InputError, match="--q: values must be finite"):
        as_joint_vector(np.array([0.0, np.inf]), NAMES, PRISMATIC, "q", "--q")


def test_joint_vector_sequence_of_texts_converts_each_by_its_joint():
    """A list of texts with units, in joint order, is converted entry by entry as a map's
    values are (["90 deg", "10 cm"] → π/2 rad, 0.1 m); bare numbers in it are SI."""
    values = as_joint_vector(["90 deg", "10 cm"], NAMES, PRISMATIC, "q", "--q")
    np.testing.assert_allclose(values, [np.pi / 2, 0.1], rtol=1e-15)
    np.testing.assert_array_equal(as_joint_vector(["0.5", 2], NAMES, PRISMATIC, "q", "--q"),
                                  [0.5, 2.0])
    with pytest.raises(InputError, match=r"--q of joint 'slide'.*'2 deg' is not a length"):
        as_joint_vector([0, "2 deg"], NAMES, PRISMATIC, "q", "--q")


def test_vector_sequence_of_texts_converts_each():
    """as_vector takes a list of texts with units too (["1 N", "2 kN"] → 1, 2000 N)."""
    np.testing.assert_allclose(as_vector(["1 N", "2 kN", 0], units.FORCE, "--force", 3),
                               [1.0, 2000.0, 0.0], rtol=1e-15)


@pytest.mark.parametrize("value", [["a", "b"], [1j, 0], [[0, 1], [2]], [None, {}],
                                   b"0 0", {1, 2}, object(), (x for x in (1, 2))])
def test_values_that_are_not_numbers_are_input_errors(value):
    """Entries that are neither numbers nor texts with units (words, complex numbers,
    nested lists, bytes, sets, objects, generators) are refused as an InputError naming
    the option, never a bare ValueError or TypeError from NumPy."""
    with pytest.raises(InputError, match=r"^--q") as caught:
        as_joint_vector(value, NAMES, PRISMATIC, "q", "--q")
    assert "\n" not in str(caught.value)
    with pytest.raises(InputError, match=r"^--x"):
        as_vector(value, units.LENGTH, "--x")


@pytest.mark.parametrize("value", [[1.0], None, np.array([0.5]), {"a": 1}, 1j])
def test_scalar_that_is_not_a_number_is_an_input_error(value):
    """as_scalar (a map's entry, a payload mass) of a list, None, an array, a dict, a
    complex number: an InputError naming the option and the value."""
    with pytest.raises(InputError, match=r"^--payload: expected a number"):
        as_scalar(value, units.MASS, "--payload")


def test_one_value_of_the_wrong_kind_is_named_by_its_option_alone():
    """A scalar, a map's entry or a list's entry of the wrong kind is named once: "--q of
    joint 'slide': '2 deg'", "--force entry 2: '1 kg'" (no "entry 1" after it)."""
    with pytest.raises(InputError, match=r"^--q of joint 'slide': '2 deg' is not a length"):
        as_joint_vector({"slide": "2 deg"}, NAMES, PRISMATIC, "q", "--q")
    with pytest.raises(InputError, match=r"^--force entry 2: '1 kg' is not a force"):
        as_vector([0, "1 kg", 0], units.FORCE, "--force", 3)
    with pytest.raises(InputError, match=r"^--payload: '3 s' is not a mass"):
        as_scalar("3 s", units.MASS, "--payload")
