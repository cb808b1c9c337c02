# A world file with a resolution of 0 (line 4): devre world render and the sonar reject it.
name: bad_resolution
image: ../../../worlds/dock.png
resolution_m: 0
origin_m: [80.0, -20.0]
depth_black_m: 10.0
depth_white_m: -2.0
