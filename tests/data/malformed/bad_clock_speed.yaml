# expect: 4 clock.speed
name: smoke
clock:
  speed: fast
components:
  clock: {}
