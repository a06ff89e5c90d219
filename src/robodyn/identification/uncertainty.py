"""Standard errors of the identified physical parameters, and which ones the runs determine.

The consistent fit minimises ‖R x − z‖² + λ ‖(x − x₀)/s‖² (`fit.py`): the data term is
the weighted least squares of all the fitted rows (weights 1/σ_j, so in units of the
noise variance), the second a Gaussian prior of standard deviation s (each parameter's
size) around the URDF's values. Its curvature is the information of the estimate
(a Laplace approximation at the solution):

    H = Sᵀ RᵀR S / σ̂² + λ 1        (in the scaled unknowns u = x / s)
    Σ_u = H⁻¹                       (the covariance of u; Σ_x = S Σ_u S)

with σ̂² the weighted residual's variance at the solution (≈ 1 when the per-joint noise
is right; larger when the model misses something, which widens the errors). This is the
base-parameter covariance σ² (WᵀW)⁻¹ of the weighted least squares (what the base
table's standard errors are), carried to every parameter through the prior — which is
what decides the combinations the torques do not see.

Every physical quantity f(x) of a link — mass, centre of mass c = h/m, principal moments
(the eigenvalues of the inertia about the centre of mass) — gets σ_f² = ∇f Σ_x ∇fᵀ, the
gradient by central differences (step 1e-6 of each parameter's size; an eigenvalue's
derivative is smooth except where two moments coincide). The same quantity's prior
standard deviation is ∇f Σ_prior ∇fᵀ with Σ_prior = S² / λ. A quantity is *determined*
by the runs when the data shrink its standard deviation to at most half the prior's
(`DETERMINED_SHARE`), judged at the reference strength λ = 1 (a prior of each
parameter's size), whatever λ the fit chose: what the data determine does not depend on
how strongly the fit was then pulled toward the URDF. Undetermined quantities keep the
prior's spread at that reference (about the parameter's own size, not size/√λ of a λ
the data could not inform), and the summary says "kept from the prior" instead of
showing an error the run did not earn (a revolute chain's link masses, for one, are only
seen in combinations with the previous link's moments).

Not accounted for: the constraints (where a bound is active — an armature or friction
at 0, a body at its pseudo-inertia margin — the error is the unconstrained one), the
noise of q and q̇ entering the regressor, and residuals correlated in time (unmodelled
dynamics): the errors are then optimistic. tests/identification/test_uncertainty.py
measures their coverage on synthetic runs with white noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robodyn.identification.merge import inertial_of
from robodyn.identification.regressor import JOINT_PARAMETERS, Layout

DETERMINED_SHARE = 0.5  # determined: σ at most this share of the prior's σ (at λ = 1)
REFERENCE_WEIGHT = 1.0  # the prior strength at which "determined" is judged
STEP = 1e-6  # central-difference step, a share of each parameter's size


@dataclass(frozen=True)
class Spread:
    """Standard errors and whether the runs determine each value (the rest keep the
    prior's spread).

    Attributes:
        error: the standard errors, SI, in the order of the values they belong to.
        determined: per value, whether the data (not the prior) decide it.
    """

    error: tuple[float, ...]
    determined: tuple[bool, ...]


@dataclass(frozen=True)
class LinkSpread:
    """A link's identified mass [kg], centre of mass [m] and principal moments [kg·m²]:
    their spreads."""

    mass: Spread
    com: Spread
    principal: Spread


@dataclass(frozen=True)
class JointSpread:
    """A joint's viscous friction, Coulomb friction, armature and offset: their spreads
    (one value each)."""

    viscous: Spread
    coulomb: Spread
    armature: Spread
    offset: Spread


@dataclass(frozen=True)
class Posterior:
    """The covariance of the scaled unknowns u = x / s, and what it gives.

    Attributes:
        covariance: Σ_u (P, P); scale: s (P,); weight: λ; variance: σ̂².
        reference: Σ_u at λ = REFERENCE_WEIGHT, which decides what is determined.
    """

    covariance: np.ndarray
    scale: np.ndarray
    weight: float
    variance: float
    reference: np.ndarray

    def spread(self, gradient: np.ndarray) -> Spread:
        """The spreads of quantities whose gradients in x are the rows of `gradient`."""
        g = np.atleast_2d(gradient) * self.scale  # gradients in u
        error = np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", g, self.covariance, g), 0.0))
        seen = np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", g, self.reference, g), 0.0))
        prior = np.sqrt(np.einsum("ij,ij->i", g, g) / REFERENCE_WEIGHT)
        determined = seen <= DETERMINED_SHARE * prior
        error = np.where(determined, error, seen)  # the rest: the prior's own spread
        return Spread(tuple(float(e) for e in error), tuple(bool(d) for d in determined))


def posterior(R: np.ndarray, z: np.ndarray, rest: float, x: np.ndarray, scale: np.ndarray,
              weight: float, rows: int, rank: int) -> Posterior:
    """The Laplace approximation of the consistent fit at its solution x.

    Args:
        R, z, rest: the reduced data term ‖R x − z‖² + rest (`fit.reduce_data`).
        scale: each parameter's size s; weight: the prior's λ.
        rows: the weighted rows fitted (samples × measured joints); rank: the base
            parameters' count (the degrees of freedom the data use).
    """
    residual = float(np.sum((R @ x - z) ** 2)) + rest
    variance = max(residual / max(rows - rank, 1), 1e-300)
    Rs = R * scale
    information = Rs.T @ Rs / variance
    return Posterior(_inverse(information, weight), scale, weight, variance,
                     _inverse(information, REFERENCE_WEIGHT))


def _inverse(information: np.ndarray, weight: float) -> np.ndarray:
    """(information + λ 1)⁻¹, symmetric positive definite for λ > 0."""
    values, vectors = np.linalg.eigh(information + weight * np.eye(len(information)))
    return (vectors / values) @ vectors.T


def link_quantities(phi: np.ndarray) -> np.ndarray:
    """Mass [kg], centre of mass [m] (3) and ascending principal moments [kg·m²] (3) of
    a link's 10 dynamic parameters."""
    inertial = inertial_of(phi)
    return np.concatenate([[inertial.mass], inertial.com, inertial.principal()])


def link_spreads(found: Posterior, x: np.ndarray, carried: np.ndarray,
                 where: Layout) -> list[LinkSpread]:
    """Per body of the layout, the spreads of its child link's mass, COM and principal
    moments (the fixed links it carries are constants, `merge`)."""
    out = []
    for k in range(len(where.bodies)):
        s = where.body_slice(k)
        phi = x[s] - carried[k]
        gradient = np.zeros((7, where.size))
        for i in range(10):
            h = STEP * found.scale[s.start + i]
            step = np.zeros(10)
            step[i] = h
            gradient[:, s.start + i] = (link_quantities(phi + step)
                                        - link_quantities(phi - step)) / (2 * h)
        every = found.spread(gradient)
        parts = [Spread(every.error[a:b], every.determined[a:b])
                 for a, b in ((0, 1), (1, 4), (4, 7))]
        out.append(LinkSpread(*parts))
    return out


def joint_spreads(found: Posterior, where: Layout) -> dict[str, JointSpread]:
    """Per user joint (by name), the spreads of its friction, armature and offset (an
    offset not identified: error 0, not determined)."""
    index = {name: j for j, name in enumerate(where.joints)}
    out = {}
    for u, name in enumerate(where.user_joints):
        j = index[name]
        values = []
        for kind in JOINT_PARAMETERS:
            values.append(found.spread(_unit(where.size, where.joint_column(kind, j))))
        if where.offsets:
            values.append(found.spread(_unit(where.size, where.offset_column(u))))
        else:
            values.append(Spread((0.0,), (False,)))
        out[name] = JointSpread(*values)
    return out


def _unit(size: int, column: int) -> np.ndarray:
    """The gradient of parameter `column` itself."""
    gradient = np.zeros(size)
    gradient[column] = 1.0
    return gradient
