"""The child side's failure types: a located failure keeps its place, message and calls
(its own list each); a refusal is a distinct kind, never a located failure."""

from __future__ import annotations

from robodyn.description.xacro.failures import Refused, XacroFailure


def test_a_failure_keeps_where_it_happened():
    """File, line, message and the calls (innermost first) are kept as given; str() is the
    message alone, one line."""
    calls = [("leg.xacro", 4, "leg"), ("robot.xacro", 20, "body")]
    failure = XacroFailure("robot.xacro", 7, "undefined property or name: x", calls)
    assert (failure.file, failure.line, failure.message) == (
        "robot.xacro", 7, "undefined property or name: x")
    assert failure.calls == calls
    assert str(failure) == "undefined property or name: x"


def test_failures_without_calls_do_not_share_a_list():
    """Without calls a failure has an empty list of its own: appending to one leaves
    another's empty; an unknown place is (None, None)."""
    first, second = XacroFailure(None, None, "a"), XacroFailure(None, None, "b")
    first.calls.append(("f", 1, "m"))
    assert second.calls == [] and (second.file, second.line) == (None, None)


def test_a_refusal_is_not_a_located_failure():
    """Refused and XacroFailure are separate Exception kinds; a refusal is no OSError,
    which is what xacro's `optional="true"` include swallows."""
    refusal = Refused("reading /etc/passwd refused")
    assert not isinstance(refusal, XacroFailure | OSError)
    assert not issubclass(XacroFailure, Refused)
    assert str(refusal) == "reading /etc/passwd refused"
