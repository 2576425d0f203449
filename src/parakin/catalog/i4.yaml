# I4 (Krut et al., seed 001 sec. III-A, seed 002 sec. 2): four vertical linear drives at
# 90 degrees and a traveling plate whose two halves slide on a prismatic joint; a rack and
# pinion turns the slide s into the tool rotation theta = s / r_p. The seeds give no
# dimensions; these are our machine-tool sized choice, the same as parakin.robots.par4.i4():
# slides at (+-250, +-250) mm, rods 450 mm, ball joints at (+-50, +-50) mm from the plate
# centre, slide along y (a slide along x, the line joining the halves, would move the four
# rods like a vertical translation: a singular J_x at home), pinion radius 10 mm
# (theta = +-180 deg for s = +-31.4 mm), parallelograms 60 mm wide, strokes +-300 mm.
name: i4
architecture: i4
description: I4 with four vertical linear drives at 90 degrees and a prismatic plate (rack and pinion).
reference: "Seed 001 sec. III-A and seed 002 sec. 2 (I4, Krut et al. 2003); dimensions are ours."
units: {length: mm, angle: deg}
actuators:
  type: linear
  points:
    - [-250, -250, 0]
    - [-250, 250, 0]
    - [250, 250, 0]
    - [250, -250, 0]
  range: {min: -300, max: 300}
rods:
  lengths: 450
  parallelogram_widths: 60
plate:
  joint_offsets:                # B_i - X at s = 0; chains 1, 2 on the first half
    - [-50, -50, 0]
    - [-50, 50, 0]
    - [50, 50, 0]
    - [50, -50, 0]
  slide_axis: [0, 1, 0]
  pinion_radius: 10
theta_range: {min: -180, max: 180}
home: {position: [0, 0, -350], theta: 0}   # every q_i = 0 (rods at 45 degrees)
