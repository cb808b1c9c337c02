# expect: 3 network
name: smoke
network: internet
components:
  clock: {}
