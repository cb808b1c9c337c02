# expect: 3 domain_id
name: smoke
domain_id: 300
components:
  clock: {}
