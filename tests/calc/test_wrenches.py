"""`wrench_at` (calc/wrenches.py), the body of `Robot.make_wrench`: the default frame,
force and moment in SI from text with units, and its errors naming the option."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.calc.wrenches import wrench_at
from robodyn.description.load import load_description
from robodyn.dynamics.wrench import REFERENCES
from robodyn.errors import InputError, NameNotFound
from robodyn.model import build_model


@pytest.fixture(scope="module")
def ir6():  # type: ignore[no-untyped-def]
    return build_model(load_description("ir6"))


def test_default_frame_is_the_tool_and_missing_parts_are_zero(ir6):
    """No frame: ir6's one end effector, tool0; a force alone has a zero moment (and a
    moment alone a zero force), both 3-vectors; the reference is kept."""
    pushed = wrench_at(ir6, None, [1.0, -2.0, 3.0], None, "world", "--frame")
    assert pushed.frame == "tool0" and pushed.reference == "world"
    np.testing.assert_array_equal(pushed.force, [1.0, -2.0, 3.0])
    np.testing.assert_array_equal(pushed.moment, np.zeros(3))
    turned = wrench_at(ir6, "wrist_2_link", None, (0.0, 0.5, 0.0), "local", "--frame")
    assert turned.frame == "wrist_2_link" and turned.reference == "local"
    np.testing.assert_array_equal(turned.force, np.zeros(3))
    np.testing.assert_array_equal(turned.moment, [0.0, 0.5, 0.0])


def test_text_with_units_becomes_si():
    """"1 kN, 2 N, 0" is (1000, 2, 0) N and "10 N*cm 0 0" is (0.1, 0, 0) N·m."""
    robot = build_model(load_description("two_link_arm"))
    wrench = wrench_at(robot, "tip", "1 kN, 2 N, 0", "10 N*cm 0 0", "local-world-aligned",
                       "--frame")
    np.testing.assert_allclose(wrench.force, [1000.0, 2.0, 0.0], rtol=1e-12)
    np.testing.assert_allclose(wrench.moment, [0.1, 0.0, 0.0], rtol=1e-12)


def test_every_reference_is_accepted_and_another_is_refused(ir6):
    """The three references pass; another is an InputError naming it and listing them."""
    for reference in REFERENCES:
        assert wrench_at(ir6, "tool0", [0, 0, 1], None, reference, "--frame").reference \
            == reference
    with pytest.raises(InputError, match="unknown reference 'body'") as error:
        wrench_at(ir6, "tool0", [0, 0, 1], None, "body", "--frame")
    assert error.value.hint == "use one of world, local, local-world-aligned"


def test_an_unknown_frame_is_named_with_the_option_given(ir6):
    """A frame that does not exist: NameNotFound under the caller's option name, with
    the closest frame suggested."""
    with pytest.raises(NameNotFound, match="--at: no frame named 'tool1'") as error:
        wrench_at(ir6, "tool1", [0, 0, 1], None, "world", "--at")
    assert "did you mean 'tool0'?" in (error.value.hint or "")


def test_values_of_the_wrong_kind_or_count_name_their_option(ir6):
    """Two force values, or a moment in kilograms: InputErrors naming --force and
    --moment."""
    with pytest.raises(InputError, match="--force: expected 3 values, got 2"):
        wrench_at(ir6, None, "1 2", None, "world", "--frame")
    with pytest.raises(InputError, match="--moment entry 1: '1 kg' is not a torque"):
        wrench_at(ir6, None, None, "1 kg 0 0", "world", "--frame")


def test_a_robot_without_one_end_effector_needs_the_frame():
    """The quadruped has four leg ends: with no frame the error lists them and asks
    for --frame."""
    robot = build_model(load_description("quadruped"))
    with pytest.raises(InputError, match="robot 'quadruped' has 4 end effectors") as error:
        wrench_at(robot, None, [0, 0, 1], None, "world", "--frame")
    assert error.value.hint == "name the frame with --frame"
