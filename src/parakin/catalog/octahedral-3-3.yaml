# The 3-3 octahedral Gough-Stewart platform: base and platform triangles, legs meeting in pairs
# at every vertex (an octahedron). It is singular when the platform is turned 90 degrees
# about the vertical axis from the symmetric pose.
name: octahedral-3-3
architecture: gough-stewart
description: 3-3 octahedral Gough-Stewart platform, base radius 500 mm, platform radius 300 mm.
reference: "Thesis 000 sec. 1.1; seed 003 (octahedral singularities as a test of the rigidity matrix)."
units: {length: mm, angle: deg}
base_points:
  - [500.0, 0.0, 0.0]
  - [500.0, 0.0, 0.0]
  - [-250.0, 433.012702, 0.0]
  - [-250.0, 433.012702, 0.0]
  - [-250.0, -433.012702, 0.0]
  - [-250.0, -433.012702, 0.0]
platform_points:
  - [150.0, -259.807621, 0.0]
  - [150.0, 259.807621, 0.0]
  - [150.0, 259.807621, 0.0]
  - [-300.0, 0.0, 0.0]
  - [-300.0, 0.0, 0.0]
  - [150.0, -259.807621, 0.0]
stroke: {min: 500, max: 1100}
home: {position: [0, 0, 700], rpy: [0, 0, 0]}
