# The reconfigurable 4-bRRPS robot of thesis 000 ch. 3 (Fig. 3.1, sec. 3.6 data).
# Thesis numbers: base and platform diameters 0.4 m and 0.2 m (sec. 3.5/3.6); the home
# configuration has the legs at half their maximum extension and the platform 0.3 m above
# the base (sec. 3.6); the roadmap sampling region (sec. 3.6), kept here exactly as printed
# and read, as issue #6 says, relative to home.
# Chosen (the thesis does not give them):
# - joint centres: base U joints at 0, 90, 180, 270 deg on the 0.2 m circle; platform S
#   joints at 30, 60, 210, 240 deg on the 0.1 m circle (legs twisted alternately by +-30 deg).
#   A 4-fold symmetric twist (all legs +delta) is singular at every pose with roll = pitch = 0
#   (the leg lines of legs 1, 3 and of legs 2, 4 then sum to the same vertical line, so the
#   four leg lines are dependent) and radial legs (delta = 0) put every leg plane through
#   the z axis (the stagnation case of sec. 3.5); the alternating twist avoids both.
# - clutch (first revolute) axes: the base normal z; phi_i is the angle of w_1i with x.
# - stroke: 12 in (0.3048 m, the HDLS-12.00 actuator of the second prototype, sec. 3.5),
#   centred on the home leg length 324.59 mm ("half the maximum extension"): 172.19..476.99 mm.
# - joint cones: 25 deg about the home leg direction at the U and the S joints.
# - leg radius: 15 mm (a 30 mm actuator body), for the leg-leg clearance test.
# - sampling region z: the thesis prints z in [0.115, 0.125] for a region "centred at the
#   home configuration" whose platform is 0.3 m high; these cannot both hold. Following
#   issue #6 the bounds are offsets from home (absolute z in [0.415, 0.425] m, legs about
#   0.42-0.46 m long, inside the stroke).
name: 4brrps
architecture: nbrrps
description: Reconfigurable 4-bRRPS (2RPS-2UPS modes), base diameter 400 mm, platform diameter 200 mm.
reference: "Thesis 000 ch. 3 (sec. 3.2-3.6, Fig. 3.1, Table 3.2)."
units: {length: mm, angle: deg}
base_points:
  - [200.000000, 0.000000, 0.0]
  - [0.000000, 200.000000, 0.0]
  - [-200.000000, 0.000000, 0.0]
  - [-0.000000, -200.000000, 0.0]
platform_points:
  - [86.602540, 50.000000, 0.0]
  - [50.000000, 86.602540, 0.0]
  - [-86.602540, -50.000000, 0.0]
  - [-50.000000, -86.602540, 0.0]
home: {position: [0, 0, 300], rpy: [0, 0, 0]}
stroke: {min: 172.19049, max: 476.99049}
joint_limits: {base_cone: 25, platform_cone: 25}
leg_radius: 15
characteristic_length: 100
sampling_region:
  x: [-40, 40]
  y: [-40, 40]
  z: [115, 125]
  roll: [-2.8647889757, 2.8647889757]
  pitch: [-2.8647889757, 2.8647889757]
  yaw: [-2.8647889757, 2.8647889757]
