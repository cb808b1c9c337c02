# Experiment 2 (virtual_dock.yaml: the dock survey under the safety supervisor) fifty times, each
# run with faults drawn from the kinds a lab expects (docs/SAFETY.md): a compass stuck, the depth
# sensor silent, a speed log biased, a thruster degraded, water in the hull. Whatever breaks, the
# mission must end done or safely aborted, the vehicle never touch the pier or the bottom, and
# never go below the supervisor's maximum depth of 10 m.
#
#   devre batch scenarios/campaigns/dock_faults.yaml            # out/campaigns/dock_faults/
#   devre batch scenarios/campaigns/dock_faults.yaml --only 7 --record all
name: dock_faults
description: experiment 2 x 50 with drawn faults - the mission done or safely aborted, no contact, never below 10 m
scenario: ../virtual_dock.yaml
runs: 50
seed: 2002
duration_s: 120          # the mission takes about 100 s; an abort has time to bring the vehicle up

faults:                  # each within the mission's 100 s
  - {device: {choice: [compass1, compass2]}, kind: stuck, at_s: {uniform: [20, 90]}, for_s: {uniform: [5, 30]},
     probability: 0.5}
  - {device: depth, kind: "off", at_s: {uniform: [20, 90]}, for_s: {uniform: [2, 10]}, probability: 0.3}
  - {device: {choice: [speed1, speed2]}, kind: bias, offset: {uniform: [-0.1, 0.1]}, at_s: {uniform: [10, 80]},
     probability: 0.4}
  - {device: thrusters, kind: degraded, thruster: {choice: [0, 1, 2]}, gain: {uniform: [0.5, 0.9]},
     at_s: {uniform: [20, 80]}, probability: 0.3}
  - {device: leak, kind: wrong, value: 1, at_s: {uniform: [30, 100]}, probability: 0.2}

criteria:
  # The mission's last word: done, or aborted by the supervisor to the surface (not failed, not
  # still running when the run ended).
  mission_ends_well: {topic: mission/status, field: state, take: last, one_of: [DONE, ABORTED]}
  # No contact with the terrain (sim/contact is published at each one).
  no_contact: {topic: sim/contact, field: count, take: count, equals: 0}
  # The true depth never below the supervisor's maximum.
  above_max_depth: {topic: sim/state, field: position_E_m.z, take: max, below: 10}
