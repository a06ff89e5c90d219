"""Helpers shared by the tests: the sample robots, the example-robot-data corpus, MuJoCo."""

from __future__ import annotations

import re
import sysconfig
from pathlib import Path

import numpy as np
import pytest

from robodyn.io.samples import samples_dir


def normalized(text: str) -> str:
    """Output with the versions of robodyn and Pinocchio blanked, for golden files."""
    return re.sub(r"(robodyn|pinocchio)(\W{1,4})\d+\.\d+\.\d+", r"\1\2X", text)


def corpus_dir() -> Path:
    """The robots/ folder of the example-robot-data package (a test dependency)."""
    base = Path(sysconfig.get_paths()["purelib"])
    return base / "cmeel.prefix" / "share" / "example-robot-data" / "robots"


def corpus_urdf(relative: str) -> Path:
    """One URDF of the corpus, skipping the test when the package is absent."""
    path = corpus_dir() / relative
    if not path.is_file():
        pytest.fail(f"example-robot-data is a test dependency; {path} is missing")
    return path


def sample(name: str) -> Path:
    """A bundled robot's URDF."""
    return samples_dir() / f"{name}.urdf"


def mujoco_model(urdf_text: str):  # type: ignore[no-untyped-def]
    """MuJoCo's model of a URDF: shapes dropped, inertias as written, no passive forces.

    Damping, armature and friction loss are zeroed and constraints and contacts disabled,
    so that MuJoCo computes the same rigid-body dynamics robodyn does.
    """
    import mujoco

    text = re.sub(r"<(visual|collision)\b.*?</\1>|<(visual|collision)\b[^>]*/>", "", urdf_text,
                  flags=re.S)
    text = re.sub(r"(<robot\b[^>]*>)", r'\1<mujoco><compiler discardvisual="true" '
                  r'balanceinertia="false" fusestatic="false"/></mujoco>', text, count=1)
    model = mujoco.MjModel.from_xml_string(text)
    model.dof_damping[:] = 0.0
    model.dof_armature[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.opt.disableflags |= (mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
                               | mujoco.mjtDisableBit.mjDSBL_CONTACT)
    return model


def mujoco_state(model, names, q, v, a=None):  # type: ignore[no-untyped-def]
    """A MjData at user joint values (per robodyn joint name), and the dof addresses."""
    import mujoco

    data = mujoco.MjData(model)
    dofs = []
    for i, name in enumerate(names):
        joint = model.joint(name)
        data.qpos[joint.qposadr[0]] = q[i]
        data.qvel[joint.dofadr[0]] = v[i]
        if a is not None:
            data.qacc[joint.dofadr[0]] = a[i]
        dofs.append(int(joint.dofadr[0]))
    return data, np.array(dofs)
