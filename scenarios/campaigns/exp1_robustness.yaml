# Experiment 1 (virtual_depth.yaml: the depths 1, 3, 4, 1 m with the paper's PI) a hundred times,
# across the sea states, compass biases, depth-sensor noises and start depths a lab expects:
# does the depth controller hold every plateau within 0.3 m of the set point (the true depth,
# sim/state) once it has had 15 s to get there? In a calm sea it holds 0.07 m; the report shows
# from which sea on it no longer holds 0.3 m.
#
#   devre batch scenarios/campaigns/exp1_robustness.yaml            # out/campaigns/exp1_robustness/
#   devre batch scenarios/campaigns/exp1_robustness.yaml --only 17  # one run again, exactly
name: exp1_robustness
description: experiment 1 x 100 - the sea, a compass bias, the depth sensor's noise, the start depth
scenario: ../virtual_depth.yaml
runs: 100
seed: 2001

vary:
  # The sea's slowly varying heave force (Fossen's first-order Gauss-Markov process), its standard
  # deviation [N]: from calm to a swell the vehicle feels at 4 m.
  components.dynamics.disturbance.force_sd_n.2: {uniform: [0, 30]}
  components.dynamics.disturbance.force_sd_n.0: {uniform: [0, 15]}
  # Compass 1's mean error around Table 1's 2.9 deg: a calibration a few degrees off.
  sensors.compass1.error_mean_deg: {normal: [2.9, 2]}
  # The depth sensor's noise, from half to four times Table 1's 0.033 m.
  sensors.depth.error_sigma_m: {uniform: [0.017, 0.13]}
  # Where the vehicle starts: at the surface or already down to 2 m.
  components.dynamics.initial_position_m.2: {uniform: [0, 2]}
  # Only the depth figure's own recording: what the criteria read is recorded apart.
  components.recorder.topics: "^control/setpoint$"

criteria:
  # The largest depth error once each set point has had 15 s: the true depth against the set point.
  plateau_error:
    topic: sim/state
    field: position_E_m.z
    minus: {topic: control/setpoint, field: depth_m}
    settle_s: 15
    take: max_abs
    below: 0.3
  # The supervisor (max depth 8 m, stale navigation) never went past a warning.
  safety_calm: {topic: safety/status, field: level, take: max, at_most: SAFETY_WARN}
  # The run went to its end (a run cut short is a failure, whatever else held).
  ran_to_end: {run: duration_s, at_least: 159}
