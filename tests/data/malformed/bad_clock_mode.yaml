# expect: 4 clock.mode
name: smoke
clock:
  mode: lockstop
components:
  clock: {}
