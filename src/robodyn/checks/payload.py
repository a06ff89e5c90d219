"""Payload: what a payload does to the holding torques, and how much the robot can hold.

Holding torque is affine in payload mass, τ(m) = g₀(q) + m g₁(q), so the largest mass
for which every |τ_j| stays within the URDF effort limit is closed form at each pose; its
worst case over the joint ranges is searched from the worst sampled poses
(`checks.capacity`), and the finding says how.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from robodyn.checks.capacity import (
    Capacity,
    effort_limits,
    pose_words,
    sampled_gravity,
    worst_case,
)
from robodyn.checks.context import Target
from robodyn.checks.holding import holding_envelope
from robodyn.checks.sampling import sample_positions
from robodyn.dynamics.terms import gravity_torques
from robodyn.errors import RobodynError
from robodyn.findings import Finding, Severity
from robodyn.model import Payload, build_model


def check_payload(target: Target) -> Iterator[Finding]:
    """P001–P003 for the payload of the options, if any.

    Evidence: "payload" (g₀ and g₁ per sampled pose, the capacity overall and per
    joint) and, when a report collects it, "holding" (`checks.holding`).
    """
    if target.robot is None:
        return
    payload = target.options.payload
    bare = target.robot
    unit = None
    if payload is not None:
        try:
            unit = build_model(target.description, gravity=target.options.gravity,
                               mimic=False, payload=Payload(1.0, payload.frame, payload.com,
                                                            payload.inertia))
        except RobodynError as exc:
            yield target.finding("P001", None, f"the payload cannot be placed: {exc.message}",
                                 exc.hint or "", severity=Severity.WARNING)
    poses = sample_positions(bare, target.options.samples, target.options.seed)
    if target.options.collect:
        target.evidence["holding"] = holding_envelope(
            bare, poses, unit, 0.0 if payload is None else payload.mass)
    if unit is None or payload is None:
        return
    g0, g1 = sampled_gravity(bare, unit, poses)
    loaded = g0 + payload.mass * g1
    frame = unit.payload_frame
    names = bare.names
    delta = np.abs(payload.mass * g1).max(axis=0)
    delta = np.where(delta > 1e-12 * delta.max(initial=0.0), delta, 0.0)  # rounding → 0
    suffix = ["N" if j.prismatic else "N·m" for j in bare.joints]
    target.evidence["payload"] = {
        "frame": frame, "mass": payload.mass, "poses": poses, "g0": g0, "g1": g1,
        "names": names, "added": delta, "peak_without": np.abs(g0).max(axis=0),
        "peak_with": np.abs(loaded).max(axis=0)}
    yield target.finding(
        "P001", None, f"a {payload.mass:g} kg payload at '{frame}' adds up to "
        + ", ".join(f"{n} {d:.4g} {u}" for n, d, u in zip(names, delta, suffix, strict=True))
        + f" of holding torque over {len(poses)} sampled poses")
    limits = effort_limits(bare)
    target.evidence["payload"]["limits"] = limits
    found = worst_case(bare, unit, limits, poses, g0, g1) if np.isfinite(limits).any() \
        else None
    candidates, held = poses, loaded
    if found is not None:  # the searched worst pose too: a sample may miss the excess
        at = gravity_torques(bare, found.pose)
        at_unit = gravity_torques(unit, found.pose) - at
        candidates = np.vstack([poses, found.pose])
        held = np.vstack([loaded, at + payload.mass * at_unit])
    for j, joint in enumerate(bare.joints):
        worst = int(np.argmax(np.abs(held[:, j])))
        if abs(held[worst, j]) > limits[j]:
            yield target.finding(
                "P002", joint.name, f"with {payload.mass:g} kg at '{frame}', joint "
                f"'{joint.name}' must hold {abs(held[worst, j]):.4g} {suffix[j]} at "
                f"q = ({', '.join(f'{v:.3g}' for v in candidates[worst])}), above its effort "
                f"limit {limits[j]:g} {suffix[j]}", "use a lighter payload, or a stronger "
                "actuator", target.description.joint(joint.name).line)
    if found is not None:
        yield _capacity(target, bare.names, found, frame)


def _capacity(target: Target, names: list[str], found: Capacity, frame: str | None
              ) -> Finding:
    """P003: the largest m with |g₀ + m g₁| ≤ limit for every joint over the joint ranges
    (the samples, then a descent from the worst of them: `checks.capacity`)."""
    evidence = target.evidence["payload"]
    evidence["capacity"] = (found.mass, names[found.joint])
    evidence["per_joint"] = found.per_joint
    evidence["capacity_pose"] = found.pose
    evidence["capacity_sampled"] = found.sampled
    evidence["capacity_method"] = found.method
    pose = pose_words(found.pose)
    lower = (f"lower than the {found.sampled:.4g} kg of the samples alone"
             if found.mass < found.sampled * (1 - 1e-9) else "no lower than the samples")
    return target.finding(
        "P003", None, f"the largest payload at '{frame}' whose holding torques stay within "
        f"the effort limits over the joint ranges is {found.mass:.4g} kg, limited by joint "
        f"'{names[found.joint]}' at q = ({pose}) (searched: {found.method}; {lower})")
