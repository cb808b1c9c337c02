# expect: 6 components.monitor.expect[1]
name: smoke
components:
  clock: {}
  monitor:
    expect: [clock, ghost]
