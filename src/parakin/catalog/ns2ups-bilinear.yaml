# The special nS-2UPS arrangement of thesis sec. 7.3 that has a bilinear model, with the
# sec. 8.2 example's k = 0.5: a1 = (1,0,0) and a2 = (0,1,0) (alpha = 90 deg), b_i^e = k a_i
# (beta = 90 deg), r_hat = (1/sqrt2, 1/sqrt2, 0) (given unnormalised; normalised on load).
# |a_i| = 1 in the thesis's arbitrary unit of length (kept dimensionless here).
# The thesis gives no strokes or joint ranges for this design, so none are imposed: the
# default stroke is the geometric range [1 - k, 1 + k] = [0.5, 1.5] that every
# orientation satisfies (the sec. 8.2 maneuver spans 0.57 to 1.18), and without
# joint_cone_half_angle the joint cones are unlimited.
name: ns2ups-bilinear
architecture: ns2ups
description: nS-2UPS orienting robot in the bilinear arrangement, r_hat at 45 degrees in the base plane (thesis sec. 8.2 example).
reference: "Thesis 000 sec. 7.3 (bilinear model, eqs. (7.13)-(7.17)) and sec. 8.2 (three-move maneuver example)."
units: {length: dimensionless, angle: deg}
design: {alpha: 90.0, beta: 90.0, k: 0.5}
r_hat: [1.0, 1.0, 0.0]
