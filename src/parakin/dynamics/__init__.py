"""Dynamics: the Par4 inverse dynamic model of seed 001 sec. IV.

Its independent check (every body, virtual power, finite differences) is
:mod:`parakin.dynamics.virtual_work_reference`.
"""

from parakin.dynamics.par4_dynamics import (
    Par4DynamicParameters,
    Par4Torques,
    actuator_inertia,
    half_plate_accelerations,
    half_plate_jacobians,
    half_plate_positions,
    has_dynamic_model,
    inverse_dynamics,
    lumped_energies,
    plate_parallelogram_length,
    rod_inertia_correction,
)

__all__ = [
    "Par4DynamicParameters",
    "Par4Torques",
    "actuator_inertia",
    "half_plate_accelerations",
    "half_plate_jacobians",
    "half_plate_positions",
    "has_dynamic_model",
    "inverse_dynamics",
    "lumped_energies",
    "plate_parallelogram_length",
    "rod_inertia_correction",
]
