# expect: 3 seed
name: smoke
seed: forty-two
components:
  clock: {}
