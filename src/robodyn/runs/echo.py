"""The YAML that `ros2 topic echo` and `rostopic echo` print, read without a YAML library.

`ros2 topic echo /joint_states` prints each message with `yaml.dump` (block mappings in
field order, "indentless" block lists or, with --flow-style, flow lists `[a, b]`;
floats as `repr` with `.nan`, `.inf`, `1.0e-05`; strings quoted only when needed) and a
`---` line after it. This module reads exactly that layout, and simple hand-written
YAML of the same shapes (`elbow: 30 deg`), about 20× faster than PyYAML's pure-Python
loader; anything else (anchors, tags, `{…}` maps, multi-line scalars, YAML's bool and
null words) makes `document` return None, and a real YAML parser takes over.
"""

from __future__ import annotations

import math
import re
from typing import Any

_LINE = re.compile(r"^( *)(?:- (.*)|-$|([A-Za-z_][A-Za-z0-9_./-]*):(?: (.*))?)$")
_SPECIAL = {".nan": math.nan, ".NaN": math.nan, ".NAN": math.nan, "nan": math.nan,
            ".inf": math.inf, ".Inf": math.inf, "-.inf": -math.inf, "-.Inf": -math.inf}
_INTEGER_KEYS = {"sec", "nanosec", "secs", "nsecs", "seq"}
_ARRAY_KEYS = {"position", "velocity", "effort"}
_WORDS = {"yes", "no", "on", "off", "true", "false", "y", "n", "null", "~"}
_NUMBER = re.compile(r"[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?")


class _NotEcho(ValueError):
    """The text is not in the echo layout: let a YAML parser read it."""


def document(text: str) -> dict[str, Any] | None:
    """One YAML document in the echo layout as a dict, or None if it is not that layout."""
    lines = [line.rstrip() for line in text.splitlines()
             if line.strip() and not line.lstrip().startswith("#")]
    try:
        value, end = _mapping(lines, 0, 0)
    except (_NotEcho, IndexError):
        return None
    return value if end == len(lines) else None


def _scalar(text: str, key: str) -> Any:
    """A plain or quoted scalar, typed by the field it belongs to."""
    if len(text) >= 2 and text[0] == text[-1] == "'":
        return text[1:-1].replace("''", "'")
    if len(text) >= 2 and text[0] == text[-1] == '"' and "\\" not in text:
        return text[1:-1]
    if not text or text[0] in "{[&*!|>%@`#\"'" or " #" in text:
        raise _NotEcho(text)
    if key in _INTEGER_KEYS:
        try:
            return int(text)
        except ValueError as exc:
            raise _NotEcho(text) from exc
    if key in _ARRAY_KEYS and text == "...":
        return "..."  # ros2 topic echo truncated the array
    if text in _SPECIAL:
        return _SPECIAL[text]
    if re.fullmatch(r"[-+]?[0-9]+", text):
        return int(text)
    if _NUMBER.fullmatch(text):
        return float(text)
    if text.lower() in _WORDS:
        raise _NotEcho(text)  # YAML would read a bool or null: let it decide
    return text


def _items(lines: list[str], i: int, indent: int, key: str) -> tuple[list[Any], int]:
    """`- x` lines at one indentation."""
    items = []
    while i < len(lines):
        match = _LINE.match(lines[i])
        if match is None or len(match[1]) != indent or match[3] is not None:
            break
        if match[2] is None:
            raise _NotEcho(lines[i])  # a bare "-": a nested block
        items.append(_scalar(match[2].strip(), key))
        i += 1
    return items, i


def _flow(value: str, key: str) -> list[Any]:
    inner = value[1:-1].strip()
    if "[" in inner or "{" in inner or "]" in inner:
        raise _NotEcho(value)
    return [_scalar(x.strip(), key) for x in inner.split(",")] if inner else []


def _mapping(lines: list[str], i: int, indent: int) -> tuple[dict[str, Any], int]:
    """`key: value` lines at one indentation, with nested blocks."""
    out: dict[str, Any] = {}
    while i < len(lines):
        match = _LINE.match(lines[i])
        if match is None:
            raise _NotEcho(lines[i])
        if len(match[1]) < indent:
            break
        if len(match[1]) > indent or match[3] is None or match[3] in out:
            raise _NotEcho(lines[i])
        key, value = match[3], (match[4] or "").strip()
        i += 1
        if value:
            out[key] = (_flow(value, key) if value[0] == "[" and value[-1] == "]"
                        else _scalar(value, key))
            continue
        following = _LINE.match(lines[i]) if i < len(lines) else None
        if following is not None and following[3] is None and len(following[1]) >= indent:
            out[key], i = _items(lines, i, len(following[1]), key)
        elif following is not None and len(following[1]) > indent:
            out[key], i = _mapping(lines, i, len(following[1]))
        else:
            out[key] = None
    return out, i
