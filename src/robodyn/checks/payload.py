"""Payload: what a payload does to the holding torques, and how much the robot can hold.

Holding torque is affine in payload mass, τ(m) = g₀(q) + m g₁(q), so the largest mass
for which every |τ_j| stays within the URDF effort limit at every sampled pose is
computed exactly, not by search.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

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
    g0 = np.array([gravity_torques(bare, q) for q in poses])
    g1 = np.array([gravity_torques(unit, q) for q in poses]) - g0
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
    limits = np.array([np.inf if j.effort is None or j.effort <= 0 else j.effort
                       for j in bare.joints])
    target.evidence["payload"]["limits"] = limits
    for j, joint in enumerate(bare.joints):
        worst = int(np.argmax(np.abs(loaded[:, j])))
        if abs(loaded[worst, j]) > limits[j]:
            yield target.finding(
                "P002", joint.name, f"with {payload.mass:g} kg at '{frame}', joint "
                f"'{joint.name}' must hold {abs(loaded[worst, j]):.4g} {suffix[j]} at "
                f"q = ({', '.join(f'{v:.3g}' for v in poses[worst])}), above its effort limit "
                f"{limits[j]:g} {suffix[j]}", "use a lighter payload, or a stronger actuator",
                target.description.joint(joint.name).line)
    yield from _capacity(target, names, limits, g0, g1, frame)


def _capacity(target: Target, names: list[str], limits: np.ndarray, g0: np.ndarray,
              g1: np.ndarray, frame: str | None) -> Iterator[Finding]:
    """P003: max m with |g₀ + m g₁| ≤ limit for every joint and pose."""
    if not np.isfinite(limits).any():
        return
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = np.where(np.abs(g1) > 1e-12,
                         (limits - g0 * np.sign(g1)) / np.abs(g1), np.inf)
    bound = np.where(np.abs(g0) > limits, 0.0, bound)
    pose, joint = np.unravel_index(int(np.argmin(bound)), bound.shape)
    capacity = float(bound[pose, joint])
    if not np.isfinite(capacity):
        return
    target.evidence["payload"]["capacity"] = (max(capacity, 0.0), names[joint])
    target.evidence["payload"]["per_joint"] = np.maximum(bound.min(axis=0), 0.0)
    yield target.finding(
        "P003", None, f"the largest payload at '{frame}' whose holding torques stay within "
        f"the effort limits over {len(g0)} sampled poses is {max(capacity, 0.0):.4g} kg, "
        f"limited by joint '{names[joint]}'")
