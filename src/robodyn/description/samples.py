"""The sample robots shipped with robodyn, addressable by name ("ir6", "pendulum")."""

from __future__ import annotations

import os
from pathlib import Path

from robodyn.errors import NameNotFound

_PACKAGE = Path(__file__).resolve().parents[1]


def samples_dir() -> Path:
    """The folder of bundled URDFs: inside the installed package, else the checkout's robots/."""
    installed = _PACKAGE / "robots"
    if installed.is_dir():
        return installed
    return _PACKAGE.parents[1] / "robots"  # an editable install


def sample_robots() -> dict[str, Path]:
    """Bundled robot names and their URDF files."""
    return {path.stem: path for path in sorted(samples_dir().glob("*.urdf"))}


def resolve_robot(robot: str) -> tuple[Path, tuple[str, ...]]:
    """The URDF file a ROBOT argument names: a path, or a bundled robot's name.

    A bare name (no folder, no suffix) that is both a file here and a bundled robot
    means the file, with a note saying so.

    Returns:
        The path, and notes for the user.

    Raises:
        InputError: neither a file nor a bundled robot; suggests the closest robots.
    """
    path = Path(robot)
    sample = _sample(robot)
    if os.path.lexists(path):
        note = (f"'{robot}' is the file ./{robot} here, not the bundled robot of that name "
                f"(write ./{robot} to say you mean the file)",) if sample else ()
        return path, note
    if sample is not None:
        return sample, ()
    if os.sep in robot or "." in path.name:
        return path, ()  # a path: reading it reports why it cannot be read
    raise NameNotFound("ROBOT", "file or bundled robot", robot, sample_robots())


def _sample(name: str) -> Path | None:
    """The bundled robot of that name (a key of `sample_robots`), or None."""
    if not name or os.sep in name or name in (".", ".."):
        return None
    candidate = samples_dir() / f"{name}.urdf"
    return candidate if os.path.isfile(candidate) else None  # False for a name too long
