# H4 with the symmetric (homogeneous) actuator arrangement: the plate of the seed 002 example
# (h = d = 6 mm) with the four slides at 90 degrees to each other, P_i = (+-48, +-48) mm, and
# all rods sqrt(3) * 42 mm (so that every q_i = 42 mm at the origin pose, as in the example).
# Seed 001 sec. III-B: this arrangement has internal singularities (here on the whole vertical
# axis x = y = 0), which is why the real H4 uses a non-symmetric one (h4-example).
# Strokes and joint limits: none given, left unlimited; parallelogram widths: our choice (2 d).
name: h4-symmetric
architecture: h4
description: H4 with linear drives at 90 degrees (symmetric arrangement, internal singularities).
reference: "Seed 001 sec. III-B (internal singularities of H4); seed 002 sec. 3.2.2 plate."
units: {length: mm, angle: deg}
actuators:
  type: linear
  points:
    - [-48, -48, 0]
    - [-48, 48, 0]
    - [48, 48, 0]
    - [48, -48, 0]
rods:
  lengths: 72.74613391789285    # sqrt(3) * 42 mm, all four
  parallelogram_widths: 12
plate:
  central_half_length: 6
  lateral_half_length: 6
home: {position: [0, 0, 0], theta: 0}
