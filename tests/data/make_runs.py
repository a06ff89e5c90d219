"""Write the recorded runs the README's examples read (run from the repository root):

    python tests/data/make_runs.py

- ir6_run.mcap: ir6 moving for 6 s, /joint_states at 100 Hz (position, velocity,
  effort). The efforts are MuJoCo's inverse dynamics of the URDF plus the URDF's own
  viscous and Coulomb friction plus white noise of 0.05 N·m (seeded): what a robot whose
  URDF is right would record.
- ir6_state.yaml: one message as `ros2 topic echo --once /joint_states` prints it, of
  ir6 at rest with efforts of MuJoCo's gravity torques plus the same noise.
- ir6_heavy_forearm.urdf: ir6 with the mass of forearm_link doubled (2.3 → 4.6 kg): a
  URDF that is wrong in one place.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from bag_support import T0, write_joint_state_bag  # noqa: E402
from support import mujoco_model, mujoco_state, sample  # noqa: E402

NAMES = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]
DAMPING = np.array([0.4, 0.4, 0.3, 0.1, 0.1, 0.1])  # ir6's <dynamics>
FRICTION = np.array([2.0, 2.0, 1.5, 0.5, 0.5, 0.5])
SIGMA = 0.05


def motion(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two sines per joint about a bent pose, and their derivatives."""
    j = np.arange(6)
    amplitude = np.array([0.8, 0.5, 0.6, 0.5, 0.5, 0.5])  # within the velocity limits
    w1, w2 = 2 * np.pi * (0.2 + 0.07 * j), 2 * np.pi * (0.9 + 0.13 * j)
    s1, s2 = t[:, None] * w1 + j, t[:, None] * w2 + 2 * j
    q = (amplitude * np.sin(s1) + 0.25 * amplitude * np.sin(s2)
         + np.array([0, -1.2, 1.0, 0, 0.5, 0]))
    qd = amplitude * w1 * np.cos(s1) + 0.25 * amplitude * w2 * np.cos(s2)
    qdd = -amplitude * w1**2 * np.sin(s1) - 0.25 * amplitude * w2**2 * np.sin(s2)
    return q, qd, qdd


def rigid_torques(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """MuJoCo's mj_inverse of ir6 (damping zeroed) at each state."""
    import mujoco

    model = mujoco_model(sample("ir6").read_text())
    out = np.empty_like(q)
    for k in range(len(q)):
        data, dofs = mujoco_state(model, NAMES, q[k], qd[k], qdd[k])
        mujoco.mj_inverse(model, data)
        out[k] = data.qfrc_inverse[dofs]
    return out


def echo(stamp: int, position: np.ndarray, effort: np.ndarray) -> str:
    """One JointState as `ros2 topic echo` prints it."""
    lines = ["header:", "  stamp:", f"    sec: {stamp // 10**9}",
             f"    nanosec: {stamp % 10**9}", "  frame_id: ''", "name:"]
    lines += [f"- {name}" for name in NAMES] + ["position:"]
    lines += [f"- {v!r}" for v in position.tolist()] + ["velocity:"]
    lines += ["- 0.0"] * len(NAMES) + ["effort:"] + [f"- {v!r}" for v in effort.tolist()]
    return "\n".join(lines) + "\n---\n"


def main() -> None:
    rng = np.random.default_rng(7)
    t = np.arange(601) / 100
    q, qd, qdd = motion(t)
    effort = (rigid_torques(q, qd, qdd) + DAMPING * qd + FRICTION * np.sign(qd)
              + rng.normal(0, SIGMA, q.shape))
    target = HERE / "ir6_run.mcap"
    target.unlink(missing_ok=True)
    write_joint_state_bag(target, "mcap-file", t, NAMES, q, qd, effort)
    pose = np.radians([[0.0, -60.0, 80.0, 0.0, 30.0, 0.0]])
    zero = np.zeros_like(pose)
    held = rigid_torques(pose, zero, zero)[0] + rng.normal(0, SIGMA, 6)
    (HERE / "ir6_state.yaml").write_text(echo(T0 + 123_456_789, pose[0], held))
    text = sample("ir6").read_text()
    heavy = text.replace('<mass value="2.3"/>', '<mass value="4.6"/>', 1)
    assert heavy.count('<mass value="4.6"/>') == 1 and '"forearm_link"' in heavy
    (HERE / "ir6_heavy_forearm.urdf").write_text(heavy.replace('name="ir6"',
                                                               'name="ir6_heavy_forearm"', 1))


if __name__ == "__main__":
    main()
