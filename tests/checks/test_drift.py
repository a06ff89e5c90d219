"""D010, the energy drift of an unforced simulation from rest: the pendulum's run against
its closed-form energies, the drift limit as the threshold, and a slider in free fall
named as the joint that flies away (or locked)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robodyn.checks.context import Target
from robodyn.checks.drift import check_energy_drift
from robodyn.checks.options import CheckOptions
from robodyn.checks.sampling import sample_positions
from robodyn.description.load import load_description, parse_description
from robodyn.model import STANDARD_GRAVITY, build_model

G = -STANDARD_GRAVITY[2]
_I = '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>'
#: the pendulum hung from a 1 kg carriage on a vertical slider limited to ±0.1 m
SLIDER = f"""<robot name="slider"><link name="world"/>
  <link name="carriage"><inertial><mass value="1"/>{_I}</inertial></link>
  <link name="bob"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>{_I}</inertial></link>
  <joint name="slider" type="prismatic"><parent link="world"/><child link="carriage"/>
    <axis xyz="0 0 1"/><limit lower="-0.1" upper="0.1" effort="10" velocity="1"/></joint>
  <joint name="pivot" type="revolute"><parent link="carriage"/><child link="bob"/>
    <axis xyz="0 1 0"/><limit lower="-3.14159" upper="3.14159" effort="10" velocity="6"/>
  </joint>
</robot>"""


def _target(description, **options) -> Target:  # type: ignore[no-untyped-def]
    return Target(description.path, description, build_model(description, mimic=False),
                  CheckOptions(**options))


def test_a_pendulum_conserves_energy_and_its_run_is_kept():
    """RK4 at 1 ms: no finding; the run starts at the seed's sampled pose with the bob's
    potential energy −m g l cos q0, and its peak kinetic energy is the drop to the bottom,
    m g l (1 − cos q0) (1 kg, l = 0.5 m)."""
    target = _target(load_description("pendulum"), seed=0)
    assert list(check_energy_drift(target)) == []
    assert target.robot is not None
    start = target.evidence["simulation_start"]
    np.testing.assert_array_equal(start, sample_positions(target.robot, 1, 0)[0])
    run = target.evidence["simulation"]
    q0 = float(start[0])
    assert run.potential[0] == pytest.approx(-G * 0.5 * math.cos(q0), rel=1e-12)
    assert run.peak_kinetic == pytest.approx(G * 0.5 * (1 - math.cos(q0)), rel=1e-3)
    assert run.drift <= CheckOptions().drift_limit and run.names == ["pivot"]
    assert run.time[-1] == pytest.approx(1.0) and len(run.time) == 1001


def test_the_drift_limit_is_the_threshold():
    """The same explicit-Euler run is reported when its drift exceeds the limit and not
    when the limit is at least that drift; the message gives the integrator, the start,
    the duration and step, the drift and the peak kinetic energy."""
    settings = {"integrator": "euler", "dt": 0.01, "duration": 0.5}
    description = load_description("pendulum")
    probe = _target(description, **settings)
    list(check_energy_drift(probe))
    run = probe.evidence["simulation"]
    assert run.drift > 1e-3
    assert list(check_energy_drift(_target(description, drift_limit=run.drift, **settings))) \
        == []
    (finding,) = check_energy_drift(_target(description, drift_limit=run.drift * 0.999,
                                            **settings))
    q0 = probe.evidence["simulation_start"][0]
    assert (finding.rule, finding.subject) == ("D010", None)
    assert finding.message == (
        f"an unforced, frictionless euler simulation from rest at q = ({q0:.3g}) (0.5 s, dt "
        f"0.01 s) drifts {run.drift:.3g} in energy relative to the largest kinetic energy "
        f"({run.peak_kinetic:.3g} J)")
    assert "--integrator rk4" in finding.hint


def test_a_joint_that_falls_far_past_its_range_is_named():
    """The slider falls freely, ½ g t² ≈ 19.6 m in 2 s, beyond 10 × max(its 0.2 m range,
    1): the finding names it and suggests --lock; the pendulum's pivot is not named."""
    description = parse_description(SLIDER.encode(), "slider.urdf")
    target = _target(description, integrator="euler", dt=0.01, duration=2.0)
    (finding,) = check_energy_drift(target)
    assert finding.message.endswith("; joints that fly away: slider (lock them with --lock)")
    travel = dict(zip(target.evidence["simulation"].names,
                      target.evidence["simulation"].travel, strict=True))
    assert travel["slider"] == pytest.approx(0.5 * G * 2.0**2, rel=0.02)
    assert travel["pivot"] < 10 * 2 * 3.14159


def test_a_locked_joint_is_held_and_not_simulated():
    """--lock slider: only the pivot is simulated, and RK4 keeps its energy."""
    description = parse_description(SLIDER.encode(), "slider.urdf")
    target = _target(description, duration=0.5, lock=("slider",))
    assert list(check_energy_drift(target)) == []
    assert target.evidence["simulation"].names == ["pivot"]
