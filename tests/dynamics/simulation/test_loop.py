"""Simulated runs against closed forms: the pendulum and the two-link arm under each
controller, energy, friction, limits, and inverse dynamics of a run giving back its τ.

Pendulum (robots/pendulum.urdf): I = m l² + I_yy = 0.251 kg·m² about the pivot, m g l =
4.905 N·m, so θ̈ = −(m g l / I) sin θ; its period from θ0 at rest is 4 K(sin(θ0/2)) / ω0.
"""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.api import load
from robodyn.checks.options import CheckOptions
from robodyn.dynamics.simulation.summary import ENERGY_DRIFT_LIMIT, settling_times
from robodyn.dynamics.terms import mass_matrix
from robodyn.errors import InputError, ModelError

from support import DATA

PENDULUM_INERTIA = 1.0 * 0.5**2 + 0.001
PENDULUM_MGL = 1.0 * 9.81 * 0.5


def _mimic_chain() -> str:

    return str(DATA / "mimic_chain.urdf")


def _ellipk(k: float) -> float:
    """The complete elliptic integral K(k), by the arithmetic-geometric mean."""
    a, b = 1.0, np.sqrt(1 - k * k)
    for _ in range(40):
        a, b = (a + b) / 2, np.sqrt(a * b)
    return np.pi / (2 * a)


def _first_rest(run) -> float:
    """The first time after the start at which q̇ crosses zero (cubic Hermite in q̇, q̈)."""
    qd, qdd, h = run.qd[:, 0], run.qdd[:, 0], run.dt
    i = int(np.flatnonzero(np.sign(qd[1:-1]) != np.sign(qd[2:]))[0]) + 1
    p0, p1, m0, m1 = qd[i], qd[i + 1], qdd[i] * h, qdd[i + 1] * h
    cubic = np.polynomial.Polynomial([p0, m0, 3 * (p1 - p0) - 2 * m0 - m1,
                                      2 * (p0 - p1) + m0 + m1])
    s = next(r.real for r in cubic.roots() if abs(r.imag) < 1e-12 and 0 <= r.real <= 1)
    return float(run.t[i] + s * h)


def test_the_pendulum_swings_with_the_closed_form_period():
    """Released at 1 rad, τ = 0, it comes to rest on the other side after 2 K(sin ½)/ω0."""
    robot = load("pendulum", friction=False)
    run = robot.simulate(q0=1.0, duration=1.0, dt=1e-3).run
    omega = np.sqrt(PENDULUM_MGL / PENDULUM_INERTIA)
    assert _first_rest(run) == pytest.approx(2 * _ellipk(np.sin(0.5)) / omega, rel=1e-9)
    assert run.q[0, 0] == 1.0 and np.abs(run.q).max() <= 1.0 + 1e-9


ROBOTS = ["pendulum", "two_link_arm", "ir6", "scara"]


def _pose(robot, rng):
    """A random pose inside the joint limits (±1 where there are none)."""
    lower = np.array([-1.0 if j.lower is None else max(j.lower, -1.0) for j in robot.model.joints])
    upper = np.array([1.0 if j.upper is None else min(j.upper, 1.0) for j in robot.model.joints])
    return rng.uniform(lower, upper)


@pytest.mark.parametrize("friction", [True, False], ids=["friction", "frictionless"])
@pytest.mark.parametrize("integrator", ["rk4", "semi-implicit"])
@pytest.mark.parametrize("name", [*ROBOTS, "mimic_chain"])
def test_gravity_compensation_holds_any_start_pose(name, integrator, friction, rng):
    """τ = g(q): from rest at random poses the arm stays put to 1e-9 rad for 1 s."""
    robot = load(_mimic_chain() if name == "mimic_chain" else name, friction=friction)
    for _ in range(2):
        q0 = _pose(robot, rng)
        run = robot.simulate(q0=q0, duration=1.0, controller="gravity",
                             integrator=integrator).run
        assert np.abs(run.q - q0).max() <= 1e-9
        assert np.abs(run.tau).max() > 0.01  # it does hold something up


def test_gravity_compensation_holds_a_payload_against_a_wrench():
    """With a payload and a wrench at the flange, τ = g(q) + Jᵀ F still holds the pose."""
    robot = load("ir6", payload="3 kg")
    q0 = np.array([0.1, -1.0, 1.2, -0.4, 0.3, 0.2])
    result = robot.simulate(q0=q0, duration=1.0, controller="gravity", frame="tool0",
                            force="20 0 -40 N", moment="0 1 0")
    assert np.abs(result.run.q - q0).max() <= 1e-9
    assert result.inputs["wrench"]["frame"] == "tool0"


def _pd_pendulum(t, e0, kp, kd):
    """The error of I ë + Kd ė + Kp e = 0 from e0 at rest (under-damped)."""
    wn = np.sqrt(kp / PENDULUM_INERTIA)
    zeta = kd / (2 * np.sqrt(kp * PENDULUM_INERTIA))
    wd = wn * np.sqrt(1 - zeta**2)
    return e0 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2)
                                          * np.sin(wd * t)), zeta, wn


def test_pd_gravity_on_the_pendulum_is_the_linear_closed_form():
    """Exact gravity compensation leaves I ë + Kd ė + Kp e = 0: e(t) is the damped
    oscillation, its ζ and ω_n are the summary's, and its log decrement is 2πζ/√(1−ζ²)."""
    robot = load("pendulum", friction=False)
    kp, kd, e0 = 20.0, 1.0, 0.8
    result = robot.simulate(q0=0.3, duration=2.0, controller="pd-gravity", target=1.1,
                            kp=kp, kd=kd)
    run = result.run
    expected, zeta, wn = _pd_pendulum(run.t, e0, kp, kd)
    assert np.abs(run.error[:, 0] - expected).max() < 1e-9
    assert result["damping_ratio"][0] == pytest.approx(zeta, rel=1e-12)
    assert result["natural_frequency"][0] == pytest.approx(wn, rel=1e-12)
    error = run.error[:, 0]
    peaks = [i for i in range(1, len(error) - 1)
             if abs(error[i]) >= abs(error[i - 1]) and abs(error[i]) >= abs(error[i + 1])]
    decrement = np.log(abs(error[peaks[0]]) / abs(error[peaks[2]]))
    assert decrement == pytest.approx(2 * np.pi * zeta / np.sqrt(1 - zeta**2), rel=1e-3)


def test_pd_gravity_two_link_arm_follows_its_linearisation():
    """Near the target the two-link arm's error follows M(q*) ë + Kd ė + Kp e = 0 (the
    matrix exponential of the linear system) to within the neglected O(e²)."""
    robot = load("two_link_arm")
    target, e0 = np.array([0.4, -0.6]), np.array([1e-4, -2e-4])
    kp, kd = np.array([50.0, 20.0]), np.array([5.0, 2.0])
    run = robot.simulate(q0=target - e0, duration=2.0, controller="pd-gravity", target=target,
                         kp=kp, kd=kd).run
    M = mass_matrix(robot.model, target)
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(M, np.diag(kp)), -np.linalg.solve(M, np.diag(kd))]])
    values, vectors = np.linalg.eig(A)
    weights = np.linalg.solve(vectors, np.concatenate([e0, np.zeros(2)]))
    linear = np.real(np.einsum("ij,tj,j->ti", vectors, np.exp(np.outer(run.t, values)), weights))
    assert np.abs(run.error - linear[:, :2]).max() < 1e-3 * np.abs(e0).max()
    assert np.abs(run.error[-1]).max() < 1e-3 * np.abs(e0).max()


def test_default_derivative_gain_damps_critically():
    """Without --kd, Kd = 2√(Kp M_ii): ζ = 1 and the pendulum's error never overshoots."""
    robot = load("pendulum", friction=False)
    result = robot.simulate(q0=0.0, duration=3.0, controller="pd-gravity", target=0.5, kp=40)
    assert result["damping_ratio"][0] == pytest.approx(1.0, rel=1e-12)
    error = result.run.error[:, 0]
    assert (error >= -1e-12).all() and (np.diff(error) <= 1e-15).all()
    assert result["settling_time"][0] == pytest.approx(
        _critical_settling(np.sqrt(40 / PENDULUM_INERTIA)), abs=1.5e-3)


def _critical_settling(wn: float) -> float:
    """When (1 + ω t) e^(−ω t) falls to 0.02, by bisection."""
    low, high = 0.0, 20.0 / wn
    for _ in range(100):
        middle = (low + high) / 2
        low, high = (middle, high) if (1 + wn * middle) * np.exp(-wn * middle) > 0.02 else (
            low, middle)
    return low


def _sine_reference(robot, duration=2.0, step=0.01):
    """q_ref = q0 + a t + b sin(ω t) per joint, with velocities that never vanish."""
    n = len(robot.joints)
    t = np.arange(0.0, duration + step / 2, step)
    q0 = np.linspace(-0.3, 0.3, n)
    a, b, w = np.full(n, 0.4), np.linspace(0.1, 0.2, n), np.linspace(1.0, 1.5, n)

    def at(time):
        time = np.asarray(time)[..., None]
        return (q0 + a * time + b * np.sin(w * time), a + b * w * np.cos(w * time),
                -b * w * w * np.sin(w * time))

    q, qd, qdd = at(t)
    return {"t": t, "q": q, "qd": qd, "qdd": qdd}, at


@pytest.mark.parametrize("name, friction", [("two_link_arm", True), ("ir6", True),
                                            ("scara", False), ("mimic_chain", True)])
def test_computed_torque_tracks_a_reference(name, friction):
    """Started on a reference sampled every 10 ms, computed torque tracks it to 1e-8 rad at
    every step (friction and mimic coupling cancelled by the model)."""
    robot = load(_mimic_chain() if name == "mimic_chain" else name, friction=friction)
    reference, at = _sine_reference(robot)
    run = robot.simulate(controller="computed-torque", reference=reference, kp=100).run
    assert run.t[-1] == pytest.approx(2.0)
    assert np.abs(run.q - at(run.t)[0]).max() < 1e-8


def test_computed_torque_error_decays_as_its_closed_form():
    """From an offset start, ë + Kd ė + Kp e = 0 with Kd = 2√Kp: e(t) = e0 (1 + ωt) e^(−ωt)."""
    robot = load("two_link_arm")
    reference, at = _sine_reference(robot)
    e0 = np.array([0.05, -0.02])
    result = robot.simulate(q0=reference["q"][0] - e0, qd0=reference["qd"][0],
                            controller="computed-torque", reference=reference, kp=64)
    run = result.run
    expected = e0 * ((1 + 8 * run.t) * np.exp(-8 * run.t))[:, None]
    assert np.abs(at(run.t)[0] - run.q - expected).max() < 1e-9
    assert result["damping_ratio"] == pytest.approx([1.0, 1.0])


@pytest.mark.parametrize("name", [*ROBOTS, "mimic_chain"])
def test_unforced_frictionless_energy_drift_is_within_checks_rule(name, rng):
    """τ = 0 without friction, RK4 at 1 ms for 1 s: the energy drifts no more than check's
    D010 allows, and the summary measures the drift as check does."""
    robot = load(_mimic_chain() if name == "mimic_chain" else name, friction=False)
    result = robot.simulate(q0=_pose(robot, rng), duration=1.0)
    run = result.run
    assert run.kinetic.max() > 0.01
    drift = np.abs(run.energy - run.energy[0]).max() / run.kinetic.max()
    assert result.info["energy_drift"] == pytest.approx(drift)
    assert drift <= CheckOptions().drift_limit == ENERGY_DRIFT_LIMIT
    assert not any("energy drifts" in warning for warning in result.warnings)


@pytest.mark.parametrize("name, duration", [("pendulum", 8.0), ("ir6", 2.0), ("scara", 2.0)])
def test_energy_with_friction_decreases_monotonically(name, duration, rng):
    """τ = 0 with the URDF's friction: the energy never rises, to the last joint at rest
    (Coulomb friction holds it there rather than letting it chatter)."""
    robot = load(name)
    q0 = _pose(robot, rng) if name != "pendulum" else np.array([0.3])
    run = robot.simulate(q0=q0, duration=duration, dt=2e-3).run
    assert run.stuck.any()
    scale = np.abs(run.energy).max()
    assert (np.diff(run.energy) <= 1e-12 * scale).all()
    assert run.energy[-1] < run.energy[0] - 0.01 * run.kinetic.max()


def test_coulomb_friction_holds_a_pendulum_it_can_hold():
    """At rest, g(q) = 4.905 sin q against 0.1 N·m of friction: 0.01 rad sticks for good,
    0.05 rad falls."""
    robot = load("pendulum")
    held = robot.simulate(q0=0.01, duration=1.0).run
    assert (held.q == 0.01).all() and held.stuck.all()
    falls = robot.simulate(q0=0.05, duration=0.2).run
    assert falls.q[-1, 0] < 0.04 and not falls.stuck[1:].any()


def _inverse_of(robot, path, tmp_path):
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    out = str(tmp_path / "tau.parquet")
    robot.inverse_trajectory(path, output=out)
    run = (pq.read_table(path) if path.endswith(".parquet") else pacsv.read_csv(path))
    tau = pq.read_table(out)
    return ({name: run.column(f"tau_{name}").to_numpy() for name in robot.joints},
            {name: tau.column(f"tau_{name}").to_numpy() for name in robot.joints})


@pytest.mark.parametrize("name, settings", [
    ("pendulum", {"q0": 1.0}),
    ("two_link_arm", {"q0": "10 deg, 20 deg", "controller": "pd-gravity",
                      "target": "40 deg, -30 deg", "kp": 100}),
    ("ir6", {"q0": [0.1, -1.0, 1.2, -0.4, 0.3, 0.2], "qd0": [0.5, 0.4, 0.3, 0.6, 0.8, 2.0],
             "controller": "gravity", "friction": False}),
    ("mimic_chain", {"q0": "0.3, 0.5", "qd0": "1, 2"}),
], ids=["pendulum", "two_link_arm", "ir6", "mimic_chain"])
@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_inverse_of_a_run_gives_back_its_tau(name, settings, suffix, tmp_path):
    """inverse --trajectory on a simulate run's file (same loads) returns the applied τ."""
    settings = dict(settings)
    robot = load(_mimic_chain() if name == "mimic_chain" else name,
                 friction=settings.pop("friction", True))
    path = str(tmp_path / f"run{suffix}")
    run = robot.simulate(duration=0.5, output=path, **settings).run
    assert not run.stuck.any()
    recorded, computed = _inverse_of(robot, path, tmp_path)
    for joint in robot.joints:
        scale = max(1.0, np.abs(recorded[joint]).max())
        assert np.abs(recorded[joint] - computed[joint]).max() < 1e-9 * scale


def test_saturation_clips_and_counts_each_clipped_row():
    """With saturate, |τ| never exceeds the effort limit; the count is the clipped rows."""
    robot = load("two_link_arm")
    settings = {"q0": "0 0", "duration": 1.0, "controller": "pd-gravity",
                "target": "60 deg, -40 deg", "kp": 800}
    free = robot.simulate(**settings)
    assert any("exceeds its effort limit" in w for w in free.warnings)
    clipped = robot.simulate(saturate=True, **settings)
    limits = np.array([50.0, 20.0])
    assert (np.abs(clipped.run.tau) <= limits).all()
    at_limit = (np.abs(clipped.run.tau) == limits).sum(axis=0)
    assert (clipped["saturated"] == at_limit).all() and at_limit.min() > 0
    assert not any("exceeds its effort limit" in w for w in clipped.warnings)
    assert any("saturated at ±50" in note for note in clipped.notes)


def test_crossing_a_position_limit_is_reported_when_it_happens():
    """The scara's quill (axis −z) falls freely from 0.1 m past its upper limit 0.2 m at
    t = √(2·0.1/g); the warning names the first row after it."""
    robot = load("scara", friction=False)
    result = robot.simulate(q0="0, 0, 0.1, 0", duration=0.3)
    crossing = np.sqrt(2 * 0.1 / 9.81)
    first = np.ceil(crossing / 1e-3) * 1e-3
    assert any(f"'quill' crosses its upper limit 0.2 m at t = {first:g} s" in w
               for w in result.warnings)
    assert result.info["limits_exceeded"]


def test_a_continuous_joint_turns_past_pi():
    """ir6's continuous wrist_3 spun at 10 rad/s counts turns (its angle passes π)."""
    robot = load("ir6", friction=False)
    run = robot.simulate(q0=[0, -1.57, 1.57, 0, 0, 3.0], qd0="wrist_3=10", duration=0.5).run
    assert run.q[-1, 5] > np.pi + 1.0
    assert (np.diff(run.q[:, 5]) > 0).all()


def test_settling_time_is_when_the_error_stays_within_two_percent():
    """Settled at the first row after the last one outside 2 % of |e(0)|; undefined (NaN)
    when e(0) = 0 or the error ends outside the band."""
    t = np.arange(6.0)
    error = np.array([[1.0, 0.0, 1.0], [0.5, 0.0, 0.5], [0.03, 0.0, 0.01],
                      [-0.01, 0.0, 0.01], [0.019, 0.0, 0.01], [0.0, 0.0, 0.5]])
    times = settling_times(t, error)
    assert times[0] == 3.0 and np.isnan(times[1]) and np.isnan(times[2])


def test_a_diverging_run_is_a_model_error_naming_the_time():
    """Explicit Euler with huge gains and a coarse step diverges: an error, no NaN rows."""
    robot = load("two_link_arm")
    with pytest.raises(ModelError, match=r"diverged at t = [0-9.]+ s"):
        robot.simulate(q0="0 0", duration=60, dt=0.1, controller="pd-gravity",
                       target="1 1", kp=1e9, kd=0, integrator="euler")


@pytest.mark.parametrize("settings, message", [
    ({"controller": "pd-gravity"}, "needs --target or --reference"),
    ({"controller": "pd-gravity", "target": "0 0"}, "needs --kp"),
    ({"controller": "gravity", "kp": 10}, "--kp does not go with --controller gravity"),
    ({"controller": "none", "target": "0 0"}, "--target does not go"),
    ({"controller": "pd-gravity", "target": "0 0", "kp": -1}, "gains must be ≥ 0"),
    ({"controller": "pd-gravity", "target": "0 0", "kp": "shoulder=1"}, "no gain for joint elbow"),
    ({"controller": "computed-torque", "target": "0 0", "kp": "100 N*m/rad"},
     "is not a squared rate"),
    ({"controller": "pd-gravity", "target": "0 0", "kp": "100 1/s²"},
     "is not an angular stiffness"),
    ({"dt": "1 kg"}, "not a time"),
    ({"dt": 2.0}, "outside"),
    ({"duration": 7200}, "outside"),
    ({"duration": 3000, "dt": 1e-6}, "at most 1000000"),
    ({"controller": "swing"}, "unknown choice 'swing'"),
    ({"integrator": "leapfrog"}, "unknown choice 'leapfrog'"),
])
def test_bad_settings_are_input_errors(settings, message):
    """Missing, clashing or ill-dimensioned settings are one-line input errors."""
    robot = load("two_link_arm")
    arguments = {"q0": "0 0", "duration": 1.0, **settings}
    with pytest.raises(InputError, match=message):
        robot.simulate(**arguments)


def test_gains_take_one_value_per_joint_or_units():
    """Kp "100" (all), "100, 50", "shoulder=100, elbow=50" and N·m/deg read alike."""
    robot = load("two_link_arm")
    base = {"q0": "0 0", "duration": 0.01, "controller": "pd-gravity", "target": "0.1 0.1"}
    per_joint = robot.simulate(kp="100, 50", kd="3 N*m*s/rad, 2 Nms/rad", **base)
    named = robot.simulate(kp="elbow=50, shoulder=100", kd=[3, 2], **base)
    in_degrees = robot.simulate(kp=f"{100 * np.pi / 180} N*m/deg, {50 * np.pi / 180} Nm/deg",
                                kd={"shoulder": 3, "elbow": 2}, **base)
    for other in (named, in_degrees):
        assert np.allclose(other.run.tau, per_joint.run.tau, rtol=1e-12, atol=1e-12)
    assert per_joint.inputs["simulation"]["kp"] == [100.0, 50.0]


def test_base_values_need_a_floating_base():
    """A base pose or twist for a fixed-base robot is an input error, not ignored."""
    robot = load("quadruped")
    with pytest.raises(InputError, match="--base-pose needs a floating base"):
        robot.simulate(q0=np.zeros(len(robot.joints)), duration=0.1, base_pose="0 0 1 0 0 0")
