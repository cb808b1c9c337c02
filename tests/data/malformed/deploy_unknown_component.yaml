# expect: 9 deploy.sites.onboard.components[1]
name: smoke
components:
  clock: {}
deploy:
  sites:
    onboard:
      host: garbi.local
      components: [clock, ghost]
