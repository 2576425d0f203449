# Stewart's 6-3 platform: a triangular platform whose vertices each carry two legs
# (double spherical joints), a hexagonal base. Its forward kinematics has 16 solutions.
name: stewart-6-3
architecture: gough-stewart
description: 6-3 Gough-Stewart platform (triangular platform, two legs per vertex), base radius 500 mm, platform radius 300 mm.
reference: "D. Stewart, A platform with six degrees of freedom, Proc. IMechE 180 (1965); thesis 000 ch. 5.2 (16 assembly modes)."
units: {length: mm, angle: deg}
base_points:
  - [482.962913, 129.409523, 0.0]
  - [-129.409523, 482.962913, 0.0]
  - [-353.553391, 353.553391, 0.0]
  - [-353.553391, -353.553391, 0.0]
  - [-129.409523, -482.962913, 0.0]
  - [482.962913, -129.409523, 0.0]
platform_points:
  - [150.0, 259.807621, 0.0]
  - [150.0, 259.807621, 0.0]
  - [-300.0, 0.0, 0.0]
  - [-300.0, 0.0, 0.0]
  - [150.0, -259.807621, 0.0]
  - [150.0, -259.807621, 0.0]
stroke: {min: 600, max: 1000}
joint_limits: {base_cone: 40, platform_cone: 60}
home: {position: [0, 0, 750], rpy: [0, 0, 0]}
