# expect: 5 components.clock
name: smoke
components:
  clock: {rate_hz: 10}
  clock: {rate_hz: 20}
