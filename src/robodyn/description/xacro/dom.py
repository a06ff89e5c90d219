"""minidom helpers of the xacro sandbox: a linear `replace_node`, provenance of macro
output, document-order traversal."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from xml.dom.minidom import Document, Element, Node


def linear_replace_node(node: Any, by: Any, content_only: bool = False) -> None:
    """xacro.xmlutils.replace_node in O(siblings + moved): the same result, spliced at once.

    `node` and `by` are minidom nodes (or a list of them): typed Any, as minidom's stubs
    type each parent's children by its kind, and the splice moves any of them."""
    parent = node.parentNode
    moved = []
    for doc in ([] if by is None else by if isinstance(by, list) else [by]):
        if content_only:
            moved.extend(doc.childNodes)
            doc.childNodes[:] = []
        else:
            if doc.parentNode is not None:
                doc.parentNode.removeChild(doc)
            moved.append(doc)
    siblings = parent.childNodes
    i = siblings.index(node)
    siblings[i:i + 1] = moved
    node.parentNode = node.previousSibling = node.nextSibling = None
    previous = siblings[i - 1] if i > 0 else None
    for kid in moved:
        kid.parentNode, kid.previousSibling = parent, previous
        if previous is not None:
            previous.nextSibling = kid
        previous = kid
    following = siblings[i + len(moved)] if i + len(moved) < len(siblings) else None
    if previous is not None:
        previous.nextSibling = following
    if following is not None:
        following.previousSibling = previous


def add_call(node: Node, call: tuple[str, int, str]) -> None:
    """Append a macro call site (file, line, macro) to an element and everything in it."""
    if node.nodeType == node.ELEMENT_NODE:
        node._rd_calls = (*getattr(node, "_rd_calls", ()), call)  # type: ignore[attr-defined]
        for child in node.childNodes:
            add_call(child, call)


def stringify_attributes(document: Document) -> None:
    """Every attribute value as text, as xacro ≥ 2.2 writes `<xacro:attribute value="${2 * 3}">`
    ("6"); xacro 2.0–2.1 leave the number, which minidom cannot write. One result across
    the versions pyproject allows."""
    for element in elements(document):
        for name, value in list(element.attributes.items()):
            if not isinstance(value, str):
                element.setAttribute(name, str(value))


def elements(node: Node) -> Iterator[Element]:
    """Every element below a node, in document order."""
    for child in node.childNodes:
        if child.nodeType == child.ELEMENT_NODE:
            yield child
            yield from elements(child)
