"""MuJoCo as the independent engine for floating bases and contacts (a test helper).

The URDF's root gets a free joint; each contact is a site on its link and a CONNECT
(point) or WELD (6d) equality to a world site at the same pose. MuJoCo's equality forces
are soft (regularised by R); f = A⁻¹ (A + R) f_soft, with A = J M⁻¹ Jᵀ, undoes that, so
its rigid contact forces can be compared to ~1e-12. Conventions: MuJoCo's free-joint
qpos is x y z qw qx qy qz, its qvel is [ṗ world, ω local], its generalized base force
[f world, m local]; Pinocchio's v and forces are all in base axes.
"""

from __future__ import annotations

import re

import numpy as np

from support import _write_inertias


def floating_model(urdf_text: str, contact_links=(), kinds=(), q=None, robot=None):
    """A MuJoCo model with a free root joint and contacts welded where they are at q."""
    import mujoco

    text = re.sub(r"<(visual|collision)\b.*?</\1>|<(visual|collision)\b[^>]*/>", "", urdf_text,
                  flags=re.S)
    placeholder = re.sub(r"<inertia\b[^>]*/>", '<inertia ixx="1" iyy="1" izz="1" ixy="0" '
                         'ixz="0" iyz="0"/>', text)
    placeholder = re.sub(r'<mass\s+value="[^"]*"\s*/>', '<mass value="1"/>', placeholder)
    placeholder = re.sub(r"(<robot\b[^>]*>)", r'\1<mujoco><compiler discardvisual="true" '
                         r'balanceinertia="false" fusestatic="false"/></mujoco>', placeholder,
                         count=1)
    spec = mujoco.MjSpec.from_string(placeholder)
    spec.worldbody.first_body().add_freejoint(name="root")
    anchors = []
    for link, kind in zip(contact_links, kinds, strict=True):
        spec.body(link).add_site(name=f"c_{link}", pos=[0, 0, 0])
        anchors.append(spec.worldbody.add_site(name=f"w_{link}", pos=[0, 0, 0]))
        equality = spec.add_equality(
            type=mujoco.mjtEq.mjEQ_CONNECT if kind == "point" else mujoco.mjtEq.mjEQ_WELD,
            objtype=mujoco.mjtObj.mjOBJ_SITE, name1=f"c_{link}", name2=f"w_{link}")
        equality.name = f"c_{link}"
        equality.solref = [1.0, 1.0]
    if contact_links and q is not None:
        # put each world site where its foot is, as MuJoCo computes it, before the final
        # compile (equalities between sites keep the anchors they were compiled with)
        first = spec.compile()
        data = state(first, robot, q)
        for link, anchor in zip(contact_links, anchors, strict=True):
            source = first.site(f"c_{link}").id
            anchor.pos = data.site_xpos[source].tolist()
            quaternion = np.zeros(4)
            mujoco.mju_mat2Quat(quaternion, data.site_xmat[source])
            anchor.quat = quaternion.tolist()
    model = spec.compile()
    _write_inertias(model, text)
    model.dof_damping[:] = 0.0
    model.dof_armature[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.jnt_limited[:] = 0
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    if not contact_links:
        model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    return model


def _rotation(q):
    x, y, z, w = q[3:7]
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def state(model, robot, q, v=None, a=None, force=None):
    """MjData at Pinocchio's (q, v, a) of robodyn's model `robot` (by joint name); `force`
    (Pinocchio's generalized force) as qfrc_applied; then mj_inverse when `a` is given,
    else mj_forward."""
    import mujoco

    pin_model = robot.model
    data = mujoco.MjData(model)
    R = _rotation(q)
    data.qpos[:7] = [*q[:3], q[6], q[3], q[4], q[5]]
    dofs = dof_map(model, robot)
    if v is not None:
        data.qvel[dofs] = v
        data.qvel[0:3] = R @ v[0:3]
    if a is not None:
        data.qacc[dofs] = a
        data.qacc[0:3] = R @ (a[0:3] + np.cross(v[3:6], v[0:3]))
    for index in range(2, pin_model.njoints):
        joint = model.joint(pin_model.names[index])
        start = pin_model.joints[index].idx_q
        if pin_model.joints[index].nq == 2:  # a continuous joint: Pinocchio's (cos θ, sin θ)
            data.qpos[joint.qposadr[0]] = np.arctan2(q[start + 1], q[start])
        else:
            data.qpos[joint.qposadr[0]] = q[start]
    if force is not None:
        applied = np.array(force, dtype=float)
        applied[0:3] = R @ applied[0:3]
        data.qfrc_applied[dofs] = applied
    if a is not None:
        mujoco.mj_inverse(model, data)  # qfrc_inverse for the given qacc
    else:
        mujoco.mj_forward(model, data)
    return data


def dof_map(model, robot):
    """MuJoCo's dof address of each of Pinocchio's velocity indices."""
    pin_model = robot.model
    index = np.zeros(pin_model.nv, dtype=int)
    index[:6] = np.arange(6)
    for joint in range(2, pin_model.njoints):
        index[pin_model.joints[joint].idx_v] = model.joint(pin_model.names[joint]).dofadr[0]
    return index


def site_jacobian(model, data, site, kind):
    """A site's world-axes Jacobian: 3 rows (point) or 6 (6d)."""
    import mujoco

    jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jp, jr, model.site(site).id)
    return jp if kind == "point" else np.vstack([jp, jr])


def contact_forces(model, data, links, kinds):
    """Per contact, MuJoCo's rigid force (and moment) on the robot, world axes, de-regularised."""
    import mujoco

    n = data.nefc
    J = data.efc_J.reshape(n, model.nv).copy()
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    A = J @ np.linalg.solve(M, J.T)
    rigid = np.linalg.lstsq(A, (A + np.diag(data.efc_R)) @ data.efc_force, rcond=1e-12)[0]
    forces = []
    for link, kind in zip(links, kinds, strict=True):
        equality = model.equality(f"c_{link}").id
        rows = np.where((data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY)
                        & (data.efc_id == equality))[0]
        Js = site_jacobian(model, data, f"c_{link}", kind)
        forces.append(np.linalg.lstsq(Js.T, J[rows].T @ rigid[rows], rcond=None)[0])
    return forces
