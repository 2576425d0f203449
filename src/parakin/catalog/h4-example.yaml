# The H4 of the numerical example of seed 002 (sec. 3.2.2), the non-symmetric actuator
# arrangement. The geometry is reconstructed from the garbled extraction and reproduces every
# printed IK value: the pose (x, y, z, theta) = (5, -5, -30 mm, pi/6) gives
# q = (13.021, -7.488, 9.679, 15.770) mm. Seed values: h = d = 6, Qz = 42 (the home value of q),
# rods M1 = M2 = sqrt(3) Qz and M3 = M4 = sqrt(2) Qz (the extraction lost the square roots),
# slides along z at P1 = (-48, -48), P2 = (-48, 48), P3 = (6, 48), P4 = (48, -6), all mm.
# The pose z is the height of the B points. The seed gives no strokes, parallelogram widths
# or joint limits: strokes and joint limits are left unlimited, and the widths are our choice.
name: h4-example
architecture: h4
description: H4 of the seed 002 numerical example (non-symmetric linear drives, rods of 72.7 and 59.4 mm).
reference: "Seed 002 sec. 3.2.2 (H4 kinematics, numerical example); Pierrot and Company, H4 (1999)."
units: {length: mm, angle: deg}
actuators:
  type: linear                  # A_i = P_i + q_i e_z (seed 002 sec. 3.1.1); + root of eq. (11)
  points:
    - [-48, -48, 0]
    - [-48, 48, 0]
    - [6, 48, 0]
    - [48, -6, 0]
rods:
  # sqrt(3) * 42 and sqrt(2) * 42 mm
  lengths: [72.74613391789285, 72.74613391789285, 59.39696961966999, 59.39696961966999]
  # Our choice: parallelograms as wide as the lateral bars (2 d), horizontal and normal to the
  # vertical plane of each rod at home (the default axes).
  parallelogram_widths: 12
plate:
  central_half_length: 6        # h: C1,2 = X -+ h R(theta) e_x (seed 002 eqs. (7)-(8))
  lateral_half_length: 6        # d: B1,2 = C1 -+ d e_y, B3,4 = C2 +- d e_y
home: {position: [0, 0, 0], theta: 0}   # the seed's origin pose: every q_i = Qz = 42 mm
