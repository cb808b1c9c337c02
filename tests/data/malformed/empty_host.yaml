# expect: 8 deploy.sites.onboard.host
name: smoke
components:
  clock: {}
deploy:
  sites:
    onboard:
      host: ""
      components: [clock]
