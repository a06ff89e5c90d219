"""Turning what an API caller passes into SI arrays: text with units, numbers or maps.

Every value the Python API takes may be a string as a user types it ("0, 30 deg"),
plain numbers in SI units, or (for per-joint vectors) a mapping of joint names to either.
The same checks apply as on the command line.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from robodyn.errors import InputError, NameNotFound, one_line
from robodyn.values.units import Kind
from robodyn.values.vectors import (
    JOINT_QUANTITY_KINDS,
    MAX_MAGNITUDE,
    parse_joint_vector,
    parse_vector,
)

Value = str | float | int | Sequence[float] | np.ndarray | Mapping[str, Any]


def _finite(values: np.ndarray, what: str) -> np.ndarray:
    if not np.isfinite(values).all() or (np.abs(values) > MAX_MAGNITUDE).any():
        raise InputError(f"{what}: values must be finite and at most {MAX_MAGNITUDE:g} in SI "
                         f"units, got {', '.join(f'{v:g}' for v in values[:12])}")
    return values


def _not_numbers(value: object, what: str) -> InputError:
    return InputError(f"{what}: expected a number or a text with a unit, got "
                      f"{one_line(repr(value), 80)}",
                      'give numbers in SI units or texts such as "30 deg"')


def _numbers(value: object, kinds: Sequence[Kind], what: str,
             entry: Callable[[int], str]) -> np.ndarray:
    """An array of floats from numbers, or from a list whose entries are numbers or texts
    with units (each converted by its kind: `kinds[i]`, the last for all beyond)."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        pass
    if isinstance(value, bytes | bytearray | str) or not isinstance(value, Sequence | np.ndarray):
        raise _not_numbers(value, what)
    if isinstance(value, np.ndarray) and value.ndim != 1:
        raise _not_numbers(value, what)
    return np.array([as_scalar(item, kinds[min(i, len(kinds) - 1)], entry(i))
                     for i, item in enumerate(value)])


def as_vector(value: Value, kind: Kind, what: str, size: int | None = None) -> np.ndarray:
    """An SI vector from text with units, numbers in SI, or a list of either."""
    if isinstance(value, str):
        return parse_vector(value, kind, what, size)
    if isinstance(value, bytes | bytearray):
        raise _not_numbers(value, what)
    array = np.atleast_1d(_numbers(value, (kind,), what, lambda i: f"{what} entry {i + 1}"))
    if array.ndim != 1 or (size is not None and array.size != size):
        raise InputError(f"{what}: expected {size or 'a list of'} values, got shape "
                         f"{array.shape}")
    return _finite(array, what)


def as_scalar(value: str | float, kind: Kind, what: str) -> float:
    """One SI value from text with a unit ("2 kg") or a number in SI."""
    if isinstance(value, bool):
        raise InputError(f"{what}: expected a number, got {value!r}")
    if isinstance(value, str):
        return float(parse_vector(value, kind, what, 1)[0])
    if isinstance(value, bytes | bytearray):
        raise _not_numbers(value, what)
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise _not_numbers(value, what) from None
    if not math.isfinite(number) or abs(number) > MAX_MAGNITUDE:
        raise InputError(f"{what}: {number!r} is not a finite number of at most "
                         f"{MAX_MAGNITUDE:g}")
    return number


def as_joint_vector(value: Value | None, names: Sequence[str], prismatic: Sequence[bool],
                    quantity: str, what: str, missing: float = 0.0) -> np.ndarray:
    """One SI value per joint from text, numbers in joint order, or {name: value}.

    None gives zeros; joints a {name: value} map (or name=value text) leaves out get
    `missing` (0 for a state; NaN for a measurement: not measured).
    """
    if value is None:
        return np.zeros(len(names))
    if isinstance(value, str):
        return parse_joint_vector(value, names, prismatic, quantity, what, missing)
    if isinstance(value, Mapping):
        index = {name: i for i, name in enumerate(names)}
        values = np.full(len(names), missing)
        for name, entry in value.items():
            if name not in index:
                raise NameNotFound(what, "joint", str(name), names)
            i = index[name]
            kind = JOINT_QUANTITY_KINDS[quantity][int(prismatic[i])]
            values[i] = as_scalar(entry, kind, f"{what} of joint '{name}'")
        return values
    if isinstance(value, bytes | bytearray):
        raise _not_numbers(value, what)
    kinds = [JOINT_QUANTITY_KINDS[quantity][int(p)] for p in prismatic]
    array = _numbers(value, kinds or [JOINT_QUANTITY_KINDS[quantity][0]], what,
                     lambda i: (f"{what} of joint '{names[i]}'" if i < len(names)
                                else f"{what} entry {i + 1}")).reshape(-1)
    if array.size != len(names):
        raise InputError(f"{what}: expected {len(names)} values, one per joint "
                         f"({', '.join(names[:12])}), got {array.size}")
    return _finite(array, what)
