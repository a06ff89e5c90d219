"""`[tool.robodyn]` in a pyproject.toml found upward from the working directory.

    [tool.robodyn]
    select = ["inertia", "units", "D"]      # rule codes, code prefixes or families
    ignore = ["U006"]
    fail-on = "warning"
    samples = 32
    density-min = 20.0
    per-file-ignores = { "legacy/*.urdf" = ["U"] }
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from robodyn.checks.rules import expand
from robodyn.errors import InputError

#: key in [tool.robodyn] -> (CheckOptions field or None, type)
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
}


def find_pyproject(start: Path) -> Path | None:
    """The nearest pyproject.toml at or above `start` that has a [tool.robodyn] table."""
    for folder in [start, *start.parents]:
        candidate = folder / "pyproject.toml"
        if candidate.is_file():
            try:
                data = tomllib.loads(candidate.read_text(encoding="utf-8"))
            except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError):
                continue
            if "robodyn" in data.get("tool", {}):
                return candidate
    return None


def load_config(path: Path) -> dict[str, Any]:
    """The [tool.robodyn] settings of a pyproject.toml, checked, by CheckOptions field.

    Raises:
        InputError: unreadable TOML, an unknown key, a value of the wrong type or an
            unknown rule.
    """
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read [tool.robodyn]: {exc}") from exc
    table = data.get("tool", {}).get("robodyn", {})
    settings: dict[str, Any] = {}
    for key, value in table.items():
        if key.replace("_", "-") not in KEYS:
            raise InputError(f"{path}: [tool.robodyn] has an unknown key '{key}'",
                             f"the keys are {', '.join(KEYS)}")
        name, kind = KEYS[key.replace("_", "-")]
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, kind) or isinstance(value, bool):
            raise InputError(f"{path}: [tool.robodyn] {key} = {value!r}: expected "
                             f"{kind.__name__}")
        settings[name] = value
    try:
        for name in ("select", "ignore"):
            if name in settings:
                settings[name] = expand([str(v) for v in settings[name]])
        if "per_file_ignores" in settings:
            settings["per_file_ignores"] = {
                str(pattern): frozenset(expand([str(v) for v in codes]))
                for pattern, codes in settings["per_file_ignores"].items()}
    except (ValueError, TypeError) as exc:
        raise InputError(f"{path}: [tool.robodyn] names an unknown rule '{exc}'") from exc
    return settings
