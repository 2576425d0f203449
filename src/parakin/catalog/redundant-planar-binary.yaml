# Seed 003 Fig. 5 / sec. V-C: planar kinematically redundant robot with a binary link A3 S
# (revolute joint to the base at A3); legs A1-B1, A2-B2 from the base and S-B3, S-B4 from the link.
# Home = the initial configuration of sec. V-C; the singular pose (S, B3, B4 collinear) is the
# platform translated so that x of b1 = 3.5, i.e. --pose '{"position": [1.75, 8.5]}'.
name: redundant-planar-binary
architecture: redundant-planar-binary
description: Planar 3-dof robot with a kinematically redundant binary link (4 RPR legs), seed 003 Fig. 5.
reference: "Seed 003 sec. III-C, Fig. 5, eq. (41), sec. V-C."
points:
  a1: [12.0, 15.0]
  a2: [8.0, 0.0]
  a3: [-2.0, 1.0]
  b1: [-3.0, 10.0]
  b2: [-3.0, 7.0]
  b3: [-6.5, 7.0]
  b4: [-6.5, 10.0]
  s: [0.0, 2.5]
