# expect: 3 duration_s
name: smoke
duration_s: -5
components:
  clock: {}
