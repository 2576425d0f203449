"""Maneuvers of the nS-2UPS orienting robot (thesis ch. 8): one import for both halves.

* :mod:`parakin.planning.orienting_closed_forms` -- the batched closed forms of
  the three-move (bilinear, sec. 8.2, and XYX, sec. 8.3), two-move (sec. 8.4)
  and one-move (sec. 8.5) maneuvers;
* :mod:`parakin.planning.orienting_plans` -- :class:`Move`, :class:`Plan`, the
  ``plan_*`` functions that sample a maneuver and verify it by integrating the
  planned leg rates through ``J^{-1}`` (eq. (7.3)), and :func:`plan_to_json`.

The CLI adapter is :mod:`parakin.planning.orienting_cli`.
"""

from parakin.planning.orienting_closed_forms import (
    METHODS,
    aligning_rotation,
    compose_one_move,
    compose_three_move,
    compose_two_move,
    one_move_candidates,
    one_move_parameters,
    one_move_residual,
    relative_rotation,
    three_move_bilinear_parameters,
    three_move_parameters,
    two_move_from_free_angle,
    two_move_parameters,
    unit_quaternions,
)
from parakin.planning.orienting_plans import (
    Move,
    Plan,
    build_plan,
    moves_one_move,
    moves_three_move,
    moves_three_move_bilinear,
    moves_two_move,
    plan_maneuver,
    plan_to_json,
    plan_with_intermediate_poses,
    plan_within_strokes,
)
from parakin.robots import ns2ups_bilinear as bl

__all__ = [
    "METHODS",
    "aligning_rotation",
    "relative_rotation",
    "three_move_bilinear_parameters",
    "three_move_parameters",
    "compose_three_move",
    "two_move_parameters",
    "two_move_from_free_angle",
    "compose_two_move",
    "one_move_residual",
    "one_move_candidates",
    "one_move_parameters",
    "compose_one_move",
    "unit_quaternions",
    "Move",
    "Plan",
    "build_plan",
    "moves_three_move_bilinear",
    "moves_three_move",
    "moves_two_move",
    "moves_one_move",
    "plan_maneuver",
    "plan_with_intermediate_poses",
    "plan_within_strokes",
    "plan_to_json",
]
