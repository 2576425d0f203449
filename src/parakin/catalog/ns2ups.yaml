# The nS-2UPS orienting robot of the thesis example, sec. 8.6 (Fig. 8.3): a1 = (1,0,0),
# a2 = (0,1,0), b1^e = (0.5,0,0), b2^e = (0,0.5,0), r_hat = z. In the design
# parametrisation of sec. 7.6 (Fig. 7.4) this is alpha = beta = 90 deg, k = 0.5 with
# |a_i| = 1 (the thesis's arbitrary unit of length, kept dimensionless here).
# The thesis gives no strokes or joint ranges for this example; those of the sec. 7.6.3
# workspace example (same k and base points) are used: both legs in [0.5, 1]
# (Fig. 7.9) and joint cones of 70 degree aperture, i.e. a 35 degree half-angle (Fig. 7.10).
# The thesis names no reference pose for the cones either: the default of
# parakin.robots.ns2ups.default_reference_orientation is used, (e_x, e_y, gamma) =
# (0.5 cos 45 deg, 0.5 sin 45 deg, 0) of sec. 7.6.1.
# Note: the sec. 8.6 maneuvers cross det J = 0 (see docs/robots/ns2ups.md).
name: ns2ups
architecture: ns2ups
description: nS-2UPS non-holonomic orienting robot, two legs and a rolling disk with r_hat = z (thesis sec. 8.6 example).
reference: "Thesis 000 ch. 7 (kinematics, singularities, workspace) and ch. 8 (planners), example of sec. 8.6, Fig. 8.3."
units: {length: dimensionless, angle: deg}
base_points:
  - [1.0, 0.0, 0.0]
  - [0.0, 1.0, 0.0]
platform_points:
  - [0.5, 0.0, 0.0]
  - [0.0, 0.5, 0.0]
r_hat: [0.0, 0.0, 1.0]
stroke: {min: 0.5, max: 1.0}
joint_cone_half_angle: 35.0
