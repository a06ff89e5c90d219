"""One drawing per distinct plot per test process: the report plots, memoized by their
inputs for the tests that judge reports rather than the drawing.

A report test renders its robot's plots through matplotlib (0.1–1 s a plot), and most
report tests draw plots another test of the same worker has drawn already: the same
robot, the same run, the same numbers (a suite run drew 279 plots, 180 of them the very
bytes of an earlier one). The plots are deterministic — the same inputs give the same
bytes, in one process and across processes, which tests/render proves with real
drawings — so a test that reads a report's text, tables, links or files may take an
earlier drawing of the same inputs. The memo is keyed by the plot function and its
arguments, pickled (numpy arrays by dtype, shape and bytes); arguments that cannot be
pickled are drawn. The tests of the drawings (tests/render/, which patch the renderer
to inspect figures) and tests marked `fresh_plots` (the ones that compare bytes of two
renderings) always draw, and what they draw is not kept. ROBODYN_FRESH_PLOTS=1 draws
every plot in every test.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib
import pickle
import sys
from collections.abc import Callable, Iterator

#: The modules whose `*_plot` functions draw a report's figures.
MODULES = ("robodyn.render.plots", "robodyn.render.joint_plots",
           "robodyn.render.identification_plots")
LIMIT = 512  # drawings kept per process (each an SVG text of 20–300 kB)

active = False
_drawn: dict[str, str] = {}


def _memoized(draw: Callable[..., str]) -> Callable[..., str]:
    """`draw`, answering from the memo while `active` (see the module)."""
    @functools.wraps(draw)
    def plot(*args: object, **kwargs: object) -> str:
        if not active:  # drawn, and not kept: the test may have patched the renderer
            return draw(*args, **kwargs)
        try:
            key = hashlib.sha256(pickle.dumps(
                (draw.__module__, draw.__qualname__, args, sorted(kwargs.items())),
                protocol=5)).hexdigest()
        except Exception:  # not picklable (a model, a lambda): drawn
            return draw(*args, **kwargs)
        if key not in _drawn:
            if len(_drawn) >= LIMIT:
                _drawn.clear()
            _drawn[key] = draw(*args, **kwargs)
        return _drawn[key]

    return plot  # functools.wraps: plot.__wrapped__ is `draw`


def memoized(function: object) -> bool:
    """Whether a function is a plot wrapped by `install` (its code is this module's)."""
    code = getattr(function, "__code__", None)
    return code is not None and code.co_filename == __file__


@contextlib.contextmanager
def _memo(on: bool) -> Iterator[None]:
    """The memo on or off within, whatever the test."""
    global active
    before, active = active, on
    try:
        yield
    finally:
        active = before


def fresh() -> contextlib.AbstractContextManager[None]:
    """Every plot within drawn (for a fixture whose renderings' bytes are compared)."""
    return _memo(False)


def shared() -> contextlib.AbstractContextManager[None]:
    """The memo's answers within, whatever the test: for a fixture of tests/render/ that
    writes one report twice, as HTML and Markdown, before any test patches the renderer."""
    return _memo(True)


def install() -> list[str]:
    """Wrap every `*_plot` function of MODULES, in its module and in every robodyn module
    loaded that imported it by name; the names wrapped (none already wrapped)."""
    originals: dict[int, Callable[..., str]] = {}
    for name in MODULES:
        module = importlib.import_module(name)
        for attribute, value in list(vars(module).items()):
            if (attribute.endswith("_plot") and callable(value)
                    and getattr(value, "__module__", None) == name
                    and not memoized(value)):
                originals[id(value)] = value
    wrapped = {key: _memoized(draw) for key, draw in originals.items()}
    for name, module in list(sys.modules.items()):
        if name == "robodyn" or name.startswith("robodyn."):
            for attribute, value in list(vars(module).items()):
                if id(value) in wrapped and originals[id(value)] is value:
                    setattr(module, attribute, wrapped[id(value)])
    return sorted(f"{d.__module__}.{d.__qualname__}" for d in originals.values())
