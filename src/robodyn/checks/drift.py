"""D010: energy drift of an unforced, frictionless simulation from rest."""

from __future__ import annotations

from collections.abc import Iterator

from robodyn.checks.context import Target
from robodyn.checks.measures import HINTS, pose_text
from robodyn.checks.sampling import joint_ranges, sample_positions
from robodyn.checks.simulation import simulate
from robodyn.findings import Finding


def check_energy_drift(target: Target) -> Iterator[Finding]:
    """D010: release the robot from a sampled pose with τ = 0 and judge the drift.

    The run (its energy time series, drift and per-joint travel) goes to
    `evidence["simulation"]` and its start pose to `evidence["simulation_start"]`.
    """
    assert target.robot is not None
    options = target.options
    start = sample_positions(target.robot, 1, options.seed)[0]
    run = simulate(target.robot, start, options.integrator, options.dt, options.duration,
                   options.lock)
    target.evidence["simulation"] = run
    target.evidence["simulation_start"] = start
    if run.drift <= options.drift_limit:
        return
    lower, upper = joint_ranges(target.robot)
    ranges = dict(zip(target.robot.names, upper - lower, strict=True))
    flown = [name for name, travel in zip(run.names, run.travel, strict=True)
             if travel > 10 * max(ranges[name], 1.0)]
    away = (f"; joints that fly away: {', '.join(flown)} (lock them with --lock)"
            if flown else "")
    yield target.finding(
        "D010", None, f"an unforced, frictionless {options.integrator} simulation from rest "
        f"at {pose_text(start)} ({options.duration:g} s, dt {options.dt:g} s) drifts "
        f"{run.drift:.3g} in energy relative to the largest kinetic energy "
        f"({run.peak_kinetic:.3g} J){away}", HINTS["D010"])
