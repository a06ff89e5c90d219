"""The child side of xacro expansion: the `xacro` package, patched into a sandbox.

Runs in the subprocess `description.xacro.expansion` starts (isolated, rlimits set, no
environment, in an empty working folder: relative paths and `$(cwd)` mean the robot
file's folder). For one
expansion it swaps into the xacro modules, and restores afterwards:

- `${…}`, `$(eval …)` and YAML `!radians "…"`: the AST guard (`xacro_guard`);
  `python.type` and `python.vars` removed; a fresh symbol table per expansion;
- reads (the document, `xacro:include`, `xacro.load_yaml`): only regular files of at
  most 8 MiB inside the allowed roots (`packages.PackageResolver.roots`), entity
  declarations refused; writes refused;
- `$(find)` from the resolver; `$(env)`, `$(optenv)` see no environment;
- budgets: elements processed and a wall-clock deadline (located messages; the
  subprocess's RLIMIT_CPU stops what one C call can do, such as `${9**9**9}`);
- provenance: the parser records (file, line) on every element, clones keep it, and a
  macro call appends its call site to every element it produces;
- stock `replace_node` is quadratic in siblings (2000 calls: 2.9 s); a linear one.

Errors are one line, `file:line: message (in macro 'm' called at f:12)`.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
import threading
import time
import xml.dom.expatbuilder
import xml.dom.minidom
import xml.parsers.expat
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from robodyn.description.packages import PackageResolver, ResolveError, Sources, is_within
from robodyn.description.xacro.dom import (
    add_call,
    elements,
    linear_replace_node,
    stringify_attributes,
)
from robodyn.description.xacro.failures import Refused, XacroFailure
from robodyn.description.xacro.guard import UnsafeExpression, safe_eval, substitution_eval
from robodyn.description.xacro.messages import describe

if TYPE_CHECKING:
    from collections.abc import Callable, Iterator
    from xml.dom.minidom import Document, Element, Node

    from robodyn.description.xacro.wire import Answer, Request

MAX_FILE_BYTES = 8 * 1024 * 1024
MAX_ELEMENTS = 200_000
_LOCK = threading.Lock()


class _LineBuilder(xml.dom.expatbuilder.ExpatBuilderNS):
    """minidom's builder recording (file, line) on each element as `_rd_src`."""

    def __init__(self, filename: str) -> None:
        super().__init__()
        self._rd_file = filename

    def start_element_handler(self, name: str, attributes: list[str]) -> None:
        super().start_element_handler(name, attributes)
        node: Any = self.curNode
        node._rd_src = (self._rd_file, self._parser.CurrentLineNumber)  # type: ignore[attr-defined]

    def install(self, parser: xml.parsers.expat.XMLParserType) -> None:
        super().install(parser)
        parser.EntityDeclHandler = _refuse_entity


def _refuse_entity(*_args: object) -> None:
    raise Refused("entity declarations are refused")


class _Session:
    """One expansion: what it may read, its budgets, where it is."""

    def __init__(self, top: Path, resolver: PackageResolver, timeout: float) -> None:
        self.top = top
        self.resolver = resolver
        self.roots = resolver.roots()
        self.deadline = time.monotonic() + timeout
        self.elements = 0
        self.stack: list[Any] = []  # the nodes eval_all is in
        self.leaf: Any = None  # the xacro element last looked at
        self.calls: list[tuple[str, int, str]] = []  # active macro calls, outermost first
        self.files: list[str] = []

    def check_read(self, filename: str) -> Path:
        path = Path(filename)
        path = (path if path.is_absolute() else self.top.parent / path).resolve()
        if not is_within(path, self.roots):
            raise Refused(f"reading {path} refused: outside the package paths and the "
                          f"folder of {self.top.name}")
        if path.exists() and not path.is_file():
            raise Refused(f"reading {filename} refused: not a regular file")
        if path.exists() and path.stat().st_size > MAX_FILE_BYTES:
            raise Refused(f"reading {filename} refused: larger than {MAX_FILE_BYTES} bytes")
        return path

    def tick(self) -> None:
        self.elements += 1
        if self.elements > MAX_ELEMENTS:
            raise Refused(f"expansion exceeds {MAX_ELEMENTS} elements (runaway macro?)")
        if time.monotonic() > self.deadline:
            raise Refused("expansion timed out (runaway macro?)")


@contextlib.contextmanager
def _patched(session: _Session) -> Iterator[None]:
    """The sandbox installed into the xacro modules; everything restored afterwards."""
    import xacro
    import xacro.substitution_args as sa

    names = ("parse", "safe_eval", "eval_all", "handle_macro_call", "check_attrs",
             "_global_symbols", "all_includes", "replace_node", "root_dir")
    saved = {n: getattr(xacro, n) for n in names}
    saved_sa = {n: getattr(sa, n) for n in ("_eval_find", "_eval_env", "_eval_optenv", "_eval")}
    saved_dict = dict(sa._eval_dict)
    saved_clone = xml.dom.minidom._clone_node  # type: ignore[attr-defined]
    hooks = _hooks(session, saved, saved_clone)
    for name in ("parse", "eval_all", "handle_macro_call", "check_attrs"):
        setattr(xacro, name, hooks[name])
    xacro.safe_eval = safe_eval
    xacro.replace_node = linear_replace_node
    xacro.open = hooks["open"]  # a module global shadows the builtin inside load_yaml
    xacro.all_includes = []
    xacro.root_dir = str(session.top.parent)  # the child's working folder is empty
    symbols = xacro.create_global_symbols()
    for unsafe in ("type", "vars"):
        symbols["python"].pop(unsafe, None)
    xacro._global_symbols = symbols
    sa._eval_find, sa._eval_env, sa._eval_optenv = hooks["find"], hooks["env"], hooks["optenv"]
    sa._eval = hooks["eval"]
    sa._eval_dict.update(find=hooks["find"], env=hooks["env"], optenv=hooks["optenv"])
    xml.dom.minidom._clone_node = hooks["clone"]  # type: ignore[attr-defined]
    try:
        yield
    finally:
        for name, value in saved.items():
            setattr(xacro, name, value)
        with contextlib.suppress(AttributeError):
            del xacro.open
        for name, value in saved_sa.items():
            setattr(sa, name, value)
        sa._eval_dict.clear()
        sa._eval_dict.update(saved_dict)
        xml.dom.minidom._clone_node = saved_clone  # type: ignore[attr-defined]


def _hooks(session: _Session, saved: dict, saved_clone: Callable[[Node, bool, Document], Node]
           ) -> dict[str, Callable]:
    """The replacement functions, bound to one session."""
    import xacro
    import xacro.substitution_args as sa

    def parse(inp: str | IO[str] | None, filename: str | None = None) -> Document:
        if inp is not None:
            return saved["parse"](inp, filename)
        try:
            path = session.check_read(filename or "")
            data = path.read_bytes()
        except Refused:
            xacro.filestack.pop()
            raise
        except OSError as exc:
            xacro.filestack.pop()  # as stock xacro: the including file is reported
            raise xacro.XacroException(f"{exc.strerror}: {filename}", exc=exc) from None
        session.files.append(str(path))
        try:
            return _LineBuilder(str(path)).parseString(data)
        except xml.parsers.expat.ExpatError as exc:
            raise XacroFailure(str(path), exc.lineno, "malformed XML: "
                               f"{xml.parsers.expat.ErrorString(exc.code)}") from None

    def find(package: str) -> str:
        return str(session.resolver.find(package))

    def env(name: str) -> str:
        raise sa.SubstitutionException(f"environment variable {name} is not set (the "
                                       "sandbox passes no environment)")

    def optenv(name: str, default: str = "") -> str:
        return default

    def evaluate(expression: str, context: dict) -> str:
        def arg(name: str) -> object:
            return sa.convert_value(sa._eval_arg(name, args=context["arg"]), "auto")

        return substitution_eval(expression, context, {"arg": arg, "find": find, "env": env,
                                                       "optenv": optenv}, sa._DictWrapper)

    def guarded_open(file: str, mode: str = "r", *args: Any, **kwargs: Any) -> IO:
        if any(c in mode for c in "wax+"):
            raise Refused("writing files is refused")
        path = session.check_read(file)
        session.files.append(str(path))
        return open(path, mode, *args, **kwargs)  # load_yaml closes it

    def eval_all(node: Element, macros: dict, symbols: dict) -> None:
        session.tick()
        session.stack.append(node)
        session.leaf = None
        saved["eval_all"](node, macros, symbols)
        session.stack.pop()
        session.leaf = None

    def check_attrs(tag: Element, required: list[str], optional: list[str]
                    ) -> list[str | None]:
        session.leaf = tag
        return saved["check_attrs"](tag, required, optional)

    def handle_macro_call(node: Element, macros: dict, symbols: dict) -> bool:
        if node.nodeType != node.ELEMENT_NODE or not node.tagName.startswith("xacro:") \
                or node.tagName == "xacro:call":
            return saved["handle_macro_call"](node, macros, symbols)  # xacro:call re-enters
        session.leaf = node
        parent, before, after = node.parentNode, node.previousSibling, node.nextSibling
        site = getattr(node, "_rd_src", None)
        name = node.tagName[len("xacro:"):]
        session.calls.append((site[0], site[1], name) if site else ("?", 0, name))
        done = saved["handle_macro_call"](node, macros, symbols)
        session.calls.pop()
        if done and site is not None:
            child = before.nextSibling if before is not None else parent.firstChild  # type: ignore[union-attr]
            while child is not None and child is not after:
                add_call(child, (site[0], site[1], name))
                child = child.nextSibling
        session.leaf = None
        return done

    def clone(node: Node, deep: bool, owner: Document) -> Node:
        copy = saved_clone(node, deep, owner)  # recurses through this function
        for attribute in ("_rd_src", "_rd_calls"):
            if hasattr(node, attribute):
                setattr(copy, attribute, getattr(node, attribute))
        return copy

    return {"parse": parse, "find": find, "env": env, "optenv": optenv, "eval": evaluate,
            "open": guarded_open, "eval_all": eval_all, "check_attrs": check_attrs,
            "handle_macro_call": handle_macro_call, "clone": clone}


def expand(path: Path, sources: Sources, timeout: float) -> Answer:
    """Expand a xacro file in the sandbox: {"xml", "files", "sources", "warnings"}.

    `sources` is one [file index, line, [[file index, line, macro], …]] per element of
    the output in document order (None when unknown), files indexing "files".

    Raises:
        XacroFailure: anything that stops the expansion, located where known.
    """
    import xacro

    top = Path(path).resolve()
    session = _Session(top, PackageResolver(top, sources), timeout)
    stderr = io.StringIO()
    with _LOCK, _patched(session), contextlib.redirect_stderr(stderr):
        try:
            document = xacro.process_file(str(top), mappings=dict(sources.xacro_args),
                                          verbosity=1)
        except XacroFailure:
            raise
        except Exception as exc:  # every failure: one located line
            raise describe(exc, session.leaf or (session.stack[-1] if session.stack
                                                 else None), session.calls, top) from None
        table: dict[str, int] = {}
        located = [_located(element, table) for element in elements(document)]
        stringify_attributes(document)
        try:
            text = document.toprettyxml(indent="  ")
        except Exception as exc:
            raise XacroFailure(str(top), None, f"xacro cannot write its result: "
                               f"{type(exc).__name__}: {exc}") from None
    warnings = [" ".join(w.split()) for w in stderr.getvalue().split("warning: ") if w.strip()]
    return {"xml": text, "files": list(table), "sources": located, "warnings": warnings,
            "read": list(dict.fromkeys(session.files))}


def _located(element: Element, table: dict[str, int]) -> list | None:
    """[file index, line, calls] of one output element, or None."""
    source = getattr(element, "_rd_src", None)
    if source is None:
        return None
    calls = [[table.setdefault(f, len(table)), line, name]
             for f, line, name in getattr(element, "_rd_calls", ())]
    return [table.setdefault(source[0], len(table)), source[1], calls]


def main(request: Request) -> None:
    """The subprocess's work: one request (read by the bootstrap), one JSON answer on
    stdout."""
    sources = Sources(request["args"], request["package_paths"],
                      tuple(request["ros_package_path"]))
    try:
        answer = expand(Path(request["path"]), sources, request["timeout"])
    except XacroFailure as exc:
        answer = {"error": exc.message, "file": exc.file, "line": exc.line,
                  "calls": exc.calls}
    except (ResolveError, Refused, UnsafeExpression) as exc:
        answer = {"error": str(exc), "file": request["path"], "line": None}
    except MemoryError:
        answer = {"error": "out of memory", "file": request["path"], "line": None}
    sys.stdout.write(json.dumps(answer))
