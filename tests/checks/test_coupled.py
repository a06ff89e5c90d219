"""D011, robots with mimic joints: the coupled model's mass matrix Gᵀ M G judged over the
sampled poses, against Gᵀ M G built here from Pinocchio's own CRBA on the URDF (mimic
tags ignored) and G read off the <mimic> tags by hand."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.checks.context import Target
from robodyn.checks.coupled import check_coupled
from robodyn.checks.options import CheckOptions
from robodyn.checks.sampling import sample_positions
from robodyn.description.load import parse_description
from robodyn.model import build_model

_I = '<inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.004"/>'


def _chain(mimic2: str = "", mimic3: str = "") -> str:
    """base ─j1→ a ─j2→ b ─j3→ c, joints about y, y and z, links 0.3 m apart."""
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="{p}"/><child link="{c}"/>'
        f'<origin xyz="{0.3 * (i > 1)} 0 0"/><axis xyz="{axis}"/>'
        f'<limit lower="-2" upper="2" effort="1" velocity="1"/>{mimic}</joint>'
        for i, p, c, axis, mimic in [(1, "base", "a", "0 1 0", ""), (2, "a", "b", "0 1 0", mimic2),
                                     (3, "b", "c", "0 0 1", mimic3)])
    links = "".join(f'<link name="{n}"><inertial><origin xyz="0.15 0 0"/><mass value="{m}"/>'
                    f'{_I}</inertial></link>' for n, m in [("a", 1), ("b", 0.5), ("c", 0.3)])
    return f'<robot name="chain"><link name="base"/>{links}{joints}</robot>'


MIMIC = _chain('<mimic joint="j1" multiplier="2" offset="0.1"/>')
#: q_full = G q + offset, G from the <mimic> tag: j2 = 2·j1 + 0.1
G = np.array([[1.0, 0.0], [2.0, 0.0], [0.0, 1.0]])


def _target(text: str, samples: int = 4, **options) -> tuple[Target, np.ndarray]:
    """The target with its model of independent joints, as the runner builds it, and
    the sampled poses the dynamics checks would judge."""
    description = parse_description(text.encode(), "chain.urdf", lenient=True)
    robot = build_model(description, mimic=False)
    target = Target("chain.urdf", description, robot, CheckOptions(**options))
    return target, sample_positions(robot, samples, 0)


def _coupled_matrices(poses: np.ndarray) -> list[np.ndarray]:
    """Gᵀ M G at each pose, the mimic joint moved to follow j1, M by Pinocchio directly."""
    model = pin.buildModelFromXML(MIMIC)  # mimic tags ignored: three independent joints
    data = model.createData()
    matrices = []
    for pose in poses:
        q = np.array([pose[0], 2 * pose[0] + 0.1, pose[2]])
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        matrices.append(G.T @ M @ G)
    return matrices


def test_the_coupled_models_condition_is_that_of_gt_m_g():
    """One D011 note naming the mimic relation and the pose count; the evidence holds the
    largest condition number and negated smallest eigenvalue of Gᵀ M G over the poses."""
    target, poses = _target(MIMIC)
    (finding,) = check_coupled(target, poses)
    matrices = _coupled_matrices(poses)
    spectra = [np.linalg.eigvalsh(M) for M in matrices]
    condition = max(s[-1] / s[0] for s in spectra)
    measured = target.evidence["coupled"]
    assert measured["coupled_condition"] == pytest.approx(condition, rel=1e-9)
    assert measured["coupled_min_eigenvalue_negated"] == pytest.approx(
        max(-s[0] for s in spectra), rel=1e-9)
    where = target.evidence["coupled_where"]["coupled_condition"]
    assert any(np.array_equal(where, pose) for pose in poses)
    assert finding.rule == "D011" and finding.subject is None
    assert finding.message.startswith("1 mimic joint (j2 = 2·j1 + 0.1): D001–D010 judged ")
    assert f"over the same {len(poses)} poses" in finding.message
    assert f"condition number up to {condition:.3g}" in finding.message


def test_an_ill_conditioned_coupled_model_is_d003_of_the_coupled_model():
    """With a condition limit below Gᵀ M G's, D003 is reported for the coupled model, at
    the joint of its weakest eigenvector (a coupled-model joint), before the D011 note."""
    target, poses = _target(MIMIC, condition_limit=1.0001)
    d003, d011 = check_coupled(target, poses)
    assert (d003.rule, d011.rule) == ("D003", "D011")
    assert "M of the coupled model has condition number" in d003.message
    worst = target.evidence["coupled_where"]["coupled_condition"]
    M = _coupled_matrices([worst])[0]
    weakest = ["j1", "j3"][int(np.argmax(np.abs(np.linalg.eigh(M)[1][:, 0])))]
    assert d003.subject == weakest
    line = target.description.joint(weakest).line
    assert d003.line == line is not None


def test_a_robot_without_mimic_joints_gets_nothing():
    """No mimic joint, or no model: no finding, no evidence."""
    target, poses = _target(_chain())
    assert list(check_coupled(target, poses)) == [] and "coupled" not in target.evidence
    target.robot = None
    assert list(check_coupled(target, poses)) == []


def test_mimics_that_cannot_be_coupled_are_a_note():
    """j2 and j3 mimicking each other: the coupled model cannot be built; D011 says so
    with the reason, and that every joint was judged independent."""
    target, poses = _target(_chain('<mimic joint="j3"/>', '<mimic joint="j2"/>'))
    (finding,) = check_coupled(target, poses)
    assert finding.rule == "D011"
    assert "the mimic joints cannot be coupled (" in finding.message
    assert "follow each other in a cycle" in finding.message
    assert finding.message.endswith("every joint was judged independent")
    assert "coupled" not in target.evidence
