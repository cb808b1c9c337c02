# The dock of the paper's experiment 2 (section 6): the vehicle starts at (0, 0, 0) and tracks
# (35, 10, 0) -> (35, 10, 3) -> (35, 33, 3) -> (35, 33, 0) while circumnavigating a dock. Here the dock
# is a free-standing pier, x in [39, 44], y in [12, 31], from the bottom to 1 m above the surface, so
# the leg at x = 35 passes 4 m south of it and a lateral (port, heading east) sonar sees its wall.
# A harbour basin about 9 m deep, shores all round, mooring piles north of the pier, three rocks
# and a sunken block. Drawn by `devre_make_worlds` (components/world/tools/make_worlds.cc).
name: dock
description: harbour basin ~9 m deep with a pier beside the experiment-2 trajectory
image: dock.png             # 800 x 1000 px, 16 bit grayscale
resolution_m: 0.1           # metres per pixel
origin_m: [80.0, -20.0]     # north-west corner: the map covers x in [-20, 80], y in [-20, 60]
depth_black_m: 10.0         # black = 10 m deep
depth_white_m: -2.0         # white = 2 m above the surface
start_m: [0.0, 0.0]
