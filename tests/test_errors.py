"""robodyn.errors: messages that stay one line and name what is wrong, whatever a file's
names hold, and errors that survive the trip from a `check --jobs` worker."""

from __future__ import annotations

import pickle

import pytest

from robodyn.errors import (
    MAX_LISTED,
    InputError,
    NameNotFound,
    RobodynError,
    URDFError,
    chain,
    inline,
    listed,
    one_line,
    unsafe_characters,
    visible,
    where,
)

#: characters no output may carry raw, each with the escape it must become
RAW = {"\x1b": "\\x1b", "\x00": "\\x00", "\x7f": "\\x7f", "\x9b": "\\x9b",
       "\u2028": "\\u2028", "\u202e": "\\u202e", "\u2066": "\\u2066", "\u200b": "\\u200b",
       "\ufeff": "\\ufeff", "\u00ad": "\\xad", "\u2060": "\\u2060"}


@pytest.mark.parametrize(("raw", "escaped"), sorted(RAW.items()))
def test_every_unsafe_character_is_escaped_in_every_form(raw, escaped):
    """A control, a C1, a line separator, a bidi mark or an invisible character: escaped
    by `inline`, `one_line` and `visible` (in JSON as \\uXXXX), listed by
    `unsafe_characters`."""
    text = f"el{raw}bow"
    assert inline(text) == f"el{escaped}bow" == one_line(text)
    assert visible(text) == f"el{escaped}bow"
    assert visible(text, json=True) == f"el\\u{ord(raw):04x}bow"
    assert unsafe_characters(text) == [raw]


def test_what_scripts_need_is_kept():
    """Accents, Greek, CJK, the zero-width joiners of scripts and emoji: unchanged; tab and
    newline are kept by `visible` (a document's own) and escaped by `inline` (one line)."""
    for text in ("coude é τ 肘", "\u0915\u094d\u200d\u0937", "a\u200cb", "👩\u200d🔧"):
        assert inline(text) == text == visible(text) == one_line(text)
        assert unsafe_characters(text) == []
    assert visible("a\tb\nc") == "a\tb\nc" and inline("a\tb\nc") == "a\\tb\\nc"


def test_a_long_value_is_cut_and_says_how_much():
    """`one_line` shows at most `limit` characters, then how many more there were."""
    assert one_line("x" * 10, limit=4) == "xxxx… (6 more characters)"
    assert one_line("short", limit=5) == "short"


def test_a_long_list_is_cut_and_says_how_many():
    """`listed` names at most MAX_LISTED items, then '… and N more', each one line."""
    names = [f"j{i}" for i in range(MAX_LISTED + 3)]
    assert listed(names).endswith(f"j{MAX_LISTED - 1} … and 3 more")
    assert listed(["a\nb", "c"]) == "a\\nb, c"


def test_a_missing_name_suggests_the_closest_and_lists_the_rest():
    error = NameNotFound("--frame", "frame", "tool1", ["tool0", "base_link"])
    assert error.message == "--frame: no frame named 'tool1'"
    assert error.hint == "did you mean 'tool0'? the names are tool0, base_link"
    assert str(error) == f"{error.message} (hint: {error.hint})"
    assert isinstance(error, InputError)


@pytest.mark.parametrize("error", [
    RobodynError("bad", "fix it"), InputError("a.urdf: bad"),
    URDFError("a.urdf", 7, "mass -1 kg", "make it positive", rule="I001", subject="arm",
              calls=(("m.xacro", 3, "link"),)),
    NameNotFound("--q", "joint", "elbo", ["elbow"])])
def test_errors_pickle_with_their_attributes(error):
    """A worker process's error arrives whole: type, message, hint and its own fields."""
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error) and str(back) == str(error)
    assert back.__dict__ == error.__dict__


def test_where_and_chain_name_the_place():
    assert where("robot.urdf", 12) == "robot.urdf:12"
    assert where("robot.urdf.xacro", 12, "common.xacro") == "common.xacro:12"
    assert where("robot.urdf.xacro", 40, line_kind="xacro-expansion") == \
        "robot.urdf.xacro (line 40 of its xacro expansion)"
    assert where("robot.urdf", None) == "robot.urdf"
    calls = (("a.xacro", 3, "leg"), ("b.xacro", 9, "robot"), ("c.xacro", 1, "top"))
    assert chain(calls) == (" (in macro 'leg' called at a.xacro:3) (in macro 'robot' "
                            "called at b.xacro:9) (… 1 more)")


def test_a_urdf_error_names_file_line_and_macro():
    error = URDFError("robot.urdf.xacro", 12, "mass -1", file="arm.xacro",
                      line_kind="xacro-source", calls=(("robot.urdf.xacro", 40, "arm"),))
    assert error.message == ("arm.xacro:12: mass -1 (in macro 'arm' called at "
                             "robot.urdf.xacro:40)")
    assert error.detail == "mass -1" and error.rule == "S004" and error.fatal


def test_name_not_found_of_a_name_that_is_not_text():
    """A name given as a number (the API's frame=3, payload_frame=5) is reported as the
    text it shows as, with the names that exist, not a TypeError from difflib."""
    import robodyn

    error = NameNotFound("--frame", "frame", 3, ["tool0", "base"])  # type: ignore[arg-type]
    assert str(error) == "--frame: no frame named '3' (hint: the names are tool0, base)"
    with pytest.raises(NameNotFound, match=r"^--frame: no frame named '3'"):
        robodyn.load("ir6").wrench(q=[0] * 6, frame=3, force="0 0 1")  # type: ignore[arg-type]
    with pytest.raises(NameNotFound, match=r"^--payload-frame: no frame named '5'"):
        robodyn.load("ir6", payload=1, payload_frame=5)  # type: ignore[arg-type]
