"""Every rule of `robodyn check`: stable code, family, default severity, what it means.

docs/rules.md explains each one at length (why, tolerance, an example, the fix); a test
keeps the two in step.
"""

from __future__ import annotations

from dataclasses import dataclass

from robodyn.findings import Severity

ERR, WARN, INFO = Severity.ERROR, Severity.WARNING, Severity.INFO


@dataclass(frozen=True)
class Rule:
    """A check rule.

    Attributes:
        code: stable identifier ("I003"); the letter is the family.
        name: short kebab-case name ("triangle-inequality").
        family: "structure", "inertia", "units", "geometry", "dynamics" or "payload".
        severity: default severity.
        summary: one line on what it reports.
    """

    code: str
    name: str
    family: str
    severity: Severity
    summary: str


_RULES = [
    Rule("S001", "unreadable-file", "structure", ERR, "the file cannot be read as UTF-8 text"),
    Rule("S002", "malformed-xml", "structure", ERR, "the XML is not well formed"),
    Rule("S003", "entities-refused", "structure", ERR, "the file declares a DTD or entities"),
    Rule("S004", "invalid-structure", "structure", ERR,
         "names, duplicates, joint types, parent and child links, the tree"),
    Rule("S005", "invalid-number", "structure", ERR,
         "a numeric attribute that is missing, not a number or not finite"),
    Rule("S006", "model-rejected", "structure", ERR, "Pinocchio cannot build a model"),
    Rule("S007", "floating-joint", "structure", INFO,
         "a floating or planar joint: the fixed-base dynamics checks are skipped"),
    Rule("S008", "missing-position-limits", "structure", WARN,
         "a revolute or prismatic joint without lower/upper limits (taken as 0, 0)"),
    Rule("S009", "skipped-geometry", "structure", INFO,
         "a <visual> or <collision> urdfdom cannot read and skips (no effect on dynamics)"),
    Rule("S010", "xacro-failed", "structure", ERR,
         "a xacro file that cannot be expanded (or that the sandbox refuses)"),
    Rule("S011", "mesh-not-found", "structure", WARN,
         "a <mesh> file that does not exist, or whose package is unknown"),
    Rule("S012", "mesh-refused", "structure", WARN,
         "a <mesh> file outside the allowed folders, or not a regular file: not read"),
    Rule("S013", "mesh-unreadable", "structure", WARN,
         "a <mesh> file the mesh rules need that cannot be read as triangles"),
    Rule("S014", "irregular-xml-declaration", "structure", WARN,
         "an XML declaration after blank lines or with a version other than 1.x (read)"),
    Rule("S015", "implausible-effort-limit", "structure", WARN,
         "a moving joint's effort limit that is zero, negative or below 1e-6 N·m or N"),
    Rule("S016", "unsafe-character-in-name", "structure", ERR,
         "a robot, link or joint name with a control character or a bidi override"),
    Rule("S017", "reversed-position-limits", "structure", ERR,
         "a revolute or prismatic joint whose lower limit is above its upper limit"),
    Rule("I001", "nonpositive-mass", "inertia", ERR, "a body with mass ≤ 0"),
    Rule("I002", "inertia-not-psd", "inertia", ERR,
         "a negative principal moment of inertia"),
    Rule("I003", "triangle-inequality", "inertia", ERR,
         "principal moments that violate J1 + J2 ≥ J3"),
    Rule("I004", "degenerate-pseudo-inertia", "inertia", WARN,
         "the pseudo-inertia is only semidefinite: a point mass, rod or lamina"),
    Rule("I005", "missing-inertial", "inertia", WARN, "a moving link without <inertial>"),
    Rule("I006", "massless-subtree", "inertia", ERR,
         "a joint that moves no mass at all (singular mass matrix)"),
    Rule("U001", "implausible-density", "units", WARN,
         "the uniform box with the link's mass and inertia has an implausible density"),
    Rule("U002", "mass-reads-as-grams", "units", WARN, "a mass that reads as grams"),
    Rule("U003", "inertia-reads-as-kg-mm2", "units", WARN, "an inertia that reads as kg·mm²"),
    Rule("U004", "length-reads-as-mm", "units", WARN,
         "link offsets or a robot size that read as millimetres"),
    Rule("U005", "placeholder-inertia", "units", WARN,
         "an identity or power-of-ten isotropic tensor on a kilogram link"),
    Rule("U006", "reused-inertia", "units", WARN,
         "one inertia tensor reused on links of different mass"),
    Rule("G001", "com-outside-geometry", "geometry", WARN,
         "the centre of mass lies outside the link's shapes or its mesh's convex hull"),
    Rule("G002", "inertia-mismatches-geometry", "geometry", WARN,
         "the inertia differs from the shapes' or mesh's inertia at the link's mass"),
    Rule("G003", "principal-axes-mismatch", "geometry", WARN,
         "the inertia's principal axes contradict the shape's or mesh's"),
    Rule("G004", "mesh-scale", "geometry", WARN,
         "a mesh in millimetres with no scale, or scaled down twice"),
    Rule("G005", "mesh-density", "geometry", WARN,
         "mass / mesh volume outside the density of real parts"),
    Rule("G006", "inertia-about-link-origin", "geometry", WARN,
         "the inertia is the mesh's about the link origin, not the centre of mass"),
    Rule("G007", "inertia-of-another-link", "geometry", WARN,
         "the inertia fits another link's mesh, not the link's own"),
    Rule("D001", "mass-matrix-asymmetric", "dynamics", ERR, "M(q) is not symmetric"),
    Rule("D002", "mass-matrix-not-pd", "dynamics", ERR, "M(q) is not positive definite"),
    Rule("D003", "mass-matrix-ill-conditioned", "dynamics", WARN,
         "M(q) is nearly singular (condition number above the limit)"),
    Rule("D004", "kinetic-energy", "dynamics", ERR,
         "½ q̇ᵀ M q̇ is not positive or disagrees with the kinetic energy"),
    Rule("D005", "coriolis-not-skew", "dynamics", ERR, "Ṁ − 2C is not skew-symmetric"),
    Rule("D006", "rnea-inconsistent", "dynamics", ERR, "RNEA differs from M q̈ + C q̇ + g"),
    Rule("D007", "static-gravity-inconsistent", "dynamics", ERR,
         "RNEA at rest differs from g(q)"),
    Rule("D008", "drift-without-gravity", "dynamics", ERR,
         "a resting robot accelerates without gravity"),
    Rule("D009", "gravity-sign", "dynamics", ERR,
         "g(q) is not the gradient of the potential energy, or gravity points up"),
    Rule("D010", "energy-drift", "dynamics", WARN,
         "an unforced, frictionless simulation does not conserve energy"),
    Rule("D011", "coupled-model", "dynamics", INFO,
         "mimic joints: what was judged independent, and the coupled model's mass matrix"),
    Rule("D012", "floating-base", "dynamics", INFO,
         "floating base: the whole body's mass and centre of mass, from M and directly"),
    Rule("D013", "stance-balance", "dynamics", WARN,
         "with contacts: the stance cannot be held, a contact slips, or a joint is too weak"),
    Rule("P001", "payload-holding-torque", "payload", INFO,
         "the holding torque a payload adds, per joint"),
    Rule("P002", "payload-exceeds-effort", "payload", WARN,
         "with the payload, a holding torque exceeds the URDF effort limit"),
    Rule("P003", "payload-capacity", "payload", INFO,
         "the largest payload for which the holding torques stay within the limits"),
]

RULES: dict[str, Rule] = {rule.code: rule for rule in _RULES}
FAMILIES = ("structure", "inertia", "units", "geometry", "dynamics", "payload")


def expand(selectors: list[str]) -> set[str]:
    """Rule codes named by codes, code prefixes ("I", "D00") or family names.

    Raises:
        ValueError: a selector that names no rule.
    """
    chosen: set[str] = set()
    for selector in selectors:
        key = selector.strip()
        matched = {code for code, rule in RULES.items()
                   if code.startswith(key.upper()) or rule.family == key.lower()
                   or rule.name == key.lower()}
        if not key or not matched:
            raise ValueError(selector)
        chosen |= matched
    return chosen
