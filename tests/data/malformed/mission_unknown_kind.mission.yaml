# (included by mission_unknown_kind.yaml)
mission: bad
tasks:
  first: {kind: dive, depth_m: 3}
  second: {kind: fly}
