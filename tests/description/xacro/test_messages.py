"""xacro's exceptions as one located line: the innermost useful message of stock xacro's
own exception chains (built here as xacro builds them), and the place and macro calls a
failure is reported at."""

from __future__ import annotations

import errno
import os
from pathlib import Path
from xml.dom import minidom

import pytest
import xacro
import xacro.substitution_args as substitution

from robodyn.description.packages import ResolveError
from robodyn.description.xacro.failures import Refused
from robodyn.description.xacro.guard import UnsafeExpression
from robodyn.description.xacro.messages import describe, message

#: the suffix xacro's eval_text adds to what an expression raised
SUFFIX = os.linesep + "when evaluating expression 'd['x']'"


def test_an_undefined_argument_says_how_to_give_it():
    """xacro's ArgException becomes the argument's name and both ways to define it."""
    exc = xacro.XacroException("Undefined substitution argument",
                               exc=substitution.ArgException("robot_name"))
    assert message(exc) == (
        "undefined xacro argument 'robot_name' (hint: declare <xacro:arg name=\"robot_name\" "
        "default=…/> or pass --xacro-arg robot_name:=VALUE)")


@pytest.mark.parametrize("cause", [Refused("reading /etc/passwd refused"),
                                   UnsafeExpression("'Lambda' is not allowed in expressions"),
                                   ResolveError("package 'arm' not found"),
                                   substitution.SubstitutionException("bad $(find)")])
def test_the_sandboxes_refusals_are_kept_with_xacros_suffix_on_one_line(cause):
    """A refusal, guard error, unresolved package or substitution error is its own text,
    then xacro's suffix on the same line; raised bare it is its text alone."""
    wrapped = xacro.XacroException(exc=cause, suffix=SUFFIX)
    assert message(wrapped) == f"{cause} when evaluating expression 'd['x']'"
    assert message(cause) == str(cause)


def test_an_unreadable_include_names_the_file():
    """An OSError (wrapped as xacro's parse does, or bare) is 'cannot include FILE:
    REASON'; a package:// path in an include gets the $(find) hint."""
    missing = FileNotFoundError(errno.ENOENT, "No such file or directory", "/pkg/leg.xacro")
    wrapped = xacro.XacroException(f"{missing.strerror}: {missing.filename}", exc=missing)
    assert message(wrapped) == "cannot include /pkg/leg.xacro: No such file or directory"
    assert message(missing) == message(wrapped)
    uri = FileNotFoundError(errno.ENOENT, "No such file or directory", "package://arm/a.xacro")
    assert message(uri).endswith("(hint: xacro:include takes a file path; write "
                                 "$(find pkg)/… instead of package://pkg/…)")


def test_undefined_names_memory_and_recursion():
    """A NameError in an expression is an undefined property (suffix kept); memory and
    recursion failures say what usually causes them."""
    name = xacro.XacroException(exc=NameError("name 'mass' is not defined"), suffix=SUFFIX)
    assert message(name) == ("undefined property or name: name 'mass' is not defined when "
                             "evaluating expression 'd['x']'")
    assert message(MemoryError()) == "out of memory (a huge string or list?)"
    assert message(RecursionError("maximum recursion depth exceeded")) == (
        "recursion too deep (a macro or include that calls itself?)")


def test_an_expression_error_names_its_type():
    """What an expression raised with no text of xacro's own (a KeyError, a division by
    zero, as eval_text wraps them) names its type: "'x'" alone says nothing."""
    key = xacro.XacroException(exc=KeyError("x"), suffix=SUFFIX)
    assert message(key) == "KeyError: 'x' when evaluating expression 'd['x']'"
    zero = xacro.XacroException(exc=ZeroDivisionError("division by zero"), suffix=SUFFIX)
    assert message(zero).startswith("ZeroDivisionError: division by zero when evaluating")


def test_xacros_own_messages_are_one_line():
    """A xacro message with its own text (and a multi-line one) is kept, joined into one
    line; an exception without text is its type's name."""
    assert message(xacro.XacroException("unknown macro name: xacro:leg")) == (
        "unknown macro name: xacro:leg")
    assert message(xacro.XacroException("circular variable definition: a\n"
                                         "  Consider disabling lazy evaluation")) == (
        "circular variable definition: a Consider disabling lazy evaluation")
    assert message(ValueError()) == "ValueError"


def _element(source: tuple[str, int] | None, calls: tuple = ()):  # type: ignore[no-untyped-def]
    """A minidom element as the sandbox's parser leaves it: its (file, line) and the macro
    calls that produced it."""
    element = minidom.parseString("<link/>").documentElement
    if source is not None:
        element._rd_src = source
    if calls:
        element._rd_calls = calls
    return element


def test_describe_locates_at_the_element_with_its_calls():
    """The failure is at the element's file and line; its calls are the element's own
    (innermost first), then the active ones innermost first."""
    node = _element(("parts.xacro", 5), (("robot.xacro", 9, "leg"),))
    active = [("robot.xacro", 30, "body"), ("robot.xacro", 31, "arm")]
    failure = describe(xacro.XacroException("unknown macro name: xacro:foot"), node, active,
                       Path("/r/robot.xacro"))
    assert (failure.file, failure.line) == ("parts.xacro", 5)
    assert failure.calls == [("robot.xacro", 9, "leg"), ("robot.xacro", 31, "arm"),
                             ("robot.xacro", 30, "body")]
    assert failure.message == "unknown macro name: xacro:foot"


def test_describe_without_a_place_is_the_top_file():
    """No element, or one with no recorded line: the top file, no line; a failure at a
    macro call itself does not list that call."""
    top = Path("/r/robot.xacro")
    failure = describe(MemoryError(), None, [("robot.xacro", 4, "leg")], top)
    assert (failure.file, failure.line, failure.calls) == (str(top), None,
                                                           [("robot.xacro", 4, "leg")])
    assert describe(MemoryError(), _element(None), [], top).file == str(top)
    at_call = describe(MemoryError(), _element(("robot.xacro", 4)),
                       [("robot.xacro", 2, "body"), ("robot.xacro", 4, "leg")], top)
    assert at_call.calls == [("robot.xacro", 2, "body")]
