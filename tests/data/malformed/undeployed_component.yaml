# expect: 7 deploy.sites
name: smoke
components:
  clock: {}
  monitor: {}
deploy:
  sites:
    onboard:
      host: garbi.local
      components: [clock]
