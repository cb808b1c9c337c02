# expect: 10 deploy.sites.depth
name: smoke
mode: virtual
components:
  clock: {}
sensors:
  depth: {}
deploy:
  sites:
    depth:
      host: garbi.local
      components: [clock, depth]
    simulator:
      host: sim.local
      components: []
