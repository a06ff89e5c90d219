"""`robodyn diff`: two robots (files, bundled robots or `REV:path`s) and what the change does.

The semantic changes come from `changes.semantic`; the consequences are computed here,
old → new: total mass and centre of mass, g(q) at --q, the largest |Δg| per joint over
the new robot's joint ranges (seeded samples, then scipy's L-BFGS-B from each joint's
worst samples on Pinocchio's analytic ∂g/∂q: `checks.capacity.descend`), the payload
capacity (`checks.capacity.worst_case`), the mass matrix's condition over the samples,
and with a run the change in peak and RMS τ and peak/limit. `check` runs on both sides;
the findings only the new side has are the ones the change introduced (a baseline).
Joints are matched by name, renames mapped; a joint only the new robot has gets no Δ,
and an old joint the new robot lacks is held at 0 (within its range) in the old robot.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from robodyn.changes.record import QUANTITIES, DiffResult, WorstDelta
from robodyn.changes.semantic import compare
from robodyn.description.records import Description
from robodyn.errors import InputError, RobodynError
from robodyn.findings import Finding, Severity
from robodyn.model import STANDARD_GRAVITY, Payload, RobotModel, build_model
from robodyn.values.coerce import Value

SAMPLES = 2048  # poses sampled for the worst |Δg| (then descended)
STARTS = 1  # descents per joint, from its worst samples
CAPACITY_JOINTS = 3  # joints whose capacity bound is descended: the lowest sampled
CONDITION_SAMPLES = 64  # poses of the mass matrix's condition
CAPACITY_SAMPLES = 256  # poses of the payload capacity (then descended)
#: A joint's |Δg| is relative to its largest old |g|, at least this share of the robot's
#: largest old |g| (a joint gravity does not load: rounding is no 100 % change).
RELATIVE_FLOOR = 1e-6
MOST_PERCENT = 1e6  # a --fail-above beyond this is no limit but a typo (1e400 is inf)
ROUNDING = 1e-12  # |Δg| below this share of the largest old |g|: the same torque


class Side(NamedTuple):
    """One of the two robots: as named, where its file is here, and what it says."""

    shown: str
    local: str
    description: Description
    model: RobotModel
    tree: tuple[str, str] | None  # (private folder, the repository's top) of a REV:path


def diff(old: str, new: str, *, q: Value | None = None, trajectory: str | None = None,
         payload: str | float | None = None, payload_frame: str | None = None,
         fail_on: str = "error", fail_above: Iterable[str | tuple[str, float]] = (),
         xacro_args: Mapping[str, str] | None = None,
         package_paths: Mapping[str, str] | None = None, samples: int = SAMPLES,
         seed: int = 0, check: bool = True) -> DiffResult:
    """Compare two robots: semantic changes, dynamic consequences, findings introduced.

    Args:
        old, new: a .urdf or .xacro file, a bundled robot, or `REV:path` (the file as
            it was at a git revision of the repository holding `path`).
        q: the pose of the gravity torques (the new robot's joints; default 0).
        trajectory: a run (as `inverse --trajectory` reads) both robots follow.
        payload: a payload mass at `payload_frame` (default the end effector) that the
            gravity torques and check include; the capacity is found at that frame.
        fail_on: "error", "warning" or "never": introduced findings at or above it fail.
        fail_above: ("gravity", 10.0) or "gravity 10%" (also "peak-torque",
            "payload-capacity"): fail when that quantity changes by more [%].
        xacro_args, package_paths: as for `load`, for both sides.
        samples, seed: the poses sampled for the worst |Δg|.
        check: run `check` on both sides (False: no findings).

    Raises:
        InputError: a revision or file that does not exist, a file that is not a robot,
            two robots with nothing in common, a bad value.
    """
    from robodyn.description.packages import Sources

    limits = [parse_fail_above(item) for item in fail_above]
    sources = Sources.of(xacro_args, package_paths)
    frame_payload = _payload(payload, payload_frame)
    with tempfile.TemporaryDirectory(prefix="robodyn-diff-") as scratch:
        before = _side(old, Path(scratch) / "old", sources, frame_payload)
        after = _side(new, Path(scratch) / "new", sources, frame_payload)
        found = compare(before.description, after.description)
        _require_common(before, after, found.links, found.joints)
        result = _consequences(before, after, found, q, frame_payload, samples, seed)
        if trajectory is not None:
            result.trajectory = _trajectory(before, after, found.joints, trajectory)
        if check:
            result.introduced, result.resolved = _findings(
                before, after, found.links, found.joints, sources, frame_payload)
    result.fail_on = fail_on
    result.exceeded = [hit for hit in (_exceeds(result, quantity, percent)
                                       for quantity, percent in limits) if hit]
    return result


_LIMIT = re.compile(r"^\s*([a-z-]+)\s+([0-9.eE+-]+)\s*%?\s*$")


def parse_fail_above(item: str | tuple[str, float]) -> tuple[str, float]:
    """("gravity", 10.0) from "gravity 10%" (or a pair as it is).

    Raises:
        InputError: an unknown quantity or a percentage that is not a number from 0 to
            MOST_PERCENT (1e400 is inf: no limit).
    """
    if isinstance(item, str):
        match = _LIMIT.match(item.lower())
        if match is None:
            raise InputError(f"--fail-above '{item}': expected \"QUANTITY PERCENT\", e.g. "
                             "\"gravity 10%\"", f"QUANTITY is one of {', '.join(QUANTITIES)}")
        name, text = match.groups()
        try:
            percent = float(text)
        except ValueError:
            raise InputError(f"--fail-above '{item}': '{text}' is not a number") from None
    else:
        name, percent = item[0], float(item[1])
    if name not in QUANTITIES:
        raise InputError(f"--fail-above: unknown quantity '{name}'",
                         f"use one of {', '.join(QUANTITIES)}")
    if not (np.isfinite(percent) and 0 <= percent <= MOST_PERCENT):
        given = item[1] if not isinstance(item, str) else text
        raise InputError(f"--fail-above {name}: '{given}' % must be a number from 0 to "
                         f"{MOST_PERCENT:g} %")
    return name, percent


def _payload(mass: str | float | None, frame: str | None) -> Payload | None:
    from robodyn.calc.loading import make_payload

    return make_payload(mass, frame)


def _side(spec: str, folder: Path, sources: Any, payload: Payload | None) -> Side:
    """Load one side: a `REV:path` materialised first, errors naming it as typed."""
    from robodyn.changes.revision import materialise, split_spec
    from robodyn.description.load import load_description

    tree = None
    local = spec
    if split_spec(spec) is not None:
        path, top = materialise(spec, folder)
        local, tree = str(path), (str(folder / "tree"), str(top))
    try:
        description = load_description(local, sources=sources)
        model = build_model(description, mimic=True)
    except RobodynError as exc:
        if tree is None:
            raise
        raise InputError(_shown_text(exc.message, tree, spec), exc.hint) from None
    return Side(spec, local, description, model, tree)


def _shown_text(text: str, tree: tuple[str, str], spec: str) -> str:
    """A message with the private folder's paths put back as the user named them."""
    revision = spec.partition(":")[0]
    return text.replace(tree[0] + os.sep, f"{revision}:{tree[1]}{os.sep}")


def _require_common(old: Side, new: Side, links: dict[str, str],
                    joints: dict[str, str]) -> None:
    """Refuse two robots that share no link or joint (beyond their roots)."""
    named = {link.name for link in old.description.links} & {
        link.name for link in new.description.links}
    if not named and not joints:
        raise InputError(f"{old.shown} and {new.shown} have no link or joint in common: "
                         "they are different robots", "compare two versions of one robot")


def _consequences(old: Side, new: Side, found: Any, q: Value | None,
                  payload: Payload | None, samples: int, seed: int) -> DiffResult:
    """Mass, COM, g at q, the worst Δg, capacity and condition, old → new."""
    from robodyn.calc.robot import Loads, Robot

    robot = Robot(new.model, Loads(payload=payload))
    q_new = robot.values(q if q is not None else np.zeros(len(new.model.joints)), "q", "--q")
    mapping = _mapping(old.model, new.model, found.joints)
    q_old = _old_pose(old.model, mapping, q_new)
    loaded_old, loaded_new = (_loaded(side, payload) for side in (old, new))
    g_old = _gravity(loaded_old, q_old)
    g_new = _gravity(loaded_new, q_new)
    delta: list[float | None] = [None if mapping[j] < 0 else float(g_new[j] - g_old[mapping[j]])
                                 for j in range(len(q_new))]
    worst, notes = _worst(loaded_old, loaded_new, mapping, samples, seed)
    shown = {old.model.names[i]: i for i in range(len(old.model.names))}
    gravity = {"q": q_new.tolist(),
               "old": [None if mapping[j] < 0 else float(g_old[mapping[j]])
                       for j in range(len(q_new))],
               "new": g_new.tolist(), "delta": delta, "worst": worst,
               "old_joints": list(shown)}
    return DiffResult(
        old.shown, new.shown, (_annotated(new), _annotated(old)), found.changes, found.links,
        found.joints, list(new.model.names),
        ["prismatic" if j.prismatic else "revolute" for j in new.model.joints],
        (_mass(old.model), _mass(new.model)), (_com(old.model, q_old), _com(new.model, q_new)),
        gravity, _capacities(old, new, payload), _conditions(old.model, new.model, seed),
        None, [], [], notes=notes)


def _annotated(side: Side) -> str:
    """The side's file as annotations name it (a revision's: where it is in the
    repository, relative to the working folder when inside it)."""
    if side.tree is None:
        return side.description.path
    shown = _as_shown(Finding(side.local, "", Severity.INFO, None, ""), side).path
    return shown


def _loaded(side: Side, payload: Payload | None) -> RobotModel:
    """The side's model with the payload attached (its own model without one)."""
    if payload is None:
        return side.model
    return build_model(side.description, payload=payload, mimic=True)


def _mapping(old: RobotModel, new: RobotModel, joints: dict[str, str]) -> np.ndarray:
    """For each new joint, the index of its old counterpart (−1: a new joint)."""
    back = {n: o for o, n in joints.items()}
    index = {name: i for i, name in enumerate(old.names)}
    return np.array([index.get(back.get(name, ""), -1) for name in new.names], dtype=int)


def _old_pose(old: RobotModel, mapping: np.ndarray, q_new: np.ndarray) -> np.ndarray:
    """The old robot's pose for a new one: matched joints alike, the rest at 0 (within
    their ranges)."""
    from robodyn.checks.sampling import joint_ranges

    lower, upper = joint_ranges(old)
    pose = np.clip(np.zeros(len(old.names)), lower, upper)
    for j, i in enumerate(mapping):
        if i >= 0:
            pose[i] = q_new[j]
    return pose


def _selection(old: RobotModel, mapping: np.ndarray) -> np.ndarray:
    """∂q_old/∂q_new (n_old, n_new): 1 where a new joint drives an old one."""
    matrix = np.zeros((len(old.names), len(mapping)))
    for j, i in enumerate(mapping):
        if i >= 0:
            matrix[i, j] = 1.0
    return matrix


def _gravity(model: RobotModel, q: np.ndarray) -> np.ndarray:
    from robodyn.dynamics.terms import gravity_torques

    return gravity_torques(model, q)


def _mass(model: RobotModel) -> float:
    import pinocchio as pin

    return float(pin.computeTotalMass(model.model))


def _com(model: RobotModel, q: np.ndarray) -> list[float]:
    """The centre of mass at q, world frame [m]."""
    import pinocchio as pin

    return np.asarray(pin.centerOfMass(model.model, model.data,
                                       model.configuration(q))).tolist()


def _worst(old: RobotModel, new: RobotModel, mapping: np.ndarray, samples: int, seed: int
           ) -> tuple[list[WorstDelta], list[str]]:
    """Each new joint's largest |g_new − g_old| over the new joint ranges: the samples,
    then L-BFGS-B descents of −½Δ² from its STARTS worst samples."""
    from robodyn.checks.capacity import descend, gravity_and_derivative
    from robodyn.checks.sampling import joint_ranges, sample_positions

    lower, upper = joint_ranges(new)
    poses = sample_positions(new, samples, seed)
    held = _old_pose(old, mapping, np.zeros(len(mapping)))
    selection = _selection(old, mapping)
    g_new = np.array([_gravity(new, p) for p in poses])
    g_old = np.array([_gravity(old, _placed(held, selection, p)) for p in poses])
    matched = np.flatnonzero(mapping >= 0)
    floor = RELATIVE_FLOOR * float(np.abs(g_old).max(initial=0.0))
    worst: list[WorstDelta] = []
    descents = 0
    for j, name in enumerate(new.names):
        if mapping[j] < 0:
            continue
        i = int(mapping[j])
        deltas = g_new[:, j] - g_old[:, i]
        scale = max(float(np.abs(g_old[:, i]).max()), floor)

        def objective(x: np.ndarray, j: int = j, i: int = i) -> tuple[float, np.ndarray]:
            gn, dn = gravity_and_derivative(new, x)
            go, do = gravity_and_derivative(old, _placed(held, selection, x))
            value = gn[j] - go[i]
            return -0.5 * value * value, -value * (dn[j] - do[i] @ selection)

        best = int(np.argmax(np.abs(deltas)))
        pose, value = poses[best], float(deltas[best])
        unchanged = abs(value) <= ROUNDING * float(np.abs(g_old).max(initial=0.0))
        for start in [] if unchanged else np.argsort(-np.abs(deltas), kind="stable")[:STARTS]:
            found = descend(objective, poses[start], lower, upper)
            descents += 1
            at = float(_gravity(new, found)[j] - _gravity(old, _placed(held, selection, found))[i])
            if abs(at) > abs(value):
                pose, value = found, at
        if abs(value) <= ROUNDING * float(np.abs(g_old).max(initial=0.0)):
            value = 0.0  # rounding of the same torque
        worst.append(WorstDelta(name, value, pose.tolist(),
                                abs(value) / scale if scale > 0 else None))
    notes = [f"worst |Δg|: {samples} sampled poses of the new joint ranges + L-BFGS-B from "
             f"the {STARTS} worst of each joint g changed for ({descents} descents)"]
    if len(matched) < len(mapping):
        notes.append("joints only the new robot has: " + ", ".join(
            new.names[j] for j in np.flatnonzero(mapping < 0)))
    return worst, notes


def _placed(held: np.ndarray, selection: np.ndarray, q_new: np.ndarray) -> np.ndarray:
    """The old robot's pose for a new pose: the held pose with matched joints set."""
    moved = selection.sum(axis=1) > 0
    return np.where(moved, selection @ q_new, held)


def _capacities(old: Side, new: Side, payload: Payload | None) -> dict[str, Any]:
    """The payload capacity of both sides at the payload's frame (default: the end
    effector), {"old", "new", "frame", "old_joint", "new_joint"}; None where a side has
    no single end effector or no effort limit the payload loads."""
    out: dict[str, Any] = {"old": None, "new": None, "frame": None}
    for key, side in (("old", old), ("new", new)):
        try:
            found, frame = _capacity(side, payload)
        except RobodynError:
            continue
        out["frame"] = out["frame"] or frame
        if found is not None:
            out[key] = found.mass
            out[f"{key}_joint"] = side.model.names[found.joint]
            out[f"{key}_q"] = found.pose.tolist()
    return out


def _capacity(side: Side, payload: Payload | None) -> tuple[Any, str]:
    from robodyn.checks.capacity import worst_case
    from robodyn.checks.sampling import sample_positions
    from robodyn.description.end_effector import end_effector

    frame = (payload.frame if payload is not None and payload.frame else None) or \
        end_effector(side.description)
    unit = build_model(side.description, mimic=True, payload=Payload(
        1.0, frame, payload.com if payload else (0.0, 0.0, 0.0),
        payload.inertia if payload else ((0.0,) * 3,) * 3))
    bare = side.model
    limits = np.array([np.inf if j.effort is None or j.effort <= 0 else j.effort
                       for j in bare.joints])
    if not np.isfinite(limits).any():
        return None, frame
    poses = sample_positions(bare, CAPACITY_SAMPLES, 0)
    g0 = np.array([_gravity(bare, p) for p in poses])
    g1 = np.array([_gravity(unit, p) for p in poses]) - g0
    return worst_case(bare, unit, limits, poses, g0, g1, starts=1,
                      most=CAPACITY_JOINTS), frame


def _conditions(old: RobotModel, new: RobotModel, seed: int) -> dict[str, Any]:
    """cond M(q) over sampled poses of each robot: min, median, max."""
    from robodyn.checks.sampling import sample_positions
    from robodyn.dynamics.terms import mass_matrix

    out = {}
    for key, model in (("old", old), ("new", new)):
        poses = sample_positions(model, CONDITION_SAMPLES, seed)
        values = np.array([np.linalg.cond(mass_matrix(model, p)) for p in poses])
        out[key] = {"min": float(values.min()), "median": float(np.median(values)),
                    "max": float(values.max())}
    return out


def _trajectory(old: Side, new: Side, joints: dict[str, str], path: str) -> dict[str, Any]:
    """Peak and RMS τ and peak/limit per new joint, both robots following the run."""
    from robodyn.calc.robot import Loads, Robot

    results = {key: Robot(side.model, Loads(), source=side.shown).inverse_trajectory(path)
               for key, side in (("old", old), ("new", new))}
    back = {n: o for o, n in joints.items()}
    out: dict[str, Any] = {"path": path}
    for quantity in ("peak_tau", "rms_tau", "peak_effort_ratio"):
        new_values = results["new"][quantity]
        index = {name: i for i, name in enumerate(results["old"].joints)}
        old_values = results["old"][quantity]
        out[quantity] = {
            "old": [None if back.get(n) not in index else _finite(old_values[index[back[n]]])
                    for n in results["new"].joints],
            "new": [_finite(v) for v in new_values]}
    return out


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def _findings(old: Side, new: Side, links: dict[str, str], joints: dict[str, str],
              sources: Any, payload: Payload | None) -> tuple[list[Finding], list[Finding]]:
    """(introduced, resolved): findings of `check` on the new side that the old side
    has not (by rule and element, renames mapped; as many as each side has), and the
    reverse."""
    from robodyn.checks.options import CheckOptions
    from robodyn.checks.runner import check_file

    options = CheckOptions(payload=payload, sources=sources, gravity=STANDARD_GRAVITY)
    before = [_as_shown(f, old) for f in check_file(old.local, options)]
    after = [_as_shown(f, new) for f in check_file(new.local, options)]
    names = {**links, **joints}

    def key(finding: Finding, renamed: bool) -> tuple[str, str | None]:
        subject = names.get(finding.subject, finding.subject) if renamed and \
            finding.subject is not None else finding.subject
        return finding.rule, subject

    return (_unmatched(after, Counter(key(f, True) for f in before), lambda f: key(f, False)),
            _unmatched(before, Counter(key(f, False) for f in after), lambda f: key(f, True)))


def _unmatched(findings: list[Finding], others: Counter, key: Any) -> list[Finding]:
    """The findings beyond as many of each key as the other side has."""
    left = Counter(others)
    out = []
    for finding in findings:
        k = key(finding)
        if left[k] > 0:
            left[k] -= 1
        else:
            out.append(finding)
    return out


def _as_shown(finding: Finding, side: Side) -> Finding:
    """A finding of a materialised revision with its files as they stand in the
    repository (relative to the working folder where inside it), for annotations."""
    if side.tree is None:
        return finding
    private, top = side.tree

    def back(path: str | None) -> str | None:
        if path is None or not path.startswith(private + os.sep):
            return path
        real = os.path.join(top, os.path.relpath(path, private))
        here = os.path.relpath(real)
        return real if here.startswith("..") else here

    return replace(finding, path=back(finding.path) or finding.path, file=back(finding.file),
                   message=finding.message.replace(private + os.sep, top + os.sep),
                   calls=tuple((back(f) or f, n, m) for f, n, m in finding.calls))


def _exceeds(result: DiffResult, quantity: str, percent: float
             ) -> tuple[str, float, float] | None:
    """(quantity, change [%], limit [%]) when the quantity changed by more than the limit.

    gravity: the largest worst |Δg_j| over the workspace relative to that joint's largest
    old |g_j| over the samples; peak-torque: the largest |Δ peak τ_j| / old peak τ_j of
    the run; payload-capacity: |Δ capacity| / old capacity.

    Raises:
        InputError: peak-torque without a run, payload-capacity where none is known.
    """
    if quantity == "gravity":
        values = [w.relative for w in result.gravity["worst"] if w.relative is not None]
        change = 100.0 * max(values, default=0.0)
    elif quantity == "peak-torque":
        if result.trajectory is None:
            raise InputError("--fail-above peak-torque needs --trajectory RUN")
        peaks = result.trajectory["peak_tau"]
        change = 100.0 * max((abs(n - o) / o for o, n in zip(peaks["old"], peaks["new"],
                                                             strict=True)
                              if o is not None and n is not None and o > 0), default=0.0)
    else:
        old, new = result.capacity["old"], result.capacity["new"]
        if old is None or new is None:
            raise InputError("--fail-above payload-capacity: no payload capacity is known "
                             "for both robots (an end effector and effort limits are needed)",
                             "give --payload-frame")
        change = 100.0 * abs(new - old) / old if old > 0 else (0.0 if new == old else np.inf)
    return (quantity, float(change), percent) if change > percent else None
