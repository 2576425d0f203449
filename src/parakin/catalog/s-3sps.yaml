# The S-3SPS spherical robot: the platform turns about a passive spherical joint (the origin),
# driven by three SPS legs from a base triangle 400 mm below the joint centre.
name: s-3sps
architecture: s-3sps
description: S-3SPS spherical parallel robot (passive central spherical joint, three SPS legs).
reference: "Thesis 000 sec. 1.1 (Fig. 1.5) and ch. 3.1: the spherical counterpart of the Gough-Stewart platform."
units: {length: mm, angle: deg}
base_points:
  - [500.0, 0.0, -400.0]
  - [-250.0, 433.012702, -400.0]
  - [-250.0, -433.012702, -400.0]
platform_points:
  - [191.511111, 160.696902, 0.0]
  - [-234.923155, 85.505036, 0.0]
  - [43.412044, -246.201938, 0.0]
stroke: {min: 300, max: 700}
joint_limits: {base_cone: 45, platform_cone: 60}
