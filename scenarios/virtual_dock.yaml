# The dock of the paper's experiment 2 (section 6, Fig. 7c/7d) in virtual mode: the vehicle dives
# to 3 m and runs north-east from the start (0, 0) past the pier (x 39..44, y 12..31 in
# worlds/dock.yaml) while the sonar casts its four cones against the world and the mapper builds the
# local map from the sonar readings and the navigation estimate. Heading 45 deg passes 5.7 m from
# the pier's south-east corner: the port transducer sweeps the pier's whole south wall from about
# 25 s into the run and its south-east corner near the end of the minute; the starboard one sees
# the basin's south and east shores. Navigation dead-reckons from (0, 0), the world's start, so a
# heading of 90 deg from there would stay 39 m south of the pier. The run stops after a minute,
# before the vehicle (which the dynamics do not stop at the terrain) reaches the shore slope
# north-east of the pier. The map, with the track, is left in
#   out/virtual_dock/local_map.png   (every 10 s and at the end)
# and the heading and track, navigated against true, in out/virtual_dock/heading.png, track.png
# and track.csv.
#
#   devre run scenarios/virtual_dock.yaml
name: virtual_dock
description: paper experiment 2, virtual mode - pass the dock at 3 m and map it with the sonar
seed: 2002
mode: virtual
duration_s: 60
world: ../worlds/dock.yaml
vehicle: vehicles/garbi.yaml

components:
  dynamics:
    publish_rate_hz: 50
  navigation:
    rate_hz: 20
  lowlevel:
    rate_hz: 20
  setpoints:
    heading_deg: 45
    surge_mps: 1.2
    steps:
      - {at_s: 0, depth_m: 3}
  mapper:
    resolution_m: 0.25
    size_m: [100, 100]
    png_period_s: 10
    output_dir: out/virtual_dock
  track_log:
    output_dir: out/virtual_dock

sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
  bottle: {}
  sonar:
    rate_hz: 10

actuators:
  thrusters: {}
