"""values.hidden: a typed value with an invisible character is refused at its position."""

from __future__ import annotations

import pytest

from robodyn.errors import InputError
from robodyn.values.hidden import escaped, refuse_hidden


@pytest.mark.parametrize(("text", "character", "position"), [
    ("1 \u202e deg", "\\u202e", 3), ("0.5\u200b", "\\u200b", 4), ("\ufeff1", "\\ufeff", 1),
    ("1\x00", "\\x00", 2), ("1\u2028 2", "\\u2028", 2)])
def test_a_hidden_character_is_named_with_its_position(text, character, position):
    with pytest.raises(InputError) as caught:
        refuse_hidden(text, "--q")
    message = caught.value.message
    assert message.startswith(f"--q: the invisible character '{character}' at position "
                              f"{position} of '")
    assert message.isprintable() and "retype the value" in caught.value.hint


@pytest.mark.parametrize("text", ["1, 2 deg", "0.5\t1\n2\r", "τ 1", "α=0.5"])
def test_what_a_user_types_passes(text):
    refuse_hidden(text, "--q")


def test_escaped_shows_every_hidden_character():
    assert escaped("a\u200bb\ufeffc\u202e") == "a\\u200bb\\ufeffc\\u202e"
    assert escaped("plain τ") == "plain τ"
