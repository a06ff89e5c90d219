"""What the dynamics diagnostics measure: the worst sample per rule, and every number.

Each diagnostic measures a number at every sampled pose. `Worst` keeps, per rule, the
worst sample's finding, and per measured quantity its largest value and the pose where
it occurred; the check stores both as evidence (`Target.evidence`) for reports, pass or
fail. `definiteness` is the Cholesky and condition-number test shared by the model with
every joint independent and the coupled one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from robodyn.checks.context import Target

EXACT = 1e-9  # relative agreement of identities that hold to rounding
SKEW = 1e-6  # Ṁ − 2C with Ṁ by Richardson differences of CRBA: a real defect is O(1)
GRADIENT = 1e-4  # g(q) against central differences of the potential energy
STILL = 1e-9  # [rad/s²] or [m/s²]: acceleration of a resting robot with gravity off


def relative(a: np.ndarray, b: np.ndarray) -> float:
    """max |a − b| divided by the larger of max |a| and max |b| (at least 1e-12)."""
    scale = max(float(np.abs(a).max(initial=0)), float(np.abs(b).max(initial=0)), 1e-12)
    return float(np.abs(a - b).max(initial=0)) / scale


def joint_line(target: Target, subject: str | None) -> int | None:
    """The line of a joint a finding concerns (None for the base or the whole robot)."""
    if subject is None or subject.startswith("base_"):
        return None
    return target.description.joint(subject).line


def pose_text(values: np.ndarray) -> str:
    """'q = (0.1, -0.5)' for messages."""
    return "q = (" + ", ".join(f"{v:.3g}" for v in values) + ")"


class Worst:
    """The worst sample of each rule, and every quantity's largest value and its pose.

    Attributes:
        entries: rule → (score, message, subject) of its worst sample.
        measured: quantity → its largest value over the samples.
        where: quantity → the joint positions [rad] or [m] where that value occurred.
    """

    def __init__(self) -> None:
        self.entries: dict[str, tuple[float, str, str | None]] = {}
        self.measured: dict[str, float] = {}
        self.where: dict[str, np.ndarray] = {}

    def measure(self, name: str, value: float, positions: np.ndarray) -> None:
        """Fold in one sample's value of a quantity, measured at `positions`."""
        if name not in self.measured or float(value) > self.measured[name]:
            self.measured[name] = float(value)
            self.where[name] = np.array(positions, dtype=float)

    def note(self, rule: str, score: float, message: str, subject: str | None = None) -> None:
        """A sample that breaks a rule; the highest score is the one reported."""
        if rule not in self.entries or score > self.entries[rule][0]:
            self.entries[rule] = (score, message, subject)


def definiteness(target: Target, M: np.ndarray, positions: np.ndarray, worst: Worst,
                 names: list[str], which: str) -> np.ndarray:
    """D002 (Cholesky) and D003 (condition number) of a mass matrix; its eigenvalues.

    Args:
        target: the file being checked (for its condition limit).
        M: the symmetric mass matrix [SI] at `positions` [rad] or [m].
        worst: where the numbers go ("min_eigenvalue_negated", "condition", prefixed
            "coupled_" when `which` is set).
        names: the joint of each row of M.
        which: "" for the model with every joint independent, else how to name M.
    """
    eigenvalues, vectors = np.linalg.eigh(M)
    weakest = names[int(np.argmax(np.abs(vectors[:, 0])))]
    key = "coupled_" if which else ""
    worst.measure(f"{key}min_eigenvalue_negated", -eigenvalues[0], positions)
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        worst.note("D002", -eigenvalues[0], f"at {pose_text(positions)}, M{which} is not "
                   f"positive definite: smallest eigenvalue {eigenvalues[0]:.3g}, mostly along "
                   f"joint '{weakest}'", weakest)
        return eigenvalues
    condition = eigenvalues[-1] / eigenvalues[0]
    worst.measure(f"{key}condition", condition, positions)
    if condition > target.options.condition_limit:
        worst.note("D003", condition, f"at {pose_text(positions)}, M{which} has condition "
                   f"number {condition:.3g} (smallest eigenvalue {eigenvalues[0]:.3g}, mostly "
                   f"along joint '{weakest}'), above {target.options.condition_limit:.3g}",
                   weakest)
    return eigenvalues


HINTS = {
    "D001": "report it: Pinocchio's RNEA and CRBA should agree on any model",
    "D002": "a link with no mass or inertia about the joint's axis makes M singular: give "
            "the bodies below that joint real mass properties",
    "D003": "a very light or very small body on a joint makes M nearly singular: check "
            "its mass and inertia, or lock the joint",
    "D004": "the mass properties are not physical: see the inertia findings",
    "D005": "report it: the Coriolis matrix should satisfy this on any model",
    "D006": "report it: the equation of motion should hold on any model",
    "D007": "report it: RNEA at rest should equal the gravity torques",
    "D008": "report it: without gravity a resting robot stays at rest",
    "D009": "check the gravity vector and its sign convention",
    "D010": "use a smaller --dt, or --integrator rk4; light free joints (fingers) can be "
            "locked with --lock",
    "D011": "nothing to do: a note on what was judged; the calculations use the coupled "
            "model",
}
