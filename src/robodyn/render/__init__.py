"""Renderers: one module per output format, looked up by name.

What a renderer returns passes through `errors.visible` here, the one place: no control
character, C1 control or bidi override from a file (a mesh's bytes, a CSV header, a
joint name) reaches a terminal or a report raw. Before that, every text of the result
(names, notes, warnings, messages, inputs) is `errors.inline`d, tab, newline and carriage
return included, so a joint named "a\nb" stays on its table row, its Markdown row, its
annotation line (`inline_copy`; JSON of a calculation or diff keeps the names
themselves, JSON's own escape). Check's text keeps rich's colours, so its findings are
escaped before they are drawn instead.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields, is_dataclass, replace
from functools import partial
from importlib import import_module
from typing import TYPE_CHECKING, TypeVar, cast

from robodyn.errors import inline, visible

if TYPE_CHECKING:
    from robodyn.changes.record import DiffResult
    from robodyn.findings import CheckReport
    from robodyn.results import Result

# The format dispatch: each renderer's module is imported (`import_module`) when its
# format is asked for, so a one-off calculation loads its own renderer only.

#: Format name -> "module:function" of the renderer of a calculation result.
CALCULATION_FORMATS = {
    "table": "robodyn.render.table:render_table",
    "json": "robodyn.render.json:render_json",
    "csv": "robodyn.render.csv:render_csv",
    "md": "robodyn.render.markdown:render_markdown",
}


def calculation_renderer(name: str, output: str | None = None) -> Callable[[Result], str]:
    """The function that renders a calculation result in format `name`, control
    characters from files escaped (`errors.visible`); a table written to a file (`output`
    not None or "-") keeps its full width, whatever the terminal."""
    module, function = CALCULATION_FORMATS[name].split(":")
    renderer: Callable[..., str] = getattr(import_module(module), function)
    if name == "table" and output not in (None, "-"):
        renderer = partial(renderer, fit=False)
    if name == "json":
        return lambda result: visible(renderer(result), json=True)
    return lambda result: visible(renderer(inline_result(result)))


#: Format name -> "module:function" of the renderer of a check report.
CHECK_FORMATS = {
    "text": "robodyn.render.text:render_check_text",
    "json": "robodyn.render.json:render_check_json",
    "github": "robodyn.render.github:render_github",
    "sarif": "robodyn.render.sarif:render_sarif",
    "junit": "robodyn.render.junit:render_junit",
}
# md and html of check are the full reports: `reports.check_pages`.

#: Format name -> "module:function" of the renderer of a `robodyn diff` result.
DIFF_FORMATS = {
    "table": "robodyn.render.diff_text:render_diff_table",
    "md": "robodyn.render.diff_markdown:render_diff_markdown",
    "json": "robodyn.render.diff_json:render_diff_json",
    "sarif": "robodyn.render.diff_annotations:render_diff_sarif",
    "github": "robodyn.render.diff_annotations:render_diff_github",
}


def diff_renderer(name: str) -> Callable[[DiffResult], str]:
    """The function that renders a `changes.record.DiffResult` in format `name`, control
    characters from files escaped (`errors.visible`)."""
    module, function = DIFF_FORMATS[name].split(":")
    renderer: Callable[[DiffResult], str] = getattr(import_module(module), function)
    if name == "json":
        return lambda result: visible(renderer(result), json=True)
    return lambda result: visible(renderer(inline_copy(result)), json=name == "sarif")


def check_renderer(name: str) -> Callable[[CheckReport, str], str]:
    """The function that renders a check report in format `name` (given --fail-on)."""
    module, function = CHECK_FORMATS[name].split(":")
    renderer: Callable[[CheckReport, str], str] = getattr(import_module(module), function)

    def render(report: CheckReport, fail_on: str) -> str:
        text = renderer(visible_report(report), fail_on)
        return text if name == "text" else visible(text, json=name in ("json", "sarif"))
    return render


def visible_report(report: CheckReport) -> CheckReport:
    """A copy of a check report whose paths, names, messages and hints are `inline`:
    one line each, whatever a file's names hold. The check formats print the files and
    findings only, so the per-file evidence is left out of the copy rather than walked
    (tiago_dual's is some 12,000 values: 0.12 s); the md and html reports escape what
    they show of it themselves."""
    return replace(report, files=inline_copy(report.files),
                   findings=inline_copy(report.findings),
                   config=None if report.config is None else inline(report.config),
                   results=[])


T = TypeVar("T")


def inline_copy(value: T) -> T:
    """`value` with every string in it `errors.inline`d: in lists, tuples (named ones
    too), dicts (keys too) and dataclasses (their init fields), recursively; anything
    else (numbers, arrays, enums) as it is."""
    if isinstance(value, str):
        return cast(T, inline(value))
    if isinstance(value, list):
        return cast(T, [inline_copy(item) for item in value])
    if isinstance(value, tuple):
        items = [inline_copy(item) for item in value]
        return cast(T, type(value)(*items) if hasattr(value, "_fields") else tuple(items))
    if isinstance(value, dict):
        return cast(T, {inline_copy(k): inline_copy(v) for k, v in value.items()})
    if is_dataclass(value) and not isinstance(value, type):
        return cast(T, replace(value, **{f.name: inline_copy(getattr(value, f.name))
                                         for f in fields(value) if f.init}))
    return value


def inline_result(result: Result) -> Result:
    """A copy of a calculation result whose texts are `inline` (`inline_copy`); its
    series and run (time series for plots, which renderers ignore) as they are."""
    return replace(result, **{f.name: inline_copy(getattr(result, f.name))
                              for f in fields(result) if f.name not in ("series", "run")})
