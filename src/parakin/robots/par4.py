"""I4 and Par4 (seed 001 sec. II-III, seed 002 sec. 2): articulated plates with coupled halves.

Both robots have two half plates that stay parallel, so their rod pairs see one
angular velocity (4x3 ``J_int`` of seed 001 eq. (11)):

* **I4** (Krut et al.): the halves slide on a prismatic joint (along y, across
  the line x that joins them: a slide along x would move the four rods like a
  vertical translation, a singular ``J_x`` at home); a rack and pinion
  of radius ``r_p`` turns the slide ``s`` into the tool rotation ``theta = s / r_p``
  (the ``linear`` plate of :mod:`parakin.robots.schoenflies`, ``tau = s``).
  Geometry (our choice, machine-tool sized): four vertical linear drives at
  90 degrees, ``P_i = (+-0.25, +-0.25, 0)`` m, rods 0.45 m, ball joints at
  ``(+-0.05, +-0.05)`` m from the plate centre, ``r_p = 10`` mm (``theta = +-pi``
  for ``s = +-31.4`` mm).
* **Par4** (Nabat et al.): the halves are joined by the two rods of a planar
  parallelogram (revolute joints only), so half 2 moves on a circle about
  half 1 (circular translation, rod angle ``tau``); the belt/pulley amplification
  ``rho = 4`` maps the rod range ``+-pi/4`` to ``theta = +-pi`` (seed 001 sec. II).
  The arms and forearms are those of a Delta-like robot (the prototype used
  the ABB FlexPicker's carbon arms; seed 001 sec. II), the actuators at 90
  degrees (45, 135, 225, 315 deg).  The seeds give no dimensions, so we take
  values of the order of the commercial Par4 (Adept Quattro) and FlexPicker:
  motor axes at radius 0.2 m, arms 0.375 m, forearms 0.825 m, parallelogram
  widths 0.06 m, plate parallelogram rods ``h = 0.1`` m with the ball joints of
  each half at +-0.05 m (plate radius 71 mm).  The pose reference point is the
  centre of the plate (midpoint of the two halves), a convention: seed 001's
  controlled point ``D`` on one half differs by ``(h/2) g(tau)``.
"""

from __future__ import annotations

import numpy as np

from parakin.robots.schoenflies import SchoenfliesRobot

__all__ = ["i4", "par4"]

_ANGLES = np.deg2rad([225.0, 135.0, 45.0, 315.0])  # chains 1, 2 on half 1 (x < 0), 3, 4 on half 2


def _radial() -> np.ndarray:
    return np.stack([np.cos(_ANGLES), np.sin(_ANGLES), np.zeros(4)], -1)


def _tangential() -> np.ndarray:
    return np.stack([-np.sin(_ANGLES), np.cos(_ANGLES), np.zeros(4)], -1)


def i4(pinion_radius: float = 0.01) -> SchoenfliesRobot:
    """I4 with four vertical linear drives at 90 degrees and a prismatic plate (see module doc)."""
    if not pinion_radius > 0:
        raise ValueError(f"pinion_radius must be positive, got {pinion_radius}")
    a = 0.05
    offsets = np.array([[-a, -a, 0], [-a, a, 0], [a, a, 0], [a, -a, 0]])
    return SchoenfliesRobot(
        name="i4",
        architecture="i4",
        actuator="linear",
        base_points=0.25 * np.sqrt(2) * _radial(),
        actuator_axes=np.tile([0.0, 0.0, 1.0], (4, 1)),
        arm_lengths=np.zeros(4),
        rod_lengths=np.full(4, 0.45),
        rod_pair_axes=_tangential(),
        rod_pair_widths=np.full(4, 0.06),
        platform="linear",
        lever=np.array([-0.5, -0.5, 0.5, 0.5]),
        offsets=offsets,
        ratio=1.0 / pinion_radius,
        internal_direction=np.array([0.0, 1.0, 0.0]),
        ik_branch=np.ones(4),
        coupled_halves=True,
        characteristic_length=float(np.hypot(a, a)),
        theta_range=np.array([-np.pi, np.pi]),
        workspace={"x": (-0.1, 0.1), "y": (-0.1, 0.1), "z": (-0.45, -0.25)},
        home_pose=np.array([0.0, 0.0, -0.35, 0.0]),
        source={"architecture": "I4 (Krut et al. 2003, 2004), seed 002 sec. 2 and seed 001 sec. III-A",
                "geometry": "our choice, documented in parakin.robots.par4"},
    )


def par4(rho: float = 4.0) -> SchoenfliesRobot:
    """Par4 with revolute actuators at 90 degrees and a planar-parallelogram plate (see module doc)."""
    if not rho > 0:
        raise ValueError(f"rho must be positive, got {rho}")
    h = 0.1
    w = h / 2
    offsets = np.array([[0, -w, 0], [0, w, 0], [0, w, 0], [0, -w, 0]])
    return SchoenfliesRobot(
        name="par4",
        architecture="par4",
        actuator="revolute",
        base_points=0.2 * _radial(),
        actuator_axes=_radial(),
        arm_lengths=np.full(4, 0.375),
        rod_lengths=np.full(4, 0.825),
        rod_pair_axes=_tangential(),
        rod_pair_widths=np.full(4, 0.06),
        platform="circular",
        lever=np.array([-h / 2, -h / 2, h / 2, h / 2]),
        offsets=offsets,
        ratio=float(rho),
        tau0=0.0,
        ik_branch=-np.ones(4),
        coupled_halves=True,
        characteristic_length=float(np.hypot(h / 2, w)),
        theta_range=np.array([-np.pi, np.pi]),
        workspace={"x": (-0.25, 0.25), "y": (-0.25, 0.25), "z": (-0.95, -0.65)},
        home_pose=np.array([0.0, 0.0, -0.8, 0.0]),
        source={"architecture": "Par4, seed 001 sec. II (rho = 4, actuators at 90 deg, revolute plate)",
                "geometry": "Delta-like dimensions of the order of the Adept Quattro / ABB FlexPicker "
                            "(our choice; the seeds give none)"},
    )
