# expect: 9 components.dynamics.disturbance.moment_sd_nm[2]
name: sea
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics:
    disturbance:
      force_sd_n: [5, 10, 5]
      time_constant_s: 10
      moment_sd_nm: [0.5, 0.5, -2]
