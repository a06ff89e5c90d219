"""CheckOptions' own bounds: every setting refused just outside its range and accepted at
its edges, the step budget of the simulation, and the settings that need a floating base."""

from __future__ import annotations

import dataclasses
import re

import pytest

from robodyn.checks.options import MAX_STEPS, CheckOptions
from robodyn.errors import InputError
from robodyn.model import Payload

#: field → (values at the edges of its range, values just outside it, the name shown)
BOUNDS = {
    "samples": ([1, 100_000], [0, 100_001], "samples"),
    "seed": ([0, 2**32 - 1], [-1, 2**32], "seed"),
    "integrator": (["rk4", "euler", "semi-implicit"], ["RK4", "leapfrog"], "integrator"),
    "dt": ([1e-7, 1.0], [9e-8, 1.5], "dt"),
    "duration": ([0.0, 1.0], [-0.1, 3600.5], "duration"),
    "drift_limit": ([1e-300, 9e5], [0.0, 1e6], "drift-limit"),
    "condition_limit": ([1.0001, 1e299], [1.0, 1e300], "condition-limit"),
    "triangle_tolerance": ([0.0, 0.99], [-1e-9, 1.0], "triangle-tolerance"),
    "min_mass": ([0.0, 999_999.0], [-0.01, 1e6], "min-mass"),
    "jobs": ([1, 64], [0, 65], "jobs"),
    "base": (["fixed", "floating"], ["free"], "base"),
    "friction_coefficient": ([0.0, 999.0], [-0.1, 1e3], "friction-coefficient"),
}


@pytest.mark.parametrize("name", sorted(BOUNDS))
def test_each_setting_is_accepted_at_its_edges_and_refused_past_them(name):
    """The values at a range's ends construct; one just past either end is an InputError
    naming the setting (in its command-line spelling) and the value."""
    inside, outside, shown = BOUNDS[name]
    others = {"duration": 0.0} if name == "dt" else {}  # dt alone: no step budget to meet
    for value in inside:
        assert getattr(CheckOptions(**{name: value}, **others), name) == value
    for value in outside:
        with pytest.raises(InputError, match="expected") as caught:
            CheckOptions(**{name: value}, **others)
        assert caught.value.message.startswith(f"check setting {shown} = {value!r}: ")


@pytest.mark.parametrize("low, high", [(0.0, 100.0), (-5.0, 100.0), (100.0, 100.0),
                                       (200.0, 100.0), (1.0, 1e9)])
def test_density_range_must_be_positive_and_increasing(low, high):
    """density-min must be > 0 and below density-max, itself below 1e9 kg/m³."""
    with pytest.raises(InputError, match=r"density-min .* positive and below density-max"):
        CheckOptions(density_range=(low, high))
    assert CheckOptions(density_range=(1e-3, 1e8)).density_range == (1e-3, 1e8)


def test_the_simulation_step_budget_is_enforced():
    """duration / dt may reach MAX_STEPS but not pass it; the message gives both settings
    and the step count."""
    assert CheckOptions(duration=4.0, dt=4.0 / MAX_STEPS).duration == 4.0  # exactly at it
    with pytest.raises(InputError) as caught:
        CheckOptions(duration=10.0, dt=5e-6)
    message = caught.value.message
    assert "duration 10 s and dt 5e-06 s ask for 2e+06 steps" in message
    assert f"at most {MAX_STEPS}" in message and "larger dt" in (caught.value.hint or "")


@pytest.mark.parametrize("settings, flag", [
    ({"contacts": ("left_foot",)}, "--contact"),
    ({"srdf": "robot.srdf"}, "--srdf"),
    ({"stance": "standing"}, "--stance"),
])
def test_stance_settings_need_a_floating_base(settings, flag):
    """Contacts, an SRDF or a stance with a fixed base are refused, naming the option;
    with base floating they are accepted."""
    with pytest.raises(InputError, match=f"check {flag} needs --base floating"):
        CheckOptions(**settings)
    options = CheckOptions(base="floating", **settings)
    assert all(getattr(options, key) == value for key, value in settings.items())


@pytest.mark.parametrize("mass, ok", [(0.0, True), (1e6, True), (-0.5, False), (2e6, False)])
def test_payload_mass_is_bounded(mass, ok):
    """A payload's mass must be from 0 to 1e6 kg; the message gives the mass."""
    if ok:
        assert CheckOptions(payload=Payload(mass)).payload == Payload(mass)
    else:
        words = f"--payload: mass {mass:g} kg must be from 0 to 1e6"
        with pytest.raises(InputError, match=re.escape(words)):
            CheckOptions(payload=Payload(mass))


def test_options_are_frozen_and_replace_rechecks():
    """Options cannot be changed in place, and a copy made by `replace` is checked again."""
    options = CheckOptions()
    with pytest.raises(dataclasses.FrozenInstanceError):
        options.samples = 3  # type: ignore[misc]
    assert dataclasses.replace(options, samples=3).samples == 3
    with pytest.raises(InputError, match="check setting samples = 0"):
        dataclasses.replace(options, samples=0)


@pytest.mark.parametrize(("name", "value", "expected"), [
    ("samples", "16", "a whole number"), ("seed", 1.5, "a whole number"),
    ("jobs", True, "a whole number"), ("dt", "1 ms", "a number"),
    ("friction_coefficient", None, "a number"), ("density_range", (1.0,), "two numbers"),
    ("density_range", ("a", "b"), "two numbers"),
])
def test_a_setting_of_the_wrong_type_is_named(name, value, expected):
    """robodyn.check(..., samples="16") and the like: an InputError naming the setting and
    what it takes, not a bare TypeError from the bounds' comparisons."""
    shown = name.replace("_", "-")
    with pytest.raises(InputError, match=f"^check setting {shown} = .*: expected {expected}"):
        CheckOptions(**{name: value})
