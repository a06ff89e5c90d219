"""The files `identify` writes: the URDF with new inertials and `<dynamics>`, and the
rotor side file with each joint's armature and offset.

The URDF is the input's own text, edited value by value with `description.edit` (the
machinery `robodyn fix` uses): comments, formatting and every other byte stay. Each
moving joint's child link gets its identified `<inertial>` (origin at the centre of
mass, rpy 0, the tensor about the centre of mass in link axes; a missing `<origin>` or
`<inertial>` is inserted); each moving joint's `<dynamics damping friction>` is set (or
inserted). A xacro input is written as its expanded URDF.
"""

from __future__ import annotations

import re
from pathlib import Path

from robodyn.description.edit import Document, read_source, replace_spans
from robodyn.description.xml import read_bytes
from robodyn.errors import InputError
from robodyn.identification.merge import LinkInertial

DIGITS = 10  # significant digits of the values written


def number(value: float) -> str:
    """A number in URDF's grammar, 10 significant digits (0 for exact zeros)."""
    if value == 0:
        return "0"
    text = f"{value:.{DIGITS}g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent):+03d}"
    return text


def _indent(text: str, offset: int) -> str:
    """The whitespace that starts the line of an offset."""
    start = text.rfind("\n", 0, offset) + 1
    return re.match(r"[ \t]*", text[start:]).group()  # type: ignore[union-attr]


class _Editor:
    """Edits of one document: values replaced, attributes and elements inserted."""

    def __init__(self, text: str) -> None:
        self.document = Document(text)
        self.edits: list[tuple[tuple[int, int], str]] = []

    def set(self, index: int, attribute: str, value: str) -> None:
        tag = self.document.tags[index]
        if attribute in tag.values:
            self.edits.append((tag.values[attribute], value))
        else:
            at = tag.attributes_end
            self.edits.append(((at, at), f' {attribute}="{value}"'))

    def insert_child(self, index: int, element: str) -> None:
        """A child element written right after the parent's start tag, one level in."""
        tag = self.document.tags[index]
        if tag.empty:
            raise InputError(f"<{tag.name} name=\"{self.document.value(index, 'name')}\"/> "
                             "closes itself: robodyn cannot insert into it",
                             "write it as <link ...></link>")
        own = _indent(self.document.text, tag.end - 1)
        child = own + "  "
        lines = element.split("\n")
        body = "\n".join(child + line if line else line for line in lines)
        self.edits.append(((tag.end, tag.end), "\n" + body))

    def text(self) -> str:
        return replace_spans(self.document.text, self.edits)


def _inertial_element(values: LinkInertial) -> str:
    ixx, ixy, ixz, iyy, iyz, izz = map(number, values.inertia)
    return (f"<inertial>\n  <origin xyz=\"{' '.join(map(number, values.com))}\" rpy=\"0 0 0\"/>\n"
            f"  <mass value=\"{number(values.mass)}\"/>\n"
            f"  <inertia ixx=\"{ixx}\" ixy=\"{ixy}\" ixz=\"{ixz}\" iyy=\"{iyy}\" iyz=\"{iyz}\" "
            f"izz=\"{izz}\"/>\n</inertial>")


def edited_urdf(text: str, links: dict[str, LinkInertial],
                dynamics: dict[str, tuple[float, float]]) -> str:
    """The URDF text with the named links' inertials and the named joints' damping and
    friction replaced, every other character kept."""
    editor = _Editor(text)
    doc = editor.document
    root = doc.child(None, "robot")
    for name, values in links.items():
        link = doc.child(root, "link", named=name)
        if link is None:
            raise InputError(f"link '{name}' is not a top-level <link> of the file",
                             "identify writes plain URDF links")
        inertial = doc.child(link, "inertial")
        if inertial is None:
            editor.insert_child(link, _inertial_element(values))
            continue
        origin = doc.child(inertial, "origin")
        xyz = " ".join(map(number, values.com))
        if origin is None:
            editor.insert_child(inertial, f'<origin xyz="{xyz}" rpy="0 0 0"/>')
        else:
            editor.set(origin, "xyz", xyz)
            if "rpy" in doc.tags[origin].values:
                editor.set(origin, "rpy", "0 0 0")
        mass = doc.child(inertial, "mass")
        tensor = doc.child(inertial, "inertia")
        if mass is None or tensor is None:
            raise InputError(f"link '{name}': <inertial> without <mass> or <inertia>")
        editor.set(mass, "value", number(values.mass))
        for key, value in zip(("ixx", "ixy", "ixz", "iyy", "iyz", "izz"), values.inertia,
                              strict=True):
            editor.set(tensor, key, number(value))
    for name, (damping, friction) in dynamics.items():
        joint = doc.child(root, "joint", named=name)
        if joint is None:
            raise InputError(f"joint '{name}' is not a top-level <joint> of the file")
        element = doc.child(joint, "dynamics")
        if element is None:
            editor.insert_child(joint, f'<dynamics damping="{number(damping)}" '
                                       f'friction="{number(friction)}"/>')
        else:
            editor.set(element, "damping", number(damping))
            editor.set(element, "friction", number(friction))
    return editor.text()


def urdf_bytes(description_path: str, expanded: str, links: dict[str, LinkInertial],
               dynamics: dict[str, tuple[float, float]], from_xacro: bool) -> bytes:
    """The new URDF's bytes: the input file's own text edited, or for a xacro input
    (`from_xacro`: the file was expanded, whatever its suffix) its expansion edited."""
    if from_xacro:
        return edited_urdf(expanded, links, dynamics).encode("utf-8")
    path = Path(description_path)
    source = read_source(read_bytes(path), str(path))
    return source.encode(edited_urdf(source.text, links, dynamics))


def rotors_text(source: str, armature: dict[str, float], offsets: dict[str, float]) -> str:
    """The rotor side file (values/rotors.py's format) of each joint's armature and
    offset."""
    lines = ["# robodyn identify: the rotor inertia reflected to each joint (armature, "
             "kg·m², kg for a prismatic joint)", f"# and its constant torque offset (N·m, N) "
             f"identified from {source}"]
    for name in armature:
        lines += ["", f"[{_key(name)}]", f"armature = {number(armature[name])}"]
        if name in offsets:
            lines.append(f"offset = {number(offsets[name])}")
    return "\n".join(lines) + "\n"


def _key(name: str) -> str:
    """A TOML table key: bare when it can be, else quoted."""
    if re.fullmatch(r"[A-Za-z0-9_-]+", name):
        return name
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'
