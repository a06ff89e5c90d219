"""The holding-torque and payload section: envelopes, payload torques, capacity."""

from __future__ import annotations

from typing import TYPE_CHECKING, TypedDict

import numpy as np

from robodyn.checks.capacity import pose_words
from robodyn.render.joint_plots import holding_plot
from robodyn.render.plots import capacity_plot
from robodyn.reports.blocks import Paragraph, Plot, Section, Table

if TYPE_CHECKING:
    from robodyn.reports.record import RobotReport

NO_PAYLOAD = ("No payload was assessed: --payload MASS (with --payload-frame on a robot with "
              "several end effectors, and --payload-com) adds the holding torques with the "
              "payload, the effort limits it exceeds and the payload capacity.")


class PayloadEvidence(TypedDict, total=False):
    """evidence["payload"] (`checks.payload`), as the section reads it: per joint (`names`)
    its effort limit (inf: none), peak |τ| without and with the payload and what the
    payload adds [N·m] or [N]; the capacity [kg] and the joint where it binds, each
    joint's own bound [kg], the pose [rad] or [m], the samples' capacity and the method."""

    frame: str | None
    mass: float
    names: list[str]
    limits: np.ndarray
    peak_without: np.ndarray
    peak_with: np.ndarray
    added: np.ndarray
    capacity: tuple[float, str]
    per_joint: np.ndarray
    capacity_pose: np.ndarray
    capacity_sampled: float
    capacity_method: str


def holding_section(report: RobotReport, plots: bool) -> Section:
    """Holding torque over each joint's range; with a payload, its torques and capacity."""
    evidence = report.result.evidence
    section = Section("holding", "Holding torques and payload")
    holding = evidence.get("holding")
    payload: PayloadEvidence | None = evidence.get("payload")
    if holding is None:
        section.blocks.append(Paragraph("Not computed: no model could be built.", "note"))
        return section
    if "names" in holding and not holding["names"]:  # one free body: nothing to hold
        section.blocks.append(Paragraph(
            "No joint holds anything: the robot is one free body, whose weight (D012) "
            "its floating base carries.", "note"))
        return section
    count = len(evidence.get("poses", [])) or report.options.samples
    section.blocks.append(Paragraph(
        f"The gravity torque each joint must hold over its range (the URDF limits, else "
        f"±180° or ±100 mm): at each position the band spans the torques over {count} "
        "sampled poses of the other joints. The dashed lines are the effort limits."))
    if plots:
        frame = None if payload is None else payload["frame"]
        section.blocks.append(Plot(
            "holding", "Holding torque of each joint over its range",
            holding_plot(holding, frame),
            ("Blue: without payload; orange: with the payload. " if payload else "")
            + "A band crossing a dashed line is a pose where the actuator cannot hold the "
              "arm."))
    if payload is None:
        placed = [f for f in report.result.findings if f.rule == "P001"]
        text = (placed[0].message + ".") if placed else NO_PAYLOAD
        section.blocks.append(Paragraph(text, "note"))
        return section
    section.blocks.append(_payload_table(report, payload))
    capacity = payload.get("capacity")
    if capacity is not None and plots:
        section.blocks.append(Plot(
            "capacity", "Payload capacity per joint",
            capacity_plot(payload["names"], payload["per_joint"], capacity[0], capacity[1],
                          payload["mass"]),
            "The largest payload at the frame for which each joint's holding torque stays "
            "within its effort limit at every pose seen (the samples, and where the "
            "search descended from them); the smallest is the robot's."))
    if capacity is not None:
        section.blocks.append(Paragraph(_capacity_text(payload)))
    elif capacity is None:
        section.blocks.append(Paragraph("No payload capacity: no joint the payload loads "
                                        "has an effort limit.", "note"))
    return section


def _capacity_text(payload: PayloadEvidence) -> str:
    """Where the capacity binds and how it was found."""
    mass, joint = payload["capacity"]
    pose = pose_words(payload["capacity_pose"])
    sampled = payload["capacity_sampled"]
    compared = (f"the samples alone gave {sampled:.4g} kg" if sampled > mass * (1 + 1e-9)
                else "no lower than the samples")
    return (f"Payload capacity {mass:.4g} kg, the worst case over the joint ranges: joint "
            f"'{joint}' binds at q = ({pose}). Searched: {payload['capacity_method']}; "
            f"{compared}.")


def _amount(values: np.ndarray, j: int, unit: str) -> str:
    """values[j] with its unit; rounding noise beside the column's largest value is 0."""
    value = float(values[j])
    if abs(value) <= 1e-12 * float(np.abs(values).max(initial=0.0)):
        value = 0.0
    return f"{value:.4g} {unit}"


def _payload_table(report: RobotReport, payload: PayloadEvidence) -> Table:
    exceeded = {f.subject for f in report.result.findings if f.rule == "P002"}
    rows, classes = [], []
    prismatic = _prismatic(report, payload["names"])
    for j, name in enumerate(payload["names"]):
        unit = "N" if prismatic[j] else "N·m"
        limit = payload["limits"][j]
        capacity = payload.get("per_joint")
        cap = "—" if capacity is None or not np.isfinite(capacity[j]) else (
            f"{capacity[j]:.4g} kg")
        rows.append([name, "—" if not np.isfinite(limit) else f"{limit:g} {unit}",
                     _amount(payload["peak_without"], j, unit),
                     _amount(payload["peak_with"], j, unit),
                     _amount(payload["added"], j, unit), cap,
                     "exceeds (P002)" if name in exceeded else "within"])
        classes.append("warning" if name in exceeded else "")
    return Table(["joint", "effort limit", "peak |τ| without", "peak |τ| with payload",
                  "added by the payload", "capacity", "effort"], rows, "lrrrrrl",
                 f"{payload['mass']:g} kg at '{payload['frame']}', over the sampled poses.",
                 classes)


def _prismatic(report: RobotReport, names: list[str]) -> list[bool]:
    description = report.result.description
    return [description.joint(name).type == "prismatic" for name in names]
