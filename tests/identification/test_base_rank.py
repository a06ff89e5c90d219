"""The rank decision of the base parameters (identification/base.py): a URDF angle rounded
to four decimals (xarm7's rpy="1.5708") makes no extra base parameter, and no genuine one
of ir6, panda or ur5 is lost (the count equals an SVD rank at the same tolerance)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.calc.identify import _drivers
from robodyn.identification import base, fit
from robodyn.identification.excitation import Bounds, Fourier, optimise
from robodyn.identification.regressor import layout, prior_parameters, regressor
from robodyn.model import RobotModel
from support_identify import IR6

from support import corpus_urdf

XARM7 = "xarm_description/urdf/xarm7.urdf"
FAMILY = Fourier(harmonics=3, base_frequency=0.2, duration=5.0)


def _exact(tmp_path: Path) -> Path:
    """xarm7 with every rounded ±1.5708 replaced by ±π/2 to double precision."""
    text = corpus_urdf(XARM7).read_text()
    exact, count = re.subn(r"(?<![\d.])1\.5708(?![\d])", repr(math.pi / 2), text)
    assert count >= 6, count
    path = tmp_path / "xarm7_exact.urdf"
    path.write_text(exact)
    return path


def _structure(path: Path | str) -> tuple[base.BaseSet, RobotModel, np.ndarray]:
    """The base set of a robot (unit RMS torque, speed and acceleration for the sizes)."""
    model = robodyn.load(str(path)).model
    where = layout(model)
    n = len(model.joints)
    scale = fit.parameter_scale(where, prior_parameters(model, where), np.ones(n),
                                np.ones(n), np.ones(n), _drivers(model, where))
    return base.structure(model, where, scale), model, scale


def _svd_rank(path: Path | str, seed: int) -> int:
    """The rank of the column-normalised regressor of other random states, by SVD at
    `RANK_TOLERANCE` (columns below `ZERO_SHARE` of the largest, at their sizes: zero)."""
    _, model, scale = _structure(path)
    where = layout(model)
    rng = np.random.default_rng(seed)
    lower = np.array([-np.pi if j.lower is None else j.lower for j in model.joints])
    upper = np.array([np.pi if j.upper is None else j.upper for j in model.joints])
    q = lower + (upper - lower) * rng.random((200, len(lower)))
    qd, qdd = rng.normal(size=q.shape), rng.normal(size=q.shape)
    qd[::5] = 0.0
    Y = regressor(model, where, q, qd, qdd).reshape(-1, where.size)
    norms = np.linalg.norm(Y, axis=0)
    kept = norms * scale > base.ZERO_SHARE * (norms * scale).max()
    values = np.linalg.svd(Y[:, kept] / norms[kept], compute_uv=False)
    return int(np.sum(values > base.RANK_TOLERANCE * values[0]))


def test_a_rounded_right_angle_adds_no_base_parameter(tmp_path):
    """xarm7 as shipped (rpy 1.5708) has as many base parameters as with exact π/2, and
    that count is the SVD rank of the exact robot's regressor."""
    rounded, _, _ = _structure(corpus_urdf(XARM7))
    exact, _, _ = _structure(_exact(tmp_path))
    assert len(rounded.independent) == len(exact.independent)
    assert len(exact.independent) == _svd_rank(_exact(tmp_path), seed=5)


@pytest.mark.parametrize("robot", ["ir6", "panda", "ur5"])
def test_no_identifiable_parameter_is_lost(robot):
    """The base count equals the SVD rank at the same tolerance on other random states."""
    path = {"ir6": IR6, "panda": corpus_urdf("panda_description/urdf/panda.urdf"),
            "ur5": corpus_urdf("ur_description/urdf/ur5_robot.urdf")}[robot]
    found, _, _ = _structure(path)
    assert len(found.independent) == _svd_rank(path, seed=7)


def _excite_condition(path: Path | str) -> tuple[float, int]:
    """excite's optimised condition number and base column count for a robot."""
    robot = robodyn.load(str(path))
    joints = robot.model.joints
    lower = np.array([j.lower for j in joints])
    upper = np.array([j.upper for j in joints])
    middle, half = (lower + upper) / 2, 0.9 * (upper - lower) / 2
    bounds = Bounds(middle - half, middle + half, 0.9 * np.array([j.velocity for j in joints]),
                    np.full(len(joints), np.inf))
    samples = np.arange(60) * FAMILY.duration / 60
    found = optimise(robot.model, FAMILY, bounds, samples, seed=0, max_iterations=5)
    return found.condition, found.base_columns


def test_excite_condition_does_not_see_the_rounding(tmp_path):
    """excite's condition number on xarm7 as shipped is within 2× of the exact-π/2
    robot's, with the same number of base columns (it was 1e6 against 14)."""
    rounded, rounded_columns = _excite_condition(corpus_urdf(XARM7))
    exact, exact_columns = _excite_condition(_exact(tmp_path))
    assert rounded_columns == exact_columns
    assert 0.5 < rounded / exact < 2.0
    assert exact < 1e3


def test_a_sized_choice_that_fails_at_unit_norm_falls_back(rng):
    """Columns a, a + 1e-6·e and b with b's size 1e-8: the sizes' pivots would take a and
    its near copy; the decision keeps rank 2 with a unit-norm choice (one of a, a', and
    b), and R is the factor of the chosen columns times `factor`."""
    a, e, b = rng.standard_normal((3, 50))
    Y = np.column_stack([a, a + 1e-6 * e, b])
    R, pivots, rank, factor = base.independent_columns(Y, np.array([1.0, 1.0, 1e-8]))
    assert rank == 2 and 2 in pivots[:rank]
    Q = np.linalg.qr(Y[:, pivots] * factor[pivots])[0]
    assert np.allclose(np.abs(Q.T @ (Y[:, pivots] * factor[pivots])), np.abs(R), atol=1e-9)
