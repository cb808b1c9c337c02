# sensors_virtual.yaml with a fault on each sensor from 0.5 s for 0.5 s (sensors_node_test compares
# the two runs reading by reading).
name: sensors_faults
seed: 7
mode: virtual
sensors:
  compass1: {rate_hz: 20}
  compass2: {rate_hz: 20}
  speed1: {rate_hz: 20}
  speed2: {rate_hz: 20}
  depth: {rate_hz: 20}
  bottle:
    rate_hz: 5
    hull_volume_m3: 0.2
    bottle_volume_m3: 0.012
    initial_pressure_bar: 200
faults:
  - {device: compass1, kind: bias, at_s: 0.5, for_s: 0.5, offset: 5}
  - {device: compass2, kind: stuck, at_s: 0.5, for_s: 0.5}
  - {device: depth, kind: off, at_s: 0.5, for_s: 0.5}
  - {device: speed1, kind: garbage, at_s: 0.5, for_s: 0.5}
  - {device: speed2, kind: wrong, at_s: 0.5, until_s: 1.0, value: 1.5}
