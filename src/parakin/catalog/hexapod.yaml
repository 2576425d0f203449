# A classic semi-regular 6-6 Gough-Stewart hexapod (6-UPS), the reference spatial robot of
# the thesis (sec. 1.1). Base joints in pairs around 0, 120 and 240 degrees, platform joints
# in pairs around 60, 180 and 300 degrees, each leg running to the neighbouring pair.
name: hexapod
architecture: gough-stewart
description: Semi-regular 6-6 Gough-Stewart hexapod (6-UPS), base radius 500 mm, platform radius 300 mm.
reference: "Thesis 000 sec. 1.1; D. Stewart, A platform with six degrees of freedom, Proc. IMechE 180 (1965)."
units: {length: mm, angle: deg}
base_points:
  - [482.962913, -129.409523, 0.0]
  - [482.962913, 129.409523, 0.0]
  - [-129.409523, 482.962913, 0.0]
  - [-353.553391, 353.553391, 0.0]
  - [-353.553391, -353.553391, 0.0]
  - [-129.409523, -482.962913, 0.0]
platform_points:
  - [212.132034, -212.132034, 0.0]
  - [212.132034, 212.132034, 0.0]
  - [77.645714, 289.777748, 0.0]
  - [-289.777748, 77.645714, 0.0]
  - [-289.777748, -77.645714, 0.0]
  - [77.645714, -289.777748, 0.0]
stroke: {min: 600, max: 1000}
joint_limits: {base_cone: 40, platform_cone: 40}
leg_radius: 20
home: {position: [0, 0, 750], rpy: [0, 0, 0]}
