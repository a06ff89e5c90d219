"""Reading URDF bytes safely into an lxml tree.

Untrusted URDFs are normal in CI. The text is decoded first (UTF-8, a byte-order mark,
or the encoding its XML declaration names), and a document with any DTD, entity,
XInclude or processing instruction is refused before an XML parser sees it: a URDF
needs none of them, and a DTD's attribute defaults would make lxml and urdfdom read
different robots from one file. The parser then resolves nothing and fetches nothing.
"""

from __future__ import annotations

import codecs
import re
from pathlib import Path

from lxml import etree

from robodyn.errors import InputError, URDFError
from robodyn.files import read_input

MAX_BYTES = 64 * 1024 * 1024
_DECLARATION = r"""\A(\s*<\?xml\b[^>]*?)\s+encoding\s*=\s*(["'])([A-Za-z0-9._-]+)\2"""
_REFUSED = ("<!DOCTYPE", "<!ENTITY", "<!ATTLIST", "<!ELEMENT", "<!NOTATION")
XINCLUDE = "{http://www.w3.org/2001/XInclude}"
#: an XML declaration at the start of the text, after any blank lines
_LEADING_DECLARATION = re.compile(r"\A(\s*)(<\?xml\b[^>]*?\?>)")
#: a further declaration right after it (urdfdom's tinyxml2 reads any number of them)
_NEXT_DECLARATION = re.compile(r"\s*(<\?xml\b[^>]*?\?>)")
_VERSION = re.compile(r"""\bversion\s*=\s*(["'])([^"']*)\1""")
_STANDALONE = re.compile(r"""\bstandalone\s*=\s*(["'])([^"']*)\1""")
#: the attributes XML 1.0 allows in a declaration (its encoding is dropped once decoded)
_REGULAR = re.compile(r"""<\?xml\s+version\s*=\s*(["'])[^"']*\1"""
                      r"""(?:\s+standalone\s*=\s*(["'])[^"']*\2)?\s*\?>""")
#: the first bytes of "<?" in UTF-16 and UTF-32 without a byte-order mark (XML 1.0 F.1)
_UNMARKED = ((b"<\x00\x00\x00", "utf-32-le"), (b"\x00\x00\x00<", "utf-32-be"),
             (b"<\x00?\x00", "utf-16-le"), (b"\x00<\x00?", "utf-16-be"))


def read_bytes(path: Path) -> bytes:
    """Read a URDF file (see `files.read_input`), problems as rule S001 of check."""
    try:
        return read_input(path, "URDF", MAX_BYTES)
    except InputError as exc:
        raise URDFError(str(path), None, exc.message.split(": ", 1)[-1], exc.hint,
                        rule="S001") from exc


def decode(data: bytes, path: str) -> str:
    """The document's text, without an encoding declaration (it is now a str).

    A byte-order mark wins; else UTF-16 or UTF-32 without one, known by how "<?" starts
    the file (XML 1.0 appendix F; these bytes are valid UTF-8 with NULs between, which
    urdfdom cannot read); else UTF-8; else the encoding the XML declaration names. Each is
    transcoded: the description and Pinocchio both get the decoded text.
    """
    for mark, codec in ((codecs.BOM_UTF8, "utf-8-sig"), (codecs.BOM_UTF32_LE, "utf-32"),
                        (codecs.BOM_UTF32_BE, "utf-32"), (codecs.BOM_UTF16_LE, "utf-16"),
                        (codecs.BOM_UTF16_BE, "utf-16")):
        if data.startswith(mark):
            return _without_declared_encoding(_decode_as(data, codec, path))
    for start, codec in _UNMARKED:
        if data.startswith(start):
            return _without_declared_encoding(_decode_as(data, codec, path))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        head = data[:200].replace(b"\x00", b"").decode("ascii", "replace")
        declared = re.match(_DECLARATION, head)
        if declared is None:
            raise URDFError(path, None, f"not UTF-8 text (byte {exc.start})", rule="S001",
                            hint="save the file as UTF-8, or declare its encoding") from exc
        text = _decode_as(data, declared.group(3), path)
    return _without_declared_encoding(text)


def _decode_as(data: bytes, encoding: str, path: str) -> str:
    try:
        return data.decode(encoding)
    except (LookupError, UnicodeDecodeError) as exc:
        raise URDFError(path, 1, f"neither UTF-8 nor its declared encoding {encoding}",
                        rule="S001") from exc


def _without_declared_encoding(text: str) -> str:
    """Drop `encoding="…"` from the XML declaration: the text is decoded already."""
    end = text.find(">")
    if "encoding" not in (text if end < 0 else text[:end]):  # the declaration ends at '>'
        return text
    return re.sub(_DECLARATION, r"\1", text, count=1)


def declaration_problem(text: str, path: str) -> URDFError | None:
    """S014 (a warning): an XML declaration lxml refuses but urdfdom and Pinocchio read,
    after blank lines, with a version other than 1.x, a standalone other than yes or no,
    an attribute XML does not define, or a second one; None for a regular one."""
    found = _declaration_slips(text)
    if found is None:
        return None
    line, slips, _ = found
    return URDFError(path, line, f"the XML declaration {' and '.join(slips)}: XML parsers "
                     "refuse it, urdfdom and Pinocchio read the file, and so does robodyn "
                     "(as XML 1.0)",
                     'start the file with one <?xml version="1.0"?>', rule="S014", fatal=False)


def _declaration_slips(text: str) -> tuple[int, list[str], list[tuple[int, int]]] | None:
    """The line of a leading XML declaration, what is irregular about it, and the spans
    of the declarations to blank out (it and those right after it); None when regular."""
    match = _LEADING_DECLARATION.match(text)
    if match is None:
        return None
    slips = []
    if match.group(1):
        lines = match.group(1).count("\n")
        slips.append(f"comes after {lines} blank line{'' if lines == 1 else 's'}" if lines
                     else "comes after white space")
    declaration = match.group(2)
    version = _VERSION.search(declaration)
    if version is None or not re.fullmatch(r"1\.[0-9]+", version.group(2)):
        shown = "no version" if version is None else f'version="{version.group(2)}"'
        slips.append(f"has {shown}")
    standalone = _STANDALONE.search(declaration)
    if standalone is not None and standalone.group(2) not in ("yes", "no"):
        slips.append(f'has standalone="{standalone.group(2)}" (XML allows yes or no)')
    elif version is not None and not _REGULAR.fullmatch(declaration):
        slips.append("has attributes XML does not allow there (version, then standalone)")
    spans = [match.span(2)]
    while (more := _NEXT_DECLARATION.match(text, spans[-1][1])) is not None:
        spans.append(more.span(1))
    if len(spans) > 1:
        line = text.count("\n", 0, spans[1][0]) + 1
        slips.append(f"is followed by {len(spans) - 1} more (line {line})")
    return (match.group(1).count("\n") + 1, slips, spans) if slips else None


def _parsable(text: str) -> str:
    """The text with irregular leading declarations (see `declaration_problem`) blanked
    out, same lines and columns: the text is decoded already, so lxml needs none."""
    found = _declaration_slips(text)
    if found is None:
        return text
    pieces, at = [], 0
    for start, end in found[2]:
        pieces += [text[at:start], " " * (end - start)]
        at = end
    return "".join(pieces) + text[at:]


def parse_xml(text: str, path: str, *, comments: bool = False) -> etree._Element:
    """Parse URDF text into an lxml root element, safely (comments kept if asked).

    An XML declaration after blank lines or with version "0.0" (both in pybullet_data)
    is read as if absent, like urdfdom does; `declaration_problem` reports it.

    Raises:
        URDFError: a DTD, entity or XInclude (S003); malformed XML (S002); a root that
            is not <robot> (S004).
    """
    found = [(at, token) for token in _REFUSED if (at := text.find(token)) >= 0]
    if found:
        at, token = min(found)
        raise URDFError(
            path, text.count("\n", 0, at) + 1,
            f"the document contains {token}: DTDs, entities and XInclude are "
            "refused (a URDF needs none, and they can read files or change values)",
            f"remove the {token} …> declaration (refused even inside a comment)",
            rule="S003")
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             dtd_validation=False, huge_tree=False,
                             remove_comments=not comments, remove_pis=True)
    try:
        root = etree.fromstring(_parsable(text).encode("utf-8"), parser=parser)
    except etree.XMLSyntaxError as exc:
        message = " ".join((exc.msg or str(exc)).split())
        raise URDFError(path, exc.lineno, f"malformed XML: {message}", rule="S002") from exc
    except ValueError as exc:
        raise URDFError(path, None, f"malformed XML: {exc}", rule="S002") from exc
    if root is None:
        raise URDFError(path, None, "malformed XML: empty document", rule="S002")
    if root.tag != "robot":
        tag = root.tag if isinstance(root.tag, str) else "?"
        raise URDFError(path, root.sourceline, f"the root element is <{tag}>, not <robot>")
    for element in root.iter():
        if isinstance(element.tag, str) and element.tag.startswith(XINCLUDE):
            raise URDFError(path, element.sourceline, "the document uses XInclude, which "
                            "robodyn refuses (it reads other files)", rule="S003")
    return root
