# Smoke scenario: the smallest honest DEVRE run. Two components, each its own DDS participant,
# exchange samples end to end: `clock` publishes the scenario clock on sim/clock and its heartbeat
# on system/health; `monitor` reads both and reports (its health goes to FAULT if the clock is
# silent for longer than stale_after_s).
#
#   devre run scenarios/smoke.yaml --duration 10
#   devre echo sim/clock --count 3          (in another terminal)
name: smoke
description: clock and monitor exchanging samples over DDS
seed: 1
duration_s: 0
components:
  clock:
    rate_hz: 10
  monitor:
    rate_hz: 4
    expect: [clock]
    stale_after_s: 2
    report_period_s: 2
