"""calc/trajectories.py: inverse dynamics over a recorded run, against closed forms (the
pendulum's τ = I q̈ + m g l sin q + b q̇ + f sign q̇ row by row; a floating quadruped's
base or feet carrying m g, its CoM from Pinocchio's own centerOfMass), the file it writes
(read back with csv), its summary, and the input record and notes it adds."""

from __future__ import annotations

import csv

import numpy as np
import pinocchio as pin
import pytest

import robodyn
from robodyn.calc.trajectories import inverse_over_run
from robodyn.errors import OptionError

G = 9.81
I_PIVOT, MGL, DAMP, COULOMB = 0.001 + 0.25, 1.0 * G * 0.5, 0.05, 0.1  # the pendulum sample
OFFSET = 0.2  # [N·m] the "measured" torques' bias over the model


def _rows(path) -> list[dict[str, str]]:  # type: ignore[no-untyped-def]
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


@pytest.fixture(scope="module")
def motion():  # type: ignore[no-untyped-def]
    """A pendulum run: q = 0.2 sin 2t + t (q̇ > 0 throughout, so sign q̇ = 1), with q̇, q̈
    given and its closed-form τ."""
    t = np.linspace(0.0, 1.0, 101)
    q, qd, qdd = 0.2 * np.sin(2 * t) + t, 0.4 * np.cos(2 * t) + 1.0, -0.8 * np.sin(2 * t)
    tau = I_PIVOT * qdd + MGL * np.sin(q) + DAMP * qd + COULOMB
    return t, q, qd, qdd, tau


def _write(path, motion, measured: bool) -> str:  # type: ignore[no-untyped-def]
    t, q, qd, qdd, tau = motion
    header = "t,q_pivot,qd_pivot,qdd_pivot" + (",tau_pivot" if measured else "")
    columns = [t, q, qd, qdd] + ([tau + OFFSET] if measured else [])
    lines = [",".join(f"{v:.17g}" for v in row) for row in zip(*columns, strict=True)]
    path.write_text(header + "\n" + "\n".join(lines) + "\n")
    return str(path)


@pytest.fixture(scope="module")
def pendulum():  # type: ignore[no-untyped-def]
    return robodyn.load("pendulum")


def test_torques_of_every_row_are_the_closed_form(pendulum, motion, tmp_path):
    """τ(t) written to a CSV is the closed form row by row; the summary's peak and RMS
    are those of the closed form, the progress reaches all rows, the note names the file."""
    t, _, qd, _, tau = motion
    run = _write(tmp_path / "run.csv", motion, measured=False)
    seen: list[tuple[int, int]] = []
    result = inverse_over_run(pendulum, run, output="tau.csv",
                              on_progress=lambda done, total: seen.append((done, total)))
    rows = _rows("tau.csv")
    assert list(rows[0]) == ["t", "tau_pivot"]
    np.testing.assert_allclose([float(r["t"]) for r in rows], t, rtol=1e-15)
    np.testing.assert_allclose([float(r["tau_pivot"]) for r in rows], tau, rtol=1e-12)
    np.testing.assert_allclose(result["peak_tau"], [np.abs(tau).max()], rtol=1e-12)
    np.testing.assert_allclose(result["peak_tau_time"], [t[np.abs(tau).argmax()]])
    np.testing.assert_allclose(result["rms_tau"], [np.sqrt(np.mean(tau**2))], rtol=1e-12)
    np.testing.assert_allclose(result["peak_qd"], [qd.max()], rtol=1e-12)
    assert seen[-1] == (101, 101)
    assert result.info["torques"] == "tau.csv"
    assert "τ(t) written to tau.csv" in result.notes
    assert result.series is None  # no measured τ, no series asked for


def test_the_inputs_record_is_the_robots_and_the_trajectory(pendulum, motion, tmp_path):
    """The inputs are the robot's record (no state: the run is the state) and the run."""
    run = _write(tmp_path / "run.csv", motion, measured=False)
    result = inverse_over_run(pendulum, run)
    assert result.inputs == {**pendulum.inputs(), "trajectory": run}
    assert result.info["torques"] is None
    assert not any("written" in note for note in result.notes)


def test_measured_torques_are_compared_and_their_friction_fitted(pendulum, motion, tmp_path):
    """τ_meas = τ_model + 0.2 N·m: the residual is 0.2 throughout; the friction fitted to
    τ_meas − τ_rigid is b = 0.05 and c = 0.1 + 0.2 (q̇ > 0: the bias is Coulomb-like);
    the file carries τ_meas beside τ; a series is kept for plots."""
    _, _, _, _, tau = motion
    run = _write(tmp_path / "run.csv", motion, measured=True)
    result = inverse_over_run(pendulum, run, output="tau.csv")
    rows = _rows("tau.csv")
    np.testing.assert_allclose([float(r["tau_measured_pivot"]) for r in rows], tau + OFFSET,
                               rtol=1e-15)
    np.testing.assert_allclose(result["residual_rms"], [OFFSET], rtol=1e-9)
    np.testing.assert_allclose(result["residual_peak"], [OFFSET], rtol=1e-9)
    np.testing.assert_allclose(result["viscous"], [DAMP], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(result["coulomb"], [COULOMB + OFFSET], rtol=1e-6)
    assert result.info["measured"] == ["pivot"]
    assert result.series is not None
    assert "τ(t) written to tau.csv (with tau_measured_<joint>)" in result.notes


def test_series_are_kept_when_asked(pendulum, motion, tmp_path):
    """series > 0 keeps τ(t) for plots even without measured torques."""
    run = _write(tmp_path / "run.csv", motion, measured=False)
    assert inverse_over_run(pendulum, run, series=50).series is not None


def test_degrees_by_default_units(motion, tmp_path):
    """units="deg" reads a header without units in degrees: the same τ as radians."""
    robot = robodyn.load("pendulum", friction=False)
    t, q, *_ = motion
    path = tmp_path / "deg.csv"
    path.write_text("t,q_pivot\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in
                                                zip(t, np.degrees(q), strict=True)) + "\n")
    rad = tmp_path / "rad.csv"
    rad.write_text("t,q_pivot\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in
                                             zip(t, q, strict=True)) + "\n")
    inverse_over_run(robot, str(path), output="deg_tau.csv", units="deg", smooth="off")
    inverse_over_run(robot, str(rad), output="rad_tau.csv", smooth="off")
    np.testing.assert_allclose([float(r["tau_pivot"]) for r in _rows("deg_tau.csv")],
                               [float(r["tau_pivot"]) for r in _rows("rad_tau.csv")],
                               rtol=1e-9, atol=1e-12)


def test_a_joint_the_run_lacks_is_held(tmp_path):
    """The arm's run gives only the shoulder; hold puts the elbow at 0.5 rad, at rest: τ
    is the closed-form holding torque there, and info["held"] says where."""
    arm = robodyn.load("two_link_arm")
    path = tmp_path / "shoulder.csv"
    path.write_text("t,q_shoulder\n0,0.3\n0.1,0.3\n0.2,0.3\n")
    result = inverse_over_run(arm, str(path), output="tau.csv", hold={"elbow": 0.5})
    c1, c12 = np.cos(0.3), np.cos(0.8)
    expected = G * np.array([(1.0 + 0.5) * 1.0 * c1 + 0.5 * 0.8 * c12, 0.5 * 0.8 * c12])
    for row in _rows("tau.csv"):
        np.testing.assert_allclose([float(row["tau_shoulder"]), float(row["tau_elbow"])],
                                   expected, rtol=1e-12)
    assert result.info["held"] == {"elbow": 0.5}


def test_contacts_of_a_fixed_base_are_refused(pendulum, motion, tmp_path):
    """A fixed robot needs no contacts: refused, pointing at --base floating."""
    run = _write(tmp_path / "run.csv", motion, measured=False)
    with pytest.raises(OptionError, match="--contact needs a floating base"):
        inverse_over_run(pendulum, run, contacts=["bob"])


@pytest.fixture(scope="module")
def quadruped(tmp_path_factory):  # type: ignore[no-untyped-def]
    """The floating quadruped standing still for 0.1 s (q = 0.5, −1 per leg), no base_
    columns: its base at the origin, at rest."""
    robot = robodyn.load("quadruped", base="floating")
    path = tmp_path_factory.mktemp("quadruped") / "still.csv"
    q = [0.5, -1.0] * 4
    lines = [",".join(map(str, [0.01 * i, *q])) for i in range(11)]
    path.write_text("t," + ",".join(f"q_{n}" for n in robot.joints) + "\n"
                    + "\n".join(lines) + "\n")
    return robot, str(path), q


def test_a_floating_base_carries_the_weight_in_every_row(quadruped, tmp_path):
    """Without contacts the base wrench (world axes, about the base origin) is the
    weight m g upward and c × m g, c the CoM by Pinocchio's centerOfMass of a free-flyer
    model built here; a note says the base was held at the origin."""
    robot, path, q = quadruped
    result = inverse_over_run(robot, path, output="base.csv")
    model = pin.buildModelFromUrdf(robot.model.description.path, pin.JointModelFreeFlyer())
    data = model.createData()
    com = pin.centerOfMass(model, data, np.array([0, 0, 0, 0, 0, 0, 1.0, *q]))
    weight = np.array([0.0, 0.0, pin.computeTotalMass(model) * G])
    expected = np.concatenate([weight, np.cross(com, weight)])
    keys = ["base_fx", "base_fy", "base_fz", "base_mx", "base_my", "base_mz"]
    rows = _rows("base.csv")
    assert len(rows) == 11
    for row in rows:
        np.testing.assert_allclose([float(row[k]) for k in keys], expected, rtol=1e-12,
                                   atol=1e-9)
    assert "no base_ columns: the base is held at the origin, at rest" in result.notes
    assert "contacts" not in result.inputs


def test_a_floating_runs_contacts_are_in_its_inputs(quadruped, tmp_path):
    """On four feet, their normal forces sum to m g in every row (written as f_<frame>_z),
    and the inputs record the contacts (as `inverse` and `simulate` do)."""
    robot, path, _ = quadruped
    feet = ["FL_foot", "FR_foot", "HL_foot", "HR_foot"]
    result = inverse_over_run(robot, path, output="feet.csv", contacts=feet)
    mass = pin.computeTotalMass(robot.model.model)
    for row in _rows("feet.csv"):
        assert sum(float(row[f"f_{foot}_z"]) for foot in feet) == pytest.approx(mass * G,
                                                                               rel=1e-12)
    assert result.inputs["contacts"] == [f"{foot}:point" for foot in feet]
    assert result.inputs["trajectory"] == path


@pytest.mark.parametrize("series", [-1, "10", 2.5, True])
def test_series_must_be_a_whole_number_of_points(pendulum, motion, tmp_path, series):
    """series= of a negative number, a text, a fraction or a bool is refused as an
    InputError before the run is read (-1 used to keep none silently, "10" raised a
    bare TypeError)."""
    from robodyn.errors import InputError

    path = _write(tmp_path / "run.csv", motion, measured=False)
    with pytest.raises(InputError, match=r"^series: expected a whole number of points"):
        inverse_over_run(pendulum, path, series=series)
    assert inverse_over_run(pendulum, path, series=np.int64(5)).series is not None
