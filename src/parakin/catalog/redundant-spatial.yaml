# Seed 003 Fig. 4 / sec. V-B: spatial kinematically redundant robot. Three redundant legs (two
# prismatic actuators A_i1-S_i, A_i2-S_i from U joints on the base to a revolute joint S_i, then a link
# S_i B_i with a spherical joint at the platform) and three UPS legs a4 -> b2, a5 -> b3, a6 -> b1.
# Home = the initial pose of sec. V-B with the issue's corrections (a2_2 = (-0.1, 1.21, 0), b1 and b2
# at x = -0.18, |S_i B_i| = 0.1, S_i on the line from B_i to the midpoint of A_i1 A_i2).
name: redundant-spatial
architecture: redundant-spatial
description: Spatial 6-dof robot with three kinematically redundant legs and three UPS legs, seed 003 Fig. 4.
reference: "Seed 003 sec. III-B, Fig. 4, eq. (32), sec. V-B."
points:
  a1_1: [-1.4, 0.0, 0.0]
  a1_2: [-1.0, -0.69, 0.0]
  a2_1: [0.7, 1.21, 0.0]
  a2_2: [-0.1, 1.21, 0.0]
  a3_1: [0.7, -1.21, 0.0]
  a3_2: [1.1, -0.52, 0.0]
  a4: [-1.5, 0.17, 0.0]
  a5: [0.9, 1.21, 0.0]
  a6: [0.6, -1.39, 0.0]
  b1: [-0.18, -0.43, 1.68]
  b2: [-0.18, 0.43, 1.68]
  b3: [0.35, 0.0, 1.15]
  s1: [-0.231849346441307, -0.425679221129891, 1.594601076449612]
  s2: [-0.154914110176437, 0.470764570963289, 1.592199385617531]
  s3: [0.385702056437189, -0.056149597851216, 1.075350245631332]
