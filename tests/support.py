"""Helpers shared by the tests: the sample robots, the example-robot-data corpus, MuJoCo."""

from __future__ import annotations

import importlib.util
import re
import sys
import sysconfig
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from robodyn.description.samples import samples_dir

#: tests/, its data/ folder, and the repository's root (the folder holding src/ and tests/)
TESTS = Path(__file__).resolve().parent
DATA = TESTS / "data"
ROOT = TESTS.parent
#: names of the hostile robot of the report tests (the `hostile` fixture): markup, a script,
#: mathtext and a comment end, which every output must keep as text
EVIL_LINK = "<script>alert(1)</script>"
EVIL_JOINT = "$\\alpha$ <b>elbow</b> & -->"


def benchmark(name: str) -> ModuleType:
    """benchmarks/NAME.py as a module, leaving neither benchmarks/ on sys.path nor its
    scripts in sys.modules: they are named like packages (`identify` is pre-commit's
    file-type library, `diff` a common word), and one left behind shadows them for every
    later test of the worker (pre-commit's manifest test once skipped for that). A
    script that imports a sibling (`from identify import …`) gets it while it loads."""
    folder = ROOT / "benchmarks"
    spec = importlib.util.spec_from_file_location(f"benchmarks_{name}", folder / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    before, path = set(sys.modules), list(sys.path)
    sys.path.insert(0, str(folder))
    try:
        spec.loader.exec_module(module)
    finally:
        sys.path[:] = path  # as it was, whatever the script added (identify_figaroh does)
        for key in set(sys.modules) - before:
            if Path(getattr(sys.modules[key], "__file__", None) or "/").parent == folder:
                del sys.modules[key]
    return module


def normalized(text: str) -> str:
    """Output with the versions of robodyn and Pinocchio blanked, and numbers at the level
    of rounding (exponent −9 or below: they differ with the CPU and BLAS) shown as ≈0, for
    golden files."""
    text = re.sub(r"(robodyn|pinocchio)(\W{1,4})\d+\.\d+\.\d+", r"\1\2X", text)
    return re.sub(r"-?\d+(?:\.\d+)?e-(?:0?9|[1-9]\d)\b", "≈0", text)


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


def stock_xacro(path: Path, packages: dict[str, Path], **args: str) -> str:
    """Stock xacro's expansion of a trusted file, in this process, with `$(find NAME)`
    mapped onto `packages` (stock xacro needs ROS's ament index for it)."""
    import xacro
    import xacro.substitution_args as substitution

    saved = substitution._eval_find, dict(substitution._eval_dict)

    def find(name: str) -> str:
        return str(packages[name])

    substitution._eval_find = find
    substitution._eval_dict["find"] = find
    try:
        return xacro.process_file(str(path), mappings=dict(args)).toprettyxml(indent="  ")
    finally:
        substitution._eval_find = saved[0]
        substitution._eval_dict.clear()
        substitution._eval_dict.update(saved[1])


def sample(name: str) -> Path:
    """A bundled robot's URDF."""
    return samples_dir() / f"{name}.urdf"


def mujoco_model(urdf_text: str, any_inertia: bool = False):  # type: ignore[no-untyped-def]
    """MuJoCo's model of a URDF: shapes dropped, inertias as written, no passive forces.

    Damping, armature and friction loss are zeroed and constraints (mimic equalities among
    them) and contacts disabled, so that MuJoCo computes the rigid-body dynamics of the
    uncoupled model. With `any_inertia`, inertias MuJoCo refuses to compile are replaced by
    placeholders and the URDF's own (read by yourdfpy, an independent parser) are written
    into the compiled model, which MuJoCo then computes with as they are.
    """
    import mujoco

    text = re.sub(r"<(visual|collision)\b.*?</\1>|<(visual|collision)\b[^>]*/>", "", urdf_text,
                  flags=re.S)
    original = text
    if any_inertia:
        text = re.sub(r"<inertia\b[^>]*/>", '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" '
                      'iyz="0"/>', text)
        text = re.sub(r'<mass\s+value="[^"]*"\s*/>', '<mass value="1"/>', text)
    text = re.sub(r"(<robot\b[^>]*>)", r'\1<mujoco><compiler discardvisual="true" '
                  r'balanceinertia="false" fusestatic="false"/></mujoco>', text, count=1)
    model = mujoco.MjModel.from_xml_string(text)
    if any_inertia:
        _write_inertias(model, original)
    model.dof_damping[:] = 0.0
    model.dof_armature[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.opt.disableflags |= (mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
                               | mujoco.mjtDisableBit.mjDSBL_CONTACT)
    return model


def _yourdfpy(urdf_text: str):  # type: ignore[no-untyped-def]
    """yourdfpy's reading of a URDF text (no meshes)."""
    import io

    import yourdfpy

    return yourdfpy.URDF.load(io.BytesIO(urdf_text.encode()), load_meshes=False,
                              build_scene_graph=False)


def _write_inertias(model, urdf_text: str) -> None:  # type: ignore[no-untyped-def]
    """The URDF's inertials (per yourdfpy) into a compiled MuJoCo model's bodies."""
    import mujoco

    for link in _yourdfpy(urdf_text).robot.links:
        inertial = link.inertial
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, link.name)
        if inertial is None or inertial.mass is None or body < 0:
            continue
        origin = np.eye(4) if inertial.origin is None else np.asarray(inertial.origin)
        tensor = origin[:3, :3] @ np.asarray(inertial.inertia) @ origin[:3, :3].T
        moments, axes = np.linalg.eigh(tensor)
        if np.linalg.det(axes) < 0:
            axes[:, 0] *= -1
        quaternion = np.zeros(4)
        mujoco.mju_mat2Quat(quaternion, axes.flatten())
        model.body_mass[body] = inertial.mass
        model.body_ipos[body] = origin[:3, 3]
        model.body_iquat[body] = quaternion
        model.body_inertia[body] = moments
        model.body_sameframe[body] = 0


def coupling(urdf_text: str, names: list[str], mujoco_model_):  # type: ignore[no-untyped-def]
    """G and the offset of each MuJoCo dof: q_dof = G q_user + offset, from the URDF's
    <mimic> tags read by yourdfpy (chains followed), independently of robodyn."""
    joints = {j.name: j for j in _yourdfpy(urdf_text).robot.joints}
    G = np.zeros((mujoco_model_.nv, len(names)))
    offset = np.zeros(mujoco_model_.nv)
    for joint in joints.values():
        if joint.type == "fixed":
            continue
        multiplier, shift, current = 1.0, 0.0, joint
        while current.mimic is not None:
            step_m = 1.0 if current.mimic.multiplier is None else float(current.mimic.multiplier)
            step_o = 0.0 if current.mimic.offset is None else float(current.mimic.offset)
            multiplier, shift = multiplier * step_m, shift + multiplier * step_o
            current = joints[current.mimic.joint]
        dof = mujoco_model_.joint(joint.name).dofadr[0]
        G[dof, names.index(current.name)] = multiplier
        offset[dof] = shift
    return G, offset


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


_ATTRIBUTE = re.compile(r"""([\w:-]+)\s*=\s*("[^"]*"|'[^']*')""")


def changed_values(original: str, fixed: str) -> list[tuple[str, str, str]]:
    """(attribute, old, new) of each attribute value that differs between two texts,
    asserting that nothing else does: the text around the values is identical, the line
    count equal, and only <mass value> and <inertia i..> values changed."""
    assert original.count("\n") == fixed.count("\n")
    assert original.count("\r") == fixed.count("\r")
    before, after = _ATTRIBUTE.split(original), _ATTRIBUTE.split(fixed)
    assert len(before) == len(after)
    changed = []
    for index in range(0, len(before) - 1, 3):  # text, name, quoted value, text, ...
        assert before[index] == after[index], (before[index], after[index])
        assert before[index + 1] == after[index + 1]
        old, new = before[index + 2], after[index + 2]
        if old != new:
            assert re.fullmatch(r"value|i[xyz][xyz]", before[index + 1]), before[index + 1]
            changed.append((before[index + 1], old[1:-1], new[1:-1]))
    assert before[-1] == after[-1]
    return changed


def piercing_point(edges: np.ndarray, triangle: np.ndarray,
                   inside: float = 0.0) -> np.ndarray | None:
    """Where an edge of one triangle (3, 3) passes through the inside of another, by plain
    linear algebra (the edge's crossing of the plane, then its barycentric coordinates,
    each above `inside`), or None: the independent check of mesh self-intersections."""
    normal = np.cross(triangle[1] - triangle[0], triangle[2] - triangle[0])
    frame = np.array([triangle[1] - triangle[0], triangle[2] - triangle[0], normal]).T
    for start, stop in ((0, 1), (1, 2), (2, 0)):
        p, q = edges[start], edges[stop]
        dp, dq = normal @ (p - triangle[0]), normal @ (q - triangle[0])
        if dp * dq < 0:
            x = p + (q - p) * dp / (dp - dq)
            u, v, _ = np.linalg.solve(frame, x - triangle[0])
            if min(u, v, 1 - u - v) > inside:
                return x
    return None
