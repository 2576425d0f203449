# Par4 (Nabat, Company, Krut, Pierrot; seed 001 sec. II): four revolute motors at 90 degrees to
# each other, Delta-like arms and forearm parallelograms, and an articulated traveling plate of
# two halves joined by a planar parallelogram (revolute joints only: circular translation of
# range +-pi/4, amplified by belt and pulleys with rho = 4 to theta = +-pi). The seeds give no
# dimensions; ours are of the order of the commercial Par4 (Adept Quattro) and of the ABB
# FlexPicker whose carbon arms the prototype used (the same as parakin.robots.par4.par4()):
# motor axes at radius 200 mm (at 225, 135, 45, 315 degrees), arms 375 mm, forearms 825 mm,
# forearm parallelograms 60 mm wide, plate parallelogram rods 100 mm, ball joints of each half
# at +-50 mm (plate radius 71 mm), arm range -45 to 90 degrees (our choice).
# The pose reference point X is the centre of the plate (midpoint of the halves), a convention:
# seed 001's controlled point D on one half differs by (h/2) g(tau).
name: par4
architecture: par4
description: Par4 with four arms at 90 degrees and a planar-parallelogram plate (rho = 4).
reference: "Seed 001 sec. II (Par4, Nabat et al. 2005); dimensions are ours (Adept Quattro order)."
units: {length: mm, angle: deg}
actuators:
  type: revolute                # A_i = P_i + L (cos q a_i - sin q e_z), q > 0 down; elbows out
  points:                       # 200 mm at 225, 135, 45, 315 degrees
    - [-141.4213562373095, -141.4213562373095, 0]
    - [-141.4213562373095, 141.4213562373095, 0]
    - [141.4213562373095, 141.4213562373095, 0]
    - [141.4213562373095, -141.4213562373095, 0]
  arm_lengths: 375
  range: {min: -45, max: 90}
rods:
  lengths: 825
  parallelogram_widths: 60
plate:
  rod_length: 100               # h: half centres at X -+ (h/2) (cos tau, sin tau, 0)
  joint_offsets:                # B_i relative to the centre of their half
    - [0, -50, 0]
    - [0, 50, 0]
    - [0, 50, 0]
    - [0, -50, 0]
  amplification: 4              # rho (seed 001 sec. II)
theta_range: {min: -180, max: 180}   # rho * (+-45 degrees of the plate parallelogram)
home: {position: [0, 0, -800], theta: 0}
