# expect: 3 name
# No name.
description: a scenario without a name
components:
  clock: {}
