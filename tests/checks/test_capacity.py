"""The capacity search's pieces: its gravity and ∂g/∂q against Pinocchio's own calls and
finite differences, and the few-joint descent against the full one."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.checks import capacity as C
from robodyn.checks.sampling import sample_positions
from robodyn.description.load import load_description, parse_description
from robodyn.dynamics.terms import gravity_torques
from robodyn.model import Payload, build_model

from support import corpus_urdf


def _agrees_with_pinocchio(model, q: np.ndarray) -> None:  # type: ignore[no-untyped-def]
    """`gravity_and_derivative` at q: g is `gravity_torques`' (computeGeneralizedGravity)
    and ∂g/∂q its central differences."""
    g, d = C.gravity_and_derivative(model, q)
    np.testing.assert_allclose(g, gravity_torques(model, q), rtol=0, atol=1e-12)
    h = 1e-6
    numeric = np.column_stack([
        (gravity_torques(model, q + h * e) - gravity_torques(model, q - h * e)) / (2 * h)
        for e in np.eye(len(q))])
    np.testing.assert_allclose(d, numeric, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("robot", ["ir6", "scara", "two_link_arm"])
def test_gravity_and_derivative_are_pinocchios(robot):
    """g from the derivative pass's `data.g` is computeGeneralizedGravity's (through
    `gravity_torques`), and ∂g/∂q matches central differences of it."""
    model = build_model(load_description(robot))
    rng = np.random.default_rng(3)
    lower, upper = model.model.lowerPositionLimit, model.model.upperPositionLimit
    for _ in range(3):
        q = rng.uniform(np.maximum(lower, -3), np.minimum(upper, 3))[: len(model.joints)]
        _agrees_with_pinocchio(model, q)


def test_gravity_derivative_follows_continuous_joints():
    """A corpus robot with continuous joints (its derivative is by the angle, through the
    (cos, sin) pair): ∂g/∂q still matches the differences of g."""
    path = corpus_urdf("kinova_description/robots/kinova.urdf")
    model = build_model(load_description(str(path)))
    assert any(j.type == "continuous" for j in model.joints)
    _agrees_with_pinocchio(model, np.random.default_rng(5).uniform(-1, 1, len(model.joints)))


def _chain(joints: int) -> str:
    """A serial arm, joints alternately about y and x, 0.1 m apart, 1 kg links."""
    parts = ['<robot name="c"><link name="l0"/>']
    for i in range(1, joints + 1):
        axis = "0 1 0" if i % 2 else "1 0 0"
        parts.append(f'<link name="l{i}"><inertial><origin xyz="0 0 0.05"/>'
                     '<mass value="1"/><inertia ixx="0.001" iyy="0.001" izz="0.0005" '
                     'ixy="0" ixz="0" iyz="0"/></inertial></link>'
                     f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/>'
                     f'<child link="l{i}"/><origin xyz="0 0 0.1"/><axis xyz="{axis}"/>'
                     '<limit effort="500" velocity="2" lower="-2" upper="2"/></joint>')
    return "".join(parts) + "</robot>"


def test_the_lowest_joints_decide_a_long_chains_capacity():
    """28 loaded joints: descending the MOST whose sampled bound is lowest finds the full
    search's capacity, at a lower bound than the samples', and says it searched fewer."""
    description = parse_description(_chain(29).encode(), "chain.urdf")
    bare = build_model(description, mimic=False)
    unit = build_model(description, mimic=False, payload=Payload(1.0))
    limits = C.effort_limits(bare)
    poses = sample_positions(bare, 16, 0)
    g0, g1 = C.sampled_gravity(bare, unit, poses)
    few = C.worst_case(bare, unit, limits, poses, g0, g1)
    full = C.worst_case(bare, unit, limits, poses, g0, g1, most=None)
    assert few is not None and full is not None
    assert few.mass == pytest.approx(full.mass, rel=1e-9)
    assert few.mass < few.sampled * 0.999
    assert f"the bounds of the {C.MOST} of 28 loaded joints lowest there" in few.method
    assert f"({2 * C.MOST} descents)" in few.method and "(56 descents)" in full.method
