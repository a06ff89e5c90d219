"""check's and report's settings as the command line gathers them, a frozen record.

Apart from `calc.options` (the options of every calculation), so that a one-off
calculation does not create this class (each costs start-up time: benchmarks/startup.py).
Standard library only, like `calc.options`.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class CheckSettings:
    """What check and report judge and how (--select … --no-config), before
    [tool.robodyn] is merged in (`checks.options.CheckOptions` is the merged result).

    Attributes:
        select, ignore: rule codes, prefixes or families, each value comma-separated.
        samples: configurations sampled; seed: their seed.
        integrator, dt, duration: the energy-drift simulation's integrator, step [s]
            and length [s].
        lock: joints held in that simulation (comma-separated values).
        config_path: the pyproject.toml to read; no_config: read none.
        fail_on: the severity that makes the exit code 1 ("error", "warning", "never").
        jobs: files checked at once.
    """

    select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()
    samples: int | None = None
    seed: int | None = None
    integrator: str | None = None
    dt: float | None = None
    duration: float | None = None
    lock: tuple[str, ...] = ()
    config_path: str | None = None
    no_config: bool = False
    fail_on: str | None = None
    jobs: int | None = None
