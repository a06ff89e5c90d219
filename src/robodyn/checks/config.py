"""`[tool.robodyn]` in a pyproject.toml found upward from the working directory.

    [tool.robodyn]
    select = ["inertia", "units", "D"]      # rule codes, code prefixes or families
    ignore = ["U006"]
    fail-on = "warning"
    samples = 32
    density-min = 20.0
    per-file-ignores = { "legacy/*.urdf" = ["U"] }

The search stops at a repository root (a folder with .git) and never reads a folder or
file owned by another user (anyone's /tmp/pyproject.toml must not switch rules off).
Every value is checked, with the bounds of the command line.
"""

from __future__ import annotations

import math
import os
import tomllib
from pathlib import Path
from typing import Any

from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import expand
from robodyn.errors import InputError
from robodyn.files import read_input

MAX_CONFIG_BYTES = 1024 * 1024

#: key in [tool.robodyn] -> (CheckOptions field, type)
KEYS: dict[str, tuple[str, type]] = {
    "select": ("select", list),
    "ignore": ("ignore", list),
    "fail-on": ("fail_on", str),
    "samples": ("samples", int),
    "seed": ("seed", int),
    "integrator": ("integrator", str),
    "dt": ("dt", float),
    "duration": ("duration", float),
    "drift-limit": ("drift_limit", float),
    "condition-limit": ("condition_limit", float),
    "triangle-tolerance": ("triangle_tolerance", float),
    "density-min": ("density_min", float),
    "density-max": ("density_max", float),
    "min-mass": ("min_mass", float),
    "lock": ("lock", list),
    "per-file-ignores": ("per_file_ignores", dict),
    "jobs": ("jobs", int),
    "base": ("base", str),
    "contacts": ("contacts", list),
    "friction-coefficient": ("friction_coefficient", float),
}


def _owned(path: Path) -> bool:
    """Whether the current user owns a file or folder (root trusts only root's)."""
    try:
        return os.stat(path).st_uid == os.getuid()
    except OSError:
        return False


def find_pyproject(start: Path) -> Path | None:
    """The nearest pyproject.toml at or above `start` that has a [tool.robodyn] table.

    Stops at a repository root and at the first folder not owned by the user.

    Raises:
        InputError: a pyproject.toml on the way that is not valid TOML.
    """
    for folder in [start, *start.parents]:
        if not _owned(folder):
            return None
        candidate = folder / "pyproject.toml"
        if (candidate.is_file() and _owned(candidate)
                and "robodyn" in _read(candidate).get("tool", {})):
            return candidate
        if (folder / ".git").exists():
            return None
    return None


def _read(path: Path) -> dict[str, Any]:
    """A pyproject.toml's tables.

    Raises:
        InputError: it cannot be read or is not valid TOML (robodyn cannot tell whether
            it meant to configure robodyn).
    """
    data = read_input(path, "configuration file", MAX_CONFIG_BYTES)
    try:
        table = tomllib.loads(data.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not valid TOML ({exc})",
                         "fix it, or run check with --no-config") from exc
    tool = table.get("tool", {})
    if not isinstance(tool, dict):
        raise InputError(f"{path}: 'tool' is not a table", "write [tool.robodyn]")
    return table


FAIL_ON = ("error", "warning", "never")  # the levels `fail-on` takes


def load_config(path: Path) -> dict[str, Any]:
    """The [tool.robodyn] settings of a pyproject.toml, checked, by CheckOptions field.

    Raises:
        InputError: unreadable TOML, an unknown key, a value of the wrong type or out
            of bounds, or an unknown rule.
    """
    table = _read(path).get("tool", {}).get("robodyn", {})
    if not isinstance(table, dict):
        raise InputError(f"{path}: [tool.robodyn] is not a table")
    settings: dict[str, Any] = {}
    for key, raw in table.items():
        value: Any = raw
        if key.replace("_", "-") not in KEYS:
            raise InputError(f"{path}: [tool.robodyn] has an unknown key '{key}'",
                             f"the keys are {', '.join(KEYS)}")
        name, kind = KEYS[key.replace("_", "-")]
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, kind) or isinstance(value, bool):
            raise InputError(f"{path}: [tool.robodyn] {key} = {value!r}: expected "
                             f"{kind.__name__}")
        if kind is float and not math.isfinite(float(raw)):
            raise InputError(f"{path}: [tool.robodyn] {key} = {value!r}: expected a finite "
                             "number")
        if isinstance(raw, list) and not all(isinstance(v, str) for v in raw):
            raise InputError(f"{path}: [tool.robodyn] {key}: expected a list of strings")
        if name == "fail_on" and value not in FAIL_ON:
            raise InputError(f"{path}: [tool.robodyn] fail-on = {value!r}: use "
                             + ", ".join(FAIL_ON))
        settings[name] = value
    try:
        for name in ("select", "ignore"):
            if name in settings:
                settings[name] = expand(settings[name])
        if "per_file_ignores" in settings:
            settings["per_file_ignores"] = {
                str(pattern): frozenset(expand([str(v) for v in codes]))
                for pattern, codes in _pattern_lists(path, settings["per_file_ignores"])}
    except ValueError as exc:
        raise InputError(f"{path}: [tool.robodyn] names an unknown rule '{exc}'") from exc
    return settings


def option_fields(settings: dict[str, Any]) -> tuple[dict[str, Any], str | None]:
    """`load_config`'s settings as `CheckOptions` keyword arguments, and the fail-on named.

    Raises:
        InputError: a fail-on other than error, warning or never.
    """
    fields = dict(settings)
    fail_on = fields.pop("fail_on", None)
    if fail_on is not None and fail_on not in FAIL_ON:
        raise InputError(f"[tool.robodyn] fail-on = '{fail_on}': use error, warning or never")
    if "density_min" in fields or "density_max" in fields:
        low, high = CheckOptions().density_range
        fields["density_range"] = (fields.pop("density_min", low),
                                   fields.pop("density_max", high))
    for name in ("select", "ignore"):
        if name in fields:
            fields[name] = frozenset(fields[name])
    for name in ("lock", "contacts"):
        if name in fields:
            fields[name] = tuple(fields[name])
    return fields, fail_on


def _pattern_lists(path: Path, table: dict[str, Any]) -> list[tuple[str, list[Any]]]:
    items = list(table.items())
    for pattern, codes in items:
        if not isinstance(codes, list):
            raise InputError(f"{path}: [tool.robodyn] per-file-ignores \"{pattern}\": expected "
                             "a list of rules")
    return items
