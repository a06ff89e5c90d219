"""What a calculation returns to the renderers: per-joint columns with units, and notes."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robodyn.units import Kind


@dataclass(frozen=True)
class Column:
    """One per-joint quantity.

    Attributes:
        key: its name in JSON and CSV ("tau", "gravity").
        title: its heading in tables ("τ", "g(q)").
        values: one value per joint, SI (NaN where there is none).
        kinds: the kind (and so the unit) of each joint's value.
    """

    key: str
    title: str
    values: np.ndarray
    kinds: tuple[Kind, ...]

    @property
    def uniform_kind(self) -> Kind | None:
        """The one kind of every value, or None when joints differ (revolute and prismatic)."""
        return self.kinds[0] if len(set(self.kinds)) == 1 else None


@dataclass
class Result:
    """The outcome of one command, ready to render.

    Attributes:
        command: "inverse", "forward", "gravity" or "wrench".
        robot: the robot's name.
        joints: joint names, in the order of every column.
        columns: the quantities; the first is the answer (`tau` or `qdd`).
        info: facts about the calculation, as JSON-ready values (frame, reference, gravity).
        notes: sentences shown under tables ("derivatives computed from q(t)").
        matrices: named square matrices (M, C) with their titles, when asked for.
    """

    command: str
    robot: str
    joints: list[str]
    columns: list[Column]
    info: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    matrices: dict[str, tuple[str, np.ndarray]] = field(default_factory=dict)


def column(key: str, title: str, values: Sequence[float] | np.ndarray,
           kinds: Sequence[Kind]) -> Column:
    """A Column from any sequence of values."""
    return Column(key, title, np.asarray(values, dtype=float), tuple(kinds))


def format_number(value: float) -> str:
    """A number for people: six significant digits, "—" for none."""
    if value is None or not np.isfinite(value):
        return "—"
    text = f"{value:.6g}"
    return "0" if text == "-0" else text
