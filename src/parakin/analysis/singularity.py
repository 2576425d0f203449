"""Singularity measures of a Jacobian, with rotational columns homogenised by a length.

A Jacobian that mixes translations (m) and rotations (rad) has no meaningful
condition number until its columns share a unit (seed 002 sec. 3.6 and seed 003
sec. I both stress this). parakin makes the choice explicit: the columns of the
angular velocity components are divided by a *characteristic length* ``L``,
which is the same as measuring rotations by the speed ``L |omega|`` they give to
a point at distance ``L``. The default for every robot is its platform radius
(the mean distance of the platform joints from the platform reference point),
which makes the measure invariant under a change of units and comparable across
designs of different sizes. Pass another ``L`` to study its influence.

Measures (all batched over leading axes):

* ``determinant`` of the homogenised Jacobian (square Jacobians only; NaN
  otherwise, and NaN where the Jacobian is undefined). Its sign tells the side
  of the singularity locus;
* ``inverse_condition`` = sigma_min / sigma_max (2-norm), in [0, 1], 0 at a
  singularity, 1 at an isotropic pose;
* ``min_singular_value`` sigma_min of the homogenised Jacobian (in joint units
  per unit of homogenised twist).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.pose import Pose
from parakin.robots.protocols import rotational_mask

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SingularityMeasures:
    """Determinant, inverse condition number and smallest singular value (batched)."""

    determinant: FloatArray
    inverse_condition: FloatArray
    min_singular_value: FloatArray
    characteristic_length: float

    def to_json(self) -> dict[str, Any]:
        """JSON of a single configuration (CLI key ``"measures"``)."""
        det = float(self.determinant)
        return {
            "determinant": det if np.isfinite(det) else None,
            "inverse_condition": float(self.inverse_condition),
            "min_singular_value": float(self.min_singular_value),
            "characteristic_length": self.characteristic_length,
        }


def homogenise(jacobian: FloatArray, rotational: NDArray[np.bool_], characteristic_length: float) -> FloatArray:
    """Divide the rotational columns of ``jacobian`` by ``characteristic_length``.

    ``J t = J_h t_h`` with ``t_h`` the twist whose angular part is multiplied by
    ``L``: every entry of ``t_h`` is then a velocity.
    """
    if characteristic_length <= 0 or not np.isfinite(characteristic_length):
        raise ValueError(f"characteristic_length must be a positive length, got {characteristic_length!r}")
    scale = np.where(rotational, 1.0 / characteristic_length, 1.0)
    return jacobian * scale


GRAM_SWITCH = 1e-3
"""Below this inverse condition number the Gram-matrix estimate is replaced by an SVD."""


def extreme_singular_values(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Largest and smallest singular values of a batch ``(..., m, n)``, as accurate as an SVD.

    The eigenvalues of the Gram matrix (``A^T A`` or ``A A^T``, the smaller one) give
    ``sigma^2`` at about half the cost of a batched SVD. Their absolute error is about
    ``eps * sigma_max^2``, so the relative error of ``sigma_min`` is about
    ``eps / (2 * inv_cond^2)``: below 1e-9 while the inverse condition number is above
    ``GRAM_SWITCH``. Where it is below, the entries are recomputed by an SVD, so nearly
    singular matrices (those whose measures matter most) keep full accuracy.
    """
    m, n = a.shape[-2:]
    at = np.swapaxes(a, -1, -2)
    gram = at @ a if m >= n else a @ at
    lam = np.linalg.eigvalsh(gram)
    smax = np.sqrt(np.maximum(lam[..., -1], 0.0), out=np.empty(lam.shape[:-1]))
    smin = np.sqrt(np.maximum(lam[..., 0], 0.0), out=np.empty(lam.shape[:-1]))
    with np.errstate(invalid="ignore", divide="ignore"):
        poor = ~(smin > GRAM_SWITCH * smax)
    if poor.any():
        sv = np.linalg.svd(a[poor], compute_uv=False)
        smax[poor], smin[poor] = sv[..., 0], sv[..., -1]
    return smax, smin


def jacobian_measures(
    jacobian: FloatArray, rotational: NDArray[np.bool_], characteristic_length: float
) -> SingularityMeasures:
    """Measures of a batch of Jacobians ``(..., m, n)`` whose columns ``rotational`` are angular."""
    jh = homogenise(np.asarray(jacobian, dtype=float), rotational, characteristic_length)
    # A degenerate configuration (e.g. a leg of zero length) has no Jacobian: report it as
    # singular (inverse condition 0, determinant NaN) instead of failing the whole batch.
    finite = np.all(np.isfinite(jh), axis=(-2, -1))
    if not finite.all():
        jh = np.where(finite[..., None, None], jh, 0.0)
    smax, smin = extreme_singular_values(jh)
    with np.errstate(invalid="ignore", divide="ignore"):
        inverse_condition = np.where(smax > 0, smin / smax, 0.0)
    if jh.shape[-1] == jh.shape[-2]:
        det = np.linalg.det(jh)
        if not finite.all():
            det = np.where(finite, det, np.nan)
    else:
        det = np.full(jh.shape[:-2], np.nan)
    return SingularityMeasures(det, inverse_condition, smin, float(characteristic_length))


def singularity_measures(
    robot: Any, pose: Pose, characteristic_length: float | None = None, ik: Any = None
) -> SingularityMeasures:
    """Measures of a holonomic robot's inverse Jacobian at ``pose`` (batched).

    ``characteristic_length`` defaults to ``robot.characteristic_length``; ``ik``
    (the pose's inverse kinematics) is reused when the robot's Jacobian accepts it.
    """
    length = robot.characteristic_length if characteristic_length is None else characteristic_length
    jac = robot.inverse_jacobian(pose) if ik is None else robot.inverse_jacobian(pose, ik)
    return jacobian_measures(jac, rotational_mask(robot.task_space), length)
