"""`DiffResult`: what `robodyn diff` computes, and what its renderers read."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from robodyn.changes.semantic import Change
from robodyn.findings import Finding, Severity

#: --fail-above quantities: the relative change each is judged by (docs/ci.md).
QUANTITIES = ("gravity", "peak-torque", "payload-capacity")


@dataclass
class WorstDelta:
    """The largest |Δg| of one joint over the workspace.

    Attributes:
        joint: the joint (new name).
        delta: g_new − g_old there [N·m] or [N] (signed; its magnitude is the largest).
        q: the pose where it happens (the new robot's joints, in its order) [rad] or [m].
        relative: |delta| / the joint's largest old |g| over the samples (None: 0 there).
    """

    joint: str
    delta: float
    q: list[float]
    relative: float | None


@dataclass
class DiffResult:
    """Two robots compared: what changed and what the change does.

    Attributes:
        old, new: the two robots as named (`REV:path`, a file, a bundled robot).
        paths: the files whose findings a baseline judges (new side first).
        changes: the semantic changes (`changes.semantic.Change`).
        links, joints: old name → new name of the paired elements.
        joint_names: the new robot's moving joints, in its order; `kinds` their kind
            ("revolute" or "prismatic": the unit of their torques).
        mass: total mass old, new [kg]; com: the centre of mass old, new [m] (world,
            at the --q pose).
        gravity: q (new joints) and old, new, delta per joint [N·m] or [N] (None where
            a joint is new), `worst` (WorstDelta per joint).
        capacity: payload capacity old, new [kg] (None where none is known), its frame.
        condition: the mass matrix's condition over the sampled poses: {"old", "new"}
            each {"min", "max", "median"}.
        trajectory: with a run, per joint peak and RMS τ and peak/limit, old and new.
        introduced, resolved: findings the change introduced and resolved.
        fail_on: the --fail-on threshold; exceeded: the --fail-above quantities over
            their limit, with the change found and the limit [%].
        notes: what a reader should be told (joints only one side has, search words).
    """

    old: str
    new: str
    paths: tuple[str, str]
    changes: list[Change]
    links: dict[str, str]
    joints: dict[str, str]
    joint_names: list[str]
    kinds: list[str]
    mass: tuple[float, float]
    com: tuple[list[float], list[float]]
    gravity: dict[str, Any]
    capacity: dict[str, Any]
    condition: dict[str, Any]
    trajectory: dict[str, Any] | None
    introduced: list[Finding]
    resolved: list[Finding]
    fail_on: str = "error"
    exceeded: list[tuple[str, float, float]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def renamed(self) -> dict[str, str]:
        """Old name → new name of the links and joints whose names changed."""
        return {o: n for o, n in {**self.links, **self.joints}.items() if o != n}

    def exit_code(self) -> int:
        """1 when a finding the change introduced is at or above --fail-on, or a
        --fail-above quantity changed more than its limit; else 0."""
        if self.exceeded:
            return 1
        if self.fail_on == "never":
            return 0
        threshold = Severity.parse(self.fail_on)
        return int(any(f.severity >= threshold for f in self.introduced))
