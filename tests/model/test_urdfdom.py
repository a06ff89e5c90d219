"""model/urdfdom.py: what C code inside Pinocchio writes to file descriptor 2 is captured
(and fd 2 given back, whatever happens), and urdfdom's lines become one message; against
Pinocchio's own urdfdom and writes made with os.write."""

from __future__ import annotations

import os

import pinocchio as pin
import pytest

from robodyn.model import urdfdom
from robodyn.model.urdfdom import _urdfdom_words, captured_stderr

#: a revolute joint whose <limit> has no effort: urdfdom refuses it in three lines
NO_EFFORT = ('<robot name="r"><link name="a"/><link name="b"/>'
             '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
             '<limit lower="0" upper="1" velocity="1"/></joint></robot>')


def test_pinocchios_urdfdom_errors_are_captured_and_reworded(capfd):
    """urdfdom's complaint about a <limit> without effort, written by C++ inside
    Pinocchio, is held (nothing reaches fd 2) and becomes one line: each 'Error:' line's
    words, without the prefix and the C++ source locations, joined with '; '."""
    with captured_stderr() as said, pytest.raises(ValueError):
        pin.buildModelFromXML(NO_EFFORT)
    raw = said.read()
    assert capfd.readouterr().err == ""
    assert "limit has no effort" in raw and ".cpp" in raw
    words = _urdfdom_words(raw)
    parts = words.split("; ")
    assert len(parts) == raw.count("Error:") > 1
    assert parts[0] == "joint [j]: limit has no effort"
    assert "Error" not in words and ".cpp" not in words and "at line" not in words


def test_words_of_several_lines():
    """Several messages, blank lines and a location on the message's own line: the
    messages alone, in order, joined with '; '."""
    text = ("\nError:   first problem at line 12 in /src/model.cpp\n\n"
            "Error: second problem\n"
            "         at line 3 in /src/joint.cpp\n"
            "   a line without the prefix  \n")
    assert _urdfdom_words(text) == "first problem; second problem; a line without the prefix"
    assert _urdfdom_words("") == ""


def test_fd_2_is_given_back_after_the_block(capfd):
    """A write to fd 2 inside the block is captured; one after it reaches fd 2 again."""
    with captured_stderr() as said:
        os.write(2, b"inside\n")
    os.write(2, b"after\n")
    assert said.read() == "inside\n"
    assert capfd.readouterr().err == "after\n"


def test_fd_2_is_given_back_when_the_block_raises(capfd):
    """An exception inside the block still restores fd 2, and what was written before it
    is still read."""
    with pytest.raises(RuntimeError), captured_stderr() as said:
        os.write(2, b"before the failure\n")
        raise RuntimeError("boom")
    os.write(2, b"visible\n")
    assert said.read() == "before the failure\n"
    assert capfd.readouterr().err == "visible\n"


def test_nested_captures_keep_their_own_text(capfd):
    """A capture inside a capture: each holds what was written while it was innermost."""
    with captured_stderr() as outer:
        os.write(2, b"outer 1\n")
        with captured_stderr() as inner:
            os.write(2, b"inner\n")
        os.write(2, b"outer 2\n")
    assert inner.read() == "inner\n"
    assert outer.read() == "outer 1\nouter 2\n"
    assert capfd.readouterr().err == ""


def test_a_large_write_does_not_block_and_is_cut(capfd):
    """A megabyte written to fd 2 (more than a pipe holds) completes; the first 64 KiB
    are kept, undecodable bytes replaced."""
    with captured_stderr() as said:
        os.write(2, b"\xff" + b"x" * (1 << 20))
    text = said.read()
    assert len(text) == 65536 and text[0] == "\ufffd" and set(text[1:]) == {"x"}
    assert capfd.readouterr().err == ""


def test_a_temporary_file_serves_without_memfd(monkeypatch, capfd):
    """Where os.memfd_create is missing (not Linux), a temporary file holds the text."""
    monkeypatch.delattr(urdfdom.os, "memfd_create")
    with captured_stderr() as said:
        os.write(2, b"held in a temporary file\n")
    assert said.read() == "held in a temporary file\n"
    assert capfd.readouterr().err == ""
