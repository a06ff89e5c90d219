"""The model section: totals, a table of links and a table of joints."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, TypedDict

from robodyn.reports.blocks import Facts, Paragraph, Section, Table
from robodyn.reports.verdict import pose

if TYPE_CHECKING:
    from robodyn.reports.record import RobotReport


class LinkRow(TypedDict):
    """One of evidence["links"] (`checks.inventory`): mass [kg], CoM [m] in the link
    frame, principal moments [kg·m²], box density [kg/m³]; None where there is none."""

    name: str
    moving: bool
    mass: float | None
    com: Sequence[float] | None
    moments: Sequence[float] | None
    density: float | None
    line: int | None


class JointRow(TypedDict):
    """One of evidence["joints"] (`checks.inventory`), SI: limits [rad] or [m], effort
    [N·m] or [N], velocity [rad/s] or [m/s]; mimic: (driver, multiplier, offset)."""

    name: str
    type: str
    parent: str
    child: str
    axis: Sequence[float]
    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None
    damping: float
    friction: float
    mimic: tuple[str, float, float] | None
    line: int | None


def _number(value: float | None, digits: int = 4) -> str:
    return "—" if value is None else f"{value:.{digits}g}"


def _triple(values: Sequence[float] | None) -> str:
    return "—" if values is None else " ".join(f"{v:.4g}" for v in values)


def _flags(report: RobotReport) -> dict[str, list[str]]:
    """Element name → the rule codes of its findings."""
    flags: dict[str, list[str]] = {}
    for finding in report.result.findings:
        if finding.subject is not None and finding.rule not in flags.get(finding.subject, []):
            flags.setdefault(finding.subject, []).append(finding.rule)
    return flags


def model_section(report: RobotReport) -> Section:
    """Totals at the reference pose, links and joints as the URDF gives them."""
    evidence = report.result.evidence
    section = Section("model", "The model")
    if "links" not in evidence:
        section.blocks.append(Paragraph("The file could not be read as a robot: see the "
                                        "findings.", "note"))
        return section
    section.blocks.append(_totals(evidence))
    flags = _flags(report)
    section.blocks.append(_links(evidence["links"], flags))
    section.blocks.append(_joints(evidence["joints"], flags, report.armature))
    if report.armature:
        section.blocks.append(Paragraph(
            "Armature is the rotor inertia reflected through the gear (--rotors); the "
            "diagnostics judge the URDF's rigid bodies without it, τ(t) includes it.", "note"))
    return section


def _totals(evidence: dict[str, Any]) -> Facts:
    links = evidence["links"]
    moving = sum(1 for link in links if link["moving"])
    joints = evidence["joints"]
    items = [("links", f"{len(links)} ({moving} moving, {len(links) - moving} welded to the "
                       "world)"),
             ("joints", f"{len(joints)} ({sum(j['type'] != 'fixed' for j in joints)} moving)")]
    totals = evidence.get("totals")
    if totals is not None:
        items += [
            ("mass", f"{totals['mass']:.4g} kg, of which {totals['moving_mass']:.4g} kg moves"),
            ("centre of mass", f"({_triple(totals['com'])}) m in the world frame at the "
                               "reference pose"),
            ("centre of the moving mass", f"({_triple(totals['moving_com'])}) m"),
            ("reference pose", "every joint at 0, clipped into its limits: "
                               + pose(totals["pose"])),
        ]
    return Facts(items)


def _links(links: list[LinkRow], flags: dict[str, list[str]]) -> Table:
    rows, classes = [], []
    for link in links:
        codes = flags.get(link["name"], [])
        rows.append([link["name"], _number(link["mass"]),
                     _triple(link["com"]), _triple(link["moments"]),
                     _number(link["density"], 3),
                     "moving" if link["moving"] else "welded",
                     " ".join(codes) if codes else ("no <inertial>" if link["mass"] is None
                                                    else "")])
        classes.append("flagged" if codes else "")
    return Table(["link", "mass [kg]", "CoM x y z [m]", "principal moments [kg·m²]",
                  "box density [kg/m³]", "", "findings"], rows, "lrrrrll",
                 "Links: centre of mass in the link frame; principal moments about it; the "
                 "density of the uniform box with that mass and those moments.", classes)


def _limit(value: float | None, unit: str) -> str:
    return "—" if value is None else f"{value:.4g} {unit}"


def _joints(joints: list[JointRow], flags: dict[str, list[str]],
            armature: dict[str, float]) -> Table:
    rows, classes = [], []
    for joint in joints:
        prismatic = joint["type"] == "prismatic"
        fixed = joint["type"] == "fixed"
        position, force, speed = ("m", "N", "m/s") if prismatic else ("rad", "N·m", "rad/s")
        codes = flags.get(joint["name"], [])
        mimic = joint["mimic"]
        kind = joint["type"] + (f" (mimics {mimic[0]}: ×{mimic[1]:g} {mimic[2]:+g})"
                                if mimic else "")
        rows.append([
            joint["name"], kind, "—" if fixed else _triple(joint["axis"]),
            "—" if fixed else _limit(joint["lower"], position),
            "—" if fixed else _limit(joint["upper"], position),
            "—" if fixed else _limit(joint["effort"], force),
            "—" if fixed else _limit(joint["velocity"], speed),
            "—" if fixed else f"{joint['damping']:.4g}",
            "—" if fixed else f"{joint['friction']:.4g}",
            "—" if fixed else f"{armature.get(joint['name'], 0.0):.4g}",
            f"{joint['parent']} → {joint['child']}", " ".join(codes)])
        classes.append("flagged" if codes else "")
    return Table(["joint", "type", "axis", "lower", "upper", "effort", "velocity",
                  "damping", "friction", "armature", "parent → child", "findings"], rows,
                 "llrrrrrrrrll", "Joints in file order: damping [N·m·s/rad or N·s/m], "
                 "Coulomb friction [N·m or N], armature [kg·m² or kg].", classes)
