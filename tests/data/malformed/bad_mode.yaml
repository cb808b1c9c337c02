# expect: 3 mode
name: smoke
mode: simulated
components:
  clock: {}
