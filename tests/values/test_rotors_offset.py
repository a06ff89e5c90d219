"""A rotor file's `offset`: a constant torque added to τ in inverse and gravity."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.errors import InputError


def test_offset_adds_to_inverse_and_gravity(tmp_path):
    """inverse and gravity of the pendulum with offset −0.3 N·m are those without it,
    minus 0.3 N·m (closed form: the offset is a constant)."""
    rotors = tmp_path / "r.toml"
    rotors.write_text("[pivot]\noffset = -0.3\n")
    plain, shifted = robodyn.load("pendulum"), robodyn.load("pendulum", rotors=str(rotors))
    state = dict(q="0.4", qd="0.7", qdd="1.1")
    assert np.isclose(shifted.inverse(**state)["tau"][0], plain.inverse(**state)["tau"][0] - 0.3)
    assert np.isclose(shifted.gravity(q="0.4")["tau"][0], plain.gravity(q="0.4")["tau"][0] - 0.3)


def test_offset_must_be_a_number(tmp_path):
    """A text offset is refused naming the file, joint and key."""
    rotors = tmp_path / "r.toml"
    rotors.write_text('[pivot]\noffset = "a lot"\n')
    with pytest.raises(InputError, match=r"\[pivot\] offset"):
        robodyn.load("pendulum", rotors=str(rotors))
