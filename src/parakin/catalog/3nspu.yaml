# The under-actuated 3-nSPU robot of thesis sec. 5.3 (Fig. 5.4 and its table): base sphere
# centres A_i and platform U-joint centres B_i at the vertices of equilateral triangles of
# circumradius 39.7 and 11.76 (A_3, B_3 on the negative x axis); the roller normals r_i and
# the platform U axes w4_i point radially outward at 45 degrees above the triangle plane.
# The thesis table truncates the unit vectors to three decimals (norm 0.9995) and has two
# slips (a_1x printed 19.84 for 19.85; b_1, b_2 printed 11.766 from P, not 11.76: see
# parakin.examples.nspu); here the exact values of the text are given
# (sqrt(2)/4 = 0.35355339..., sqrt(6)/4 = 0.61237243...).
# Lengths in the thesis's arbitrary units.
name: 3nspu
architecture: 3-nspu
description: Under-actuated 3-nSPU, three limbs with non-holonomic spherical joints (thesis sec. 5.3 geometry).
reference: "Thesis 000 ch. 5 (sec. 5.2 kinetostatics, 5.3 example) and ch. 6 (endogenous configuration space planner)."
units: dimensionless
base_points:
  - [19.85, -34.381208530242210, 0.0]
  - [19.85, 34.381208530242210, 0.0]
  - [-39.7, 0.0, 0.0]
roller_normals:
  - [0.3535533905932738, -0.6123724356957946, 0.7071067811865476]
  - [0.3535533905932738, 0.6123724356957946, 0.7071067811865476]
  - [-0.7071067811865476, 0.0, 0.7071067811865476]
platform_points:
  - [5.88, -10.184458748505, 0.0]
  - [5.88, 10.184458748505, 0.0]
  - [-11.76, 0.0, 0.0]
platform_axes:
  - [0.3535533905932738, -0.6123724356957946, 0.7071067811865476]
  - [0.3535533905932738, 0.6123724356957946, 0.7071067811865476]
  - [-0.7071067811865476, 0.0, 0.7071067811865476]
