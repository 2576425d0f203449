"""Units of robot files: everything is converted to SI (metres, radians) on load."""

from __future__ import annotations

import math
from typing import Literal

LengthUnit = Literal["m", "cm", "mm", "in", "dimensionless"]
AngleUnit = Literal["rad", "deg"]

LENGTH_TO_METRE: dict[str, float] = {
    "m": 1.0,
    "cm": 1e-2,
    "mm": 1e-3,
    "in": 0.0254,
    # Benchmark instances such as Dietmeier's are unitless; they are kept as they are.
    "dimensionless": 1.0,
}
ANGLE_TO_RADIAN: dict[str, float] = {"rad": 1.0, "deg": math.pi / 180.0}


def length_scale(unit: str) -> float:
    """Factor that converts a length in ``unit`` to metres."""
    try:
        return LENGTH_TO_METRE[unit]
    except KeyError:
        raise ValueError(f"unknown length unit {unit!r}; use one of {sorted(LENGTH_TO_METRE)}") from None


def angle_scale(unit: str) -> float:
    """Factor that converts an angle in ``unit`` to radians."""
    try:
        return ANGLE_TO_RADIAN[unit]
    except KeyError:
        raise ValueError(f"unknown angle unit {unit!r}; use one of {sorted(ANGLE_TO_RADIAN)}") from None
