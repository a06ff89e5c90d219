"""Reading a recorded run: `robodyn inverse ir6 --trajectory RUN.mcap` against a
hand-written rosbags script, on a bag of N JointState messages (ir6, 1 kHz).

The script ("bare") is what one writes with rosbags' documented API: AnyReader with a
default typestore, one `deserialize` per message, numpy.gradient for q̈, one
rneaInParallel call, a Parquet writer. robodyn does more (Savitzky–Golay fits, the
measured-torque comparison and friction fit, checks on every message). Both run as fresh
processes, interleaved; the ratio of the medians and the peak memory are printed, and
the model torques the two wrote are compared (robodyn runs with --no-friction, as the
script has none; they then differ by the q̈ methods only).

    python benchmarks/bag.py [--messages 100000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
from _common import interleaved, median, robodyn_executable

BARE = """
import sys
from pathlib import Path
import numpy as np
import pinocchio as pin
import pyarrow as pa
import pyarrow.parquet as pq
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore
model = pin.buildModelFromUrdf(sys.argv[1])
names = sys.argv[4].split(",")
t, q, v, e = [], [], [], []
with AnyReader([Path(sys.argv[2])], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as r:
    connections = [c for c in r.connections if c.topic == "/joint_states"]
    for connection, _, raw in r.messages(connections=connections):
        msg = r.deserialize(raw, connection.msgtype)
        order = [list(msg.name).index(n) for n in names]
        t.append(msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec)
        q.append(msg.position[order]); v.append(msg.velocity[order]); e.append(msg.effort[order])
t, q, v = np.array(t) - t[0], np.array(q), np.array(v)
a = np.gradient(v, t, axis=0)
config = np.column_stack([q[:, :5], np.cos(q[:, 5]), np.sin(q[:, 5])])  # wrist_3: continuous
pool = pin.ModelPool(model, 2)
tau = np.asarray(pin.rneaInParallel(2, pool, *(np.asfortranarray(x.T) for x in (config, v, a)))).T
columns = {"t": t} | {f"tau_{n}": tau[:, i].copy() for i, n in enumerate(names)}
pq.write_table(pa.table(columns), sys.argv[3])
"""


def write_bag(path: Path, messages: int) -> list[str]:
    """An ir6 bag of `messages` JointStates (positions, velocities, efforts) at 1 kHz."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from bag_support import write_joint_state_bag

    names = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]
    t = np.arange(messages) / 1000
    phase = t[:, None] * (1 + 0.1 * np.arange(6))
    write_joint_state_bag(path, "mcap-file", t, names, 0.5 * np.sin(phase),
                          0.5 * np.cos(phase), 3 * np.cos(phase))
    return names


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--messages", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    from robodyn.description.samples import resolve_robot

    urdf = str(resolve_robot("ir6")[0])
    folder = Path(tempfile.mkdtemp())
    try:
        bag = folder / "run.mcap"
        names = write_bag(bag, args.messages)
        script = folder / "bare.py"
        script.write_text(BARE)
        runs = interleaved({
            "robodyn": [robodyn_executable(), "inverse", urdf, "--trajectory", str(bag),
                        "-o", str(folder / "a.parquet"), "--format", "json", "--no-friction"],
            "bare": [sys.executable, str(script), urdf, str(bag), str(folder / "b.parquet"),
                     ",".join(names)],
        }, args.repeats)
        import pyarrow.parquet as pq

        a, b = pq.read_table(folder / "a.parquet"), pq.read_table(folder / "b.parquet")
        gap = max(float(np.abs(a.column(f"tau_{n}").to_numpy() - b.column(f"tau_{n}").to_numpy()
                                ).max()) for n in names)
        ours = median([s for s, _ in runs["robodyn"]])
        theirs = median([s for s, _ in runs["bare"]])
        print(f"{args.messages} messages: robodyn {ours:.2f} s "
              f"({max(m for _, m in runs['robodyn']):.0f} MB), bare rosbags script "
              f"{theirs:.2f} s ({max(m for _, m in runs['bare']):.0f} MB): "
              f"ratio {ours / theirs:.2f}; torques differ by at most {gap:.2g} N·m")
    finally:
        shutil.rmtree(folder)


if __name__ == "__main__":
    main()
