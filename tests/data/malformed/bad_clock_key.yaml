# expect: 4 clock.pace
name: smoke
clock:
  pace: 3
components:
  clock: {}
