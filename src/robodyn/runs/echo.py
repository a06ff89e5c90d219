"""The YAML that `ros2 topic echo` and `rostopic echo` print, read by PyYAML's C loader.

`ros2 topic echo /joint_states` prints each message with `yaml.dump` (block mappings in
field order, block or, with --flow-style, flow lists; floats as `repr` with `.nan`,
`.inf`, `1.0e-05`) and a `---` line after it; `rostopic echo` (ROS 1) prints `nan`,
`inf` and `1e-05`, which YAML 1.1 would read as words: plain scalars of that shape are
read as floats here (quoted ones stay text). One document is read at a time
(`yaml.CSafeLoader`, or `yaml.SafeLoader` where libyaml is missing), and aliases may
repeat at most `MAX_ALIASED` values of it: a "billion laughs" document is refused
before anything walks it. PyYAML is imported on first use (its import costs start-up
time): importing this module costs nothing.
"""

from __future__ import annotations

import functools
import re
from typing import TYPE_CHECKING

from robodyn.errors import InputError, one_line

if TYPE_CHECKING:
    import yaml

MAX_ALIASED = 100_000  # values that aliases may add to a document, beyond its own nodes

# A float as YAML 1.2 and both echo commands write it: 1e-05, 1.5, .5, nan, inf, .inf.
_FLOAT = re.compile(r"^(?:[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"
                    r"|[-+]?\.?(?:inf|Inf|INF)|\.?(?:nan|NaN|NAN))$")
_FLOAT_TAG = "tag:yaml.org,2002:float"


@functools.cache
def _loader() -> type[yaml.SafeLoader]:
    """The safe loader (libyaml's where present), with the echo commands' floats."""
    import yaml

    class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
        """The safe loader, with the echo commands' floats."""

    _Loader.add_implicit_resolver(_FLOAT_TAG, _FLOAT, list("-+0123456789.inIN"))
    return _Loader


def load(text: str, where: str) -> object:
    """One YAML document (None when empty).

    Raises:
        InputError: naming `where`: not YAML, or aliases repeating more than
            `MAX_ALIASED` values.
    """
    import yaml

    loader = _loader()(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        own, expanded = _sizes(node)
        if expanded > own + MAX_ALIASED:
            raise InputError(f"{where}: its aliases repeat more than {MAX_ALIASED} values",
                             "a joint state is a map of lists of numbers; write it out")
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        if "maximum nesting depth" in str(exc):  # libyaml's bound
            raise InputError(f"{where}: the joint states are nested too deeply",
                             "a joint state is a map of lists of numbers") from None
        raise InputError(f"{where}: not YAML: {one_line(str(exc).splitlines()[0])}"
                         ) from None
    finally:
        loader.dispose()


def _sizes(root: yaml.Node) -> tuple[int, float]:
    """The number of distinct nodes of a document, and of nodes with every alias expanded
    (infinite for an alias inside itself); each distinct node is visited once, so this
    takes time linear in the document, whatever it expands to."""
    expanded: dict[int, float] = {}
    visiting: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        if not done and id(node) in visiting:
            return len(expanded), float("inf")  # a recursive alias
        if id(node) in expanded:
            continue
        children = _children(node)
        if done or not children:
            expanded[id(node)] = 1 + sum(expanded[id(child)] for child in children)
            visiting.discard(id(node))
            continue
        visiting.add(id(node))
        stack.append((node, True))
        stack.extend((child, False) for child in children if id(child) not in expanded)
    return len(expanded), expanded[id(root)]


def _children(node: yaml.Node) -> list[yaml.Node]:
    import yaml

    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [part for pair in node.value for part in pair]
    return []
