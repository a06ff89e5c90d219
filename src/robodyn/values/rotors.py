"""Rotor inertia (armature = J_rotor · G² per joint, not in URDF) and joint friction
from a side file.

The file is TOML, one table per joint::

    [shoulder_pan]
    rotor_inertia = 3.3e-5      # [kg·m²], or a string with a unit: "0.33 kg*cm^2"
    gear_ratio = 100            # motor turns per joint turn
    [wrist_3]
    armature = 0.012            # reflected inertia given directly [kg·m²]
    damping = 0.8               # viscous friction [N·m·s/rad] ([N·s/m]): replaces <dynamics>
    friction = 0.3              # Coulomb friction [N·m] ([N]): replaces <dynamics>
    offset = -0.05              # a constant torque [N·m] ([N]) added to the joint's τ

`damping` and `friction` are numbers in SI, as in URDF `<dynamics>`: what `inverse
--trajectory` fits to measured torques can be written here unchanged. `offset` (any
sign) is a constant torque added to the joint's τ (a torque sensor's bias, a cable's
pull): it counts with the joint's friction (inverse, trajectories, simulate, forward;
dropped by --no-friction) and is added to gravity's holding torques. `robodyn identify`
writes `armature` and `offset` here.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from robodyn.errors import InputError
from robodyn.files import read_input
from robodyn.values import units
from robodyn.values.vectors import MAX_MAGNITUDE, parse_scalar

MAX_BYTES = 1024 * 1024
MAX_MAGNITUDE_ARMATURE = 1e12  # [kg·m²]: J·G² of any real motor is far below

_KEYS = {"rotor_inertia", "gear_ratio", "armature", "damping", "friction", "offset"}
_FRICTION_KEYS = ("damping", "friction", "offset")


def _value(raw: object, where: str, kind: units.Kind) -> float:
    """A number, or a string with a unit, as an SI float."""
    if isinstance(raw, bool) or not isinstance(raw, int | float | str):
        raise InputError(f"{where}: expected a number, got {raw!r}")
    value = parse_scalar(raw, kind, where) if isinstance(raw, str) else float(raw)
    if not math.isfinite(value) or not 0.0 <= value <= MAX_MAGNITUDE:
        raise InputError(f"{where}: {raw!r} must be a number from 0 to {MAX_MAGNITUDE:g}")
    return value


def load_armature(path: str) -> dict[str, float]:
    """Read a rotor file into the armature of each joint it names [kg·m²] or [kg].

    Raises:
        InputError: unreadable file, TOML errors, unknown keys, negative values.
    """
    return load_rotors(path)[0]


def load_rotors(path: str) -> tuple[dict[str, float], dict[str, dict[str, float]]]:
    """Read a rotor file: the armature of each joint it names [kg·m²] or [kg], and the
    friction that replaces its URDF <dynamics> ({"damping": b, "friction": c}, SI) with
    its constant torque offset ({"offset": τ₀} [N·m] or [N]).

    Raises:
        InputError: unreadable file, TOML errors, unknown keys, negative values.
    """
    raw = read_input(Path(path), "rotor file", MAX_BYTES)
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not valid TOML: {exc}") from exc
    armature: dict[str, float] = {}
    friction: dict[str, dict[str, float]] = {}
    for joint, entry in data.items():
        where = f"{path}: [{joint}]"
        if not isinstance(entry, dict):
            raise InputError(f"{where}: expected a table of rotor_inertia, gear_ratio, armature")
        unknown = set(entry) - _KEYS
        if unknown:
            raise InputError(f"{where}: unknown key '{sorted(unknown)[0]}'",
                             f"use {', '.join(sorted(_KEYS))}")
        chosen = {key: (_offset if key == "offset" else _friction)(entry[key], f"{where} {key}")
                  for key in _FRICTION_KEYS if key in entry}
        if chosen:
            friction[joint] = chosen
        if not set(entry) - set(_FRICTION_KEYS):
            continue
        if ("rotor_inertia" in entry) != ("gear_ratio" in entry):
            raise InputError(f"{where}: rotor_inertia and gear_ratio go together")
        total = 0.0
        if "rotor_inertia" in entry:
            rotor = _value(entry["rotor_inertia"], f"{where} rotor_inertia", units.INERTIA)
            ratio = _value(entry["gear_ratio"], f"{where} gear_ratio", units.NUMBER)
            total += rotor * ratio**2
        if "armature" in entry:
            total += _value(entry["armature"], f"{where} armature", units.INERTIA)
        if not total <= MAX_MAGNITUDE_ARMATURE:
            raise InputError(f"{where}: the reflected inertia {total:g} is beyond any motor",
                             "check rotor_inertia [kg·m²] and gear_ratio")
        armature[joint] = total
    return armature, friction


def _friction(raw: object, where: str) -> float:
    """A damping or friction coefficient: a number from 0 to 1e12, SI."""
    if isinstance(raw, bool) or not isinstance(raw, int | float):
        raise InputError(f"{where}: expected a number in SI units, got {raw!r}",
                         "write it as in URDF <dynamics>: N·m·s/rad and N·m (N·s/m, N)")
    value = float(raw)
    if not math.isfinite(value) or not 0.0 <= value <= MAX_MAGNITUDE_ARMATURE:
        raise InputError(f"{where}: {raw!r} must be a number from 0 to "
                         f"{MAX_MAGNITUDE_ARMATURE:g}")
    return value


def _offset(raw: object, where: str) -> float:
    """A constant torque offset: a number of either sign, at most 1e12 in size, SI."""
    if isinstance(raw, bool) or not isinstance(raw, int | float):
        raise InputError(f"{where}: expected a number in SI units, got {raw!r}",
                         "write the offset in N·m (N for a prismatic joint)")
    value = float(raw)
    if not math.isfinite(value) or not abs(value) <= MAX_MAGNITUDE_ARMATURE:
        raise InputError(f"{where}: {raw!r} must be a number from "
                         f"{-MAX_MAGNITUDE_ARMATURE:g} to {MAX_MAGNITUDE_ARMATURE:g}")
    return value
