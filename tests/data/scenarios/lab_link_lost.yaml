# A lab whose surface link is lost at run time (tests/lab/links_test.cc, real time): the vehicle
# at rest with its depth sensor and the safety supervisor onboard, the simulator, and a depth log
# on the surface console whose heartbeat the supervisor's link_lost rule watches. `devre fault
# console lost --for S` cuts every sample between the console site and the others; the
# supervisor warns 2 s into the silence. Run in one process: the sites' links are the scenario's,
# not the machines'.
name: lab_link_lost
seed: 5
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics: {publish_rate_hz: 20}
  safety:
    rules:
      link_lost: {component: depth_log, after_s: 2, startup_s: 10, level: warn}
  depth_log:
    output_dir: out/lab_link_lost
sensors:
  depth: {rate_hz: 10}
actuators:
  thrusters: {}
deploy:
  sites:
    onboard:
      host: garbi.local
      components: [safety]
    simulator:
      host: simulator.local
      components: [dynamics, thrusters, depth]
    console:
      host: console.local
      components: [depth_log]
