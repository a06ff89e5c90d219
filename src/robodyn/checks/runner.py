"""Running the checks on files: load, build, run each family, filter, suppress."""

from __future__ import annotations

import errno
import fnmatch
import os
import re
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import numpy as np
from lxml import etree

from robodyn.checks.context import Target
from robodyn.checks.dynamics import check_dynamics
from robodyn.checks.floating import check_floating
from robodyn.checks.geometry import check_geometry
from robodyn.checks.inertia import check_inertia
from robodyn.checks.inventory import collect_inventory
from robodyn.checks.mesh_geometry import check_meshes
from robodyn.checks.options import CheckOptions
from robodyn.checks.payload import check_payload
from robodyn.checks.plausibility import check_plausibility
from robodyn.checks.rules import RULES, expand
from robodyn.description.load import load_description
from robodyn.description.records import Description, Joint
from robodyn.description.samples import resolve_robot
from robodyn.description.xacro.library import (
    generated_from,
    included_fragments,
    is_macro_library,
)
from robodyn.description.xml import parse_xml
from robodyn.errors import InputError, ModelError, RobodynError, URDFError
from robodyn.files import note_read
from robodyn.findings import CheckReport, FileResult, Finding, Severity
from robodyn.model import build_model
from robodyn.results import format_number

LINK_FAMILIES: tuple[Callable[[Target], Iterator[Finding]], ...] = (
    check_inertia, check_plausibility, check_geometry)
FAMILIES = (*LINK_FAMILIES, check_meshes, check_dynamics, check_floating, check_payload)
_SUPPRESS = re.compile(r"robodyn:\s*ignore\s+([A-Za-z0-9_,\s-]+)")


def find_urdfs(paths: Iterable[str]) -> list[str]:
    """Files to check: each path as given, folders searched for *.urdf and *.urdf.xacro.

    In a folder, a `robot.urdf` whose xacro banner says it was generated from a
    `.urdf.xacro` file found too is skipped (the xacro file is checked, and its findings
    point at its lines), and so are `.urdf.xacro` macro libraries (files that only
    define macros for others to include) and the fragments the folder's xacro files
    include (no top-level <link>: legs, transmissions, gazebo blocks).

    A path that does not exist at all (and names no bundled robot) is an input error,
    whatever --fail-on: a mistyped path must not pass CI. One that exists but cannot be
    read is left to `check_paths`, which reports it as a finding (S001).

    Raises:
        InputError: a path that does not exist, or a folder with no URDF in it.
    """
    found: list[str] = []
    for path in paths:
        folder = Path(path)
        if not os.path.isdir(folder):  # False for any name the system cannot look up
            _require_existing(path)
            found.append(path)  # reading it says why it is not a URDF
            continue
        inside = sorted(p for pattern in ("*.urdf", "*.urdf.xacro")
                        for p in folder.rglob(pattern) if p.is_file())
        if not inside:
            raise InputError(f"{path}: the folder holds no .urdf or .urdf.xacro file",
                             "give the folder of the robot's URDFs, or the files")
        fragments = included_fragments(p for p in inside if p.suffix == ".xacro")
        xacros = {p.name for p in inside if p.suffix == ".xacro" and p not in fragments
                  and not is_macro_library(p)}
        found += [str(p) for p in inside if (p.name in xacros if p.suffix == ".xacro"
                                             else generated_from(p) not in xacros)]
    return found


def _require_existing(path: str) -> None:
    """Refuse a ROBOT that is no file, folder or link (dangling or not) and no bundled
    robot.

    Raises:
        InputError: no such file or folder; NameNotFound for a bare unknown name.
    """
    resolved, _ = resolve_robot(path)
    try:
        os.lstat(resolved)
    except OSError as exc:
        if exc.errno in (errno.ENOENT, errno.ENOTDIR, errno.ENAMETOOLONG):  # cannot exist
            reason = "no such file or folder" if exc.errno != errno.ENAMETOOLONG else \
                exc.strerror
            raise InputError(f"{path}: {reason}", "check the path; a file that exists but "
                             "cannot be read is reported as finding S001") from None
        # EACCES, ELOOP…: it exists, perhaps, but cannot be reached: reading it says why
    except ValueError:  # a NUL in the name
        raise InputError(f"{path}: not a file name (it holds a NUL byte)") from None


def check_paths(paths: list[str], options: CheckOptions,
                progress: Callable[[int], None] | None = None) -> CheckReport:
    """Check every file; a file that cannot be read becomes findings, the rest go on.

    The report keeps each file's `FileResult` (findings and evidence) in `results`.
    """
    report = CheckReport()
    for path, result in zip(paths, _results(paths, options, progress or _quiet), strict=True):
        for read in result.read:  # what a worker read is an input of this run too
            note_read(read)
        report.files.append(path)
        report.findings += result.findings
        report.results.append(result)
    return report


def _quiet(done: int) -> None:
    pass


def _results(paths: list[str], options: CheckOptions,
             progress: Callable[[int], None]) -> list[FileResult]:
    """Each file's result, in the order of `paths`: checked in `options.jobs` forked
    processes when there are several files (largest first, so one big robot does not
    finish last alone), else here. The results are those of checking serially: a
    worker that fails or dies leaves its files to be checked here, where the error is
    reported as it would have been.
    """
    jobs = min(options.jobs, len(paths))
    results: list[FileResult | None] = [None] * len(paths)
    if jobs > 1 and hasattr(os, "fork"):
        # Dispatch point: multiprocessing and concurrent.futures load only for --jobs.
        from robodyn.checks.workers import in_workers

        results = in_workers(paths, options, jobs, progress, check_file_result)
    for index, result in enumerate(results):
        if result is None:
            results[index] = check_file_result(paths[index], options)
            progress(1)
    return results  # type: ignore[return-value]


def check_file(path: str, options: CheckOptions) -> list[Finding]:
    """All findings for one file, filtered by the options and inline suppressions."""
    return check_file_result(path, options).findings


def check_file_result(path: str, options: CheckOptions) -> FileResult:
    """One file's findings (filtered by the options and inline suppressions) and the
    numbers the checks measured, pass or fail (see `Target.evidence`)."""
    findings, suppressed, target = _raw_findings(path, options)
    kept = _kept(findings, suppressed, path, options)
    if target is None:
        return FileResult(path, kept)
    evidence = {key: value for key, value in target.evidence.items()
                if not key.startswith("_")}  # private: Pinocchio objects reused by checks
    return FileResult(path, kept, evidence, target.description)


def check_links(description: Description, options: CheckOptions) -> list[Finding]:
    """The findings of the link rules (inertia, units, geometry) on a loaded description,
    filtered and suppressed as `check_file` does; no model is built, no dynamics run.

    `robodyn fix` plans from these and re-checks its corrected text with them.
    """
    target = Target(description.path, description, None, options)
    with np.errstate(all="ignore"):
        findings = [f for family in LINK_FAMILIES for f in family(target)]
    suppressed = _suppressions(description.text, description.path)
    return _kept(findings, suppressed, description.path, options)


def _kept(findings: list[Finding], suppressed: dict[str | None, set[str]], path: str,
          options: CheckOptions) -> list[Finding]:
    """The findings the options select and no inline comment suppresses."""
    chosen = [f for f in findings if _selected(f, path, options)]
    return [f for f in chosen if f.rule not in suppressed.get(f.subject, set())]


def _problem_finding(problem: URDFError) -> Finding:
    return Finding(problem.path, problem.rule, RULES[problem.rule].severity, problem.subject,
                   problem.detail, problem.hint or "", problem.line, problem.file,
                   problem.line_kind if problem.line is not None else "", problem.calls)


def _raw_findings(path: str, options: CheckOptions
                  ) -> tuple[list[Finding], dict, Target | None]:
    """Every finding of a file, its inline suppressions, and the target (None when the
    file could not be loaded)."""
    try:
        # lenient: judge the rest of a file
        description = load_description(path, lenient=True, sources=options.sources)
    except URDFError as exc:
        return [_problem_finding(p) for p in exc.problems or (exc,)], {}, None
    except InputError as exc:
        return [Finding(path, "S001", RULES["S001"].severity, None, exc.message,
                        exc.hint or "")], {}, None
    findings = [_problem_finding(p) for p in description.problems]
    target = Target(path, description, None, options)
    findings += _limit_findings(target)
    try:
        # Every joint independent: Pinocchio's energy algorithms refuse mimic joints, and
        # each mimic joint's own body is then checked too.
        target.robot = build_model(description, gravity=options.gravity, mimic=False,
                                   base=options.base)
    except ModelError as exc:
        findings.append(_model_finding(target, exc))
    except RobodynError as exc:
        findings.append(target.finding("S006", None, exc.message, exc.hint or ""))
    with np.errstate(all="ignore"):  # absurd numbers overflow; the rules report them
        for family in FAMILIES:
            findings += family(target)
        if options.collect:
            collect_inventory(target)
    return findings, _suppressions(description.text, path), target


def _model_finding(target: Target, error: ModelError) -> Finding:
    """S006, or S007 for floating/planar joints and robots with no moving joint."""
    text = error.message.split(": ", 1)[-1] if error.message.startswith(target.path) else \
        error.message
    if "floating" in text or "planar" in text or "no moving joint" in text:
        return target.finding("S007", None, text + "; the dynamics checks are skipped",
                              error.hint or "")
    return target.finding("S006", None, text, error.hint or "")


def _limit_findings(target: Target) -> Iterator[Finding]:
    """S008: revolute or prismatic joints whose <limit> has no lower/upper; S017: ones
    whose lower is above their upper; S015: effort limits that are not a plausible
    positive number."""
    for joint in target.description.joints:
        if joint.type in ("revolute", "prismatic") and joint.mimic is None and (
                joint.lower is None or joint.upper is None):
            yield target.finding(
                "S008", joint.name, f"{joint.type} joint '{joint.name}' has no lower/upper "
                "limits; URDF parsers take them as 0, 0 (the joint cannot move)",
                "add lower= and upper= to its <limit>, or make it continuous", joint.line)
        elif joint.type in ("revolute", "prismatic") and joint.mimic is None and \
                joint.lower is not None and joint.upper is not None and \
                joint.lower > joint.upper:
            unit = "m" if joint.type == "prismatic" else "rad"
            yield target.finding(
                "S017", joint.name, f"{joint.type} joint '{joint.name}' has lower limit "
                f"{format_number(joint.lower)} {unit} above its upper limit "
                f"{format_number(joint.upper)} {unit}: no position is within both, so every "
                "pose is outside its limits", "swap lower= and upper= in its <limit>; if it "
                "means Bullet's no limit (lower > upper), make a revolute joint continuous, "
                "or give a prismatic one limits wider than its travel", joint.line)
        yield from _effort_finding(target, joint)


MIN_EFFORT = 1e-6  # [N·m] or [N]: no actuator is weaker (a micro servo gives 1e-3 N·m)


def _effort_finding(target: Target, joint: Joint) -> Iterator[Finding]:
    """S015: a moving joint's effort limit below MIN_EFFORT: a warning when negative or
    tiny (1e-320: a typo or a unit slip no motor matches; every τ/limit is then ∞), an
    info when 0, the idiom for "unspecified", which robodyn reads as no limit."""
    effort = joint.effort
    if effort is None or joint.type not in ("revolute", "continuous", "prismatic") or \
            joint.mimic is not None or effort >= MIN_EFFORT:
        return
    unit = "N" if joint.type == "prismatic" else "N·m"
    shown = f"effort limit {format_number(effort)} {unit}"
    if effort == 0:
        yield target.finding(
            "S015", joint.name, f"{joint.type} joint '{joint.name}' has {shown}: read as no "
            "limit (τ/limit and the payload rules skip it)",
            "give the actuator's peak torque or force (0 is read as no limit)",
            joint.line, severity=Severity.INFO)
        return
    reason = "negative" if effort < 0 else f"below {MIN_EFFORT:g} {unit}, weaker than any actuator"
    yield target.finding(
        "S015", joint.name, f"{joint.type} joint '{joint.name}' has {shown}: {reason}",
        f"give the actuator's peak torque or force in {unit} (SI)", joint.line)


def _selected(finding: Finding, path: str, options: CheckOptions) -> bool:
    """Whether --select/--ignore and per-file ignores keep a finding."""
    if options.select and finding.rule not in options.select:
        return False
    if finding.rule in options.ignore:
        return False
    return not any(finding.rule in codes and fnmatch.fnmatch(path, pattern)
                   for pattern, codes in options.per_file_ignores.items())


def _suppressions(text: str, path: str) -> dict[str | None, set[str]]:
    """Rule codes suppressed per element by `<!-- robodyn: ignore I003 U001 -->`.

    The comment stands inside the <link> or <joint> it applies to, or directly before it.
    One pass over the tree: linear in the number of comments.
    """
    root = parse_xml(text, path, comments=True)
    suppressed: dict[str | None, set[str]] = {}

    def note(owner: object, comment: object) -> None:
        match = _SUPPRESS.search(comment.text or "")  # type: ignore[attr-defined]
        if match is None or owner is None:
            return
        try:
            codes = expand(re.split(r"[,\s]+", match.group(1).strip()))
        except ValueError:
            return
        suppressed.setdefault(owner.get("name"), set()).update(codes)  # type: ignore[attr-defined]

    for element in root.iter("link", "joint"):
        for comment in element.iter(etree.Comment):
            note(element, comment)
    following = None
    for child in reversed(list(root)):
        if child.tag is etree.Comment:
            note(following, child)
        elif isinstance(child.tag, str):
            following = child if child.tag in ("link", "joint") else None
    return suppressed
