# expect: 4 clock.timeout_s
name: smoke
clock:
  timeout_s: -1
components:
  clock: {}
