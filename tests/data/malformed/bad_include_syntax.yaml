# expect: 3 yaml
# expect-file: include_with_syntax_error.yaml
name: smoke
world: include_with_syntax_error.yaml
components:
  clock: {}
