# A fleet of two GARBIs in the dock (docs/ARCHITECTURE.md, "A fleet"): alpha surveys the pier's
# south face as in experiment 2, bravo its north face, each with its own control stack (the same
# components, named alpha/... and bravo/...; their topics alpha/nav/state, bravo/nav/state...), in
# one world: each dynamics knows the other's hull, each sonar sees it. Both report their position
# to the surface station's acoustic modem every 15 s (missions/fleet_alpha.yaml,
# missions/fleet_bravo.yaml: report:), then meet at a rendezvous north-east of the pier, each
# telling the other it is there and waiting for the other's word (send, wait_message). Left in
# out/fleet_dock/:
#   fleet.png          both tracks (true and navigated) and both local maps over the world, and
#                      the acoustic fixes the surface station received
#   truth.csv, fixes.csv, fleet_dock.mcap (every topic of both vehicles and the surface)
#   alpha/, bravo/     each vehicle's local map (local_map.png, .csv)
#
#   devre run scenarios/fleet_dock.yaml --clock lockstep
name: fleet_dock
description: two GARBIs survey the pier's two long sides, report acoustically and meet at a rendezvous
seed: 3003
mode: virtual
duration_s: 180
clock: {mode: lockstep}
world: ../worlds/dock.yaml
vehicle: vehicles/garbi.yaml

vehicles:
  alpha:
    mission: missions/fleet_alpha.yaml
    start: {position_m: [0, 0, 0], heading_deg: 0}
    components: &stack
      dynamics:
        publish_rate_hz: 50
      navigation:
        rate_hz: 20
      lowlevel:
        rate_hz: 20
      reactive:
        rate_hz: 10
        monitors: {obstacle_m: 6}
        behaviors:
          goto: {kind: go_to_point, x_m: 0, y_m: 0, enabled: false}
          depth: {kind: keep_depth, depth_m: 0, enabled: false}
          wall: {kind: follow_wall, side: port, standoff_m: 4, enabled: false}
          avoid: {kind: avoid_obstacle, distance_m: 2.0, dominant: true, enabled: false}
          up: {kind: surface, floating_depth_m: 0.45, dominant: true, enabled: false}
      execution:
        rate_hz: 10
      mapper:
        resolution_m: 0.25
        size_m: [100, 100]
        png_period_s: 0          # the map at the end only
      safety:
        rules:
          max_depth: {depth_m: 10, level: abort}
          cage: {polygon_m: [[-15, -15], [-15, 55], [75, 55], [75, -15]], level: abort}
          nav_stale: {after_s: 2, max_depth_sigma_m: 3, level: abort}
          sensor_faulted: {level: warn}
          bottle_low: {min_bar: 20, level: abort}
          leak: {level: abort}
    sensors: &sensors
      compass1: {}
      compass2: {}
      speed1: {}
      speed2: {}
      depth: {}
      bottle: {}
      leak: {}
      sonar:
        rate_hz: 10
        noise: {glitch_probability: 0.05, glitch_mean_m: 1.0, glitch_sigma_m: 1.0}
    actuators: &actuators
      thrusters: {}
  bravo:
    mission: missions/fleet_bravo.yaml
    start: {position_m: [-5, 40, 0], heading_deg: 0}
    components: *stack
    sensors: *sensors
    actuators: *actuators

# What the fleet shares: the water between the modems, the record, the figure.
components:
  acoustic:
    modems:
      alpha: {vehicle: alpha}
      bravo: {vehicle: bravo}
      surface: {position_m: [0, -10, 0.5]}     # the surface station's transducer, off the quay
  fleet_log:
    output_dir: out/fleet_dock
  recorder:
    output: out/fleet_dock/fleet_dock.mcap
