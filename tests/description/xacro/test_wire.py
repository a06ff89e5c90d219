"""The parent–child messages of xacro expansion: the request the parent builds has exactly
Request's keys and the child runs on just those; what the child answers has only
Answer's keys; neither side imports the module at run time."""

from __future__ import annotations

import ast
import json
from pathlib import Path

from robodyn.description.xacro import expansion, sandbox
from robodyn.description.xacro.wire import Answer, Request

from support import DATA


def test_request_fields_are_all_required():
    """A request is total: every field must be sent."""
    assert Request.__required_keys__ == frozenset(Request.__annotations__)
    assert set(Request.__annotations__) == {"path", "args", "package_paths",
                                            "ros_package_path", "timeout", "memory", "code"}


def test_the_parents_request_has_exactly_requests_keys():
    """The dict literal expand_xacro sends (read from its source) has Request's keys."""
    tree = ast.parse(Path(expansion.__file__).read_text())
    [literal] = [node.value for node in ast.walk(tree) if isinstance(node, ast.AnnAssign)
                 and isinstance(node.target, ast.Name) and node.target.id == "request"]
    assert isinstance(literal, ast.Dict)
    assert {key.value for key in literal.keys} == set(Request.__annotations__)


def test_the_childs_answers_have_only_answers_keys(tmp_path, capsys):
    """Given a request of exactly Request's keys, the child answers with only Answer's keys
    (all optional): an expansion its five, an error its four."""
    assert Answer.__required_keys__ == frozenset()
    request: Request = {"path": str(DATA / "xacro" / "ir6.urdf.xacro"), "args": {},
                        "package_paths": {}, "ros_package_path": [], "timeout": 10.0,
                        "memory": 1 << 30, "code": ""}
    sandbox.main(request)
    done = json.loads(capsys.readouterr().out)
    broken = tmp_path / "r.urdf.xacro"
    broken.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                      '<xacro:nothing/></robot>')
    sandbox.main({**request, "path": str(broken)})
    failed = json.loads(capsys.readouterr().out)
    assert set(done) == {"xml", "files", "sources", "warnings", "read"}
    assert set(failed) == {"error", "file", "line", "calls"}
    assert set(done) | set(failed) == set(Answer.__annotations__)


def test_neither_side_imports_the_module_at_run_time():
    """expansion and sandbox import wire only under TYPE_CHECKING (the child must import
    as little as it can)."""
    for module in (expansion, sandbox):
        tree = ast.parse(Path(module.__file__).read_text())
        guarded = {id(node) for block in ast.walk(tree) if isinstance(block, ast.If)
                   and ast.unparse(block.test) == "TYPE_CHECKING"
                   for node in ast.walk(block)}
        imports = [node for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
                   and node.module == "robodyn.description.xacro.wire"]
        assert imports and all(id(node) in guarded for node in imports), module.__name__
