"""H4 (seed 002 sec. 3): four linear drives along z, (S-S)2 chains, articulated plate.

The traveling plate has a central bar ``C1C2`` that rotates by ``theta`` and two
lateral bars that translate (seed 002 eqs. (7)-(8))::

    C1 = X - h R(theta) e_x,   C2 = X + h R(theta) e_x,
    B1 = C1 - d e_y,  B2 = C1 + d e_y,  B3 = C2 + d e_y,  B4 = C2 - d e_y,

``A_i = P_i + q_i e_z`` and rods ``|A_i B_i| = M_i``.  This is the
``circular`` plate of :mod:`parakin.robots.schoenflies` with ``sigma = (-h, -h, h, h)``
and ``ratio = 1``; the lateral bars are not coupled to each other (each may
turn about z if its two rod pairs allow it), hence the 4x4 internal matrix.

Two geometries:

* :func:`h4_example` -- the numerical example of seed 002 sec. 3.2.2
  (reconstructed: h = d = 6, Qz = 42, M1 = M2 = sqrt(3) Qz, M3 = M4 = sqrt(2) Qz,
  the extraction lost the square roots; P1 = (-48, -48), P2 = (-48, 48),
  P3 = (6, 48), P4 = (48, -6), all mm).  The pose z is the height of the B
  points (Qz is the home value of q).  It is the non-symmetric arrangement.
* :func:`h4_symmetric` -- the same plate with the actuators at 90 degrees to
  each other, P_i = (+-48, +-48) mm and all rods sqrt(3) Qz.

Both are returned in SI units (metres).
"""

from __future__ import annotations

import numpy as np

from parakin.robots.schoenflies import SchoenfliesRobot

__all__ = ["MM", "h4_example", "h4_symmetric"]

MM = 1e-3
_H = _D = 6.0
_QZ = 42.0


def _pair_axes(base_mm: np.ndarray, offsets_mm: np.ndarray, lever_mm: np.ndarray) -> np.ndarray:
    """Parallelogram width directions: horizontal, normal to the home approach direction.

    The (S-S)2 chain of a linear drive is a spatial parallelogram whose
    width ``f_i`` is horizontal and perpendicular to the vertical plane that
    contains the rod at the home pose (Fig. 10 of seed 002).
    """
    home_B = np.array([1.0, 0.0, 0.0]) * lever_mm[:, None] + offsets_mm
    approach = (base_mm - home_B) * np.array([1.0, 1.0, 0.0])
    f = np.cross(np.array([0.0, 0.0, 1.0]), approach)
    return f / np.linalg.norm(f, axis=1, keepdims=True)


def _h4(name: str, base_mm: np.ndarray, rods_mm: np.ndarray, source: dict[str, str]) -> SchoenfliesRobot:
    lever = np.array([-_H, -_H, _H, _H])
    offsets = np.array([[0, -_D, 0], [0, _D, 0], [0, _D, 0], [0, -_D, 0]], dtype=float)
    return SchoenfliesRobot(
        name=name,
        architecture="h4",
        actuator="linear",
        base_points=base_mm * MM,
        actuator_axes=np.tile([0.0, 0.0, 1.0], (4, 1)),
        arm_lengths=np.zeros(4),
        rod_lengths=rods_mm * MM,
        rod_pair_axes=_pair_axes(base_mm, offsets, lever),
        rod_pair_widths=np.full(4, 2 * _D * MM),
        platform="circular",
        lever=lever * MM,
        offsets=offsets * MM,
        ratio=1.0,
        tau0=0.0,
        ik_branch=np.ones(4),
        coupled_halves=False,
        characteristic_length=_H * MM,
        theta_range=np.array([-np.pi / 4, np.pi / 4]),
        workspace={"x": (-20 * MM, 20 * MM), "y": (-20 * MM, 20 * MM), "z": (-40 * MM, -10 * MM)},
        home_pose=np.zeros(4),
        source=source,
    )


def h4_example() -> SchoenfliesRobot:
    """The H4 of the numerical example of seed 002 sec. 3.2.2 (non-symmetric actuators)."""
    base = np.array([[-48, -48, 0], [-48, 48, 0], [6, 48, 0], [48, -6, 0]], dtype=float)
    rods = np.array([np.sqrt(3), np.sqrt(3), np.sqrt(2), np.sqrt(2)]) * _QZ
    return _h4("h4-example", base, rods, {
        "geometry": "seed 002 sec. 3.2.2 (h = d = 6, Qz = 42, M1 = M2 = sqrt(3) Qz, M3 = M4 = sqrt(2) Qz, mm)",
        "reconstruction": "square roots of the rod lengths lost in extraction; z = height of the B points",
        "pair_axes": "parallelogram widths horizontal, normal to the rod plane at home (assumption)",
    })


def h4_symmetric() -> SchoenfliesRobot:
    """H4 with the actuators at 90 degrees to each other (seed 002 sec. 2, seed 001 sec. III-B)."""
    base = np.array([[-48, -48, 0], [-48, 48, 0], [48, 48, 0], [48, -48, 0]], dtype=float)
    rods = np.full(4, np.sqrt(3) * _QZ)
    return _h4("h4-symmetric", base, rods, {
        "geometry": "seed 002 example plate (h = d = 6 mm) with P_i = (+-48, +-48) mm and M_i = sqrt(3) 42 mm",
        "claim": "symmetric arrangement of H4 has internal singularities (seed 001 sec. III-B)",
    })
