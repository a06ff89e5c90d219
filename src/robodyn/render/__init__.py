"""Renderers: one module per output format, looked up by name."""

from __future__ import annotations

from collections.abc import Callable
from importlib import import_module

from robodyn.results import Result

#: Format name -> "module:function" of the renderer of a calculation result.
CALCULATION_FORMATS = {
    "table": "robodyn.render.text:render_table",
    "json": "robodyn.render.json:render_json",
    "csv": "robodyn.render.csv:render_csv",
    "md": "robodyn.render.markdown:render_markdown",
}


def calculation_renderer(name: str) -> Callable[[Result], str]:
    """The function that renders a calculation result in format `name`."""
    module, function = CALCULATION_FORMATS[name].split(":")
    renderer: Callable[[Result], str] = getattr(import_module(module), function)
    return renderer
