"""Measured torques against the model's, accumulated chunk by chunk in bounded memory.

Per joint with a measured torque: the residual e = τ_meas − τ_model (its RMS and its
peak with the time), the share of the measured torque's variance the model explains,
1 − ‖τ_meas − τ_model‖² / ‖τ_meas − mean(τ_meas)‖², and the viscous and Coulomb friction
that best explain τ_meas − τ_rigid (`dynamics.friction_fit`; τ_rigid leaves the URDF's
own friction out, so the fit is what `<dynamics damping friction>` should say). The
plots' time series are `dynamics.series.Series`'s.
"""

from __future__ import annotations

import numpy as np

from robodyn.dynamics.friction_fit import FrictionFitter, JointFit
from robodyn.model import RobotModel
from robodyn.results import ColumnGroup, column
from robodyn.values import units

DISAGREE = 0.5  # a share explained below this: the model and the data disagree


class Comparison:
    """Residual statistics and friction fit of a run with measured torques.

    Args:
        robot: the model.
        measured: per joint, whether the run has its measured torque.
    """

    def __init__(self, robot: RobotModel, measured: np.ndarray) -> None:
        n = len(robot.joints)
        self.robot = robot
        self.measured = np.asarray(measured, dtype=bool)
        self.count = 0
        self.sum = np.zeros(n)
        self.squares = np.zeros(n)
        self.error_squares = np.zeros(n)
        self.peak = np.zeros(n)
        self.peak_time = np.full(n, np.nan)
        self.fitter = FrictionFitter([j.prismatic for j in robot.joints])

    def add(self, t: np.ndarray, qd: np.ndarray, model: np.ndarray, rigid: np.ndarray,
            measured: np.ndarray) -> None:
        """Fold in rows: times [s], velocities, the model's torques (with the friction
        that applies), the rigid-body torques (without any) and the measured torques,
        each (N, n); unmeasured joints' columns are ignored."""
        tau = np.where(self.measured, measured, 0.0)
        error = np.where(self.measured, tau - model, 0.0)
        self.sum += tau.sum(axis=0)
        self.squares += (tau**2).sum(axis=0)
        self.error_squares += (error**2).sum(axis=0)
        magnitude = np.abs(error)
        rows = magnitude.argmax(axis=0)
        best = magnitude[rows, np.arange(tau.shape[1])]
        better = best > self.peak
        self.peak = np.where(better, best, self.peak)
        self.peak_time = np.where(better, t[rows], self.peak_time)
        self.fitter.add(qd, np.where(self.measured, tau - rigid, 0.0))
        self.count += len(t)

    def groups(self) -> list[ColumnGroup]:
        """Two tables: measured against the model, and the friction fit."""
        joints = self.robot.joints
        n = len(joints)
        torque = [units.FORCE if j.prismatic else units.TORQUE for j in joints]
        damping = [units.LINEAR_DAMPING if j.prismatic else units.DAMPING
                   for j in joints]
        count = max(self.count, 1)
        explained = self.explained()
        hide = np.where(self.measured, 1.0, np.nan)
        comparison = ColumnGroup("comparison", "measured τ against the model", [
            column("rms_measured", "RMS τ_meas", np.sqrt(self.squares / count) * hide, torque),
            column("residual_rms", "RMS residual", np.sqrt(self.error_squares / count) * hide,
                   torque),
            column("residual_peak", "peak |residual|", self.peak * hide, torque),
            column("residual_peak_time", "at t", self.peak_time * hide, [units.TIME] * n),
            column("explained", "explained", explained * hide, [units.NUMBER] * n),
        ])
        fits = self.fits()
        friction = ColumnGroup("friction_fit", "friction fitted to τ_meas − τ_rigid "
                               "(b·q̇ + c·sign(q̇), ± 1 standard error)", [
            column("viscous", "damping b", [f.viscous for f in fits], damping),
            column("viscous_se", "± b", [f.viscous_se for f in fits], damping),
            column("coulomb", "friction c", [f.coulomb for f in fits], torque),
            column("coulomb_se", "± c", [f.coulomb_se for f in fits], torque),
            column("rms", "RMS after fit", [f.rms for f in fits], torque),
            column("samples", "samples", [f.samples for f in fits], [units.NUMBER] * n),
            column("block", "SE block", [f.block for f in fits], [units.NUMBER] * n),
        ], nested=True)
        return [comparison, friction]

    def explained(self) -> np.ndarray:
        """Per joint, the share of τ_meas's variance the model explains (NaN where
        τ_meas is constant or not measured)."""
        count = max(self.count, 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            spread = self.squares - self.sum**2 / count
            # the spread is a difference of sums: below 1e-10 of them it is their rounding
            # (a constant τ_meas), and no share of it can be explained
            return np.where(spread > 1e-10 * self.squares,
                            1 - self.error_squares / spread, np.nan)

    def disagreement_notes(self) -> list[str]:
        """A plain sentence for each measured joint whose share explained is below
        `DISAGREE` (or negative: the model is worse than τ_meas's mean)."""
        notes = []
        for joint, share, measured in zip(self.robot.joints, self.explained(),
                                          self.measured, strict=True):
            if measured and share < DISAGREE:
                notes.append(
                    f"joint '{joint.name}': the model and the data disagree: the model "
                    f"explains {max(share, 0.0):.0%} of the measured torque's variance "
                    f"(explained {share:.3g} < {DISAGREE:g}); before trusting the model "
                    "or the friction fit, check the URDF's masses, inertias and friction, "
                    "the torque's sign and units, and the derivatives' window (--smooth)")
        return notes

    def fits(self) -> list[JointFit]:
        """The friction fit of every joint (a reason instead for unmeasured joints)."""
        return [fit if self.measured[i] else JointFit(reason="no measured torque")
                for i, fit in enumerate(self.fitter.result())]

    def fit_notes(self) -> list[str]:
        """Why a measured joint has no fit, or only rough standard errors."""
        notes = []
        for joint, fit, measured in zip(self.robot.joints, self.fits(), self.measured,
                                        strict=True):
            if not measured:
                continue
            if fit.reason is not None:
                notes.append(f"joint '{joint.name}': no friction fit: {fit.reason}")
            elif fit.rough:
                notes.append(f"joint '{joint.name}': the residual stays correlated over "
                             f"blocks of {fit.block} samples: its friction standard errors "
                             "are rough (a longer run helps)")
        return notes
