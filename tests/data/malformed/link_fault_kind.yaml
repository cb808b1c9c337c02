# expect: 14 faults[1].kind
name: smoke
mode: virtual
components:
  clock: {}
sensors:
  depth: {}
deploy:
  sites:
    onboard: {host: garbi.local, components: [clock]}
    simulator: {host: sim.local, components: [depth]}
faults:
  - {device: onboard, kind: lost, at_s: 1}
  - {device: simulator, kind: stuck, at_s: 1}
