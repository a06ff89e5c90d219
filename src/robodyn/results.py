"""What a calculation returns: per-joint columns with units, the inputs, notes.

A `Result` is the public answer of the Python API (`result["tau"]` is a NumPy array in
SI units, `result.units["tau"]` its unit per joint) and what every renderer consumes.
It records the inputs it was computed for, so a pasted result says what it means.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robodyn.values.units import Kind

# Each generated method costs start-up time (Python 3.11 compiles it; benchmarks/startup.py),
# so the records get those they use: a Column or ColumnGroup holds arrays, which have no
# single truth value, so they are compared (and hashed) by identity, as a Result is.


@dataclass(frozen=True, eq=False)
class Column:
    """One per-joint quantity.

    Attributes:
        key: its name in JSON and CSV ("tau", "gravity").
        title: its heading in tables ("τ", "g(q)").
        values: one value per joint, SI (NaN where there is none).
        kinds: the kind (and so the unit) of each joint's value.
        text: words instead of numbers (a joint's type), or None.
        given: values the description gives (a URDF limit), printed as they are: never
            rounded to 0 as noise beside larger ones, as computed values are.
        integer: counts or indices (a joint's Pinocchio index): JSON integers, not floats.
    """

    key: str
    title: str
    values: np.ndarray
    kinds: tuple[Kind, ...]
    text: tuple[str, ...] | None = None
    given: bool = False
    integer: bool = False

    @property
    def uniform_kind(self) -> Kind | None:
        """The one kind of every value, or None when joints differ (revolute and prismatic)."""
        return self.kinds[0] if len(set(self.kinds)) == 1 else None

    @property
    def units(self) -> list[str]:
        """The SI unit of each value, pint-parsable ("N*m", "N"; "" for none)."""
        return [kind.si for kind in self.kinds]


@dataclass(frozen=True, eq=False)
class ColumnGroup:
    """A further per-joint table of a result (measured torques against the model).

    Attributes:
        key: its name ("comparison", "friction_fit").
        title: its heading.
        columns: its quantities, one value per joint each.
        nested: in JSON, a list (in joint order) of {column key: value} under `key`,
            instead of each column as a list of its own at the top level.
    """

    key: str
    title: str
    columns: list[Column]
    nested: bool = False


@dataclass(eq=False, repr=False, slots=True)
class Result:
    """The outcome of one calculation.

    Attributes:
        command: "inverse", "forward", "gravity", "wrench", "joints", "simulate".
        robot: the robot's name.
        joints: joint names, in the order of every column.
        columns: the quantities; the first is the answer (`tau` or `qdd`).
        info: facts about the answer (reference of a wrench, derived columns).
        inputs: what it was computed for: state, gravity, payload, rotors, friction,
            wrench, versions (JSON-ready, SI).
        notes: sentences shown under tables ("derivatives computed from q(t)").
        warnings: what the user must hear (limits exceeded), shown with "warning:".
        matrices: named square matrices (M, C) with their titles, when asked for.
        groups: further per-joint tables (measured τ against the model, friction fit).
        series: time series kept for plots (`dynamics.series.Series` of a trajectory),
            or None.
        run: the time series of a simulation (`dynamics.simulation.loop.Run`: t, q, q̇, q̈, τ,
            the desired positions, energies, limits), or None; renderers ignore it.
    """

    # Compared by identity (its arrays have no single truth value); the calculations
    # complete it after building it (a simulation's run, a trajectory's series).

    command: str
    robot: str
    joints: list[str]
    columns: list[Column]
    info: dict[str, Any] = field(default_factory=dict)
    inputs: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    matrices: dict[str, tuple[str, np.ndarray]] = field(default_factory=dict)
    groups: list[ColumnGroup] = field(default_factory=list)
    series: Any = None
    run: Any = None

    def __repr__(self) -> str:
        return (f"Result(command={self.command!r}, robot={self.robot!r}, "
                f"keys={self.keys()!r})")

    def all_columns(self) -> list[Column]:
        """The columns of the main table and of every group."""
        return self.columns + [col for group in self.groups for col in group.columns]

    def __getitem__(self, key: str) -> np.ndarray:
        """A column's values (SI) or a matrix, by key: result["tau"], result["mass_matrix"]."""
        for col in self.all_columns():
            if col.key == key:
                return col.values
        if key in self.matrices:
            return self.matrices[key][1]
        raise KeyError(f"{key!r}: the result has {', '.join(self.keys())}")

    def keys(self) -> list[str]:
        """The keys of its columns (groups' included) and matrices."""
        return [col.key for col in self.all_columns()] + list(self.matrices)

    def __contains__(self, key: object) -> bool:
        """Whether result[key] gives a column or a matrix (without it, `in` would fall
        back to result[0], result[1], … and raise a KeyError)."""
        return key in self.keys()

    def __iter__(self) -> Iterator[str]:
        """Its keys, as a mapping's."""
        return iter(self.keys())

    @property
    def units(self) -> dict[str, list[str]]:
        """Each column's SI unit per joint (groups' included)."""
        return {col.key: col.units for col in self.all_columns()}


def column(key: str, title: str, values: Sequence[float] | np.ndarray,
           kinds: Sequence[Kind], given: bool = False, integer: bool = False) -> Column:
    """A Column from any sequence of values (`given`: as the description gives them;
    `integer`: whole numbers, written as JSON integers)."""
    return Column(key, title, np.asarray(values, dtype=float), tuple(kinds), given=given,
                  integer=integer)


def text_column(key: str, title: str, words: Sequence[str]) -> Column:
    """A Column of words (joint types, frame names)."""
    from robodyn.values.units import NUMBER

    return Column(key, title, np.full(len(words), np.nan), (NUMBER,) * len(words),
                  tuple(words))


def format_number(value: float | None, scale: float = 0.0) -> str:
    """A number for people: six significant digits, "—" for none (NaN), "∞" for an
    infinite one (a ratio to a limit too small for a float), and 0 for rounding noise
    (below 1e-12 of `scale`, the largest magnitude beside it)."""
    if value is None or np.isnan(value):
        return "—"
    if np.isinf(value):
        return "∞" if value > 0 else "-∞"
    if abs(value) <= 1e-12 * scale:
        return "0"
    if 0 < abs(value) < sys.float_info.min:  # subnormal: fewer digits than .6g shows
        return repr(float(value))  # 1e-320, not 9.99989e-321
    text = f"{value:.6g}"
    return "0" if text == "-0" else text
