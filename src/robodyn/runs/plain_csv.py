"""Small CSV files of plain numbers, read and written without pyarrow, byte for byte as
pyarrow reads and writes them.

pyarrow costs ~30 ms to import: most of a 1,000-row run. A trajectory of plain decimal
numbers (what robodyn, numpy and spreadsheets write) is read here instead, and a short
τ(t) written here; anything else (quotes, blank lines, missing cells, nan, a large
file) goes to pyarrow, which reads it or says what is wrong. Both paths give the same
values and the same bytes: the tests hold this reader and writer against pyarrow's.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from pathlib import Path

import numpy as np

PLAIN_BYTES = 4 * 1024**2  # files up to this size are tried here
PLAIN_ROWS = 50_000  # τ(t) up to this many rows is written here
# A number both this reader and pyarrow read alike (a superset pyarrow also takes, such as
# "+1", "nan" or "1e5 ", is left to pyarrow).
_PLAIN = r"-?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
_ROW = re.compile(rf"{_PLAIN}(?:,{_PLAIN})*")
_NAME = re.compile(r'"([^"\r\n]*)"|([^",\r\n]*)')


class PlainTable:
    """A CSV file's columns as float64 arrays, in header order.

    Attributes:
        names: the header's column names.
        columns: name → values.
        num_rows: the number of data rows.
    """

    def __init__(self, names: list[str], columns: dict[str, np.ndarray], rows: int) -> None:
        self.names = names
        self.columns = columns
        self.num_rows = rows

    def column(self, name: str) -> np.ndarray:
        return self.columns[name]


def read_plain(path: str | Path) -> PlainTable | None:
    """The table of a small CSV file of plain numbers, or None when the file is larger
    than PLAIN_BYTES or holds anything but a header and rows of plain decimal numbers."""
    try:
        with open(path, "rb") as stream:
            data = stream.read(PLAIN_BYTES + 1)
    except OSError:
        return None
    if len(data) > PLAIN_BYTES or data.startswith(b"\xef\xbb\xbf"):
        return None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return None
    if "\r" in text:
        if "\r" in text.replace("\r\n", ""):
            return None  # old Mac line ends: pyarrow's
        text = text.replace("\r\n", "\n")
    lines = text.split("\n")
    if len(lines) < 2:
        return None  # no line end at all: pyarrow refuses a bare header, for one
    if lines[-1] == "":
        lines.pop()  # the last line's end
    names = _header(lines[0])
    if names is None or "" in names or len(set(names)) != len(names):
        return None
    width = len(names)
    values: list[list[str]] = []
    for line in lines[1:]:
        cells = line.split(",")
        if len(cells) != width or not _ROW.fullmatch(line):
            return None  # a blank line, a missing cell, a word: pyarrow's to read or refuse
        values.append(cells)
    rows = len(values)
    table = np.array(values, dtype=float).reshape(rows, width) if rows else np.empty((0, width))
    return PlainTable(names, {name: table[:, i].copy() for i, name in enumerate(names)}, rows)


def _header(line: str) -> list[str] | None:
    """The names of a header line (each bare, or quoted without quotes inside), or None."""
    names, position = [], 0
    while True:
        match = _NAME.match(line, position)
        assert match is not None  # the bare alternative matches the empty string
        names.append(match.group(1) if match.group(1) is not None else match.group(2))
        position = match.end()
        if position == len(line):
            return names
        if line[position] != ",":
            return None
        position += 1


def arrow_number(value: float) -> str:
    """A float64 as pyarrow's CSV writer writes it: the shortest digits that read back
    exactly, in plain notation for decimal exponents −6 to 9 ("0.000001", "1234567890"),
    else as "1.5e-7", "1e+10"; "0", "-0", "inf", "-inf", "nan"."""
    if value != value:
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    text = repr(value)
    sign = "-" if text.startswith("-") else ""
    text = text.lstrip("-")
    if value == 0:
        return sign + "0"
    if "e" in text:
        mantissa, _, power = text.partition("e")
        digits, exponent = mantissa.replace(".", ""), int(power)
    else:
        whole, _, fraction = text.partition(".")
        if whole != "0":
            digits, exponent = whole + fraction, len(whole) - 1
        else:
            significant = fraction.lstrip("0")
            digits, exponent = significant, len(significant) - len(fraction) - 1
    digits = digits.rstrip("0") or "0"
    if -6 <= exponent <= 9:
        if exponent < 0:
            return f"{sign}0.{'0' * (-exponent - 1)}{digits}"
        if len(digits) <= exponent + 1:
            return sign + digits + "0" * (exponent + 1 - len(digits))
        return f"{sign}{digits[:exponent + 1]}.{digits[exponent + 1:]}"
    mantissa = digits[0] + (f".{digits[1:]}" if len(digits) > 1 else "")
    return f"{sign}{mantissa}e{'+' if exponent > 0 else '-'}{abs(exponent)}"


def plain_names(names: Iterable[str]) -> bool:
    """Whether pyarrow would write these column names as `"name"` (no quote to escape)."""
    return all('"' not in name for name in names)


class PlainWriter:
    """Writes rows to a binary stream as pyarrow's CSV writer does: a quoted header, then
    `arrow_number` cells, "\\n" line ends."""

    def __init__(self, stream: object, names: list[str]) -> None:
        self._stream = stream
        stream.write((",".join(f'"{name}"' for name in names) + "\n").encode())  # type: ignore[attr-defined]

    def write(self, columns: list[np.ndarray]) -> None:
        rows = zip(*(column.tolist() for column in columns), strict=True)
        text = "".join(",".join(map(arrow_number, row)) + "\n" for row in rows)
        self._stream.write(text.encode())  # type: ignore[attr-defined]
