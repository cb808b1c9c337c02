# expect: 5 components.clock.rate
name: smoke
components:
  clock:
    rate: 10
