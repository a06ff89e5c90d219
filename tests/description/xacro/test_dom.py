"""The sandbox's minidom helpers: the linear replace_node gives stock xacro's document and
consistent sibling links in every case, macro calls reach every element below, document
order is minidom's own, attribute values become text."""

from __future__ import annotations

from xml.dom import minidom

import pytest

from robodyn.description.xacro.dom import (
    add_call,
    elements,
    linear_replace_node,
    stringify_attributes,
)

DOCUMENT = ("<robot><a/>text<b><x/>tail</b><c/><spare><p/>one<q/></spare>"
            "<box><m/>two<n/></box></robot>")


def _links_hold(node) -> None:  # type: ignore[no-untyped-def]
    """Every node's parent and sibling pointers agree with its parent's childNodes."""
    kids = node.childNodes
    for k, kid in enumerate(kids):
        assert kid.parentNode is node
        assert kid.previousSibling is (kids[k - 1] if k else None)
        assert kid.nextSibling is (kids[k + 1] if k + 1 < len(kids) else None)
        _links_hold(kid)


def _find(document, tag: str):  # type: ignore[no-untyped-def]
    return document.getElementsByTagName(tag)[0]


#: (the node replaced, what replaces it: tags or None, content_only)
CASES = [("a", ["spare"], False), ("b", ["spare"], False), ("box", ["spare"], False),
         ("c", ["spare", "p"], False), ("b", None, False), ("a", None, False),
         ("b", ["box"], True), ("c", ["spare", "box"], True), ("x", ["q"], False)]


@pytest.mark.parametrize("target, by, content_only", CASES)
def test_linear_replace_node_is_stock_xacros(target, by, content_only):
    """First, middle and last children replaced by one node, by several (moved from
    elsewhere in the document), by nothing, or by their content: the document is the one
    xacro.xmlutils.replace_node makes, and every sibling link is consistent."""
    from xacro.xmlutils import replace_node

    results = []
    for replace in (replace_node, linear_replace_node):
        document = minidom.parseString(DOCUMENT)
        node = _find(document, target)
        new = None if by is None else [_find(document, tag) for tag in by]
        replace(node, new[0] if new and len(new) == 1 and not content_only else new,
                content_only=content_only)
        _links_hold(document.documentElement)
        assert node.parentNode is None
        results.append(document.documentElement.toxml())
    assert results[0] == results[1]
    assert f"<{target}/>" not in results[1]


def test_add_call_reaches_every_element_below_in_call_order():
    """Each element of the subtree gets the call appended, the outer call last; the
    elements outside it and the text nodes get nothing."""
    document = minidom.parseString("<robot><link><visual/>text<inertial><mass/></inertial>"
                                   "</link><joint/></robot>")
    link = _find(document, "link")
    add_call(link, ("inner.xacro", 3, "leg"))
    add_call(link, ("robot.xacro", 12, "body"))
    inside = [link, *elements(link)]
    assert [e.tagName for e in inside] == ["link", "visual", "inertial", "mass"]
    for element in inside:
        assert element._rd_calls == (("inner.xacro", 3, "leg"), ("robot.xacro", 12, "body"))
    assert not hasattr(_find(document, "joint"), "_rd_calls")
    assert not hasattr(link.childNodes[1], "_rd_calls")  # the text node


def test_elements_are_in_document_order():
    """`elements` lists every element below a node as minidom's getElementsByTagName('*')
    does (document order), leaving out text and comments."""
    document = minidom.parseString(DOCUMENT.replace("text", "<!-- c -->text"))
    assert list(elements(document)) == list(document.getElementsByTagName("*"))
    assert [e.tagName for e in elements(_find(document, "spare"))] == ["p", "q"]


def test_stringify_attributes_makes_every_value_text():
    """Numbers left by old xacro on nested elements become their str(); text stays."""
    document = minidom.parseString("<robot><link name='a'><inertial/></link></robot>")
    inertial = _find(document, "inertial")
    inertial.setAttribute("mass", 1.5)
    inertial.setAttribute("count", 3)
    stringify_attributes(document)
    assert inertial.getAttribute("mass") == "1.5" and inertial.getAttribute("count") == "3"
    assert _find(document, "link").getAttribute("name") == "a"
    assert '<inertial count="3" mass="1.5"/>' in document.toxml()
