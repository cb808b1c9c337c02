# A lake about 240 m across, deepest about 17 m, with smooth shores, a small island in the north-east
# and a shoal in the west: room for the paper's experiment 1 (depth steps to 1, 3 and 4 m) and for
# free exploration. The start (0, 0) is about 15 m deep. Drawn by `devre_make_worlds`
# (components/world/tools/make_worlds.cc).
name: lake
description: lake ~240 m across, up to ~17 m deep, an island and a shoal
image: lake.png             # 600 x 600 px, 8 bit grayscale
resolution_m: 0.5           # metres per pixel
origin_m: [200.0, -150.0]   # north-west corner: the map covers x in [-100, 200], y in [-150, 150]
depth_black_m: 20.0         # black = 20 m deep
depth_white_m: -2.0         # white = 2 m above the water
