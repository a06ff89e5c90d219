"""What check measures for reports: findings with evidence, against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file, check_file_result, check_paths
from robodyn.description.samples import samples_dir
from robodyn.model import Payload

G = 9.81
# two_link_arm.urdf: point-like masses at the tips, angles from the horizontal
M1, M2, L1, L2 = 1.0, 0.5, 1.0, 0.8


def sample(name: str) -> str:
    return str(samples_dir() / f"{name}.urdf")


def collected(name: str, **options):  # type: ignore[no-untyped-def]
    return check_file_result(sample(name), CheckOptions(collect=True, **options))


def test_result_has_the_findings_check_file_gives(variant):
    """A FileResult's findings are check_file's; the runner's report keeps every result."""
    path = variant("ir6", '<mass value="2.3"/>', '<mass value="2300"/>')
    options = CheckOptions()
    result = check_file_result(path, options)
    assert result.findings == check_file(path, options) and result.verdict == "warnings"
    report = check_paths([path, sample("pendulum")], options)
    assert [r.path for r in report.results] == report.files
    assert report.results[1].verdict == "pass" and report.results[1].findings == []


def test_unreadable_file_has_findings_and_no_evidence(tmp_path):
    """A file that does not parse: its structure finding, an empty evidence."""
    path = tmp_path / "broken.urdf"
    path.write_text("<robot name='r'><link name='a'>")
    result = check_file_result(str(path), CheckOptions(collect=True))
    assert result.verdict == "errors" and result.evidence == {} and result.description is None


def test_where_the_smallest_eigenvalue_occurs_is_where_it_is():
    """The pose stored for the smallest eigenvalue of M has that eigenvalue, the smallest
    over the samples (recomputed by Pinocchio and numpy directly)."""
    import pinocchio as pin

    result = collected("ir6")
    evidence = result.evidence
    smallest = -evidence["measured"]["min_eigenvalue_negated"]
    model = pin.buildModelFromUrdf(sample("ir6"))
    data = model.createData()

    def lowest(positions: np.ndarray) -> float:
        q = pin.neutral(model)
        for name, value in zip(["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2"],
                               positions, strict=False):
            joint = model.joints[model.getJointId(name)]
            q[joint.idx_q] = value
        wrist = model.joints[model.getJointId("wrist_3")]
        q[wrist.idx_q:wrist.idx_q + 2] = np.cos(positions[5]), np.sin(positions[5])
        M = pin.crba(model, data, q)
        return float(np.linalg.eigvalsh(np.triu(M) + np.triu(M, 1).T)[0])

    assert lowest(evidence["where"]["min_eigenvalue_negated"]) == pytest.approx(smallest,
                                                                                rel=1e-9)
    assert min(lowest(p) for p in evidence["poses"]) == pytest.approx(smallest, rel=1e-9)
    assert evidence["spectrum"].shape == (16, 6)


def test_gravity_sign_numbers_tell_the_signs_apart():
    """g(q) matches ∂V/∂q to rounding and −∂V/∂q by twice its size: the sign test works."""
    measured = collected("two_link_arm").evidence["measured"]
    assert measured["gravity_gradient_error"] < 1e-6
    assert measured["gravity_gradient_flipped"] == pytest.approx(2.0, rel=1e-4)


def test_invalid_inertia_marks_the_identities_and_simulation_not_judged(variant):
    """With an I003 link, the evidence says the identities and the run were not judged."""
    path = variant("ir6", 'izz="0.012705"', 'izz="0.4"')
    evidence = check_file_result(path, CheckOptions(collect=True)).evidence
    assert "identities" in evidence["skipped"] and "simulation" in evidence["skipped"]
    assert "simulation" not in evidence


def test_holding_envelope_of_the_two_link_arm_is_the_closed_form():
    """Each joint's envelope is the min/max of the Lagrangian g(q) over the sampled poses
    of the other joint, at every grid position."""
    evidence = collected("two_link_arm").evidence
    holding, poses = evidence["holding"], evidence["poses"]
    q1, q2 = holding["positions"]

    def g(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return ((M1 + M2) * G * L1 * np.cos(a) + M2 * G * L2 * np.cos(a + b),
                M2 * G * L2 * np.cos(a + b))

    shoulder = g(q1[:, None], poses[None, :, 1])[0]
    elbow = g(poses[None, :, 0], q2[:, None])[1]
    low, high = holding["bare"]
    assert np.allclose(low[0], shoulder.min(axis=1), atol=1e-12)
    assert np.allclose(high[0], shoulder.max(axis=1), atol=1e-12)
    assert np.allclose(low[1], elbow.min(axis=1), atol=1e-12)
    assert np.allclose(high[1], elbow.max(axis=1), atol=1e-12)
    assert holding["loaded"] is None


def test_holding_envelope_with_a_payload_adds_its_weight():
    """A 2 kg payload at the tip adds 2 g (L1 cos q1 + L2 cos(q1 + q2)) to the shoulder."""
    evidence = collected("two_link_arm", payload=Payload(2.0, "tip")).evidence
    holding, poses = evidence["holding"], evidence["poses"]
    q1 = holding["positions"][0][:, None]
    q2 = poses[None, :, 1]
    loaded = ((M1 + M2) * G * L1 * np.cos(q1) + M2 * G * L2 * np.cos(q1 + q2)
              + 2.0 * G * (L1 * np.cos(q1) + L2 * np.cos(q1 + q2)))
    assert np.allclose(holding["loaded"][1][0], loaded.max(axis=1), atol=1e-11)
    assert np.allclose(holding["loaded"][0][0], loaded.min(axis=1), atol=1e-11)


def test_capacity_per_joint_of_the_scara():
    """Only the quill carries the payload's weight: 200 / 9.81 − 0.8 kg; the others ∞."""
    payload = collected("scara", payload=Payload(1.0, "tool0")).evidence["payload"]
    per_joint = dict(zip(payload["names"], payload["per_joint"], strict=True))
    assert per_joint["quill"] == pytest.approx(200 / 9.81 - 0.8, rel=1e-12)
    assert all(np.isinf(v) for name, v in per_joint.items() if name != "quill")
    assert payload["peak_with"][2] == pytest.approx((0.8 + 1.0) * 9.81, rel=1e-12)


def test_inventory_totals_at_the_reference_pose():
    """two_link_arm at q = 0 (stretched along x): 6.5 kg, of which 1.5 kg moves; the
    centres of mass from the tip masses; each link's numbers as the URDF gives them."""
    evidence = collected("two_link_arm").evidence
    totals = evidence["totals"]
    assert totals["mass"] == pytest.approx(6.5) and totals["moving_mass"] == pytest.approx(1.5)
    assert np.allclose(totals["moving_com"], [(M1 * L1 + M2 * (L1 + L2)) / 1.5, 0, 0])
    assert np.allclose(totals["com"], [(M1 * L1 + M2 * (L1 + L2)) / 6.5, 0, 0])
    links = {row["name"]: row for row in evidence["links"]}
    assert links["link1"]["com"] == (1.0, 0.0, 0.0) and not links["base"]["moving"]
    side = (6 * 0.0005 / 0.5) ** 0.5  # the cube with the sphere's moments: a² = 6 I / m
    assert links["link2"]["density"] == pytest.approx(0.5 / side**3, rel=1e-12)


def test_plain_check_collects_no_report_extras():
    """Without collect, no holding envelope or model tables are computed."""
    evidence = check_file_result(sample("ir6"), CheckOptions()).evidence
    assert "holding" not in evidence and "links" not in evidence
    assert "measured" in evidence and "where" in evidence
