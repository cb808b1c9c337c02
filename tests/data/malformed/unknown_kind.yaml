# expect: 4 components.sextant
name: smoke
components:
  sextant:
    rate_hz: 1
