# Seed 003 Fig. 3 / sec. V-A: planar kinematically redundant robot with a ternary link P3 P4 P5
# (revolute joint to the base at P3; RPR legs P1-P6, P2-P7 from the base and P4-P6, P5-P7 from the
# ternary link). Home = the false positive of sec. V-A with the print rounding removed
# (parakin.robots.redundant.example_a_exact_points: P4 = P3 + (-1, 1)/sqrt(2), P7 moved 0.46 mm in x
# so that the matrix inverted in eq. (11) is exactly singular): 1/kappa(J) of eq. (14) is zero there
# while the rigidity matrix has full rank. The paper gives no unit; lengths are read as metres.
name: redundant-planar-ternary
architecture: redundant-planar-ternary
description: Planar 3-dof robot with a kinematically redundant ternary link (4 RPR legs), seed 003 Fig. 3.
reference: "Seed 003 (Schreiber, Gosselin et al., false positives/negatives of the Jacobian) sec. III-A, Fig. 3, eq. (14), sec. V-A."
points:
  p1: [0.0, 0.0]
  p2: [3.0, 0.0]
  p3: [2.5, 1.0]
  p4: [1.792893218813453, 1.707106781186547]
  p5: [2.5, 2.0]
  p6: [1.41, 2.63]
  p7: [2.88046037673884, 2.92]
