# The 6-6 Gough-Stewart instance of P. Dietmeier (Advances in Robot Kinematics, 1998), whose
# forward kinematics has 40 real solutions (copied from shared/benchmarks/dietmeier.yaml).
# Dimensionless. A branch-and-prune interval solver is reported to need about 346 s on one
# core to isolate the 40 solutions.
name: dietmeier
architecture: gough-stewart
description: Dietmeier's 6-6 Gough-Stewart instance with 40 real assembly modes (dimensionless).
reference: "P. Dietmeier, The Stewart-Gough platform of general geometry can have 40 real postures, ARK 1998."
units: dimensionless
base_points:
  - [0.0, 0.0, 0.0]
  - [1.107915, 0.0, 0.0]
  - [0.549094, 0.756063, 0.0]
  - [0.735077, -0.223935, 0.525991]
  - [0.514188, -0.526063, -0.368418]
  - [0.590473, 0.094733, -0.205018]
platform_points:
  - [0.0, 0.0, 0.0]
  - [0.542805, 0.0, 0.0]
  - [0.956919, -0.528915, 0.0]
  - [0.665885, -0.353482, 1.402538]
  - [0.478359, 1.158742, 0.107672]
  - [-0.137087, -0.235121, 0.353913]
reference_leg_lengths: [1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071]
