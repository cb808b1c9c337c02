# expect: 13 deploy.sites.simulator.components[0]
name: smoke
components:
  clock: {}
  monitor: {}
deploy:
  sites:
    onboard:
      host: garbi.local
      components: [clock, monitor]
    simulator:
      host: sim.local
      components: [clock]
