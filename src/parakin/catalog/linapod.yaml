# The one-motor 6-PUS linapod of thesis ch. 2 (Figs. 2.1-2.3): two racks on a cross of guides
# (rack I along x, rack II along y), six revolute-pair housings on hooks, six U-S legs of fixed length.
#
# The thesis gives no dimensions; the numbers below are chosen (and documented here):
# - hook pitch 40 mm, housings 40 mm wide (adjacent hooks carry touching housings);
# - both guides +-400 mm from the crossing, i.e. hook indices -10..10 on each rack (a full cross:
#   the text calls the guides "a cross-shaped path");
# - the U-joint centres at six different heights 0, 20, ..., 100 mm above the guide plane
#   (sec. 2.3: equal heights make the all-on-one-rack states singular);
# - spherical-pair centres on a regular hexagon of radius 150 mm in the platform plane;
# - leg lengths rounded to 1 mm from the distances of a well-conditioned design state
#   (home_state, leg-line inverse condition ~0.30 at z ~ 350 mm, found by a random search);
# - home: the assembly mode of home_state reached by Newton from (0, 0, 350 mm), identity
#   orientation (so it is reachable: its inverse kinematics contains home_state);
# - no parking_state: from home_state the rack-I housings (hooks -6, -5, +5) can never reach the
#   crossing (bringing one there pushes another off the +-10-hook guide), so no all-on-rack-II
#   state is reachable from home; the parking strategy builds its own parking state from the start.
#   The Fig. 2.3 states of parakin.examples.linapod do assemble and move freely.
name: linapod
architecture: linapod
description: One-motor 6-PUS linapod (racks and hooked housings), pitch 40 mm, guides +-400 mm.
reference: "Thesis 000 ch. 2 (sec. 2.2-2.3, Figs. 2.1-2.3); Boye and Pritschow (linapods); Honegger et al. (Hexaglide)."
units: {length: mm, angle: deg}
pitch: 40
housing_width: 40
guides:
  I: {min: -400, max: 400}
  II: {min: -400, max: 400}
heights: [0, 20, 40, 60, 80, 100]
platform_points:
  - [150.0, 0.0, 0.0]
  - [75.0, 129.903810568, 0.0]
  - [-75.0, 129.903810568, 0.0]
  - [-150.0, 0.0, 0.0]
  - [-75.0, -129.903810568, 0.0]
  - [75.0, -129.903810568, 0.0]
leg_lengths: [450, 474, 434, 336, 325, 301]
home_state:
  housings: [[II, 6], [I, -6], [I, 5], [II, -2], [I, -5], [II, -7]]
home:
  position: [0.129381402146, -0.305710822514, 349.856675880991]
  quaternion: [0.999999503065931, -0.000668733149782, 0.000526067657162, 0.000519535067728]
pitch_tolerance: 0.01
singular_tolerance: 1.0e-6
