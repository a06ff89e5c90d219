"""D011: robots with mimic joints, judged with every joint independent and coupled."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin

from robodyn.checks.context import Target
from robodyn.checks.measures import HINTS, Worst, definiteness, joint_line
from robodyn.errors import RobodynError
from robodyn.findings import Finding
from robodyn.model import RobotModel, build_model, symmetric


def check_coupled(target: Target, poses: np.ndarray) -> Iterator[Finding]:
    """D011 (and D002/D003 of the coupled model Gᵀ M G) for robots with mimic joints.

    The coupled model's numbers go to `evidence["coupled"]` (and where they occur to
    `evidence["coupled_where"]`).
    """
    description = target.description
    if target.robot is None or not any(j.mimic and j.type != "fixed"
                                       for j in description.joints):
        return
    try:
        coupled = build_model(description, gravity=target.options.gravity,
                              base=target.options.base)
    except RobodynError as exc:
        yield target.finding("D011", None, f"the mimic joints cannot be coupled ({exc.message}"
                             "); every joint was judged independent", HINTS["D011"])
        return
    if not coupled.mimics:
        return
    worst = Worst()
    independent = target.robot
    for positions in poses:
        full = _full_positions(coupled, independent, positions)
        q = independent.configuration(full)
        M = coupled.reduce_matrix(symmetric(pin.crba(independent.model, independent.data, q)))
        definiteness(target, M, positions, worst, coupled.names, " of the coupled model")
    for rule, (_, message, subject) in worst.entries.items():
        yield target.finding(rule, subject, message, HINTS[rule], joint_line(target, subject))
    target.evidence["coupled"] = worst.measured
    target.evidence["coupled_where"] = worst.where
    followers = ", ".join(f"{m.name} = {m.multiplier:g}·{coupled.joints[m.driver or 0].name}"
                          f"{f' + {m.offset:g}' if m.offset else ''}" for m in coupled.mimics)
    condition = worst.measured.get("coupled_condition")
    measured = ("" if condition is None else
                f"; its mass matrix Gᵀ M G has condition number up to {condition:.3g}")
    yield target.finding(
        "D011", None, f"{len(coupled.mimics)} mimic joint{'s' * (len(coupled.mimics) > 1)} "
        f"({followers}): D001–D010 judged the model with every joint independent; the "
        f"coupled model was judged over the same {len(poses)} poses{measured}",
        HINTS["D011"])


def _full_positions(coupled: RobotModel, independent: RobotModel, positions: np.ndarray
                    ) -> np.ndarray:
    """Positions of every joint (the independent model's order) for a sampled pose of
    the independent model, with each mimic joint moved to follow its driver."""
    values = dict(zip(independent.names, positions, strict=True))
    for mimic in coupled.mimics:
        assert mimic.driver is not None  # every mimic joint follows a driver
        driver = coupled.joints[mimic.driver].name
        values[mimic.name] = mimic.multiplier * values[driver] + mimic.offset
    return np.array([values[name] for name in independent.names])
