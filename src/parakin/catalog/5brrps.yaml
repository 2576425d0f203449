# The 5-bRRPS of thesis 000 Table 3.1 (4UPS + RPS modes: one clutch engaged at any time).
# The thesis gives no geometry for it; chosen like the 4-bRRPS (catalog 4brrps): base U joints
# on a 0.2 m circle every 72 deg, platform S joints on a 0.1 m circle twisted by
# +20, -20, +20, -20, +20 deg (a uniform twist makes the five leg lines dependent at poses
# with roll = pitch = 0; +-30 deg, as the 4-bRRPS, brings the S joints of legs 1, 2 and of
# legs 3, 4 within 21 mm of each other, closer than two leg radii, so that even home
# violates the leg clearance), clutch axes along z, home 0.3 m above the base with the legs at
# half stroke (12 in stroke), 25 deg joint cones, 15 mm leg radius, the 4-bRRPS region.
name: 5brrps
architecture: nbrrps
description: Reconfigurable 5-bRRPS (4UPS-RPS modes), base diameter 400 mm, platform diameter 200 mm.
reference: "Thesis 000 ch. 3, Table 3.1."
units: {length: mm, angle: deg}
base_points:
  - [200.000000, 0.000000, 0.0]
  - [61.803399, 190.211303, 0.0]
  - [-161.803399, 117.557050, 0.0]
  - [-161.803399, -117.557050, 0.0]
  - [61.803399, -190.211303, 0.0]
platform_points:
  - [93.969262, 34.202014, 0.0]
  - [61.566148, 78.801075, 0.0]
  - [-96.126170, 27.563736, 0.0]
  - [-96.126170, -27.563736, 0.0]
  - [61.566148, -78.801075, 0.0]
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
