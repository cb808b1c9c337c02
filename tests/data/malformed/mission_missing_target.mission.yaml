# (included by mission_missing_target.yaml)
mission: bad
tasks:
  first: {kind: dive, depth_m: 3, on: {done: second, failed: rescue}}
  second: {kind: surface}
