"""Renderers: one module per output format, looked up by name."""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from importlib import import_module
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from robodyn.findings import CheckReport
    from robodyn.results import Result

#: Format name -> "module:function" of the renderer of a calculation result.
CALCULATION_FORMATS = {
    "table": "robodyn.render.table:render_table",
    "json": "robodyn.render.json:render_json",
    "csv": "robodyn.render.csv:render_csv",
    "md": "robodyn.render.markdown:render_markdown",
}


def calculation_renderer(name: str, output: str | None = None) -> Callable[[Result], str]:
    """The function that renders a calculation result in format `name`; a table written
    to a file (`output` not None or "-") keeps its full width, whatever the terminal."""
    module, function = CALCULATION_FORMATS[name].split(":")
    renderer: Callable[..., str] = getattr(import_module(module), function)
    if name == "table" and output not in (None, "-"):
        return partial(renderer, fit=False)
    return renderer


#: Format name -> "module:function" of the renderer of a check report.
CHECK_FORMATS = {
    "text": "robodyn.render.text:render_check_text",
    "json": "robodyn.render.json:render_check_json",
    "github": "robodyn.render.github:render_github",
    "sarif": "robodyn.render.sarif:render_sarif",
    "junit": "robodyn.render.junit:render_junit",
}
# md and html of check are the full reports: `render.report.check_pages`.


def check_renderer(name: str) -> Callable[[CheckReport, str], str]:
    """The function that renders a check report in format `name` (given --fail-on)."""
    module, function = CHECK_FORMATS[name].split(":")
    renderer: Callable[[CheckReport, str], str] = getattr(import_module(module), function)
    return renderer
