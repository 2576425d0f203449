# Clavel's Delta (seed 001 sec. I, seed 002 sec. 2), the common ancestor of H4, I4 and Par4, in
# its 4-axis form (ABB FlexPicker IRB 340): three motors at 0, 120, 240 degrees swing arms whose
# forearm parallelograms keep the plate parallel to the base, and a fourth motor turns the tool
# through a telescopic RUPUR shaft (theta = q4). Dimensions of the order of the IRB 340, our
# choice (the same as parakin.robots.delta.delta_default()): motor axes at radius 200 mm, arms
# 350 mm, forearms 800 mm, plate joints at radius 50 mm; forearm parallelograms 60 mm wide and
# arm range -45 to 90 degrees are also our choice.
name: delta
architecture: delta
description: Clavel's Delta with a telescopic tool shaft (3 arms + tool rotation), FlexPicker-sized.
reference: "R. Clavel, Delta (1988); seed 001 sec. I; dimensions of the order of the ABB IRB 340 (ours)."
units: {length: mm, angle: deg}
base_radius: 200
arm_length: 350
forearm_length: 800
platform_radius: 50
motor_angles: [0, 120, 240]
parallelogram_width: 60
arm_range: {min: -45, max: 90}
home: {position: [0, 0, -700], theta: 0}
