"""Hidden characters in a value a user typed: controls, format characters (a bidi
override U+202E, a zero-width space), line and paragraph separators, lone surrogates.

Imported only when a value has a character that is not printable: unicodedata's tables
cost start-up time, and a plain value never needs them (`vectors.parse_items`).
"""

import unicodedata

from robodyn.errors import InputError, visible

_HIDDEN = ("Cc", "Cf", "Cs", "Zl", "Zp")  # controls, format, lone surrogates, separators


def refuse_hidden(text: str, option: str) -> None:
    """Refuse a control or format character (Unicode Cc, Cf: a bidi override U+202E, a
    zero-width space, NUL, …), a line or paragraph separator or a lone surrogate: it hides
    or reorders what the value shows ("1 \u202e deg" reads as 1 rad). Tab, newline and
    carriage return are separators."""
    for index, character in enumerate(text):
        if character not in "\t\n\r" and unicodedata.category(character) in _HIDDEN:
            raise InputError(
                f"{option}: the invisible character '{escaped(character)}' at position "
                f"{index + 1} of '{escaped(text)}'",
                "retype the value: it may have been pasted with a hidden control or "
                "direction mark")


def escaped(text: str) -> str:
    """`visible(text)` with every other hidden character (U+200B, U+FEFF, a lone
    surrogate) escaped too, as `\\u200b`."""
    return visible("".join(
        character.encode("unicode_escape", "backslashreplace").decode("ascii")
        if unicodedata.category(character) in _HIDDEN and character not in "\t\n\r"
        else character for character in text))
