# expect: 5 components.mapper.size_m
name: mapper
components:
  mapper:
    size_m: [100]
