# expect: 5 yaml
name: smoke
components:
  clock: {rate_hz: 10
  monitor: {}
