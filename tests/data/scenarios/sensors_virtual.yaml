# The six virtual state sensors alone, fed by a test that publishes sim/state itself.
name: sensors_virtual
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
