"""The derivation chosen from a run's own samples: numpy.gradient for noise-free motion,
a Savitzky–Golay window near the best fixed one for a noisy, irregularly stamped log."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.runs import tables as trajectory
from robodyn.runs.derivatives import Derivation, derive
from robodyn.runs.tables import open_chunks, read_layout
from robodyn.runs.window_choice import PROBE_ROWS, choose, noise, resolve

from bag_support import write_joint_state_bag
from support import mujoco_model, mujoco_state, sample

SIGMA_Q, SIGMA_QD, SIGMA_TAU = 1e-4, 1e-2, 0.05  # [rad], [rad/s], [N·m]


def jittered(seconds: float, seed: int) -> np.ndarray:
    """Times of a "1 kHz" log: steps 0.7–1.3 ms, one in 50 a gap of 2–8.8 ms."""
    rng = np.random.default_rng(seed)
    steps = rng.uniform(0.7e-3, 1.3e-3, int(seconds * 1000))
    gaps = rng.random(steps.size) < 0.02
    steps[gaps] = rng.uniform(2e-3, 8.8e-3, gaps.sum())
    return np.concatenate([[0.0], np.cumsum(steps)])


def motion(t: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two sines per joint (0.2–0.55 Hz and 0.9–1.55 Hz) about a bent pose, exactly."""
    j = np.arange(n)
    amplitude = np.array([0.8, 0.5, 0.6, 0.9, 0.7, 1.0])[:n]
    w1, w2 = 2 * np.pi * (0.2 + 0.07 * j), 2 * np.pi * (0.9 + 0.13 * j)
    s1, s2 = t[:, None] * w1 + j, t[:, None] * w2 + 2 * j
    q = amplitude * np.sin(s1) + 0.25 * amplitude * np.sin(s2) + np.array(
        [0, -1.2, 1.0, 0, 0.5, 0])[:n]
    qd = amplitude * w1 * np.cos(s1) + 0.25 * amplitude * w2 * np.cos(s2)
    qdd = -amplitude * w1**2 * np.sin(s1) - 0.25 * amplitude * w2**2 * np.sin(s2)
    return q, qd, qdd


def test_the_noise_is_told_from_the_motion() -> None:
    """White noise on jittered steps is estimated within 10 %; smooth motion sampled
    coarsely (50 Hz, up to 1.2 Hz) is not taken for noise (below 1e-6 of its amplitude):
    said noise-free, too coarse for numpy.gradient (0.8 % off), it gets the shortest fit,
    whose q̈ (inside) is within 3e-4 of the closed form's RMS, numpy.gradient's not
    within 10× that."""
    t = jittered(4.0, 1)
    q, _, _ = motion(t, 3)
    noisy = q + np.random.default_rng(2).normal(0, SIGMA_Q, q.shape)
    np.testing.assert_allclose(noise(t, noisy), SIGMA_Q, rtol=0.1)
    coarse = np.arange(500) * 0.02
    q, _, qdd = motion(coarse, 3)
    assert (noise(coarse, q) < 1e-6).all()
    how = choose(coarse, q, None)
    assert how is not None and how.method == "savgol" and how.samples <= 11
    assert how.choice.startswith("the data are noise-free (noise of q ")
    assert "but too coarse for numpy.gradient" in how.choice
    scale = np.sqrt(np.mean(qdd**2, axis=0))

    def error(derived: np.ndarray) -> np.ndarray:
        return np.sqrt(np.mean((derived[5:-5] - qdd[5:-5]) ** 2, axis=0)) / scale

    fit = derive(coarse, q, None, None, how)[1]
    plain = derive(coarse, q, None, None, Derivation("gradient"))[1]
    assert (error(fit) < 3e-4).all() and (error(plain) > 10 * error(fit)).all()


def test_a_noise_free_planned_sine_keeps_numpy_gradient() -> None:
    """q = A sin ωt at 1 kHz: numpy.gradient, said to be for noise-free data, and q̇, q̈
    within 1e-6 of Aω, Aω² (inside; at the two ends numpy.gradient's one-sided
    formulas, within 2e-3)."""
    a, w = 0.7, 1.3
    t = np.arange(5001) * 1e-3
    q = (a * np.sin(w * t))[:, None]
    how = choose(t, q, None)
    assert how is not None and how.method == "gradient"
    assert how.choice.startswith("the data are noise-free (noise of q ")
    speed, acceleration = derive(t, q, None, None, how)
    exact_qd, exact_qdd = a * w * np.cos(w * t), -a * w**2 * np.sin(w * t)
    assert np.abs(speed[1:-1, 0] - exact_qd[1:-1]).max() < 1e-6 * a * w
    assert np.abs(acceleration[2:-2, 0] - exact_qdd[2:-2]).max() < 1e-6 * a * w**2
    assert np.abs(acceleration[:, 0] - exact_qdd).max() < 2e-3 * a * w**2


def test_a_short_run_keeps_its_kinds_default() -> None:
    """Too few rows to judge: numpy.gradient for a table, 50 ms fits for a bag, said."""
    t = np.arange(30) * 1e-2
    q = np.sin(t)[:, None]
    table = resolve(Derivation("auto"), t, q, None, "table")
    assert table.method == "gradient" and "30 samples are too few" in table.choice
    bag = resolve(Derivation("auto"), t, q, None, "bag")
    assert (bag.method, bag.samples) == ("savgol", 7) and "too few" in bag.choice
    given = resolve(Derivation("savgol", 0.05), t, q, None, "bag")
    assert given.choice == "" and given.samples == 7


def test_a_recorded_run_shorter_than_the_default_window_gets_one_that_fits() -> None:
    """20 samples at 1 kHz (the default window needs 51): a 9-sample fit, exact on a
    quartic; 5 samples: numpy.gradient, exact on a line; each said."""
    t = np.arange(20) * 1e-3
    q = (t**4 - t**2)[:, None]
    short = resolve(Derivation("auto"), t, q, None, "bag")
    assert (short.method, short.samples) == ("savgol", 9)
    assert "fewer than the 51" in short.choice and "9 samples" in short.choice
    _, qdd = derive(t, q, None, None, short)
    np.testing.assert_allclose(qdd[:, 0], 12 * t**2 - 2, rtol=1e-6, atol=1e-6)
    five = resolve(Derivation("auto"), t[:5], 3 * t[:5, None], None, "bag")
    assert five.method == "gradient" and "numpy.gradient" in five.choice
    _, qdd = derive(t[:5], 3 * t[:5, None], None, None, five)
    np.testing.assert_allclose(qdd, 0.0, atol=1e-9)


@pytest.mark.parametrize("column", ["q", "qd"])
def test_values_beyond_any_joints_are_not_judged(column: str) -> None:
    """A q of 1e160 or a q̇ of 1e308 in the first rows: no choice is computed (its squares
    would overflow, with numpy's warnings); the run's checks refuse the value."""
    t = np.arange(200) * 1e-3
    q, qd = np.sin(t)[:, None], np.cos(t)[:, None]
    (q if column == "q" else qd)[50] = 1e160 if column == "q" else 1e308
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert choose(t, q, qd) is None
        assert resolve(Derivation("auto"), t, q, qd, "table").method == "gradient"


class Log:
    """ir6 moving for 9 s, logged at "1 kHz" with jittered stamps: q with 1e-4 rad and
    q̇ with 1e-2 rad/s of noise; efforts from MuJoCo's inverse dynamics of the exact
    motion, the URDF's friction and 0.05 N·m of noise."""

    def __init__(self) -> None:
        import re

        import mujoco

        text = sample("ir6").read_text()
        self.names = robodyn.load("ir6").joints
        self.t = jittered(9.0, 7)
        q, qd, qdd = motion(self.t, len(self.names))
        model = mujoco_model(text)
        data, dofs = mujoco_state(model, self.names, q[0], qd[0], qdd[0])
        positions = [int(model.joint(name).qposadr[0]) for name in self.names]
        rigid = np.empty_like(q)
        for k in range(len(self.t)):
            data.qpos[positions], data.qvel[dofs], data.qacc[dofs] = q[k], qd[k], qdd[k]
            mujoco.mj_inverse(model, data)
            rigid[k] = data.qfrc_inverse[dofs]
        pairs = re.findall(r'<dynamics damping="([^"]+)" friction="([^"]+)"/>', text)
        b, c = np.array(pairs, dtype=float).T
        rng = np.random.default_rng(8)
        self.effort = rigid + b * qd + c * np.sign(qd) + rng.normal(0, SIGMA_TAU, q.shape)
        self.q = q + rng.normal(0, SIGMA_Q, q.shape)
        self.qd = qd + rng.normal(0, SIGMA_QD, q.shape)


@pytest.fixture(scope="module")
def log() -> Log:
    return Log()


@pytest.fixture(scope="module")
def log_bag(log: Log, tmp_path_factory: pytest.TempPathFactory) -> str:
    """The log as an MCAP bag: positions, velocities, efforts."""
    return str(write_joint_state_bag(tmp_path_factory.mktemp("log") / "run.mcap",
                                     "mcap-file", log.t, log.names, log.q, log.qd,
                                     log.effort))


def test_a_noisy_irregular_log_gets_a_window_near_the_best(log: Log, log_bag: str,
                                                           tmp_path: Path) -> None:
    """The chosen window's residual RMS is within 1.5× the best of fixed 10–400 ms
    windows and within 1.2× the residual of the exact q̈ (the noise of τ, q and of q̇ in
    Coulomb's sign) on every joint, while numpy.gradient's is over 20× it on the three
    big joints; the choice, the noise and the uneven steps are said."""
    ir6 = robodyn.load("ir6")
    chosen = ir6.inverse_trajectory(log_bag)
    fixed = np.array([ir6.inverse_trajectory(log_bag, smooth=w)["residual_rms"]
                      for w in (0.01, 0.02, 0.05, 0.1, 0.2, 0.4)])
    plain = ir6.inverse_trajectory(log_bag, smooth="off")["residual_rms"]
    table = tmp_path / "exact.csv"
    names = log.names
    header = ",".join(["t"] + [f"{k}_{n}" for k in ("q", "qd", "qdd", "tau") for n in names])
    np.savetxt(table, np.column_stack([log.t, log.q, log.qd, motion(log.t, 6)[2],
                                       log.effort]),
               delimiter=",", header=header, comments="", fmt="%.17g")
    floor = ir6.inverse_trajectory(str(table))["residual_rms"]
    assert (chosen["residual_rms"] < 1.5 * fixed.min(axis=0)).all()
    assert (chosen["residual_rms"] < 1.2 * floor).all()
    assert (plain[:3] > 20 * chosen["residual_rms"][:3]).all()
    record = chosen.info["derivatives"]
    assert record["method"] == "savitzky-golay" and 0.05 < record["window_s"] < 0.5
    assert record["choice"].startswith("chosen from the data (noise of q̇ 0.01 rad/s")
    assert "uneven steps (0.7–8.8 ms, median 1 ms)" in record["choice"]
    assert not any("disagree" in note for note in chosen.notes)


def test_positions_alone_get_a_longer_window_than_with_velocities(log: Log) -> None:
    """q̈ from noisy q (second derivative) needs more smoothing than from noisy q̇ at
    these levels, and the fit's q̈ error is within 2× its estimate."""
    from_qd = choose(log.t, log.q, log.qd)
    from_q = choose(log.t, log.q, None)
    assert from_qd is not None and from_q is not None
    assert from_q.method == from_qd.method == "savgol"
    _, _, qdd = motion(log.t, len(log.names))
    _, acceleration = derive(log.t, log.q, None, None, from_q)
    error = np.sqrt(np.mean((acceleration - qdd) ** 2, axis=0)).max()
    estimate = float(from_q.choice.split("estimated q̈ error ")[1].split()[0])
    assert estimate / 2 < error < 2 * estimate


def test_the_choice_reads_only_the_first_rows_and_chunks_agree(log: Log,
                                                              tmp_path: Path) -> None:
    """A table cut into chunks of 700 rows gets the choice and the values of the whole
    arrays; the choice depends on the first PROBE_ROWS rows only."""
    robot = robodyn.load("ir6").model
    rows = len(log.t)
    assert rows > PROBE_ROWS
    header = ",".join(["t"] + [f"q_{n}" for n in log.names] + [f"qd_{n}" for n in log.names])
    body = np.column_stack([log.t, log.q, log.qd])
    path = tmp_path / "log.csv"
    np.savetxt(path, body, delimiter=",", header=header, comments="", fmt="%.17g")
    whole = resolve(Derivation("auto"), log.t, log.q, log.qd, "table")
    changed = log.q.copy()
    changed[PROBE_ROWS:] += 0.3  # a jump after the probe: the choice is the same
    assert resolve(Derivation("auto"), log.t, changed, log.qd, "table") == whole
    original = trajectory.CHUNK_ROWS
    trajectory.CHUNK_ROWS = 700
    try:
        used, chunks = open_chunks(read_layout(str(path), robot), robot, Derivation("auto"))
        got = np.concatenate([c.qdd for c in chunks])
    finally:
        trajectory.CHUNK_ROWS = original
    assert used == whole
    _, expected = derive(log.t, log.q, log.qd, None, whole)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
