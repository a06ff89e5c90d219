"""calc/robot_like.py: `RobotLike` is what `Robot` is (every member, same kind and
parameters), and the modules that take it do not import robot.py (the imports point one
way, as its docstring says)."""

from __future__ import annotations

import ast
import inspect

import numpy as np
import pytest

from robodyn.calc import joint_listing, simulation, trajectories
from robodyn.calc.robot import Robot
from robodyn.calc.robot_like import RobotLike
from robodyn.description.load import load_description
from robodyn.model import Loads, RobotModel, build_model

MEMBERS = ("name", "joints", "values", "inputs")


def _declared(name: str):  # type: ignore[no-untyped-def]
    return inspect.getattr_static(RobotLike, name)


@pytest.mark.parametrize("member", MEMBERS)
def test_robot_has_every_member_of_the_protocol(member):
    """Each property of RobotLike is a property of Robot, each method a method with the
    same parameters, in order, with the same defaults."""
    declared, actual = _declared(member), inspect.getattr_static(Robot, member)
    if isinstance(declared, property):
        assert isinstance(actual, property)
        return
    want, got = inspect.signature(declared), inspect.signature(actual)
    assert [(p.name, p.kind, p.default) for p in want.parameters.values()] == [
        (p.name, p.kind, p.default) for p in got.parameters.values()]


def test_the_protocol_declares_what_robot_instances_carry():
    """RobotLike's attributes (model, loads, source) are set on a Robot; the protocol
    lists no member Robot lacks."""
    assert set(RobotLike.__annotations__) == {"model", "loads", "source"}
    declared = {name for name in vars(RobotLike)
                if not name.startswith("_") and name not in RobotLike.__annotations__}
    assert declared == set(MEMBERS)
    model = build_model(load_description("pendulum"))
    robot = Robot(model, Loads())
    assert isinstance(robot.model, RobotModel) and isinstance(robot.loads, Loads)
    assert robot.source == model.description.path
    assert robot.name == "pendulum" and robot.joints == ["pivot"]
    np.testing.assert_array_equal(robot.values("30 deg", "q"), [np.pi / 6])


@pytest.mark.parametrize("module", [simulation, trajectories, joint_listing])
def test_modules_taking_a_robot_like_do_not_import_robot(module):
    """simulation, trajectories and joint_listing import nothing from calc/robot.py, which
    calls them (anywhere in the file, not only at the top)."""
    tree = ast.parse(inspect.getsource(module))
    imported = {alias.name for node in ast.walk(tree) if isinstance(node, ast.Import)
                for alias in node.names}
    imported |= {str(node.module) for node in ast.walk(tree)
                 if isinstance(node, ast.ImportFrom)}
    imported |= {f"{node.module}.{alias.name}" for node in ast.walk(tree)
                 if isinstance(node, ast.ImportFrom) for alias in node.names}
    assert "robodyn.calc.robot" not in imported
    assert "robodyn.calc.robot_like.RobotLike" in imported
