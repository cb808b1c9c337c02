# expect: 5 components.clock.rate_hz
name: smoke
components:
  clock:
    rate_hz: 0
