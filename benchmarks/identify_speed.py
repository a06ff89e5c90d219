"""identify's wall time, whole process: a 20,000-sample synthetic run of panda's 7 arm
joints (example-robot-data; the fingers held), measured torques from Pinocchio's rnea of
a perturbed panda plus friction, rotor inertia and noise.

Two runs: 200 Hz with measured q̇ (numpy.gradient-free Savitzky–Golay q̈), and 1 kHz
with jittered stamps (0.7–1.3 ms) and q only (the uneven local fits). Each is timed as
fresh, interleaved processes; with `--against SRC` the same command with another
checkout's src first on PYTHONPATH runs interleaved with this one (a before/after on a
loaded machine). Goal: ≤ 10 s per run on the 2-core machine.

    python benchmarks/identify_speed.py [--repeats 3] [--against /path/to/other/src]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import pinocchio as pin
from _common import corpus_dir, installed_environment, median, run_process

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from support_identify import configuration, perturbed

SAMPLES = 20_000
ARM = [f"panda_joint{i}" for i in range(1, 8)]


def _motion(t: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """q, q̇, q̈ (N, 7): five sines per joint, 0.1–0.5 Hz."""
    q, qd, qdd = (np.zeros((len(t), 7)) for _ in range(3))
    for j in range(7):
        for k in range(1, 6):
            w = 2 * np.pi * 0.1 * k * rng.uniform(0.9, 1.1)
            a, p = 0.1 * rng.uniform(0.5, 1.5) / np.sqrt(k), rng.uniform(0, 2 * np.pi)
            q[:, j] += a * np.sin(w * t + p)
            qd[:, j] += a * w * np.cos(w * t + p)
            qdd[:, j] -= a * w * w * np.sin(w * t + p)
    return q, qd, qdd


def write_runs(folder: Path) -> tuple[Path, list[Path]]:
    """panda.urdf (meshes resolved) and the two runs."""
    source = corpus_dir() / "panda_description" / "urdf" / "panda.urdf"
    text = source.read_text().replace("package://example-robot-data/robots/panda_description",
                                      str(source.parents[1]))
    robot = folder / "panda.urdf"
    robot.write_text(text)
    rng = np.random.default_rng(1)
    model = pin.buildModelFromXML(perturbed(text, rng))
    model.armature = np.r_[rng.uniform(0.05, 0.3, 7), 0, 0]
    data = model.createData()
    damping, friction = rng.uniform(0.2, 2, 7), rng.uniform(0.2, 2, 7)
    runs = []
    for name, times in (("even", np.arange(SAMPLES) / 200.0),
                        ("jittered", np.cumsum(rng.uniform(0.0007, 0.0013, SAMPLES)))):
        q, qd, qdd = _motion(times - times[0], rng)
        held = np.zeros(2)
        tau = np.array([pin.rnea(model, data, configuration(model, np.r_[q[i], held]),
                                 np.r_[qd[i], held], np.r_[qdd[i], held])[:7]
                        for i in range(SAMPLES)])
        tau += damping * qd + friction * np.sign(qd) + rng.normal(0, 0.05, tau.shape)
        columns = ["t", *(f"q_{j}" for j in ARM)]
        blocks = [times[:, None], q + rng.normal(0, 1e-5, q.shape)]
        if name == "even":
            columns += [f"qd_{j}" for j in ARM]
            blocks.append(qd + rng.normal(0, 1e-3, qd.shape))
        columns += [f"tau_{j}" for j in ARM]
        blocks.append(tau)
        path = folder / f"{name}.csv"
        np.savetxt(path, np.hstack(blocks), delimiter=",", header=",".join(columns),
                   comments="", fmt="%.10g")
        runs.append(path)
    return robot, runs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--against", help="another checkout's src folder")
    args = parser.parse_args()
    here = str(Path(__file__).resolve().parents[1] / "src")
    sources = {"this": here, **({"other": args.against} if args.against else {})}
    with tempfile.TemporaryDirectory() as folder:
        robot, runs = write_runs(Path(folder))
        for run in runs:
            times: dict[str, list[float]] = {name: [] for name in sources}
            for _ in range(args.repeats):
                for name, src in sources.items():
                    env = {**installed_environment(), "PYTHONPATH": src}
                    argv = [sys.executable, "-m", "robodyn", "identify", str(robot),
                            "--trajectory", str(run), "--format", "json", "--summary",
                            os.path.join(folder, f"{name}.json")]
                    times[name].append(run_process(argv, env)[0])
            shown = ", ".join(f"{name} {median(t):.2f} s (of {', '.join(f'{x:.2f}' for x in t)})"
                              for name, t in times.items())
            print(f"{run.stem}: {shown}")


if __name__ == "__main__":
    main()
