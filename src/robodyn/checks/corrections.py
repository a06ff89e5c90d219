"""The sure correction of a finding, or why there is none.

`robodyn fix` answers five rules, and only where the numbers leave no doubt:

- U002, the mass reads as grams: the mass (and the inertia, when the finding says the
  inertia is in g·m² too) divided by 1000, exactly in decimal. check reports U002 only
  when nothing argues against grams (`plausibility.grams_objection`: a flat tensor, a
  sub-gram result, a power-of-ten mass are U001 instead); fix refuses on the same
  grounds should a U002 reach it otherwise.
- U003, the inertia reads as kg·mm²: the six values divided by 10⁶.
- G002, the inertia is far from its shapes': the tensor of the shapes filled uniformly
  with the link's mass, about its centre of mass, in its `<inertial>` axes; not when the
  shapes overlap or that filling is not a plausible density (the shapes are then not the
  body's extent).
- I002 and I003, a negative moment or a broken triangle inequality: the nearest valid
  tensor with the same principal axes, only if no principal moment moves by more than
  1 % of the largest (rounding or an export slip; beyond that the tensor is wrong).

Every other case is a `Refusal` that says why.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from robodyn.checks.context import Target
from robodyn.checks.geometry import Filled, filled_inertia
from robodyn.checks.plausibility import box_equivalent, grams_objection, unit_reading
from robodyn.checks.tensors import nearest_valid
from robodyn.description.records import Link
from robodyn.findings import Finding

FIXABLE = ("U002", "U003", "G002", "I002", "I003")
INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
SLIGHT = 0.01  # I002/I003: the largest move of a principal moment, of the largest moment
MARGIN = 1e-3  # the corrected tensor keeps J_i + J_j − J_k ≥ this × trace: never a lamina
#: Where G002's correction finds a link's shapes filled with its mass, about its centre of
#: mass: the first source that answers (not None) is used. Primitive shapes here; a source
#: of the same form for mesh shapes plugs in beside it.
GEOMETRY_SOURCES: tuple[Callable[[Target, Link], Filled | None], ...] = (filled_inertia,)


@dataclass(frozen=True)
class Scaled:
    """The written value times 10**exponent, in exact decimal arithmetic."""

    exponent: int


@dataclass(frozen=True)
class Computed:
    """A computed value in SI units ([kg] or [kg·m²])."""

    value: float


@dataclass(frozen=True)
class Correction:
    """New values for one link's `<mass>` and `<inertia>`, answering one finding.

    Attributes:
        finding: what it answers.
        summary: what was done, for the user ("the mass reads as grams: divided by 1000").
        values: (element, attribute) → the new value, e.g. ("mass", "value").
    """

    finding: Finding
    summary: str
    values: dict[tuple[str, str], Scaled | Computed]


@dataclass(frozen=True)
class Refusal:
    """A finding fix leaves alone, and why."""

    finding: Finding
    reason: str


def correct(target: Target, finding: Finding) -> Correction | Refusal:
    """The sure correction of one finding of a FIXABLE rule, or a refusal saying why not."""
    link = target.description.link(finding.subject) if finding.subject else None
    if link is None or link.inertial is None:
        return Refusal(finding, "the finding names no link with an <inertial>")
    if finding.rule == "U002":
        return _grams(finding, link)
    if finding.rule == "U003":
        return Correction(finding, "the inertia reads as kg·mm²: divided by 10⁶",
                          {("inertia", name): Scaled(-6) for name in INERTIA})
    if finding.rule == "G002":
        return _from_shapes(target, finding, link)
    return _nearest(finding, link)


def _grams(finding: Finding, link: Link) -> Correction | Refusal:
    """U002: divide by 1000 what reads as grams (and g·m²), when nothing argues against."""
    assert link.inertial is not None
    equivalent = box_equivalent(link)
    reading = None if equivalent is None else unit_reading(equivalent[1])
    if equivalent is None or reading not in ("g", "g and g·m²"):
        return Refusal(finding, "its numbers do not read as grams with these settings")
    objection = grams_objection(link, equivalent[0])
    if objection is not None:  # check reports U001 then; a U002 from elsewhere is refused
        return Refusal(finding, objection + "; check the mass and the inertia")
    values: dict[tuple[str, str], Scaled | Computed] = {("mass", "value"): Scaled(-3)}
    if reading == "g and g·m²":
        values.update({("inertia", name): Scaled(-3) for name in INERTIA})
        return Correction(finding, "the mass reads as grams and the inertia as g·m²: both "
                          "divided by 1000", values)
    return Correction(finding, "the mass reads as grams: divided by 1000", values)


def _from_shapes(target: Target, finding: Finding, link: Link) -> Correction | Refusal:
    """G002: the tensor of the shapes filled uniformly with the link's mass."""
    assert link.inertial is not None
    filled = next((found for source in GEOMETRY_SOURCES
                   if (found := source(target, link)) is not None), None)
    if filled is None:
        return Refusal(finding, "its shapes give no inertia to compare with")
    if filled.overlapping:
        return Refusal(finding, f"its {filled.role} shapes overlap, so their inertias do "
                       "not add up to the body's; recompute the inertia from CAD")
    low, high = target.options.density_range
    if not low <= filled.density <= high:
        return Refusal(finding, f"its {filled.role} shapes filled with its "
                       f"{link.inertial.mass:g} kg would be {filled.density:.3g} kg/m³, "
                       f"outside {low:g}–{high:g} kg/m³: they are not the body's extent; "
                       "recompute the inertia from CAD")
    rotation = link.inertial.origin.rotation()
    tensor = rotation.T @ filled.tensor @ rotation  # into the <inertial> axes
    return Correction(
        finding, f"recomputed from its {filled.role} {filled.kind} filled uniformly with "
        f"its {link.inertial.mass:g} kg ({filled.density:.3g} kg/m³)", tensor_values(tensor))


def _nearest(finding: Finding, link: Link) -> Correction | Refusal:
    """I002/I003: the nearest valid tensor, if it is near."""
    assert link.inertial is not None
    projection = nearest_valid(link.inertial.tensor(), MARGIN)
    before = ", ".join(f"{v:.4g}" for v in projection.before)
    after = ", ".join(f"{v:.4g}" for v in projection.after)
    if projection.change > SLIGHT:
        return Refusal(finding, f"the nearest valid tensor moves a principal moment by "
                       f"{projection.change:.1%} of the largest, more than the {SLIGHT:.0%} "
                       "rounding or an export slip explains; recompute the tensor")
    return Correction(
        finding, f"the nearest valid tensor, same principal axes: moments {before} → "
        f"{after} kg·m² (moved {projection.change:.2%} of the largest)",
        tensor_values(projection.tensor))


def tensor_values(tensor: np.ndarray) -> dict[tuple[str, str], Scaled | Computed]:
    """The six URDF entries of a tensor; rounding noise (below 1e-12 of the largest
    moment, from rotations by ±π/2) is written as the exact zero it stands for."""
    tensor = np.where(np.abs(tensor) < 1e-12 * np.abs(np.diag(tensor)).max(), 0.0, tensor)
    entries = (tensor[0, 0], tensor[0, 1], tensor[0, 2], tensor[1, 1], tensor[1, 2],
               tensor[2, 2])
    return {("inertia", name): Computed(float(value)) for name, value in zip(INERTIA, entries,
                                                                             strict=True)}
