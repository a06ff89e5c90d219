"""Editing attribute values of an XML document in place, every other byte kept.

`robodyn fix` corrects numbers and must leave a file's formatting, comments, line count
and encoding as they were. The document, already parsed and checked by `description.load`, is
scanned once into its start tags, each with the text span of every attribute value; an
edit replaces the number between an attribute's quotes and nothing else.
"""

from __future__ import annotations

import codecs
import re
from collections.abc import Iterable
from dataclasses import dataclass
from decimal import Decimal

from robodyn.errors import InputError

_MARKS = ((codecs.BOM_UTF8, "utf-8"), (codecs.BOM_UTF32_LE, "utf-32-le"),
          (codecs.BOM_UTF32_BE, "utf-32-be"), (codecs.BOM_UTF16_LE, "utf-16-le"),
          (codecs.BOM_UTF16_BE, "utf-16-be"))
_DECLARED = re.compile(rb"""\A\s*<\?xml\b[^>]*?\sencoding\s*=\s*["']([A-Za-z0-9._-]+)["']""")
_TOKEN = re.compile(
    r"""<!--.*?-->|<!\[CDATA\[.*?\]\]>|<\?.*?\?>|<![^>]*>|</[^>]*>"""
    r"""|<([^\s/>!?]+)((?:\s+[^\s=/>]+\s*=\s*(?:"[^"]*"|'[^']*'))*)\s*(/?)>""", re.S)
_REFERENCE = re.compile(r"&(#[0-9]+|#x[0-9a-fA-F]+|amp|lt|gt|quot|apos);")
_PREDEFINED = {"amp": "&", "lt": "<", "gt": ">", "quot": '"', "apos": "'"}
_ATTRIBUTE = re.compile(r"""([^\s=/>]+)\s*=\s*(?:"([^"]*)"|'([^']*)')""")


@dataclass(frozen=True)
class Source:
    """A document's text and the encoding that gives back its exact bytes.

    Attributes:
        text: the decoded text, XML declaration and all.
        codec: the codec of the bytes after the byte-order mark.
        mark: the byte-order mark, or b"".
    """

    text: str
    codec: str
    mark: bytes = b""

    def encode(self, text: str) -> bytes:
        """The bytes of `text` in the document's own encoding and byte-order mark."""
        return self.mark + text.encode(self.codec)


@dataclass(frozen=True)
class Tag:
    """A start tag of the document.

    Attributes:
        name: the element's name.
        parent: the index of the enclosing element's tag, or None for the root.
        values: attribute name → (start, end) of its value's text, between the quotes.
        attributes_end: the offset after its last attribute (where one can be added);
        end: the offset after its closing ">" (where a child can be inserted);
        empty: whether it closes itself ("<origin/>").
    """

    name: str
    parent: int | None
    values: dict[str, tuple[int, int]]
    attributes_end: int = -1
    end: int = -1
    empty: bool = False


def read_source(data: bytes, path: str) -> Source:
    """The text of a document's bytes, in an encoding that writes them back exactly.

    Raises:
        InputError: no encoding gives the bytes back (robodyn then cannot edit the file
            without changing bytes it was not asked to change).
    """
    mark, codec = next(((m, c) for m, c in _MARKS if data.startswith(m)), (b"", "utf-8"))
    body = data[len(mark):]
    declared = _DECLARED.match(body)
    for candidate in (codec, declared.group(1).decode() if declared else None):
        if candidate is None:
            continue
        try:
            text = body.decode(candidate)
            if text.encode(candidate) == body:
                return Source(text, candidate, mark)
        except (LookupError, UnicodeError):
            continue
    raise InputError(f"{path}: robodyn cannot write this file's encoding back byte for byte",
                     "save it as UTF-8")


def scan_tags(text: str) -> list[Tag]:
    """Every start tag of a well-formed document, in document order.

    Comments, CDATA, processing instructions and declarations are skipped, so their
    text is never taken for elements.
    """
    tags: list[Tag] = []
    open_tags: list[int] = []
    for token in _TOKEN.finditer(text):
        if token.group(1) is None:
            if token.group().startswith("</") and open_tags:
                open_tags.pop()
            continue
        values = {}
        offset = token.start(2)
        for attribute in _ATTRIBUTE.finditer(token.group(2)):
            group = 2 if attribute.group(2) is not None else 3
            values[attribute.group(1)] = (offset + attribute.start(group),
                                          offset + attribute.end(group))
        tags.append(Tag(token.group(1), open_tags[-1] if open_tags else None, values,
                        token.end(2), token.end(), bool(token.group(3))))
        if not token.group(3):
            open_tags.append(len(tags) - 1)
    return tags


class Document:
    """A document's text with its start tags and an index of each element's children."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.tags = scan_tags(text)
        self._children: dict[tuple[int | None, str], list[int]] = {}
        for index, tag in enumerate(self.tags):
            self._children.setdefault((tag.parent, tag.name), []).append(index)

    def child(self, parent: int | None, name: str, named: str | None = None) -> int | None:
        """The first element `name` directly inside element `parent` (None: the root's
        level), with attribute name="`named`" when given; None when there is none."""
        for index in self._children.get((parent, name), []):
            if named is None or _read_as(self.value(index, "name")) == named:
                return index
        return None

    def value(self, index: int, attribute: str) -> str | None:
        """The raw text of an attribute's value, or None when the element has none."""
        span = self.tags[index].values.get(attribute)
        return None if span is None else self.text[span[0]:span[1]]


def _read_as(raw: str | None) -> str | None:
    """An attribute's raw text as an XML parser reads it: tabs and line breaks become
    spaces, then the references (&amp;, &#233;) are replaced. The document has no
    entity declarations (`description.load` refuses them), so these are all there are."""
    if raw is None:
        return None
    return _REFERENCE.sub(_referred, re.sub(r"\r\n|[\t\n\r]", " ", raw))


def _referred(reference: re.Match[str]) -> str:
    name = reference.group(1)
    if name.startswith("#"):
        return chr(int(name[2:], 16) if name[1] in "xX" else int(name[1:]))
    return _PREDEFINED[name]


def line_of(text: str, offset: int) -> int:
    """The line number (from 1) of a character offset."""
    return text.count("\n", 0, offset) + 1


def replace_spans(text: str, edits: Iterable[tuple[tuple[int, int], str]]) -> str:
    """`text` with each (start, end) span replaced by its new text; spans must not overlap."""
    pieces, position = [], 0
    for (start, end), new in sorted(edits):
        if start < position:
            raise ValueError("overlapping edits")
        pieces += [text[position:start], new]
        position = end
    return "".join(pieces) + text[position:]


def significant_digits(number: str) -> int:
    """How many significant digits a written number has ("0.00895833" → 6)."""
    mantissa = re.split("[eE]", number.strip())[0].lstrip("+-").replace(".", "")
    return max(len(mantissa.lstrip("0")), 1)


def shift_decimal(number: str, exponent: int) -> str:
    """A written number times 10**exponent, exactly, in the same notation where it can be.

    ("2300", -3) → "2.3"; ("0.05", -3) → "0.00005"; ("1.2e-03", -6) → "1.2e-09".
    """
    core = number.strip()
    value = Decimal(core).scaleb(exponent).normalize()
    return _written(value, scientific="e" in core.lower())


def written(value: float, like: str) -> str:
    """A computed value in the notation of the number it replaces, with as many
    significant digits (at least 6, at most 17) and URDF's number grammar."""
    digits = min(max(significant_digits(like), 6), 17)
    rounded = Decimal(f"{value:.{digits}g}").normalize()
    return _written(rounded, scientific="e" in like.lower())


def _written(value: Decimal, scientific: bool) -> str:
    """Plain decimals, or C's %e style (1.5e-07) when asked or when plain would be long."""
    if value == 0:
        return "0"
    if (scientific and value.adjusted() != 0) or not -7 <= value.adjusted() < 16:
        mantissa, _, exponent = f"{value:e}".partition("e")
        return f"{mantissa}e{int(exponent):+03d}"
    return f"{value:f}"
