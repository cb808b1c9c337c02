# expect: 4 nmae
# A misspelt top-level key.
name: smoke
nmae: smoke
components:
  clock: {}
