# expect: 2 name
name: Smoke Test
components:
  clock: {}
