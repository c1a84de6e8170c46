# expect: yaml_syntax.yaml:12:4: error: YAML syntax: end of sequence flow not found
name: slider
parameters:
  - {name: l, value: 0.5, unit: m}
coordinates:
  actuated:
    - {name: q, home: 0.3}
  dependent:
    - {name: x, home: 0.4}
points:
  A: [0, 0, q
  P: [x, 0, 0]
