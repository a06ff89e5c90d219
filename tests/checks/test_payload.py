"""Payload rules against the SCARA's closed form: the quill holds (0.8 kg + m) g ≤ 200 N."""

from __future__ import annotations

import pytest

from robodyn.description.samples import samples_dir
from robodyn.findings import Severity
from robodyn.model import Payload

from check_support import only

SCARA = str(samples_dir() / "scara.urdf")


def test_capacity_is_exact():
    """P003: the largest payload is 200 / 9.81 − 0.8 kg, limited by the quill."""
    (f,) = only(SCARA, "P003", payload=Payload(1.0, "tool0"))
    assert f"is {200 / 9.81 - 0.8:.4g} kg, limited by joint 'quill'" in f.message


def test_holding_torque_added_is_reported():
    """P001: 5 kg on the quill adds 5 g N of holding force."""
    (f,) = only(SCARA, "P001", payload=Payload(5.0, "tool0"))
    assert f.severity == Severity.INFO and f"quill {5 * 9.81:.4g}" in f.message


@pytest.mark.parametrize("mass, exceeded", [(19.0, False), (20.0, True)])
def test_effort_limit_exceeded_at_the_joint(mass, exceeded):
    """P002 fires just above the capacity, not just below."""
    found = only(SCARA, "P002", payload=Payload(mass, "tool0"))
    assert bool(found) == exceeded
    if exceeded:
        assert found[0].subject == "quill" and found[0].severity == Severity.WARNING


def _evidence(path: str, payload: Payload, **options):  # type: ignore[no-untyped-def]
    """The payload evidence of one check run."""
    from robodyn.checks.options import CheckOptions
    from robodyn.checks.runner import check_file_result

    return check_file_result(path, CheckOptions(payload=payload, **options)).evidence["payload"]


def test_capacity_of_the_planar_arm_is_its_closed_form_worst_case():
    """Two-link arm, 1 kg point loads at the tip: the worst pose is the arm straight out,
    horizontal, where the shoulder holds g (m1 l1 + m2 (l1 + l2)) + m g (l1 + l2) ≤ 50 N·m:
    m = (50 − 9.81 · 1.9) / (9.81 · 1.8), below any of the 16 samples."""
    import numpy as np

    g, l1, l2, m1, m2 = 9.81, 1.0, 0.8, 1.0, 0.5
    exact = (50 - g * (m1 * l1 + m2 * (l1 + l2))) / (g * (l1 + l2))
    elbow = (20 - g * m2 * l2) / (g * l2)
    assert exact < elbow  # the shoulder binds
    path = str(samples_dir() / "two_link_arm.urdf")
    evidence = _evidence(path, Payload(1.0, "tip"))
    mass, joint = evidence["capacity"]
    assert joint == "shoulder" and mass == pytest.approx(exact, rel=1e-7)
    assert evidence["capacity_sampled"] > exact * 1.001  # the samples alone overstate it
    q1, q2 = evidence["capacity_pose"]
    assert abs(np.cos(q1)) == pytest.approx(1, abs=1e-6) and np.cos(q2) == pytest.approx(
        1, abs=1e-6)
    (f,) = only(path, "P003", payload=Payload(1.0, "tip"))
    assert f"is {exact:.4g} kg, limited by joint 'shoulder'" in f.message
    assert "searched: 16 sampled poses + L-BFGS-B descent on each loaded joint's bound" in \
        f.message


def _panda_sampled_capacity(path: str, mass_frame: str, count: int, seed: int) -> float:
    """The smallest payload capacity over `count` seeded random poses in the joint limits,
    by Pinocchio directly: g₀ from computeGeneralizedGravity, g₁ of a 1 kg point mass at
    the frame from its world-aligned Jacobian, g₁ = g Jz."""
    import numpy as np
    import pinocchio as pin

    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    frame = model.getFrameId(mass_frame)
    rng = np.random.default_rng(seed)
    poses = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit,
                        (count, model.nq))
    limits, worst = model.effortLimit, np.inf
    for q in poses:
        g0 = pin.computeGeneralizedGravity(model, data, q)
        jacobian = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        g1 = 9.81 * jacobian[2]
        loaded = np.abs(g1) > 1e-12
        bound = (limits[loaded] - np.sign(g1[loaded]) * g0[loaded]) / np.abs(g1[loaded])
        worst = min(worst, float(bound.min()))
    return worst


def test_panda_capacity_is_no_higher_than_twenty_thousand_random_poses():
    """panda, 3 kg at panda_hand_tcp: 16 samples alone say 4.04 kg; the search from them
    finds a pose at or below the minimum over 20 000 random poses (3.28–3.30 kg by
    Pinocchio directly), and the capacity there is what Pinocchio computes at that pose."""
    import numpy as np
    import pinocchio as pin

    from support import corpus_urdf

    path = str(corpus_urdf("panda_description/urdf/panda.urdf"))
    evidence = _evidence(path, Payload(3.0, "panda_hand_tcp"))
    mass, joint = evidence["capacity"]
    sampled = _panda_sampled_capacity(path, "panda_hand_tcp", 20_000, 20261212)
    assert evidence["capacity_sampled"] > 4.0 > sampled
    assert mass <= sampled * (1 + 1e-6), (mass, sampled)
    assert mass > 0.9 * sampled  # a real pose's capacity, not a collapse to 0
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    q = np.asarray(evidence["capacity_pose"])
    assert np.all(q >= model.lowerPositionLimit - 1e-12)
    assert np.all(q <= model.upperPositionLimit + 1e-12)
    g0 = pin.computeGeneralizedGravity(model, data, q)
    jacobian = pin.computeFrameJacobian(model, data, q, model.getFrameId("panda_hand_tcp"),
                                        pin.LOCAL_WORLD_ALIGNED)
    j = model.names.tolist().index(joint) - 1
    g1 = 9.81 * jacobian[2, j]
    assert (model.effortLimit[j] - np.sign(g1) * g0[j]) / abs(g1) == pytest.approx(mass,
                                                                                  rel=1e-9)
