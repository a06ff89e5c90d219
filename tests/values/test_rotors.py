"""Rotor side files: armature = J_rotor · G²."""

from __future__ import annotations

import pytest

from robodyn.errors import InputError
from robodyn.values.rotors import load_armature


def write(tmp_path, text):
    path = tmp_path / "rotors.toml"
    path.write_text(text)
    return str(path)


def test_rotor_inertia_times_gear_ratio_squared(tmp_path):
    """J = 3.3e-5 kg·m² behind a 100:1 gear reflects 0.33 kg·m²; armature adds directly."""
    path = write(tmp_path, "[a]\nrotor_inertia = 3.3e-5\ngear_ratio = 100\n"
                           "[b]\narmature = 0.5\n[c]\nrotor_inertia = \"0.5 kg*cm^2\"\n"
                           "gear_ratio = 10\narmature = 0.1\n")
    armature = load_armature(path)
    assert armature["a"] == pytest.approx(0.33)
    assert armature["b"] == 0.5
    assert armature["c"] == pytest.approx(0.5e-4 * 100 + 0.1)


@pytest.mark.parametrize("text, message", [
    ("[a]\nrotor_inertia = 1\n", "rotor_inertia and gear_ratio go together"),
    ("[a]\ninertia = 1\n", "unknown key 'inertia'"),
    ("[a]\narmature = -1\n", r"must be a number from 0 to 1e\+12"),
    ("[a]\narmature = \"2 kg\"\n", "is not a moment of inertia"),
    ("a = 1\n", "expected a table"),
    ("[a\n", "not valid TOML"),
])
def test_bad_rotor_files_are_named(tmp_path, text, message):
    """Each defect names the file and joint."""
    path = write(tmp_path, text)
    with pytest.raises(InputError, match=message) as caught:
        load_armature(path)
    assert path in str(caught.value)


def test_damping_and_friction_replace_the_urdf_dynamics(tmp_path):
    """damping and friction per joint replace <dynamics>: τ_f = b·q̇ + c·sign(q̇)."""
    from robodyn.api import load
    from robodyn.values.rotors import load_rotors

    path = write(tmp_path, "[pivot]\ndamping = 0.8\nfriction = 0.3\n[other]\narmature = 1\n")
    armature, friction = load_rotors(path)
    assert armature == {"other": 1.0} and friction == {"pivot": {"damping": 0.8,
                                                                 "friction": 0.3}}
    only = write(tmp_path, "[pivot]\nfriction = 0.3\n")
    result = load("pendulum", rotors=only).inverse(q=[0], qd=[2.0], terms=True)
    assert result["friction"][0] == pytest.approx(0.05 * 2.0 + 0.3)  # URDF damping kept
    assert result.inputs["friction_from_rotors"] == ["pivot"]


@pytest.mark.parametrize("text, message", [
    ("[pivot]\ndamping = \"0.8 N*m*s/rad\"\n", "expected a number in SI units"),
    ("[pivot]\nfriction = -0.1\n", "must be a number from 0"),
    ("[pivt]\nfriction = 0.1\n", "no moving joint named 'pivt'.*did you mean 'pivot'"),
])
def test_bad_friction_entries_are_named(tmp_path, text, message):
    """Friction in a side file: SI numbers of a joint that exists."""
    from robodyn.api import load

    with pytest.raises(InputError, match=message):
        load("pendulum", rotors=write(tmp_path, text))
