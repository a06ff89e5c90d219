"""`robodyn identify` against a hand-written numpy + Pinocchio least-squares script and
FIGAROH 1.0.2, on one synthetic panda run (and a real one, with --real).

The run: panda (example-robot-data; the fingers fixed, so the hand and fingers merge into
link 7 as an arm with its hand does) perturbed into a "true" robot — masses ±30 %, COMs
±2 cm, second moments ×0.6–1.8, viscous and Coulomb friction, rotor inertia, torque
offsets — moved along a multisine, its torques by Pinocchio's rnea, with noise on τ, q
and q̇. Three identifications run as fresh processes, interleaved, in this one invocation:

- robodyn: `robodyn identify nominal.urdf --trajectory run.csv --output … --rotors-output …`
  (whole process: start-up, reading, derivatives, regressor, base parameters, WLS, the
  physically consistent SDP, the summary, the files written);
- hand-written: `hand_written` below, the best such a script can be: pyarrow's CSV reader,
  resampling where steps are uneven, scipy's Savitzky–Golay q̈ from the recorded q̇
  (zero-phase, the window robodyn chose), one preallocated loop of
  `pin.computeJointTorqueRegressor`, vectorised friction/armature/offset columns, base
  columns by pivoted QR of a small random-state regressor, OLS → per-joint noise → WLS
  by the normal equations, on the same first 70 % robodyn fits;
- FIGAROH (benchmarks/identify_figaroh.py, with the python of a separate venv,
  `--figaroh-python`, default /work/scratch/figaroh-venv/bin/python; skipped when it is
  absent): its regressor, QR base parameters, WLS, and its direct LMI fit
  (`physical_fit.solve_direct_effort_fit`, picos + cvxopt); and that LMI fit's problem
  with viscous, Coulomb and armature ≥ 0 added ("FIGAROH LMI b≥0", rebuilt in cvxpy and
  solved by Clarabel in robodyn's environment: `identify_figaroh.bounded_lmi`).

Printed: the wall time of each and robodyn / hand-written (goal ≤ 2×); per joint, the RMS
of each model's torque less the truth's on an unseen, noise-free trajectory; physicality
(per moving body the least eigenvalue of the 4×4 pseudo-inertia, and the count of
negative armature, viscous or Coulomb values). No test times this.

    PYTHONPATH=src python benchmarks/identify.py [--samples 20000] [--repeats 3] [--quick]
        [--real FRANKA_DYN_MODEL_CHECKOUT]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as robodyn's CLI: small matrices
import numpy as np

ARM = [f"panda_joint{i}" for i in range(1, 8)]
RATE = 200.0  # [Hz] of the synthetic run
HOLDOUT = 0.3  # robodyn's default: the last 30 % of the run is held out of the fit
SLOW_SHARE, SLOW_FLOOR, SLOW_WEIGHT = 0.05, 1e-3, 0.1  # robodyn's slow-sample rule
RANK_TOLERANCE = 1e-8
FIGAROH_PYTHON = "/work/scratch/figaroh-venv/bin/python"
NOISE = {"tau": 0.05, "q": 1e-5, "qd": 1e-3}  # [N·m], [rad], [rad/s]


# ---------------------------------------------------------------------------------------
# the hand-written baseline (also imported by tests/benchmarks and identify_figaroh.py)
# ---------------------------------------------------------------------------------------

def read_run(path: str) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """t and every other column of a CSV run, by pyarrow's reader."""
    import pyarrow.csv as pacsv

    table = pacsv.read_csv(path)
    columns = {name: table.column(name).to_numpy() for name in table.column_names}
    return columns.pop("t"), columns


def resample(t: np.ndarray, blocks: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
    """Blocks (N, n) on a uniform grid at the median step where steps vary by more than
    10 % (linear interpolation); as they are otherwise."""
    steps = np.diff(t)
    h = float(np.median(steps))
    if steps.max() - steps.min() <= 0.1 * h:
        return t, blocks
    grid = t[0] + h * np.arange(int((t[-1] - t[0]) / h) + 1)
    return grid, [np.column_stack([np.interp(grid, t, b[:, j]) for j in range(b.shape[1])])
                  for b in blocks]


def window_samples(t: np.ndarray, window: float, order: int = 4) -> int:
    """The odd sample count of a `window` [s] Savitzky–Golay window (robodyn's rule)."""
    h = float(np.median(np.diff(t[:1001])))
    return max(round(window / h) | 1, (order + 2) | 1)


def savgol_rate(y: np.ndarray, samples: int, h: float, order: int = 4) -> np.ndarray:
    """dy/dt (N, n) by Savitzky–Golay: the derivative of the least-squares polynomial of
    `order` over `samples` centred samples (zero-phase); at the ends, of the first and
    last window's polynomial (scipy's mode="interp"). numpy only: importing scipy.signal
    costs seconds."""
    half = samples // 2
    offsets = (np.arange(samples) - half) * h
    fit = np.linalg.pinv(np.vander(offsets, order + 1, increasing=True))  # (order+1, s)
    out = np.empty_like(y)
    windows = np.lib.stride_tricks.sliding_window_view(y, samples, axis=0)  # (., n, s)
    out[half:len(y) - half] = windows @ fit[1]
    powers = np.arange(1, order + 1)
    for rows, block in ((slice(0, half), y[:samples]), (slice(len(y) - half, None),
                                                        y[-samples:])):
        at = offsets[:half] if rows.start == 0 else offsets[half + 1:]
        coefficients = fit @ block  # (order+1, n)
        slopes = (powers * at[:, None] ** (powers - 1)) @ coefficients[1:]
        out[rows] = slopes
    return out


def configurations(model: object, angles: np.ndarray) -> np.ndarray:
    """Pinocchio's q (N, nq) of one angle per joint (a continuous joint as cos, sin)."""
    out = np.empty((len(angles), model.nq))  # type: ignore[attr-defined]
    for i in range(1, model.njoints):  # type: ignore[attr-defined]
        joint = model.joints[i]  # type: ignore[attr-defined]
        value = angles[:, joint.idx_v]
        if joint.nq == 1:
            out[:, joint.idx_q] = value
        else:
            out[:, joint.idx_q], out[:, joint.idx_q + 1] = np.cos(value), np.sin(value)
    return out


def regressor(model: object, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """Y (N, nv, 10·bodies + 4·nv): Pinocchio's joint-torque regressor, then per joint
    viscous (q̇), Coulomb (sign q̇), armature (q̈) columns, then an offset column per joint
    (robodyn's layout, so the parameter vectors compare directly)."""
    import pinocchio as pin

    data = model.createData()  # type: ignore[attr-defined]
    nv, bodies = model.nv, 10 * (model.njoints - 1)  # type: ignore[attr-defined]
    config = configurations(model, q)
    Y = np.zeros((len(q), nv, bodies + 4 * nv))
    for i in range(len(q)):
        Y[i, :, :bodies] = pin.computeJointTorqueRegressor(model, data, config[i], qd[i],
                                                           qdd[i])
    rows = np.arange(nv)
    Y[:, rows, bodies + 3 * rows] = qd
    Y[:, rows, bodies + 3 * rows + 1] = np.sign(qd)
    Y[:, rows, bodies + 3 * rows + 2] = qdd
    Y[:, rows, bodies + 3 * nv + rows] = 1.0
    return Y


def base_columns(model: object, seed: int = 0) -> np.ndarray:
    """The independent columns of the regressor: pivoted QR of the regressor of random
    states (uniform within the limits, normal rates), columns scaled to unit norm."""
    from scipy.linalg import qr

    rng = np.random.default_rng(seed)
    nv = model.nv  # type: ignore[attr-defined]
    lower = np.where(np.isfinite(model.lowerPositionLimit[:nv]),  # type: ignore[attr-defined]
                     model.lowerPositionLimit[:nv], -np.pi)  # type: ignore[attr-defined]
    upper = np.where(np.isfinite(model.upperPositionLimit[:nv]),  # type: ignore[attr-defined]
                     model.upperPositionLimit[:nv], np.pi)  # type: ignore[attr-defined]
    for i in range(1, model.njoints):  # type: ignore[attr-defined]
        joint = model.joints[i]  # type: ignore[attr-defined]
        if joint.nq == 2:
            lower[joint.idx_v], upper[joint.idx_v] = -np.pi, np.pi
    count = 200
    q = lower + (upper - lower) * rng.random((count, nv))
    qd, qdd = rng.normal(size=(count, nv)), rng.normal(size=(count, nv))
    qd[::7] = 0.0
    Y = regressor(model, q, qd, qdd).reshape(count * nv, -1)
    norms = np.linalg.norm(Y, axis=0)
    norms[norms == 0] = 1.0
    _, R, pivots = qr(Y / norms, mode="economic", pivoting=True)
    diagonal = np.abs(np.diag(R))
    return np.sort(pivots[:int(np.sum(diagonal > RANK_TOLERANCE * diagonal[0]))])


def solve(Y: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Least squares by the normal equations on norm-scaled columns."""
    norms = np.linalg.norm(Y, axis=0)
    Ys = Y / norms
    return np.linalg.solve(Ys.T @ Ys, Ys.T @ tau) / norms


def hand_written(urdf: str, path: str, window: float) -> dict[str, np.ndarray]:
    """The whole baseline: the WLS base-parameter fit of a run, as a full parameter
    vector x (robodyn's layout; dependent columns 0), with per-joint noise and residuals.

    Args:
        window: the Savitzky–Golay window [s] for q̈ from the recorded q̇.
    """
    import pinocchio as pin

    model = pin.buildModelFromUrdf(urdf)
    names = [model.names[i] for i in range(1, model.njoints)]
    t, columns = read_run(path)
    q, qd, tau = (np.column_stack([columns[f"{p}_{j}"] for j in names])
                  for p in ("q", "qd", "tau"))
    t, (q, qd, tau) = resample(t, [q, qd, tau])
    h = float(np.median(np.diff(t)))
    qdd = savgol_rate(qd, window_samples(t, window), h)
    Y = regressor(model, q, qd, qdd)
    cut = round(len(t) * (1 - HOLDOUT))
    fit_Y, fit_tau, fit_qd = Y[:cut], tau[:cut], qd[:cut]
    chosen = base_columns(model)
    n = len(names)
    stacked = fit_Y[:, :, chosen].reshape(cut * n, -1)
    ols = solve(stacked, fit_tau.ravel())
    residual = fit_tau - (stacked @ ols).reshape(cut, n)
    rms = np.sqrt(np.mean(fit_tau**2, axis=0))
    sigma = np.sqrt((residual**2).sum(axis=0) / max(cut - len(chosen) / n, 1.0))
    sigma = np.maximum(sigma, np.maximum(1e-6 * rms, 1e-9))
    slow = np.maximum(SLOW_SHARE * np.sqrt(np.mean(fit_qd**2, axis=0)), SLOW_FLOOR)
    weights = np.where(np.abs(fit_qd) < slow, SLOW_WEIGHT, 1.0) / sigma
    wls = solve(stacked * weights.reshape(-1, 1), (fit_tau * weights).ravel())
    x = np.zeros(Y.shape[2])
    x[chosen] = wls
    predicted = Y @ x
    return {"x": x, "noise": sigma, "base": chosen, "ols": ols,
            "fit_rms": np.sqrt(np.mean((tau[:cut] - predicted[:cut]) ** 2, axis=0)),
            "holdout_rms": np.sqrt(np.mean((tau[cut:] - predicted[cut:]) ** 2, axis=0))}


# ---------------------------------------------------------------------------------------
# the synthetic run and the evaluation
# ---------------------------------------------------------------------------------------

def panda_urdf() -> Path:
    """example-robot-data's panda.urdf."""
    from _common import corpus_dir

    return corpus_dir() / "panda_description" / "urdf" / "panda.urdf"


def nominal_text() -> str:
    """panda with its fingers fixed and its meshes by absolute path."""
    source = panda_urdf()
    text = source.read_text()
    text = text.replace("package://example-robot-data/robots/panda_description",
                        str(source.parent.parent))
    for finger in ("panda_finger_joint1", "panda_finger_joint2"):
        text = text.replace(f'<joint name="{finger}" type="prismatic">',
                            f'<joint name="{finger}" type="fixed">')
    return text


def perturbed(text: str, rng: np.random.Generator) -> str:
    """Every inertial: mass ×0.7–1.3, COM ±2 cm, central second moments ×0.6–1.8 (so
    the tensor stays physical: Σ = ½ tr I − diag I scaled, I rebuilt from it)."""
    from lxml import etree

    root = etree.fromstring(text.encode())
    for inertial in root.iter("inertial"):
        mass = inertial.find("mass")
        mass.set("value", repr(float(mass.get("value")) * rng.uniform(0.7, 1.3)))
        origin = inertial.find("origin")
        if origin is None:
            origin = etree.SubElement(inertial, "origin")
        xyz = np.array([float(v) for v in (origin.get("xyz") or "0 0 0").split()])
        origin.set("xyz", " ".join(repr(float(v)) for v in xyz + rng.uniform(-0.02, 0.02, 3)))
        tensor = inertial.find("inertia")
        inertia = np.array([[float(tensor.get("ixx")), float(tensor.get("ixy")),
                             float(tensor.get("ixz"))],
                            [float(tensor.get("ixy")), float(tensor.get("iyy")),
                             float(tensor.get("iyz"))],
                            [float(tensor.get("ixz")), float(tensor.get("iyz")),
                             float(tensor.get("izz"))]])
        values, vectors = np.linalg.eigh(inertia)
        sigma = (0.5 * values.sum() - values) * rng.uniform(0.6, 1.8, 3)
        scaled = vectors @ np.diag(sigma.sum() - sigma) @ vectors.T
        for key, (a, b) in {"ixx": (0, 0), "ixy": (0, 1), "ixz": (0, 2), "iyy": (1, 1),
                            "iyz": (1, 2), "izz": (2, 2)}.items():
            tensor.set(key, repr(float(scaled[a, b])))
    return etree.tostring(root, encoding="unicode")


def multisine(seconds: float, rate: float, rng: np.random.Generator, model: object
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """t, q, q̇, q̈ of five harmonics of 0.1 Hz per joint about the middle of its range."""
    nv = model.nv  # type: ignore[attr-defined]
    low = model.lowerPositionLimit[:nv]  # type: ignore[attr-defined]
    high = model.upperPositionLimit[:nv]  # type: ignore[attr-defined]
    centre, reach = 0.5 * (low + high), np.minimum(0.3 * (high - low), 1.0)
    t = np.arange(int(seconds * rate)) / rate
    q = np.tile(centre, (len(t), 1))
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    for j in range(nv):
        for k in range(1, 6):
            w = 2 * np.pi * 0.1 * k * rng.uniform(0.9, 1.1)
            a = reach[j] / 5 * rng.uniform(0.5, 1.5) / np.sqrt(k)
            phase = rng.uniform(0, 2 * np.pi)
            q[:, j] += a * np.sin(w * t + phase)
            qd[:, j] += a * w * np.cos(w * t + phase)
            qdd[:, j] -= a * w * w * np.sin(w * t + phase)
    return t, q, qd, qdd


class Truth:
    """The "real" robot: a perturbed URDF and its joint-side parameters (one per joint)."""

    def __init__(self, text: str, rng: np.random.Generator) -> None:
        import pinocchio as pin

        self.text = perturbed(text, rng)
        self.model = pin.buildModelFromXML(self.text)
        n = self.model.nv
        self.viscous, self.coulomb = rng.uniform(0.2, 2.0, n), rng.uniform(0.2, 2.0, n)
        self.armature, self.offset = rng.uniform(0.02, 0.3, n), rng.uniform(-0.5, 0.5, n)
        self.model.armature = self.armature.copy()

    def torques(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """τ = rnea (armature included) + b q̇ + c sign q̇ + offset, (N, n)."""
        import pinocchio as pin

        data = self.model.createData()
        rigid = np.array([pin.rnea(self.model, data, q[i], qd[i], qdd[i])
                          for i in range(len(q))])
        return rigid + self.viscous * qd + self.coulomb * np.sign(qd) + self.offset

    def x(self) -> np.ndarray:
        """Its parameters in the regressor's layout."""
        return parameters(self.model, self.viscous, self.coulomb, self.armature, self.offset)


def parameters(model: object, viscous: np.ndarray, coulomb: np.ndarray,
               armature: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """x of a Pinocchio model's bodies and per-joint values (the regressor's layout)."""
    bodies = [np.asarray(model.inertias[i].toDynamicParameters())  # type: ignore[attr-defined]
              for i in range(1, model.njoints)]  # type: ignore[attr-defined]
    joints = np.column_stack([viscous, coulomb, armature]).ravel()
    return np.concatenate([*bodies, joints, offset])


def write_run(path: Path, t: np.ndarray, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
              joints: list[str]) -> None:
    """t, q_<joint>, qd_<joint>, tau_<joint> as CSV."""
    header = ",".join(["t"] + [f"{p}_{j}" for p in ("q", "qd", "tau") for j in joints])
    np.savetxt(path, np.column_stack([t, q, qd, tau]), delimiter=",", header=header,
               comments="", fmt="%.10g")


def make_runs(folder: Path, samples: int, seed: int) -> tuple[Truth, object]:
    """nominal.urdf, run.csv (noisy) and unseen.npz (exact) in folder; the truth."""
    import pinocchio as pin

    rng = np.random.default_rng(seed)
    text = nominal_text()
    (folder / "nominal.urdf").write_text(text)
    nominal = pin.buildModelFromXML(text)
    truth = Truth(text, rng)
    t, q, qd, qdd = multisine(samples / RATE, RATE, rng, nominal)
    tau = truth.torques(q, qd, qdd)
    write_run(folder / "run.csv", t, q + rng.normal(0, NOISE["q"], q.shape),
              qd + rng.normal(0, NOISE["qd"], qd.shape),
              tau + rng.normal(0, NOISE["tau"], tau.shape), ARM)
    _, q, qd, qdd = multisine(min(samples, 6000) / RATE, RATE, rng, nominal)
    np.savez(folder / "unseen.npz", q=q, qd=qd, qdd=qdd, tau=truth.torques(q, qd, qdd))
    return truth, nominal


def pseudo_inertia(phi: np.ndarray) -> np.ndarray:
    """The 4×4 pseudo-inertia (Wensing 2017) of one body's 10 dynamic parameters."""
    m, h = phi[0], phi[1:4]
    inertia = np.array([[phi[4], phi[5], phi[7]], [phi[5], phi[6], phi[8]],
                        [phi[7], phi[8], phi[9]]])
    sigma = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    return np.block([[sigma, h[:, None]], [h[None, :], np.array([[m]])]])


def physicality(x: np.ndarray, bodies: int, joints: int) -> tuple[float, int]:
    """The least pseudo-inertia eigenvalue over the bodies, and the count of negative
    viscous, Coulomb or armature values."""
    least = min(float(np.linalg.eigvalsh(pseudo_inertia(x[10 * k:10 * k + 10]))[0])
                for k in range(bodies))
    side = x[10 * bodies:10 * bodies + 3 * joints]
    return least, int(np.sum(side < -1e-12))


def robodyn_parameters(urdf: Path, rotors: Path) -> np.ndarray:
    """x of what robodyn wrote: the new URDF's bodies and <dynamics>, the rotor file's
    armature and offset."""
    import tomllib

    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf))
    table = tomllib.loads(rotors.read_text())
    names = [model.names[i] for i in range(1, model.njoints)]
    armature = np.array([table.get(j, {}).get("armature", 0.0) for j in names])
    offset = np.array([table.get(j, {}).get("offset", 0.0) for j in names])
    return parameters(model, np.asarray(model.damping), np.asarray(model.friction),
                      armature, offset)


def chosen_window(summary: Path) -> float:
    """The Savitzky–Golay window robodyn chose [s], read from its summary's note on the
    derivatives ("… (458 ms window, …"). A summary without that note stops the
    benchmark: a silent default would give the other fits another q̈ than robodyn's."""
    notes = json.loads(summary.read_text()).get("notes", [])
    for note in notes:
        found = re.search(r"\(([0-9.]+(?:e[+-]?[0-9]+)?) (ms|s) window", note)
        if found:
            return float(found.group(1)) * (1e-3 if found.group(2) == "ms" else 1.0)
    raise SystemExit(f"{summary}: no note names the window robodyn chose for q̈ "
                     "(the note's wording changed?): " + " | ".join(notes))


def figaroh_python(given: str | None) -> str | None:
    """The FIGAROH venv's python, or None when it is absent."""
    path = Path(given or FIGAROH_PYTHON)
    return str(path) if path.exists() else None


# ---------------------------------------------------------------------------------------
# the benchmark
# ---------------------------------------------------------------------------------------

def commands(folder: Path, urdf: Path, run: Path, window: float,
             figaroh: str | None) -> dict[str, list[str]]:
    """The argv of each identification."""
    from _common import robodyn_executable

    here = Path(__file__).resolve().parent
    out = {
        "robodyn": [robodyn_executable(), "identify", str(urdf), "--trajectory", str(run),
                    "--output", str(folder / "robodyn.urdf"), "--rotors-output",
                    str(folder / "robodyn.toml"), "--summary", str(folder / "summary.json")],
        "hand-written": [sys.executable, str(here / "identify.py"), "--hand-written",
                         str(urdf), str(run), str(folder / "hand.npz"), repr(window)],
    }
    if figaroh is not None:
        out["FIGAROH"] = [figaroh, str(here / "identify_figaroh.py"), str(urdf), str(run),
                          str(folder / "figaroh.npz"), repr(window)]
    return out


def timed(argv: list[str]) -> float:
    """Wall-clock seconds of one run (which must succeed)."""
    from _common import installed_environment

    start = time.perf_counter()
    done = subprocess.run(argv, env=installed_environment(), capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"failed: {' '.join(argv)}\n{done.stderr[-2000:]}")
    return elapsed


def evaluate(folder: Path, nominal: object, truth: Truth | None,
             unseen: dict[str, np.ndarray] | None) -> dict[str, dict[str, object]]:
    """Per method: x, and (with an unseen run) its torque error per joint."""
    results: dict[str, dict[str, object]] = {}
    found = {"robodyn": robodyn_parameters(folder / "robodyn.urdf", folder / "robodyn.toml"),
             "hand-written WLS": np.load(folder / "hand.npz")["x"]}
    if (folder / "figaroh.npz").exists():
        figaroh = np.load(folder / "figaroh.npz", allow_pickle=True)
        found["FIGAROH WLS"] = figaroh["wls"]
        if figaroh["lmi"].size:
            found["FIGAROH LMI"] = figaroh["lmi"]
        if "R" in figaroh.files:
            from identify_figaroh import bounded_lmi

            bounded = bounded_lmi(figaroh, nominal.nv)  # type: ignore[attr-defined]
            if bounded.size:
                found["FIGAROH LMI b≥0"] = bounded
        results["_figaroh_status"] = {"status": str(figaroh["status"])}
    if truth is not None:
        found = {"URDF (before)": parameters(nominal, np.asarray(nominal.damping),
                                             np.asarray(nominal.friction),
                                             np.zeros(nominal.nv), np.zeros(nominal.nv)),
                 **found, "truth": truth.x()}
    Y = None if unseen is None else regressor(nominal, unseen["q"], unseen["qd"],
                                              unseen["qdd"])
    for name, x in found.items():
        entry: dict[str, object] = {"x": x}
        if Y is not None and unseen is not None:
            entry["rms"] = np.sqrt(np.mean((Y @ x - unseen["tau"]) ** 2, axis=0))
        results[name] = entry
    return results


def report(results: dict[str, dict[str, object]], nominal: object, joints: list[str],
           what: str) -> None:
    """The accuracy and physicality table."""
    bodies, n = nominal.njoints - 1, nominal.nv  # type: ignore[attr-defined]
    status = results.pop("_figaroh_status", None)
    print(f"  {what}, per joint [N·m]:")
    print("    " + f"{'':18s}" + "".join(f"{'j' + str(i + 1):>7s}" for i in range(n))
          + "   least pseudo-inertia eig   negative b/c/armature")
    for name, entry in results.items():
        x = np.asarray(entry["x"])
        least, negative = physicality(x, bodies, n)
        base_only = "WLS" in name
        rms = entry.get("rms")
        cells = "".join(f"{v:7.3f}" for v in rms) if rms is not None else ""
        print(f"    {name:18s}{cells}   "
              + ("(base parameters only)" if base_only else f"{least:10.3g}"
                 f"{'':16s}{negative:d}"))
    if status is not None:
        print(f"    FIGAROH: {status['status']}")


def synthetic(args: argparse.Namespace, folder: Path, figaroh: str | None) -> None:
    """The synthetic panda benchmark."""
    truth, nominal = make_runs(folder, args.samples, args.seed)
    urdf, run = folder / "nominal.urdf", folder / "run.csv"
    check = regressor(nominal, *(np.load(folder / "unseen.npz")[k] for k in ("q", "qd",
                                                                              "qdd")))
    unseen = dict(np.load(folder / "unseen.npz"))
    exact = np.abs(check @ truth.x() - unseen["tau"]).max()
    print(f"panda (fingers fixed), {args.samples} samples at {RATE:g} Hz, noise τ "
          f"{NOISE['tau']} N·m, q {NOISE['q']} rad, q̇ {NOISE['qd']} rad/s "
          f"(regressor · truth = rnea to {exact:.1e} N·m)")
    argv = commands(folder, urdf, run, 0.05, figaroh)
    timed(argv["robodyn"])  # unrecorded: caches; and the window robodyn chooses
    window = chosen_window(folder / "summary.json")
    argv = commands(folder, urdf, run, window, figaroh)
    for name in argv:
        if name != "robodyn" and not args.quick:
            timed(argv[name])
    times: dict[str, list[float]] = {name: [] for name in argv}
    for _ in range(args.repeats):
        for name, command in argv.items():
            times[name].append(timed(command))
    medians = {name: float(np.median(v)) for name, v in times.items()}
    for name, value in medians.items():
        print(f"  {name:13s} median {value:6.2f} s over {args.repeats} runs")
    print(f"  ratio robodyn / hand-written: {medians['robodyn'] / medians['hand-written']:.2f}x"
          " (goal ≤ 2x)")
    if "FIGAROH" in medians:
        print(f"  ratio FIGAROH / robodyn: {medians['FIGAROH'] / medians['robodyn']:.2f}x")
    print(f"  window of q̈'s Savitzky–Golay fit (robodyn's choice, given to the others): "
          f"{window * 1e3:.3g} ms")
    report(evaluate(folder, nominal, truth, unseen), nominal, ARM,
           "torque error against the truth on an unseen noise-free trajectory")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--quick", action="store_true",
                        help="2,000 samples, one repeat, no FIGAROH (a smoke run)")
    parser.add_argument("--figaroh-python", help=f"default {FIGAROH_PYTHON}")
    parser.add_argument("--real", metavar="CHECKOUT",
                        help="also the real Franka Panda run of Gaz et al. 2019 from a "
                             "checkout of marcocognetti/FrankaEmikaPandaDynModel")
    parser.add_argument("--hand-written", nargs=4, metavar=("URDF", "RUN", "OUT", "WINDOW"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.hand_written:
        urdf, run, out, window = args.hand_written
        np.savez(out, **hand_written(urdf, run, float(window)))
        return
    if args.quick:
        args.samples, args.repeats = 2000, 1
    figaroh = None if args.quick else figaroh_python(args.figaroh_python)
    if figaroh is None:
        print("FIGAROH skipped: " + ("--quick" if args.quick else
                                     f"no python at {args.figaroh_python or FIGAROH_PYTHON}"
                                     " (see benchmarks/identify_figaroh.py)"))
    folder = Path(tempfile.mkdtemp(prefix="robodyn-identify-"))
    try:
        synthetic(args, folder, figaroh)
        if args.real:
            from identify_real import real

            real(args, folder, figaroh)
    finally:
        if not os.environ.get("KEEP"):
            shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    main()
