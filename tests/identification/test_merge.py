"""identification.merge: a link's parameters, the fixed links a body carries, and the
pseudo-inertia that decides whether parameters are physical."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.description.load import parse_description
from robodyn.identification import merge as M
from robodyn.identification.regressor import layout
from robodyn.model import build_model

ARM = """<robot name="arm"><link name="base"/>
<link name="arm"><inertial><origin xyz="0.1 0 0" rpy="0 0 0.3"/><mass value="2"/>
<inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/></inertial></link>
<link name="hand"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/>
<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<link name="tip"/>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
<joint name="wrist" type="fixed"><parent link="arm"/><child link="hand"/>
<origin xyz="0.3 0 0"/></joint>
<joint name="tcp" type="fixed"><parent link="hand"/><child link="tip"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def arm():
    return build_model(parse_description(ARM.encode(), "arm.urdf"))


def test_a_body_is_its_link_plus_what_its_fixed_links_carry(arm):
    """Pinocchio merges the hand into the arm's body: the link's own parameters plus the
    carried ones are the body's, and the hand and tip are what is welded to it."""
    where = layout(arm)
    own = M.link_parameters(arm.description.link("arm"))
    carried = M.carried_parameters(arm, where)
    body = np.asarray(arm.model.inertias[1].toDynamicParameters())
    np.testing.assert_allclose(own + carried[0], body, atol=1e-15)
    hand = pin.Inertia(0.5, np.array([0.3, 0, 0.05]), 0.001 * np.eye(3))
    np.testing.assert_allclose(carried[0], hand.toDynamicParameters(), atol=1e-15)
    assert M.carries_fixed_links(arm, where) == {"arm": ["hand", "tip"]}


def test_parameters_and_urdf_inertials_round_trip(arm):
    """inertial_of(link_parameters(link)): the mass, the COM and the tensor rotated by the
    origin's rpy, about the COM, in link axes."""
    found = M.inertial_of(M.link_parameters(arm.description.link("arm")))
    assert found.mass == pytest.approx(2.0) and found.com == pytest.approx((0.1, 0, 0))
    rotation = pin.rpy.rpyToMatrix(0, 0, 0.3)
    tensor = rotation @ np.diag([0.02, 0.03, 0.04]) @ rotation.T
    assert found.inertia == pytest.approx((tensor[0, 0], tensor[0, 1], tensor[0, 2],
                                           tensor[1, 1], tensor[1, 2], tensor[2, 2]))
    assert found.principal() == pytest.approx([0.02, 0.03, 0.04])


def test_the_pseudo_inertia_is_definite_exactly_for_realisable_bodies():
    """A solid box is realisable (J ≻ 0); moments breaking the triangle inequality or a
    negative mass are not (Wensing et al. 2017); J's trace-mass entry is m."""
    box = pin.Inertia.FromBox(3.0, 0.2, 0.3, 0.4)
    J = M.pseudo_inertia(box.toDynamicParameters())
    assert J[3, 3] == pytest.approx(3.0) and np.linalg.eigvalsh(J).min() > 0
    bad = np.asarray(box.toDynamicParameters()).copy()
    bad[4] = bad[6] + bad[9] + 0.01  # Ixx > Iyy + Izz: no density has it
    assert np.linalg.eigvalsh(M.pseudo_inertia(bad)).min() < 0
    negative = np.asarray(box.toDynamicParameters()) * -1
    assert np.linalg.eigvalsh(M.pseudo_inertia(negative)).min() < 0
