# expect: 5 components.monitor.stale_after_s
name: smoke
components:
  monitor:
    stale_after_s: [1, 2]
