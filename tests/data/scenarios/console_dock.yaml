# The operator console's tests (tests/web): the dock world in virtual mode with every sensor, the
# reactive layer's behaviours all off (so nothing moves unless the console commands it), the
# mapper, a recorder waiting for a command, and the web bridge on a free port (it logs "console at http://127.0.0.1:PORT/").
# Real time: a person (or a browser) is on the other side.
name: console_dock
description: the console's test bench - the dock, every sensor, behaviours off, the web bridge
seed: 2013
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics:
    publish_rate_hz: 50
  navigation:
    rate_hz: 20
  lowlevel:
    rate_hz: 20
  reactive:
    rate_hz: 10
    rules_dir: ../../../scenarios/rules
    behaviors:
      goto: {kind: go_to_point, x_m: 10, y_m: 5, speed_mps: 0.8, enabled: false}
      depth: {kind: keep_depth, depth_m: 2, enabled: false}
      avoid: {kind: avoid_obstacle, distance_m: 2.0, dominant: true, enabled: false}
      up: {kind: surface, floating_depth_m: 0.45, dominant: true, enabled: false}
  mapper:
    resolution_m: 0.5
    size_m: [60, 60]
    png_period_s: 0
  recorder:
    record: false                 # the console's Logging tab starts and stops it
    output: out/console_dock/console.mcap
  console:
    port: 0
  safety:                         # the Safety tab: a leak warns (no mission layer to abort to)
    rules:
      leak: {level: warn}
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
  bottle: {}
  leak: {rate_hz: 5}
  sonar:
    rate_hz: 10
actuators:
  thrusters: {}
