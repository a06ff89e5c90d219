"""robodyn.diff is blind to the order of elements in a file: its sampled poses and
searches run in Pinocchio's joint order, and its capacity is check's own search (against
an independent Pinocchio search)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import minimize

import robodyn
from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file_result
from robodyn.description.samples import samples_dir
from robodyn.model import Payload

from support import corpus_urdf

IR6 = (samples_dir() / "ir6.urdf").read_text()
HEAVY = IR6.replace('<mass value="2.3"/>', '<mass value="4.6"/>')
UR5 = corpus_urdf("ur_description/urdf/ur5_robot.urdf").read_text()
UR5_FOREARM = UR5.replace('<mass value="2.275"/>', '<mass value="3.0"/>')


def reordered(text: str) -> str:
    """The same robot with its <joint> and <link> elements, and each link's children,
    in reverse order."""
    root = ET.fromstring(text)
    kids = list(root)
    for kid in kids:
        root.remove(kid)
    joints = [k for k in kids if k.tag == "joint"][::-1]
    links = [k for k in kids if k.tag == "link"][::-1]
    for kid in joints + [k for k in kids if k.tag not in ("joint", "link")] + links:
        root.append(kid)
    for link in root.iter("link"):
        children = list(link)
        for child in children:
            link.remove(child)
        for child in children[::-1]:
            link.append(child)
    return ET.tostring(root, encoding="unicode")


def write(folder, name: str, text: str) -> str:  # type: ignore[no-untyped-def]
    """A URDF file in `folder`."""
    path = folder / name
    path.write_text(text)
    return str(path)


def check_capacity(path: str) -> float:
    """`check`'s payload capacity (P003) at the end effector [kg]."""
    evidence = check_file_result(path, CheckOptions(payload=Payload(1.0))).evidence
    return float(evidence["payload"]["capacity"][0])


def independent_capacity(text: str, frame: str) -> float:
    """The least payload capacity at `frame` over the joint ranges [kg], by Pinocchio
    alone: 3000 seeded samples, then L-BFGS-B on each joint's bound from its 3 lowest."""
    model = pin.buildModelFromXML(text)
    data = model.createData()
    fid = model.getFrameId(frame)
    lower = np.maximum(model.lowerPositionLimit, -2 * np.pi)
    upper = np.minimum(model.upperPositionLimit, 2 * np.pi)

    def bounds(q: np.ndarray) -> np.ndarray:
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        jacobian = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        lever = jacobian[:3].T @ np.array([0.0, 0.0, 9.81])  # the 1 kg's holding torque
        out = np.full(model.nv, np.inf)
        loaded = np.abs(lever) > 1e-12
        out[loaded] = (model.effortLimit[loaded] - np.sign(lever[loaded]) * g[loaded]) \
            / np.abs(lever[loaded])
        return np.where(np.abs(g) > model.effortLimit, 0.0, out)

    poses = np.random.default_rng(20260101).uniform(lower, upper, (3000, model.nq))
    sampled = np.array([bounds(q) for q in poses])
    best = float(sampled.min())
    for joint in np.flatnonzero(np.isfinite(sampled.min(axis=0))):
        for start in np.argsort(sampled[:, joint])[:3]:
            found = minimize(lambda q, j=joint: bounds(q)[j], poses[start], method="L-BFGS-B",
                             bounds=list(zip(lower, upper, strict=True)))
            best = min(best, float(bounds(found.x).min()))
    return best


def test_the_capacity_is_checks_and_an_independent_searchs(tmp_path):
    """diff's old and new payload capacity are check's (UR5, and UR5 with a 3 kg
    forearm), and within 1e-3 kg of an independent Pinocchio search."""
    old, new = write(tmp_path, "ur5.urdf", UR5), write(tmp_path, "forearm.urdf", UR5_FOREARM)
    capacity = robodyn.diff(old, new, check=False).capacity
    assert capacity["frame"] == "tool0"
    assert capacity["old"] == check_capacity(old)
    assert capacity["new"] == check_capacity(new)
    assert capacity["old"] == pytest.approx(independent_capacity(UR5, "tool0"), abs=1e-3)
    assert capacity["new"] == pytest.approx(independent_capacity(UR5_FOREARM, "tool0"),
                                            abs=1e-3)
    assert capacity["new"] < capacity["old"]


def consequences(result: robodyn.DiffResult) -> dict[str, object]:
    """Every consequence of a diff, by joint name (poses too), order-free."""
    names = result.joint_names
    return {
        "mass": result.mass, "com": result.com, "condition": result.condition,
        "capacity": {k: v for k, v in result.capacity.items() if not k.endswith("_q")},
        "capacity_q": {k: dict(zip(names, v, strict=True)) for k, v in
                       result.capacity.items() if k.endswith("_q")},
        "worst": {w.joint: (w.delta, w.relative, dict(zip(names, w.q, strict=True)))
                  for w in result.gravity["worst"]},
    }


@pytest.mark.parametrize("text", [IR6, UR5], ids=["ir6", "ur5"])
def test_a_reordered_file_changes_nothing(tmp_path, text):
    """A file against its copy with the elements reversed: no change, and every
    consequence's Δ exactly 0 (worst Δg, capacity, cond M)."""
    result = robodyn.diff(write(tmp_path, "a.urdf", text),
                          write(tmp_path, "b.urdf", reordered(text)), check=False)
    assert result.changes == []
    assert all(w.delta == 0.0 for w in result.gravity["worst"])
    assert result.capacity["old"] is not None
    assert result.capacity["new"] == result.capacity["old"]
    assert result.condition["new"] == result.condition["old"]
    assert result.mass[0] == result.mass[1] and result.com[0] == result.com[1]


def test_a_change_gives_the_same_numbers_in_either_files_order(tmp_path):
    """ir6 → heavy forearm, and the same two files reordered: bit-identical
    consequences (the searches and their poses, by joint name)."""
    plain = robodyn.diff(write(tmp_path, "a.urdf", IR6), write(tmp_path, "b.urdf", HEAVY),
                         check=False)
    turned = robodyn.diff(write(tmp_path, "c.urdf", reordered(IR6)),
                          write(tmp_path, "d.urdf", reordered(HEAVY)), check=False)
    assert turned.joint_names == plain.joint_names[::-1]
    assert consequences(turned) == consequences(plain)
    assert any(w.delta != 0 for w in plain.gravity["worst"])


def test_q_is_by_each_files_joint_order_mapped_by_name(tmp_path):
    """--q is the new file's joint order, placed on the old robot by name: a file
    against its reordered copy has Δg = 0 at q, either way round."""
    q = np.array([0.3, -0.7, 1.1, 0.2, -0.4, 0.5])
    plain, turned = write(tmp_path, "a.urdf", IR6), write(tmp_path, "b.urdf", reordered(IR6))
    forward = robodyn.diff(plain, turned, q=q[::-1].tolist(), check=False)
    back = robodyn.diff(turned, plain, q=q.tolist(), check=False)
    assert forward.joint_names == back.joint_names[::-1]
    for result in (forward, back):
        assert result.gravity["delta"] == [0.0] * 6
        assert result.com[0] == result.com[1]
    assert forward.gravity["new"] == back.gravity["new"][::-1]
    model = pin.buildModelFromXML(IR6)
    angles: list[float] = []
    for joint, angle in zip(list(model.joints)[1:], q, strict=True):
        angles += [np.cos(angle), np.sin(angle)] if joint.nq == 2 else [angle]
    expected = pin.computeGeneralizedGravity(model, model.createData(), np.array(angles))
    assert np.allclose(back.gravity["new"], expected, rtol=1e-12, atol=1e-12)


def test_checks_samples_are_blind_to_the_files_order(tmp_path):
    """check draws its poses in Pinocchio's joint order: UR5 and its reordered copy
    sample the same poses (by joint name), so the capacity is the same."""
    plain = write(tmp_path, "a.urdf", UR5)
    turned = write(tmp_path, "b.urdf", reordered(UR5))
    first = check_file_result(plain, CheckOptions(payload=Payload(1.0))).evidence["payload"]
    second = check_file_result(turned, CheckOptions(payload=Payload(1.0))).evidence["payload"]
    assert np.array_equal(first["poses"], second["poses"][:, ::-1])
    assert second["capacity"][0] == pytest.approx(first["capacity"][0], rel=1e-12)
