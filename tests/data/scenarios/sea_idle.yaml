# The dynamics and idle thrusters in a sea (components.dynamics.disturbance): nothing commands the
# propellers, and the sea's yaw moment turns the vehicle (dynamics_node_test).
name: sea_idle
seed: 5
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics:
    publish_rate_hz: 20
    disturbance: {moment_sd_nm: [0, 0, 20], time_constant_s: 5}
actuators:
  thrusters: {}
