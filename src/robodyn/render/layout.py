"""What the table-like formats (terminal, Markdown) share: headings, cells, fact lines."""

from __future__ import annotations

from robodyn.results import Result, format_number


def headings(result: Result) -> list[str]:
    """'joint', each column's title with its unit when uniform, and 'unit' if any is not."""
    titles = ["joint"]
    for col in result.columns:
        kind = col.uniform_kind
        titles.append(col.title if kind is None or not kind.pretty
                      else f"{col.title} [{kind.pretty}]")
    return titles


def cells(result: Result) -> list[list[str]]:
    """One row per joint; a value whose column mixes units carries its own unit."""
    rows = []
    for i, name in enumerate(result.joints):
        row = [name]
        for col in result.columns:
            text = format_number(col.values[i])
            if col.uniform_kind is None and text != "—" and col.kinds[i].pretty:
                text = f"{text} {col.kinds[i].pretty}"
            row.append(text)
        rows.append(row)
    return rows


def _fact(value: object) -> str:
    """A fact for people: numbers trimmed, lists space-separated, dicts as key=value."""
    if isinstance(value, float):
        return format_number(value)
    if isinstance(value, list | tuple):
        return " ".join(_fact(v) for v in value)
    if isinstance(value, dict):
        return "; ".join(f"{k} {_fact(v)}" for k, v in value.items())
    return str(value)


def info_lines(result: Result) -> list[str]:
    """The result's facts as 'key: value' lines."""
    return [f"{key.replace('_', ' ')}: {_fact(value)}" for key, value in result.info.items()]
