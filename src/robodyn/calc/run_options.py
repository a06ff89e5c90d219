"""How a recorded run is read (--trajectory, --topic …), a frozen record as the command
line gathers it.

Apart from `calc.options` (the options of every calculation), so that a one-off
calculation does not create this class (each costs start-up time: benchmarks/startup.py).
Standard library only, like `calc.options`.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RunReadingOptions:
    """A recorded run and how to read it (--trajectory, --topic, --time-source…).

    Attributes:
        trajectory: a CSV or Parquet table, a bag, a joint-state file, or "-" (stdin).
        topic: a bag's sensor_msgs/JointState topic (default: its only one).
        time_source: "auto", "header" (stamps) or "receive" (receive times).
        trajectory_units: units of values whose header has none ("deg", "deg, ms").
        smooth: "auto", "off" (numpy.gradient) or a Savitzky–Golay window ("50 ms", [s]).
    """

    trajectory: str | None = None
    topic: str | None = None
    time_source: str | None = None
    trajectory_units: str | None = None
    smooth: str | None = None
