# Not a scenario: included by bad_include_syntax.yaml, and broken on line 3.
resolution_m: 0.1
origin_m: [0, 0]]
image: x.png
