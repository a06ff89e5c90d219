"""Simulating: `robodyn simulate` against the loop a user would write by hand.

The hand-written loop builds the model with Pinocchio, evaluates the controller at every
RK4 stage (gravity compensation: computeGeneralizedGravity; pd-gravity: Kp e + Kd ė + g;
computed-torque: rnea; none: 0), four `aba` calls per step, `pin.integrate`, the
energies of every row, and writes the run with `numpy.savetxt`. On a floating base
(`--cases ur5:floating:none`) the model has a free flyer, RK4 runs on `pin.integrate`
(robodyn's runs in the chart at each step's start: MuJoCo's scheme), and gravity
compensation holds the joints while the base falls, as robodyn's law does:
g + M[:, :6] a_b with M_bb a_b = −g_b (crba, `numpy.linalg.solve`), the base rows 0.

With --friction the loop gets robodyn's friction model by hand: τ − damping·q̇ −
friction·sign(q̇), and joints at rest (q̇ = 0) with Coulomb friction held (q̈ = 0) while
the torque holding them is within their friction: crba, rnea(q, q̇, 0) and
`numpy.linalg.solve` of the free joints' block per stage, the joint needing most
released first. It leaves out robodyn's stop of a joint whose velocity changes sign
within a step (in the gravity case no joint moves, so the two are the same model).

robodyn writes the same columns (t, q, q̇, q̈, τ, the target, the energies) as CSV. Both
are fresh processes,
whole process to whole process, interleaved in this one invocation; goal ≤ 1.2×.
MuJoCo's `mj_step` loop on the same robot (RK4, 1 ms, no contacts, inside one process)
is printed for information: the engine's own speed.

    python benchmarks/simulate.py [--repeats 3] [--controllers gravity,pd-gravity] [--friction]

robodyn runs with --no-friction unless --friction is given (then both model the URDF's
friction, above).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from _common import corpus_dir, interleaved, median, robodyn_executable

SCRIPT = """
import sys
import numpy as np
import pinocchio as pin
path, controller, steps, out, base, kp, kd, friction = sys.argv[1:9]
steps, kp, kd, friction = int(steps), float(kp), float(kd), friction == "friction"
if base == "floating":
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
else:
    model = pin.buildModelFromUrdf(path)
data = model.createData()
damping, coulomb = np.array(model.damping), np.array(model.friction)
sticky = coulomb > 0
def aba(model, data, q, v, tau):
    if not friction:
        return pin.aba(model, data, q, v, tau)
    tau = tau - damping * v - coulomb * np.sign(v)
    held = sticky & (v == 0)
    if not held.any():
        return pin.aba(model, data, q, v, tau)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    rest = tau - pin.rnea(model, data, q, v, np.zeros(model.nv))
    while True:
        free = ~held
        a = np.zeros(model.nv)
        a[free] = np.linalg.solve(M[np.ix_(free, free)], rest[free])
        excess = np.where(held, np.abs(rest - M @ a) - coulomb, -np.inf)
        if not held.any() or excess.max() <= 0:
            return a
        held[np.argmax(excess)] = False
q = pin.neutral(model)
v = np.zeros(model.nv)
target, dt = q.copy(), 1e-3
def holding(q):
    g = pin.computeGeneralizedGravity(model, data, q)
    if base != "floating":
        return g
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    g = g + M[:, :6] @ np.linalg.solve(M[:6, :6], -g[:6])
    g[:6] = 0
    return g
def torque(q, v):
    if controller == "gravity":
        return holding(q)
    if controller == "pd-gravity":
        e = kp * pin.difference(model, q, target) - kd * v
        e[:6] = 0 if base == "floating" else e[:6]
        return e + holding(q)
    if controller == "computed-torque":
        return pin.rnea(model, data, q, v, kp * pin.difference(model, q, target) - kd * v)
    return np.zeros(model.nv)
rows = np.empty((steps + 1, 1 + model.nq + 3 * model.nv + model.nq + 3))
for k in range(steps + 1):
    tau = torque(q, v)
    a = aba(model, data, q, v, tau)
    kinetic = pin.computeKineticEnergy(model, data, q, v)
    potential = pin.computePotentialEnergy(model, data, q)
    rows[k] = np.concatenate([[k * dt], q, v, a, tau, target,
                              [kinetic, potential, kinetic + potential]])
    if k == steps:
        break
    def f(q, v):
        return aba(model, data, q, v, torque(q, v))
    k1v, k1a = v, a
    k2v = v + 0.5 * dt * k1a
    k2a = f(pin.integrate(model, q, 0.5 * dt * k1v), k2v)
    k3v = v + 0.5 * dt * k2a
    k3a = f(pin.integrate(model, q, 0.5 * dt * k2v), k3v)
    k4v = v + dt * k3a
    k4a = f(pin.integrate(model, q, dt * k3v), k4v)
    q = pin.integrate(model, q, dt * (k1v + 2 * k2v + 2 * k3v + k4v) / 6)
    v = v + dt * (k1a + 2 * k2a + 2 * k3a + k4a) / 6
np.savetxt(out, rows, delimiter=",")
"""

ROBOTS = {  # name: (URDF under example-robot-data's robots/, steps)
    "ur5": ("ur_description/urdf/ur5_robot.urdf", 20_000),
    "tiago_dual": ("tiago_description/robots/tiago_dual.urdf", 1_000),
}
#: Kp, Kd per controller (pd-gravity: per robot; tiago_dual's light fingers want small
#: gains at 1 ms). The hand-written loop reads the same from its arguments.
GAINS = {("ur5", "pd-gravity"): ("100", "20"), ("tiago_dual", "pd-gravity"): ("1", "0.001"),
         ("ur5", "computed-torque"): ("100", "20"),
         ("tiago_dual", "computed-torque"): ("100", "20")}


def robodyn_argv(urdf: Path, controller: str, steps: int, out: str, base: str,
                 friction: bool, gains: tuple[str, str] | None) -> list[str]:
    """`robodyn simulate` from the neutral pose (0 for every joint), RK4 at 1 ms; without
    `friction`, --no-friction (the hand-written loop has none)."""
    import pinocchio as pin

    joints = pin.buildModelFromUrdf(str(urdf)).njoints - 1
    argv = [robodyn_executable(), "simulate", str(urdf), "--q0", " ".join(["0"] * joints),
            "--controller", controller, "--duration", f"{steps / 1000:g}s", "--dt", "1ms",
            "-o", out, "--base", base] + ([] if friction else ["--no-friction"])
    if gains is not None:
        kp, kd = gains
        argv += ["--target", " ".join(["0"] * joints), "--kp", kp, "--kd", kd]
    return argv


def mujoco_seconds(urdf: Path, steps: int) -> float | None:
    """Seconds of `steps` RK4 mj_step calls on the robot (no contacts), or None."""
    try:
        import re

        import mujoco
    except ImportError:
        return None
    text = re.sub(r"<(visual|collision)\b.*?</\1>|<(visual|collision)\b[^>]*/>", "",
                  urdf.read_text(), flags=re.S)
    text = re.sub(r"(<robot\b[^>]*>)", r'\1<mujoco><compiler discardvisual="true" '
                  r'balanceinertia="true" fusestatic="false"/></mujoco>', text, count=1)
    try:
        model = mujoco.MjModel.from_xml_string(text)
    except ValueError:
        return None
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.timestep = 1e-3
    model.opt.disableflags |= (mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
                               | mujoco.mjtDisableBit.mjDSBL_CONTACT)
    data = mujoco.MjData(model)
    start = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
    return time.perf_counter() - start


CASES = [  # (robot, base, controller): the default run
    ("ur5", "fixed", "gravity"), ("tiago_dual", "fixed", "gravity"), ("ur5", "floating", "none")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--controllers", help="comma-separated, for every robot with a fixed "
                        "base: none, gravity, pd-gravity, computed-torque (default: the "
                        "default cases)")
    parser.add_argument("--friction", action="store_true",
                        help="the URDF's friction in both: robodyn's stick-slip, and the "
                             "same held-at-rest law written into the loop")
    parser.add_argument("--cases", help="comma-separated ROBOT:BASE:CONTROLLER, e.g. "
                        "ur5:floating:none (default: the default cases)")
    args = parser.parse_args()
    cases = CASES if args.controllers is None else [
        (name, "fixed", controller) for name in ROBOTS
        for controller in args.controllers.split(",")]
    if args.cases is not None:
        cases = [tuple(case.split(":")) for case in args.cases.split(",")]  # type: ignore[misc]
    print(f"load: {os.getloadavg()[0]:.1f} (1-minute average, {os.cpu_count()} cores)")
    with tempfile.TemporaryDirectory() as folder:
        script = Path(folder, "loop.py")
        script.write_text(SCRIPT)
        for name, base, controller in cases:
            relative, steps = ROBOTS[name]
            urdf = corpus_dir() / relative
            gains = GAINS.get((name, controller))
            commands = {
                "robodyn": robodyn_argv(urdf, controller, steps, str(Path(folder, "run.csv")),
                                        base, args.friction, gains),
                "by hand": [sys.executable, str(script), str(urdf), controller, str(steps),
                            str(Path(folder, "hand.csv")), base, *(gains or ("0", "0")),
                            "friction" if args.friction else "none"],
            }
            runs = interleaved(commands, args.repeats)
            mine = median([r[0] for r in runs["robodyn"]])
            hand = median([r[0] for r in runs["by hand"]])
            print(f"{name} ({base} base, {steps} steps, {controller}"
                  f"{', URDF friction' if args.friction else ''}): robodyn {mine:.2f} s, by "
                  f"hand {hand:.2f} s, ratio {mine / hand:.2f}x (goal <= 1.2x)", flush=True)
        for name in dict.fromkeys(case[0] for case in cases):
            relative, steps = ROBOTS[name]
            engine = mujoco_seconds(corpus_dir() / relative, steps)
            if engine is not None:
                print(f"{name}: MuJoCo mj_step loop (RK4, in-process, no file) {engine:.2f} s")
    print(f"load after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
