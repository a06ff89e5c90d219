"""Planning `robodyn fix`: from a file's findings to corrected bytes, each change justified.

The link rules run on the file; each finding of a rule fix answers gets its sure
correction or a refusal (`checks.corrections`). The corrections are written into the
file's own text, attribute value by attribute value (`description.edit`), and the result is
checked again: a link whose corrected values would still be reported, or would now
raise an inertia or units finding it did not have, gets its original values back and
its finding is listed as not fixed. Nothing else of the file changes: the other links
and joints must read back equal, and the bytes outside the edited values are the input's.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field

import numpy as np

from robodyn.checks.context import Target
from robodyn.checks.corrections import FIXABLE, Correction, Refusal, Scaled, correct, tensor_values
from robodyn.checks.mesh_inertia import inertia_from_meshes
from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_links
from robodyn.description.edit import (
    Document,
    line_of,
    read_source,
    replace_spans,
    shift_decimal,
    written,
)
from robodyn.description.load import parse_description
from robodyn.description.packages import PackageResolver
from robodyn.description.records import Description
from robodyn.description.samples import resolve_robot
from robodyn.description.xml import read_bytes
from robodyn.errors import InputError
from robodyn.findings import Finding, Severity


@dataclass(frozen=True)
class Change:
    """One attribute value fix rewrites.

    Attributes:
        link: the link whose `<inertial>` it is in.
        element, attribute: e.g. "mass", "value" or "inertia", "ixx".
        old, new: the value's text before and after.
        line: its line in the file.
        rule: the finding it answers; reason: what was done and why.
        span: its characters in the file's text.
    """

    link: str
    element: str
    attribute: str
    old: str
    new: str
    line: int
    rule: str
    reason: str
    span: tuple[int, int] = field(repr=False)


@dataclass
class FixPlan:
    """What `robodyn fix` does to one file.

    Attributes:
        path: the file as the user named it.
        original, fixed: its bytes, and the corrected bytes (equal when nothing changed).
        original_text, fixed_text: the same, decoded.
        corrections: the findings answered, each with the changes that answer it.
        unfixed: the findings of the rules fix answers that it leaves alone, with why.
        remaining: the link rules' findings on the corrected file.
        codec: the file's encoding (its byte-order mark aside).
    """

    path: str
    original: bytes
    fixed: bytes
    original_text: str = field(repr=False)
    fixed_text: str = field(repr=False)
    corrections: list[tuple[Correction, list[Change]]]
    unfixed: list[Refusal]
    remaining: list[Finding]
    codec: str = "utf-8"

    @property
    def changes(self) -> list[Change]:
        """Every changed attribute value, in file order."""
        return sorted((c for _, changes in self.corrections for c in changes),
                      key=lambda change: change.span)

    def diff(self) -> str:
        """The unified diff of the file and its corrected text ("" when nothing changed).

        Lines end at line feeds only, as `patch` and the reported line numbers count them
        (str.splitlines would also break at U+2028, NEL and other separators).
        """
        old = _lines(self.original_text)
        new = _lines(self.fixed_text)
        lines = difflib.unified_diff(old, new, self.path, self.path)
        return "".join(line if line.endswith("\n") else
                       line + "\n\\ No newline at end of file\n" for line in lines)

    def diff_bytes(self) -> bytes:
        """The diff in the file's own encoding when it is an ASCII-compatible one
        (ISO-8859-1, cp1252 …), so its lines are the file's bytes and `patch` applies it;
        in UTF-8 otherwise (a UTF-16 diff would be no diff to any tool)."""
        text = self.diff()
        try:
            ascii_compatible = "<\n".encode(self.codec) == b"<\n"
        except LookupError:
            ascii_compatible = False
        if ascii_compatible:
            return text.encode(self.codec, errors="backslashreplace")
        return text.encode("utf-8", errors="backslashreplace")

    def exit_code(self, fail_on: str) -> int:
        """1 when a finding at or above `fail_on` remains in the corrected file, else 0."""
        if fail_on == "never":
            return 0
        threshold = Severity.parse(fail_on)
        return int(any(f.severity >= threshold for f in self.remaining))


def _lines(text: str) -> list[str]:
    """The text's lines, each with its line feed (the last one may have none)."""
    lines = text.split("\n")
    return [line + "\n" for line in lines[:-1]] + ([lines[-1]] if lines[-1] else [])


def plan_fixes(robot: str, options: CheckOptions, from_meshes: bool = False) -> FixPlan:
    """Plan the corrections of one URDF (a path or a bundled robot's name).

    With `from_meshes`, every link with an <inertial> gets the tensor of its meshes
    filled with its mass (`mesh_inertia.inertia_from_meshes`, taken about the written
    centre of mass and into the written axes) instead, or is refused with the reason.

    Raises:
        InputError: a xacro file; a file that cannot be read or loaded (fix needs a URDF
            that loads); an encoding that cannot be written back byte for byte.
    """
    file, _ = resolve_robot(robot)
    shown = robot  # a bundled robot by its name
    if file.name.endswith(".xacro"):
        raise InputError(f"{robot}: fix edits URDF files; a xacro file's values can be "
                         "expressions and macro arguments, which robodyn does not rewrite",
                         f"expand it (xacro {robot} > robot.urdf), run robodyn fix "
                         "robot.urdf --diff, and carry the values back into the xacro")
    data = read_bytes(file)
    description = parse_description(data, shown, lenient=True)
    source = read_source(data, shown)
    document = Document(source.text)
    before = check_links(description, options)
    packages = PackageResolver(file, options.sources)
    corrections, unfixed = (_from_meshes(shown, description, packages) if from_meshes else
                            _proposals(Target(shown, description, None, options), before))
    known = {(f.rule, f.subject) for f in before}
    while True:
        edits = _edits(document, corrections, unfixed)
        text = replace_spans(source.text, [(c.span, c.new) for c in _flat(edits)])
        fixed = source.encode(text)
        after_description = parse_description(fixed, shown, lenient=True)
        after = check_links(after_description, options)
        worse = _worse(after, known, set(edits))
        if not worse:
            break
        for link, finding in worse.items():
            unfixed.append(Refusal(corrections.pop(link).finding, "corrected, check would "
                                   f"still report {finding.rule}: {finding.message}"))
    _same_elsewhere(description, after_description, set(edits))
    return FixPlan(shown, data, fixed, source.text, text,
                   [(corrections[link], edits[link]) for link in edits],
                   sorted(unfixed, key=lambda r: r.finding.line or 0), after, source.codec)


def _proposals(target: Target, findings: list[Finding]
               ) -> tuple[dict[str, Correction], list[Refusal]]:
    """A correction per link, and the refusals, for the findings of the rules fix answers."""
    corrections: dict[str, Correction] = {}
    refusals = []
    for finding in findings:
        if finding.rule not in FIXABLE:
            continue
        answer = correct(target, finding)
        if isinstance(answer, Refusal):
            refusals.append(answer)
        elif answer.finding.subject in corrections:
            refusals.append(Refusal(finding, "another correction changes this link already"))
        else:
            corrections[str(finding.subject)] = answer
    return corrections, refusals


def _from_meshes(path: str, description: Description, packages: PackageResolver
                 ) -> tuple[dict[str, Correction], list[Refusal]]:
    """A correction from its meshes for every link with an <inertial>, or a refusal."""
    corrections: dict[str, Correction] = {}
    refusals = []
    for link in description.links:
        if link.inertial is None:
            continue
        finding = Finding(path, "mesh", Severity.INFO, link.name,
                          f"link '{link.name}': inertia from its mesh", "",
                          link.inertial.line)
        found = inertia_from_meshes(description, link, packages)
        if isinstance(found, str):
            refusals.append(Refusal(finding, found))
            continue
        written = np.asarray(link.inertial.origin.xyz)
        centroid = np.asarray(found.origin.xyz)
        xx, xy, xz, yy, yz, zz = found.inertia
        tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        offset = centroid - written  # the parallel axis theorem to the written COM
        tensor = tensor + found.mass * (offset @ offset * np.eye(3) - np.outer(offset, offset))
        rotation = link.inertial.origin.rotation()
        summary = (f"the tensor of its mesh filled uniformly with its {found.mass:g} kg, "
                   f"about the written centre of mass (the mesh's centroid is "
                   f"{np.linalg.norm(offset) * 1000:.3g} mm from it)")
        corrections[link.name] = Correction(finding, summary,
                                            tensor_values(rotation.T @ tensor @ rotation))
    return corrections, refusals


def _edits(document: Document, corrections: dict[str, Correction],
           unfixed: list[Refusal]) -> dict[str, list[Change]]:
    """The attribute changes of each correction; one that cannot be written is refused."""
    edits = {}
    for link in list(corrections):
        try:
            changes = _changes(document, link, corrections[link])
        except LookupError as exc:
            unfixed.append(Refusal(corrections.pop(link).finding, str(exc)))
            continue
        if changes:
            edits[link] = changes
        else:
            unfixed.append(Refusal(corrections.pop(link).finding, "the corrected values "
                                   "round to the written ones"))
    return edits


def _changes(document: Document, link: str, correction: Correction) -> list[Change]:
    """Each attribute value a correction rewrites, located in the file's text.

    Raises:
        LookupError: an element or attribute that cannot be located in the raw text, or
            a value written with character references.
    """
    root = document.child(None, "robot")
    link_tag = document.child(root, "link", named=link)
    inertial = None if link_tag is None else document.child(link_tag, "inertial")
    changes = []
    for (element, attribute), new in correction.values.items():
        index = None if inertial is None else document.child(inertial, element)
        span = None if index is None else document.tags[index].values.get(attribute)
        if span is None:
            raise LookupError(f"its <{element} {attribute}> could not be located in the text")
        raw = document.text[span[0]:span[1]]
        core = raw.strip()
        if "&" in raw:
            raise LookupError(f"its <{element} {attribute}> is written with character "
                              "references; robodyn edits plain numbers only")
        text = (shift_decimal(core, new.exponent) if isinstance(new, Scaled)
                else written(new.value, core))
        if float(text) == float(core):
            continue
        start = span[0] + raw.index(core)
        changes.append(Change(link, element, attribute, core, text,
                              line_of(document.text, start), correction.finding.rule,
                              correction.summary, (start, start + len(core))))
    return changes


def _flat(edits: dict[str, list[Change]]) -> list[Change]:
    return [change for changes in edits.values() for change in changes]


def _worse(after: list[Finding], known: set[tuple[str, str | None]],
           changed: set[str]) -> dict[str, Finding]:
    """Changed links that the corrected file still reports under a rule fix answers, or
    reports under an inertia or units rule they were not reported under before."""
    worse: dict[str, Finding] = {}
    for finding in after:
        if finding.subject not in changed or finding.subject in worse:
            continue
        if finding.rule in FIXABLE or (finding.rule[0] in "IU"
                                       and (finding.rule, finding.subject) not in known):
            worse[finding.subject] = finding
    return worse


def _same_elsewhere(before: Description, after: Description, changed: set[str]) -> None:
    """The corrected file must read as the original but for the changed links' masses and
    inertias.

    Raises:
        RuntimeError: it does not (a bug in robodyn: nothing is written).
    """
    moved = []
    for link, other in zip(before.links, after.links, strict=True):
        same = link == other if link.name not in changed else (
            link.geometries == other.geometries and link.line == other.line
            and link.inertial is not None and other.inertial is not None
            and link.inertial.origin == other.inertial.origin)
        if not same:
            moved.append(link.name)
    if moved or before.joints != after.joints or before.root != after.root:
        raise RuntimeError("fix would change more than it corrects: "
                           f"{', '.join(moved) or 'the joints'}")
