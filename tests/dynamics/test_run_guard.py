"""The run guard's refusals: q, q̇, q̈, measured τ and the model's τ or base wrench that
are not finite or beyond MAX_MAGNITUDE, each error naming the run, the row counted over
the whole run, its time, the joint and the value."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.description.load import load_description
from robodyn.dynamics.run_guard import RunSource, check_inputs, check_torques
from robodyn.errors import InputError, ModelError
from robodyn.model import build_model
from robodyn.runs.window_choice import MAX_MAGNITUDE
from robodyn.runs.windows import Chunk


@pytest.fixture(scope="module")
def arm():  # type: ignore[no-untyped-def]
    """The two-link arm: joints shoulder and elbow."""
    return build_model(load_description("two_link_arm"))


def _chunk(rows: int = 4, tau: bool = True) -> Chunk:
    """Rows at t = 0.5, 0.6, …, finite and small, with measured torques."""
    t = 0.5 + 0.1 * np.arange(rows)
    values = np.full((rows, 2), 0.25)
    return Chunk(t, values.copy(), values.copy(), values.copy(),
                 values.copy() if tau else None)


SOURCE = RunSource("run.csv", "data row", ("qd_shoulder", "qd_elbow"))


def test_finite_rows_pass_and_unmeasured_torques_are_not_looked_at(arm):
    """Values at MAX_MAGNITUDE itself pass; a NaN τ of a joint not measured is ignored,
    the same NaN of a measured one is refused."""
    chunk = _chunk()
    chunk.q[1, 0] = -MAX_MAGNITUDE
    chunk.tau[2, 1] = np.nan
    check_inputs(arm, chunk, 0, np.array([True, False]), SOURCE)
    with pytest.raises(InputError, match=r"measured torque tau_elbow = nan is not finite"):
        check_inputs(arm, chunk, 0, np.array([True, True]), SOURCE)


def test_a_bad_position_names_the_row_of_the_whole_run_its_time_and_joint(arm):
    """An infinite q in the chunk's third row, after 10 earlier rows: row 13, t = 0.7 s,
    the joint and the column, with the hint about corrupt rows or units."""
    chunk = _chunk()
    chunk.q[2, 1] = np.inf
    with pytest.raises(InputError) as caught:
        check_inputs(arm, chunk, 10, np.array([False, False]), SOURCE)
    assert caught.value.message == ("run.csv: data row 13 (t = 0.7 s), joint 'elbow': "
                                    "position q_elbow = inf is not finite")
    assert caught.value.hint == "is the row corrupt, or its unit wrong?"


def test_a_derived_velocity_beyond_the_bound_blames_the_times(arm):
    """q̇ = 1e101 in a column derived from q(t): "beyond ±1e+100 SI", marked as derived,
    and the hint names t and its unit."""
    chunk = _chunk()
    chunk.qd[0, 0] = -10 * MAX_MAGNITUDE
    with pytest.raises(InputError) as caught:
        check_inputs(arm, chunk, 0, np.array([True, True]), SOURCE)
    assert caught.value.message == (
        "run.csv: data row 1 (t = 0.5 s), joint 'shoulder': velocity qd_shoulder (derived "
        "from q(t)) = -1e+101 is beyond ±1e+100 SI")
    assert "check t and its unit" in caught.value.hint


def test_the_first_quantity_and_row_is_named(arm):
    """With a bad q̈ in row 1 and a bad q in row 3, q is checked first and named; of two
    bad accelerations the earlier row is; a run without τ skips the τ check."""
    chunk = _chunk(tau=False)
    chunk.qdd[0, 1] = np.nan
    chunk.q[3, 0] = np.nan
    with pytest.raises(InputError, match=r"sample 4 \(t = 0\.8 s\), joint 'shoulder': "
                       r"position q_shoulder"):
        check_inputs(arm, chunk, 0, np.array([True, True]), RunSource())
    chunk.q[3, 0] = 0.0
    chunk.qdd[2, 0] = np.inf
    with pytest.raises(InputError, match=r"the trajectory: sample 1 .*acceleration qdd_elbow "
                       r"= nan"):
        check_inputs(arm, chunk, 0, np.array([True, True]), RunSource())


def test_a_torque_that_overflows_is_a_model_error_with_the_state_and_urdf(arm):
    """τ = inf at a row: a ModelError naming the row, the joint, its q, q̇, q̈ and the
    URDF; finite τ passes."""
    chunk = _chunk()
    tau = np.zeros((4, 2))
    check_torques(arm, chunk, tau, None, 0, SOURCE)
    tau[1, 0] = np.inf
    with pytest.raises(ModelError) as caught:
        check_torques(arm, chunk, tau, None, 5, SOURCE)
    message = caught.value.message
    assert message.startswith("run.csv: data row 7 (t = 0.6 s), joint 'shoulder': τ = inf "
                              "(q = 0.25, q̇ = 0.25, q̈ = 0.25) with ")
    assert message.endswith("two_link_arm.urdf: the run's values or the model's numbers "
                            "overflow")


def test_a_base_wrench_that_is_not_finite_is_refused_at_its_row(arm):
    """Finite joint τ, a NaN in the third row of the base wrench columns: ModelError at
    that row; a finite wrench passes."""
    chunk = _chunk()
    tau = np.zeros((4, 2))
    extra = np.ones((4, 6))
    check_torques(arm, chunk, tau, extra, 0, SOURCE)
    extra[2, 4] = np.nan
    with pytest.raises(ModelError, match=r"run.csv: data row 3 \(t = 0\.7 s\): the base's "
                       r"wrench or the contact forces are not finite"):
        check_torques(arm, chunk, tau, extra, 0, SOURCE)
