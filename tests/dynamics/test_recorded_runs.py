"""Recorded runs against an independent engine: a bag of ir6 moving, its efforts from
MuJoCo's inverse dynamics plus known viscous and Coulomb friction and noise.

robodyn must find the residual at the noise level, the friction within its confidence
intervals, a doubled link mass in the residual of exactly the joints that carry it, and
the same torques from the same motion as a table in degrees or a stream of echo YAML.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import robodyn

from bag_support import write_joint_state_bag
from support import mujoco_model, mujoco_state, sample

SIGMA = 0.05  # [N·m] of white noise on the measured efforts
RATE, DURATION = 500, 10.0
Z_SIMULTANEOUS = 2.8653  # 95 % for all 12 coefficients at once (Bonferroni: 1 − 0.05/24)


def urdf_friction(text: str) -> tuple[np.ndarray, np.ndarray]:
    """The damping and friction of each moving joint, read from the URDF text itself."""
    pairs = re.findall(r'<dynamics damping="([^"]+)" friction="([^"]+)"/>', text)
    values = np.array(pairs, dtype=float)
    return values[:, 0], values[:, 1]


def motion(t: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two sines per joint (0.2–0.6 Hz and 0.9–1.6 Hz) about a bent pose, and derivatives."""
    j = np.arange(n)
    amplitude = np.array([0.8, 0.5, 0.6, 0.9, 0.7, 1.0])
    w1, w2 = 2 * np.pi * (0.2 + 0.07 * j), 2 * np.pi * (0.9 + 0.13 * j)
    a1, a2 = amplitude, 0.25 * amplitude
    s1, s2 = t[:, None] * w1 + j, t[:, None] * w2 + 2 * j
    q = a1 * np.sin(s1) + a2 * np.sin(s2) + np.array([0, -1.2, 1.0, 0, 0.5, 0])
    qd = a1 * w1 * np.cos(s1) + a2 * w2 * np.cos(s2)
    qdd = -a1 * w1**2 * np.sin(s1) - a2 * w2**2 * np.sin(s2)
    return q, qd, qdd


class Recording:
    """The run: times, joint names, q, q̇, q̈, MuJoCo's rigid torques, the efforts."""

    def __init__(self) -> None:
        import mujoco

        text = sample("ir6").read_text()
        self.names = robodyn.load("ir6").joints
        self.t = np.arange(int(RATE * DURATION) + 1) / RATE
        self.q, self.qd, self.qdd = motion(self.t, len(self.names))
        model = mujoco_model(text)
        data, dofs = mujoco_state(model, self.names, self.q[0], self.qd[0], self.qdd[0])
        positions = [int(model.joint(name).qposadr[0]) for name in self.names]
        self.rigid = np.empty_like(self.q)
        for k in range(len(self.t)):
            data.qpos[positions], data.qvel[dofs], data.qacc[dofs] = (
                self.q[k], self.qd[k], self.qdd[k])
            mujoco.mj_inverse(model, data)
            self.rigid[k] = data.qfrc_inverse[dofs]
        self.b, self.c = urdf_friction(text)
        noise = np.random.default_rng(2024).normal(0.0, SIGMA, self.q.shape)
        self.effort = self.rigid + self.b * self.qd + self.c * np.sign(self.qd) + noise


@pytest.fixture(scope="module")
def recording() -> Recording:
    return Recording()


@pytest.fixture(scope="module")
def bag(recording: Recording, tmp_path_factory: pytest.TempPathFactory) -> str:
    """The run as an MCAP rosbag2 folder: positions, velocities, efforts."""
    folder = tmp_path_factory.mktemp("bags") / "run"
    return str(write_joint_state_bag(folder, "mcap", recording.t, recording.names,
                                     recording.q, recording.qd, recording.effort))


def table(result: robodyn.api.Result, key: str) -> np.ndarray:
    return result[key]


def test_residual_is_at_the_noise_level(bag: str) -> None:
    """With ir6's own friction, τ_meas − τ_model is the noise: RMS within 10 % of σ,
    peak within 5 σ, and the model explains ≥ 99 % of every joint's torque variance; its
    closed-form positions are noise-free, so q̈ is numpy.gradient's of q̇, said so."""
    result = robodyn.load("ir6").inverse_trajectory(bag)
    np.testing.assert_allclose(result["residual_rms"], SIGMA, rtol=0.1)
    assert (result["residual_peak"] < 5 * SIGMA).all()
    assert (result["explained"] > 0.99).all()
    assert result.info["measured"] == result.joints
    assert result.info["derivatives"]["method"] == "numpy.gradient"
    assert any(note.startswith("derived from q(t) by second-order finite differences")
               and "; the data are noise-free (noise of q̇ " in note for note in result.notes)
    assert not any("disagree" in note for note in result.notes)


def test_friction_is_found_within_its_confidence_intervals(bag: str,
                                                           recording: Recording) -> None:
    """The viscous and Coulomb coefficients fitted to τ_meas − τ_rigid lie within the
    simultaneous 95 % intervals (z = 2.87 for 12 coefficients) of the truth."""
    result = robodyn.load("ir6").inverse_trajectory(bag)
    viscous, coulomb = result["viscous"], result["coulomb"]
    assert (np.abs(viscous - recording.b) <= Z_SIMULTANEOUS * result["viscous_se"]).all()
    assert (np.abs(coulomb - recording.c) <= Z_SIMULTANEOUS * result["coulomb_se"]).all()
    assert (result["viscous_se"] < 0.01).all() and (result["coulomb_se"] < 0.01).all()
    np.testing.assert_allclose(result["rms"], SIGMA, rtol=0.1)


def test_fitted_friction_written_to_a_rotor_file_closes_the_loop(
        bag: str, tmp_path: Path) -> None:
    """Without friction the residual is large; the fit, written into a rotor side file,
    brings it back to the noise level."""
    names = robodyn.load("ir6").joints
    off = tmp_path / "off.toml"
    off.write_text("".join(f"[{n}]\ndamping = 0\nfriction = 0\n" for n in names))
    bare = robodyn.load("ir6", rotors=str(off)).inverse_trajectory(bag)
    assert (bare["residual_rms"] > 5 * SIGMA).all()
    fitted = tmp_path / "fitted.toml"
    fitted.write_text("".join(f"[{n}]\ndamping = {b!r}\nfriction = {c!r}\n" for n, b, c in
                              zip(names, bare["viscous"].tolist(), bare["coulomb"].tolist(),
                                  strict=True)))
    closed = robodyn.load("ir6", rotors=str(fitted)).inverse_trajectory(bag)
    np.testing.assert_allclose(closed["residual_rms"], SIGMA, rtol=0.1)


def test_a_doubled_link_mass_shows_in_the_joints_that_carry_it(bag: str, tmp_path: Path) -> None:
    """forearm_link's mass doubled: the residual grows on shoulder_pan, shoulder_lift
    and elbow (which carry it) and stays at the noise on the wrist joints (which do not)."""
    text = sample("ir6").read_text()
    heavy = re.sub(r'(<link name="forearm_link">.*?<mass value=")2.3(")', r"\g<1>4.6\2", text,
                   count=1, flags=re.S)
    assert heavy != text
    path = tmp_path / "heavy_forearm.urdf"
    path.write_text(heavy)
    result = robodyn.load(str(path)).inverse_trajectory(bag)
    rms = dict(zip(result.joints, result["residual_rms"], strict=True))
    for joint in ("shoulder_pan", "shoulder_lift", "elbow"):
        assert rms[joint] > 5 * SIGMA, rms
    for joint in ("wrist_1", "wrist_2", "wrist_3"):
        assert rms[joint] == pytest.approx(SIGMA, rel=0.1), rms
    assert max(rms, key=rms.get) == "shoulder_lift"  # the one lifting it against gravity


def _csv(path: Path, header: list[str], columns: list[np.ndarray]) -> str:
    rows = np.column_stack(columns).tolist()
    path.write_text(",".join(header) + "\n" + "\n".join(",".join(repr(v) for v in row)
                                                       for row in rows) + "\n")
    return str(path)


@pytest.mark.parametrize("given", ["qdd", "derived"])
def test_degrees_with_header_units_give_the_si_torques(recording: Recording, tmp_path: Path,
                                                       given: str) -> None:
    """The same run as CSV in degrees and ms with header units, or without units and
    --trajectory-units, gives the SI file's torques and comparison: to 1e-12 with q̈
    given; with q̈ derived, to 1e-10 of each column's scale (measured: 1.6e-11), since
    differentiating over 2 ms steps amplifies the last-digit differences that converting
    degrees and ms leaves in q̇ and t."""
    names, t = recording.names, recording.t
    quantities = ("q", "qd", "qdd", "tau") if given == "qdd" else ("q", "qd", "tau")
    values = {"q": recording.q, "qd": recording.qd, "qdd": recording.qdd,
              "tau": recording.effort}
    units = {"q": "deg", "qd": "deg/s", "qdd": "deg/s^2", "tau": "N*m"}
    si = _csv(tmp_path / "si.csv", ["t"] + [f"{p}_{n}" for p in quantities for n in names],
              [t] + [values[p] for p in quantities])
    header = ["t [ms]"] + [f"{p}_{n} [{units[p]}]" for p in quantities for n in names]
    degrees = [t * 1e3] + [values[p] if p == "tau" else np.degrees(values[p])
                           for p in quantities]
    with_units = _csv(tmp_path / "deg.csv", header, degrees)
    bare = _csv(tmp_path / "bare.csv", [re.sub(r" \[.*\]", "", h) for h in header], degrees)
    robot = robodyn.load("ir6")
    runs = [robot.inverse_trajectory(si, output=str(tmp_path / "a.csv"), smooth="50 ms"),
            robot.inverse_trajectory(with_units, output=str(tmp_path / "b.csv"),
                                     smooth="50 ms"),
            robot.inverse_trajectory(bare, output=str(tmp_path / "c.csv"), units="deg, ms",
                                     smooth="50 ms")]
    import pyarrow.csv as pacsv

    tables = [pacsv.read_csv(tmp_path / f"{x}.csv") for x in "abc"]
    assert tables[0].column_names == ["t"] + [f"tau_{n}" for n in names] + [
        f"tau_measured_{n}" for n in names]
    for other in tables[1:]:
        for name in tables[0].column_names:
            expected = tables[0].column(name).to_numpy()
            tolerance = 1e-12 if given == "qdd" else 1e-10 * float(np.abs(expected).max())
            np.testing.assert_allclose(other.column(name).to_numpy(), expected, rtol=1e-12,
                                       atol=tolerance)
    for result in runs[1:]:
        for key in ("residual_rms", "explained", "viscous", "coulomb"):
            np.testing.assert_allclose(result[key], runs[0][key], rtol=1e-9)


def test_a_simulated_run_gives_back_its_torques(recording: Recording, tmp_path: Path) -> None:
    """A table whose tau_<joint> is the torque robodyn itself computes (what `simulate`
    applies) has a residual of rounding only and explains everything."""
    robot = robodyn.load("ir6")
    names = recording.names
    header = ["t"] + [f"{p}_{n}" for p in ("q", "qd", "qdd") for n in names]
    plain = _csv(tmp_path / "plan.csv", header, [recording.t, recording.q, recording.qd,
                                                 recording.qdd])
    robot.inverse_trajectory(plain, output=str(tmp_path / "tau.csv"))
    import pyarrow.csv as pacsv

    tau = pacsv.read_csv(tmp_path / "tau.csv")
    torques = np.column_stack([tau.column(f"tau_{n}").to_numpy() for n in names])
    run = _csv(tmp_path / "run.csv", header + [f"tau_{n}" for n in names],
               [recording.t, recording.q, recording.qd, recording.qdd, torques])
    result = robot.inverse_trajectory(run)
    assert (result["residual_rms"] < 1e-12 * np.abs(torques).max()).all()
    np.testing.assert_allclose(result["explained"], 1.0, atol=1e-12)
    np.testing.assert_allclose(torques, recording.rigid + recording.b * recording.qd
                               + recording.c * np.sign(recording.qd), atol=1e-9)


def _echo(recording: Recording, rows: range) -> str:
    """The run as `ros2 topic echo /joint_states` prints it (block style)."""
    out = []
    for k in rows:
        stamp = 1_700_000_000_000_000_000 + round(recording.t[k] * 1e9)
        lines = ["header:", "  stamp:", f"    sec: {stamp // 10**9}",
                 f"    nanosec: {stamp % 10**9}", "  frame_id: ''", "name:"]
        lines += [f"- {n}" for n in recording.names]
        for field, values in (("position", recording.q), ("velocity", recording.qd),
                              ("effort", recording.effort)):
            lines += [f"{field}:"] + [f"- {v!r}" for v in values[k].tolist()]
        out.append("\n".join(lines) + "\n---\n")
    return "".join(out)


def test_an_echo_stream_gives_the_bags_result(recording: Recording, bag: str,
                                              tmp_path: Path) -> None:
    """`ros2 topic echo /joint_states > run.yaml` of the same messages: the same result."""
    path = tmp_path / "run.yaml"
    path.write_text(_echo(recording, range(len(recording.t))))
    robot = robodyn.load("ir6")
    from_bag, from_echo = robot.inverse_trajectory(bag), robot.inverse_trajectory(str(path))
    for key in ("peak_tau", "rms_tau", "residual_rms", "residual_peak", "viscous", "coulomb"):
        np.testing.assert_array_equal(from_echo[key], from_bag[key])
    assert from_echo.info["source"] == "stream" and from_bag.info["source"] == "bag"


def test_the_plot_series_holds_the_measured_torque(bag: str, recording: Recording) -> None:
    """With measured torques, result.series keeps τ_meas beside τ_model: each bucket's
    lowest and highest measured value are those of the efforts in its time span."""
    result = robodyn.load("ir6").inverse_trajectory(bag)
    series = result.series
    assert series.rows == len(recording.t) and not series.exact
    low, high = series.band("tau_measured")
    model_low, model_high = series.band("tau")
    assert 1000 <= len(series.time) <= 2000
    size = round(series.rows / len(series.time))  # rows per bucket (a power of 2)
    for k in range(0, len(series.time) - 1, 97):
        inside = np.abs(recording.t - series.time[k]) <= (size - 1) / RATE / 2 + 1e-9
        np.testing.assert_array_equal(low[k], recording.effort[inside].min(axis=0))
        np.testing.assert_array_equal(high[k], recording.effort[inside].max(axis=0))
    assert np.abs(model_high - high).max() < 5 * SIGMA and np.abs(model_low - low).max() < 5 * SIGMA


def test_a_bag_without_efforts_has_no_comparison(recording: Recording, tmp_path: Path) -> None:
    """Positions and velocities only: τ(t) and its summary, no measured columns."""
    path = write_joint_state_bag(tmp_path / "run.mcap", "mcap-file", recording.t,
                                 recording.names, recording.q, recording.qd)
    result = robodyn.load("ir6").inverse_trajectory(str(path))
    assert not result.groups and result.series is None and "measured" not in result.info
    assert result["peak_tau"].shape == (6,)
