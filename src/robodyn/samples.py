"""The sample robots shipped with robodyn, addressable by name ("ir6", "pendulum")."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from robodyn.errors import InputError


def samples_dir() -> Path:
    """The folder of bundled URDFs: inside the installed package, else the checkout's robots/."""
    installed = Path(str(resources.files("robodyn"))) / "robots"
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parents[2] / "robots"  # an editable install


def sample_robots() -> dict[str, Path]:
    """Bundled robot names and their URDF files."""
    folder = samples_dir()
    return {path.stem: path for path in sorted(folder.glob("*.urdf"))}


def resolve_robot(robot: str) -> Path:
    """The URDF file a ROBOT argument names: an existing path, or a bundled robot's name.

    Raises:
        InputError: neither a file nor a bundled robot; lists the bundled robots.
    """
    path = Path(robot)
    if path.exists():
        return path
    samples = sample_robots()
    if robot in samples:
        return samples[robot]
    if robot.endswith(".xacro"):
        raise InputError(f"{robot}: no such file", "run xacro first and give the .urdf")
    raise InputError(
        f"{robot}: no such file, and no bundled robot of that name",
        f"bundled robots: {', '.join(samples)}",
    )
